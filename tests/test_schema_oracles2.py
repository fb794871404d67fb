"""schema.describe's plurals: a list of mappings, not 'a list of dict' (values written here)."""

from qdframe.recipes.schema import describe


def test_a_list_of_mappings_and_a_mapping_of_names_to_mappings():
    assert describe(list[dict]) == "a list of mappings"
    assert describe(tuple[dict, ...]) == "a list of mappings"
    assert describe(dict[str, dict]) == "a mapping of names to mappings"


def test_the_bare_builtins_dict_and_list():
    assert describe(dict) == "a mapping"
    assert describe(list) == "a list"
    assert describe(list | None) == "a list or null"
