"""``bauv calibrate``: the caudal fin calibrated free-swimming (docs/model.md, "Calibration")."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from datetime import UTC
from pathlib import Path
from typing import Annotated, Any

import typer

from bauv_cli.cli import common
from bauv_cli.cli.common import VehicleOption
from bauv_cli.config.errors import InputError

#: Speeds at which ``bauv calibrate`` reports the sway-yaw stability criterion, for the paper's
#: hull [m/s] (Froude-scaled for another: x sqrt(L / 0.6446 m)).
STABILITY_SPEEDS = (0.3, 0.5, 0.75, 1.0)
#: The fin-load model's parameters and the vehicle fields they come from (for one-line errors).
MODEL_FIELDS = {
    "FinLoadModel.root": "fin.root",
    "FinLoadModel.length": "fin.length",
    "FinLoadModel.virtual_mass": "fin.span",
    "FinLoadModel.drag_per_length": "fin.crossflow_drag_coefficient",
    "FinLoadModel.pivot": "mechanism.mu",
}


@contextmanager
def model_fields_named() -> Iterator[None]:
    """A model constructor's ValueError inside a run becomes bad input naming the vehicle field."""
    try:
        yield
    except ValueError as exc:
        lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
        text = "; ".join(line for line in lines if not line.startswith("For further information"))
        field = next((f for name, f in MODEL_FIELDS.items() if text.startswith(name)), "")
        raise InputError(None, field, f"the calibration cannot fly this fin: {text}") from None


def _source(command: str, vehicle: Path | None, speed: float) -> str:
    from datetime import datetime

    from bauv_cli import __version__

    origin = vehicle if vehicle is not None else "the built-in vehicle"
    when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    return (
        f"Calibrated vehicle: {origin} with the fin span of `{command}`\n"
        f"(bauv {__version__}, {when}; straight cruise target {speed:.4g} m/s). "
        "See calibration.md beside this file."
    )


def _publish(
    out: Path, vehicle: Path | None, model: Any, landscape: Any, result: Any, plant: Any,
    target: float, failure: str | None, command: str,
) -> None:  # fmt: skip
    """Write the calibration's result set (the vehicle file only when a fin qualified) and print it."""
    from bauv_cli.io.calibration import (
        calibrated_vehicle_yaml,
        calibration_document,
        calibration_markdown,
        calibration_table,
        write_calibration,
    )
    from bauv_cli.simulation.calibration import swim_plan, time_scale, with_fin
    from bauv_cli.simulation.stability import sway_yaw_stability

    calibrated = with_fin(model, span=result.span) if result is not None else model
    with common.about(vehicle), model_fields_named():
        speeds = [u * time_scale(model) for u in STABILITY_SPEEDS]
        frequency = swim_plan(model).cruise_frequency
        stability = [sway_yaw_stability(calibrated, u, plant=plant, frequency=frequency) for u in speeds]
    document = calibration_document(model, landscape, result, stability, target_speed=target, failure=failure)
    markdown = calibration_markdown(document, stability, command)
    vehicle_yaml = (
        calibrated_vehicle_yaml(calibrated, _source(command, vehicle, target)) if result is not None else None
    )
    paths = write_calibration(out, document, markdown, vehicle_yaml)
    common.console.print(calibration_table(document))
    common.said_wrote(paths)


def _optional(check: Callable[[float], float]) -> Callable[[float | None], float | None]:
    """An option callback that lets the default None through."""
    return lambda value: None if value is None else check(value)


def calibrate(
    ctx: typer.Context,
    vehicle: VehicleOption = None,
    speed: Annotated[
        float | None,
        typer.Option(
            "--speed",
            help="Straight cruise to calibrate for, in m/s (0.01 to 5; default the paper's "
            "0.75 m/s Froude-scaled, 0.75 sqrt(L / 0.6446 m)).",
            callback=_optional(common.number_in(0.01, 5.0)),
        ),
    ] = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.", file_okay=False)] = Path(
        "outputs/calibration"
    ),
) -> None:
    """Calibrate the caudal fin free-swimming: the landscape over span x length and the span.

    Maps what the free vehicle does (cruise speed, straight or circling, wobble, tracking
    error, turning radius under biased flapping, limb demand) over fin spans and lengths sized
    to the hull, and solves for the smallest qualifying span (swims straight and steers,
    docs/model.md "Calibration") whose straight cruise under full-range flapping is --speed.
    Writes calibration.json, calibration.md and the calibrated vehicle.yaml into --out;
    when no fin qualifies, the landscape with the reasons, no vehicle.yaml, and exit 1.

    Example: bauv calibrate --vehicle my-auv.yaml --out calibrated
    """

    def action() -> None:
        from bauv_cli.config.errors import SimulationError
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.simulation.calibration import calibrate_span, default_target_speed, fin_landscape
        from bauv_cli.simulation.checks import check_runnable

        common.output_dir(out, (vehicle,))
        model = load_vehicle(vehicle)
        target = default_target_speed(model) if speed is None else speed
        with common.about(vehicle), model_fields_named():
            plant = check_runnable(model)  # the one plant: the fin variants share it
        landscape_bar = common.progress(1.0, "landscape", "calibrate")
        with landscape_bar as advance, common.about(vehicle), model_fields_named():
            landscape = fin_landscape(model, progress=lambda k, n: advance(k / n), plant=plant)
        result, failure = None, None
        with common.spinner("solving for the span..."), common.about(vehicle), model_fields_named():
            try:
                result = calibrate_span(model, landscape, target_speed=target, plant=plant)
            except SimulationError as exc:
                failure = str(exc)
        command = "bauv calibrate" + (f" --vehicle {vehicle}" if vehicle else "")
        command += (f" --speed {speed:g}" if speed is not None else "") + f" --out {out}"
        _publish(out, vehicle, model, landscape, result, plant, target, failure, command)
        if failure is not None:
            common.error_console.print(failure, markup=False, highlight=False)
            raise typer.Exit(code=1)

    common.guarded(ctx, action)
