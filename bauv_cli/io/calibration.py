"""The ``calibrate`` result: calibration.json and a markdown report (docs/calibration.md)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import yaml
from rich.table import Table

from bauv_cli.config.nomenclature import SCHEMA_CALIBRATION
from bauv_cli.config.schema import Vehicle
from bauv_cli.io.files import publish_result_set
from bauv_cli.io.text import literal
from bauv_cli.simulation.calibration import (
    DEFAULT_LIMITS,
    AcceptanceLimits,
    SpanCalibration,
    SwimMetrics,
    rejection_reasons,
    swim_plan,
)
from bauv_cli.simulation.stability import SwayYawStability

SCHEMA = SCHEMA_CALIBRATION


def calibration_document(
    vehicle: Vehicle, landscape: Sequence[SwimMetrics], result: SpanCalibration | None,
    stability: Sequence[SwayYawStability], *, target_speed: float, failure: str | None = None,
    limits: AcceptanceLimits = DEFAULT_LIMITS,
) -> dict[str, Any]:  # fmt: skip
    """The ``calibration.json`` document; ``result`` None (and ``failure``, why) when none qualified."""
    points = []
    for m in landscape:
        reasons = rejection_reasons(m, vehicle, limits)
        points.append({**m.as_dict(), "qualifies": not reasons, "reasons": list(reasons)})
    return {
        "schema": SCHEMA,
        "vehicle": vehicle.name,
        "hull_length": vehicle.hull.l,
        "target_speed": target_speed,
        "qualified": result is not None,
        "failure": failure,
        "span": None if result is None else result.span,
        "metrics": None if result is None else result.metrics.as_dict(),
        "plan": asdict(swim_plan(vehicle)),
        "limits": asdict(limits),
        "landscape": points,
        "stability": [s.as_dict() for s in stability],
    }


def _radius(value: float | None) -> str:
    if value is None:
        return "∞"
    if math.isnan(value):
        return "–"
    return "∞" if math.isinf(value) or value > 1e4 else f"{value:.2f}"


def landscape_table(points: Sequence[dict[str, Any]]) -> str:
    """The markdown table of the landscape, one row per fin (the document's ``landscape``)."""
    lines = [
        "| L_f m | s m | cruise m/s | course | circle R m | sideslip ° | wobble ° | tracking ° "
        "| turn r rad/s | turn R m | turn m/s | limb F N | limb speed m/s | verdict |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for p in points:
        verdict = "qualifies" if p["qualifies"] else "; ".join(p["reasons"])
        if p["cruise_speed"] is None or math.isnan(p["cruise_speed"]):
            lines.append(
                f"| {p['length']:.3f} | {p['span']:.4f} | diverged | | | | | | | | | | | {verdict} |"
            )
            continue
        course = "straight" if p["straight"] else "circles"
        lines.append(
            f"| {p['length']:.3f} | {p['span']:.4f} | {p['cruise_speed']:.3f} | {course} | "
            f"{_radius(p['circle_radius'])} | {p['sideslip_deg']:.1f} | {p['wobble_deg']:.1f} | "
            f"{p['tracking_error_deg']:.2f} | {p['turn_yaw_rate']:.3f} | {_radius(p['turn_radius'])} | "
            f"{p['turn_speed']:.3f} | {p['peak_limb_force']:.1f} | {p['peak_limb_speed']:.3f} | {verdict} |"
        )
    return "\n".join(lines)


def stability_table(stability: Sequence[SwayYawStability]) -> str:
    """The markdown table of the sway-yaw criterion at several speeds."""
    lines = [
        "| U m/s | hull Y_v, Y_r, N_v, N_r | fin Y_v, Y_r, N_v, N_r | C hull | C hull + fin |",
        "| --- | --- | --- | --- | --- |",
    ]
    for s in stability:
        hull = ", ".join(f"{v:.3f}" for v in s.hull)
        fin = ", ".join(f"{v:.3f}" for v in s.fin)
        lines.append(f"| {s.speed:.2f} | {hull} | {fin} | {s.C_hull:.3f} | {s.C:.3f} |")
    return "\n".join(lines)


def _method(document: dict[str, Any]) -> str:
    plan, limits, length = document["plan"], document["limits"], document["hull_length"]
    return f"""Every row is one fin on the free vehicle (recoil included, sideways mode, the default `pd`
limbs whose feedforward carries the fin's load): full-range flapping at
{plan["cruise_frequency"]:.4g} Hz from rest for {plan["straight_time"]:.4g} s (cruise speed, course,
sideslip, heading wobble per stroke over the last half), then from that state half-span
starboard flapping at {plan["turn_frequency"]:.4g} Hz for {plan["turn_time"]:.4g} s (steady yaw rate,
turning radius and speed over the last half), step {plan["dt"]:.4g} s. These are the paper
vehicle's runs (2 Hz, 3.5 Hz, 30 s, 20 s) Froude-scaled to this hull (L = {length:.4g} m; times
x sqrt(L / 0.6446 m)), and so are the landscape's spans and fin lengths (relative to L, always
with the vehicle's own fin length). "straight" means a mean yaw rate below
{plan["straight_yaw_rate"]:.4g} rad/s. The fin's virtual mass is that of a flat plate of
effective span s over the plate behind the hull (`root`), with the plate's resistive crossflow
drag; the tracking column is the peak |β − β_d|, the limb columns the peaks over both phases.

A fin **qualifies** when it swims straight **and** steers: wobble at most
{limits["max_wobble_deg"]:g}° per stroke, tracking error at most {limits["max_tracking_deg"]:g}°, a
starboard turn under the turn command of radius at most {limits["max_turn_radius"]:g} L, and peak
limb force at most {limits["max_force_ratio"]:g}x the actuator's rating. The verdict column gives
the reasons of every rejected fin."""


def _result(document: dict[str, Any]) -> str:
    m = document["metrics"]
    if m is None:
        failure = document["failure"]
        return f"""**No qualifying fin cruises at the target**: {failure}. No vehicle file is written."""
    return f"""The smallest qualifying span at L_f = {m["length"]:.3f} m whose straight cruise is
U* = {document["target_speed"]:.3f} m/s (Brent's method between the two neighbouring qualifying
spans of the table that enclose it):

| quantity | value | unit |
| --- | --- | --- |
| **effective span s (`fin.span`)** | **{document["span"]:.4f}** | m |
| cruise speed, full range | {m["cruise_speed"]:.4f} | m/s |
| course | {"straight" if m["straight"] else "circles"} (sideslip {m["sideslip_deg"]:.2f}°) | |
| heading wobble per stroke | {m["wobble_deg"]:.2f} | ° |
| tracking error, peak | {m["tracking_error_deg"]:.3f} | ° |
| turn under half span: yaw rate | {m["turn_yaw_rate"]:.3f} | rad/s |
| turn: radius, speed | {_radius(m["turn_radius"])}, {m["turn_speed"]:.3f} | m, m/s |
| turn radius / hull length | {m["turn_radius"] / document["hull_length"]:.3f} | |
| peak limb force, speed | {m["peak_limb_force"]:.2f}, {m["peak_limb_speed"]:.4f} | N, m/s |"""


def calibration_markdown(
    document: dict[str, Any], stability: Sequence[SwayYawStability], command: str
) -> str:
    """A human-readable report of the calibration document, reproducible by ``command``."""
    return f"""# Calibration of the caudal fin, free swimming

Generated by `{command}` for the vehicle `{document["vehicle"]}`; rerun it after changing the
hull, the drag inputs or the fin. It writes the calibrated vehicle (`vehicle.yaml`) beside this
report when a fin qualifies. The reasons behind every choice are in [model.md](model.md),
"Calibration".

## Method

{_method(document)}

## Landscape

{landscape_table(document["landscape"])}

## Result

{_result(document)}

## Directional stability (linear sway–yaw criterion)

C = Y_v (N_r − m x_g U) − N_v (Y_r − m U) > 0 is a stable straight course (docs/model.md,
"Directional stability"); the fin's derivatives are central differences of its cycle-mean
wrench under full-range flapping at the cruise frequency.

{stability_table(stability)}
"""


#: The first words of the header of a calibrated vehicle file.
VEHICLE_HEADER = "# Calibrated vehicle:"


def calibrated_vehicle_yaml(vehicle: Vehicle, source: str) -> str:
    """The calibrated vehicle as a vehicle file, with a header comment naming its ``source``.

    ``source`` should start with "Calibrated vehicle:" (:data:`VEHICLE_HEADER`).
    """
    body = yaml.safe_dump(
        vehicle.model_dump(mode="json", exclude_none=True), sort_keys=False, allow_unicode=True
    )
    header = "".join(f"# {line}\n" for line in source.splitlines())
    return header + body


def write_calibration(
    out_dir: Path, document: dict[str, Any], markdown: str, vehicle_yaml: str | None = None
) -> list[Path]:
    """Write ``calibration.json``, ``calibration.md`` and (when given) ``vehicle.yaml`` into ``out_dir``."""
    extra = {"calibration.md": markdown}
    if vehicle_yaml is not None:
        extra["vehicle.yaml"] = vehicle_yaml
    else:
        _remove_stale_vehicle(Path(out_dir) / "vehicle.yaml")
    return publish_result_set(out_dir, "calibration.json", document, extra)


def _remove_stale_vehicle(path: Path) -> None:
    """A failed calibration leaves no calibrated vehicle of an earlier run behind (only ours)."""
    try:
        with path.open("rb") as handle:
            ours = handle.read(len(VEHICLE_HEADER)) == VEHICLE_HEADER.encode()
        if ours and path.is_file() and not path.is_symlink():
            path.unlink()
    except OSError:
        return


#: Rows of the calibration's result table: (label, key of ``metrics``, unit).
RESULT_ROWS = (
    ("cruise speed, full range", "cruise_speed", "m/s"),
    ("swims straight", "straight", ""),
    ("heading wobble per stroke", "wobble_deg", "°"),
    ("tracking error, peak", "tracking_error_deg", "°"),
    ("turn (half span): yaw rate", "turn_yaw_rate", "rad/s"),
    ("turn: radius", "turn_radius", "m"),
    ("turn: speed", "turn_speed", "m/s"),
    ("peak limb force", "peak_limb_force", "N"),
)


def calibration_table(document: dict[str, Any]) -> Table:
    """The calibrated span and what the fin does with it (``bauv calibrate``, ``bauv report``)."""
    landscape = document["landscape"]
    judged = all("qualifies" in point for point in landscape)  # files before issue 17 carry no verdict
    qualified = f", {sum(1 for point in landscape if point['qualifies'])} qualify" if judged else ""
    span = "no qualifying span" if document["span"] is None else f"span s = {document['span']:.4f} m"
    table = Table(
        title=f"Free-swimming fin calibration of {literal(document['vehicle'])}: {span} "
        f"for a straight cruise at {document['target_speed']:.4g} m/s "
        f"({len(landscape)} fins in the landscape{qualified})"
    )
    for column, justify in (("quantity", "left"), ("value", "right"), ("unit", "left")):
        table.add_column(column, justify=justify)
    metrics = document["metrics"] or {}
    for label, key, unit in RESULT_ROWS:
        value = metrics.get(key)
        if isinstance(value, bool):
            text = "yes" if value else "no"
        else:
            text = "–" if value is None else f"{value:.4g}"
        table.add_row(label, text, unit)
    return table
