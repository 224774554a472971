"""The ``bauv`` application: the Typer app, its group options, the commands' registration, ``main``.

Each command lives in a module of its own (:mod:`.coeffs`, :mod:`.sweep`, :mod:`.openloop`,
:mod:`.mission`, :mod:`.calibrate`, :mod:`.campaign`, :mod:`.tools` for validate, report and
warm, :mod:`.plot`), all built on :mod:`.common`; this module imports them and registers their
commands (none of them imports this one). :func:`main` turns whatever escapes a command into
one line: a usage error exit 2, anything unexpected ``internal error: ...`` exit 1.
"""

from __future__ import annotations

import signal
import sys
import traceback
import warnings
from typing import Annotated

import typer

from bauv_cli.cli import calibrate, campaign, coeffs, common, maneuver, mission, openloop, plot, sweep, tools
from bauv_cli.io.text import visible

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
        "  bauv mission dive-tour       a 3-D mission on the trimmed vehicle (bauv-trimmed)\n"
        "  bauv maneuver turning-circle   advance, transfer, tactical diameter (also zigzag)\n"
        "  bauv maneuver speed          the speed-power curve: speed, power, COT per frequency\n"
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


# the commands, in the order of the paper's sets and then the tools
for command in (
    coeffs.coeffs, sweep.sweep, openloop.openloop, mission.mission, maneuver.maneuver,
    calibrate.calibrate, campaign.campaign, tools.validate, tools.report, tools.warm, plot.plot,
):  # fmt: skip
    app.command()(command)


def _show_version(value: bool | None) -> None:
    if value:
        from importlib.metadata import version as package_version

        common.console.print(f"bauv {package_version('bauv')}", markup=False, highlight=False)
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
    ctx.obj = common.CliOptions(debug=debug, quiet=quiet)
    common.notice_console.quiet = quiet
    if quiet:  # the libraries' warnings too (numba, dask, matplotlib)
        warnings.simplefilter("ignore")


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
            common.error_console.print("bauv: --out: an empty path is not an output directory", markup=False)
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
            common.console.print(exc.format_message(), markup=False, highlight=False)  # type: ignore[attr-defined]
            return 0
        ctx = getattr(exc, "ctx", None)
        prefix = f"{ctx.command_path}: " if ctx is not None else "bauv: "
        message = " ".join(exc.format_message().split())  # type: ignore[attr-defined]
        common.error_console.print(visible(prefix + message), markup=False, highlight=False)
        return int(exc.exit_code)  # type: ignore[attr-defined]
    if debug:
        traceback.print_exception(exc)
    text = " ".join(str(exc).split())
    hint = "" if debug else "; run with --debug for the traceback"
    common.error_console.print(
        visible(f"internal error: {type(exc).__name__}: {text}{hint}"), markup=False, highlight=False
    )
    return 1


def main() -> None:
    """Console-script entry point: usage errors, like bad files, are one line and exit 2.

    Anything else that escapes a command is one line too (``internal error: ...``) and exit 1.
    """
    signal.signal(signal.SIGTERM, common.terminate)
    signal.signal(signal.SIGINT, signal.default_int_handler)  # even when started in the background
    argv = sys.argv[1:]
    try:
        command = typer.main.get_command(app)
        code = command.main(args=_arguments(argv), prog_name="bauv", standalone_mode=False)
    except typer.Exit as exc:  # raised outside the command (the line checks of _arguments)
        sys.exit(exc.exit_code)
    except (typer.Abort, KeyboardInterrupt):  # pragma: no cover - click turns these into Exit(130)
        sys.exit(common.INTERRUPTED)
    except Exception as exc:
        sys.exit(_report_unexpected(exc, debug="--debug" in argv))
    sys.exit(code if isinstance(code, int) else 0)
