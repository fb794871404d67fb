"""Reading YAML as users write it: ``load(text)`` is ``yaml.safe_load`` that also reads ``1e-3``
and ``5E+6`` as numbers (YAML 1.2 does; PyYAML follows YAML 1.1, which needs a dot: ``1.0e-3``,
and reads ``1e-3`` as a string). Every recipe, pipeline, plan, arena and ``--set`` value is read
with it."""

from __future__ import annotations

import re

import yaml


class Loader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2's exponent floats."""


Loader.yaml_implicit_resolvers = {k: list(v) for k, v in yaml.SafeLoader.yaml_implicit_resolvers.items()}
Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


def load(text: str):
    """The YAML document in text (plain data only, as yaml.safe_load gives)."""
    return yaml.load(text, Loader=Loader)  # noqa: S506 - a SafeLoader subclass
