"""Reading a result directory back: its summary, its checked time series, the fields drawn.

``bauv plot`` draws from the result files alone, never from the simulator: this module reads
a mission or open-loop directory (``summary.json`` and ``trajectory.csv``) or a sweep
directory (``sweep.json`` and ``sweep.csv``), checks the set with :func:`read_json` (the
summary's checksums of its members), and takes out every field and column a figure needs,
so that a damaged, incomplete or altered directory is refused as bad input
(:class:`~bauv_cli.config.errors.InputError`) before anything is drawn.

It imports only the file helpers and the configuration's error type: the figures layer above
reads results through it without reaching the physics.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bauv_cli.config.errors import InputError
from bauv_cli.io.files import read_json

#: Columns every swimming run's trajectory.csv has (interface contract).
SWIM_COLUMNS = ("t", "x", "y", "z", "phi", "theta", "psi", "beta", "F_X", "F_Y", "F_Z", "K", "M", "N")
#: Columns a mission's trajectory.csv adds.
MISSION_COLUMNS = (*SWIM_COLUMNS, "waypoint", "psi_d", "heading_error", "E_d")
#: Columns of sweep.csv that the figures draw.
SWEEP_COLUMNS = ("t", "beta", "F_X", "F_Y", "F_Z", "K", "M", "N")

Point = tuple[float, float, float]


@dataclass(frozen=True)
class LegRow:
    """One leg of a mission's leg table, as its summary gives it (SI, efficiency in %)."""

    index: int
    start: Point
    target: Point
    ideal_distance: float
    real_distance: float | None
    efficiency: float | None
    accuracy: float | None
    arrival_time: float | None
    reached: bool
    accuracy_at_switch: float | None = None


@dataclass(frozen=True)
class MissionFields:
    """What the mission figures draw from ``summary.json`` besides the series."""

    start: Point
    waypoints: tuple[Point, ...]
    radius: float
    legs: tuple[LegRow, ...]
    completed: bool
    average_efficiency: float | None
    average_accuracy: float | None


@dataclass(frozen=True)
class SweepStep:
    """One step of the staircase (``sweep.json`` segment): its case, frequency, span, means."""

    case: int
    case_name: str
    frequency: float
    t_start: float
    t_end: float
    mean: dict[str, float]


@dataclass(frozen=True)
class SweepFields:
    """What the sweep figures draw from ``sweep.json`` besides the series."""

    mode: str
    speed: float
    controller: str
    steps: tuple[SweepStep, ...]


@dataclass(frozen=True)
class CampaignPoint:
    """One point (or bin) of a campaign axis: its value, runs, success rate, mean metric."""

    label: str
    value: float | None
    runs: int
    success_rate: float | None
    success_ci: tuple[float, float] | None
    mean: float | None
    mean_ci: tuple[float, float] | None


@dataclass(frozen=True)
class CampaignMap:
    """Success rate and mean metric over the grid of two axes (rows: y, columns: x)."""

    x: str
    y: str
    x_labels: tuple[str, ...]
    y_labels: tuple[str, ...]
    success_rate: np.ndarray
    mean: np.ndarray


@dataclass(frozen=True)
class CampaignFields:
    """What a campaign's figures need of ``campaign.json``: its kind, metric, axes and maps."""

    run_kind: str
    metric: str
    axes: dict[str, tuple[CampaignPoint, ...]]
    maps: tuple[CampaignMap, ...]
    counts: dict[str, int]


@dataclass(frozen=True)
class ResultSet:
    """A result directory read back for drawing.

    ``kind`` is ``"mission"``, ``"openloop"`` or ``"sweep"``; ``name`` the run's name (the
    directory's name for a sweep, whose document has none); ``series`` the checked columns of
    the time series by name; ``mission`` or ``sweep`` the summary's fields of that kind.
    """

    kind: str
    name: str
    directory: Path
    series: dict[str, np.ndarray]
    mission: MissionFields | None = None
    sweep: SweepFields | None = None
    campaign: CampaignFields | None = None


def _lookup(document: Mapping[str, Any], path: str) -> Any:
    node: Any = document
    for key in path.split("."):
        if isinstance(node, Mapping) and key in node:
            node = node[key]
        elif isinstance(node, list) and key.isdigit() and int(key) < len(node):
            node = node[int(key)]
        else:
            return None
    return node


