"""Reading vehicle (and, later, scenario and mission) files into validated models.

Every failure becomes one :class:`~bauv_cli.config.errors.InputError` naming the file, the
dotted field path and the problem; nothing here prints or exits.
"""

from __future__ import annotations

import difflib
import re
import stat
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, TypeVar, Union, get_args, get_origin

import yaml
from pydantic import BaseModel, ValidationError

from bauv_cli.config.errors import InputError
from bauv_cli.config.mission import Mission
from bauv_cli.config.scenario import Scenario
from bauv_cli.config.schema import Vehicle

ModelT = TypeVar("ModelT", bound=BaseModel)

#: Name of the built-in vehicle file inside the package (``configs/bauv.yaml`` links to it).
BUILTIN_VEHICLE = "bauv.yaml"


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading ``1e6`` and ``2.5E-3`` as numbers (as YAML 1.2 does).

    YAML 1.1, which PyYAML implements, needs a dot in a float (``1.0e6``) and reads ``1e6`` as
    a string, which the schemas would then refuse.
    """


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def builtin_vehicle_path() -> Path:
    """Path of the paper's vehicle shipped inside the package."""
    return Path(str(resources.files("bauv_cli") / "data" / BUILTIN_VEHICLE))


def _builtin_files(kind: str) -> dict[str, Path]:
    folder = resources.files("bauv_cli") / "data" / kind
    return {
        Path(entry.name).stem: Path(str(entry))
        for entry in sorted(folder.iterdir(), key=lambda e: e.name)
        if entry.name.endswith(".yaml")
    }


def builtin_scenarios() -> dict[str, Path]:
    """The scenarios shipped inside the package (``scenarios/`` of a checkout links to them)."""
    return _builtin_files("scenarios")


def builtin_missions() -> dict[str, Path]:
    """The missions shipped inside the package (``missions/`` of a checkout links to them)."""
    return _builtin_files("missions")


def _resolve_builtin(path: str | Path, kind: str) -> Path:
    path = Path(path)
    if path.exists():
        return path
    builtin = _builtin_files(kind)
    name = path.stem if path.suffix in (".yaml", ".yml") else path.name
    names_builtin = path.parent == Path(".") or path.parent == Path(kind)
    if name in builtin and names_builtin and not path.is_absolute():
        return builtin[name]
    return path


def resolve_scenario_file(path: str | Path) -> Path:
    """``path`` itself, or the built-in scenario it names when no such file exists.

    A bare name (``sideways``, ``sideways.yaml``) or the checkout's relative path
    ``scenarios/sideways.yaml`` runs the shipped scenario from any directory; an existing file
    always wins, and any other missing path stays missing (no silent substitution).
    """
    return _resolve_builtin(path, "scenarios")


def resolve_mission_file(path: str | Path) -> Path:
    """``path`` itself, or the built-in mission it names (as :func:`resolve_scenario_file`)."""
    return _resolve_builtin(path, "missions")


def resolve_any_file(path: str | Path) -> Path:
    """A file, else the built-in scenario or mission it names (scenarios first)."""
    resolved = resolve_scenario_file(path)
    return resolved if resolved.exists() else resolve_mission_file(path)


def missing_scenario_error(path: str | Path) -> InputError:
    """The error for a scenario that is neither a file nor a built-in name."""
    names = ", ".join(sorted(builtin_scenarios()))
    return InputError(path, "", f"file does not exist (built-in scenarios: {names})")


def missing_mission_error(path: str | Path) -> InputError:
    """The error for a mission that is neither a file nor a built-in name."""
    names = ", ".join(sorted(builtin_missions()))
    return InputError(path, "", f"file does not exist (built-in missions: {names})")


#: Largest input file read [bytes]: every bauv file is a few kB; a 1000-waypoint mission is
#: about 40 kB.
MAX_FILE_BYTES = 1 << 20
#: Deepest nesting of mappings and lists in an input file (bauv's own files nest 3 deep).
MAX_NESTING = 32


