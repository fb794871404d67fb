"""The tutorials' examples run as written (with small budgets)."""

import json
import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
TUTORIALS = REPO / "docs" / "tutorials"


def blocks(name: str, lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", (TUTORIALS / name).read_text(), re.S)


def qdframe(*args, cwd=None, **kw):
    return subprocess.run([sys.executable, "-m", "qdframe.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, **kw)


@pytest.mark.parametrize("i", range(4))
def test_composing_examples_run(tmp_path, i):
    recipes = [b for b in blocks("composing-algorithms.md", "yaml") if "task: {type: arm" in b]
    assert len(recipes) == 4
    (tmp_path / "my.yaml").write_text(recipes[i])
    r = qdframe("run", "my.yaml", "--set", "budget.generations=3", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "runs" / "my" / "container.npz").exists()
    cvt = qdframe("run", "my.yaml", "--set", "budget.generations=1", "--set",
                  "container={type: cvt, cells: 100, samples: 2000}", "--out", "cvt", "--quiet",
                  cwd=tmp_path)
    assert cvt.returncode == 0, cvt.stderr


DESCRIPTORS = TUTORIALS / "descriptors"


def test_composing_own_task_module_shows_the_real_files_and_runs(tmp_path):
    """The section on other descriptors: its Python and YAML blocks are the files of
    docs/tutorials/descriptors, and its command, run from the repository's root as written (a
    short budget, another output folder), evolves on the module's descriptors."""
    module, recipe = (DESCRIPTORS / "rastrigin_xy.py").read_text(), (DESCRIPTORS / "rastrigin-xy.yaml").read_text()
    assert module in blocks("composing-algorithms.md", "python")
    assert recipe in blocks("composing-algorithms.md", "yaml")
    command = next(b for b in blocks("composing-algorithms.md", "bash") if "rastrigin-xy.yaml" in b)
    env_part, *args = shlex.split(command.strip())
    assert env_part == "PYTHONPATH=docs/tutorials/descriptors" and args[0] == "qdframe"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(DESCRIPTORS), os.environ.get("PYTHONPATH", "")])}
    r = qdframe(*args[1:], "--set", "budget.generations=3", "--out", tmp_path / "xy", "--quiet", cwd=REPO, env=env)
    assert r.returncode == 0, r.stderr
    from qdframe.storage.results import load_archive

    archive = load_archive(tmp_path / "xy")
    assert len(archive["fitness"]) > 100
    assert (archive["descriptor"] == archive["genome"][:, :2]).all()


def test_starting_from_an_earlier_run(tmp_path):
    me = [b for b in blocks("composing-algorithms.md", "yaml") if "task:" in b][0]
    (tmp_path / "me.yaml").write_text(me)
    commands = next(b for b in blocks("composing-algorithms.md", "bash") if "init_from" in b)
    first, second = (shlex.split(line)[1:] for line in commands.strip().splitlines())
    for args in (first, second):
        r = qdframe(*args, "--set", "budget.generations=2", "--quiet", cwd=tmp_path)
        assert r.returncode == 0, r.stderr
    from qdframe.storage.results import load_archive, read_metrics

    members = len(load_archive(tmp_path / "runs" / "me")["fitness"])
    assert read_metrics(tmp_path / "runs" / "me-fine")[0]["evaluations"] == members != 200


