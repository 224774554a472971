"""The 6-DOF plant of Eq. 50, built once per run and evaluated in plain float maths.

``build_plant(vehicle)`` turns a validated :class:`~bauv_cli.config.schema.Vehicle` into a
frozen :class:`PlantModel`: the coefficients of Tables A2-A4 (overrides applied), the mass
properties, M = M_RB + M_A (Eq. 39) and its inverse, and the hull slices of the free surface.
``vehicle_derivatives(model, eta, nu, tau)`` then returns d/dt [eta, nu] (Eqs. 7 and 50)::

    eta_dot = [J1 nu_1, J2 nu_2]                                         (Eqs. 7-9)
    nu_dot  = M^-1 [-C_RB(nu) nu + tau_hydro(nu) + g_restoring(eta) + tau_surface + tau]

with the terms of :mod:`bauv_cli.dynamics.matrices` written out (docs/model.md, "Dynamics").
The hot path reads only floats and small read-only arrays of the model; nothing is looked up by
name and nothing is allocated except the few arrays of the result.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.errors import InputError
from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.hydrostatics import (
    DEFAULT_NODES_PER_SECTION,
    HullSlices,
    floating_depth,
    hull_slices,
    slice_sums,
)
from bauv_cli.dynamics.kernels import pack_plant
from bauv_cli.dynamics.kinematics import PITCH_SINGULARITY_COS, PitchSingularityError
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

#: Names of the 12 vehicle states, in state-vector order (earth pose, then body velocities).
VEHICLE_STATE_NAMES: tuple[str, ...] = (
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
)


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
    packed: tuple[np.ndarray, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        packed = pack_plant(
            self.rigid, self.hydro, self.weight, self.buoyancy, self.mass_inverse, self.slices,
            self.buoyancy_per_volume, self.radiation_coefficient,
        )  # fmt: skip
        object.__setattr__(self, "packed", packed)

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
    coefficients = dict(compute_coefficients(vehicle).values)
    props = mass_properties(vehicle)
    m = props.mass
    mass_matrix = rigid_body_mass_matrix(m, props.r_g, props.inertia) + added_mass_matrix(coefficients)
    symmetric = 0.5 * (mass_matrix + mass_matrix.T)
    smallest = float(np.min(np.linalg.eigvalsh(symmetric)))
    if smallest <= 0.0:
        raise InputError(
            None,
            "hydrodynamics.overrides" if vehicle.hydrodynamics.overrides else "mass.inertia",
            "mass matrix M = M_RB + M_A (Eq. 39) is not positive definite (smallest eigenvalue "
            f"{smallest:.4g}); check the added-mass overrides and the inertia",
        )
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
    )


def _as_floats(values: Sequence[float] | np.ndarray) -> list[float]:
    return values.tolist() if isinstance(values, np.ndarray) else list(values)


def vehicle_forces(
    model: PlantModel,
    eta: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
) -> tuple[float, float, float, float, float, float]:
    """Sum of the body-frame forces except tau: -C_RB nu + tau_hydro + g_restoring + surface.

    Returns the right-hand side of Eq. 50 without the input wrench [N, N m] (docs/model.md,
    "Dynamics"). Used by :func:`vehicle_derivatives`, which adds tau and applies M^-1.

    Raises
    ------
    PitchSingularityError
        When |cos theta| < ``PITCH_SINGULARITY_COS`` (no time attached; the integrator adds it).
    """
    _, _, z, phi, theta, _ = _as_floats(eta)
    u, v, w, p, q, r = _as_floats(nu)
    m, x_g, y_g, z_g, i_xx, i_yy, i_zz = model.rigid
    ct = math.cos(theta)
    if ct < PITCH_SINGULARITY_COS:
        raise PitchSingularityError(theta)
    st, sf, cf = math.sin(theta), math.sin(phi), math.cos(phi)

    # -C_RB(nu) nu, Eq. 33 (velocity terms moved to the right-hand side)
    a_u = -v * r + w * q
    a_v = -w * p + u * r
    a_w = -u * q + v * p
    f0 = -m * (a_u - x_g * (q * q + r * r) + y_g * p * q + z_g * p * r)
    f1 = -m * (a_v - y_g * (p * p + r * r) + z_g * q * r + x_g * q * p)
    f2 = -m * (a_w - z_g * (p * p + q * q) + x_g * r * p + y_g * r * q)
    f3 = -((i_zz - i_yy) * q * r + m * (y_g * a_w - z_g * a_v))
    f4 = -((i_xx - i_zz) * p * r + m * (z_g * a_u - x_g * a_w))
    f5 = -((i_yy - i_xx) * p * q + m * (x_g * a_v - y_g * a_u))

    # tau_hydro(nu): Tables A3 (Eq. 41) and A4 in Prestero's right-hand-side form
    (
        x_uu,
        x_vr,
        x_wq,
        x_qq,
        x_rr,
        y_vv,
        y_ur,
        y_uv,
        y_wp,
        y_pq,
        z_ww,
        z_uq,
        z_uw,
        z_vp,
        z_rp,
        k_pp,
        m_qq,
        m_uq,
        m_uw,
        m_vp,
        m_rp,
        n_rr,
        n_ur,
        n_uv,
        n_wp,
        n_pq,
    ) = model.hydro
    f0 += x_uu * u * abs(u) + x_vr * v * r + x_wq * w * q + x_qq * q * q + x_rr * r * r
    f1 += y_vv * v * abs(v) + y_ur * u * r + y_uv * u * v + y_wp * w * p + y_pq * p * q
    f2 += z_ww * w * abs(w) + z_uq * u * q + z_uw * u * w + z_vp * v * p + z_rp * r * p
    f3 += k_pp * p * abs(p)
    f4 += m_qq * q * abs(q) + m_uq * u * q + m_uw * u * w + m_vp * v * p + m_rp * r * p
    f5 += n_rr * r * abs(r) + n_ur * u * r + n_uv * u * v + n_wp * w * p + n_pq * p * q

    # Restoring forces (Fossen's g(eta); Eq. 49 up to its sign slips): weight W at r_g,
    # buoyancy through the free-surface model. e = earth "down" in the body frame.
    e1, e2, e3 = -st, ct * sf, ct * cf
    weight = model.weight
    f0 += weight * e1
    f1 += weight * e2
    f2 += weight * e3
    f3 += weight * (y_g * e3 - z_g * e2)
    f4 += weight * (z_g * e1 - x_g * e3)
    f5 += weight * (x_g * e2 - y_g * e1)
    slices = model.slices
    highest = max(slices.x_min * st, slices.x_max * st)
    if z - highest >= slices.radius_max * ct:
        # every slice submerged: B acts at the CB (the body origin), no moment
        buoyancy = model.buoyancy
        f0 -= buoyancy * e1
        f1 -= buoyancy * e2
        f2 -= buoyancy * e3
    else:
        volume, s_x, s_n, beam0, beam1, beam2 = slice_sums(slices, z, st, ct)
        k = model.buoyancy_per_volume
        buoyancy = k * volume
        # lever of B_sub about the CB: (B / V_hull) (S_sub - V_sub c_full)
        l1 = k * (s_x - volume * slices.centroid_x)
        l2 = k * s_n * sf
        l3 = k * s_n * cf
        f0 -= buoyancy * e1
        f1 -= buoyancy * e2
        f2 -= buoyancy * e3
        # e x L = L x (-e): the buoyancy moment. Its K part vanishes identically for
        # circular sections (the lever's (y, z) part is along n, parallel to e's (y, z)
        # part): buoyancy on a body of revolution passes through its axis.
        f3 += e2 * l3 - e3 * l2
        f4 += e3 * l1 - e1 * l3
        f5 += e1 * l2 - e2 * l1
        c_rad = model.radiation_coefficient
        if c_rad > 0.0 and beam0 > 0.0:
            # strip radiation damping of the piercing slices on their vertical velocity
            # V_z(x) = v0 + x v1 (earth z rate of the slice centre)
            v0 = e1 * u + e2 * v + e3 * w
            v1 = ct * (sf * r - cf * q)
            heave = -c_rad * (v0 * beam0 + v1 * beam1)
            lever = -c_rad * (v0 * beam1 + v1 * beam2)
            f0 += heave * e1
            f1 += heave * e2
            f2 += heave * e3
            f4 -= lever * e3
            f5 += lever * e2
    return (f0, f1, f2, f3, f4, f5)


def vehicle_derivatives(
    model: PlantModel,
    eta: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    tau: Sequence[float] | np.ndarray,
) -> np.ndarray:
    """d/dt [eta, nu] of the vehicle, Eqs. 7-9 and 50 (12,).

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

    Raises
    ------
    PitchSingularityError
        When |cos theta| < ``PITCH_SINGULARITY_COS``.
    """
    eta_f = _as_floats(eta)
    nu_f = _as_floats(nu)
    f0, f1, f2, f3, f4, f5 = vehicle_forces(model, eta_f, nu_f)
    t0, t1, t2, t3, t4, t5 = _as_floats(tau)
    _, _, _, phi, theta, psi = eta_f
    u, v, w, p, q, r = nu_f
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    out = np.empty(12)
    # Eq. 8: J1 (u, v, w)
    out[0] = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    out[1] = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    out[2] = -st * u + sf * ct * v + cf * ct * w
    # Eq. 9: J2 (p, q, r); cos theta >= PITCH_SINGULARITY_COS was checked above
    tt = st / ct
    out[3] = p + (sf * q + cf * r) * tt
    out[4] = cf * q - sf * r
    out[5] = (sf * q + cf * r) / ct
    # Eq. 50: nu_dot = M^-1 [forces + tau]
    np.dot(
        model.mass_inverse,
        np.array((f0 + t0, f1 + t1, f2 + t2, f3 + t3, f4 + t4, f5 + t5)),
        out=out[6:],
    )
    return out


def kinetic_energy(model: PlantModel, nu: Sequence[float] | np.ndarray) -> float:
    """Kinetic energy of body and added fluid, ½ nu^T M nu [J]."""
    nu = np.asarray(nu, dtype=float)
    return float(0.5 * nu @ model.mass_matrix @ nu)


def submerged_buoyancy(model: PlantModel, eta: Sequence[float] | np.ndarray) -> float:
    """Buoyancy of the submerged part of the hull, B V_sub / V_hull [N]."""
    _, _, z, _, theta, _ = _as_floats(eta)
    st, ct = math.sin(theta), math.cos(theta)
    slices = model.slices
    if z - max(slices.x_min * st, slices.x_max * st) >= slices.radius_max * ct:
        return model.buoyancy
    return model.buoyancy_per_volume * slice_sums(slices, z, st, ct)[0]
