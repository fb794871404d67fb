"""A user-given name never becomes a path outside the folder it was given: every place a recipe or
a pipeline turns a string into a folder name (the recipe's ``name``, a stage's ``name``, a
``foreach`` value) refuses what is not one plain folder name, or a name given twice, at
``qdframe validate`` and at ``qdframe run``, in one line naming the file, the key and the value,
and writes nothing. (A plan's variant names and seeds: plugins/planning/tests/test_plan_file.py.)"""

import json
from pathlib import Path

import pytest
from inprocess import cli  # tests/support

from qdframe.storage.names import folder_name_problem

REPO = Path(__file__).resolve().parents[1]
QUICK = REPO / "recipes" / "quick-sphere.yaml"

# (name, the phrase its refusal must contain)
BAD = [("../elsewhere", "'/'"), ("..", "'.' or '..'"), (".", "'.' or '..'"), ("", "empty"), ("  ", "empty"),
       ("a/b", "'/'"), ("a\\b", "'/'"), (".hidden", "start with '.'"), ("tab\there", "control"),
       ("new\nline", "control"), ("nul\0", "control"), (" padded", "spaces"), ("é" * 128, "255 bytes")]
GOOD = ["layer1", "seed0", "hexapod-quick", "a.b", "x_1", "with space", "é" * 127, "leg[0, 1]"]


def qdframe(*args, cwd=None):
    """``qdframe ARGS`` in this process (tests/support/inprocess.py)."""
    return cli(*args, cwd=cwd)


def error_line(r) -> str:
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and "Traceback" not in r.stderr and len(lines) == 1, r.stderr
    return lines[0].removeprefix("qdframe: error: ")


@pytest.fixture
def refused(capsys, monkeypatch):
    """The one error line of `qdframe ARGS` run in-process in folder cwd (exit code 2 checked)."""
    from qdframe.cli import main

    def run(*args, cwd):
        monkeypatch.chdir(cwd)
        rc = main([str(a) for a in args])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1, err
        return err[0].removeprefix("qdframe: error: ")
    return run


@pytest.fixture(scope="module")
def sibling(tmp_path_factory):
    """A finished run folder beside the pipeline's output: what a stage '../sibling' would replace."""
    folder = tmp_path_factory.mktemp("beside") / "sibling"
    assert qdframe("run", QUICK, "--set", "budget.generations=1", "--out", folder, "--quiet").returncode == 0
    return folder


@pytest.mark.parametrize("name, why", BAD)
def test_what_is_not_one_plain_folder_name(name, why):
    assert why in folder_name_problem(name)


def test_each_refusal_says_exactly_why():
    assert folder_name_problem(3) == "must be a string, got int"
    assert folder_name_problem("") == folder_name_problem(" ") == "must not be empty"
    assert folder_name_problem("..") == "must not be '.' or '..'"
    assert folder_name_problem("a/b") == folder_name_problem("a\\b") == "must not contain '/' or '\\'"
    assert folder_name_problem(".x") == "must not start with '.'"
    assert folder_name_problem("a\x7fb") == "must not contain control characters (found '\\x7f')"  # DEL
    assert folder_name_problem("a\x9fb") == "must not contain control characters (found '\\x9f')"  # C1
    assert folder_name_problem("a\xa0b") is None  # no-break space: printable
    assert folder_name_problem("a ") == "must not start or end with spaces"
    assert folder_name_problem("x" * 255) is None and folder_name_problem("x" * 256) == "must be at most 255 bytes long"


@pytest.mark.parametrize("name", GOOD)
def test_plain_folder_names_are_taken(name):
    assert folder_name_problem(name) is None


