"""The 6-DOF plant of Eq. 50, built once per run and evaluated by the compiled kernel.

``build_plant(vehicle)`` turns a validated :class:`~bauv_cli.config.schema.Vehicle` into a
frozen :class:`PlantModel`: the coefficients of Tables A2-A4 (overrides applied), the mass
properties, M = M_RB + M_A (Eq. 39) and its inverse, and the hull slices of the free surface.
``vehicle_derivatives(model, eta, nu, tau)`` then returns d/dt [eta, nu] (Eqs. 7 and 50)::

    eta_dot = [J1 nu_1, J2 nu_2]                                         (Eqs. 7-9)
    nu_dot  = M^-1 [-C_RB(nu) nu + tau_hydro(nu) + g_restoring(eta) + tau_surface + tau]

with the terms of :mod:`bauv_cli.dynamics.matrices` written out (docs/model.md, "Dynamics").
The equations live once, in :mod:`bauv_cli.dynamics.kernels` (numba), which reads the
constants packed at build time (``PlantModel.packed``); the matrix form they are tested
against is :mod:`bauv_cli.dynamics.reference`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from bauv_cli.coefficients import blend_plane, plane_coefficient_sets
from bauv_cli.config.errors import InputError
from bauv_cli.config.nomenclature import VEHICLE_STATE_NAMES as VEHICLE_STATE_NAMES  # re-exported
from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.hydrostatics import (
    DEFAULT_NODES_PER_SECTION,
    HullSlices,
    floating_depth,
    hull_slices,
    slice_sums,
)
from bauv_cli.dynamics.kernels import (
    PITCH_SINGULARITY,
    STILL_WATER,
    pack_plant,
    slice_work_table,
    vehicle_forces_kernel,
    vehicle_rates_kernel,
)
from bauv_cli.dynamics.kinematics import PitchSingularityError
from bauv_cli.dynamics.matrices import added_mass_matrix, rigid_body_mass_matrix
from bauv_cli.hull import mass_properties

#: Order of the hydrodynamic coefficients in :attr:`PlantModel.hydro` (Tables A3, A4).
HYDRO_ORDER: tuple[str, ...] = (
    "X_uu",
    "X_vr",
    "X_wq",
    "X_qq",
    "X_rr",
    "Y_vv",
    "Y_ur",
    "Y_uv",
    "Y_wp",
    "Y_pq",
    "Z_ww",
    "Z_uq",
    "Z_uw",
    "Z_vp",
    "Z_rp",
    "K_pp",
    "M_qq",
    "M_uq",
    "M_uw",
    "M_vp",
    "M_rp",
    "N_rr",
    "N_ur",
    "N_uv",
    "N_wp",
    "N_pq",
)


#: The rows/columns of the mass matrix that the flapping plane changes (v and r; Eq. 39).
LATERAL_AXES = (1, 5)


@dataclass(frozen=True)
class PlantModel:
    """Everything the plant needs, precomputed once per run (read-only).

    Attributes
    ----------
    rigid
        (m [kg], x_g, y_g, z_g [m], I_xx, I_yy, I_zz [kg m^2]) about the CB.
    hydro
        Coefficients in :data:`HYDRO_ORDER` [SI, Tables A3-A4].
    weight, buoyancy
        W and the fully submerged B [N] (Table 1).
    mass_matrix
        M = M_RB + M_A of Eq. 39 (6 x 6) [kg, kg m, kg m^2].
    mass_inverse
        M^-1 (6 x 6), read-only.
    slices
        Hull slices of the free-surface model.
    buoyancy_per_volume
        B / V_hull [N/m^3]: the buoyancy of a submerged volume scales with it.
    radiation_coefficient
        rho omega_r [kg/(m^3 s)] of the strip radiation damping b' = rho omega_r b^2 of a
        surface-piercing slice (0 when switched off).
    radiation_frequency
        omega_r [rad/s], the heave natural frequency of the floating hull.
    coefficients
        All coefficients by name (for reports; not used in the hot path).
    dorsoventral
        The same at gamma = 90 deg: the caudal fin section's lateral added mass by Eq. 36
        (docs/model.md, "Dorsoventral physics"); an empty mapping: no change with the plane.
    packed
        The constants as the compiled kernel reads them (:func:`~bauv_cli.dynamics.kernels.pack_plant`).
    """

    rigid: tuple[float, float, float, float, float, float, float]
    hydro: tuple[float, ...]
    weight: float
    buoyancy: float
    mass_matrix: np.ndarray
    mass_inverse: np.ndarray
    slices: HullSlices
    buoyancy_per_volume: float
    radiation_coefficient: float
    radiation_frequency: float
    coefficients: Mapping[str, float]
    dorsoventral: Mapping[str, float] = field(default_factory=dict)
    packed: tuple[np.ndarray, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        hydro_delta = mass_delta = None
        if self.dorsoventral:
            hydro_delta = tuple(self.dorsoventral[n] - self.coefficients[n] for n in HYDRO_ORDER)
            mass_delta = (
                self.plane_mass_matrix(1.0)[np.ix_(LATERAL_AXES, LATERAL_AXES)]
                - self.mass_matrix[np.ix_(LATERAL_AXES, LATERAL_AXES)]
            )
        packed = pack_plant(
            self.rigid, self.hydro, self.weight, self.buoyancy, self.mass_inverse,
            rigid_body_mass_matrix(self.rigid[0], self.rigid[1:4], self.rigid[4:7]), self.slices,
            self.buoyancy_per_volume,
            self.radiation_coefficient,
            hydro_delta, mass_delta,
        )  # fmt: skip
        object.__setattr__(self, "packed", packed)

    def plane_coefficients(self, plane_angle: float) -> dict[str, float]:
        """The coefficients with the flapping plane at ``plane_angle`` = gamma [rad] (blended)."""
        if not self.dorsoventral:
            return dict(self.coefficients)
        return blend_plane(self.coefficients, self.dorsoventral, plane_angle)

    def plane_mass_matrix(self, plane: float) -> np.ndarray:
        """M = M_RB + M_A at sin^2(gamma) = ``plane`` (6 x 6): M_0 + plane (M_90 - M_0)."""
        if plane == 0.0 or not self.dorsoventral:
            return self.mass_matrix
        rigid = rigid_body_mass_matrix(self.rigid[0], self.rigid[1:4], self.rigid[4:7])
        dorsoventral = rigid + added_mass_matrix(self.dorsoventral)
        return self.mass_matrix + plane * (dorsoventral - self.mass_matrix)

    @property
    def mass(self) -> float:
        """Rigid-body mass m [kg]."""
        return self.rigid[0]

    @property
    def r_g(self) -> tuple[float, float, float]:
        """Centre of gravity in the body frame [m]."""
        return (self.rigid[1], self.rigid[2], self.rigid[3])

    @property
    def inertia(self) -> tuple[float, float, float]:
        """Diagonal inertia about the CB [kg m^2]."""
        return (self.rigid[4], self.rigid[5], self.rigid[6])


def radiation_frequency(slices: HullSlices, weight: float, buoyancy: float, heave_mass: float) -> float:
    """Heave natural frequency of the floating hull, omega_r = sqrt(k / (m - Z_wdot)) [rad/s].

    k = (B / V_hull) A_wp is the hydrostatic heave stiffness at the level floating draft
    (V_sub / V_hull = W / B); a vehicle with W >= B never floats and is evaluated at half
    immersion, where it crosses the surface.
    """
    fraction = weight / buoyancy if weight < buoyancy else 0.5
    depth = floating_depth(slices, fraction)
    ratio = np.clip(depth / slices.radius, -1.0, 1.0)
    waterplane = float(np.sum(slices.weight * 2.0 * slices.radius * np.sqrt(1.0 - ratio**2)))
    stiffness = buoyancy / slices.volume * waterplane
    return math.sqrt(stiffness / heave_mass)


def build_plant(
    vehicle: Vehicle,
    *,
    surface_radiation_damping: bool | None = None,
    nodes_per_section: int = DEFAULT_NODES_PER_SECTION,
) -> PlantModel:
    """Precompute the :class:`PlantModel` of a vehicle (once per run).

    Parameters
    ----------
    vehicle
        A validated vehicle; its ``hydrodynamics.overrides`` act on every coefficient.
    surface_radiation_damping
        Include the linear wave-radiation damping of surface-piercing slices
        (docs/model.md, "Free surface"); ``None``: the vehicle file's
        ``hydrodynamics.surface_radiation_damping``.
    nodes_per_section
        Gauss-Legendre nodes per hull section of the free-surface slices.

    Raises
    ------
    InputError
        If M is not positive definite (e.g. added-mass overrides larger than the body); the
        error names the field but not the file, which the caller adds.
    """
    sideways, turned = plane_coefficient_sets(vehicle, (0.0, 0.5 * math.pi))
    coefficients, dorsoventral = dict(sideways.values), dict(turned.values)
    props = mass_properties(vehicle)
    m = props.mass
    rigid = rigid_body_mass_matrix(m, props.r_g, props.inertia)
    mass_matrix = rigid + added_mass_matrix(coefficients)
    for matrix in (mass_matrix, rigid + added_mass_matrix(dorsoventral)):
        _check_positive_definite(vehicle, matrix)
    mass_inverse = np.linalg.inv(mass_matrix)
    mass_matrix.flags.writeable = False
    mass_inverse.flags.writeable = False
    slices = hull_slices(vehicle, nodes_per_section)
    weight, buoyancy = vehicle.mass.W, vehicle.mass.B
    omega = radiation_frequency(slices, weight, buoyancy, m - coefficients["Z_wdot"])
    if surface_radiation_damping is None:
        surface_radiation_damping = vehicle.hydrodynamics.surface_radiation_damping
    radiation = vehicle.environment.rho * omega if surface_radiation_damping else 0.0
    return PlantModel(
        rigid=(m, *props.r_g, *props.inertia),
        hydro=tuple(coefficients[name] for name in HYDRO_ORDER),
        weight=weight,
        buoyancy=buoyancy,
        mass_matrix=mass_matrix,
        mass_inverse=mass_inverse,
        slices=slices,
        buoyancy_per_volume=buoyancy / slices.volume,
        radiation_coefficient=radiation,
        radiation_frequency=omega,
        coefficients=MappingProxyType(coefficients),
        dorsoventral=MappingProxyType(dorsoventral),
    )


def _check_positive_definite(vehicle: Vehicle, mass_matrix: np.ndarray) -> None:
    """Raise InputError unless M (either swimming plane's) is positive definite."""
    symmetric = 0.5 * (mass_matrix + mass_matrix.T)
    smallest = float(np.min(np.linalg.eigvalsh(symmetric)))
    if smallest <= 0.0:
        raise InputError(
            None,
            "hydrodynamics.overrides" if vehicle.hydrodynamics.overrides else "mass.inertia",
            "mass matrix M = M_RB + M_A (Eq. 39) is not positive definite (smallest eigenvalue "
            f"{smallest:.4g}); check the added-mass overrides and the inertia",
        )


def _kernel_state(eta: Sequence[float] | np.ndarray, nu: Sequence[float] | np.ndarray) -> np.ndarray:
    state = np.empty(12)
    state[:6], state[6:] = eta, nu
    return state


def _raise_pitch(status: np.ndarray, info: np.ndarray) -> None:
    if status[0] == PITCH_SINGULARITY:
        raise PitchSingularityError(float(info[0]))


def vehicle_forces(
    model: PlantModel,
    eta: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
) -> tuple[float, float, float, float, float, float]:
    """Sum of the body-frame forces except tau: -C_RB nu + tau_hydro + g_restoring + surface.

    Returns the right-hand side of Eq. 50 without the input wrench [N, N m] (docs/model.md,
    "Dynamics"), from the compiled kernel
    (:func:`~bauv_cli.dynamics.kernels.vehicle_forces_kernel`).

    Raises
    ------
    PitchSingularityError
        When |cos theta| < ``PITCH_SINGULARITY_COS`` (no time attached; the integrator adds it).
    """
    out, status, info = np.empty(6), np.zeros(2, np.int64), np.zeros(1)
    plant, slices = model.packed
    vehicle_forces_kernel(plant, slice_work_table(slices), _kernel_state(eta, nu), out, status, info)
    _raise_pitch(status, info)
    f0, f1, f2, f3, f4, f5 = out.tolist()
    return (f0, f1, f2, f3, f4, f5)


def vehicle_derivatives(
    model: PlantModel,
    eta: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    tau: Sequence[float] | np.ndarray,
    current: np.ndarray | None = None,
    plane_angle: float = 0.0,
) -> np.ndarray:
    """d/dt [eta, nu] of the vehicle, Eqs. 7-9 and 50 (12,), from the compiled kernel.

    The matrix form is :func:`bauv_cli.dynamics.reference.reference_vehicle_derivatives`.

    Parameters
    ----------
    model
        The precomputed plant.
    eta
        Pose (x, y, z [m], phi, theta, psi [rad]), earth frame NED.
    nu
        Body velocities (u, v, w [m/s], p, q, r [rad/s]).
    tau
        Input wrench on the body about the CB (X, Y, Z [N], K, M, N [N m]).
    current
        The water's motion (:func:`~bauv_cli.dynamics.kernels.pack_current`); ``None``: still.
        ``nu`` is then the velocity relative to the water, nu_r (docs/model.md, "Currents").
    plane_angle
        The flapping plane's gamma [rad] (0 sideways, pi/2 dorsoventral): the lateral added
        mass and its cross terms turn with it (docs/model.md, "Dorsoventral physics").

    Raises
    ------
    PitchSingularityError
        When |cos theta| < ``PITCH_SINGULARITY_COS``.
    """
    out, status, info = np.empty(12), np.zeros(2, np.int64), np.zeros(1)
    plant, slices = model.packed
    wrench = np.asarray(tau, dtype=float)
    water = STILL_WATER if current is None else np.asarray(current, dtype=float)
    plane = math.sin(plane_angle) ** 2
    table = slice_work_table(slices)  # the kernel writes its scratch rows
    vehicle_rates_kernel(plant, table, _kernel_state(eta, nu), wrench, water, plane, out, status, info)
    _raise_pitch(status, info)
    return out


def kinetic_energy(model: PlantModel, nu: Sequence[float] | np.ndarray) -> float:
    """Kinetic energy of body and added fluid, ½ nu^T M nu [J]."""
    nu = np.asarray(nu, dtype=float)
    return float(0.5 * nu @ model.mass_matrix @ nu)


def submerged_buoyancy(model: PlantModel, eta: Sequence[float] | np.ndarray) -> float:
    """Buoyancy of the submerged part of the hull, B V_sub / V_hull [N]."""
    z, theta = float(eta[2]), float(eta[4])
    st, ct = math.sin(theta), math.cos(theta)
    slices = model.slices
    if z - max(slices.x_min * st, slices.x_max * st) >= slices.radius_max * ct:
        return model.buoyancy
    return model.buoyancy_per_volume * slice_sums(slices, z, st, ct)[0]
