"""Overrides: dotted paths into a file's schema, applied to its data, the whole file re-validated.

The one way bauv changes a validated model: :func:`replaced` (``replaced(vehicle,
{"fin.span": 0.07})``) for calibration, ``--law``, scripts and tests, and the axis paths of a
campaign (:func:`check_path`, :func:`validated`). Nothing is copied past validation
(``model_copy(update=...)`` would skip the cross-field checks).

A path is ``ROOT.field.field...`` with ROOT ``vehicle`` or the base's kind (``mission`` or
``scenario``); a part that is a number indexes a list (``mission.initial_state.attitude_deg.2``
is the start heading). The check walks the schema's field annotations, so any field of any
section (including sections added later) can be varied without a list of names here. A value
is applied to the base file's data (:func:`apply_overrides`) and the whole file re-validated
by its schema, so a refused value gets the schema's own message.
"""

from __future__ import annotations

import types
import typing
from collections.abc import Mapping, Sequence
from typing import Any, TypeVar, Union, get_args, get_origin

from pydantic import BaseModel

from bauv_cli.config.errors import InputError
from bauv_cli.config.validation import validate_mapping

ModelT = TypeVar("ModelT", bound=BaseModel)

#: A parsed path: the root, then field names and list indexes.
Parts = tuple[str | int, ...]
#: The roots of a campaign's plan paths (a plan's own vehicle file is fixed there).
PLAN_ROOTS = ("mission", "scenario")
#: Plan fields that cannot be varied, and what to do instead.
FIXED_FIELDS = {
    "vehicle": "the plan's vehicle file is fixed: set base.vehicle, or vary vehicle.* fields",
}


class PathError(ValueError):
    """An axis path that does not name a field of the schemas."""


def parse_path(path: str) -> Parts:
    """``"mission.waypoints.0.1"`` -> ``("mission", "waypoints", 0, 1)``."""
    parts: list[str | int] = []
    for part in path.split("."):
        if not part:
            raise PathError("empty part in the path (two dots, or a dot at an end)")
        parts.append(int(part) if part.isdigit() else part)
    return tuple(parts)


def _members(annotation: Any) -> list[Any]:
    """The types a field may hold: Annotated and None stripped, unions split."""
    origin = get_origin(annotation)
    if origin is typing.Annotated:
        return _members(get_args(annotation)[0])
    if origin is Union or origin is types.UnionType:
        found: list[Any] = []
        for arg in get_args(annotation):
            found.extend(_members(arg))
        return found
    return [] if annotation is type(None) else [annotation]


def _model_of(member: Any) -> type[BaseModel] | None:
    return member if isinstance(member, type) and issubclass(member, BaseModel) else None


def _child(member: Any, part: str | int) -> Any:
    """The annotation one part below ``member``, or None when ``part`` does not address it."""
    model = _model_of(member)
    if model is not None:
        field = model.model_fields.get(part) if isinstance(part, str) else None
        return None if field is None else field.annotation
    origin = get_origin(member)
    if origin in (tuple, list) and isinstance(part, int):
        args = get_args(member)
        if origin is list or (len(args) == 2 and args[1] is Ellipsis):
            return args[0] if args else Any
        return args[part] if part < len(args) else None
    if origin in (dict, Mapping) and isinstance(part, str):
        args = get_args(member)
        return args[1] if len(args) == 2 else Any
    return None


def _known(annotation: Any) -> str:
    """What may follow a path that stopped here (for the error message)."""
    for member in _members(annotation):
        model = _model_of(member)
        if model is not None:
            return "fields: " + ", ".join(model.model_fields)
        if get_origin(member) in (tuple, list):
            args = get_args(member)
            if (len(args) == 2 and args[1] is Ellipsis) or get_origin(member) is list:
                return "a list: an index 0, 1, ..."
            return f"a list of {len(args)}: an index 0 to {len(args) - 1}"
    return "a value: nothing below it"


