"""``bauv calibrate``: the caudal fin calibrated free-swimming (docs/model.md, "Calibration")."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from bauv_cli.cli import common
from bauv_cli.cli.common import VehicleOption
from bauv_cli.config.errors import InputError
from bauv_cli.config.nomenclature import TARGET_CRUISE_SPEED

#: Speeds at which ``bauv calibrate`` reports the sway-yaw stability criterion [m/s].
STABILITY_SPEEDS = (0.3, 0.5, 0.75, 1.0)


def _check_landscape_fins(model: Any) -> None:
    """Refuse a fin whose plate starts beyond the shortest fin length the landscape tries.

    Raises
    ------
    InputError
        ``fin.root`` is not shorter than every length of the calibration's landscape.
    """
    from bauv_cli.simulation.calibration import LANDSCAPE_LENGTHS

    shortest = min(LANDSCAPE_LENGTHS)
    if model.fin.root >= shortest:
        lengths = ", ".join(f"{length:g}" for length in LANDSCAPE_LENGTHS)
        raise InputError(
            None, "fin.root", f"{model.fin.root:g} m: the calibration flies fins {lengths} m long, and a "
            f"fin's plate must start before its trailing edge; calibrate needs a root below {shortest:g} m",
        )  # fmt: skip


def calibrate(
    ctx: typer.Context,
    vehicle: VehicleOption = None,
    speed: Annotated[
        float,
        typer.Option(
            "--speed",
            help="Straight cruise to calibrate for, in m/s (0.01 to 5).",
            callback=common.number_in(0.01, 5.0),
        ),
    ] = TARGET_CRUISE_SPEED,
    out: Annotated[Path, typer.Option("--out", help="Output directory.", file_okay=False)] = Path(
        "outputs/calibration"
    ),
) -> None:
    """Calibrate the caudal fin free-swimming: the landscape over span x length and the span.

    Maps what the free vehicle does (cruise speed, straight or circling, wobble, tracking
    error, turning radius under biased flapping, limb demand) over fin spans and lengths, and
    solves for the effective span whose straight cruise under full-range 2 Hz flapping is
    --speed (default 0.75 m/s, docs/model.md "Calibration"). Writes calibration.json and
    calibration.md into --out; docs/calibration.md is this report for the built-in vehicle.
    Copy fin.span into your vehicle file. Takes about 5 s once the simulation core is compiled.

    Example: bauv calibrate --out docs
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.io.calibration import (
            calibration_document,
            calibration_markdown,
            calibration_table,
            write_calibration,
        )
        from bauv_cli.io.files import check_output_dir
        from bauv_cli.simulation.calibration import calibrate_span, fin_landscape, with_fin
        from bauv_cli.simulation.checks import check_runnable
        from bauv_cli.simulation.stability import sway_yaw_stability

        check_output_dir(out, inputs=(vehicle,))
        model = load_vehicle(vehicle)
        with common.about(vehicle):
            _check_landscape_fins(model)
            plant = check_runnable(model)  # the one plant: the fin variants share it
        with common.progress(1.0, "landscape") as advance, common.about(vehicle):
            landscape = fin_landscape(model, progress=lambda k, n: advance(k / n), plant=plant)
        with common.spinner("solving for the span..."), common.about(vehicle):
            result = calibrate_span(model, landscape, target_speed=speed, plant=plant)
            calibrated = with_fin(model, span=result.span)
            stability = [sway_yaw_stability(calibrated, u, plant=plant) for u in STABILITY_SPEEDS]
        command = "bauv calibrate" + (f" --vehicle {vehicle}" if vehicle else "")
        command += f" --speed {speed:g}" if speed != TARGET_CRUISE_SPEED else ""
        document = calibration_document(model.name, landscape, result, stability)
        markdown = calibration_markdown(model.name, landscape, result, stability, command)
        paths = write_calibration(out, document, markdown)
        common.console.print(calibration_table(document))
        common.say("wrote " + ", ".join(str(p) for p in paths))

    common.guarded(ctx, action)