def _check_regular_file(path: Path) -> None:
    """Refuse, before opening it, what is not a regular file of a sane size.

    A FIFO would block the read, a device (``/dev/zero``) never ends, and a huge file costs
    memory and minutes before its first error.
    """
    info = path.stat()  # FileNotFoundError, NotADirectoryError: handled by the caller
    if stat.S_ISDIR(info.st_mode):
        raise IsADirectoryError(path)
    if not stat.S_ISREG(info.st_mode):
        raise InputError(path, "", "not a regular file (a pipe, a device or a socket)")
    if info.st_size > MAX_FILE_BYTES:
        raise InputError(
            path, "", f"{info.st_size} bytes is more than the {MAX_FILE_BYTES} bytes an input file may have"
        )


def read_yaml_mapping(path: str | Path) -> dict[str, Any]:
    """Read a YAML file whose top level must be a mapping.

    Raises
    ------
    InputError
        The file is missing, unreadable, empty, not YAML, or not a mapping.
    """
    path = Path(path)
    try:
        _check_regular_file(path)
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(path, "", "file does not exist") from None
    except NotADirectoryError:
        raise InputError(path, "", "file does not exist (a parent is a file)") from None
    except IsADirectoryError:
        raise InputError(path, "", "is a directory, not a file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(path, "", f"cannot be read ({exc.__class__.__name__})") from None
    try:
        data = _load_checked(path, text)
    except RecursionError:
        raise InputError(path, "", f"nested deeper than {MAX_NESTING} levels") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid syntax"
        raise InputError(path, "", f"malformed YAML{where}: {problem}") from None
    if data is None:
        raise InputError(path, "", "file is empty")
    if not isinstance(data, dict):
        raise InputError(path, "", f"expected a mapping of sections, got {type(data).__name__}")
    return data


def _load_checked(path: Path, text: str) -> Any:
    """Parse ``text`` once: compose the node tree, refuse duplicate keys, then construct it."""
    loader = _Loader(text)  # a SafeLoader subclass: safe
    try:
        node = loader.get_single_node()
        _refuse_duplicate_keys(path, node)
        return None if node is None else loader.construct_document(node)
    finally:
        loader.dispose()


def _refuse_duplicate_keys(
    path: Path, node: yaml.Node | None, where: str = "", seen_nodes: set[int] | None = None,
    depth: int = 0,
) -> None:  # fmt: skip
    """Refuse a mapping that repeats a key (PyYAML would silently keep the last value).

    Each node is checked once, so aliases (even recursive ones) cost nothing more; nesting
    deeper than :data:`MAX_NESTING` is refused.
    """
    seen_nodes = set() if seen_nodes is None else seen_nodes
    if node is None or id(node) in seen_nodes:
        return
    if depth > MAX_NESTING:
        raise InputError(path, where, f"nested deeper than {MAX_NESTING} levels")
    seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            key = str(key_node.value)
            field = f"{where}.{key}" if where else key
            if key in seen:
                line = key_node.start_mark.line + 1
                raise InputError(path, field, f"duplicate key (again at line {line})")
            seen.add(key)
            _refuse_duplicate_keys(path, value_node, field, seen_nodes, depth + 1)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            field = f"{where}.{index}" if where else str(index)
            _refuse_duplicate_keys(path, item, field, seen_nodes, depth + 1)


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


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Load and validate a vehicle file; ``None`` loads the built-in paper vehicle."""
    path = builtin_vehicle_path() if path is None else Path(path)
    return validate_mapping(Vehicle, read_yaml_mapping(path), path)


def load_scenario(path: str | Path) -> Scenario:
    """Load and validate a scenario file (raises :class:`InputError`)."""
    path = Path(path)
    return validate_mapping(Scenario, read_yaml_mapping(path), path)


def load_mission(path: str | Path) -> Mission:
    """Load and validate a mission file (raises :class:`InputError`)."""
    path = Path(path)
    return validate_mapping(Mission, read_yaml_mapping(path), path)


def scenario_vehicle_path(scenario: Scenario | Mission, scenario_path: str | Path) -> Path | None:
    """The scenario's vehicle file resolved against the scenario's folder (None: built-in)."""
    if scenario.vehicle is None:
        return None
    resolved = (Path(scenario_path).parent / scenario.vehicle).resolve()
    if resolved.is_dir():
        raise InputError(scenario_path, "vehicle", f"{resolved} is a directory, not a vehicle file")
    if not resolved.is_file():
        raise InputError(scenario_path, "vehicle", f"vehicle file {resolved} does not exist")
    return resolved
