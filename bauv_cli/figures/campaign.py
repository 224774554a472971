"""The campaign figures: the mean metric and the success rate against each axis, and a map.

Drawn from ``campaign.json`` alone (its per-axis summaries and two-axis maps, issue 11):

* ``campaign_axes``: for every axis, the mean E_rel of the arrived runs (the distance
  travelled for an open-loop campaign) with its 95 % interval, and the success rate (arrived
  runs) with its Wilson 95 % interval on a second scale;
* ``campaign_map``: the success rate and the mean metric over the first two axes' grid, each
  cell annotated (only when the campaign has two axes or more).
"""

from __future__ import annotations

import math
import re
import textwrap

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from bauv_cli.figures.style import DESIRED, PATH, new_figure, plain, set_title
from bauv_cli.io.results import CampaignFields, CampaignMap, CampaignPoint, ResultSet

#: How the metric of each kind of campaign reads on an axis.
METRICS = {
    "mean_efficiency": ("mean $E_{rel}$ [%]", "mean E_rel"),
    "distance_travelled": ("distance travelled [m]", "distance"),
}


#: Units of the fields campaigns vary most, by the path's last field name (a ``_deg`` suffix is
#: read as degrees); from the schemas' descriptions (docs/campaigns.md, "Axis paths").
AXIS_UNITS = {
    "update_period": "s", "radius": "m", "speed": "m/s", "shear": "1/s", "span": "m", "chord": "m",
    "dt": "s", "max_time": "s", "coast_time": "s", "frequency": "Hz", "turn_frequency": "Hz",
    "cruise_frequency": "Hz", "W": "N", "B": "N", "kp": "1/s", "yaw_damping": "s",
}  # fmt: skip
#: Characters of a figure title's line (longer titles are wrapped, never cut at the edges).
TITLE_WIDTH = 70


def axis_label(path: str) -> str:
    """A readable label with its unit: ``mission.guidance.deadband_deg`` -> ``guidance deadband [deg]``."""
    parts = path.split(".")[1:] or [path]
    index = parts.pop() if len(parts) > 1 and re.fullmatch(r"[0-9]+", parts[-1]) else None
    last = parts[-1]
    unit = AXIS_UNITS.get(last)
    if last.endswith("_deg"):
        last, unit = last[: -len("_deg")], "deg"
    if index is not None:
        last = f"{last}[{index}]"
    text = " ".join(word.replace("_", " ") for word in [*parts[-2:-1], last])
    return plain(f"{text} [{unit}]" if unit else text)


def _wrapped(text: str) -> str:
    """The part of a title after ``NAME:``, on lines of its own (the name may be long too)."""
    return "\n" + "\n".join(textwrap.wrap(text, TITLE_WIDTH))


def _fields(result: ResultSet) -> CampaignFields:
    assert result.campaign is not None, "a campaign result carries its campaign fields"
    return result.campaign


def _positions(points: tuple[CampaignPoint, ...]) -> tuple[np.ndarray, bool]:
    """The points' x positions: their values when all are numbers, else 0, 1, 2, ..."""
    if all(point.value is not None for point in points):
        return np.array([point.value for point in points], dtype=float), True
    return np.arange(len(points), dtype=float), False


def _errors(values: list[float | None], intervals: list[tuple[float, float] | None]) -> np.ndarray:
    """Asymmetric error bars (2, n) from intervals around values (zero where unknown).

    Never negative: an interval that rounding put a hair past its value (a Wilson bound of
    5.6e-17 above a rate of 0 in older files) draws no bar on that side.
    """
    low = [
        v - ci[0] if v is not None and ci is not None else 0.0
        for v, ci in zip(values, intervals, strict=True)
    ]
    high = [
        ci[1] - v if v is not None and ci is not None else 0.0
        for v, ci in zip(values, intervals, strict=True)
    ]
    bars = np.array([low, high], dtype=float)
    return np.where(np.isfinite(bars), np.maximum(bars, 0.0), 0.0)


