"""Commands on files and on the machine: ``validate``, ``report`` and ``warm``.

``validate`` checks any bauv input file completely, ``report`` prints the tables of a result
directory again, ``warm`` compiles the simulation core into numba's cache. Like every command
module they only parse, call and print; what they run is imported when they run.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer

from bauv_cli.cli.app import (
    VehicleOption,
    _about,
    _compile_notice,
    _guarded,
    _print_actuator,
    _print_warning,
    _repair_kernel_cache,
    _say,
    _scenario_and_vehicle,
    app,
    console,
    mission_and_vehicle,
)
from bauv_cli.config.errors import InputError


def _file_kind(data: dict[str, Any]) -> str:
    if "axes" in data or "base" in data:
        return "campaign"
    if "hull" in data:
        return "vehicle"
    if "waypoints" in data:
        return "mission"
    if "schedule" in data:
        return "scenario"
    return "unknown"


@app.command()
def warm(ctx: typer.Context, vehicle: VehicleOption = None) -> None:
    """Compile the simulation core into numba's on-disk cache, once per machine.

    The first run on a machine compiles the kernels (about 20 s) and says so; later starts
    load them from the cache. This command does that ahead of time, e.g. after installing.

    Example: bauv warm
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.simulation.warm import kernels_cached, warm_kernels

        _repair_kernel_cache()
        cached = kernels_cached()
        model = load_vehicle(vehicle)
        if not cached:
            _compile_notice("all")
        with _about(vehicle):
            wall = warm_kernels(model)
        word = "loaded from the cache" if cached else "compiled and cached"
        _say(f"simulation core {word} in {wall:.1f} s")

    _guarded(ctx, action)


@app.command()
def validate(
    ctx: typer.Context,
    file: Annotated[
        Path, typer.Argument(help="Vehicle, scenario, mission or campaign file (YAML).", metavar="FILE")
    ],
) -> None:
    """Check a vehicle, scenario, mission or campaign file and say what is wrong.

    Prints every problem of an invalid file, one a line naming the file, the field and the
    problem (an unknown key is told the closest known one), and exits with 2; exits with 0 and
    says what the file is otherwise. Besides every field, it checks
    what would stop a run: a mass matrix that is not positive definite, a mechanism singular in
    its flapping range, limb gains too fast for the step.

    Example: bauv validate configs/bauv.yaml
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle, read_yaml_mapping, resolve_any_file
        from bauv_cli.config.settings import MIN_DT
        from bauv_cli.simulation.checks import check_runnable, vehicle_advisories

        path = resolve_any_file(file)  # a built-in scenario or mission may be named
        data = read_yaml_mapping(path)
        kind = _file_kind(data)
        if kind == "vehicle":
            model = load_vehicle(path)
            with _about(path):
                check_runnable(model, dt=MIN_DT)  # no step could fly it; the default: a warning
            _say(f"{file}: valid vehicle file ({model.name})")
            for note in vehicle_advisories(model):
                _print_warning(note)
            return
        if kind == "scenario":
            scenario, model, _, _ = _scenario_and_vehicle(path, None)
            entries = len(scenario.schedule)
            _say(
                f"{file}: valid scenario file ({scenario.name}, {entries} schedule "
                f"entr{'y' if entries == 1 else 'ies'}, vehicle {model.name})"
            )
            return
        if kind == "mission":
            plan, model, _, _ = mission_and_vehicle(path, None)
            count = len(plan.waypoints)
            _say(
                f"{file}: valid mission file ({plan.name}, {count} waypoint"
                f"{'s' if count != 1 else ''}, {plan.guidance.law} guidance, vehicle {model.name})"
            )
            return
        if kind == "campaign":
            from bauv_cli.cli.campaign import describe_campaign

            _say(f"{file}: valid campaign file ({describe_campaign(path)})")
            return
        raise InputError(
            file, "", "not a vehicle file (no 'hull' section), scenario, mission or campaign file"
        )

    _guarded(ctx, action, every_problem=True)


@contextmanager
def _reported(file: Path) -> Iterator[None]:
    """A result file the tables cannot print (a missing, mistyped or extreme field) is bad input."""
    try:
        yield
    except (LookupError, AttributeError, TypeError, ValueError, ArithmeticError) as exc:
        raise InputError(file, "", f"incomplete or altered result file ({str(exc)[:200]!r})") from None


def _report_swim(summary: Path) -> None:
    """The tables of a mission's or an open-loop run's ``summary.json``."""
    from bauv_cli.io.files import read_json

    document = read_json(summary)
    schema = document.get("schema")
    if schema == "bauv.mission/1":
        from bauv_cli.cli.mission import print_mission

        with _reported(summary):
            print_mission(document)
        return
    if schema != "bauv.openloop/1":
        raise InputError(summary, "schema", f"{str(schema)[:80]} cannot be reported yet")
    from bauv_cli.io.trajectory import final_state_table
    from bauv_cli.propulsion.fin_load import FinFlowReport

    with _reported(summary):
        console.print(final_state_table(document))
        _print_actuator(document["actuator"])
        if "fin_flow" in document:
            _print_warning(FinFlowReport(**document["fin_flow"]).warning())


def _report_document(summary: Path) -> None:
    """The tables of a sweep, coefficients, campaign or calibration summary."""
    from bauv_cli.io.files import read_json

    if summary.name == "sweep.json":
        from bauv_cli.io.sweep import sweep_table

        document = read_json(summary, "bauv.sweep/")
        with _reported(summary):
            console.print(sweep_table(document))
            _print_actuator(document["actuator"])
    elif summary.name == "coeffs.json":
        from bauv_cli.io.tables import coefficients_table, geometry_table

        document = read_json(summary, "bauv.coeffs/")
        with _reported(summary):
            console.print(coefficients_table(document))
            console.print(geometry_table(document))
    elif summary.name == "campaign.json":
        from bauv_cli.cli.campaign import print_campaign
        from bauv_cli.io.results import check_campaign_counts

        document = read_json(summary, "bauv.campaign/")
        check_campaign_counts(summary, document)
        with _reported(summary):
            print_campaign(document)
    else:
        from bauv_cli.io.calibration import calibration_table

        document = read_json(summary, "bauv.calibration/2")
        with _reported(summary):
            console.print(calibration_table(document))


@app.command()
def report(
    ctx: typer.Context,
    directory: Annotated[Path, typer.Argument(help="A result directory written by bauv.", metavar="DIR")],
) -> None:
    """Print the tables of a result directory again (no files written).

    Reads only regular files inside DIR, each no larger than the size its summary recorded
    (and at most 1 GiB); a damaged, altered or hostile file is refused with one line, exit 2.

    Example: bauv report outputs/coeffs
    """

    def action() -> None:  # each kind of result imports only its own tables
        from bauv_cli.io.results import check_result_directory, summary_of

        summary = summary_of(check_result_directory(directory))
        if summary is None:
            raise InputError(
                directory,
                "",
                "no bauv result file here (summary.json, sweep.json, coeffs.json, calibration.json or "
                "campaign.json)",
            )
        if summary.name == "summary.json":
            _report_swim(summary)
        else:
            _report_document(summary)

    _guarded(ctx, action)
