"""The manoeuvring trials' figures: the turning circle's ITTC distances, the zig-zag's heading.

Drawn from the result files alone (:class:`~bauv_cli.io.results.ManeuverFields` and the
trajectory): the execute point, the 90 and 180 deg points and the steady circle come from the
summary's figures of merit and the track, interpolated at their times.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from matplotlib.figure import Figure

from bauv_cli.figures.panels import LABELS, horizontal_path
from bauv_cli.figures.style import (
    DESIRED,
    MARK,
    PATH,
    WAYPOINT,
    new_figure,
    plot_series,
    set_title,
    time_marks,
)
from bauv_cli.io.results import ManeuverFields, ResultSet

#: Path drawn before the execute point [s] (the approach is long and straight).
LEAD_IN = 3.0


def _at(result: ResultSet, time: float) -> tuple[float, float]:
    """(x, y) of the track at ``time`` [m], interpolated."""
    series = result.series
    return float(np.interp(time, series["t"], series["x"])), float(np.interp(time, series["t"], series["y"]))


def _segment(axes, start: tuple[float, float], end: tuple[float, float], label: str, color: str) -> None:
    """A measured distance, drawn north up and east right (x up, y right)."""
    axes.annotate("", xy=(end[1], end[0]), xytext=(start[1], start[0]),
                  arrowprops={"arrowstyle": "<->", "color": color, "linewidth": 1.4})  # fmt: skip
    axes.plot([], [], color=color, label=label)


def turning_circle(result: ResultSet) -> Figure:
    """The path with the execute point, advance, transfer, tactical diameter and fitted circle."""
    fields = result.maneuver
    assert fields is not None
    numbers, psi0 = fields.numbers, fields.approach_heading
    figure = new_figure()
    axes = figure.subplots()
    shown = result.series["t"] >= fields.execute_time - LEAD_IN
    horizontal_path(axes, {name: column[shown] for name, column in result.series.items()},
                    label=f"path from {LEAD_IN:g} s before execute")  # fmt: skip
    execute = _at(result, fields.execute_time)
    forward = np.array([math.cos(psi0), math.sin(psi0)])
    axes.plot(execute[1], execute[0], "D", color=MARK, label=f"execute, t = {fields.execute_time:.2f} s")
    for key, distance, color in (
        ("time_to_90", "advance", DESIRED),
        ("time_to_180", "tactical_diameter", WAYPOINT),
    ):
        if numbers[key] is None or numbers[distance] is None:
            continue
        point = _at(result, fields.execute_time + numbers[key])
        foot = tuple(np.array(execute) + forward * ((np.array(point) - execute) @ forward))
        if distance == "advance":
            _segment(axes, execute, foot, f"advance {numbers['advance']:.3g} m", color)
            _segment(axes, foot, point, f"transfer {numbers['transfer']:.3g} m", PATH)
        else:
            _segment(axes, foot, point, f"tactical diameter {numbers[distance]:.3g} m", color)
    angle = np.linspace(0.0, 2.0 * math.pi, 361)
    radius = numbers["steady_radius"]
    if radius is not None and numbers["centre_x"] is not None and numbers["centre_y"] is not None:
        axes.plot(numbers["centre_y"] + radius * np.sin(angle), numbers["centre_x"] + radius * np.cos(angle),
                  "--", color=MARK, label=f"fitted circle, R = {radius:.3g} m")  # fmt: skip
    axes.legend(loc="best")
    set_title(figure, result.name, "turning circle (ITTC): advance, transfer, tactical diameter")
    return figure


def _command(fields: ManeuverFields, t: np.ndarray) -> np.ndarray:
    """The turn command's side (+1 starboard, -1 port) at each time, from execute on."""
    flips = np.searchsorted(np.asarray(fields.reversal_times), t, side="right")
    side = fields.sign * np.where(flips % 2 == 0, 1.0, -1.0)
    return np.where(t >= fields.execute_time, side, 0.0)


def zigzag(result: ResultSet) -> Figure:
    """Heading deviation and command against time, the execute angles and overshoots marked."""
    fields = result.maneuver
    assert fields is not None
    t = result.series["t"]
    deviation = np.degrees(result.series["psi"] - fields.approach_heading)
    figure = new_figure()
    heading, command = figure.subplots(2, 1, sharex=True, height_ratios=(3, 1))
    plot_series(heading, t, deviation, color=PATH, label=r"$\psi - \psi_0$")
    execute = math.degrees(fields.execute)
    for level in (execute, -execute):
        heading.axhline(level, color=MARK, linestyle="--", linewidth=0.9)
    for k, overshoot in enumerate(fields.overshoots):
        start, end = fields.reversal_times[k], fields.reversal_times[k + 1]
        inside = (t >= start) & (t <= end)
        side = fields.sign * (1.0 if k % 2 == 0 else -1.0)
        peak = int(np.argmax(side * deviation[inside]))
        heading.plot(t[inside][peak], deviation[inside][peak], "v" if side > 0 else "^", color=DESIRED)
        heading.annotate(f"{overshoot:.2f}°", (t[inside][peak], deviation[inside][peak]),
                         textcoords="offset points", xytext=(6, 4 if side > 0 else -12))  # fmt: skip
    time_marks(heading, [fields.execute_time, *fields.reversal_times], "execute and reversals")
    heading.set_ylabel(r"$\psi - \psi_0$ [°]")
    heading.legend(loc="upper left")
    command.step(t, _command(fields, t), where="post", color=DESIRED)
    command.set_yticks([-1, 0, 1], ["port", "straight", "starboard"])
    command.set_xlabel(LABELS["t"])
    set_title(figure, result.name, f"zig-zag {execute:g}°/{execute:g}°: heading and turn command")
    return figure


def speed_power(result: ResultSet) -> Figure:
    """Steady speed and cost of transport against flapping frequency; unsettled points marked."""
    fields = result.maneuver
    assert fields is not None
    settled = [p for p in fields.points if p[3] and p[1] is not None and p[2] is not None]
    figure = new_figure()
    speed_axes, cost_axes = figure.subplots(2, 1, sharex=True)
    frequency = [p[0] for p in settled]
    speed_axes.plot(frequency, [p[1] for p in settled], "o-", color=PATH, label="settled: steady speed")
    cost_axes.plot(
        frequency, [p[2] for p in settled], "s-", color=DESIRED, label="settled: cost of transport"
    )
    for k, point in enumerate(p for p in fields.points if not p[3]):
        for axes in (speed_axes, cost_axes):
            axes.axvline(point[0], color=MARK, linestyle="--", linewidth=0.9,
                         label="did not settle (no steady value)" if k == 0 else None)  # fmt: skip
    speed_axes.set_ylabel("steady speed [m/s]")
    cost_axes.set_ylabel(r"COT = $\bar P$ / (W U) [-]")
    cost_axes.set_xlabel("flapping frequency f [Hz]")
    for axes in (speed_axes, cost_axes):
        axes.set_ylim(bottom=0.0)
        axes.legend(loc="lower right")
    set_title(figure, result.name, "speed-power curve: steady speed and cost of transport")
    return figure


def figures_of(result: ResultSet) -> dict[str, Callable[[ResultSet], Figure]]:
    """The figures of a trial by file name (without extension)."""
    assert result.maneuver is not None
    if result.maneuver.trial == "speed":
        return {"maneuver_speed": speed_power}
    if result.maneuver.trial == "zigzag":
        return {"maneuver_zigzag": zigzag}
    return {"maneuver_turning_circle": turning_circle}
