"""The sweep figures (the paper's Figures 11-13): β with its staircase, thrust, moment, means.

The moment drawn is the one the mode steers with: N (yaw) for sideways flapping, as in
Figure 13, and M (pitch) for dorsoventral flapping.
"""

from __future__ import annotations

from itertools import groupby

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bauv_cli.figures.panels import LABELS
from bauv_cli.figures.style import DESIRED, PALETTE, PATH, new_figure, plain, plot_series, set_title
from bauv_cli.io.results import ResultSet, SweepFields, SweepStep

#: Symbol and name of the steering moment of each mode.
MOMENTS = {"sideways": ("N", "yaw moment"), "dorsoventral": ("M", "pitch moment")}


def _fields(result: ResultSet) -> SweepFields:
    assert result.sweep is not None, "a sweep result carries its sweep fields"
    return result.sweep


def _moment(fields: SweepFields) -> tuple[str, str]:
    return MOMENTS.get(fields.mode, MOMENTS["sideways"])


def _conditions(fields: SweepFields) -> str:
    towed = "captive" if fields.speed == 0.0 else f"towed at {fields.speed:g} m/s"
    return f"{fields.mode} flapping, {towed}, {fields.controller} limbs"


def _case_runs(steps: tuple[SweepStep, ...]) -> list[tuple[str, float, float]]:
    """(case name, start, end) of each run of consecutive steps of one case."""
    runs = []
    for name, group in groupby(steps, key=lambda step: step.case_name):
        members = list(group)
        runs.append((name, members[0].t_start, members[-1].t_end))
    return runs


def _shade_cases(axes: Axes, steps: tuple[SweepStep, ...]) -> None:
    """Shade each case's span, name it at the top, and mark every step's start."""
    for k, (name, start, end) in enumerate(_case_runs(steps)):
        axes.axvspan(start, end, color=PALETTE[2 + k % 3], alpha=0.08, linewidth=0)
        axes.text(0.5 * (start + end), 0.97, name, transform=axes.get_xaxis_transform(),
                  ha="center", va="top", fontsize=9, parse_math=False,
                  bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none"})  # fmt: skip
    for step in steps[1:]:
        axes.axvline(step.t_start, color="#999999", linewidth=0.5)


def _time_series(result: ResultSet, name: str, what: str) -> Figure:
    """One wrench component over the staircase, each step's mean drawn over it."""
    fields = _fields(result)
    figure = new_figure()
    axes = figure.subplots()
    t = result.series["t"]
    plot_series(axes, t, result.series[name], color=PATH, label=LABELS[name].split(" ")[0])
    for k, step in enumerate(fields.steps):
        axes.hlines(step.mean[name], step.t_start, step.t_end, color=DESIRED, linewidth=2.0,
                    label="mean of the step (sweep.json)" if k == 0 else None)  # fmt: skip
    axes.axhline(0.0, color="black", linewidth=0.6)
    _shade_cases(axes, fields.steps)
    axes.set_xlabel(LABELS["t"])
    axes.set_ylabel(LABELS[name])
    axes.set_xlim(t[0], t[-1])
    axes.legend(loc="lower left")
    set_title(figure, result.name, f"{what} over the frequency staircase ({_conditions(fields)})")
    return figure


def beta(result: ResultSet) -> Figure:
    """β(t) with the frequency staircase on the right axis (Figures 11a, 12a, 13a)."""
    fields = _fields(result)
    figure = new_figure()
    axes = figure.subplots()
    t = result.series["t"]
    plot_series(axes, t, np.degrees(result.series["beta"]), color=PATH, label=r"$\beta$")
    _shade_cases(axes, fields.steps)
    axes.set_xlabel(LABELS["t"])
    axes.set_ylabel(LABELS["beta"])
    axes.set_xlim(t[0], t[-1])
    right = axes.twinx()
    right.grid(False)
    edges = [step.t_start for step in fields.steps] + [fields.steps[-1].t_end]
    frequencies = [step.frequency for step in fields.steps]
    right.stairs(frequencies, edges, color=DESIRED, linewidth=1.8, label="flapping frequency $f$")
    right.set_ylabel(r"$f$ [Hz]")
    right.set_ylim(0.0, 1.25 * max(frequencies))
    lines = axes.get_legend_handles_labels()
    extra = right.get_legend_handles_labels()
    axes.legend(lines[0] + extra[0], lines[1] + extra[1], loc="lower left")
    set_title(figure, result.name, f"fin angle β(t) and the frequency staircase ({_conditions(fields)})")
    return figure


def thrust(result: ResultSet) -> Figure:
    """The thrust F_X(t) (Figures 11b, 12b)."""
    return _time_series(result, "F_X", "thrust F_X(t)")


def moment(result: ResultSet) -> Figure:
    """The steering moment, N(t) sideways (Figure 13b) or M(t) dorsoventral."""
    name, what = _moment(_fields(result))
    return _time_series(result, name, f"{what} {name}(t)")


def means(result: ResultSet) -> Figure:
    """Mean thrust and mean steering moment per step against frequency, one line per case."""
    fields = _fields(result)
    name, what = _moment(fields)
    figure = new_figure()
    left, right = figure.subplots(1, 2)
    for k, (case, group) in enumerate(groupby(fields.steps, key=lambda step: step.case_name)):
        members = list(group)
        f = [step.frequency for step in members]
        style = {"color": PALETTE[k % len(PALETTE)], "marker": "os^"[k % 3], "markersize": 8 - 2 * (k % 3),
                 "linestyle": ("-", "--", ":")[k % 3], "label": plain(case)}  # fmt: skip
        left.plot(f, [step.mean["F_X"] for step in members], **style)
        right.plot(f, [step.mean[name] for step in members], **style)
    for ax, symbol, title in ((left, "F_X", "mean thrust"), (right, name, f"mean {what}")):
        ax.axhline(0.0, color="black", linewidth=0.6)
        ax.set_xlabel(r"flapping frequency $f$ [Hz]")
        ax.set_ylabel("mean " + LABELS[symbol])
        ax.set_title(title)
        ax.legend(title="case", loc="best")
    set_title(figure, result.name, f"mean wrench per step against frequency ({_conditions(fields)})")
    return figure


#: The sweep figures by file name (without extension), in drawing order.
FIGURES = {
    "sweep_beta": beta,
    "sweep_thrust": thrust,
    "sweep_moment": moment,
    "sweep_means": means,
}
