"""The ``bauv`` application, its shared options and helpers, and every command but ``mission``.

Every command funnels bad input through :func:`_fail`, which prints one line
(``FILE: field.path: problem``) to stderr and exits with code 2, writing nothing. Results go
to stdout (:data:`console`); warnings, notices and progress to stderr through
:data:`notice_console`, which ``--quiet`` silences; errors to stderr (:data:`error_console`),
always. :func:`main` turns whatever else escapes a command into one line and exit 1.
"""

from __future__ import annotations

import math
import os
import signal
import sys
import time
import traceback
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer
from rich.console import Console

# Only light modules here: ``bauv --help`` must not load the physics (numba, scipy, the
# schemas). Each command imports what it needs when it runs.
from bauv_cli.config.errors import InputError, SimulationError
from bauv_cli.config.nomenclature import TARGET_CRUISE_SPEED
from bauv_cli.io.text import literal, visible

if TYPE_CHECKING:
    from bauv_cli.config.mission import Mission
    from bauv_cli.config.scenario import Scenario
    from bauv_cli.dynamics.plant import PlantModel

#: Speeds at which ``bauv calibrate`` reports the sway-yaw stability criterion [m/s].
STABILITY_SPEEDS = (0.3, 0.5, 0.75, 1.0)

app = typer.Typer(
    name="bauv",
    help=(
        "Model and fly the biomimetic AUV of Algarín-Pinto et al. (Electronics 2022): hull and "
        "hydrodynamic coefficients, 6-DOF dynamics, flapping propulsion through a 3UCU-1S "
        "mechanism, open-loop trials and waypoint missions.\n\n"
        "\b\nExamples:\n"
        "  bauv coeffs                  Appendix B of the paper, from the built-in vehicle\n"
        "  bauv coeffs --vehicle my.yaml --out results/coeffs\n"
        "  bauv sweep --mode dorsoventral   Set 1: thrust and moment staircases\n"
        "  bauv openloop scenarios/sideways.yaml   Set 2: a flapping schedule, no guidance\n"
        "  bauv openloop dorsoventral   a built-in scenario by name, from any directory\n"
        "  bauv mission missions/square.yaml   Set 3: waypoint guidance, the leg table\n"
        "  bauv mission paper-table5    Table 5 of the paper, beside the paper's numbers\n"
        "  bauv calibrate --out docs    recalibrate the fin (docs/calibration.md)\n"
        "  bauv campaign missions/campaign-guidance.yaml   many missions over parameter axes, on Dask\n"
        "  bauv validate configs/bauv.yaml\n"
        "  bauv report outputs/sweep/sideways\n"
        "  bauv plot outputs/mission/paper-table5   the paper-style figures of a result"
    ),
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)


class _Console(Console):
    """Rich's console, but a reader that leaves (``bauv report DIR | head``) is not a failure.

    Rich exits with status 1 on a broken pipe; exit 1 means a failed run here. The results
    are written before anything is printed, so stopping quietly with 0 loses nothing.
    """

    def on_broken_pipe(self) -> None:
        self.quiet = True
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        raise typer.Exit(code=0)


console = _Console()
error_console = Console(stderr=True, highlight=False, soft_wrap=True)
#: Warnings, notices and progress bars (stderr); ``--quiet`` makes it print nothing.
notice_console = Console(stderr=True, highlight=False, soft_wrap=True)


@dataclass(frozen=True)
class CliOptions:
    """Options of the ``bauv`` group, carried to the commands in the click context (no globals).

    ``quiet`` is also applied to :data:`notice_console` when the options are read.
    """

    debug: bool = False
    quiet: bool = False


def _options(ctx: typer.Context) -> CliOptions:
    return ctx.obj if isinstance(ctx.obj, CliOptions) else CliOptions()


VehicleOption = Annotated[
    Path | None,
    typer.Option(
        "--vehicle",
        help="Vehicle file (YAML). Default: the built-in paper vehicle (configs/bauv.yaml).",
        dir_okay=False,
    ),
]


