"""``qdframe replay RUN_DIR``: play one controller of a hexapod run on the engine that made it (the
run's task.engine), in the engine's window (pybullet's GUI, MuJoCo's viewer) where there is a
display, otherwise as PNG frames and an animated GIF rendered offscreen (pybullet: TinyRenderer;
MuJoCo: EGL or OSMesa, chosen by MUJOCO_GL, which replay sets to egl when it is unset)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from qdframe.cli.commands import add_overwrite
from qdframe.errors import UserError
from qdframe.storage.outputs import OutputFolder
from qdframe.storage.results import RunDir, load_archive

TASKS = ("hexapod_walk", "hexapod_single_layer")


def pick(archive: dict, cell: int | None, index: int | None) -> int:
    """Row of the chosen member: by grid cell, by row index, or by default the one that travels
    farthest among those arriving well oriented (fitness >= -0.2 rad), else the fittest."""
    n = len(archive["fitness"])
    if cell is not None:
        rows = np.flatnonzero(archive["slot"] == cell)
        if rows.size == 0:
            raise UserError(f"replay: cell {cell} is empty (occupied cells: {n})")
        return int(rows[0])
    if index is not None:
        if not 0 <= index < n:
            raise UserError(f"replay: index {index} out of range (the archive has {n} members)")
        return index
    good = np.flatnonzero(archive["fitness"] >= -0.2)
    if good.size == 0:
        return int(np.argmax(archive["fitness"]))
    return int(good[np.argmax(np.linalg.norm(archive["descriptor"][good], axis=1))])


def replay(run_dir: str | Path, *, cell: int | None = None, index: int | None = None,
           gui: bool | None = None, out: str | Path | None = None, every: int = 8,
           overwrite: bool = False) -> dict:
    """Play the chosen controller; returns what was done (pose, frames, gif). Frames go to a
    new folder ``out`` (an existing replay folder only with ``overwrite``)."""
    from qdframe.plugins import load_registry

    run = RunDir(run_dir)
    recipe = run.read_recipe()
    task_conf = recipe["task"]
    if task_conf["type"] not in TASKS:
        raise UserError(f"replay: {run_dir} ran task {task_conf['type']!r}; replay plays "
                        f"{' and '.join(TASKS)} runs")
    archive = load_archive(run_dir)
    row = pick(archive, cell, index)
    gui = bool(os.environ.get("DISPLAY")) if gui is None else gui
    if not gui:
        os.environ.setdefault("MUJOCO_GL", "egl")  # read when mujoco is first imported
    from qdframe_hexapod.engines import make_simulator  # an engine, loaded once the request is known to be good

    cls = load_registry(tuple(recipe.get("plugins", []))).get("task", task_conf["type"])
    task = cls(**{k: v for k, v in task_conf.items() if k != "type"})
    task.setup()  # loads the repertoires the controllers were evolved with
    trajectory = task.trajectories(archive["genome"][row:row + 1])[0]
    task.close()
    sim = make_simulator(task.engine, spec=task.spec, timestep=task.timestep, servo_tau=task.servo_tau,
                         self_collision=task.self_collision, gui=gui)
    try:
        if gui:
            result = sim.play(trajectory)
            return {"row": row, "pose": result.pose.tolist(), "frames": [], "gif": None,
                    "engine": task.engine}
        folder = Path(out) if out else run.path / "replay" / f"member{row}"
        with OutputFolder(folder, "replay", overwrite=overwrite, inputs=[run.path]):
            try:
                result, frames = sim.render(trajectory, folder, every=every)
            except RuntimeError as exc:
                raise UserError(f"replay: {exc}") from None
            gif = _write_gif(frames, folder / "replay.gif", 1000 * task.timestep * every)
    finally:
        sim.close()
    return {"row": row, "pose": result.pose.tolist(), "frames": [str(f) for f in frames],
            "gif": str(gif), "engine": task.engine}


def _write_gif(frames: list[Path], path: Path, frame_ms: float) -> Path:
    from PIL import Image

    images = [Image.open(f) for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(frame_ms), loop=0)
    return path


class ReplayCommand:
    name = "replay"
    help = "play a hexapod controller of a run on its engine (a window, or PNG frames + GIF headless)"

    def add_arguments(self, parser):
        parser.add_argument("run_dir")
        which = parser.add_mutually_exclusive_group()
        which.add_argument("--cell", type=int, help="grid cell (flat index) of the controller")
        which.add_argument("--index", type=int, help="row of the controller in the archive")
        shown = parser.add_mutually_exclusive_group()
        shown.add_argument("--gui", action="store_true", default=None, help="force the GUI")
        shown.add_argument("--headless", dest="gui", action="store_false", help="render to files")
        parser.add_argument("--out", help="frame folder (default RUN_DIR/replay/memberN)")
        parser.add_argument("--every", type=int, default=8, help="render every N-th step")
        add_overwrite(parser)

    def run(self, args) -> int:
        done = replay(args.run_dir, cell=args.cell, index=args.index, gui=args.gui,
                      out=args.out, every=args.every, overwrite=args.overwrite)
        x, y, yaw = done["pose"]
        print(f"member {done['row']} ({done['engine']}): final pose x={x:.3f} m, y={y:.3f} m, "
              f"yaw={yaw:.3f} rad")
        if done["gif"]:
            print(f"{len(done['frames'])} frames, {done['gif']}")
        return 0
