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


def _fields(result: ResultSet) -> CampaignFields:
    assert result.campaign is not None, "a campaign result carries its campaign fields"
    return result.campaign


def _positions(points: tuple[CampaignPoint, ...]) -> tuple[np.ndarray, bool]:
    """The points' x positions: their values when all are numbers, else 0, 1, 2, ..."""
    if all(point.value is not None for point in points):
        return np.array([point.value for point in points], dtype=float), True
    return np.arange(len(points), dtype=float), False


def _errors(values: list[float | None], intervals: list[tuple[float, float] | None]) -> np.ndarray:
    """Asymmetric error bars (2, n) from intervals around values (zero where unknown)."""
    low = [
        v - ci[0] if v is not None and ci is not None else 0.0
        for v, ci in zip(values, intervals, strict=True)
    ]
    high = [
        ci[1] - v if v is not None and ci is not None else 0.0
        for v, ci in zip(values, intervals, strict=True)
    ]
    return np.array([low, high], dtype=float)


def _axis_panel(axes: Axes, path: str, points: tuple[CampaignPoint, ...], metric: str) -> None:
    x, numeric = _positions(points)
    means = [point.mean for point in points]
    y = np.array([np.nan if m is None else m for m in means], dtype=float)
    axes.errorbar(x, y, yerr=_errors(means, [p.mean_ci for p in points]), color=PATH, marker="o",
                  markersize=4, capsize=3, linewidth=1.4)  # fmt: skip
    axes.set_ylabel(METRICS.get(metric, (metric,))[0], color=PATH)
    axes.set_xlabel(plain(path))
    if not numeric:
        axes.set_xticks(x, [plain(point.label) for point in points], rotation=30, ha="right")
    rate = axes.twinx()
    rates = [None if p.success_rate is None else 100.0 * p.success_rate for p in points]
    cis = [
        None if p.success_ci is None else (100.0 * p.success_ci[0], 100.0 * p.success_ci[1]) for p in points
    ]
    r = np.array([np.nan if v is None else v for v in rates], dtype=float)
    rate.errorbar(x, r, yerr=_errors(rates, cis), color=DESIRED, marker="s", markersize=4, capsize=3,
                  linewidth=1.0, linestyle="--", label="arrived")  # fmt: skip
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
        f"{METRICS.get(fields.metric, (fields.metric, fields.metric))[1]} and arrivals against each axis "
        f"({counts.get('completed', 0)} runs, {counts.get('unreached', 0)} unreached, "
        f"{counts.get('failed', 0)} failed; bars: 95 % intervals)",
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
    axes.set_xlabel(plain(grid.x))
    axes.set_ylabel(plain(grid.y))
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
    set_title(figure, result.name, f"arrivals and {METRICS.get(fields.metric, ('', fields.metric))[1]} "
              f"over {plain(grid.x)} and {plain(grid.y)}")  # fmt: skip
    return figure


def figures_of(result: ResultSet) -> dict:
    """The figures this campaign gets: the map only when it has two axes or more."""
    fields = _fields(result)
    figures = {"campaign_axes": axes_figure}
    if fields.maps:
        figures["campaign_map"] = map_figure
    return figures
