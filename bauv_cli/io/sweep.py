"""The ``sweep`` result: sweep.json (segment table), sweep.csv (time series) and its table."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from rich import box
from rich.console import Group
from rich.table import Table

from bauv_cli.config.nomenclature import SCHEMA_SWEEP
from bauv_cli.io.files import write_series_and_summary
from bauv_cli.io.text import literal
from bauv_cli.simulation.sweep import WRENCH_NAMES, SweepResult

SCHEMA = SCHEMA_SWEEP
CASE_NAMES = {
    "sideways": {1: "full", 2: "starboard", 3: "port"},
    "dorsoventral": {1: "full", 2: "bottom", 3: "top"},
}


def sweep_document(result: SweepResult, vehicle_name: str) -> dict[str, Any]:
    """The ``sweep.json`` document of the interface contract."""
    names = CASE_NAMES[result.mode]
    return {
        "schema": SCHEMA,
        "vehicle": vehicle_name,
        "mode": result.mode,
        "speed": result.speed,
        "controller": result.controller,
        "segments": [
            {
                "case": s.case,
                "case_name": names[s.case],
                "frequency": s.frequency,
                "t_start": s.t_start,
                "t_end": s.t_end,
                "mean": s.mean,
                "mean_step": s.mean_step,
                "peak": s.peak,
                "peak_limb_speed": s.peak_limb_speed,
                "peak_limb_force": s.peak_limb_force,
                "beta_error_peak": s.beta_error_peak,
                "peak_step": s.peak_step,
                "peak_step_limb_speed": s.peak_step_limb_speed,
                "peak_step_limb_force": s.peak_step_limb_force,
                "beta_error_peak_step": s.beta_error_peak_step,
            }
            for s in result.segments
        ],
        "actuator": result.actuator.as_dict(),
        "tracking": result.tracking.as_dict(),
        "units": {"force": "N", "moment": "N m", "speed": "m/s", "frequency": "Hz", "time": "s"},
    }


def write_sweep(out_dir: Path, result: SweepResult, document: dict[str, Any]) -> list[Path]:
    """Write ``sweep.csv`` (time series, SI, angles in rad) and ``sweep.json``."""
    return write_series_and_summary(
        out_dir / "sweep.csv", result.names, result.columns, out_dir / "sweep.json", document
    )


def _fixed(value: float, digits: int) -> str:
    """``value`` with ``digits`` decimals, without the sign of a value that rounds to zero."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def sweep_table(document: dict[str, Any]) -> Group:
    """Per step: the mean wrench [mN, mN·m], then the limb demand, as two tables.

    Two tables of at most eight columns each stay whole at 80 columns and in a pipe.
    """
    title = (
        f"Set 1 sweep, {literal(document['mode'])}, towed at {document['speed']:g} m/s, "
        f"{literal(document['controller'])} limbs, over each step's settled last 2 s"
    )
    wrench = Table(title=f"{title}: mean wrench", box=box.SIMPLE_HEAD, pad_edge=False)
    wrench.caption = "F in mN, K M N in mN·m"
    demand = Table(title="Limb demand per step", box=box.SIMPLE_HEAD, pad_edge=False)
    demand.caption = (
        "peak limb speed ḋ [mm/s] and force F_i [N]; Δβ: peak tracking error of the limb "
        "controller [°]; sweep.json also has the whole-step peaks"
    )
    for table in (wrench, demand):
        table.add_column("case", no_wrap=True)
        table.add_column("f Hz", justify="right", no_wrap=True)
    for name in WRENCH_NAMES:
        wrench.add_column(name, justify="right", no_wrap=True)
    for name in ("ḋ mm/s", "F_i N", "Δβ °"):
        demand.add_column(name, justify="right", no_wrap=True)
    for seg in document["segments"]:
        step = (seg["case_name"], f"{seg['frequency']:.1f}")
        wrench.add_row(*step, *(_fixed(1e3 * seg["mean"][name], 1) for name in WRENCH_NAMES))
        demand.add_row(
            *step,
            f"{1e3 * seg['peak_limb_speed']:.0f}",
            f"{seg['peak_limb_force']:.2f}",
            f"{math.degrees(seg.get('beta_error_peak', 0.0)):.1f}",
        )
    return Group(wrench, demand)
