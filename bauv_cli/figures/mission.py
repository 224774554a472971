"""The mission figures (the paper's Figures 18-20, and 19 for the wrench).

Every builder takes the :class:`~bauv_cli.io.results.ResultSet` of a mission directory and
returns a figure; the time series carry dotted lines at each waypoint's arrival. A mission that
leaves the surface (a waypoint below z = 0, or a trajectory whose depth spans more than
:data:`DEPTH_SPAN`) also gets the depth figures (issue 19, item 5): depth against time with the
active waypoint's depth, a side view, and the 3-D view with the arrival spheres
(:func:`figures_of`); planar missions keep their figure set.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from bauv_cli.figures.panels import (
    LABELS,
    horizontal_path,
    horizontal_track_distance,
    path_3d,
    stacked,
    wire_sphere,
    wrench_grid,
)
from bauv_cli.figures.power import has_power, power
from bauv_cli.figures.style import (
    DESIRED,
    MARK,
    PATH,
    WAYPOINT,
    new_figure,
    plot_series,
    set_title,
    stride,
    time_marks,
)
from bauv_cli.io.results import LegRow, MissionFields, ResultSet


def _fields(result: ResultSet) -> MissionFields:
    assert result.mission is not None, "a mission result carries its mission fields"
    return result.mission


def _arrivals(fields: MissionFields) -> list[float]:
    return [leg.arrival_time for leg in fields.legs if leg.arrival_time is not None]


def _number(value: float | None, digits: int, unit: str) -> str:
    return "–" if value is None else f"{value:.{digits}f} {unit}"


def leg_line(leg: LegRow) -> str:
    """One leg of the table, for a legend: I_D, R_D, E_rel, E_d and arrival time."""
    state = f"at {leg.arrival_time:.1f} s" if leg.arrival_time is not None else "not reached"
    return (
        f"leg {leg.index}: $I_D$ {leg.ideal_distance:.2f} m, $R_D$ {_number(leg.real_distance, 2, 'm')}, "
        f"$E_{{rel}}$ {_number(leg.efficiency, 1, '%')}, "
        f"closest $E_d$ {_number(leg.accuracy, 3, 'm')}, {state}"
    )


def _means(fields: MissionFields) -> str:
    status = "all waypoints reached" if fields.completed else "not completed"
    efficiency = _number(fields.average_efficiency, 1, "%")
    return f"{status}; mean E_rel {efficiency}, mean closest E_d {_number(fields.average_accuracy, 3, 'm')}"


def top_view(result: ResultSet) -> Figure:
    """The horizontal trajectory, the waypoints with their radius, the ideal legs, the table."""
    fields = _fields(result)
    figure = new_figure()
    axes = figure.subplots()
    corners = [fields.start, *fields.waypoints]
    north = [p[0] for p in corners]
    east = [p[1] for p in corners]
    axes.plot(east, north, "--", color=MARK, linewidth=1.0, label="ideal legs ($I_D$)")
    horizontal_path(axes, result.series)
    for k, (x, y, _) in enumerate(fields.waypoints, start=1):
        axes.add_patch(Circle((y, x), fields.radius, fill=False, color=WAYPOINT, linewidth=1.2))
        axes.plot(y, x, "x", color=WAYPOINT, markersize=8, label="waypoint, radius" if k == 1 else None)
        axes.annotate(f"W{k}", (y, x), textcoords="offset points", xytext=(6, 6), color=WAYPOINT)
    axes.legend(loc="best")
    rows = [Line2D([], [], linestyle="none", label=leg_line(leg)) for leg in fields.legs]
    figure.legend(handles=rows, loc="outside lower center", ncols=2 if len(rows) > 1 else 1,
                  handlelength=0.0, handletextpad=0.0, title="leg table")  # fmt: skip
    set_title(figure, result.name, f"horizontal trajectory ({_means(fields)})")
    return figure


def view_3d(result: ResultSet) -> Figure:
    """The trajectory in an isometric 3-D view, with the waypoints."""
    fields = _fields(result)
    figure = new_figure()
    points = np.array(fields.waypoints)
    axes = path_3d(figure, result.series, points)
    axes.scatter(points[:, 1], points[:, 0], points[:, 2], color=WAYPOINT, marker="x", s=50,
                 label="waypoints", depthshade=False)  # fmt: skip
    axes.legend(loc="upper left")
    set_title(figure, result.name, "trajectory, isometric view")
    return figure


def beta(result: ResultSet) -> Figure:
    """The fin angle β(t) over the mission (Figure 18b/20b)."""
    figure = new_figure()
    axes = figure.subplots()
    series = result.series
    plot_series(axes, series["t"], np.degrees(series["beta"]), color=PATH, label=r"$\beta$")
    time_marks(axes, _arrivals(_fields(result)), "waypoint reached")
    axes.set_xlabel(LABELS["t"])
    axes.set_ylabel(LABELS["beta"])
    axes.legend(loc="upper right")
    set_title(figure, result.name, "caudal-fin angle β(t)")
    return figure


def distance(result: ResultSet) -> Figure:
    """The distance to the current waypoint E_d(t), with the radius line (Figure 18c/20c)."""
    fields = _fields(result)
    figure = new_figure()
    axes = figure.subplots()
    series = result.series
    plot_series(axes, series["t"], series["E_d"], color=PATH, label=r"$E_d$ (3-D) to the current waypoint")
    axes.axhline(fields.radius, color=DESIRED, linestyle="--", label=f"radius {fields.radius:g} m")
    time_marks(axes, _arrivals(fields), "waypoint reached")
    axes.set_xlabel(LABELS["t"])
    axes.set_ylabel(r"$E_d$ [m]")
    axes.set_ylim(bottom=0.0)
    axes.legend(loc="upper right")
    set_title(figure, result.name, "distance to the waypoint E_d(t)")
    return figure


def _desired_beside(psi: np.ndarray, error: np.ndarray) -> np.ndarray:
    """ψ_d drawn on ψ's branch (ψ + the wrapped error), broken where it jumps by a turn."""
    desired = psi + error
    jumps = np.abs(np.diff(desired)) > np.pi
    desired[1:][jumps] = np.nan
    return desired