PlotOption = Annotated[
    bool,
    typer.Option("--plot", help="Then draw the run's figures into OUT/figures/ (PNG; see bauv plot)."),
]


def _plot_after(target: Path, plot: bool) -> None:
    """Draw the figures of the result just written when ``--plot`` was given."""
    if plot:
        from bauv_cli.cli.plot import draw_figures

        draw_figures(target)


def _number_in(low: float, high: float) -> Callable[[float], float]:
    """Option callback: a finite number in [low, high].

    Typer's own range check reports NaN as "greater than" the upper bound.
    """

    def check(value: float) -> float:
        if not math.isfinite(value):
            raise typer.BadParameter(f"{value} is not a finite number")
        if not low <= value <= high:
            raise typer.BadParameter(f"{value:g} is not in the range {low:g} to {high:g}")
        return value

    return check


class Terminated(KeyboardInterrupt):
    """SIGTERM, handled like SIGINT: the run stops, unwinds and leaves no partial results."""


def _terminate(signum: int, frame: object) -> None:
    raise Terminated


#: Exit codes of a run stopped by SIGINT and SIGTERM (128 + the signal number).
INTERRUPTED, TERMINATED = 130, 143


def _fail(message: str) -> NoReturn:
    error_console.print(visible(message), markup=False, highlight=False)
    raise typer.Exit(code=2)


def _say(text: str) -> None:
    """Print a line of plain text (paths, names, values from the user) literally."""
    console.print(visible(text), markup=False, highlight=False, soft_wrap=True)


def _note(text: str) -> None:
    """Print a notice (what a run is about to do) on stderr; nothing under ``--quiet``."""
    notice_console.print(visible(text), markup=False, highlight=False)


def _repair_kernel_cache() -> None:
    """Remove damaged files of numba's cache before the first kernel call, and say so."""
    from bauv_cli.simulation.cache import repair_kernel_cache

    notice = repair_kernel_cache().notice()
    if notice:
        notice_console.print(notice, markup=False, highlight=False)


def _compile_notice(run: str = "swim") -> None:
    """Say so when this run will compile the simulation core (its kernels are not cached yet).

    Repairs a damaged cache first (a damaged file would fail the first kernel call). ``run``
    is the kind of run (:func:`bauv_cli.simulation.warm.run_kernels`): only the kernels it
    calls are checked, so the notice stops once they are cached.
    """
    from bauv_cli.simulation.warm import kernels_cached, run_kernels

    _repair_kernel_cache()
    if not kernels_cached(run_kernels(run)):
        notice_console.print(
            "compiling the simulation core (first run on this machine, about 20 s; "
            "`bauv warm` does it ahead of time)...",
            markup=False, highlight=False,
        )  # fmt: skip


@contextmanager
def _about(file: Path | None) -> Iterator[None]:
    """Attach ``file`` (default: the built-in vehicle) to input errors raised without one."""
    try:
        yield
    except InputError as exc:
        if exc.file is None:
            if file is None:
                from bauv_cli.config.loading import builtin_vehicle_path

                file = builtin_vehicle_path()
            raise exc.in_file(file) from None
        raise


@contextmanager
def _fields(file: Path) -> Iterator[None]:
    """A result file that lacks a field the tables need is bad input, not a crash."""
    try:
        yield
    except (LookupError, AttributeError, TypeError, ValueError) as exc:
        raise InputError(file, "", f"incomplete or altered result file ({exc!r})") from None


def _guarded(ctx: typer.Context, action: Callable[[], Any], *, every_problem: bool = False) -> Any:
    """Run ``action``; turn bad input into one line and exit code 2, a failed run into 1.

    With ``every_problem`` (``bauv validate``), bad input prints every problem, one a line.
    """
    debug = _options(ctx).debug
    try:
        return action()
    except InputError as exc:
        if debug:
            traceback.print_exc()
        lines = exc.lines() if every_problem else [exc.one_line()]
        for line in lines[:-1]:
            error_console.print(visible(line), markup=False, highlight=False)
        _fail(lines[-1])
    except SimulationError as exc:
        if debug:
            traceback.print_exc()
        error_console.print(f"simulation stopped: {visible(exc)}", markup=False, highlight=False)
        raise typer.Exit(code=1) from None
    except KeyboardInterrupt as exc:  # SIGINT, and SIGTERM (Terminated): results are whole or absent
        terminated = isinstance(exc, Terminated)
        word, code = ("terminated", TERMINATED) if terminated else ("interrupted", INTERRUPTED)
        error_console.print(f"{word}: the run stopped; no new result files", markup=False)
        raise typer.Exit(code=code) from None


