from pathlib import Path
import re
import subprocess
import sys

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]


def qdframe(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "qdframe.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True)


def test_user_errors_are_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("task: {type: spher}\n")
    for args in (["run", bad], ["validate", bad], ["run", tmp_path / "missing.yaml"],
                 ["resume", tmp_path / "nowhere"], ["report", tmp_path]):
        r = qdframe(*args)
        assert r.returncode == 2, (args, r.stderr)
        lines = [line for line in r.stderr.splitlines() if line.strip()]
        assert len(lines) == 1 and lines[0].startswith("qdframe: error:"), r.stderr
        assert "Traceback" not in r.stderr


def test_validate_ok_and_set(tmp_path):
    r = qdframe("validate", REPO / "recipes" / "quick-sphere.yaml", "--set", "container.shape=[5,5]")
    assert r.returncode == 0 and "ok" in r.stdout
    r = qdframe("validate", REPO / "recipes" / "quick-sphere.yaml", "--set", "container.shape=[5,x]")
    assert r.returncode == 2 and "container.shape[1]: expected an integer" in r.stderr


def test_status_pace_is_not_set_by_one_stall():
    """A running run's pace is the median interval of its last rows: 90 evaluations a second-long
    generation, with one 300 s stall (a suspended process) among 20 intervals."""
    from qdframe.runs.status import run_pace

    elapsed = np.cumsum([0.0] + [1.0] * 10 + [300.0] + [1.0] * 9)
    rows = [{"generation": g, "evaluations": 100 + 90 * g, "elapsed_s": t} for g, t in enumerate(elapsed)]
    evals_per_s, seconds_per_generation = run_pace(rows, "generation", whole=False)
    assert evals_per_s == pytest.approx(90.0) and seconds_per_generation == pytest.approx(1.0)
    evals_per_s, seconds_per_generation = run_pace(rows, "generation", whole=True)  # a finished run: its mean
    assert evals_per_s == pytest.approx(90 * 20 / 319) and seconds_per_generation == pytest.approx(319 / 20)


def test_run_then_report(tmp_path):
    r = qdframe("run", REPO / "recipes" / "quick-sphere.yaml", "--set", "budget.generations=3",
                "--out", tmp_path / "run", "--quiet")
    assert r.returncode == 0, r.stderr
    again = qdframe("run", REPO / "recipes" / "quick-sphere.yaml", "--out", tmp_path / "run")
    assert again.returncode == 2 and "exists" in again.stderr
    figures = qdframe("report", tmp_path / "run")
    shown = [Path(line) for line in figures.stdout.split()]
    assert figures.returncode == 0 and [p.name for p in shown] == ["archive.png", "metrics.png"]
    assert all(p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for p in shown)
    # the compare table's numbers are the archive's own, summed here from the final container
    from qdframe.storage.results import load_archive

    fitness = load_archive(tmp_path / "run")["fitness"]
    table = qdframe("compare", tmp_path / "run", "--out", tmp_path / "cmp").stdout.splitlines()
    row = [cell.strip() for cell in table[2].split("|")[1:-1]]
    assert row[0] == "quick-sphere" and row[1] == str(4 * 100)  # 3 generations + the initial batch
    assert row[2] == str(len(fitness)) and row[3] == f"{100 * len(fitness) / 400:.2f}"  # 20 x 20 cells
    assert float(row[5]) == pytest.approx(np.sum(fitness), abs=0.5)  # QD score, the sphere's offset 0
    assert float(row[6]) == pytest.approx(fitness.mean(), abs=1e-4)


def test_a_component_refusing_its_parameters_names_the_file(tmp_path):
    bad = tmp_path / "bounds.yaml"
    bad.write_text("task: {type: sphere}\ncontainer: {type: grid, shape: [5, 5], bounds: [[1, 0], [0, 1]]}\n"
                   "selector: {type: uniform}\nbatch_size: 4\nbudget: {generations: 1}\n")
    for command in ("run", "validate"):
        r = qdframe(command, bad, "--out", tmp_path / "out") if command == "run" else qdframe(command, bad)
        assert r.returncode == 2 and f"{bad}: container (grid)" in r.stderr and "low < high" in r.stderr
    assert not (tmp_path / "out").exists()  # nothing written for a recipe that cannot run


def test_status_of_a_pipeline_and_of_a_running_run(tmp_path):
    import json
    import shutil

    recipe = REPO / "recipes" / "quick-sphere.yaml"
    (tmp_path / "pipe.yaml").write_text(
        f"stages:\n  - {{name: a, recipe: {recipe}, foreach: {{seed: [1, 2]}}, set: [budget.generations=4]}}\n"
        f"  - {{name: b, recipe: {recipe}, set: [budget.generations=2]}}\n")
    assert qdframe("run", tmp_path / "pipe.yaml", "--out", tmp_path / "out", "--quiet").returncode == 0
    r = qdframe("status", tmp_path / "out")
    lines = r.stdout.splitlines()
    assert r.returncode == 0 and [line.split(":")[0] for line in lines] == ["a/seed1", "a/seed2", "b"]
    assert lines[2].startswith("b: complete, generations 2/2 (100%), 300 evaluations, ")
    shutil.rmtree(tmp_path / "out" / "a" / "seed1")  # stage order, and stages not reached yet
    shutil.move(tmp_path / "out" / "b", tmp_path / "b")
    lines = qdframe("status", tmp_path / "out").stdout.splitlines()
    assert lines[0] == "a/seed1: not started" and lines[2] == "b: not started"
    assert lines[1].startswith("a/seed2: complete")
    shutil.move(tmp_path / "b", tmp_path / "out" / "b")
    status = tmp_path / "out" / "a" / "seed2" / "run.json"  # as if it were still running
    status.write_text(json.dumps({**json.loads(status.read_text()), "status": "running"}))
    metrics = (tmp_path / "out" / "a" / "seed2" / "metrics.csv").read_text().splitlines()
    col = metrics[0].split(",").index("elapsed_s")  # 1 s a generation
    rows = [",".join(row.split(",")[:col] + [f"{i}.0"] + row.split(",")[col + 1:])
            for i, row in enumerate(metrics[1:-2])]
    (tmp_path / "out" / "a" / "seed2" / "metrics.csv").write_text("\n".join(metrics[:1] + rows) + "\n")
    line = qdframe("status", tmp_path / "out" / "a" / "seed2").stdout.strip()
    assert line.startswith(f"{tmp_path / 'out' / 'a' / 'seed2'}: running, generations 2/4 (50%), 300 evaluations")
    assert ", about 2 s left at this pace; last written " in line  # 1 s a generation, 2 to go
    b = tmp_path / "out" / "b"  # past its budget, re-checking its members
    (b / "run.json").write_text(json.dumps({**json.loads((b / "run.json").read_text()), "status": "running"}))
    (b / "container-unchecked.npz").write_bytes(b"")
    line = qdframe("status", b).stdout.strip()
    assert "generations 2/2 (100%)" in line and "left at this pace" not in line
    assert re.search(r", re-checking its \d+ members \(recheck.task\); last written ", line), line
    (b / "container-unchecked.npz").unlink()  # re-checked: the re-check wrote the last row
    (b / "run.json").write_text(json.dumps({**json.loads((b / "run.json").read_text()), "status": "complete"}))
    (b / "recheck.json").write_text("{}")
    metrics = (b / "metrics.csv").read_text().splitlines()
    (b / "metrics.csv").write_text("\n".join(metrics + ["3" + metrics[-1][1:]]) + "\n")
    line = qdframe("status", b).stdout.strip()
    assert "complete, generations 2/2 (100%)" in line and " members after the re-check, " in line, line
    (tmp_path / "void").mkdir()
    none = qdframe("status", tmp_path / "void")
    assert none.returncode == 2 and none.stderr.strip() == f"qdframe: error: {tmp_path / 'void'}: no run folders here (none has a run.json)"


def test_ctrl_c_says_how_to_go_on(tmp_path, monkeypatch, capsys):
    """A run stopped by SIGINT once generations are recorded is kept (run.json: interrupted) and
    the message names `qdframe resume`; one stopped before its first generation keeps nothing,
    and the message says so instead of pointing at a folder that is not there."""
    import json
    import signal
    import time

    out = tmp_path / "run"
    p = subprocess.Popen([sys.executable, "-m", "qdframe.cli", "run", REPO / "recipes" / "quick-sphere.yaml",
                          "--set", "budget.generations=1000000", "--out", out, "--quiet"],
                         stderr=subprocess.PIPE, text=True,
                         # a shell's background job inherits SIGINT ignored; a terminal's Ctrl-C does not
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not (out / "metrics.csv").is_file():
            time.sleep(0.05)
        time.sleep(0.5)  # generations are being recorded
        p.send_signal(signal.SIGINT)
        stderr = p.communicate(timeout=60)[1]
    finally:
        p.kill()
    assert p.returncode == 130 and "Traceback" not in stderr
    assert stderr.strip() == f"qdframe: interrupted; `qdframe resume {out}` continues it from its newest checkpoint"
    assert json.loads((out / "run.json").read_text())["status"] == "interrupted"

    from qdframe.cli import main
    from qdframe.runs.run import Runner

    def stop_at_once(self, *args):
        raise KeyboardInterrupt

    monkeypatch.setattr(Runner, "metrics_row", stop_at_once)
    fresh = tmp_path / "fresh"
    rc = main(["run", str(REPO / "recipes" / "quick-sphere.yaml"), "--out", str(fresh), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 130 and not fresh.exists()
    assert "kept nothing" in err and "qdframe resume" not in err
