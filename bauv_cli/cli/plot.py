"""``bauv plot``: the paper-style figures of a result directory, and ``--plot`` after a run.

The figures package (and matplotlib) is imported only when figures are drawn, so that
``bauv --help`` stays fast.
"""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer

from bauv_cli.cli import common


class FigureFormat(StrEnum):
    """File format of the figures."""

    png = "png"
    svg = "svg"
    pdf = "pdf"


def draw_figures(directory: Path, fmt: str = "png") -> list[Path]:
    """Draw every figure of a result directory into ``directory/figures`` and say so.

    Raises
    ------
    InputError
        The directory cannot be read as a mission, open-loop, sweep or campaign result.
    """
    from bauv_cli.figures import render_directory

    paths = render_directory(directory, fmt)
    names = ", ".join(path.name for path in paths)
    common.say(f"wrote {len(paths)} figures to {directory / 'figures'}: {names}")
    return paths


def plot_after(target: Path, plot: bool) -> None:
    """Draw the figures of the result just written when ``--plot`` was given."""
    if plot:
        draw_figures(target)


def plot(
    ctx: typer.Context,
    directory: Annotated[
        Path,
        typer.Argument(
            help="A mission, open-loop, sweep or campaign result directory written by bauv.", metavar="DIR"
        ),
    ],
    fmt: Annotated[
        FigureFormat, typer.Option("--format", help="File format of the figures.")
    ] = FigureFormat.png,
) -> None:
    """Draw the paper-style figures of a result directory into DIR/figures/.

    Reads only the result files (summary.json and trajectory.csv, sweep.json and sweep.csv,
    or campaign.json), checked against the summary's checksums: regular files inside DIR only,
    each of the size its summary recorded and at most 1 GiB. A directory it cannot read is
    refused with one line and exit 2, and gets no figures. Every figure is 1200 x 780 px in
    PNG; long series are decimated for drawing only.

    \b
    mission (Figures 18-20): mission_top_view, mission_3d, mission_beta,
      mission_distance, mission_heading, mission_position, mission_wrench
    open loop (Figures 14-17): openloop_3d, openloop_top_view, openloop_position,
      openloop_attitude, openloop_beta, openloop_wrench
    sweep (Figures 11-13): sweep_beta, sweep_thrust, sweep_moment, sweep_means
    campaign: campaign_axes (mean E_rel and arrivals against each axis), campaign_map
      (both over the first two axes; campaigns of two axes or more)

    Example: bauv plot outputs/mission/paper-table5

    Example: bauv plot outputs/sweep/sideways --format svg

    Example: bauv mission paper-table5 --plot (the run, then its figures)
    """  # noqa: D301 - \b is click's no-rewrap marker

    def action() -> None:
        with common.reported(directory):
            draw_figures(directory, fmt.value)

    common.guarded(ctx, action)
