"""The power figure of a swimming run (issue 20): the limbs' power and the power into the hull.

``limb_power`` = sum_i F_i d_dot_i and ``hull_power`` = tau . nu against time, each with its
mean over the run; drawn from trajectory.csv's power columns (directories written before
them get no power figure).
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from bauv_cli.config.nomenclature import POWER_OUTPUT_NAMES
from bauv_cli.figures.panels import LABELS
from bauv_cli.figures.style import DESIRED, PATH, new_figure, plot_series, set_title
from bauv_cli.io.results import ResultSet

#: Axis label of each power column.
POWER_LABELS = {
    "limb_power": r"limbs $\sum_i F_i \dot d_i$ [W]",
    "hull_power": r"hull $\tau \cdot \nu$ [W]",
}


def has_power(result: ResultSet) -> bool:
    """Whether the directory's trajectory.csv has the power columns."""
    return all(name in result.series for name in POWER_OUTPUT_NAMES)


def _mean(t: np.ndarray, values: np.ndarray) -> float:
    return float(np.trapezoid(values, t) / (t[-1] - t[0])) if t[-1] > t[0] else float(values[-1])


def power(result: ResultSet) -> Figure:
    """Limb power (above) and the propulsion wrench's power on the hull (below) against time."""
    series = result.series
    t = series["t"]
    figure = new_figure()
    axes = figure.subplots(2, 1, sharex=True)
    for ax, name, color in zip(axes, POWER_OUTPUT_NAMES, (PATH, DESIRED), strict=True):
        values = series[name]
        plot_series(ax, t, values, color=color)
        mean = _mean(t, values)
        ax.axhline(mean, color="#555555", linestyle="--", label=f"mean {mean:.3g} W")
        ax.set_ylabel(POWER_LABELS[name])
        ax.legend(loc="upper right")
    axes[-1].set_xlabel(LABELS["t"])
    set_title(figure, result.name, "limb power and power into the hull")
    return figure