def heading(result: ResultSet) -> Figure:
    """ψ and ψ_d above, the heading error below (Figure 18d/20d)."""
    series = result.series
    figure = new_figure()
    top, bottom = figure.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    t, psi, error = series["t"], series["psi"], series["heading_error"]
    plot_series(top, t, np.degrees(psi), color=PATH, label=r"$\psi$")
    index = stride(len(t))
    desired = np.degrees(_desired_beside(psi[index], error[index]))
    top.plot(t[index], desired, color=DESIRED, linestyle="--", label=r"$\psi_d$")
    top.set_ylabel(r"$\psi$, $\psi_d$ [°]")
    top.legend(loc="best")
    plot_series(bottom, t, np.degrees(error), color=PATH, label=r"$\psi_d - \psi$")
    bottom.axhline(0.0, color="black", linewidth=0.6)
    bottom.set_ylabel(r"$\psi_d - \psi$ [°]")
    bottom.set_xlabel(LABELS["t"])
    for ax in (top, bottom):
        time_marks(ax, _arrivals(_fields(result)))
    set_title(figure, result.name, "heading ψ, desired heading ψ_d and heading error")
    return figure


def position(result: ResultSet) -> Figure:
    """x, y and z over time (Figure 18e-g/20e-g)."""
    figure = new_figure()
    stacked(figure, result.series, ("x", "y", "z"), _arrivals(_fields(result)))
    set_title(figure, result.name, "position x, y, z over time")
    return figure


def wrench(result: ResultSet) -> Figure:
    """The propulsion forces and moments over the mission (Figure 19)."""
    figure = new_figure()
    wrench_grid(figure, result.series, marks=_arrivals(_fields(result)))
    set_title(figure, result.name, "propulsion forces and moments on the body (about the CB)")
    return figure


#: The mission figures by file name (without extension), in drawing order.
FIGURES = {
    "mission_top_view": top_view,
    "mission_3d": view_3d,
    "mission_beta": beta,
    "mission_distance": distance,
    "mission_heading": heading,
    "mission_position": position,
    "mission_wrench": wrench,
}


# -- depth (issue 19, item 5) -----------------------------------------------------------------------
#: A trajectory whose depth spans more than this leaves the surface, even to planar waypoints [m].
DEPTH_SPAN = 0.1


def leaves_surface(result: ResultSet) -> bool:
    """Whether a mission has a waypoint below the surface or a trajectory that dives."""
    fields = _fields(result)
    z = result.series["z"]
    return any(w[2] > 0.0 for w in fields.waypoints) or float(np.ptp(z)) > DEPTH_SPAN


