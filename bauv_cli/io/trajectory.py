"""Run results: ``summary.json`` and ``trajectory.csv`` of open-loop trials (and, later, missions)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from rich.table import Table

from bauv_cli.dynamics.plant import VEHICLE_STATE_NAMES
from bauv_cli.io.files import write_series_and_summary
from bauv_cli.io.text import literal
from bauv_cli.simulation.openloop import OpenLoopResult

OPENLOOP_SCHEMA = "bauv.openloop/1"
#: Contract columns of trajectory.csv, then extras.
CONTRACT_OUTPUTS = ("beta", "F_X", "F_Y", "F_Z", "K", "M", "N")
EXTRA_OUTPUTS = ("beta_desired", "d_1", "d_2", "d_3", "d_dot_1", "d_dot_2", "d_dot_3",
                 "F_1", "F_2", "F_3", "fin_axial_flow")  # fmt: skip
UNITS = {
    "x": "m", "y": "m", "z": "m", "phi": "rad", "theta": "rad", "psi": "rad",
    "u": "m/s", "v": "m/s", "w": "m/s", "p": "rad/s", "q": "rad/s", "r": "rad/s",
    "fin_axial_flow": "m/s",
}  # fmt: skip


def trajectory_columns(run: OpenLoopResult) -> tuple[tuple[str, ...], np.ndarray]:
    """Header and rows of trajectory.csv (SI, angles in rad)."""
    result = run.result
    header = ("t", *VEHICLE_STATE_NAMES, *CONTRACT_OUTPUTS, *EXTRA_OUTPUTS)
    columns = [result.time, result.states[:, :12]]
    columns += [result.output(name)[:, None] for name in CONTRACT_OUTPUTS + EXTRA_OUTPUTS]
    return header, np.column_stack(columns)


def path_length(run: OpenLoopResult) -> float:
    """Distance travelled by the CB over the run (Eq. 54 on the samples) [m]."""
    xyz = run.result.states[:, :3]
    return float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1)))


def openloop_document(run: OpenLoopResult, wall_time: float, vehicle_name: str) -> dict[str, Any]:
    """The ``summary.json`` document of an open-loop run (interface contract)."""
    final = run.result.final_state
    return {
        "schema": OPENLOOP_SCHEMA,
        "name": run.name,
        "vehicle": vehicle_name,
        "sim_time": run.result.final_time,
        "wall_time": wall_time,
        "final_state": {name: float(final[i]) for i, name in enumerate(VEHICLE_STATE_NAMES)},
        "distance_travelled": path_length(run),
        "actuator": run.actuator.as_dict(),
        "tracking": run.tracking.as_dict(),
        "fin_flow": run.fin_flow.as_dict(),
        "units": UNITS,
    }


def write_openloop(out_dir: Path, run: OpenLoopResult, document: dict[str, Any]) -> list[Path]:
    """Write ``trajectory.csv`` and then ``summary.json`` (atomically each)."""
    header, rows = trajectory_columns(run)
    return write_series_and_summary(
        out_dir / "trajectory.csv", header, rows, out_dir / "summary.json", document
    )


def final_state_table(document: dict[str, Any]) -> Table:
    """Final pose and velocity of a run (angles in degrees), one state per row.

    A row per state keeps the table 40 columns wide, so no number is cut at 80 columns or in a
    pipe.
    """
    table = Table(
        title=f"{literal(document['name'])}: state after {document['sim_time']:.1f} s "
        f"({document['distance_travelled']:.2f} m travelled, wall {document['wall_time']:.1f} s)"
    )
    for column, justify in (("state", "left"), ("value", "right"), ("unit", "left")):
        table.add_column(column, justify=justify, overflow="fold")
    for name in VEHICLE_STATE_NAMES:
        value = document["final_state"][name]
        unit = UNITS[name]
        shown = math.degrees(value) if "rad" in unit else value
        table.add_row(name, f"{shown:.4f}", unit.replace("rad", "°"))
    return table
