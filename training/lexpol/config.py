"""Typed configs as YAML files: a dataclass gives the documented defaults, a file overrides them."""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path
from typing import Any, TypeVar

import yaml

__all__ = ["config_to_yaml", "load_config"]

C = TypeVar("C")


def load_config(cls: type[C], path: str | Path | None = None, **overrides: Any) -> C:
    """Build ``cls`` from its defaults, then the YAML file at ``path``, then ``overrides``.

    Unknown keys are refused with a message naming them and the known ones.
    """
    values: dict[str, Any] = {}
    if path is not None:
        loaded = yaml.safe_load(Path(path).read_text()) or {}
        if not isinstance(loaded, dict):
            raise ValueError(f"config {path} must be a mapping of option: value")
        values.update(loaded)
    values.update({k: v for k, v in overrides.items() if v is not None})
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(values) - set(fields))
    if unknown:
        raise ValueError(f"unknown option(s) {unknown} for {cls.__name__}; known: {sorted(fields)}")
    hints = typing.get_type_hints(cls)
    for name, value in values.items():
        if isinstance(value, list) and "tuple" in str(hints[name]):
            values[name] = tuple(value)
    return cls(**values)


def config_to_yaml(config: Any) -> str:
    """The config as YAML, each option preceded by its one-line doc (from the class source)."""
    docs = _field_docs(type(config))
    lines = [f"# {type(config).__name__}"]
    for f in dataclasses.fields(config):
        value = getattr(config, f.name)
        if isinstance(value, tuple):
            value = list(value)
        if f.name in docs:
            lines.append(f"# {docs[f.name]}")
        lines.append(f"{f.name}: {json.dumps(value)}")  # JSON values are valid YAML
    return "\n".join(lines) + "\n"


def _field_docs(cls: type) -> dict[str, str]:
    """Field docstrings: the string literal on the line after each field."""
    import ast
    import inspect
    import textwrap

    tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    body = tree.body[0].body  # type: ignore[attr-defined]
    docs = {}
    for node, nxt in zip(body, body[1:], strict=False):
        if (isinstance(node, ast.AnnAssign) and isinstance(nxt, ast.Expr)
                and isinstance(nxt.value, ast.Constant) and isinstance(nxt.value.value, str)):
            docs[node.target.id] = " ".join(nxt.value.value.split())  # type: ignore[attr-defined]
    return docs