class _Fields:
    """Typed access to a summary's fields; a wrong one is an :class:`InputError` naming it."""

    def __init__(self, file: Path, document: Mapping[str, Any]) -> None:
        self.file = file
        self.document = document

    def _refuse(self, path: str, what: str) -> InputError:
        return InputError(self.file, path, f"missing or not {what} (an altered result file?)")

    def number(self, path: str, optional: bool = False) -> float | None:
        value = _lookup(self.document, path)
        if value is None and optional:
            return None
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self._refuse(path, "a finite number")
        return float(value)

    def real(self, path: str) -> float:
        value = self.number(path)
        assert value is not None
        return value

    def text(self, path: str) -> str:
        value = _lookup(self.document, path)
        if not isinstance(value, str):
            raise self._refuse(path, "text")
        return value

    def flag(self, path: str) -> bool:
        value = _lookup(self.document, path)
        if not isinstance(value, bool):
            raise self._refuse(path, "true or false")
        return value

    def items(self, path: str) -> list[Any]:
        value = _lookup(self.document, path)
        if not isinstance(value, list) or not value:
            raise self._refuse(path, "a non-empty list")
        return value

    def point(self, path: str) -> Point:
        value = _lookup(self.document, path)
        if not isinstance(value, list) or len(value) != 3:
            raise self._refuse(path, "a point [x, y, z]")
        x, y, z = (self.real(f"{path}.{k}") for k in range(3))
        return (x, y, z)


def read_series(path: Path, required: Sequence[str]) -> dict[str, np.ndarray]:
    """The ``required`` columns of a bauv CSV time series, checked.

    Raises
    ------
    InputError
        The file cannot be read, lacks a column, has fewer than two rows, or holds a value
        that is not a finite number.
    """
    try:
        with open(path, encoding="utf-8") as handle:
            header = handle.readline().strip().split(",")
            missing = [name for name in required if name not in header]
            if missing:
                raise InputError(path, "", f"no column {', '.join(missing)} (not a bauv time series)")
            columns = [header.index(name) for name in required]
            table = np.loadtxt(handle, delimiter=",", usecols=columns, ndmin=2)
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(path, "", f"cannot be read ({exc.__class__.__name__})") from None
    except ValueError as exc:
        raise InputError(path, "", f"damaged: not a table of numbers ({exc})") from None
    if table.shape[0] < 2:
        raise InputError(path, "", "fewer than two samples: nothing to draw")
    for k, name in enumerate(required):
        if not np.all(np.isfinite(table[:, k])):
            raise InputError(path, name, "holds a value that is not a finite number")
    return {name: table[:, k].copy() for k, name in enumerate(required)}


def _mission_fields(fields: _Fields) -> MissionFields:
    legs = []
    for k, _ in enumerate(fields.items("legs")):
        at = f"legs.{k}"
        legs.append(
            LegRow(
                index=int(fields.real(f"{at}.index")),
                start=fields.point(f"{at}.start"),
                target=fields.point(f"{at}.target"),
                ideal_distance=fields.real(f"{at}.ideal_distance"),
                real_distance=fields.number(f"{at}.real_distance", optional=True),
                efficiency=fields.number(f"{at}.efficiency", optional=True),
                accuracy=fields.number(f"{at}.accuracy", optional=True),
                arrival_time=fields.number(f"{at}.arrival_time", optional=True),
                reached=fields.flag(f"{at}.reached"),
                accuracy_at_switch=fields.number(f"{at}.accuracy_at_switch", optional=True),
            )
        )
    waypoints = tuple(fields.point(f"waypoints.{k}") for k, _ in enumerate(fields.items("waypoints")))
    radius = fields.real("guidance.radius")
    if radius <= 0.0:
        raise InputError(fields.file, "guidance.radius", "must be greater than 0")
    return MissionFields(
        start=fields.point("start"),
        waypoints=waypoints,
        radius=radius,
        legs=tuple(legs),
        completed=fields.flag("completed"),
        average_efficiency=fields.number("average_efficiency", optional=True),
        average_accuracy=fields.number("average_accuracy", optional=True),
    )


def _sweep_fields(fields: _Fields) -> SweepFields:
    steps = []
    for k, _ in enumerate(fields.items("segments")):
        at = f"segments.{k}"
        t_start, t_end = fields.real(f"{at}.t_start"), fields.real(f"{at}.t_end")
        if not t_end > t_start:
            raise InputError(fields.file, f"{at}.t_end", "must be later than t_start")
        steps.append(
            SweepStep(
                case=int(fields.real(f"{at}.case")),
                case_name=fields.text(f"{at}.case_name"),
                frequency=fields.real(f"{at}.frequency"),
                t_start=t_start,
                t_end=t_end,
                mean={name: fields.real(f"{at}.mean.{name}") for name in SWEEP_COLUMNS[2:]},
            )
        )
    return SweepFields(
        mode=fields.text("mode"),
        speed=fields.real("speed"),
        controller=fields.text("controller"),
        steps=tuple(steps),
    )


