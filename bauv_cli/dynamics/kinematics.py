"""Kinematics of Eqs. 7-9: body velocities to earth-frame rates of position and Euler angles.

Earth frame north-east-down (z down), body frame x forward, y starboard, z down, Euler angles
(phi, theta, psi) in the zyx convention, J1 = Rz(psi) Ry(theta) Rx(phi) (Fossen 2011, Ch. 2).
These functions are the reference implementation (arrays in, arrays out); the compiled plant
(:mod:`bauv_cli.dynamics.kernels`) inlines the same formulas.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from bauv_cli.config.errors import SimulationError

#: J2 (Eq. 9) divides by cos(theta). Below this |cos theta| (theta within 0.057 deg of +-90 deg,
#: where tan theta = 1000 and the Euler-angle rates are 1000 times the body rates) the run is
#: stopped with a :class:`PitchSingularityError` instead of producing huge or infinite rates.
PITCH_SINGULARITY_COS = 1e-3


class PitchSingularityError(SimulationError):
    """The pitch angle reached the Euler-angle singularity of J2 (theta = +-90 deg).

    Attributes
    ----------
    theta
        The pitch angle [rad].
    time
        Simulation time [s], or ``None`` when unknown (the integrator adds it).
    """

    def __init__(self, theta: float, time: float | None = None) -> None:
        self.theta = theta
        self.time = time
        where = f"t = {time:.4f} s: " if time is not None else ""
        super().__init__(
            f"{where}pitch angle theta = {math.degrees(theta):.3f} deg reached the Euler-angle "
            f"singularity of J2 (Eq. 9; |cos theta| < {PITCH_SINGULARITY_COS:g}, "
            "theta = +-90 deg): the attitude cannot be propagated"
        )

    def at_time(self, time: float) -> PitchSingularityError:
        """Return the same error with the simulation time [s] in its message."""
        return PitchSingularityError(self.theta, time)


def J1(phi: float, theta: float, psi: float) -> np.ndarray:
    """Rotation matrix body -> earth, Eq. 8 [-] (3 x 3).

    Parameters
    ----------
    phi, theta, psi
        Roll, pitch and yaw [rad].
    """
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    return np.array(
        [
            [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct],
        ]
    )


def J2(phi: float, theta: float) -> np.ndarray:
    """Body angular velocity (p, q, r) -> Euler-angle rates, Eq. 9 [-] (3 x 3).

    Parameters
    ----------
    phi, theta
        Roll and pitch [rad].

    Raises
    ------
    PitchSingularityError
        When |cos theta| < :data:`PITCH_SINGULARITY_COS`.
    """
    sf, cf = math.sin(phi), math.cos(phi)
    ct = math.cos(theta)
    if abs(ct) < PITCH_SINGULARITY_COS:
        raise PitchSingularityError(theta)
    tt = math.sin(theta) / ct
    return np.array(
        [
            [1.0, sf * tt, cf * tt],
            [0.0, cf, -sf],
            [0.0, sf / ct, cf / ct],
        ]
    )


def eta_dot(eta: Sequence[float] | np.ndarray, nu: Sequence[float] | np.ndarray) -> np.ndarray:
    """Earth-frame rates of the pose, Eq. 7: [J1 nu_1, J2 nu_2] (6,).

    Parameters
    ----------
    eta
        Pose (x, y, z [m], phi, theta, psi [rad]).
    nu
        Body velocities (u, v, w [m/s], p, q, r [rad/s]).
    """
    _, _, _, phi, theta, psi = (float(value) for value in eta)
    nu = np.asarray(nu, dtype=float)
    return np.concatenate([J1(phi, theta, psi) @ nu[:3], J2(phi, theta) @ nu[3:]])
