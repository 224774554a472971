"""Run results: ``summary.json`` and ``trajectory.csv`` of open-loop trials (and, later, missions)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from rich.table import Table

from bauv_cli.dynamics.plant import VEHICLE_STATE_NAMES
from bauv_cli.io.files import write_series_and_summary
from bauv_cli.io.text import literal
from bauv_cli.propulsion.actuator import ActuatorReport
from bauv_cli.propulsion.controller import TrackingReport
from bauv_cli.propulsion.fin_load import FinFlowReport
from bauv_cli.simulation.openloop import OpenLoopResult
from bauv_cli.simulation.results import SimulationResult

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


def sample_columns(
    result: SimulationResult, outputs: Sequence[str]
) -> tuple[tuple[str, ...], list[np.ndarray]]:
    """Header and columns of the samples: t, the 12 vehicle states, then ``outputs``."""
    header = ("t", *VEHICLE_STATE_NAMES, *outputs)
    columns = [result.time, result.states[:, :12]]
    columns += [result.output(name)[:, None] for name in outputs]
    return header, columns


def trajectory_columns(run: OpenLoopResult) -> tuple[tuple[str, ...], np.ndarray]:
    """Header and rows of trajectory.csv (SI, angles in rad)."""
    header, columns = sample_columns(run.result, CONTRACT_OUTPUTS + EXTRA_OUTPUTS)
    return header, np.column_stack(columns)


def swim_blocks(
    result: SimulationResult, actuator: ActuatorReport, tracking: TrackingReport, fin_flow: FinFlowReport
) -> dict[str, Any]:
    """The blocks every swimming run's summary has: final state, limb demand, tracking, fin flow."""
    final = result.final_state
    return {
        "final_state": {name: float(final[i]) for i, name in enumerate(VEHICLE_STATE_NAMES)},
        "actuator": actuator.as_dict(),
        "tracking": tracking.as_dict(),
        "fin_flow": fin_flow.as_dict(),
    }


def path_length(run: OpenLoopResult) -> float:
    """Distance travelled by the CB over the run (Eq. 54 on the samples) [m]."""
    xyz = run.result.states[:, :3]
    return float(np.sum(np.linalg.norm(np.diff(xyz, axis=0), axis=1)))


def openloop_document(run: OpenLoopResult, wall_time: float, vehicle_name: str) -> dict[str, Any]:
    """The ``summary.json`` document of an open-loop run (interface contract)."""
    return {
        "schema": OPENLOOP_SCHEMA,
        "name": run.name,
        "vehicle": vehicle_name,
        "sim_time": run.result.final_time,
        "wall_time": wall_time,
        "distance_travelled": path_length(run),
        **swim_blocks(run.result, run.actuator, run.tracking, run.fin_flow),
        "environment": {"current": run.current.model_dump()},
        "units": UNITS,
    }


def write_openloop(out_dir: Path, run: OpenLoopResult, document: dict[str, Any]) -> list[Path]:
    """Publish ``summary.json`` and ``trajectory.csv`` as one result set (whole or absent)."""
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
