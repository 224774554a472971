"""The named result of a run (in the spirit of python-control's ``TimeResponseData``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from bauv_cli.simulation.events import EventRecord


@dataclass(frozen=True)
class SimulationResult:
    """Sampled trajectory of one run.

    Attributes
    ----------
    time
        Sample times [s] (n,), at the output rate plus the final time.
    states
        Continuous state at the samples (n, n_x).
    state_names
        Name of each state column.
    outputs
        Algebraic outputs evaluated at the samples (n, n_y) (e.g. the fin wrench).
    output_names
        Name of each output column.
    events
        Log of every event firing, in order.
    params
        The discrete parameters at the end of the run.
    stop_reason
        ``"duration"`` or ``"event NAME"`` (a terminal event).
    dt
        Integration step [s].
    steps
        Number of RK4 steps taken.
    """

    time: np.ndarray
    states: np.ndarray
    state_names: tuple[str, ...]
    outputs: np.ndarray
    output_names: tuple[str, ...]
    events: tuple[EventRecord, ...]
    params: Any
    stop_reason: str
    dt: float
    steps: int

    def _column(self, names: tuple[str, ...], data: np.ndarray, name: str) -> np.ndarray:
        try:
            index = names.index(name)
        except ValueError:
            raise KeyError(f"no column {name!r}; known: {', '.join(names)}") from None
        return data[:, index]

    def state(self, name: str) -> np.ndarray:
        """One state's samples by name (n,)."""
        return self._column(self.state_names, self.states, name)

    def output(self, name: str) -> np.ndarray:
        """One output's samples by name (n,)."""
        return self._column(self.output_names, self.outputs, name)

    @property
    def final_time(self) -> float:
        """Time of the last sample [s]."""
        return float(self.time[-1])

    @property
    def final_state(self) -> np.ndarray:
        """State at the end of the run (n_x,)."""
        return self.states[-1].copy()
