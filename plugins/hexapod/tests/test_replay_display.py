"""`qdframe replay` with a display: pybullet's GUI and MuJoCo's viewer, each in a real window on a
virtual X display (Xvfb), photographed while the robot walks. Skipped where Xvfb and xwd are not
installed (Debian: xvfb, x11-apps)."""

import os
import shutil
import signal
import struct
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
pytestmark = pytest.mark.skipif(not (shutil.which("Xvfb") and shutil.which("xwd")),
                                reason="needs Xvfb and xwd (Debian packages xvfb, x11-apps)")


def read_xwd(data: bytes) -> np.ndarray:
    """The (height, width, 3) uint8 pixels of an xwd screenshot of a TrueColor display (24 or 32
    bits per pixel, either byte order), by the header's masks."""
    header = struct.unpack(">25I", data[:100])
    size, width, height, order, bits, line = header[0], header[4], header[5], header[7], header[11], header[12]
    masks, ncolors = header[14:17], header[19]
    if bits not in (24, 32):
        pytest.fail(f"xwd: {bits} bits per pixel, this reader takes 24 or 32")
    start = size + 12 * ncolors
    raw = np.frombuffer(data[start:start + line * height], dtype=np.uint8).reshape(height, line)
    raw = raw[:, :width * (bits // 8)].reshape(height, width, bits // 8).astype(np.uint32)
    weights = 256 ** np.arange(bits // 8, dtype=np.uint32)  # LSBFirst
    value = (raw * (weights[::-1] if order == 1 else weights)).sum(axis=-1)
    channels = []
    for mask in masks:
        shift = (mask & -mask).bit_length() - 1
        channels.append(((value & mask) >> shift).astype(np.uint8))
    return np.stack(channels, axis=-1)


@pytest.fixture(scope="module")
def display():
    number = 90 + os.getpid() % 9
    server = subprocess.Popen(["Xvfb", f":{number}", "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    if server.poll() is not None:
        pytest.skip(f"Xvfb could not start display :{number}")
    yield f":{number}"
    server.send_signal(signal.SIGTERM)
    server.wait(10)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A single-layer run on each engine: four walks, enough to have a controller to replay."""
    out = {}
    for engine, timestep in (("pybullet", 1 / 240), ("mujoco", 1 / 300)):
        folder = tmp_path_factory.mktemp(engine) / "run"
        r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(REPO / "recipes" / "hexapod-single-layer-quick.yaml"),
                            "--set", "budget.generations=0", "--set", "init_size=4", "--set", "executor.type=serial",
                            "--set", f"task.engine={engine}", "--set", f"task.timestep={timestep}",
                            "--out", str(folder), "--quiet"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        out[engine] = folder
    return out


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_replay_opens_a_window_that_shows_the_walk(engine, display, runs, tmp_path):
    env = {**os.environ, "DISPLAY": display}
    env.pop("MUJOCO_GL", None)  # the viewer, not offscreen rendering
    p = subprocess.Popen([sys.executable, "-m", "qdframe.cli", "replay", str(runs[engine]), "--index", "0"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    shots = []
    try:
        deadline = time.monotonic() + 600  # a real-time walk of 5 s: seconds idle, minutes on busy cores
        while p.poll() is None and time.monotonic() < deadline:
            time.sleep(1.0)
            shot = subprocess.run(["xwd", "-root", "-silent", "-display", display], capture_output=True)
            if shot.returncode == 0:
                shots.append(read_xwd(shot.stdout))
        out, err = p.communicate(timeout=120)
    finally:
        p.kill()
    assert p.returncode == 0, err
    # it walked in the window, not to files (pybullet prints its GUI's start-up lines before)
    assert f"member 0 ({engine}): final pose x=" in out and "frames" not in out, out
    # a window with a rendered scene: shaded surfaces give many colours (an empty screen has one;
    # MuJoCo's grey floor and robot about 140, pybullet's chequered floor thousands), and frames
    # that change as the robot walks and the camera follows it
    colours = [len(np.unique(s.reshape(-1, 3), axis=0)) for s in shots]
    assert max(colours) > 50, colours
    drawn = [s for s, c in zip(shots, colours) if c > 50]
    assert len(drawn) >= 2 and any(np.abs(a.astype(int) - b).mean() > 0.5 for a, b in zip(drawn, drawn[1:])), \
        "the window did not change while the robot walked"
    from PIL import Image

    Image.fromarray(drawn[len(drawn) // 2]).save(tmp_path / f"{engine}.png")  # to look at, when it fails
