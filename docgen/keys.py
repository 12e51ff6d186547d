"""Keys of the scenario and aircraft files (pydantic models) and of the agent config (a dataclass).

Descriptions live in the code: a pydantic ``Field(description=...)`` or, the convention of the scenario schema
and ``AgentConfig``, the string literal written right under an attribute (an attribute docstring).
"""

from __future__ import annotations

import ast
import dataclasses
import inspect
import json
import textwrap
import types
import typing
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union

import annotated_types
from pydantic import AfterValidator, BaseModel, BeforeValidator
from pydantic.fields import FieldInfo
from pydantic_core import PydanticUndefined


@dataclass(frozen=True)
class Key:
    """One documented key: its dotted path, type, default, allowed values and description."""

    path: str
    type: str
    default: str
    allowed: str
    description: str


def attribute_docs(cls: type) -> dict[str, str]:
    """The docstrings written under the annotated attributes of ``cls`` and its bases (name -> text)."""
    docs: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if klass.__module__.split(".")[0] in ("builtins", "pydantic", "typing"):
            continue
        try:
            body = ast.parse(textwrap.dedent(inspect.getsource(klass))).body[0].body
        except (OSError, TypeError):
            continue
        for node, after in zip(body, body[1:]):
            if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and isinstance(after, ast.Expr)
                    and isinstance(after.value, ast.Constant) and isinstance(after.value.value, str)):
                docs[node.target.id] = " ".join(inspect.cleandoc(after.value.value).split())
    return docs


_BOUNDS = ((annotated_types.Ge, "ge", ">="), (annotated_types.Gt, "gt", ">"), (annotated_types.Le, "le", "<="),
           (annotated_types.Lt, "lt", "<"), (annotated_types.MinLen, "min_length", "length >="),
           (annotated_types.MaxLen, "max_length", "length <="))


