"""The README's two commands are what users and CI run: keep them in step."""

from pathlib import Path
import re

REPO = Path(__file__).resolve().parents[1]


def commands():
    text = (REPO / "README.md").read_text()
    return re.findall(r"```bash\n(python3 -m venv[^\n]*)\n```", text)


def test_ci_runs_the_readme_test_command():
    main, tests = commands()[:2]
    assert "pytest" in tests and "qdframe run" in main
    assert tests in (REPO / ".ci" / "run").read_text()


def test_main_command_recipe_exists():
    main = commands()[0]
    for recipe in re.findall(r"recipes/[\w.-]+\.yaml", main):
        assert (REPO / recipe).exists()
