"""The one style of bauv's figures: size, fonts, titles, decimation for drawing, rendering.

Figures are :class:`matplotlib.figure.Figure` objects drawn on the Agg canvas, without pyplot
and its global figure registry; the style is applied with :func:`matplotlib.rc_context` while
a figure is built and saved, and nothing global is left changed.
"""

from __future__ import annotations

import io
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from cycler import cycler
from matplotlib import rc_context
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from bauv_cli.io.text import visible

#: Size of every figure [in] and its resolution [dpi]: 1200 x 780 pixels in PNG.
FIGSIZE = (10.0, 6.5)
DPI = 120
PIXELS = (round(FIGSIZE[0] * DPI), round(FIGSIZE[1] * DPI))
#: Formats ``bauv plot --format`` writes.
FORMATS = ("png", "svg", "pdf")
#: At most this many points are drawn per line; the data files keep every sample.
MAX_POINTS = 4000
#: Longest run name shown in a title (characters); a longer one is cut with an ellipsis.
TITLE_NAME_LENGTH = 60

#: Colours: a colour-blind-safe cycle (Okabe-Ito), the vehicle's path always the first.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000")
PATH, DESIRED, WAYPOINT, MARK = PALETTE[0], PALETTE[1], PALETTE[2], "#555555"

STYLE: dict[str, Any] = {
    "font.size": 11,
    "axes.titlesize": 11,
    "axes.labelsize": 11,
    "figure.titlesize": 13,
    "legend.fontsize": 9,
    "legend.framealpha": 0.9,
    "xtick.labelsize": 10,
    "ytick.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.1,
    "axes.prop_cycle": cycler(color=list(PALETTE)),
    "axes.formatter.useoffset": False,
    "mathtext.fontset": "dejavusans",
    "svg.hashsalt": "bauv",
    "svg.fonttype": "path",
}

#: Metadata without dates or versions, so that a figure redrawn from the same files is the same.
_METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "Creator": None, "Producer": None},
}


def run_label(name: str) -> str:
    """A run's name as a title shows it: control characters visible, cut to a readable length."""
    text = visible(name)
    return text if len(text) <= TITLE_NAME_LENGTH else text[: TITLE_NAME_LENGTH - 1] + "…"


def plain(text: str) -> str:
    """Text from a result file for a legend or label: visible, and never read as mathtext."""
    return visible(text).replace("$", r"\$")


def new_figure() -> Figure:
    """An empty figure of the standard size on the Agg canvas, laid out automatically."""
    figure = Figure(figsize=FIGSIZE, dpi=DPI, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def set_title(figure: Figure, name: str, what: str) -> None:
    """The figure's title, ``NAME: what``; the name is user text, shown as typed (no mathtext)."""
    figure.suptitle(f"{run_label(name)}: {what}", parse_math=False)


@contextmanager
def styled() -> Iterator[None]:
    """Apply :data:`STYLE` while a figure is built and saved."""
    with rc_context(STYLE):
        yield


def render(build: Callable[[], Figure], fmt: str) -> bytes:
    """Build a figure in the style and return its file contents in ``fmt`` (png, svg, pdf)."""
    with styled():
        figure = build()
        buffer = io.BytesIO()
        figure.savefig(buffer, format=fmt, dpi=DPI, metadata=_METADATA[fmt])
    return buffer.getvalue()


def stride(count: int, max_points: int = MAX_POINTS) -> np.ndarray:
    """Indices of at most about ``max_points`` evenly spaced samples, the last always kept."""
    if count <= max_points:
        return np.arange(count)
    step = int(np.ceil(count / max_points))
    index = np.arange(0, count, step)
    return index if index[-1] == count - 1 else np.append(index, count - 1)


def envelope(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS) -> tuple[np.ndarray, np.ndarray]:
    """Decimate a series for drawing, keeping its envelope: each bucket's minimum and maximum.

    An oscillation faster than the buckets (the fin's flapping over a long mission) still
    shows its full swing, where keeping every n-th sample would alias it.
    """
    count = len(y)
    if count <= max_points:
        return t, y
    width = int(np.ceil(count / (max_points // 2)))
    padded = np.pad(y, (0, (-count) % width), mode="edge").reshape(-1, width)
    base = np.arange(padded.shape[0]) * width
    picks = np.concatenate([base + padded.argmin(axis=1), base + padded.argmax(axis=1), [0, count - 1]])
    index = np.unique(np.minimum(picks, count - 1))
    return t[index], y[index]


def plot_series(axes: Axes, t: np.ndarray, y: np.ndarray, **style: Any) -> None:
    """Draw ``y(t)`` decimated by :func:`envelope`."""
    axes.plot(*envelope(t, y), **style)


def time_marks(axes: Axes, times: list[float], label: str | None = None) -> None:
    """Vertical dotted lines at ``times`` (arrivals, schedule changes); one legend entry."""
    for k, moment in enumerate(times):
        axes.axvline(moment, color=MARK, linestyle=":", linewidth=1.0, label=label if k == 0 else None)
