"""``bauv openloop``: the paper's Set 2 (Figures 14-17), a flapping schedule with no guidance."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from bauv_cli.cli import common
from bauv_cli.cli.common import PlotOption, VehicleOption
from bauv_cli.cli.plot import plot_after


def openloop(
    ctx: typer.Context,
    scenario_file: Annotated[
        Path,
        typer.Argument(
            help="Scenario file (YAML), or the name of a built-in one (sideways, dorsoventral).",
            metavar="SCENARIO.yaml",
        ),
    ],
    vehicle: VehicleOption = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Output directory (default: outputs/openloop/STEM).", file_okay=False),
    ] = None,
    plot: PlotOption = False,
) -> None:
    """The paper's Set 2: fly a flapping schedule with no guidance (Figures 14-17).

    Writes trajectory.csv (at the scenario's output rate, at least 50 Hz) and summary.json
    (final state, distance travelled, limb demand against Table A1, tracking error).

    Example: bauv openloop scenarios/sideways.yaml

    Example: bauv openloop dorsoventral --plot (then the figures, into OUT/figures/)
    """

    def action() -> None:
        from bauv_cli.io.trajectory import final_state_table, openloop_document, write_openloop
        from bauv_cli.simulation.openloop import run_open_loop

        default = Path("outputs/openloop") / scenario_file.stem
        target = common.output_dir(out or default, (scenario_file, vehicle), plot)
        scenario, model, vehicle_path, plant = common.scenario_and_vehicle(scenario_file, vehicle)
        start = time.perf_counter()
        with (
            common.progress(scenario.simulation.duration, scenario.name) as advance,
            common.about(vehicle_path),
        ):
            run = run_open_loop(model, scenario, progress=advance, plant=plant)
        wall = time.perf_counter() - start
        document = openloop_document(run, wall, model.name)
        paths = write_openloop(target, run, document)
        common.console.print(final_state_table(document))
        common.print_actuator(document["actuator"])
        common.print_warning(run.fin_flow.warning())
        common.said_wrote(paths)
        plot_after(target, plot)

    common.guarded(ctx, action)
