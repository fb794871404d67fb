from pathlib import Path
import subprocess
import sys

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


def test_run_then_report(tmp_path):
    r = qdframe("run", REPO / "recipes" / "quick-sphere.yaml", "--set", "budget.generations=3",
                "--out", tmp_path / "run", "--quiet")
    assert r.returncode == 0, r.stderr
    again = qdframe("run", REPO / "recipes" / "quick-sphere.yaml", "--out", tmp_path / "run")
    assert again.returncode == 2 and "exists" in again.stderr


def test_a_component_refusing_its_parameters_names_the_file(tmp_path):
    bad = tmp_path / "bounds.yaml"
    bad.write_text("task: {type: sphere}\ncontainer: {type: grid, shape: [5, 5], bounds: [[1, 0], [0, 1]]}\n"
                   "selector: {type: uniform}\nbatch_size: 4\nbudget: {generations: 1}\n")
    for command in ("run", "validate"):
        r = qdframe(command, bad, "--out", tmp_path / "out") if command == "run" else qdframe(command, bad)
        assert r.returncode == 2 and f"{bad}: container (grid)" in r.stderr and "low < high" in r.stderr
    assert not (tmp_path / "out").exists()  # nothing written for a recipe that cannot run
