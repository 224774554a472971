"""The towed closed-form calibration of the fin's virtual mass (issue 4, item 7): the tests' reference.

No run uses it: the shipped fin is calibrated free-swimming (bauv_cli.simulation.calibration). It
is kept, with tests/test_calibration.py, as a checked reference of the load model (F10).

The paper gives no fin load, only its outcome: the single-waypoint mission of Table 4 covers
R_D = 19.2415 m in about 36 s (Figure 19), a mean speed of 0.534 m/s including the start from
rest and the turn, with full-range flapping at 2 Hz (Section 3). We calibrate the one free
scale of the load model, the virtual-mass coefficient beta_c of m_v = (pi/4) rho s^2 beta_c
(docs/model.md, F1), so that the hull towed straight at the cruise speed U* is in equilibrium:

    <F_x>(U*) = (m_v L_f^2 / 2) A omega^2 J1(A) - (m_v U*^2 / 8) [J0(A) - J0(3A)]
              = -X_u|u| U*^2                                      (F10 and Eq. 46)

Both sides are linear in m_v, so the calibration is closed-form. L_f is a geometric estimate
(the pivot-to-trailing-edge distance, docs/model.md) and is not calibrated: with m_v and L_f
free, one speed cannot fix both.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.schema import Vehicle

#: Cruise speed the calibration targets [m/s]: the middle of the 0.5-0.6 m/s the paper implies.
PAPER_CRUISE_SPEED = 0.55


@dataclass(frozen=True)
class FinCalibration:
    """Result of :func:`calibrate_fin_virtual_mass` (SI units, angles in rad).

    Attributes
    ----------
    target_speed
        Cruise speed U* [m/s].
    frequency, amplitude
        Flapping law of the cruise: f [Hz] and A [rad] (full range, b = 0).
    axial_drag
        X_u|u| of the vehicle [kg/m].
    drag_at_target
        Hull drag -X_u|u| U*^2 [N].
    thrust_per_virtual_mass
        Mean towed thrust per unit m_v at U* [N / (kg/m)].
    virtual_mass
        Calibrated m_v [kg/m].
    beta_c
        Calibrated virtual-mass coefficient [-].
    span, length
        Fin span s and length L_f used [m].
    captive_thrust
        Mean thrust of the calibrated fin at rest at the same flapping [N].
    """

    target_speed: float
    frequency: float
    amplitude: float
    axial_drag: float
    drag_at_target: float
    thrust_per_virtual_mass: float
    virtual_mass: float
    beta_c: float
    span: float
    length: float
    captive_thrust: float

    def as_dict(self) -> dict[str, float]:
        """Plain mapping for result files."""
        return asdict(self)


def calibrate_fin_virtual_mass(
    vehicle: Vehicle,
    target_speed: float = PAPER_CRUISE_SPEED,
    frequency: float = 2.0,
    amplitude: float = math.radians(30.0),
) -> FinCalibration:
    """Closed-form beta_c that makes the towed thrust at ``target_speed`` balance the hull drag.

    Parameters
    ----------
    vehicle
        The vehicle (its current beta_c is not used).
    target_speed
        Cruise speed U* [m/s].
    frequency
        Flapping frequency f [Hz] (paper: 2 Hz full range).
    amplitude
        Flapping amplitude A [rad] (Table 3 case 1: 30 deg).

    Raises
    ------
    ValueError
        When the flapping cannot make thrust at that speed (the fin would need negative mass).
    """
    from scipy.special import j0, j1  # Bessel functions of the closed forms only (start-up)

    if not (target_speed > 0.0 and frequency > 0.0 and 0.0 < amplitude < math.pi / 2):
        raise ValueError("target speed, frequency and amplitude must be positive")
    x_uu = compute_coefficients(vehicle).values["X_uu"]
    drag = -x_uu * target_speed**2
    omega = 2.0 * math.pi * frequency
    length = vehicle.fin.length
    per_mass = 0.5 * length**2 * amplitude * omega**2 * float(j1(amplitude)) - (target_speed**2 / 8.0) * (
        float(j0(amplitude)) - float(j0(3.0 * amplitude))
    )
    if per_mass <= 0.0:
        raise ValueError(
            f"a fin of length {length} m flapping at {frequency} Hz makes no thrust at {target_speed} m/s"
        )
    virtual_mass = drag / per_mass
    span = vehicle.fin_span
    beta_c = virtual_mass / (0.25 * math.pi * vehicle.environment.rho * span**2)
    captive = virtual_mass * 0.5 * length**2 * amplitude * omega**2 * float(j1(amplitude))
    return FinCalibration(
        target_speed=target_speed,
        frequency=frequency,
        amplitude=amplitude,
        axial_drag=x_uu,
        drag_at_target=drag,
        thrust_per_virtual_mass=per_mass,
        virtual_mass=virtual_mass,
        beta_c=beta_c,
        span=span,
        length=length,
        captive_thrust=captive,
    )
