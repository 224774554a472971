"""Panels the mission and open-loop figures share: the path from above and in 3-D, time series.

Views follow the earth frame (north-east-down): from above, y (east) points right and x
(north) up, so the picture is a map seen from the surface; in 3-D the depth z grows downwards.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d import Axes3D

from bauv_cli.figures.style import PATH, plot_series, stride, time_marks

#: Axis labels: symbol and unit of every column drawn (angles drawn in degrees).
LABELS = {
    "x": r"$x$ [m]", "y": r"$y$ [m]", "z": r"$z$ [m] (down)",
    "phi": r"$\phi$ [°]", "theta": r"$\theta$ [°]", "psi": r"$\psi$ [°]",
    "beta": r"$\beta$ [°]", "F_X": r"$F_X$ [N]", "F_Y": r"$F_Y$ [N]", "F_Z": r"$F_Z$ [N]",
    "K": r"$K$ [N·m]", "M": r"$M$ [N·m]", "N": r"$N$ [N·m]", "t": r"$t$ [s]",
}  # fmt: skip
ANGLES = ("phi", "theta", "psi", "beta", "psi_d", "heading_error")
WRENCH = ("F_X", "F_Y", "F_Z", "K", "M", "N")
#: Span of the force and moment zoom of the open-loop figures (the paper shows 10 s) [s].
ZOOM_SPAN = 10.0


def shown(series: dict[str, np.ndarray], name: str) -> np.ndarray:
    """A column in the unit it is drawn in: angles in degrees, the rest as stored (SI)."""
    return np.degrees(series[name]) if name in ANGLES else series[name]


def horizontal_path(axes: Axes, series: dict[str, np.ndarray], label: str = "path") -> None:
    """The path seen from above (y east to the right, x north up), start and end marked."""
    index = stride(len(series["t"]))
    x, y = series["x"], series["y"]
    axes.plot(y[index], x[index], color=PATH, label=label)
    axes.plot(y[0], x[0], "o", color=PATH, markersize=7, label="start")
    axes.plot(y[-1], x[-1], "s", color=PATH, markersize=6, markerfacecolor="white", label="end")
    axes.set_xlabel(r"$y$ [m] (east)")
    axes.set_ylabel(r"$x$ [m] (north)")
    axes.set_aspect("equal", adjustable="datalim")


def path_3d(figure: Figure, series: dict[str, np.ndarray], points: np.ndarray | None = None) -> Axes3D:
    """The path in an isometric 3-D view: east, north, and depth growing downwards.

    East and north share one scale; depth is scaled on its own (a run dives centimetres
    while it swims metres). ``points`` (rows of x, y, z: waypoints) are kept in view.
    """
    axes = figure.add_subplot(projection="3d")
    index = stride(len(series["t"]))
    x, y, z = series["x"], series["y"], series["z"]
    axes.plot(y[index], x[index], z[index], color=PATH, label="path")
    axes.scatter([y[0]], [x[0]], [z[0]], color=PATH, s=40, label="start", depthshade=False)
    axes.set_xlabel(r"$y$ [m] (east)", labelpad=8)
    axes.set_ylabel(r"$x$ [m] (north)", labelpad=8)
    axes.set_zlabel(r"$z$ [m] (down)", labelpad=10)
    every = np.column_stack([x, y, z]) if points is None else np.vstack([np.column_stack([x, y, z]), points])
    low, high = every.min(axis=0), every.max(axis=0)
    middle, half = 0.5 * (low + high), 0.5 * max(float(np.max(high[:2] - low[:2])), 0.1)
    axes.set_xlim(middle[1] - half, middle[1] + half)
    axes.set_ylim(middle[0] - half, middle[0] + half)
    pad = max(0.05 * (high[2] - low[2]), 0.005)
    axes.set_zlim(high[2] + pad, low[2] - pad)  # depth grows downwards
    axes.view_init(elev=30.0, azim=-135.0)
    axes.set_box_aspect((1.0, 1.0, 0.6), zoom=0.9)
    return axes


def stacked(
    figure: Figure, series: dict[str, np.ndarray], names: Sequence[str], marks: Sequence[float] = ()
) -> list[Axes]:
    """One panel per column, stacked over a shared time axis, with optional time marks."""
    grid = figure.subplots(len(names), 1, sharex=True, squeeze=False)
    axes = list(grid[:, 0])
    for ax, name in zip(axes, names, strict=True):
        plot_series(ax, series["t"], shown(series, name), color=PATH)
        ax.set_ylabel(LABELS[name])
        time_marks(ax, list(marks))
    axes[-1].set_xlabel(LABELS["t"])
    return axes


def zoom_window(t: np.ndarray, span: float = ZOOM_SPAN) -> tuple[float, float]:
    """A ``span`` long window centred on the middle of the run (the whole run if shorter)."""
    first, last = float(t[0]), float(t[-1])
    if last - first <= span:
        return first, last
    middle = 0.5 * (first + last)
    return middle - 0.5 * span, middle + 0.5 * span


def wrench_grid(
    figure: Figure,
    series: dict[str, np.ndarray],
    window: tuple[float, float] | None = None,
    marks: Sequence[float] = (),
) -> list[Axes]:
    """The propulsion wrench: forces on the top row, moments below, over ``window`` if given."""
    t = series["t"]
    inside = np.ones(len(t), dtype=bool) if window is None else (t >= window[0]) & (t <= window[1])
    grid = figure.subplots(2, 3, sharex=True)
    for ax, name in zip(grid.flat, WRENCH, strict=True):
        plot_series(ax, t[inside], series[name][inside], color=PATH)
        ax.set_ylabel(LABELS[name])
        ax.axhline(0.0, color="black", linewidth=0.6)
        time_marks(ax, [m for m in marks if window is None or window[0] <= m <= window[1]])
    for ax in grid[1]:
        ax.set_xlabel(LABELS["t"])
    return list(grid.flat)


def horizontal_track_distance(series: dict[str, np.ndarray]) -> np.ndarray:
    """The distance travelled seen from above, along the path, at every sample [m]."""
    steps = np.hypot(np.diff(series["x"]), np.diff(series["y"]))
    return np.concatenate(([0.0], np.cumsum(steps)))


def wire_sphere(axes: Axes3D, centre: Sequence[float], radius: float, color: str, label: str | None) -> None:
    """A wireframe sphere of ``radius`` about ``centre`` (x, y, z) in a :func:`path_3d` view."""
    polar, azimuth = np.mgrid[0.0 : np.pi : 9j, 0.0 : 2.0 * np.pi : 17j]
    x = centre[0] + radius * np.sin(polar) * np.cos(azimuth)
    y = centre[1] + radius * np.sin(polar) * np.sin(azimuth)
    z = centre[2] + radius * np.cos(polar)
    axes.plot_wireframe(y, x, z, color=color, linewidth=0.5, alpha=0.6, label=label)