def _show_version(value: bool | None) -> None:
    if value:
        from importlib.metadata import version as package_version

        console.print(f"bauv {package_version('bauv')}", markup=False, highlight=False)
        raise typer.Exit(code=0)


@app.callback()
def _main(
    ctx: typer.Context,
    debug: Annotated[
        bool,
        typer.Option("--debug", help="Show tracebacks for errors (for bug reports); anywhere on the line."),
    ] = False,
    quiet: Annotated[
        bool,
        typer.Option(
            "--quiet", help="Results only: no warnings, notices or progress (errors still print); anywhere."
        ),
    ] = False,
    version: Annotated[
        bool,
        typer.Option("--version", help="Print the version and exit.", callback=_show_version, is_eager=True),
    ] = False,
) -> None:
    ctx.obj = CliOptions(debug=debug, quiet=quiet)
    notice_console.quiet = quiet
    if quiet:  # the libraries' warnings too (numba, dask, matplotlib)
        warnings.simplefilter("ignore")


@app.command()
def coeffs(
    ctx: typer.Context,
    vehicle: VehicleOption = None,
    out: Annotated[Path, typer.Option("--out", help="Output directory.", file_okay=False)] = Path(
        "outputs/coeffs"
    ),
) -> None:
    """Hull geometry and all hydrodynamic coefficients of Appendix B, beside the paper's values.

    Writes coeffs.json and coeffs.csv into --out (default outputs/coeffs/).

    Example: bauv coeffs --vehicle configs/bauv.yaml
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.io.coeffs import coeffs_document, write_coeffs
        from bauv_cli.io.files import check_output_dir
        from bauv_cli.io.tables import coefficients_table, geometry_table

        check_output_dir(out, inputs=(vehicle,))
        model = load_vehicle(vehicle)
        document = coeffs_document(model)
        paths = write_coeffs(out, document)  # files first: a closed pipe cannot lose them
        console.print(coefficients_table(document))
        console.print(geometry_table(document))
        if document["overridden"]:
            overridden = ", ".join(document["overridden"])
            console.print(f"[yellow]overridden from the vehicle file:[/] {literal(overridden)}")
        _say("wrote " + ", ".join(str(p) for p in paths))

    _guarded(ctx, action)


class Mode(StrEnum):
    """Swimming mode."""

    sideways = "sideways"
    dorsoventral = "dorsoventral"


class Controller(StrEnum):
    """Limb controller."""

    pd = "pd"
    ideal = "ideal"


@contextmanager
def _progress(total: float, label: str, run: str = "swim") -> Iterator[Callable[[float], None]]:
    """A progress bar over simulated time; yields the callback the simulation calls.

    Says first when the run (of kind ``run``, see :func:`_compile_notice`) will compile the
    simulation core. Neither under ``--quiet``.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    _compile_notice(run)

    with Progress(
        TextColumn("[progress.description]{task.description}"),
        BarColumn(),
        TextColumn("{task.completed:.0f}/{task.total:.0f} s simulated"),
        TimeRemainingColumn(),
        console=notice_console,
        transient=True,
        disable=notice_console.quiet or not notice_console.is_terminal,
    ) as bar:
        task = bar.add_task(literal(label), total=total)  # user text: printed as typed
        yield lambda t: bar.update(task, completed=t)


def _print_warning(warning: str | None) -> None:
    """One warning line on stderr (nothing under ``--quiet``)."""
    if warning:
        notice_console.print(f"[yellow]warning:[/] {literal(warning)}", highlight=False, soft_wrap=True)


