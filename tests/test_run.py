from pathlib import Path
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from qdframe.storage import checkpoint
from qdframe.errors import CheckpointError, RecipeError, UserError
from qdframe.recipes.recipe import load_recipe
from qdframe.storage.results import RunDir, load_archive, read_metrics
from qdframe.runs.run import resume_run, start_run

REPO = Path(__file__).resolve().parents[1]

SLOW = """
seed: 7
plugins: [qdtest_tasks]
task: {type: slow_sphere, sleep: %(sleep)s}
container: {type: grid, shape: [10, 10]}
selector: {type: uniform}
variation: [{type: gaussian, sigma: 0.1}]
batch_size: 20
budget: {generations: %(gens)d}
checkpoint: {every: 3, keep: 2, min_seconds: 0}
executor: {type: %(executor)s}
"""


def write(tmp_path, text, name="r.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def slow(tmp_path, sleep=0.0, gens=12, executor="serial", name="r.yaml"):
    return write(tmp_path, SLOW % {"sleep": sleep, "gens": gens, "executor": executor}, name)


def archive_equal(a, b):
    a, b = load_archive(a), load_archive(b)
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def test_run_writes_a_complete_folder(tmp_path):
    run = start_run(load_recipe(slow(tmp_path)), tmp_path / "out", progress=False)
    status = json.loads(run.status.read_text())
    assert status["status"] == "complete" and status["evaluations"] == 13 * 20
    rows = read_metrics(run.path)
    assert [r["generation"] for r in rows] == list(range(13))
    assert rows[-1]["evaluations"] == 260
    arch = load_archive(run.path)
    assert len(arch["fitness"]) == rows[-1]["size"] > 10
    assert arch["seed_noise"].shape == arch["fitness"].shape
    assert (run.path / "recipe.yaml").exists() and len(run.checkpoint_stems()) == 2


def test_evaluation_budget_is_exact(tmp_path):
    recipe = load_recipe(slow(tmp_path), ["budget.generations=null", "budget.evaluations=50"])
    run = start_run(recipe, tmp_path / "out", progress=False)
    assert read_metrics(run.path)[-1]["evaluations"] == 50


def test_same_seed_same_result_different_seed_different(tmp_path):
    r = slow(tmp_path)
    a = start_run(load_recipe(r), tmp_path / "a", progress=False)
    b = start_run(load_recipe(r), tmp_path / "b", progress=False)
    c = start_run(load_recipe(r, ["seed=8"]), tmp_path / "c", progress=False)
    assert archive_equal(a.path, b.path)
    assert not archive_equal(a.path, c.path)


def test_process_executor_gives_the_serial_result(tmp_path):
    a = start_run(load_recipe(slow(tmp_path)), tmp_path / "a", progress=False)
    b = start_run(load_recipe(slow(tmp_path, executor="process"), ["executor.workers=2"]),
                  tmp_path / "b", progress=False)
    assert archive_equal(a.path, b.path)


def test_existing_folder_is_not_overwritten(tmp_path):
    recipe = load_recipe(slow(tmp_path))
    run = start_run(recipe, tmp_path / "out", progress=False)
    before = run.status.read_text()
    with pytest.raises(UserError, match="exists"):
        start_run(recipe, tmp_path / "out", progress=False)
    assert run.status.read_text() == before
    start_run(recipe, tmp_path / "out", overwrite=True, progress=False)


def test_failing_recipe_leaves_existing_folder_alone(tmp_path):
    run = start_run(load_recipe(slow(tmp_path)), tmp_path / "out", progress=False)
    before = sorted(p.name for p in run.path.iterdir())
    with pytest.raises(RecipeError):
        start_run(load_recipe(slow(tmp_path), ["container.shape=[0, 3]"]), tmp_path / "out",
                  overwrite=True, progress=False)
    assert sorted(p.name for p in run.path.iterdir()) == before


def _qdframe(*args, **kw):
    env = dict(os.environ)
    return subprocess.Popen([sys.executable, "-m", "qdframe.cli", *map(str, args)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)


def test_sigkill_then_resume_is_bit_identical(tmp_path):
    recipe = slow(tmp_path, sleep=0.15, gens=14)
    ref = start_run(load_recipe(recipe, ["task.sleep=0.0"]), tmp_path / "ref", progress=False)
    out = tmp_path / "killed"
    proc = _qdframe("run", recipe, "--out", out, "--quiet")
    deadline = time.time() + 60
    while time.time() < deadline and len(RunDir(out).checkpoint_stems()) < 2:
        time.sleep(0.05)
    time.sleep(0.2)  # past a checkpoint, mid-way to the next
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert json.loads(RunDir(out).status.read_text())["status"] == "running"
    # the sleep is not hashed into results... it is a task parameter, so resume the same recipe
    resume_run(out, progress=False)
    ref_recipe = RunDir(ref.path).read_recipe()
    assert ref_recipe["task"]["sleep"] == 0.0
    assert archive_equal(ref.path, out)
    rows_ref, rows = read_metrics(ref.path), read_metrics(out)
    cols = ("generation", "evaluations", "size", "coverage", "qd_score", "new", "improved")
    assert [[r[c] for c in cols] for r in rows] == [[r[c] for c in cols] for r in rows_ref]


def test_resume_refuses_a_corrupt_checkpoint(tmp_path):
    out = tmp_path / "out"
    recipe = load_recipe(slow(tmp_path))
    run = start_run(recipe, out, progress=False)
    status = json.loads(run.status.read_text())
    status["status"] = "running"
    run.status.write_text(json.dumps(status))
    (out / "container.npz").unlink()  # killed before its final state was written: the checkpoint is the newest
    stem = run.checkpoint_stems()[-1]
    data = bytearray(stem.with_suffix(".npz").read_bytes())
    data[len(data) // 2] ^= 0xFF
    stem.with_suffix(".npz").write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="corrupt"):
        resume_run(out, progress=False)


def test_resume_refuses_a_changed_recipe(tmp_path):
    out = tmp_path / "out"
    run = start_run(load_recipe(slow(tmp_path)), out, progress=False)
    status = json.loads(run.status.read_text())
    status["status"] = "running"
    run.status.write_text(json.dumps(status))
    run.recipe.write_text(run.recipe.read_text().replace("seed: 7", "seed: 9"))
    with pytest.raises(CheckpointError, match="recipe"):
        resume_run(out, progress=False)


def test_checkpoint_files_are_versioned_json_and_npz(tmp_path):
    checkpoint.save(tmp_path / "c", {"generation": 3}, {"x": np.arange(4)})
    meta, arrays = checkpoint.load(tmp_path / "c")
    assert meta["version"] == checkpoint.VERSION and meta["generation"] == 3
    assert arrays["x"].tolist() == [0, 1, 2, 3]
    (tmp_path / "c.json").write_text("{not json")
    with pytest.raises(CheckpointError, match="corrupt"):
        checkpoint.load(tmp_path / "c")


def test_inputs_must_be_complete_runs(tmp_path):
    run = start_run(load_recipe(slow(tmp_path)), tmp_path / "first", progress=False)
    text = slow(tmp_path).read_text() + f"inputs: {{previous: {run.path}}}\n"
    recipe = load_recipe(write(tmp_path, text, "second.yaml"))
    assert recipe["inputs"]["previous"] == str(run.path.resolve())
    missing = slow(tmp_path).read_text() + f"inputs: {{previous: {tmp_path / 'nope'}}}\n"
    with pytest.raises(UserError, match="does not exist"):
        load_recipe(write(tmp_path, missing, "third.yaml"))
    status = json.loads(run.status.read_text())
    status["status"] = "running"
    run.status.write_text(json.dumps(status))
    with pytest.raises(UserError, match="not a complete run"):
        load_recipe(tmp_path / "second.yaml")


def test_inputs_substituted_into_task_parameters(tmp_path):
    first = start_run(load_recipe(slow(tmp_path)), tmp_path / "first", progress=False)
    second = start_run(load_recipe(slow(tmp_path)), tmp_path / "second", progress=False)
    text = f"""
plugins: [qdtest_tasks]
inputs: {{layers: [{first.path}, {second.path}]}}
task: {{type: cube, sources: "${{inputs.layers}}"}}
container: {{type: archive, threshold: 0.1}}
selector: {{type: uniform}}
batch_size: 5
budget: {{generations: 1}}
"""
    recipe = load_recipe(write(tmp_path, text, "sub.yaml"))
    assert recipe["task"]["sources"] == [str(first.path.resolve()), str(second.path.resolve())]
    bad = text.replace("inputs.layers", "inputs.nothing")
    with pytest.raises(RecipeError, match="names no entry"):
        load_recipe(write(tmp_path, bad, "bad.yaml"))


def test_jsonl_metrics(tmp_path):
    run = start_run(load_recipe(slow(tmp_path), ["outputs.metrics=jsonl", "budget.generations=2"]),
                    tmp_path / "out", progress=False)
    assert (run.path / "metrics.jsonl").exists() and not (run.path / "metrics.csv").exists()
    rows = read_metrics(run.path)
    assert [r["generation"] for r in rows] == [0, 1, 2]


def test_progress_bar_on_a_terminal_only(tmp_path):
    import pty

    recipe = slow(tmp_path, gens=3)
    out = tmp_path / "tty"
    pid, fd = pty.fork()
    if pid == 0:  # child: the CLI attached to a pseudo-terminal
        os.execv(sys.executable, [sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--out", str(out)])
    chunks = []
    while True:
        try:
            data = os.read(fd, 4096)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    os.waitpid(pid, 0)
    text = b"".join(chunks).decode(errors="replace")
    assert "gen" in text and "coverage=" in text
    piped = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--out",
                            str(tmp_path / "piped")], capture_output=True, text=True)
    assert "coverage=" not in piped.stderr


def test_progress_lines_in_a_log(tmp_path):
    """Not on a terminal (nohup, CI, a pipeline's log), progress is a line every progress_every s."""
    recipe = slow(tmp_path, gens=3)
    run = [sys.executable, "-m", "qdframe.cli", "run", str(recipe)]
    r = subprocess.run(run + ["--out", str(tmp_path / "a"), "--set", "outputs.progress_every=0"],
                       capture_output=True, text=True)
    lines = [line for line in r.stderr.splitlines() if line.startswith("r: generation")]
    assert r.returncode == 0 and len(lines) == 5  # the 4 batches, then the final line again
    assert lines[0].startswith("r: generation 0/3 (0%), 20 evaluations, ")  # the initial batch
    assert lines[-2].startswith("r: generation 3/3 (100%), 80 evaluations, ") and lines[-2].endswith("0 s left")
    quiet = subprocess.run(run + ["--out", str(tmp_path / "b"), "--quiet", "--set", "outputs.progress_every=0"],
                           capture_output=True, text=True)
    default = subprocess.run(run + ["--out", str(tmp_path / "c")], capture_output=True, text=True)
    assert "generation" not in quiet.stderr and "generation" not in default.stderr  # 60 s apart


def test_recheck_rebuilds_the_container_from_re_evaluations(tmp_path):
    text = slow(tmp_path).read_text() + "recheck: {task: {shift: 0.05}}\n"
    run = start_run(load_recipe(write(tmp_path, text, "re.yaml")), tmp_path / "out", progress=False)
    report = json.loads((run.path / "recheck.json").read_text())
    before = load_archive(run.path, "container")
    _, unchecked = checkpoint.load(run.path / "container-unchecked")
    assert report["members_before"] == int(unchecked["container/occupied"].sum())
    evolved = load_archive(run.path, unchecked=True)
    assert np.array_equal(evolved["genome"], unchecked["container/genome"][unchecked["container/occupied"]])
    assert report["descriptor_shift_median"] == pytest.approx(0.05 * 2 ** 0.5)
    assert report["members_after"] == len(before["fitness"]) <= report["members_before"]
    assert np.all(before["descriptor"] >= -1 + 0.05 - 1e-9)  # every member is a re-evaluation
    rows = read_metrics(run.path)
    assert rows[-1]["size"] == report["members_after"]  # the metrics end on the rebuilt container
    assert rows[-1]["evaluations"] == rows[-2]["evaluations"] + report["members_before"]
    plain = start_run(load_recipe(slow(tmp_path)), tmp_path / "plain", progress=False)
    with pytest.raises(UserError, match="was not re-checked"):
        load_archive(plain.path, unchecked=True)
    with pytest.raises(RecipeError, match="recheck.task: unknown key 'shfit'"):
        load_recipe(write(tmp_path, text.replace("shift:", "shfit:"), "bad.yaml"))


def test_init_from_starts_from_an_earlier_runs_members(tmp_path):
    first = start_run(load_recipe(slow(tmp_path)), tmp_path / "first", progress=False)
    members = load_archive(first.path)
    base = SLOW % {"sleep": 0.0, "gens": 0, "executor": "serial"}
    text = base.replace("sleep: 0.0}", "sleep: 0.0, shift: 0.05}") + f"init_from: {first.path}\n"
    seeded = start_run(load_recipe(write(tmp_path, text, "seeded.yaml")), tmp_path / "seeded", progress=False)
    assert read_metrics(seeded.path)[0]["evaluations"] == len(members["genome"])  # not batch_size
    again = load_archive(seeded.path)
    assert {tuple(g) for g in again["genome"]} <= {tuple(g) for g in members["genome"]}
    assert np.allclose(again["descriptor"], again["genome"][:, :2] + 0.05)  # re-evaluated
    assert np.all(again["parent_id"] == -1)
    # through a pipeline-style input, and on with evolution: deterministic
    piped = base + f"inputs: {{init: {first.path}}}\ninit_from: ${{inputs.init}}\n"
    piped = piped.replace("generations: 0", "generations: 3")
    runs = [start_run(load_recipe(write(tmp_path, piped, "piped.yaml")), tmp_path / f"p{i}", progress=False)
            for i in range(2)]
    assert archive_equal(runs[0].path, runs[1].path)
    assert read_metrics(runs[0].path)[1]["evaluations"] == len(members["genome"]) + 20


def test_init_from_errors_name_the_problem_and_write_nothing(tmp_path):
    first = start_run(load_recipe(slow(tmp_path)), tmp_path / "first", progress=False)
    base = SLOW % {"sleep": 0.0, "gens": 1, "executor": "serial"}
    with pytest.raises(UserError, match=r"init_from: .*nope does not exist"):
        load_recipe(write(tmp_path, base + f"init_from: {tmp_path / 'nope'}\n", "a.yaml"))
    cube = (f"plugins: [qdtest_tasks]\ntask: {{type: cube}}\ncontainer: {{type: archive, threshold: 0.1}}\n"
            f"selector: {{type: uniform}}\nbatch_size: 5\nbudget: {{generations: 1}}\ninit_from: {first.path}\n")
    with pytest.raises(UserError, match=r"init_from: .*first has genomes of 4 values; the task \(cube\) takes 3"):
        start_run(load_recipe(write(tmp_path, cube, "b.yaml")), tmp_path / "out", progress=False)
    assert not (tmp_path / "out").exists()
    with pytest.raises(RecipeError, match=r"init_from: \$\{inputs.init\} names no entry of 'inputs'"):
        load_recipe(write(tmp_path, base + "init_from: ${inputs.init}\n", "c.yaml"))


def test_a_budget_of_no_generations_runs_the_initial_batch_and_says_so(tmp_path):
    recipe = slow(tmp_path, gens=0)
    r = subprocess.run([sys.executable, "-m", "qdframe.cli", "run", str(recipe), "--out", str(tmp_path / "a"),
                        "--set", "outputs.progress_every=0"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "r: generation 0/0 (100%), 20 evaluations, " in r.stderr and r.stderr.count("0 s left") == 2
    assert [row["generation"] for row in read_metrics(tmp_path / "a")] == [0]


def interrupted_at(tmp_path, stop: int, gens: int = 12):
    """A run of SLOW (a checkpoint every 3 generations, the newest 2 kept) stopped by a Ctrl-C
    once generation ``stop`` - 1 is recorded; its folder."""
    from qdframe.runs.run import Runner

    original = Runner.metrics_row

    def stop_there(self, *args):
        if self.algo.generation > stop:
            raise KeyboardInterrupt
        return original(self, *args)

    Runner.metrics_row = stop_there
    try:
        with pytest.raises(KeyboardInterrupt):
            start_run(load_recipe(slow(tmp_path, gens=gens)), tmp_path / "out", progress=False)
    finally:
        Runner.metrics_row = original
    return tmp_path / "out"


def files(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_checkpoint_edited_out_of_step_with_its_run_is_refused_and_nothing_changes(tmp_path):
    """Metadata edited by hand, renamed, or made by an older qdframe without its digest and then
    edited: each disagreement with the checkpoint's name, its counts or the metrics is refused
    in one line saying what disagrees, before anything is touched (the metrics not cut)."""
    out = interrupted_at(tmp_path, stop=8)  # checkpoints at generations 3 and 6; metrics rows 0-7
    stems = RunDir(out).checkpoint_stems()
    assert [s.name for s in stems] == ["checkpoint-000003", "checkpoint-000006"]
    newest = stems[-1].with_suffix(".json")
    doc = json.loads(newest.read_text())
    assert [int(r["generation"]) for r in read_metrics(out)] == list(range(8))

    def refused(pattern):
        before = files(out)
        with pytest.raises(CheckpointError, match=pattern):
            resume_run(out, progress=False)
        assert files(out) == before

    for generation in (9, 4):  # moved up or down, the digest left as it was
        newest.write_text(json.dumps({**doc, "generation": generation}))
        refused(r"checkpoint-000006.json: edited after it was written")
    bare = {k: v for k, v in doc.items() if k != "meta_sha256"}  # an older checkpoint: no digest
    newest.write_text(json.dumps({**bare, "generation": 9}))
    refused(r"checkpoint-000006.json: says generation 9 and 120 evaluations .* its name and counts do not bear out")
    newest.write_text(json.dumps({**bare, "evaluations": 140}))
    refused(r"checkpoint-000006.json: says generation 6 and 140 evaluations \(ids to 120\)")
    # renamed with its generation, so name and counts agree: the metrics' row 4 has 100 evaluations
    stems[-1].with_suffix(".npz").rename(out / "checkpoints" / "checkpoint-000005.npz")
    newest.unlink()
    (out / "checkpoints" / "checkpoint-000005.json").write_text(json.dumps({**bare, "generation": 5}))
    refused(r"checkpoint-000005.json: holds generation 4 with 120 evaluations, where metrics.csv has 100 "
            r"evaluations for it; the checkpoint and the metrics disagree")


def test_a_budget_lowered_below_the_newest_checkpoint_is_refused_and_status_stays_within_it(tmp_path):
    from qdframe.runs.status import describe

    out = interrupted_at(tmp_path, stop=8)
    recipe = (out / "recipe.yaml").read_text()
    (out / "recipe.yaml").write_text(recipe.replace("generations: 12", "generations: 3"))
    before = files(out)
    with pytest.raises(CheckpointError, match=r"checkpoint-000006.json: holds generation 5, past the budget of 3 "
                                              r"generations in .*recipe.yaml .*raise budget.generations to at least 5"):
        resume_run(out, progress=False)
    assert files(out) == before
    line = describe(out)
    assert "generations 7, past its budget of 3" in line and "%" not in line.split("past its budget")[0], line
    (out / "recipe.yaml").write_text(recipe.replace("generations: 12", "generations: 5"))
    resume_run(out, progress=False)  # the budget at what the checkpoint holds: it finishes there
    assert [int(r["generation"]) for r in read_metrics(out)] == list(range(6))
    assert "generations 5/5 (100%)" in describe(out)