def test_a_recipes_name_is_checked_by_validate_and_run(tmp_path, refused):
    for name, why in BAD[:3] + [(".hidden", "start with '.'")]:
        for command in (["validate", QUICK], ["run", QUICK, "--quiet"]):
            line = refused(*command, "--set", f"name={json.dumps(name)}", cwd=tmp_path)
            assert line.startswith(f"{QUICK}: name: {name!r} cannot name a folder") and why in line, line
    assert list(tmp_path.iterdir()) == []
    # as a user sees it: one line, exit code 2, no traceback
    line = error_line(qdframe("run", QUICK, "--set", "name=../up", cwd=tmp_path))
    assert line == f"{QUICK}: name: '../up' cannot name a folder: it must not contain '/' or '\\'"


def pipeline(folder: Path, stages: str) -> Path:
    (folder / "r.yaml").write_text(QUICK.read_text().replace("generations: 20", "generations: 1"))
    path = folder / "pipe.yaml"
    path.write_text(f"name: p\nstages:\n{stages}")
    return path


@pytest.mark.parametrize("stage, key, value, why", [
    ("  - {name: '../sibling', recipe: r.yaml}", "stages[0].name", "'../sibling'", "'/'"),
    ("  - {name: '', recipe: r.yaml}", "stages[0].name", "''", "empty"),
    ("  - {name: '..', recipe: r.yaml}", "stages[0].name", "'..'", "'.' or '..'"),
    ("  - {name: .cache, recipe: r.yaml}", "stages[0].name", "'.cache'", "start with '.'"),
    ("  - {name: pipeline.json, recipe: r.yaml}", "stages[0].name", "'pipeline.json'", "a file the command writes"),
    ("  - {name: a, recipe: r.yaml}\n  - {name: A, recipe: r.yaml}", "stages[1].name", "'A'", "differ only in case"),
    ("  - {name: a, recipe: r.yaml}\n  - {name: a, recipe: r.yaml}", "stages[1].name", "'a'", "given twice"),
    ("  - {name: s, recipe: r.yaml, foreach: {seed: [0, 1, 0]}}", "stages[0].foreach.seed[2] (folder 'seed0')",
     "'seed0'", "given twice"),
    ("  - {name: s, recipe: r.yaml, foreach: {name: [x, ../../up]}}", "stages[0].foreach.name[1] (folder "
     "'name../../up')", "'name../../up'", "'/'"),
    ("  - {name: s, recipe: r.yaml, foreach: {seed: [0, 1]}, parallel: 0}", "stages[0].parallel", "0", "must be >= 1"),
])
def test_a_pipelines_stage_and_foreach_names_are_checked_by_validate_and_run(tmp_path, stage, key, value, why,
                                                                              refused, sibling):
    """Each refused in one line naming file, key and value, before anything is written; a finished
    run folder beside the pipeline's output (what '../sibling' would have replaced) is untouched."""
    work = tmp_path / "work"
    work.mkdir()
    (tmp_path / "sibling").symlink_to(sibling)  # '../sibling' from the output's folder
    path = pipeline(work, stage + "\n")
    before = {p.name: p.stat().st_mtime_ns for p in sibling.iterdir()}
    for command in (["validate", path], ["run", path, "--out", tmp_path / "out", "--quiet"]):
        line = refused(*command, cwd=work)
        assert line.startswith(f"{path}: {key}: ") and value in line and why in line, line
    assert not (tmp_path / "out").exists() and sorted(p.name for p in work.iterdir()) == ["pipe.yaml", "r.yaml"]
    assert {p.name: p.stat().st_mtime_ns for p in sibling.iterdir()} == before


def test_good_names_still_run_and_each_foreach_folder_is_listed_once(tmp_path):
    path = pipeline(tmp_path, "  - {name: s, recipe: r.yaml, foreach: {seed: [0, 1]}}\n")
    r = qdframe("run", path, "--out", tmp_path / "out", "--quiet")
    assert r.returncode == 0, r.stderr
    plan = json.loads((tmp_path / "out" / "pipeline.json").read_text())
    assert plan["stages"] == [{"name": "s", "folders": ["s/seed0", "s/seed1"]}]
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["pipeline.json", "s"]
