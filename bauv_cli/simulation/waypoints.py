"""The geometry of a waypoint seen from the vehicle: Eqs. 51-53, in one place.

psi_d (Eq. 51), the heading error (Eq. 52) and E_d (Eq. 53, with the depth: docs/model.md,
"Waypoint missions") for the guidance's decisions, the arrival events, the mission's sampled
columns and its metrics. Each function takes floats or numpy arrays (broadcast) and returns
the same kind. The compiled driver watches E_d with its own copy
(:mod:`bauv_cli.simulation.kernels`, fenced with the other kernels and held to this one by the
tests). It lives in the simulation layer because the integrator's arrival event needs E_d.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _like(value: Any, template: Any) -> Any:
    """``value`` as a float when every input was a scalar (numpy returns 0-d arrays)."""
    return float(value) if np.ndim(template) == 0 else value


def desired_heading(x: Any, y: Any, x_d: Any, y_d: Any) -> Any:
    """psi_d = atan2(y_d - y, x_d - x) (Eq. 51) [rad], in [-pi, pi]."""
    if np.ndim(x) == 0 and np.ndim(x_d) == 0:
        return math.atan2(y_d - y, x_d - x)
    return np.arctan2(np.subtract(y_d, y), np.subtract(x_d, x))


def wrap_angle(angle: Any) -> Any:
    """``angle`` wrapped to (-pi, pi] [rad]."""
    wrapped = np.fmod(np.add(angle, math.pi), 2.0 * math.pi)
    wrapped = np.where(wrapped <= 0.0, wrapped + 2.0 * math.pi, wrapped) - math.pi
    return _like(wrapped, angle)


def heading_error(psi_d: Any, psi: Any) -> Any:
    """Heading error e = psi_d - psi (Eq. 52), wrapped to (-pi, pi] [rad] (psi itself is not wrapped)."""
    return wrap_angle(np.subtract(psi_d, psi) if np.ndim(psi_d) or np.ndim(psi) else psi_d - psi)


def distance_to(x: Any, y: Any, z: Any, x_d: Any, y_d: Any, z_d: Any) -> Any:
    """E_d = sqrt((x_d - x)^2 + (y_d - y)^2 + (z_d - z)^2) [m].

    Eq. 53 with the depth: the paper's waypoints all lie at z = 0 and its E_d is horizontal;
    here arrival, E_d and the accuracy are 3-D, so that a waypoint the vehicle cannot dive to
    is not reached (docs/model.md, "Waypoint missions").
    """
    dx, dy, dz = np.subtract(x_d, x), np.subtract(y_d, y), np.subtract(z_d, z)
    return _like(np.sqrt(dx * dx + dy * dy + dz * dz), dx)


def distance_from_state(state: np.ndarray, x_d: float, y_d: float, z_d: float) -> float:
    """E_d (Eq. 53) for a state whose first three entries are x, y, z [m]."""
    return distance_to(float(state[0]), float(state[1]), float(state[2]), x_d, y_d, z_d)
