"""The vehicle's equations of motion in readable matrix form (the reference of the kernel).

``reference_vehicle_derivatives`` composes the array functions of
:mod:`bauv_cli.dynamics.matrices`, :mod:`bauv_cli.dynamics.kinematics` and
:mod:`bauv_cli.dynamics.hydrostatics` exactly as the equations read::

    eta_dot = [J1(phi, theta, psi) nu_1, J2(phi, theta) nu_2]                  (Eqs. 7-9)
    M nu_dot = -C_RB(nu) nu + tau_hydro(nu) + g(eta) + tau_radiation + tau     (Eq. 50)

with g(eta) the weight at r_g and the buoyancy of the submerged slices at their centroid, and
tau_radiation the strip radiation damping of the surface-piercing slices (docs/model.md,
"Free surface"). It is slow (numpy on 3-vectors, a 6 x 6 solve) and used by the tests and the
benchmarks; runs use :func:`bauv_cli.dynamics.plant.vehicle_derivatives` (the compiled kernel).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from bauv_cli.dynamics.hydrostatics import fully_submerged, submerged_part
from bauv_cli.dynamics.kinematics import J1, J2, PITCH_SINGULARITY_COS, PitchSingularityError
from bauv_cli.dynamics.matrices import (
    hydrodynamic_force,
    rigid_body_coriolis_force,
    rigid_body_mass_matrix,
)
from bauv_cli.dynamics.plant import PlantModel


def earth_down(phi: float, theta: float) -> np.ndarray:
    """The earth's down direction in body axes, the third row of J1 [-] (3,)."""
    return J1(phi, theta, 0.0)[2]


def reference_restoring_force(model: PlantModel, eta: Sequence[float]) -> np.ndarray:
    """Weight at r_g and the buoyancy of the submerged hull at its centroid [N, N m] (6,).

    B_sub = B V_sub / V_hull acts up at the submerged part's centroid c_sub, measured from
    the hull's own centroid c_hull (the CB when the hull is fully submerged), so a submerged
    hull has no buoyancy moment (Fossen's g(eta) for the paper's r_b = 0, Eq. 49 up to its
    sign slips).
    """
    _, _, z, phi, theta, _ = (float(value) for value in eta)
    e = earth_down(phi, theta)
    weight = model.weight * e
    force, moment = weight.copy(), np.cross(np.asarray(model.r_g), weight)
    slices = model.slices
    if _fully_submerged(model, z, theta):
        return np.concatenate((force - model.buoyancy * e, moment))
    part = submerged_part(slices, z, phi, theta)
    buoyancy = -model.buoyancy_per_volume * part.volume * e
    if part.volume > 0.0:
        lever = part.centroid - np.array([slices.centroid_x, 0.0, 0.0])
        moment = moment + np.cross(lever, buoyancy)
    return np.concatenate((force + buoyancy, moment))


def _fully_submerged(model: PlantModel, z: float, theta: float) -> bool:
    """Every slice under water (the plant's own test, so both take the same branch)."""
    return fully_submerged(model.slices, z, math.sin(theta), math.cos(theta))


def reference_radiation_force(model: PlantModel, eta: Sequence[float], nu: Sequence[float]) -> np.ndarray:
    """Strip radiation damping of the surface-piercing slices [N, N m] (6,).

    Each slice at x_i with waterline beam b_i = 2 sqrt(r_i^2 - d_i^2) feels the vertical force
    -rho omega_r b_i^2 V_z(x_i) per unit length, V_z the earth z rate of the slice centre
    (x_i, 0, 0); force and moment summed with the quadrature weights.
    """
    _, _, z, phi, theta, _ = (float(value) for value in eta)
    c_rad = model.radiation_coefficient
    if c_rad <= 0.0 or _fully_submerged(model, z, theta):
        return np.zeros(6)
    slices = model.slices
    st, ct = math.sin(theta), math.cos(theta)
    ratio = np.clip((z - slices.x * st) / (ct * slices.radius), -1.0, 1.0)  # d / r
    beam_squared = 4.0 * (slices.radius**2) * (1.0 - ratio**2)
    e = earth_down(phi, theta)
    nu = np.asarray(nu, dtype=float)
    levers = np.column_stack((slices.x, np.zeros_like(slices.x), np.zeros_like(slices.x)))
    vertical = (nu[:3] + np.cross(nu[3:], levers)) @ e  # V_z of each slice centre
    forces = (-c_rad * slices.weight * beam_squared * vertical)[:, None] * e
    return np.concatenate((forces.sum(axis=0), np.cross(levers, forces).sum(axis=0)))