def _label(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "(" + ", ".join(_label(v) for v in value) + ")"
    return str(value)


def _pair(value: Any) -> tuple[float, float] | None:
    if value is None:
        return None
    low, high = value
    return (float(low), float(high))


def _optional(value: Any) -> float | None:
    return None if value is None else float(value)


def _campaign_point(point: Mapping[str, Any]) -> CampaignPoint:
    value = point["value"]
    number = float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None
    return CampaignPoint(
        label=_label(value), value=number, runs=int(point["runs"]),
        success_rate=_optional(point["success_rate"]), success_ci=_pair(point["success_ci"]),
        mean=_optional(point["mean"]), mean_ci=_pair(point["mean_ci"]),
    )  # fmt: skip


def _campaign_map(entry: Mapping[str, Any]) -> CampaignMap:
    def grid(key: str) -> np.ndarray:
        return np.array([[np.nan if v is None else float(v) for v in row] for row in entry[key]], dtype=float)

    return CampaignMap(
        x=str(entry["x"]), y=str(entry["y"]), x_labels=tuple(_label(v) for v in entry["x_values"]),
        y_labels=tuple(_label(v) for v in entry["y_values"]), success_rate=grid("success_rate"),
        mean=grid("mean"),
    )  # fmt: skip


def _campaign_fields(fields: _Fields) -> CampaignFields:
    """The axes and maps of ``campaign.json`` (``bauv.campaign/1``), every entry checked."""
    axes = {}
    try:
        for path, axis in fields.document["axes"].items():
            axes[str(path)] = tuple(_campaign_point(point) for point in axis["points"])
        maps = tuple(_campaign_map(entry) for entry in fields.document["maps"])
        metric = next(
            (str(p["metric"]) for axis in fields.document["axes"].values() for p in axis["points"]), "mean"
        )
        counts = {str(k): int(v) for k, v in fields.document["counts"].items()}
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(fields.file, "axes", f"incomplete or altered campaign summary ({exc!r})") from None
    return CampaignFields(fields.text("kind"), metric, axes, maps, counts)


def read_result_directory(directory: Path) -> ResultSet:
    """Read a mission, open-loop or sweep result directory for drawing (module docstring).

    Raises
    ------
    InputError
        ``directory`` is not a directory, holds no such result, or its files are damaged,
        incomplete, mixed with another run's or altered.
    """
    directory = Path(directory)
    if not directory.is_dir():
        what = "is a file, not a result directory" if directory.exists() else "directory does not exist"
        raise InputError(directory, "", what)
    summary, sweep = directory / "summary.json", directory / "sweep.json"
    if summary.is_file():
        document = read_json(summary)
        fields = _Fields(summary, document)
        kind = {"bauv.mission/1": "mission", "bauv.openloop/1": "openloop"}.get(str(document["schema"]))
        if kind is None:
            raise InputError(summary, "schema", f"{document['schema']} has no figures")
        name = fields.text("name")
        mission = _mission_fields(fields) if kind == "mission" else None
        columns = MISSION_COLUMNS if kind == "mission" else SWIM_COLUMNS
        series = read_series(directory / "trajectory.csv", columns)
        return ResultSet(kind, name, directory, series, mission=mission)
    if sweep.is_file():
        fields = _Fields(sweep, read_json(sweep, "bauv.sweep/"))
        sweep_fields = _sweep_fields(fields)
        series = read_series(directory / "sweep.csv", SWEEP_COLUMNS)
        return ResultSet("sweep", directory.resolve().name, directory, series, sweep=sweep_fields)
    if (directory / "campaign.json").is_file():
        path = directory / "campaign.json"
        document = read_json(path, "bauv.campaign/")
        fields = _Fields(path, document)
        return ResultSet("campaign", fields.text("name"), directory, {}, campaign=_campaign_fields(fields))
    others = [name for name in ("coeffs.json", "calibration.json") if (directory / name).is_file()]
    if others:
        raise InputError(directory / others[0], "", "this result has no figures (only tables: bauv report)")
    raise InputError(
        directory,
        "",
        "no mission, open-loop, sweep or campaign result here (summary.json, sweep.json or campaign.json)",
    )
