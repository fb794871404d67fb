"""Parameter schemas derived from constructor signatures, so recipes and docs cannot drift.

A component's recipe parameters are the keyword-only parameters of its ``__init__`` minus the
names in its ``context_params`` (values the builder supplies, such as the task's genome
bounds). Their annotations (int, float, bool, str, Literal, list, tuple, dict, unions with
None) are the types a recipe must give; a parameter without a default is required.
"""

from __future__ import annotations

import inspect
import math
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal, Union, get_args, get_origin

from qdframe.errors import RecipeError


@dataclass(frozen=True)
class Param:
    name: str
    annotation: Any
    default: Any
    required: bool

    def describe(self) -> str:
        return describe(self.annotation)


def params_of(cls: type) -> list[Param]:
    """The recipe parameters of component class cls."""
    init = cls.__init__
    if init is object.__init__:
        return []
    try:
        hints = typing.get_type_hints(init)
    except Exception:  # unresolvable annotations: accept any value
        hints = {}
    context = set(getattr(cls, "context_params", ()))
    out = []
    for p in inspect.signature(init).parameters.values():
        if p.name == "self" or p.name in context or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        required = p.default is inspect.Parameter.empty
        out.append(Param(p.name, hints.get(p.name, Any), None if required else p.default, required))
    return out


def describe(ann: Any) -> str:
    """Human wording of an annotation: 'an integer', 'a list of numbers', "one of 'a', 'b'"."""
    origin, args = get_origin(ann), get_args(ann)
    if ann is Any:
        return "any value"
    if ann is bool:
        return "true or false"
    if ann is int:
        return "an integer"
    if ann is float:
        return "a number"
    if ann is str:
        return "a string"
    if ann is type(None):
        return "null"
    if ann is dict:
        return "a mapping"
    if ann is list:
        return "a list"
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in args)
    if origin in (Union, types.UnionType):
        return " or ".join(describe(a) for a in args)
    if origin is list:
        return f"a list of {_plural(args[0])}" if args else "a list"
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_plural(args[0])}"
        return f"a list of {len(args)} ({', '.join(describe(a) for a in args)})"
    if origin is dict:
        return f"a mapping of names to {_plural(args[1])}" if args else "a mapping"
    return getattr(ann, "__name__", str(ann))


def _plural(ann: Any) -> str:
    return {int: "integers", float: "numbers", str: "strings", bool: "booleans", dict: "mappings"}.get(ann, describe(ann))


def check(value: Any, ann: Any, where: str) -> Any:
    """value checked against ann and normalised (ints accepted as floats, lists as tuples);
    a RecipeError naming ``where`` otherwise."""
    origin, args = get_origin(ann), get_args(ann)
    bad = RecipeError(f"{where}: expected {describe(ann)}, got {value!r}")
    if ann is Any:
        return value
    if ann is bool:
        if not isinstance(value, bool):
            raise bad
        return value
    if ann is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise bad
        return value
    if ann is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad
        if not math.isfinite(value):
            raise RecipeError(f"{where}: expected a finite number, got {value!r}")
        return float(value)
    if ann is str:
        if not isinstance(value, str):
            raise bad
        return value
    if ann is type(None):
        if value is not None:
            raise bad
        return None
    if origin is Literal:
        if value not in args:
            raise bad
        return value
    if origin in (Union, types.UnionType):
        for a in args:
            try:
                return check(value, a, where)
            except RecipeError:
                continue
        raise bad
    if origin is list:
        if not isinstance(value, (list, tuple)):
            raise bad
        return [check(v, args[0], f"{where}[{i}]") for i, v in enumerate(value)] if args else list(value)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise bad
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(check(v, args[0], f"{where}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise bad
        return tuple(check(v, a, f"{where}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
    if origin is dict:
        if not isinstance(value, dict):
            raise bad
        return {check(k, args[0], where): check(v, args[1], f"{where}.{k}") for k, v in value.items()} \
            if args else dict(value)
    return value


def non_finite(value: Any, where: str = "") -> str | None:
    """The key path of the first NaN or infinity anywhere in value (mappings and lists), or None."""
    if isinstance(value, float) and not math.isfinite(value):
        return where or "value"
    if isinstance(value, dict):
        items = ((f"{where}.{k}" if where else str(k), v) for k, v in value.items())
    elif isinstance(value, (list, tuple)):
        items = ((f"{where}[{i}]", v) for i, v in enumerate(value))
    else:
        return None
    return next((found for path, v in items if (found := non_finite(v, path))), None)


def is_placeholder(value: Any) -> bool:
    """True for "<inputs.NAME>" or "<STAGE/FOLDER>", what validation puts where an input folder
    will go (a recipe's input, a pipeline stage's folder)."""
    return isinstance(value, str) and value.startswith("<") and value.endswith(">")


def check_params(cls: type, given: dict, where: str) -> dict:
    """given (a recipe mapping without 'type') checked against cls's parameters; returns the
    full parameter set with defaults filled in."""
    params = {p.name: p for p in params_of(cls)}
    unknown = [k for k in given if k not in params]
    if unknown:
        import difflib

        k = unknown[0]
        close = difflib.get_close_matches(k, list(params), n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        known = ", ".join(params) or "none"
        raise RecipeError(f"{where}: unknown key {k!r}{hint} (keys: {known})")
    out = {}
    for name, p in params.items():
        if name in given and is_placeholder(given[name]):
            out[name] = given[name]  # an input not there yet (validation only): checked when run
        elif name in given:
            out[name] = check(given[name], p.annotation, f"{where}.{name}")
        elif p.required:
            raise RecipeError(f"{where}: missing required key {name!r} ({p.describe()})")
        else:
            out[name] = p.default
    return out
