"""The ``coeffs`` result: coefficients beside the paper's values, and the derived geometry."""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

from bauv_cli.coefficients import CoefficientSet, compute_coefficients
from bauv_cli.config.nomenclature import (
    COEFFICIENT_NAMES,
    COEFFICIENT_SYMBOLS,
    COEFFICIENT_UNITS,
    SCHEMA_COEFFS,
)
from bauv_cli.config.schema import Vehicle
from bauv_cli.hull import hull_geometry, mass_properties
from bauv_cli.io.files import csv_text, publish_result_set

SCHEMA = SCHEMA_COEFFS


def paper_values() -> dict[str, float]:
    """The paper's Tables A2-A4, flattened by contract name (package data)."""
    text = (resources.files("bauv_cli") / "data" / "paper_appendix_b.json").read_text("utf-8")
    tables = json.loads(text)["tables"]
    return {name: value for table in tables.values() for name, value in table.items()}


def relative_difference(value: float, reference: float) -> float:
    """(value - reference) / |reference|; 0 when both are 0."""
    if reference == 0.0:
        return 0.0 if value == 0.0 else float("inf")
    return (value - reference) / abs(reference)


def geometry_block(vehicle: Vehicle) -> dict[str, Any]:
    """Derived hull geometry and mass properties, SI."""
    geometry = hull_geometry(vehicle.hull)
    props = mass_properties(vehicle)
    rho_g = vehicle.environment.rho * vehicle.environment.g
    return {
        "length": geometry.length,
        "max_radius": geometry.max_radius,
        "volume": geometry.volume,
        "projected_area": geometry.projected_area,
        "wetted_area": geometry.wetted_area,
        "frontal_area_input": vehicle.hydrodynamics.A_f,
        "volume_centroid_from_nose": geometry.volume_centroid,
        "hull_displacement_buoyancy": rho_g * geometry.volume,
        "weight": vehicle.mass.W,
        "buoyancy": vehicle.mass.B,
        "mass": props.mass,
        "r_g": list(props.r_g),
        "inertia": list(props.inertia),
        "inertia_estimated": props.estimated,
    }


#: Units of the geometry block, for tables.
GEOMETRY_UNITS: dict[str, str] = {
    "length": "m",
    "max_radius": "m",
    "volume": "m³",
    "projected_area": "m²",
    "wetted_area": "m²",
    "frontal_area_input": "m²",
    "volume_centroid_from_nose": "m",
    "hull_displacement_buoyancy": "N",
    "weight": "N",
    "buoyancy": "N",
    "mass": "kg",
    "r_g": "m",
    "inertia": "kg·m²",
    "inertia_estimated": "",
}

#: Row labels of the geometry block where the key's words are not enough.
GEOMETRY_LABELS: dict[str, str] = {
    "r_g": "CG from CB (x_g, y_g, z_g)",
    "inertia": "inertia about CB (I_xx, I_yy, I_zz)",
    "hull_displacement_buoyancy": "hull displacement ρ g V",
}


def is_paper_vehicle(vehicle: Vehicle) -> bool:
    """Whether Appendix B describes ``vehicle``, so that the paper's values are its reference.

    True when the hull, mass, environment and hydrodynamics sections (the ones the coefficients
    come from) equal the built-in vehicle's, overrides aside (the table marks those).
    """
    from bauv_cli.config.loading import load_vehicle

    paper = load_vehicle(None)
    sections = ("hull", "mass", "environment")
    same = all(getattr(vehicle, name) == getattr(paper, name) for name in sections)
    return (
        same
        and vehicle.hydrodynamics.model_copy(update={"overrides": paper.hydrodynamics.overrides})
        == paper.hydrodynamics
    )


def coeffs_document(vehicle: Vehicle, coefficients: CoefficientSet | None = None) -> dict[str, Any]:
    """The ``coeffs.json`` document of the interface contract.

    ``paper`` and ``relative_difference`` are always there; ``paper_vehicle`` says whether
    they compare like with like (:func:`is_paper_vehicle`), and the table shows them only then.
    """
    coefficients = coefficients or compute_coefficients(vehicle)
    paper = paper_values()
    return {
        "schema": SCHEMA,
        "vehicle": vehicle.name,
        "paper_vehicle": is_paper_vehicle(vehicle),
        "coefficients": dict(coefficients.values),
        "units": {name: COEFFICIENT_UNITS[name] for name in COEFFICIENT_NAMES},
        "paper": {name: paper[name] for name in COEFFICIENT_NAMES},
        "relative_difference": {
            name: relative_difference(coefficients.values[name], paper[name]) for name in COEFFICIENT_NAMES
        },
        "overridden": list(coefficients.overridden),
        "geometry": geometry_block(vehicle),
    }


def write_coeffs(out_dir: Path, document: dict[str, Any]) -> list[Path]:
    """Write ``coeffs.json`` and ``coeffs.csv`` into ``out_dir``; return their paths."""
    json_path, csv_path = out_dir / "coeffs.json", out_dir / "coeffs.csv"
    rows = [
        (
            name,
            COEFFICIENT_SYMBOLS[name],
            document["coefficients"][name],
            document["units"][name],
            document["paper"][name],
            document["relative_difference"][name],
            name in document["overridden"],
        )
        for name in COEFFICIENT_NAMES
    ]
    header = ("name", "symbol", "value", "unit", "paper", "relative_difference", "overridden")
    return publish_result_set(out_dir, json_path.name, document, {csv_path.name: csv_text(header, rows)})
