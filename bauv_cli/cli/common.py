"""What every ``bauv`` command shares: the consoles, the options, the one-line error helpers.

Results go to stdout (:data:`console`); warnings, notices and progress to stderr through
:data:`notice_console`, which ``--quiet`` silences; errors to stderr (:data:`error_console`),
always. Every command runs its work through :func:`guarded`, which prints bad input as one
line (``FILE: field.path: problem``) and exits 2, a failed run as one line and exit 1. The
command modules import this module (``from bauv_cli.cli import common``) and nothing else of
the CLI: :mod:`bauv_cli.cli.app` imports them and registers their commands.
"""

from __future__ import annotations

import math
import os
import sys
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn

import typer
from rich.console import Console

# Only light modules here: ``bauv --help`` must not load the physics (numba, scipy, the
# schemas). Each command imports what it needs when it runs.
from bauv_cli.config.errors import InputError, SimulationError
from bauv_cli.io.text import literal, visible

if TYPE_CHECKING:
    from bauv_cli.config.scenario import Scenario
    from bauv_cli.dynamics.plant import PlantModel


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


console = _Console(emoji=False)  # a name like "FILE.py:Class:" is text, not an emoji code

error_console = Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)

#: Warnings, notices and progress bars (stderr); ``--quiet`` makes it print nothing.
notice_console = Console(stderr=True, highlight=False, soft_wrap=True, emoji=False)


@dataclass(frozen=True)
class CliOptions:
    """Options of the ``bauv`` group, carried to the commands in the click context (no globals).

    ``quiet`` is also applied to :data:`notice_console` when the options are read.
    """

    debug: bool = False
    quiet: bool = False


def options(ctx: typer.Context) -> CliOptions:
    """The group's options (``--debug``, ``--quiet``) carried in the click context."""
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


def number_in(low: float, high: float) -> Callable[[float], float]:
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


def terminate(signum: int, frame: object) -> None:
    """The SIGTERM handler: stop as SIGINT does (:class:`Terminated`)."""
    raise Terminated


#: Exit codes of a run stopped by SIGINT and SIGTERM (128 + the signal number).
INTERRUPTED, TERMINATED = 130, 143


def fail(message: str) -> NoReturn:
    """Print ``message`` as the one line of bad input on stderr and exit 2."""
    error_console.print(visible(message), markup=False, highlight=False)
    raise typer.Exit(code=2)


def say(text: str) -> None:
    """Print a line of plain text (paths, names, values from the user) literally."""
    console.print(visible(text), markup=False, highlight=False, soft_wrap=True)


def said_wrote(paths: Sequence[Path]) -> None:
    """The last line of a command that wrote results: ``wrote PATH, PATH``."""
    say("wrote " + ", ".join(str(p) for p in paths))


def output_dir(out: Path, inputs: Sequence[Path | None], plot: bool = False) -> Path:
    """Check the output directory (and, with ``--plot``, its ``figures/``) before any run.

    Both are checked before a run that might take long; ``inputs`` are the files the command
    reads, which no result may replace (:func:`bauv_cli.io.files.check_output_dir`).
    """
    from bauv_cli.io.files import check_output_dir

    target = check_output_dir(out, inputs=tuple(inputs))
    if plot:
        check_output_dir(target / "figures", inputs=tuple(inputs))
    return target


def note(text: str) -> None:
    """Print a notice (what a run is about to do) on stderr; nothing under ``--quiet``."""
    notice_console.print(visible(text), markup=False, highlight=False)


def repair_kernel_cache() -> None:
    """Remove damaged files of numba's cache before the first kernel call, and say so.

    Then checks the compiled core shipped with the package (:mod:`bauv_cli.simulation.shipped`):
    copied where numba caches when that is not the package (a read-only install), retired
    with a notice when built for another numba, numpy, Python or CPU.
    """
    from bauv_cli.dynamics.jit import compiled_core

    core = compiled_core()
    if core.module is not None:
        return  # the ahead-of-time core runs the kernels: numba's cache is not read
    from bauv_cli.simulation.cache import repair_kernel_cache
    from bauv_cli.simulation.shipped import use_shipped_cache

    unusable = (
        f"the ahead-of-time core shipped with bauv cannot be used here ({core.reason}): numba runs them"
        if core.shipped else None
    )  # fmt: skip
    for notice in (unusable, repair_kernel_cache().notice(), use_shipped_cache()):
        if notice:
            notice_console.print(notice, markup=False, highlight=False)


def compile_notice(run: str = "swim") -> bool:
    """Say so when this run will compile the simulation core (its kernels are not cached yet).

    Repairs a damaged cache first (a damaged file would fail the first kernel call). ``run``
    is the kind of run (:func:`bauv_cli.simulation.warm.run_kernels`): only the kernels it
    calls are checked, so the notice stops once they are cached. Returns whether it compiles.
    """
    from bauv_cli.dynamics.jit import compiled_core

    if compiled_core().module is not None:
        return False  # the ahead-of-time core shipped with bauv: nothing compiles
    from bauv_cli.simulation.warm import kernels_cached, run_kernels

    repair_kernel_cache()
    if kernels_cached(run_kernels(run)):
        return False
    notice_console.print(
        "compiling the simulation core (first run on this machine, about 20 s; "
        "`bauv warm` does it ahead of time)...",
        markup=False, highlight=False,
    )  # fmt: skip
    return True


