"""The open-loop figures (the paper's Figures 14-17): the path, displacements, β and the wrench.

The forces and moments are drawn over a 10 s window in the middle of the run, as the paper
does "to avoid the loss of detail" (for its 60 s runs: 25-35 s, which holds the
dorsoventral scenario's switch at 30 s); β is drawn over the whole run and over that window.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from bauv_cli.figures.panels import LABELS, horizontal_path, path_3d, stacked, wrench_grid, zoom_window
from bauv_cli.figures.power import has_power, power
from bauv_cli.figures.style import PATH, new_figure, plot_series, set_title
from bauv_cli.io.results import ResultSet


def view_3d(result: ResultSet) -> Figure:
    """The path in an isometric 3-D view (Figures 14a, 16a)."""
    figure = new_figure()
    path_3d(figure, result.series).legend(loc="upper left")
    set_title(figure, result.name, "trajectory, isometric view")
    return figure


def top_view(result: ResultSet) -> Figure:
    """The path seen from above (Figures 14b, 16b)."""
    figure = new_figure()
    axes = figure.subplots()
    horizontal_path(axes, result.series)
    axes.legend(loc="best")
    set_title(figure, result.name, "horizontal trajectory (top view)")
    return figure


def position(result: ResultSet) -> Figure:
    """The linear displacements x, y, z (Figures 14c-e, 16c-e)."""
    figure = new_figure()
    stacked(figure, result.series, ("x", "y", "z"))
    set_title(figure, result.name, "linear displacement x, y, z")
    return figure


def attitude(result: ResultSet) -> Figure:
    """The angular displacements φ, θ, ψ (Figures 14f-h, 16f-h)."""
    figure = new_figure()
    stacked(figure, result.series, ("phi", "theta", "psi"))
    set_title(figure, result.name, "angular displacement φ, θ, ψ")
    return figure


def beta(result: ResultSet) -> Figure:
    """The fin angle β(t), the whole run above and the 10 s window below (Figures 15a, 17a)."""
    series = result.series
    t, angle = series["t"], np.degrees(series["beta"])
    start, end = zoom_window(t)
    figure = new_figure()
    whole, zoom = figure.subplots(2, 1)
    plot_series(whole, t, angle, color=PATH)
    whole.axvspan(start, end, color=PATH, alpha=0.08, label=f"window {start:g}–{end:g} s (below)")
    whole.legend(loc="upper right")
    inside = (t >= start) & (t <= end)
    plot_series(zoom, t[inside], angle[inside], color=PATH)
    for ax in (whole, zoom):
        ax.set_ylabel(LABELS["beta"])
        ax.set_xlabel(LABELS["t"])
    set_title(figure, result.name, "caudal-fin angle β(t)")
    return figure


def wrench(result: ResultSet) -> Figure:
    """The propulsion forces and moments over the 10 s window (Figures 15b-g, 17b-g)."""
    start, end = zoom_window(result.series["t"])
    figure = new_figure()
    wrench_grid(figure, result.series, window=(start, end))
    set_title(figure, result.name, f"propulsion forces and moments, {start:g}–{end:g} s")
    return figure


#: The open-loop figures by file name (without extension), in drawing order.
FIGURES = {
    "openloop_3d": view_3d,
    "openloop_top_view": top_view,
    "openloop_position": position,
    "openloop_attitude": attitude,
    "openloop_beta": beta,
    "openloop_wrench": wrench,
}


def figures_of(result: ResultSet) -> dict:
    """The figures of an open-loop directory: :data:`FIGURES`, and the power figure if it has one."""
    return {**FIGURES, "openloop_power": power} if has_power(result) else dict(FIGURES)