def _number(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _bound_values(metadata: list[Any]) -> dict[str, list[Any]]:
    """Every bound in ``metadata`` (annotated_types constraints, nested FieldInfo) by its sign."""
    found: dict[str, list[Any]] = {}
    for item in metadata:
        if isinstance(item, FieldInfo):
            for sign, values in _bound_values(item.metadata).items():
                found.setdefault(sign, []).extend(values)
        for kind, attr, sign in _BOUNDS:
            if isinstance(item, kind):
                found.setdefault(sign, []).append(getattr(item, attr))
    return found


def bounds(metadata: list[Any]) -> list[str]:
    """The bounds in ``metadata`` as ``>= 0``-style texts; of two bounds of one sign (a type's and a field's)
    the tighter one."""
    tighter = {">=": max, ">": max, "length >=": max}
    return [f"{sign} {_number(tighter.get(sign, min)(values))}" for sign, values in _bound_values(metadata).items()]


def _validator_notes(metadata: list[Any]) -> list[str]:
    """A text pattern, and what a BeforeValidator or AfterValidator adds (the first line of its function's
    docstring)."""
    notes = [f"pattern `{item.pattern}`" for item in metadata if isinstance(getattr(item, "pattern", None), str)]
    for item in metadata:
        if isinstance(item, (BeforeValidator, AfterValidator)) and item.func.__doc__:
            notes.append(item.func.__doc__.strip().splitlines()[0].rstrip("."))
    return notes


def _split(annotation: Any) -> tuple[Any, list[Any]]:
    """``Annotated[T, m...]`` -> (T, [m...]); anything else -> (annotation, [])."""
    if typing.get_origin(annotation) is Annotated:
        base, *extra = typing.get_args(annotation)
        inner, more = _split(base)
        return inner, more + extra
    return annotation, []


_NAMES = {float: "number", int: "integer", bool: "true / false", str: "text", type(None): "null"}


def describe(annotation: Any, metadata: list[Any]) -> tuple[str, str]:
    """(type, allowed values) of one annotation with its field metadata."""
    base, extra = _split(annotation)
    metadata = list(metadata) + extra
    notes = _validator_notes(metadata)
    origin, args = typing.get_origin(base), typing.get_args(base)
    if origin is Literal:
        kind, allowed = "choice", [" | ".join(f"`{a}`" for a in args)]
    elif origin is tuple:
        parts = [describe(a, []) for a in args if a is not Ellipsis]
        if args and args[-1] is Ellipsis:
            kind = f"list of {parts[0][0]}"
        else:
            kind = f"[{', '.join(p[0] for p in parts)}]"
        element = sorted({p[1] for p in parts if p[1]})
        allowed = [f"each {e}" for e in element] + bounds(metadata)
    elif origin is list:
        inner = describe(args[0], [])
        element = inner[1] if inner[1].startswith("each") else f"each {inner[1]}"
        kind, allowed = f"list of {inner[0]}", bounds(metadata) + ([element] if inner[1] else [])
    elif origin in (Union, types.UnionType):
        variants = [a for a in args if a is not type(None)]
        if all(isinstance(v, type) and issubclass(v, BaseModel) for v in variants) and len(variants) > 1:
            kind, allowed = "section", ["kind: " + " | ".join(f"`{_kind(v)}`" for v in variants)]
        else:
            inner = describe(variants[0], metadata)
            kind, allowed = inner[0] + (" or null" if type(None) in args else ""), [inner[1]] if inner[1] else []
    elif isinstance(base, type) and issubclass(base, BaseModel):
        kind, allowed = "section", []
    else:
        kind, allowed = _NAMES.get(base, getattr(base, "__name__", str(base))), bounds(metadata)
    return kind, "; ".join([a for a in allowed if a] + notes)


def _text(value: Any) -> str:
    if isinstance(value, BaseModel):
        value = value.model_dump(mode="json", exclude_defaults=True) or "(the section's defaults)"
        if isinstance(value, str):
            return value
    if isinstance(value, tuple):
        value = list(value)
    return f"`{json.dumps(value)}`"


def _default(field: FieldInfo) -> str:
    if field.default is PydanticUndefined and field.default_factory is None:
        return "required"
    return _text(field.get_default(call_default_factory=True))


def model_keys(model: type[BaseModel], prefix: str = "") -> list[Key]:
    """Every key of ``model`` and of its sections, depth first, with dotted paths."""
    docs = attribute_docs(model)
    keys = []
    for name, field in model.model_fields.items():
        path = f"{prefix}{name}"
        kind, allowed = describe(field.annotation, field.metadata)
        sections = _sections(field.annotation)
        description = field.description or docs.get(name) or (_class_doc(sections[0]) if len(sections) == 1 else "")
        keys.append(Key(path, kind, _default(field), allowed, description))
        for sub in sections:
            label = path if len(sections) == 1 else f"{path}[kind={_kind(sub)}]"
            keys += model_keys(sub, f"{label}.")
    return keys


def _class_doc(model: type) -> str:
    """The first paragraph of a section's own class docstring ("" without one)."""
    doc = model.__dict__.get("__doc__") or ""
    return " ".join(inspect.cleandoc(doc).split("\n\n")[0].split())


def _kind(variant: type[BaseModel]) -> str:
    """The ``kind`` value that selects one variant of a discriminated union."""
    return typing.get_args(variant.model_fields["kind"].annotation)[0]


def _sections(annotation: Any) -> list[type[BaseModel]]:
    """The models a field's value is (one, or the variants of a union)."""
    base, _ = _split(annotation)
    candidates = typing.get_args(base) if typing.get_origin(base) in (Union, types.UnionType) else (base,)
    return [c for c in (_split(c)[0] for c in candidates) if isinstance(c, type) and issubclass(c, BaseModel)]


def dataclass_keys(cls: type, ranges: dict[str, str], allowed_extra: dict[str, str] | None = None) -> list[Key]:
    """Every field of the dataclass ``cls``: type from its hints, allowed values from ``Literal`` hints and
    ``ranges`` (field -> text), description from its attribute docstring."""
    docs, hints = attribute_docs(cls), typing.get_type_hints(cls, include_extras=True)
    keys = []
    for field in dataclasses.fields(cls):
        kind, allowed = describe(hints[field.name], [])
        allowed = "; ".join(a for a in (allowed, ranges.get(field.name, ""), (allowed_extra or {}).get(field.name, ""))
                            if a)
        keys.append(Key(field.name, kind, _text(field.default), allowed,
                        field.metadata.get("description") or docs.get(field.name, "")))
    return keys