def check_path(parts: Parts, schemas: Mapping[str, type[BaseModel]]) -> None:
    """Refuse a path that names no field of ``schemas`` (root name -> file schema).

    Raises
    ------
    PathError
        Naming the first part that does not fit, and what could stand there.
    """
    root = parts[0]
    if root not in schemas:
        raise PathError(f"a path starts with {' or '.join(f'{name}.' for name in schemas)}")
    if len(parts) < 2:
        raise PathError(f"names the whole {root} file, not a field of it")
    if root in PLAN_ROOTS and parts[1] in FIXED_FIELDS:
        raise PathError(FIXED_FIELDS[str(parts[1])])
    annotation: Any = schemas[str(root)]
    for depth, part in enumerate(parts[1:], start=1):
        below = [_child(member, part) for member in _members(annotation)]
        below = [b for b in below if b is not None]
        if not below:
            where = ".".join(str(p) for p in parts[:depth])
            raise PathError(f"{part!r} is not part of {where} ({_known(annotation)})")
        annotation = below[0] if len(below) == 1 else Union[tuple(below)]  # noqa: UP007


def _copy_container(node: Any) -> Any:
    if isinstance(node, Mapping):
        return dict(node)
    if isinstance(node, list | tuple):
        return list(node)
    return {}  # an absent (None) section: the value creates it


def apply_overrides(data: Mapping[str, Any], overrides: Sequence[tuple[Parts, Any]]) -> dict[str, Any]:
    """A copy of a file's data with each (parts below the root, value) set; ``data`` is unchanged.

    Only the containers on the paths are copied. An index past the end of a list is an error:
    a campaign varies what the base has, it does not add items.

    Raises
    ------
    PathError
        An index past the end of the base's list.
    """
    result: dict[str, Any] = dict(data)
    for parts, value in overrides:
        node: Any = result
        for depth, part in enumerate(parts):
            last = depth == len(parts) - 1
            if isinstance(node, list) and (not isinstance(part, int) or part >= len(node)):
                where = ".".join(str(p) for p in parts[:depth])
                raise PathError(f"{where} has {len(node)} items: no index {part}")
            if last:
                node[part] = list(value) if isinstance(value, tuple) else value
            else:
                child = node[part] if isinstance(node, list) else node.get(part)
                node[part] = _copy_container(child)
                node = node[part]
    return result


def validated(
    schema: type[BaseModel], data: Mapping[str, Any], overrides: Sequence[tuple[Parts, Any]], file: str | None
) -> BaseModel:
    """``data`` with the overrides applied, validated by ``schema`` (raises :class:`InputError`)."""
    try:
        changed = apply_overrides(data, overrides)
    except PathError as exc:
        raise InputError(file, "", str(exc)) from None
    return validate_mapping(schema, changed, file)


def replaced(model: ModelT, changes: Mapping[str, Any], file: str | None = None) -> ModelT:
    """A copy of ``model`` with the fields at dotted paths set, the whole model re-validated.

    Parameters
    ----------
    model
        A validated file model (a ``Vehicle``, ``Mission``, ``Scenario`` ...).
    changes
        Dotted path below the model's root (``"fin.span"``, ``"guidance.law"``,
        ``"initial_state.attitude_deg.2"``) -> value, in the file's units.
    file
        The file the model came from, named by an error (None: the model alone).

    Returns
    -------
    The new model; ``model`` is unchanged.

    Raises
    ------
    InputError
        A path that names no field of the schema, or a value the schema (or a cross-field
        check) refuses, with the schema's own message.

    Examples
    --------
    >>> from bauv_cli.config.loading import load_vehicle
    >>> replaced(load_vehicle(), {"fin.span": 0.08}).fin.span
    0.08
    """
    schema = type(model)
    root = "model"
    overrides: list[tuple[Parts, Any]] = []
    for path, value in changes.items():
        try:
            parts = parse_path(f"{root}.{path}")
            check_path(parts, {root: schema})
        except PathError as exc:
            raise InputError(file, path, str(exc)) from None
        overrides.append((parts[1:], value))
    return validated(schema, model.model_dump(), overrides, file)  # type: ignore[return-value]
