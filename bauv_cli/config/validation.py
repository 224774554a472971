"""Validate a file's data against its schema; pydantic's errors as one-line :class:`InputError` problems.

No file reading here (that is :mod:`bauv_cli.config.loading`): what validates data in memory,
such as the overrides of :mod:`bauv_cli.config.overrides`, needs no YAML.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Sequence
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, TypeVar, Union, get_args, get_origin

from pydantic import BaseModel, ValidationError

from bauv_cli.config.errors import InputError

ModelT = TypeVar("ModelT", bound=BaseModel)


def _dotted(loc: tuple[int | str, ...]) -> str:
    return ".".join(str(part) for part in loc)


#: Pydantic's names of union members in error locations (no schema field is named so).
_UNION_TAG = re.compile(r"^(int|float|str|bool|none|(literal|tuple|list|dict|set)\[.*\])$")

#: Keys that moved between releases: an old file gets told where they went.
MOVED_KEYS = {
    ("fin", "mass"): "mechanism.moving_mass",
    ("fin", "com_distance"): "mechanism.moving_com_distance",
    ("fin", "inertia"): "mechanism.moving_inertia",
}


def _field_path(loc: tuple[int | str, ...], data: Any) -> tuple[int | str, ...]:
    """The location of an error in the input, without pydantic's tags.

    Pydantic inserts the member of a union it tried (``int``, ``literal['nose', ...]``,
    ``tuple[float, float]``) and validator names into the location; a part that does not
    address the input (a key of a mapping, an index of a list) is such a tag and is dropped.
    """
    path: list[int | str] = []
    node = data
    for part in loc:
        if str(part).startswith("function-"):
            continue
        if isinstance(node, dict):
            if isinstance(part, str) and part not in node and _UNION_TAG.match(part):
                continue  # a union member, not a missing field
            path.append(part)
            node = node.get(part)
        elif isinstance(node, list | tuple) and isinstance(part, int):
            path.append(part)
            node = node[part] if 0 <= part < len(node) else None
        # anything else is a tag: the node is a scalar or the part is not an index
    return tuple(path)


def _step_type(annotation: Any, part: int | str) -> list[Any]:
    """The types that may sit at ``part`` of a value of type ``annotation``."""
    origin, args = get_origin(annotation), get_args(annotation)
    if origin is Annotated:
        return _step_type(args[0], part)
    if origin is Union or origin is UnionType:
        return [found for member in args for found in _step_type(member, part)]
    if isinstance(part, int) and origin in (list, tuple, set, frozenset, Sequence):
        return [arg for arg in args if arg is not Ellipsis]
    if isinstance(part, str) and origin is dict and len(args) == 2:
        return [args[1]]
    if isinstance(part, str) and isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [
            info.annotation for name, info in annotation.model_fields.items() if part in (name, info.alias)
        ]
    return []


def _known_keys(model: type[BaseModel] | None, where: tuple[int | str, ...]) -> list[str]:
    """The keys that the schema allows in the mapping at ``where`` (none when it cannot tell)."""
    types: list[Any] = [model] if model is not None else []
    for part in where:
        types = [found for annotation in types for found in _step_type(annotation, part)]
    keys: set[str] = set()
    for annotation in types:
        members = get_args(annotation) if get_origin(annotation) in (Union, UnionType) else (annotation,)
        for member in members:
            if isinstance(member, type) and issubclass(member, BaseModel):
                keys.update(info.alias or name for name, info in member.model_fields.items())
    return sorted(keys)


def _unknown_key_message(loc: tuple[int | str, ...], model: type[BaseModel] | None) -> str:
    """What to say of a key the schema does not have: where it went, or the closest known key."""
    moved = MOVED_KEYS.get(tuple(str(part) for part in loc[-2:]))
    if moved:
        return f"unknown key: it is now {moved}"
    close = difflib.get_close_matches(str(loc[-1]), _known_keys(model, loc[:-1]), n=1) if loc else []
    hint = f"; did you mean {close[0]}?" if close else ""
    return f"unknown key (not part of the schema){hint}"


def _problem(error: Any, data: Any, model: type[BaseModel] | None) -> tuple[tuple[int | str, ...], str]:
    """The location in the input and the message of one pydantic error."""
    loc = _field_path(error["loc"], data)
    message = str(error["msg"])
    kind = error["type"]
    if message.startswith("Value error, "):
        message = message[len("Value error, ") :]
        head, sep, rest = message.partition(": ")
        if sep and head and " " not in head:
            parts = head.split(".")
            # a cross-check may name a field of a sibling section (mass.cg from the root)
            loc = (*loc, *parts) if not loc or parts[0] != loc[0] else tuple(parts)
            message = rest
    elif kind == "extra_forbidden":
        message = _unknown_key_message(loc, model)
    elif kind == "missing":
        message = "required field is missing"
    return loc, message


def input_error_from_validation(
    path: str | Path | None, exc: ValidationError, data: Any, model: type[BaseModel] | None = None
) -> InputError:
    """Turn a pydantic ``ValidationError`` into one :class:`InputError` holding every problem.

    ``data`` is what was validated: union tags and validator names are removed from the
    location (:func:`_field_path`), and the problems are counted once per field (a list
    that fails because an item fails is not a second problem). Messages from cross-field
    validators that start with ``"field: "`` or ``"section.field: "`` name that field; they
    are appended to the location of the model that raised them. An unknown key is told the
    closest key that ``model`` allows there. The error's message is the first problem's, with
    how many more there are; ``problems`` lists them all.
    """
    errors = exc.errors(include_url=False)
    locations = {_field_path(e["loc"], data) for e in errors}
    problems: dict[tuple[int | str, ...], str] = {}
    for error in errors:
        raw = _field_path(error["loc"], data)
        # a location that is a proper prefix of another only repeats that one's failure
        if any(len(other) > len(raw) and other[: len(raw)] == raw for other in locations):
            continue
        loc, message = _problem(error, data, model)
        problems.setdefault(loc, message)
    if not problems:  # pragma: no cover - pydantic always names at least one location
        problems[()] = str(errors[0]["msg"])
    (loc, message), count = next(iter(problems.items())), len(problems)
    if count > 1:
        message += f" (and {count - 1} more problem{'s' if count > 2 else ''})"
    listed = [(_dotted(where), text) for where, text in problems.items()] if count > 1 else []
    return InputError(path, _dotted(loc), message, listed)


def validate_mapping(model: type[ModelT], data: dict[str, Any], path: str | Path | None) -> ModelT:
    """Validate ``data`` against ``model``, raising :class:`InputError` on failure."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise input_error_from_validation(path, exc, data, model) from None