def _actuator_warning(block: dict[str, Any]) -> str | None:
    """One line for what the actuator cannot do (the table's "no" rows); None when it can do it all."""
    if block["feasible"]:
        return None
    needs = []
    if not block["speed_ok"]:
        needs.append(f"{block['speed_ratio']:.1f}x its rated speed")
    if not block["force_ok"]:
        needs.append(f"{block['force_ratio']:.2f}x its rated force")
    if not block["stroke_ok"]:
        needs.append(f"{block['stroke_ratio']:.2f}x its stroke")
    if not block["length_ok"]:
        lo, hi = (1e3 * length for length in block["length_range"])
        shortest, longest = 1e3 * min(block["min_length"]), 1e3 * max(block["max_length"])
        needs.append(f"lengths of {shortest:.1f}-{longest:.1f} mm (its range: {lo:.1f}-{hi:.1f} mm)")
    listed = " and ".join([", ".join(needs[:-1]), needs[-1]] if len(needs) > 1 else needs)
    return (
        f"the {block['model']} cannot do this run (Table A1): the limbs need {listed}; "
        "the run proceeds anyway (per limb: actuator.warnings in the result)"
    )


def _print_actuator(block: dict[str, Any]) -> None:
    """The actuator table (stdout), then one warning line for what it cannot do (stderr)."""
    from bauv_cli.io.tables import actuator_table

    console.print(actuator_table(block))
    _print_warning(_actuator_warning(block))


@contextmanager
def _status(text: str) -> Iterator[None]:
    """A spinner with ``text`` on stderr while the block runs (none under ``--quiet``)."""
    if notice_console.quiet:
        yield
        return
    with notice_console.status(text):
        yield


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


