"""The docs that are generated stay generated: docs/recipes.md is the live schema."""

from pathlib import Path

from qdframe.reference import recipe_reference

REPO = Path(__file__).resolve().parents[1]


def test_recipe_reference_is_up_to_date():
    committed = (REPO / "docs" / "recipes.md").read_text()
    assert committed == recipe_reference(), "regenerate: qdframe reference --out docs/recipes.md"