def water_velocity(eta: Sequence[float], current: Sequence[float] | None) -> np.ndarray:
    """nu_c: the water's velocity at the vehicle in body axes, [J1^T v_c(z), 0] (6,) [m/s].

    ``current``: (v_x, v_y, dv_x/dz, dv_y/dz) in the earth frame
    (:func:`~bauv_cli.dynamics.kernels.pack_current`); ``None``: still water.
    """
    out = np.zeros(6)
    if current is not None:
        _, _, z, phi, theta, psi = (float(value) for value in eta)
        v_x, v_y, shear_x, shear_y = (float(value) for value in current)
        earth = np.array([v_x + shear_x * z, v_y + shear_y * z, 0.0])
        out[:3] = J1(phi, theta, psi).T @ earth
    return out


def shear_acceleration(
    eta: Sequence[float], nu: Sequence[float], current: Sequence[float] | None
) -> np.ndarray:
    """The water's acceleration along the path, [J1^T (dv_c/dz) z_dot, 0] (6,) [m/s^2].

    How fast the water around the vehicle speeds up as it changes depth in a sheared current
    (zero in a uniform one); ``nu`` relative to the water.
    """
    out = np.zeros(6)
    if current is None:
        return out
    eta = np.asarray(eta, dtype=float)
    rotation = J1(*eta[3:6].tolist())
    ground = np.asarray(nu, dtype=float)[:3] + water_velocity(eta, current)[:3]
    z_dot = float(rotation[2] @ ground)
    out[:3] = rotation.T @ np.array([float(current[2]), float(current[3]), 0.0]) * z_dot
    return out


def reference_vehicle_derivatives(
    model: PlantModel,
    eta: Sequence[float],
    nu: Sequence[float],
    tau: Sequence[float],
    current: Sequence[float] | None = None,
    plane_angle: float = 0.0,
) -> np.ndarray:
    """d/dt [eta, nu] of Eqs. 7-9 and 50 in matrix form (12,).

    ``plane_angle``: the flapping plane's gamma [rad]; the coefficients and M are those of
    :meth:`~bauv_cli.dynamics.plant.PlantModel.plane_coefficients` and
    :meth:`~bauv_cli.dynamics.plant.PlantModel.plane_mass_matrix` (docs/model.md,
    "Dorsoventral physics").

    In a current ``nu`` is the velocity relative to the water, nu_r (docs/model.md,
    "Currents"). Fossen's M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot = tau_hydro(nu_r) + g + tau,
    with nu = nu_r + nu_c over ground, becomes, because M_RB nu_dot + C_RB(nu) nu =
    M_RB nu_r_dot + C_RB(nu_r) nu_r + M_RB [J1^T dv_c/dt, 0],
    M nu_r_dot = -C_RB(nu_r) nu_r + tau_hydro(nu_r) + g + tau - M_RB [J1^T (dv_c/dz) z_dot, 0];
    the kinematics take nu_r + nu_c.

    Raises
    ------
    PitchSingularityError
        When |cos theta| < PITCH_SINGULARITY_COS.
    """
    eta = np.asarray(eta, dtype=float)
    nu = np.asarray(nu, dtype=float)
    phi, theta, psi = eta[3:6].tolist()
    if math.cos(theta) < PITCH_SINGULARITY_COS:
        raise PitchSingularityError(theta)
    ground = nu + water_velocity(eta, current)
    eta_dot = np.concatenate((J1(phi, theta, psi) @ ground[:3], J2(phi, theta) @ nu[3:]))
    rigid_mass = rigid_body_mass_matrix(model.mass, model.r_g, model.inertia)
    forces = (
        rigid_body_coriolis_force(model.mass, model.r_g, model.inertia, nu)
        + hydrodynamic_force(model.plane_coefficients(plane_angle), nu)
        + reference_restoring_force(model, eta)
        + reference_radiation_force(model, eta, nu)
        + np.asarray(tau, dtype=float)
        - rigid_mass @ shear_acceleration(eta, nu, current)
    )
    mass_matrix = model.plane_mass_matrix(math.sin(plane_angle) ** 2)
    return np.concatenate((eta_dot, np.linalg.solve(mass_matrix, forces)))
