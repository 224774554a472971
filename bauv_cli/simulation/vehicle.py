"""The vehicle alone as an ODE right-hand side: the plant driven by a given body wrench."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from bauv_cli.dynamics.plant import PlantModel, vehicle_derivatives
from bauv_cli.simulation.integrator import Rhs

#: A body wrench as a function of time, state and parameters: (t, x, params) -> 6 values.
WrenchFunction = Callable[[float, np.ndarray, Any], Sequence[float] | np.ndarray]


def open_loop_rhs(model: PlantModel, wrench: WrenchFunction | Sequence[float] | np.ndarray) -> Rhs:
    """Build the 12-state right-hand side of the vehicle under ``wrench`` (no propulsion).

    Parameters
    ----------
    model
        The precomputed plant.
    wrench
        Either a constant wrench (X, Y, Z [N], K, M, N [N m]) on the body about the CB, or a
        function (t, x, params) returning one.
    """
    if callable(wrench):
        wrench_function = wrench

        def rhs(t: float, x: np.ndarray, params: Any) -> np.ndarray:
            return vehicle_derivatives(model, x[:6], x[6:12], wrench_function(t, x, params))

        return rhs
    constant = tuple(float(value) for value in wrench)
    if len(constant) != 6:
        raise ValueError(f"a body wrench has 6 components, got {len(constant)}")

    def constant_rhs(t: float, x: np.ndarray, params: Any) -> np.ndarray:
        return vehicle_derivatives(model, x[:6], x[6:12], constant)

    return constant_rhs