@contextmanager
def about(file: Path | None) -> Iterator[None]:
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


#: What drawing or printing a damaged result raises: a missing, mistyped or extreme field,
#: or a value rich cannot render (``rich.errors.ConsoleError``, imported when it happens).
DAMAGED_RESULT_ERRORS = (LookupError, AttributeError, TypeError, ValueError, ArithmeticError)


@contextmanager
def reported(file: Path) -> Iterator[None]:
    """A result file the tables or figures cannot show (a damaged field) is bad input, one line.

    The files were checked when read (bounded, finite, of their schema); what still fails
    while printing or drawing them is a field altered to another type or an extreme value.
    ``--debug`` shows the traceback.
    """
    from rich.errors import ConsoleError

    try:
        yield
    except (*DAMAGED_RESULT_ERRORS, ConsoleError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(file, "", f"incomplete or altered result file ({str(exc)[:200]!r})") from None


@contextmanager
def result_fields(file: Path) -> Iterator[None]:
    """A result file that lacks a field the tables need is bad input, not a crash."""
    try:
        yield
    except (LookupError, AttributeError, TypeError, ValueError) as exc:
        raise InputError(file, "", f"incomplete or altered result file ({exc!r})") from None


def guarded(ctx: typer.Context, action: Callable[[], Any], *, every_problem: bool = False) -> Any:
    """Run ``action``; turn bad input into one line and exit code 2, a failed run into 1.

    With ``every_problem`` (``bauv validate``), bad input prints every problem, one a line.
    """
    debug = options(ctx).debug
    try:
        return action()
    except InputError as exc:
        if debug:
            traceback.print_exc()
        lines = exc.lines() if every_problem else [exc.one_line()]
        for line in lines[:-1]:
            error_console.print(visible(line), markup=False, highlight=False)
        fail(lines[-1])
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


@contextmanager
def progress(total: float, label: str, run: str = "swim") -> Iterator[Callable[[float], None]]:
    """A progress bar over simulated time; yields the callback the simulation calls.

    Says first when the run (of kind ``run``, see :func:`compile_notice`) will compile the
    simulation core. Neither under ``--quiet``.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    compile_notice(run)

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


def print_warning(warning: str | None) -> None:
    """One warning line on stderr (nothing under ``--quiet``)."""
    if warning:
        notice_console.print(f"[yellow]warning:[/] {literal(warning)}", highlight=False, soft_wrap=True)


def actuator_warning(block: dict[str, Any]) -> str | None:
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


def print_actuator(block: dict[str, Any]) -> None:
    """The actuator table (stdout), then one warning line for what it cannot do (stderr)."""
    from bauv_cli.io.tables import actuator_table

    console.print(actuator_table(block))
    print_warning(actuator_warning(block))


@contextmanager
def spinner(text: str) -> Iterator[None]:
    """A spinner with ``text`` on stderr while the block runs (none under ``--quiet``)."""
    if notice_console.quiet:
        yield
        return
    with notice_console.status(text):
        yield


def plan_and_vehicle(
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
    with about(path):
        plant = check_runnable(model, plan.simulation.dt, plan.simulation.limb_controller)
    return plan, model, path, plant


def scenario_and_vehicle(file: Path, vehicle: Path | None) -> tuple[Scenario, Any, Path | None, PlantModel]:
    """Load a scenario and its vehicle (:func:`plan_and_vehicle`)."""
    from bauv_cli.config.loading import load_scenario, missing_scenario_error, resolve_scenario_file

    return plan_and_vehicle(file, vehicle, resolve_scenario_file, missing_scenario_error, load_scenario)


def checked_depths(prepared: Any) -> Any:
    """The mission's depth verdict (:func:`bauv_cli.api.runs.check_depths`), with a spinner while measuring.

    Raises
    ------
    InputError
        When a waypoint lies deeper than the vehicle, too buoyant for its fin and hull lift,
        can go (``waypoints.<index>``: net buoyancy against the vertical authority).
    """
    from bauv_cli.api.runs import check_depths
    from bauv_cli.guidance.vertical import is_cached, surface_layer

    plan, vehicle = prepared.mission, prepared.vehicle.model
    deep = any(point[2] > surface_layer(vehicle, plan.guidance.radius) for point in plan.waypoints)
    if deep and vehicle.mass.B > vehicle.mass.W and not is_cached(vehicle):
        # a spinner, not a notice line: a refusal stays one line on stderr
        with spinner("measuring the vehicle's vertical authority (a short dive trial, once, cached)"):
            return check_depths(prepared)
    return check_depths(prepared)