def _axis_panel(axes: Axes, path: str, points: tuple[CampaignPoint, ...], metric: str) -> None:
    x, numeric = _positions(points)
    means = [point.mean for point in points]
    y = np.array([np.nan if m is None else m for m in means], dtype=float)
    line = "-" if numeric else "none"  # categories (words, flags) are points, not a line between them
    axes.errorbar(x, y, yerr=_errors(means, [p.mean_ci for p in points]), color=PATH, marker="o",
                  markersize=4, capsize=3, linewidth=1.4, linestyle=line)  # fmt: skip
    axes.set_ylabel(METRICS.get(metric, (metric,))[0], color=PATH)
    axes.set_xlabel(axis_label(path))
    if not numeric:
        axes.set_xticks(x, [plain(point.label) for point in points], rotation=30, ha="right")
    rate = axes.twinx()
    rates = [None if p.success_rate is None else 100.0 * p.success_rate for p in points]
    cis = [
        None if p.success_ci is None else (100.0 * p.success_ci[0], 100.0 * p.success_ci[1]) for p in points
    ]
    r = np.array([np.nan if v is None else v for v in rates], dtype=float)
    rate.errorbar(x, r, yerr=_errors(rates, cis), color=DESIRED, marker="s", markersize=4, capsize=3,
                  linewidth=1.0, linestyle="--" if numeric else "none", label="arrived")  # fmt: skip
    rate.set_ylim(-5.0, 105.0)
    rate.set_ylabel("runs arrived [%]", color=DESIRED)
    axes.grid(True, alpha=0.3)


def axes_figure(result: ResultSet) -> Figure:
    """The mean metric and the success rate against every axis, one panel each."""
    fields = _fields(result)
    figure = new_figure()
    paths = list(fields.axes)
    columns = min(len(paths), 2) or 1
    rows = max(math.ceil(len(paths) / columns), 1)
    grid = figure.subplots(rows, columns, squeeze=False)
    for index, panel in enumerate(grid.ravel()):
        if index < len(paths):
            _axis_panel(panel, paths[index], fields.axes[paths[index]], fields.metric)
        else:
            panel.set_visible(False)
    counts = fields.counts
    set_title(
        figure, result.name,
        _wrapped(f"{METRICS.get(fields.metric, (fields.metric, fields.metric))[1]} and arrivals against "
                 f"each axis ({counts.get('completed', 0)} runs, {counts.get('unreached', 0)} unreached, "
                 f"{counts.get('failed', 0)} failed; bars: 95 % intervals)"),
    )  # fmt: skip
    return figure


def _map_panel(
    figure: Figure, axes: Axes, grid: CampaignMap, values: np.ndarray, what: str, scale: tuple
) -> None:
    image = axes.imshow(values, origin="lower", aspect="auto", cmap="viridis", vmin=scale[0], vmax=scale[1])
    span = (scale[1] - scale[0]) or 1.0
    for (row, column), value in np.ndenumerate(values):
        if not np.isnan(value):  # dark text on the light (high) end of viridis
            color = "black" if (value - scale[0]) / span > 0.6 else "white"
            axes.text(column, row, f"{value:.0f}", ha="center", va="center", fontsize=9, color=color)
    axes.grid(False)
    axes.set_xticks(range(len(grid.x_labels)), [plain(v) for v in grid.x_labels], rotation=30, ha="right")
    axes.set_yticks(range(len(grid.y_labels)), [plain(v) for v in grid.y_labels])
    axes.set_xlabel(axis_label(grid.x))
    axes.set_ylabel(axis_label(grid.y))
    axes.set_title(what)
    figure.colorbar(image, ax=axes, shrink=0.9)


def map_figure(result: ResultSet) -> Figure:
    """Success rate and mean metric over the first two axes' grid (every cell annotated)."""
    fields = _fields(result)
    grid = fields.maps[0]
    figure = new_figure()
    left, right = figure.subplots(1, 2)
    _map_panel(figure, left, grid, 100.0 * grid.success_rate, "runs arrived [%]", (0.0, 100.0))
    finite = grid.mean[np.isfinite(grid.mean)]
    scale = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    label = METRICS.get(fields.metric, (fields.metric,))[0]
    _map_panel(figure, right, grid, grid.mean, label, scale)
    metric = METRICS.get(fields.metric, ("", fields.metric))[1]
    over = f"over {axis_label(grid.x)} and {axis_label(grid.y)}"
    set_title(figure, result.name, _wrapped(f"arrivals and {metric} {over}"))
    return figure


def figures_of(result: ResultSet) -> dict:
    """The figures this campaign gets: the map only when it has two axes or more."""
    fields = _fields(result)
    figures = {"campaign_axes": axes_figure}
    if fields.maps:
        figures["campaign_map"] = map_figure
    return figures