def test_resume_after_a_kill(tmp_path):
    """The resuming tutorial's command on a killed run. The run is started with a budget it cannot
    reach before the kill (a million generations), so the kill always lands mid-run, however slow
    or fast the machine; the budget is then set back to the tutorial's (the budget is not hashed,
    as the tutorial says) and the run resumed from its checkpoint to the end."""
    import yaml

    me = [b for b in blocks("composing-algorithms.md", "yaml") if "task:" in b][0]
    (tmp_path / "my.yaml").write_text(me + "checkpoint: {every: 2, min_seconds: 0}\nexecutor: {type: process, workers: 1}\n")
    generations = yaml.safe_load(me)["budget"]["generations"]
    run = tmp_path / "runs" / "my-run"
    proc = subprocess.Popen([sys.executable, "-m", "qdframe.cli", "run", "my.yaml", "--out",
                             "runs/my-run", "--set", "budget.generations=1000000", "--quiet"], cwd=tmp_path)
    deadline = time.time() + 120
    while time.time() < deadline and not list((run / "checkpoints").glob("*.json")) and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, "the run stopped by itself"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    status = json.loads((run / "run.json").read_text())
    assert status["status"] == "running"
    done = max(int(p.stem.split("-")[1]) for p in (run / "checkpoints").glob("checkpoint-*.json"))
    assert 2 <= done < generations
    recipe = yaml.safe_load((run / "recipe.yaml").read_text())
    recipe["budget"]["generations"] = generations
    (run / "recipe.yaml").write_text(yaml.safe_dump(recipe, sort_keys=False))
    assert blocks("resuming.md", "bash")[0].strip() == "qdframe resume runs/my-run"
    r = qdframe("resume", "runs/my-run", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    from qdframe.storage.results import read_metrics

    assert [row["generation"] for row in read_metrics(run)] == list(range(generations + 1))
    again = qdframe("resume", "runs/my-run", cwd=tmp_path)
    assert again.returncode == 2 and "already complete" in again.stderr


def results(run: Path) -> list[str]:
    """The metrics rows without the timing columns."""
    return [",".join(row.split(",")[:9]) for row in (run / "metrics.csv").read_text().splitlines()]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_dask_examples(tmp_path):
    pytest.importorskip("distributed", reason="needs dask.distributed: the dask or test extra (pip install -e \".[test]\")")
    local, remote = (b.strip() for b in blocks("dask.md", "yaml"))
    recipe = REPO / "recipes" / "map-elites-arm.yaml"
    executor = local.split(":", 1)[1].split("#")[0].strip()
    r = qdframe("run", recipe, "--set", f"executor={executor}", "--set", "budget.generations=2",
                "--out", tmp_path / "local", "--quiet")
    assert r.returncode == 0, r.stderr
    # the cluster of the bash example, on a free local port
    port = free_port()
    env = {**os.environ, "DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0"}
    bin_dir = Path(sys.executable).parent
    scheduler = subprocess.Popen([bin_dir / "dask", "scheduler", "--port", str(port),
                                  "--dashboard-address", ":0"], env=env,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([bin_dir / "dask", "worker", f"tcp://127.0.0.1:{port}", "--nworkers",
                               "2", "--nthreads", "1", "--dashboard-address", ":0"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        address = f'"tcp://127.0.0.1:{port}"'
        r = qdframe("run", recipe, "--set", f"executor={{type: dask, address: {address}}}",
                    "--set", "budget.generations=2", "--out", tmp_path / "remote", "--quiet",
                    timeout=120)
        assert r.returncode == 0, r.stderr
        assert results(tmp_path / "local") == results(tmp_path / "remote")  # same on both
        # a pipeline's --set reaches every recipe stage: its evaluations go to the cluster too
        (tmp_path / "pipe.yaml").write_text(
            f"stages:\n  - {{name: arm, recipe: {recipe}, set: [budget.generations=2]}}\n")
        r = qdframe("run", tmp_path / "pipe.yaml", "--set", f"executor={{type: dask, address: {address}}}",
                    "--out", tmp_path / "pipe", "--quiet", timeout=120)
        assert r.returncode == 0, r.stderr
        assert "dask" in (tmp_path / "pipe" / "arm" / "recipe.yaml").read_text()
        assert results(tmp_path / "local") == results(tmp_path / "pipe" / "arm")
    finally:
        for p in (worker, scheduler):
            p.terminate()
            p.wait(timeout=20)
    assert "address" in remote


QUADRUPED = REPO / "plugins" / "quadruped"


ROVER = TUTORIALS / "rover"


def test_robot_plugin_tutorial_shows_the_real_files():
    sources = [p.read_text() for folder in (QUADRUPED, ROVER) for p in folder.rglob("*")
               if p.suffix in (".py", ".toml", ".yaml")]
    shown = [b for lang in ("python", "toml", "yaml") for b in blocks("robot-plugin.md", lang)]
    assert len(shown) >= 6
    for block in shown:
        assert any(block.strip() in text for text in sources), block
    tree = blocks("robot-plugin.md", "")[0]
    for name in re.findall(r"([\w.-]+\.(?:py|toml|yaml))\b", tree):
        assert list(QUADRUPED.rglob(name)), name


def test_robot_plugin_tutorial_commands_name_real_recipes():
    pytest.importorskip("qdframe_quadruped", reason="needs the quadruped plugin (pip install -e plugins/quadruped)")
    commands = blocks("robot-plugin.md", "bash")[0].strip().splitlines()
    assert commands[0] == "pip install -e plugins/quadruped"
    for path in re.findall(r"plugins/quadruped/\S+\.yaml", " ".join(commands)):
        r = qdframe("validate", path, cwd=REPO)
        assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("i", range(3))
def test_emitters_examples_run(tmp_path, i):
    recipes = [b for b in blocks("emitters.md", "yaml") if "task:" in b]
    assert len(recipes) == 3
    (tmp_path / "my.yaml").write_text(recipes[i])
    for line in blocks("emitters.md", "bash")[0].strip().splitlines():
        extra = ["--set", "budget.generations=3", "--quiet"] if " run " in line else []
        r = qdframe(*shlex.split(line)[1:], *extra, cwd=tmp_path)
        assert r.returncode == 0, r.stderr
    assert (tmp_path / "runs" / "my" / "report" / "emitters.png").exists()
    header = (tmp_path / "runs" / "my" / "metrics.csv").read_text().splitlines()[0].split(",")
    assert "e0_" + yaml_type(recipes[i]) + "_restarts" in header


def yaml_type(recipe: str) -> str:
    import yaml

    return yaml.safe_load(recipe)["emitters"][0]["type"]


def test_emitters_cvt_soft_archive_validates(tmp_path):
    """The CVT soft archive's fragment is what its commands set, and its validate command passes on
    the CMA-MAE example saved as my.yaml."""
    import yaml

    fragment = yaml.safe_load(next(b for b in blocks("emitters.md", "yaml") if "soft_archive: {type: cvt" in b))
    cma_mae = next(b for b in blocks("emitters.md", "yaml") if "task:" in b and "cma_mae" in b)
    (tmp_path / "my.yaml").write_text(cma_mae)
    validate, run = next(b for b in blocks("emitters.md", "bash") if "soft_archive" in b).strip().splitlines()
    args = shlex.split(validate)[1:]
    assert args[:2] == ["validate", "my.yaml"] and shlex.split(run)[1:3] == ["run", "my.yaml"]
    assert shlex.split(run)[3:] == args[2:]
    sets = dict(a.split("=", 1) for a in args[3::2])
    assert {k: yaml.safe_load(v) for k, v in sets.items()} == fragment
    r = qdframe(*args, cwd=tmp_path)
    assert r.returncode == 0, r.stderr


def test_emitters_python_example_runs(tmp_path):
    code = blocks("emitters.md", "python")[0]
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    size, new, restarts = map(int, r.stdout.split())
    assert size > 100 and new >= 0 and restarts >= 0


def test_the_rover_a_robot_without_legs_evolves_and_plans(tmp_path):
    """The tutorial's last section, as written: its commands from a copy of the rover folder,
    with that folder on the Python path; the plan reaches its goal round the wall."""
    import json
    import os
    import shutil

    pytest.importorskip("qdframe_planning", reason="needs the planning plugin (pip install -e plugins/planning)")
    work = tmp_path / "rover"
    shutil.copytree(ROVER, work, ignore=shutil.ignore_patterns("runs", "__pycache__"))
    commands = blocks("robot-plugin.md", "bash")[-1].strip().splitlines()
    assert commands[0] == "cd docs/tutorials/rover"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(work), os.environ.get("PYTHONPATH", "")])}
    for line in commands[1:]:
        assert line.startswith("PYTHONPATH=. qdframe ")
        r = qdframe(*shlex.split(line)[2:], "--quiet", cwd=work, env=env)
        assert r.returncode == 0, r.stderr
    summary = json.loads((work / "runs" / "rover-plan" / "summary.json").read_text())
    row = summary["rows"][0]
    assert row["status"] == "reached" and row["wall_contacts"] == 0
    assert (work / "runs" / "rover-plan" / "main" / "trajectories.png").exists()