@app.command()
def calibrate(
    ctx: typer.Context,
    vehicle: VehicleOption = None,
    speed: Annotated[
        float,
        typer.Option(
            "--speed",
            help="Straight cruise to calibrate for, in m/s (0.01 to 5).",
            callback=_number_in(0.01, 5.0),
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
        with _about(vehicle):
            _check_landscape_fins(model)
            plant = check_runnable(model)  # the one plant: the fin variants share it
        with _progress(1.0, "landscape") as advance, _about(vehicle):
            landscape = fin_landscape(model, progress=lambda k, n: advance(k / n), plant=plant)
        with _status("solving for the span..."), _about(vehicle):
            result = calibrate_span(model, landscape, target_speed=speed, plant=plant)
            calibrated = with_fin(model, span=result.span)
            stability = [sway_yaw_stability(calibrated, u, plant=plant) for u in STABILITY_SPEEDS]
        command = "bauv calibrate" + (f" --vehicle {vehicle}" if vehicle else "")
        command += f" --speed {speed:g}" if speed != TARGET_CRUISE_SPEED else ""
        document = calibration_document(model.name, landscape, result, stability)
        markdown = calibration_markdown(model.name, landscape, result, stability, command)
        paths = write_calibration(out, document, markdown)
        console.print(calibration_table(document))
        _say("wrote " + ", ".join(str(p) for p in paths))

    _guarded(ctx, action)


@app.command()
def sweep(
    ctx: typer.Context,
    vehicle: VehicleOption = None,
    mode: Annotated[Mode, typer.Option("--mode", help="Swimming mode.")] = Mode.sideways,
    speed: Annotated[
        float,
        typer.Option(
            "--speed",
            help="Towing speed U in m/s (0 to 5); 0 holds the vehicle captive.",
            callback=_number_in(0.0, 5.0),
        ),
    ] = 0.0,
    controller: Annotated[
        Controller,
        typer.Option("--controller", help="Limb controller: pd (Eqs. 28-31) or ideal (exact beta)."),
    ] = Controller.pd,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Output directory (default: outputs/sweep/MODE).", file_okay=False),
    ] = None,
    plot: PlotOption = False,
) -> None:
    """The paper's Set 1 (Figures 11-13): thrust and moment staircases of the captive fin.

    Full range from 0.5 to 2 Hz, then half span to each side from 0.5 to 3.5 Hz, 0.5 Hz steps
    held 4 s each, with the vehicle captive (or towed at --speed). Prints the mean wrench of
    each step and the limb demand against Table A1; writes sweep.json and sweep.csv.

    Examples: bauv sweep;  bauv sweep --mode dorsoventral --speed 0.5;  bauv sweep --plot
    """

    def action() -> None:
        from bauv_cli.config.loading import load_vehicle
        from bauv_cli.io.files import check_output_dir
        from bauv_cli.io.sweep import sweep_document, sweep_table, write_sweep
        from bauv_cli.simulation.checks import check_runnable
        from bauv_cli.simulation.sweep import run_sweep, sweep_plan

        target = check_output_dir(out or Path("outputs/sweep") / mode.value, inputs=(vehicle,))
        if plot:  # the figures' folder too, before a run that might take long
            check_output_dir(target / "figures", inputs=(vehicle,))
        model = load_vehicle(vehicle)
        with _about(vehicle):
            check_runnable(model, controller=controller.value)
        total = sweep_plan()[-1][3]
        with _progress(total, f"sweep ({mode.value})", "captive") as advance, _about(vehicle):
            result = run_sweep(model, mode.value, speed, controller=controller.value, progress=advance)
        document = sweep_document(result, model.name)
        paths = write_sweep(target, result, document)
        console.print(sweep_table(document))
        _print_actuator(document["actuator"])
        _say("wrote " + ", ".join(str(p) for p in paths))
        _plot_after(target, plot)

    _guarded(ctx, action)


def _plan_and_vehicle(
    file: Path,
    vehicle: Path | None,
    resolve: Callable[[Path], Path],
    missing: Callable[[Path], InputError],
    load: Callable[[Path], Any],
) -> tuple[Any, Any, Path | None, PlantModel]:
    """Load a scenario or mission file (``load``) and its vehicle (--vehicle wins over its own).

    ``resolve`` maps a built-in name to its file, ``missing`` gives the error for a file that
    is neither. The vehicle must be able to fly the plan (its step and limb controller); the
    plant built for that check is returned, for the run to use (built once per command).
    """
    from bauv_cli.config.loading import load_vehicle, scenario_vehicle_path
    from bauv_cli.simulation.checks import check_runnable

    file = resolve(file)
    if not file.exists():
        raise missing(file)
    plan = load(file)
    path = vehicle if vehicle is not None else scenario_vehicle_path(plan, file)
    model = load_vehicle(path)
    with _about(path):
        plant = check_runnable(model, plan.simulation.dt, plan.simulation.limb_controller)
    return plan, model, path, plant


def _scenario_and_vehicle(file: Path, vehicle: Path | None) -> tuple[Scenario, Any, Path | None, PlantModel]:
    """Load a scenario and its vehicle (:func:`_plan_and_vehicle`)."""
    from bauv_cli.config.loading import load_scenario, missing_scenario_error, resolve_scenario_file

    return _plan_and_vehicle(file, vehicle, resolve_scenario_file, missing_scenario_error, load_scenario)


def mission_and_vehicle(file: Path, vehicle: Path | None) -> tuple[Mission, Any, Path | None, PlantModel]:
    """Load a mission and its vehicle (:func:`_plan_and_vehicle`)."""
    from bauv_cli.config.loading import load_mission, missing_mission_error, resolve_mission_file

    return _plan_and_vehicle(file, vehicle, resolve_mission_file, missing_mission_error, load_mission)


@app.command()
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
        from bauv_cli.io.files import check_output_dir
        from bauv_cli.io.trajectory import final_state_table, openloop_document, write_openloop
        from bauv_cli.simulation.openloop import run_open_loop

        target = check_output_dir(
            out or Path("outputs/openloop") / scenario_file.stem, inputs=(scenario_file, vehicle)
        )
        if plot:  # the figures' folder too, before a run that might take long
            check_output_dir(target / "figures", inputs=(scenario_file, vehicle))
        scenario, model, vehicle_path, plant = _scenario_and_vehicle(scenario_file, vehicle)
        start = time.perf_counter()
        with _progress(scenario.simulation.duration, scenario.name) as advance, _about(vehicle_path):
            run = run_open_loop(model, scenario, progress=advance, plant=plant)
        wall = time.perf_counter() - start
        document = openloop_document(run, wall, model.name)
        paths = write_openloop(target, run, document)
        console.print(final_state_table(document))
        _print_actuator(document["actuator"])
        _print_warning(run.fin_flow.warning())
        _say("wrote " + ", ".join(str(p) for p in paths))
        _plot_after(target, plot)

    _guarded(ctx, action)


#: Options of the ``bauv`` group that may be given anywhere on the line.
ANYWHERE_OPTIONS = ("--debug", "--quiet")


def _arguments(argv: list[str]) -> list[str]:
    """The command line with ``--debug`` and ``--quiet`` moved before the subcommand.

    Raises
    ------
    typer.Exit
        Code 2, after one line on stderr, for an empty ``--out`` (it would mean the current
        directory, never what is meant).
    """
    for index, arg in enumerate(argv):
        if arg == "--out=" or (arg == "--out" and index + 1 < len(argv) and argv[index + 1] == ""):
            error_console.print("bauv: --out: an empty path is not an output directory", markup=False)
            raise typer.Exit(code=2)
    given = [option for option in ANYWHERE_OPTIONS if option in argv]
    return [*given, *(arg for arg in argv if arg not in ANYWHERE_OPTIONS)]


def _is_click_error(exc: BaseException) -> bool:
    """A click-style error that knows how to show itself (usage errors, bad parameters, ...).

    Recognised by their public interface (``exit_code`` and ``format_message()``), whichever
    click (typer's vendored one or the click package) raised them.
    """
    return isinstance(getattr(exc, "exit_code", None), int) and callable(getattr(exc, "format_message", None))


def _report_unexpected(exc: BaseException, debug: bool) -> int:
    """Print an exception that escaped a command; return the exit code.

    ``bauv`` alone prints the help (0); a usage error its one line (2, as click says); anything
    else is a bug of bauv: one line naming it (1), the traceback with ``--debug``.
    """
    if _is_click_error(exc):
        names = {cls.__name__ for cls in type(exc).__mro__}
        if "NoArgsIsHelpError" in names:
            console.print(exc.format_message(), markup=False, highlight=False)  # type: ignore[attr-defined]
            return 0
        ctx = getattr(exc, "ctx", None)
        prefix = f"{ctx.command_path}: " if ctx is not None else "bauv: "
        message = " ".join(exc.format_message().split())  # type: ignore[attr-defined]
        error_console.print(visible(prefix + message), markup=False, highlight=False)
        return int(exc.exit_code)  # type: ignore[attr-defined]
    if debug:
        traceback.print_exception(exc)
    text = " ".join(str(exc).split())
    hint = "" if debug else "; run with --debug for the traceback"
    error_console.print(
        visible(f"internal error: {type(exc).__name__}: {text}{hint}"), markup=False, highlight=False
    )
    return 1


def main() -> None:
    """Console-script entry point: usage errors, like bad files, are one line and exit 2.

    Anything else that escapes a command is one line too (``internal error: ...``) and exit 1.
    """
    signal.signal(signal.SIGTERM, _terminate)
    signal.signal(signal.SIGINT, signal.default_int_handler)  # even when started in the background
    argv = sys.argv[1:]
    try:
        command = typer.main.get_command(app)
        code = command.main(args=_arguments(argv), prog_name="bauv", standalone_mode=False)
    except typer.Exit as exc:  # raised outside the command (the line checks of _arguments)
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):  # pragma: no cover - click turns these into Exit(130)
        sys.exit(INTERRUPTED)
    except Exception as exc:
        sys.exit(_report_unexpected(exc, debug="--debug" in argv))
    sys.exit(code if isinstance(code, int) else 0)