def _active_waypoint(result: ResultSet) -> np.ndarray:
    """The index (0-based) of the waypoint in force at every sample."""
    count = len(_fields(result).waypoints)
    return np.clip(np.rint(result.series["waypoint"]).astype(int) - 1, 0, count - 1)


def depth(result: ResultSet) -> Figure:
    """Depth z(t), the active waypoint's depth as a level, its radius band and the arrivals."""
    fields = _fields(result)
    series = result.series
    figure = new_figure()
    axes = figure.subplots()
    t = series["t"]
    plot_series(axes, t, series["z"], color=PATH, label="vehicle $z$")
    target = np.array([w[2] for w in fields.waypoints])[_active_waypoint(result)]
    axes.plot(t, target, color=WAYPOINT, drawstyle="steps-post", label="active waypoint's $z$")
    axes.fill_between(t, target - fields.radius, target + fields.radius, color=WAYPOINT, alpha=0.12,
                      step="post", linewidth=0.0, label=f"± radius {fields.radius:g} m")  # fmt: skip
    time_marks(axes, _arrivals(fields), "waypoint reached")
    axes.invert_yaxis()  # depth grows downwards
    axes.set_xlabel(LABELS["t"])
    axes.set_ylabel(LABELS["z"])
    axes.legend(loc="best")
    set_title(figure, result.name, f"depth z(t) and the waypoints' depths ({_means(fields)})")
    return figure


def side_view(result: ResultSet) -> Figure:
    """Depth against the distance travelled seen from above; each waypoint where it was nearest."""
    fields = _fields(result)
    series = result.series
    figure = new_figure()
    axes = figure.subplots()
    along = horizontal_track_distance(series)
    index = stride(len(along))
    axes.plot(along[index], series["z"][index], color=PATH, label="path")
    active = _active_waypoint(result)
    for k, (x, y, z) in enumerate(fields.waypoints):
        mine = np.flatnonzero(active == k)
        if not len(mine):
            continue
        gap = np.sqrt(
            (series["x"][mine] - x) ** 2 + (series["y"][mine] - y) ** 2 + (series["z"][mine] - z) ** 2
        )
        at = along[mine[int(np.argmin(gap))]]
        axes.errorbar([at], [z], yerr=[fields.radius], fmt="x", color=WAYPOINT, capsize=4, markersize=8,
                      label="waypoint ± radius (where nearest)" if k == 0 else None)  # fmt: skip
        axes.annotate(f"W{k + 1}", (at, z), textcoords="offset points", xytext=(6, 6), color=WAYPOINT)
    axes.invert_yaxis()
    axes.set_xlabel("distance travelled seen from above [m]")
    axes.set_ylabel(LABELS["z"])
    axes.legend(loc="best")
    set_title(figure, result.name, "side view: depth along the path")
    return figure


def view_3d_spheres(result: ResultSet) -> Figure:
    """The 3-D view with each waypoint's arrival sphere (radius r, wireframe)."""
    fields = _fields(result)
    figure = new_figure()
    points = np.array(fields.waypoints)
    reach = np.vstack([points + fields.radius, points - fields.radius])
    axes = path_3d(figure, result.series, np.vstack([points, np.clip(reach, [-np.inf, -np.inf, 0.0], None)]))
    for k, centre in enumerate(fields.waypoints):
        wire_sphere(axes, centre, fields.radius, WAYPOINT, "arrival sphere (radius r)" if k == 0 else None)
        axes.text(centre[1], centre[0], centre[2], f" W{k + 1}", color=WAYPOINT)
    axes.legend(loc="upper left")
    set_title(figure, result.name, "trajectory and arrival spheres (depth scaled on its own)")
    return figure


#: The figures a mission that leaves the surface adds to :data:`FIGURES`.
DEPTH_FIGURES = {
    "mission_depth": depth,
    "mission_side_view": side_view,
    "mission_3d_spheres": view_3d_spheres,
}


def figures_of(result: ResultSet) -> dict[str, Callable[[ResultSet], Figure]]:
    """The figures of a mission directory, by file name.

    :data:`FIGURES`, the depth figures if it dives, the power figure if its trajectory has
    the power columns.
    """
    builders = {**FIGURES, **DEPTH_FIGURES} if leaves_surface(result) else dict(FIGURES)
    if has_power(result):
        builders["mission_power"] = power
    return builders
