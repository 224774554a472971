"""Commands on files and on the machine: ``validate``, ``report`` and ``warm``.

``validate`` checks any bauv input file completely, ``report`` prints the tables of a result
directory again, ``warm`` compiles the simulation core into numba's cache. Like every command
module they only parse, call and print; what they run is imported when they run.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import typer

from bauv_cli.cli import common
from bauv_cli.cli.common import VehicleOption
from bauv_cli.config.errors import InputError


def warm(ctx: typer.Context, vehicle: VehicleOption = None) -> None:
    """Compile the simulation core into numba's on-disk cache, once per machine.

    The first run on a machine compiles the kernels (about 20 s) and says so; later starts
    load them from the cache. This command does that ahead of time, e.g. after installing.

    Example: bauv warm
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.dynamics.jit import compiled_core

        if compiled_core().module is not None:
            common.say(
                "simulation core: the ahead-of-time core built with bauv is in use, nothing to compile"
            )
            return
        from bauv_cli.simulation.warm import warm_kernels

        model = load_vehicle(vehicle)
        compiles = common.compile_notice("all")  # the cache repaired, then asked once
        with common.about(vehicle):
            wall = warm_kernels(model)
        word = "compiled and cached" if compiles else "loaded from the cache"
        common.say(f"simulation core {word} in {wall:.1f} s")

    common.guarded(ctx, action)


def print_vehicle(file: Path, model: Any, advisories: list[str]) -> None:
    """``bauv validate``'s report on a valid vehicle: its name, its power section, the advisories.

    The power line says whether the values are the file's or the defaults (no section).
    """
    power, given = model.power, "power" in model.model_fields_set
    common.say(f"{file}: valid vehicle file ({model.name})")
    common.say(
        f"power: hotel load {power.hotel_load:g} W, battery {power.battery_capacity:g} Wh, "
        f"actuator efficiency {power.actuator_efficiency:g} "
        f"({'the file' if given else 'the defaults: no power section'})"
    )
    for note in advisories:
        common.print_warning(note)


def _validate_mission(file: Path, path: Path) -> None:
    """``bauv validate`` of a mission: loaded and checked as ``bauv mission`` does, depths included."""
    from bauv_cli.api.runs import prepare_mission

    prepared = prepare_mission(path)
    common.checked_depths(prepared)  # depths the vehicle cannot reach: refused
    plan, model = prepared.mission, prepared.vehicle.model
    count = len(plan.waypoints)
    common.say(
        f"{file}: valid mission file ({plan.name}, {count} waypoint"
        f"{'s' if count != 1 else ''}, {plan.guidance.law} guidance, vehicle {model.name})"
    )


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
        from bauv_cli.config.loading import file_kind, load_vehicle, read_yaml_mapping, resolve_any_file
        from bauv_cli.config.settings import MIN_DT
        from bauv_cli.simulation.checks import check_runnable, vehicle_advisories

        path = resolve_any_file(file)  # a built-in scenario or mission may be named
        data = read_yaml_mapping(path)
        kind = file_kind(data)
        if kind == "vehicle":
            model = load_vehicle(path)
            with common.about(path):
                check_runnable(model, dt=MIN_DT)  # no step could fly it; the default: a warning
            print_vehicle(file, model, vehicle_advisories(model))
            return
        if kind == "scenario":
            scenario, model, _, _ = common.scenario_and_vehicle(path, None)
            entries = len(scenario.schedule)
            common.say(
                f"{file}: valid scenario file ({scenario.name}, {entries} schedule "
                f"entr{'y' if entries == 1 else 'ies'}, vehicle {model.name})"
            )
            return
        if kind == "mission":
            _validate_mission(file, path)
            return
        if kind == "campaign":
            from bauv_cli.cli.campaign import describe_campaign

            common.say(f"{file}: valid campaign file ({describe_campaign(path)})")
            return
        raise InputError(
            file, "", "not a vehicle file (no 'hull' section), scenario, mission or campaign file"
        )

    common.guarded(ctx, action, every_problem=True)


def _print_mission(document: dict[str, Any]) -> None:
    from bauv_cli.cli.mission import print_mission

    print_mission(document)


def _print_openloop(document: dict[str, Any]) -> None:
    from bauv_cli.io.trajectory import final_state_table
    from bauv_cli.propulsion.fin_load import FinFlowReport

    common.console.print(final_state_table(document))
    common.print_actuator(document["actuator"])
    if "fin_flow" in document:
        common.print_warning(FinFlowReport(**document["fin_flow"]).warning())


def _print_sweep(document: dict[str, Any]) -> None:
    from bauv_cli.io.sweep import sweep_table

    common.console.print(sweep_table(document))
    common.print_actuator(document["actuator"])


def _print_coeffs(document: dict[str, Any]) -> None:
    from bauv_cli.io.tables import coefficients_table, geometry_table

    common.console.print(coefficients_table(document))
    common.console.print(geometry_table(document))


def _print_campaign(document: dict[str, Any]) -> None:
    from bauv_cli.cli.campaign import print_campaign

    print_campaign(document)


def _print_calibration(document: dict[str, Any]) -> None:
    from bauv_cli.io.calibration import calibration_table

    common.console.print(calibration_table(document))


def _print_maneuver(document: dict[str, Any]) -> None:
    from bauv_cli.io.maneuver import endurance_table, maneuver_table

    common.console.print(maneuver_table(document))
    if (table := endurance_table(document)) is not None:  # a speed trial with the power section
        common.console.print(table)
    common.print_actuator(document["actuator"])


#: The tables of each kind of result (each imports only its own tables).
REPORTS: dict[str, Callable[[dict[str, Any]], None]] = {
    "mission": _print_mission, "openloop": _print_openloop, "sweep": _print_sweep,
    "coeffs": _print_coeffs, "campaign": _print_campaign, "calibration": _print_calibration,
    "maneuver": _print_maneuver,
}  # fmt: skip


def report(
    ctx: typer.Context,
    directory: Annotated[Path, typer.Argument(help="A result directory written by bauv.", metavar="DIR")],
) -> None:
    """Print the tables of a result directory again (no files written).

    Reads only regular files inside DIR, each no larger than the size its summary recorded
    (and at most 1 GiB); a damaged, altered or hostile file is refused with one line, exit 2.

    Example: bauv report outputs/coeffs
    """

    def action() -> None:
        from bauv_cli.io.results import read_result_document

        result = read_result_document(directory)  # the kind by the summary's schema tag
        with common.reported(result.path):
            REPORTS[result.kind](result.document)

    common.guarded(ctx, action)
