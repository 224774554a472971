"""Rich tables of results (the CLI prints them; ``bauv report`` rebuilds them from files)."""

from __future__ import annotations

from typing import Any

from rich.table import Table

from bauv_cli.config.nomenclature import COEFFICIENT_NAMES, COEFFICIENT_SYMBOLS
from bauv_cli.io.coeffs import GEOMETRY_LABELS, GEOMETRY_UNITS
from bauv_cli.io.text import literal


def _fmt(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.6g}"
    if isinstance(value, list):
        return "(" + ", ".join(_fmt(v) for v in value) + ")"
    return str(value)


def coefficients_table(document: dict[str, Any]) -> Table:
    """Name, symbol, computed value and unit, and for the paper's vehicle its paper value.

    The paper's value and the relative difference are shown for the paper's vehicle only
    (``paper_vehicle``; True in files written before it existed): for another vehicle they
    would compare different hulls, and a caption says why they are left out.
    """
    vehicle = literal(document.get("vehicle", "vehicle"))
    compared = document.get("paper_vehicle", True) is not False
    caption = None if compared else (
        "The paper's values (Tables A2-A4) are for its own vehicle, not this one: not compared "
        "here (coeffs.json keeps them under paper)."
    )  # fmt: skip
    table = Table(title=f"Hydrodynamic coefficients of {vehicle}", caption=caption)
    columns = [("name", "left"), ("symbol", "left"), ("value", "right"), ("unit", "left")]
    if compared:
        columns += [("paper", "right"), ("rel. diff.", "right")]
    for column, justify in columns:
        table.add_column(column, justify=justify)
    overridden = set(document.get("overridden", []))
    for name in COEFFICIENT_NAMES:
        value = document["coefficients"][name]
        style = "yellow" if name in overridden else None
        label = f"{name} (override)" if name in overridden else name
        cells = [label, COEFFICIENT_SYMBOLS[name], f"{value:.5g}", document["units"][name]]
        if compared:
            diff = document["relative_difference"][name]
            cells += [f"{document['paper'][name]:.5g}", f"{100.0 * diff:+.2f} %"]
        table.add_row(*cells, style=style)
    return table


def geometry_table(document: dict[str, Any]) -> Table:
    """Derived hull geometry and mass properties."""
    table = Table(title="Hull geometry and mass properties")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for key, value in document["geometry"].items():
        label = GEOMETRY_LABELS.get(key, key.replace("_", " "))
        table.add_row(label, _fmt(value), GEOMETRY_UNITS.get(key, ""))
    return table


def actuator_table(block: dict[str, Any]) -> Table:
    """What the limbs needed against Table A1 (the ``actuator`` block of a result)."""
    table = Table(title=f"Actuator demand against Table A1 ({literal(block['model'])})")
    table.add_column("check")
    table.add_column("needed", justify="right")
    table.add_column("rated", justify="right")
    table.add_column("ratio", justify="right")
    table.add_column("ok")
    table.add_row(
        "peak limb speed (m/s)", f"{block['peak_limb_speed']:.4g}", f"{block['rated_speed']:.4g}",
        f"{block['speed_ratio']:.1f}x", _fmt(block["speed_ok"]),
    )  # fmt: skip
    table.add_row(
        "peak limb force (N)", f"{block['peak_limb_force']:.4g}", f"{block['rated_force']:.4g}",
        f"{block['force_ratio']:.2f}x", _fmt(block["force_ok"]),
    )  # fmt: skip
    table.add_row(
        "stroke used (m)", f"{max(block['stroke_used']):.4g}", f"{block['stroke']:.4g}",
        f"{block['stroke_ratio']:.2f}x", _fmt(block["stroke_ok"]),
    )  # fmt: skip
    lo, hi = block["length_range"]
    table.add_row(
        "limb lengths (m)", f"{min(block['min_length']):.4g}-{max(block['max_length']):.4g}",
        f"{lo:.4g}-{hi:.4g}", "", _fmt(block["length_ok"]),
    )  # fmt: skip
    if block.get("actuators") == "enforce":  # issue 20, item 4: the limbs were saturated
        _saturation_rows(table, block)
    return table


def _saturation_rows(table: Table, block: dict[str, Any]) -> None:
    """Worst limb's time at its rated speed and force (``simulation.actuators: enforce``)."""
    for kind in ("speed", "force"):
        seconds, fraction = block.get(f"{kind}_saturated_time"), block[f"{kind}_saturated_fraction"]
        worst = max(range(3), key=lambda i: fraction[i])
        needed = f"{seconds[worst]:.4g}" if seconds is not None else "-"
        table.add_row(
            f"at rated {kind}, limb {worst + 1} (s)", needed, "", f"{100 * fraction[worst]:.0f} %", "enforced"
        )
