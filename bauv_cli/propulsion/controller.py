"""Limb controller (Eqs. 28-31) and the assembled propulsion model (hot path).

The limb controller is computed-torque control in limb space (Eqs. 28-31):
F = M_P (d_ddot_D + kp e + kv e_dot) + H, e = d_D - d. With an exact model the limb error obeys
e_ddot + kv e_dot + kp e = 0 (kp = 2500, kv = 100: omega_n = 50 rad/s, zeta = 1, "critically
damped"). The controller's model knows the moving part's mass and inertia and the actuator
rods, but not the water load on the fin, which it cannot measure (the paper's reference [22]
models the mechanism only): the achieved beta lags the desired one. ``feedforward_fin_load``
gives the controller the true load instead (a perfect-knowledge bound).

The plant is the moving part's rotation about the twist-locked pivot (docs/model.md,
"Propulsion: transmission and limb controller"): generalised coordinates (alpha, beta_M), with
gamma set by the swimming mode, so the propulsion state is x_p = (alpha, beta_M, alpha_dot,
beta_M_dot), 4 states appended to the vehicle's 12. The moving assembly (platform, fin and the
actuator rods lumped at the joints B_i) is driven by the actuator forces and by the TRUE fin
load, which is affine in the fin's angular acceleration (its added mass): one evaluation gives
the load and its linear map (:class:`AffineFinLoad`), so the plant is solved for without an
algebraic loop. The ``ideal``
controller makes beta exact: the platform follows the reference and the limb forces come from
the inverse dynamics (no extra states).

:func:`propulsion_rates` is called every integrator stage (plain floats: the state rates and the
wrench), :func:`propulsion_step` at every output sample (all outputs, as arrays);
:class:`PropulsionModel` holds every per-run constant.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.schema import Vehicle
from bauv_cli.propulsion.fin_load import FinLoadAffine
from bauv_cli.propulsion.flapping import FlappingGenerator, FlappingReference
from bauv_cli.propulsion.mechanism import (
    SINGULARITY_CONDITION,
    MechanismGeometry,
    PoseLists,
    Vec,
    condition_number,
    gram_condition,
    mechanism_geometry,
    pose_lists,
    singular_pose_error,
    solve2_floats,
)
from bauv_cli.propulsion.transmission import (
    CARDAN,
    JOINT_MODELS,
    MovingBody,
    body_inertia_floats,
    loads_floats,
    moving_body,
)

#: fin_load(e_axis, n_plate, omega_fin, omega_fin_dot, nu, nu_dot) -> (force [N],
#: moment about the pivot [N m]), body frame, numpy arrays (e.g. ``no_fin_load``; the
#: hand-made loads of the tests). :class:`EvaluatedFinLoad` adapts one to the propulsion step.
FinLoadFunction = Callable[
    [np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray | None],
    tuple[np.ndarray, np.ndarray],
]


@runtime_checkable
class AffineFinLoad(Protocol):
    """The water load on the fin as the propulsion step uses it (plain floats, body frame).

    Both methods take (e_axis, n_plate, omega_fin, omega_fin_dot) as 3-tuples and (nu,
    nu_dot) as 6-sequences, as :func:`~bauv_cli.propulsion.fin_load.caudal_fin_load` does;
    e.g. :class:`~bauv_cli.propulsion.fin_load.CaudalFinLoad` (analytic) or
    :class:`EvaluatedFinLoad` (any :data:`FinLoadFunction`).
    """

    def load(
        self,
        e_axis: Vec,
        n_plate: Vec,
        omega_fin: Vec,
        omega_fin_dot: Vec,
        nu: Sequence[float],
        nu_dot: Sequence[float] | None = None,
    ) -> tuple[Vec, Vec]:
        """Force [N] and moment about the pivot [N m]."""
        ...

    def affine(
        self,
        e_axis: Vec,
        n_plate: Vec,
        omega_fin: Vec,
        omega_fin_dot: Vec,
        nu: Sequence[float],
        nu_dot: Sequence[float] | None = None,
    ) -> FinLoadAffine:
        """The load at ``omega_fin_dot`` and its linear map in the fin's angular acceleration."""
        ...


@dataclass(frozen=True)
class EvaluatedFinLoad:
    """A :data:`FinLoadFunction` as an :class:`AffineFinLoad`, its linear part by evaluation.

    The load must be affine in omega_fin_dot (an added mass, as every fin load is): the
    linear map's columns are the load at omega_fin_dot + e_k minus the load at omega_fin_dot
    (four evaluations; ``load`` is one).
    """

    function: FinLoadFunction

    def load(
        self,
        e_axis: Vec,
        n_plate: Vec,
        omega_fin: Vec,
        omega_fin_dot: Vec,
        nu: Sequence[float],
        nu_dot: Sequence[float] | None = None,
    ) -> tuple[Vec, Vec]:
        """Force [N] and moment about the pivot [N m]: one call of ``function``."""
        rates = None if nu_dot is None else np.asarray(nu_dot, dtype=float)
        force, moment = self.function(
            np.array(e_axis), np.array(n_plate), np.array(omega_fin), np.array(omega_fin_dot),
            np.asarray(nu, dtype=float), rates,
        )  # fmt: skip
        return _vec(force), _vec(moment)

    def affine(
        self,
        e_axis: Vec,
        n_plate: Vec,
        omega_fin: Vec,
        omega_fin_dot: Vec,
        nu: Sequence[float],
        nu_dot: Sequence[float] | None = None,
    ) -> FinLoadAffine:
        """The load at ``omega_fin_dot`` and d(load)/d(omega_fin_dot) [kg m, kg m^2]."""
        force, moment = self.load(e_axis, n_plate, omega_fin, omega_fin_dot, nu, nu_dot)
        force_columns, moment_columns = [], []
        for k in range(3):
            shifted = tuple(a + (1.0 if i == k else 0.0) for i, a in enumerate(omega_fin_dot))
            f_k, m_k = self.load(e_axis, n_plate, omega_fin, shifted, nu, nu_dot)
            force_columns.append(tuple(b - a for a, b in zip(force, f_k, strict=True)))
            moment_columns.append(tuple(b - a for a, b in zip(moment, m_k, strict=True)))
        force_map, moment_map = _transpose(force_columns), _transpose(moment_columns)
        return FinLoadAffine(force, moment, force_map, moment_map)


def _floats(values: Sequence[float] | np.ndarray) -> Sequence[float]:
    """An array as plain Python floats, any other sequence as it is.

    numpy scalars would make the float arithmetic several times slower.
    """
    return values.tolist() if isinstance(values, np.ndarray) else values


def _vec(values: object) -> Vec:
    x, y, z = np.asarray(values, dtype=float).tolist()
    return (x, y, z)


def _transpose(columns: Sequence[Sequence[float]]) -> tuple[Vec, Vec, Vec]:
    (a, b, c), (d, e, f), (g, h, i) = columns
    return ((a, d, g), (b, e, h), (c, f, i))


PD = "pd"
IDEAL = "ideal"
#: Limb controller options.
CONTROLLERS = (PD, IDEAL)
#: Number of propulsion states of the ``pd`` controller: (alpha, beta_M, alpha_dot, beta_M_dot).
PD_STATES = 4
#: Largest |alpha|, |beta_M| the platform may reach [rad]: twice the +-30 deg design range.
#: Beyond it the limbs would have to pass the fin through the hull; a controller that lets the
#: fin get there cannot hold it against its load, and the run stops (docs/model.md).
WORKSPACE_LIMIT = math.radians(60.0)


def workspace_error(t: float, alpha: float, beta_m: float) -> SimulationError:
    """The platform left its workspace at time ``t`` [s], angles alpha, beta_M [rad]."""
    return SimulationError(
        f"limb controller: at t = {t:.4g} s the platform is at alpha = "
        f"{math.degrees(alpha):.3g} deg, beta_M = {math.degrees(beta_m):.3g} deg, beyond "
        f"the +-{math.degrees(WORKSPACE_LIMIT):.0f} deg workspace: the PD law (whose model "
        "omits the water load) cannot hold the fin; use the ideal controller, "
        "feedforward_fin_load, or a smaller fin virtual mass"
    )


def no_fin_load(
    e_axis: np.ndarray,
    n_plate: np.ndarray,
    omega_fin: np.ndarray,
    omega_fin_dot: np.ndarray,
    nu: np.ndarray,
    nu_dot: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Zero water load (the mechanism flapping in air; tests)."""
    return np.zeros(3), np.zeros(3)


@dataclass(frozen=True)
class PropulsionModel:
    """Per-run constants of the propulsion subsystem.

    Parameters
    ----------
    geometry
        Mechanism constants (Eqs. 13-19).
    body
        Moving assembly (platform, fin, actuator rods).
    kp, kv
        Limb PD gains of Eq. 28 [1/s^2, 1/s].
    fin_load
        The water load on the fin, an :class:`AffineFinLoad` (:func:`build_propulsion_model`
        wraps a :data:`FinLoadFunction` in :class:`EvaluatedFinLoad`).
    controller
        ``"pd"`` (computed torque, Eqs. 28-31) or ``"ideal"`` (beta exact).
    feedforward_fin_load
        ``pd`` only: the controller's model includes the true fin load.
    joint
        Restrictive joint model, ``"cardan"`` (twist locked) or ``"spherical"`` (``ideal``
        only; singular in sideways mode).
    """

    geometry: MechanismGeometry
    body: MovingBody
    kp: float
    kv: float
    fin_load: AffineFinLoad
    controller: str = PD
    feedforward_fin_load: bool = False
    joint: str = CARDAN

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            known = ", ".join(CONTROLLERS)
            raise ValueError(f"limb controller {self.controller!r} is unknown; use one of {known}")
        if self.joint not in JOINT_MODELS:
            known = ", ".join(JOINT_MODELS)
            raise ValueError(f"joint model {self.joint!r} is unknown; use one of {known}")
        if self.controller == PD and self.joint != CARDAN:
            raise ValueError("the pd limb controller needs the twist-locked (cardan) joint")
        if not isinstance(self.fin_load, AffineFinLoad):
            raise TypeError(
                "PropulsionModel.fin_load must have load() and affine() (AffineFinLoad); wrap a "
                "plain fin-load function in EvaluatedFinLoad"
            )
        for name in ("kp", "kv"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"limb gain {name} = {value!r} must be > 0")

    @property
    def n_states(self) -> int:
        """Number of propulsion states appended to the vehicle's 12 (4 for pd, 0 ideal)."""
        return PD_STATES if self.controller == PD else 0


def build_propulsion_model(
    vehicle: Vehicle,
    fin_load: AffineFinLoad | FinLoadFunction,
    *,
    controller: str = PD,
    feedforward_fin_load: bool | None = None,
    joint: str = CARDAN,
) -> PropulsionModel:
    """Build the propulsion model of a vehicle once per run.

    ``fin_load`` is e.g. ``CaudalFinLoad(fin_load_model(vehicle))`` (the LAEBT load with its
    analytic linear part) or a :data:`FinLoadFunction`, which is wrapped in
    :class:`EvaluatedFinLoad`.
    """
    if not isinstance(fin_load, AffineFinLoad):
        fin_load = EvaluatedFinLoad(fin_load)
    if feedforward_fin_load is None:
        feedforward_fin_load = vehicle.mechanism.fin_load_feedforward
    return PropulsionModel(
        geometry=mechanism_geometry(vehicle),
        body=moving_body(vehicle),
        kp=vehicle.mechanism.kp,
        kv=vehicle.mechanism.kv,
        fin_load=fin_load,
        controller=controller,
        feedforward_fin_load=feedforward_fin_load,
        joint=joint,
    )


@dataclass(frozen=True, slots=True)
class PropulsionOutput:
    """What the propulsion subsystem gives at one instant (body frame).

    Parameters
    ----------
    state_derivative
        d x_p / dt (empty for ``ideal``).
    wrench
        Propulsion wrench on the vehicle about the CB, (X, Y, Z, K, M, N) [N, N m].
    beta, beta_desired
        Achieved and desired fin angle (Table 3 sign: + starboard / bottom) [rad].
    gamma
        Platform angle gamma [rad] (swimming mode).
    limb_lengths, limb_lengths_desired
        d_i and d_iD [m].
    limb_speeds
        d_dot_i [m/s].
    limb_forces
        Actuator forces F_i along n_AB [N] (positive pushes the platform from A_i to B_i).
    fin_force, fin_moment
        Water load on the fin [N] and its moment about the pivot [N m].
    restrictive_force, joint_couple
        Restrictive limb's force and the pivot's couple on the moving part [N, N m].
    fin_axis
        Unit vector e = z_M from the pivot to the trailing edge at the achieved pose [-].
    """

    state_derivative: np.ndarray
    wrench: np.ndarray
    beta: float
    beta_desired: float
    gamma: float
    limb_lengths: np.ndarray
    limb_lengths_desired: np.ndarray
    limb_speeds: np.ndarray
    limb_forces: np.ndarray
    fin_force: np.ndarray
    fin_moment: np.ndarray
    restrictive_force: np.ndarray
    joint_couple: np.ndarray
    fin_axis: np.ndarray


def initial_state(
    model: PropulsionModel,
    generator: FlappingGenerator,
    t0: float = 0.0,
    *,
    on_reference: bool = False,
) -> np.ndarray:
    """Return the initial propulsion state at ``t0`` [s] (empty for ``ideal``).

    By default the fin starts at rest at the reference's angle (a run starts with the fin
    still; a law such as case 1 then asks for beta_dot = A_M 2 pi f at once, and the PD law
    smooths that step). ``on_reference`` also matches the reference's rate.
    """
    if model.controller == IDEAL:
        return np.zeros(0)
    ref = generator.reference(t0)
    s = ref.beta_sign
    rate = s * ref.beta_dot if on_reference else 0.0
    return np.array([0.0, s * ref.beta, 0.0, rate])


def _platform_motion(
    geometry: MechanismGeometry,
    alpha: float,
    beta_m: float,
    gamma: float,
    alpha_dot: float,
    beta_m_dot: float,
    gamma_dot: float,
    gamma_ddot: float,
) -> tuple[PoseLists, Vec, Vec, Vec, Vec]:
    """(pose, u_x, u_y, omega, a_v) of one platform configuration and motion, body axes.

    u_x = x_M and u_y = R_B^F Rz(gamma) e_y are the free axes of alpha and beta_M, omega =
    R_B^F E q_dot the platform's angular velocity relative to the hull and a_v = R_B^F (E_dot
    q_dot) + e_z gamma_ddot, so that omega_dot = u_x alpha_ddot + u_y beta_M_ddot + a_v: the
    relations of :func:`~bauv_cli.propulsion.mechanism.euler_rate_matrix` and
    ``euler_rate_product`` (Eqs. 8, 19, 22-23), in plain floats.
    """
    pose = pose_lists(geometry, alpha, beta_m, gamma)
    cb, sb = math.cos(beta_m), math.sin(beta_m)
    cg, sg = math.cos(gamma), math.sin(gamma)
    uxf0, uxf1, uxf2 = cg * cb, sg * cb, -sb  # u_x, u_y in {O_F}
    uyf0, uyf1 = -sg, cg
    wp0, wp1 = beta_m_dot * uyf0, beta_m_dot * uyf1  # gamma_dot e_z + beta_dot u_y
    bg = beta_m_dot * gamma_dot
    # E_dot q_dot in {O_F}
    edq0 = -bg * uyf1 + alpha_dot * (wp1 * uxf2 - gamma_dot * uxf1)
    edq1 = bg * uyf0 + alpha_dot * (gamma_dot * uxf0 - wp0 * uxf2)
    edq2 = alpha_dot * (wp0 * uxf1 - wp1 * uxf0)
    (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = geometry.rotation_rows
    (uxx, _, _), (uxy, _, _), (uxz, _, _) = pose.rotation  # x_M = R_B^F (cg cb, sg cb, -sb)
    uyx, uyy, uyz = f00 * uyf0 + f01 * uyf1, f10 * uyf0 + f11 * uyf1, f20 * uyf0 + f21 * uyf1
    omega = (
        uxx * alpha_dot + uyx * beta_m_dot + f02 * gamma_dot,
        uxy * alpha_dot + uyy * beta_m_dot + f12 * gamma_dot,
        uxz * alpha_dot + uyz * beta_m_dot + f22 * gamma_dot,
    )
    bias = (
        f00 * edq0 + f01 * edq1 + f02 * edq2 + f02 * gamma_ddot,
        f10 * edq0 + f11 * edq1 + f12 * edq2 + f12 * gamma_ddot,
        f20 * edq0 + f21 * edq1 + f22 * edq2 + f22 * gamma_ddot,
    )
    return pose, (uxx, uxy, uxz), (uyx, uyy, uyz), omega, bias


def _desired_motion(
    geometry: MechanismGeometry, ref: FlappingReference
) -> tuple[PoseLists, Vec, Vec, Vec, Vec]:
    """(pose, u_x, u_y, omega, omega_dot) of the reference motion: alpha = 0, beta_M = s beta.

    :func:`_platform_motion` with alpha = alpha_dot = 0 and the reference's beta_M_ddot =
    s beta_ddot (Eq. 10), so omega_dot = u_y beta_M_ddot + a_v with a_v = R_B^F (beta_M_dot
    gamma_dot e_z x u_y) + e_z gamma_ddot.
    """
    s = ref.beta_sign
    gamma, gamma_dot, gamma_ddot = ref.gamma, ref.gamma_dot, ref.gamma_ddot
    b_dot, b_ddot = s * ref.beta_dot, s * ref.beta_ddot
    pose = pose_lists(geometry, 0.0, s * ref.beta, gamma)
    cg, sg = math.cos(gamma), math.sin(gamma)
    bg = b_dot * gamma_dot
    edq0, edq1 = -bg * cg, bg * -sg  # E_dot q_dot in {O_F} (its z component is 0)
    (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = geometry.rotation_rows
    (uxx, _, _), (uxy, _, _), (uxz, _, _) = pose.rotation  # x_M
    uyx, uyy, uyz = f00 * -sg + f01 * cg, f10 * -sg + f11 * cg, f20 * -sg + f21 * cg
    omega = (
        uyx * b_dot + f02 * gamma_dot,
        uyy * b_dot + f12 * gamma_dot,
        uyz * b_dot + f22 * gamma_dot,
    )
    omega_dot = (
        uyx * b_ddot + (f00 * edq0 + f01 * edq1 + f02 * gamma_ddot),
        uyy * b_ddot + (f10 * edq0 + f11 * edq1 + f12 * gamma_ddot),
        uyz * b_ddot + (f20 * edq0 + f21 * edq1 + f22 * gamma_ddot),
    )
    return pose, (uxx, uxy, uxz), (uyx, uyy, uyz), omega, omega_dot


def _free_axis_gram(
    ju: Sequence[tuple[float, float]], angles: tuple[float, float, float]
) -> tuple[float, float, float]:
    """(J U)^T (J U) = [[a, b], [b, d]] after the singularity check of the twist-locked pivot."""
    (p0, q0), (p1, q1), (p2, q2) = ju
    a = p0 * p0 + p1 * p1 + p2 * p2
    b = p0 * q0 + p1 * q1 + p2 * q2
    d = q0 * q0 + q1 * q1 + q2 * q2
    cond = gram_condition(a, b, d)
    if not cond <= SINGULARITY_CONDITION:
        raise singular_pose_error(angles, "twist-locked limb Jacobian J U", cond)
    return a, b, d


def propulsion_step(
    model: PropulsionModel,
    t: float,
    state: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    generator: FlappingGenerator,
    nu_dot: Sequence[float] | np.ndarray | None = None,
) -> PropulsionOutput:
    """Evaluate the propulsion subsystem at time ``t`` [s].

    Parameters
    ----------
    model
        Per-run constants.
    t
        Time [s].
    state
        Propulsion state x_p (``model.n_states`` values; ignored for ``ideal``).
    nu
        Vehicle velocity (u, v, w, p, q, r) relative to the water [m/s, rad/s].
    generator
        The flapping law in force.
    nu_dot
        Optional vehicle acceleration, passed to the fin load [m/s^2, rad/s^2].

    Raises
    ------
    SimulationError
        Singular mechanism pose, platform outside its workspace, or non-finite fin load.
    """
    (
        rates, wrench, beta, beta_desired, gamma, lengths, lengths_desired, speeds, forces,
        fin_force, fin_moment, restrictive, couple, fin_axis,
    ) = _step_floats(model, t, state, nu, generator, nu_dot)  # fmt: skip
    return PropulsionOutput(
        state_derivative=np.array(rates),
        wrench=np.array(wrench),
        beta=beta,
        beta_desired=beta_desired,
        gamma=gamma,
        limb_lengths=np.array(lengths),
        limb_lengths_desired=np.array(lengths_desired),
        limb_speeds=np.array(speeds),
        limb_forces=np.array(forces),
        fin_force=np.array(fin_force),
        fin_moment=np.array(fin_moment),
        restrictive_force=np.array(restrictive),
        joint_couple=np.array(couple),
        fin_axis=np.array(fin_axis),
    )


def fin_axial_flow(model: PropulsionModel, output: PropulsionOutput, nu: Sequence[float]) -> float:
    """Speed of the water along the fin, from the pivot toward the trailing edge [m/s] (F2).

    -u = -V_O . e with V_O = v + omega_b x r_P the pivot's velocity and e the fin axis of the
    step's achieved pose (``output.fin_axis``), the u of the fin load. Positive in forward
    swimming; negative means the flow at the fin is reversed (the trailing edge leads), where
    Lighthill's wake term, which sheds vorticity at the trailing edge, is outside its range
    (docs/model.md, "Known limits").
    """
    vx, vy, vz, p, q, r = (float(value) for value in nu)
    px, py, pz = model.geometry.pivot_xyz
    pivot_velocity = (vx + q * pz - r * py, vy + r * px - p * pz, vz + p * py - q * px)
    return -float(np.dot(pivot_velocity, output.fin_axis))


def propulsion_rates(
    model: PropulsionModel,
    t: float,
    state: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    generator: FlappingGenerator,
    nu_dot: Sequence[float] | np.ndarray | None = None,
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Return d x_p / dt and the propulsion wrench (X, Y, Z, K, M, N) [N, N m], plain floats.

    :func:`propulsion_step` without building its arrays: what the integrator needs every
    right-hand side (arguments and errors as for :func:`propulsion_step`).
    """
    out = _step_floats(model, t, state, nu, generator, nu_dot)
    return out[0], out[1]


def _step_floats(
    model: PropulsionModel,
    t: float,
    state: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    generator: FlappingGenerator,
    nu_dot: Sequence[float] | np.ndarray | None,
) -> tuple:
    """:func:`propulsion_step` in plain floats (hot path).

    Returns the fields of :class:`PropulsionOutput` in their order, as floats and tuples.
    """
    nu = _floats(nu)
    if nu_dot is not None:
        nu_dot = _floats(nu_dot)
    ref = generator.reference(t)
    geometry = model.geometry
    des_pose, des_ux, des_uy, des_omega, des_accel = _desired_motion(geometry, ref)
    if model.controller == IDEAL:
        return _ideal_step(model, ref, des_pose, des_ux, des_uy, des_omega, des_accel, nu, nu_dot)

    alpha, beta_m, alpha_dot, beta_m_dot = _floats(state)
    if not (abs(alpha) <= WORKSPACE_LIMIT and abs(beta_m) <= WORKSPACE_LIMIT):
        raise workspace_error(t, alpha, beta_m)
    gamma = ref.gamma
    pose, u_x, u_y, omega, bias = _platform_motion(
        geometry, alpha, beta_m, gamma, alpha_dot, beta_m_dot, ref.gamma_dot, ref.gamma_ddot
    )
    uxx, uxy, uxz = u_x
    uyx, uyy, uyz = u_y
    wx, wy, wz = omega
    bx, by, bz = bias
    dax, day, daz = des_accel
    dwx, dwy, dwz = des_omega
    jac = pose.jacobian
    kp, kv = model.kp, model.kv
    # -- controller, Eqs. 28-31: f' = d_ddot_D + kp e + kv e_dot, e = d_D - d ------------------
    # per limb: d_dot = J omega, d_ddot = J omega_dot + c with the velocity term
    # c = n . (omega x v) + (|v|^2 - (n . v)^2) / d, v = omega x r (limb_velocity_terms), for the
    # actual pose and for the desired one (subscript D); then the least-squares q_cmd of
    # (J U) q_ddot = f' - J a_v - c, from the normal equations G q_cmd = (J U)^T rest
    d_dot, ju = [], []
    r0 = r1 = 0.0
    for (rx, ry, rz), (nx, ny, nz), (jx, jy, jz), d, (rdx, rdy, rdz), (ndx, ndy, ndz), (
        jdx, jdy, jdz
    ), dd in zip(
        pose.levers, pose.directions, jac, pose.lengths, des_pose.levers, des_pose.directions,
        des_pose.jacobian, des_pose.lengths, strict=True,
    ):  # fmt: skip
        vx, vy, vz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
        ax, ay, az = wy * vz - wz * vy, wz * vx - wx * vz, wx * vy - wy * vx
        nv = nx * vx + ny * vy + nz * vz
        c = nx * ax + ny * ay + nz * az + (vx * vx + vy * vy + vz * vz - nv * nv) / d
        vx, vy, vz = dwy * rdz - dwz * rdy, dwz * rdx - dwx * rdz, dwx * rdy - dwy * rdx
        ax, ay, az = dwy * vz - dwz * vy, dwz * vx - dwx * vz, dwx * vy - dwy * vx
        nv = ndx * vx + ndy * vy + ndz * vz
        cd = ndx * ax + ndy * ay + ndz * az + (vx * vx + vy * vy + vz * vz - nv * nv) / dd
        speed = jx * wx + jy * wy + jz * wz
        command = (
            jdx * dax + jdy * day + jdz * daz + cd + kp * (dd - d)
            + kv * (jdx * dwx + jdy * dwy + jdz * dwz - speed)
        )  # fmt: skip
        p, q = jx * uxx + jy * uxy + jz * uxz, jx * uyx + jy * uyy + jz * uyz  # row of J U
        rest = command - (jx * bx + jy * by + jz * bz) - c
        r0 += p * rest
        r1 += q * rest
        d_dot.append(speed)
        ju.append((p, q))
    g_a, g_b, g_d = _free_axis_gram(ju, (alpha, beta_m, gamma))
    qc0, qc1 = solve2_floats(g_a, g_b, g_b, g_d, r0, r1)
    acx = uxx * qc0 + uyx * qc1 + bx  # commanded omega_dot = U q_cmd + a_v
    acy = uxy * qc0 + uyy * qc1 + by
    acz = uxz * qc0 + uyz * qc1 + bz
    # -- moving assembly's inertia about the pivot in body axes, once -----------------------
    rot = pose.rotation
    inertia = body_inertia_floats(model.body, rot)
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    hx = ixx * wx + ixy * wy + ixz * wz  # I_P omega
    hy = ixy * wx + iyy * wy + iyz * wz
    hz = ixz * wx + iyz * wy + izz * wz
    gx, gy, gz = wy * hz - wz * hy, wz * hx - wx * hz, wx * hy - wy * hx  # omega x I omega
    # -- true fin load, affine in the fin's angular acceleration (added mass), one call -------
    # load(omega_dot) = load(a_v) + K (omega_dot - a_v), K = (K_f, K_m) analytic (fin_load.py)
    fin_axis = (rot[0][2], rot[1][2], rot[2][2])  # e_axis = z_M; n_plate = x_M = u_x
    f_a, m_a, k_f, k_m = model.fin_load.affine(fin_axis, (uxx, uxy, uxz), omega, bias, nu, nu_dot)
    (kf00, kf01, kf02), (kf10, kf11, kf12), (kf20, kf21, kf22) = k_f
    (km00, km01, km02), (km10, km11, km12), (km20, km21, km22) = k_m
    # the maps along the free axes: K_f u_x, K_f u_y, K_m u_x, K_m u_y
    kfx0 = kf00 * uxx + kf01 * uxy + kf02 * uxz
    kfx1 = kf10 * uxx + kf11 * uxy + kf12 * uxz
    kfx2 = kf20 * uxx + kf21 * uxy + kf22 * uxz
    kfy0 = kf00 * uyx + kf01 * uyy + kf02 * uyz
    kfy1 = kf10 * uyx + kf11 * uyy + kf12 * uyz
    kfy2 = kf20 * uyx + kf21 * uyy + kf22 * uyz
    kmx0 = km00 * uxx + km01 * uxy + km02 * uxz
    kmx1 = km10 * uxx + km11 * uxy + km12 * uxz
    kmx2 = km20 * uxx + km21 * uxy + km22 * uxz
    kmy0 = km00 * uyx + km01 * uyy + km02 * uyz
    kmy1 = km10 * uyx + km11 * uyy + km12 * uyz
    kmy2 = km20 * uyx + km21 * uyy + km22 * uyz
    ma0, ma1, ma2 = m_a
    # -- computed torque: M_P f' + H with the controller's model (Eqs. 30-31) ----------------
    mm0 = ixx * acx + ixy * acy + ixz * acz + gx
    mm1 = ixy * acx + iyy * acy + iyz * acz + gy
    mm2 = ixz * acx + iyz * acy + izz * acz + gz
    if model.feedforward_fin_load:
        mm0 -= ma0 + kmx0 * qc0 + kmy0 * qc1
        mm1 -= ma1 + kmx1 * qc0 + kmy1 * qc1
        mm2 -= ma2 + kmx2 * qc0 + kmy2 * qc1
    # minimum-norm limb forces for the free-axis components (limb_forces_cardan):
    # F = (J U) y with G y = U^T moment
    y0, y1 = solve2_floats(
        g_a, g_b, g_b, g_d, uxx * mm0 + uxy * mm1 + uxz * mm2, uyx * mm0 + uyy * mm1 + uyz * mm2
    )
    forces = [p * y0 + q * y1 for p, q in ju]
    # -- plant: U^T [I_P omega_dot + omega x I_P omega - M_fin - J^T F] = 0 ------------------
    # with omega_dot = U q_ddot + a_v, M_fin = m_a + K_m U q_ddot and U^T J^T F = G y:
    # U^T (I_P - K_m) U q_ddot = U^T (m_a - omega x I_P omega - I_P a_v) + G y
    t0 = ma0 - gx - (ixx * bx + ixy * by + ixz * bz)
    t1 = ma1 - gy - (ixy * bx + iyy * by + iyz * bz)
    t2 = ma2 - gz - (ixz * bx + iyz * by + izz * bz)
    iux0 = ixx * uxx + ixy * uxy + ixz * uxz  # I_P u_x, I_P u_y
    iux1 = ixy * uxx + iyy * uxy + iyz * uxz
    iux2 = ixz * uxx + iyz * uxy + izz * uxz
    iuy0 = ixx * uyx + ixy * uyy + ixz * uyz
    iuy1 = ixy * uyx + iyy * uyy + iyz * uyz
    iuy2 = ixz * uyx + iyz * uyy + izz * uyz
    qa, qb = solve2_floats(
        (uxx * iux0 + uxy * iux1 + uxz * iux2) - (uxx * kmx0 + uxy * kmx1 + uxz * kmx2),
        (uxx * iuy0 + uxy * iuy1 + uxz * iuy2) - (uxx * kmy0 + uxy * kmy1 + uxz * kmy2),
        (uyx * iux0 + uyy * iux1 + uyz * iux2) - (uyx * kmx0 + uyy * kmx1 + uyz * kmx2),
        (uyx * iuy0 + uyy * iuy1 + uyz * iuy2) - (uyx * kmy0 + uyy * kmy1 + uyz * kmy2),
        uxx * t0 + uxy * t1 + uxz * t2 + (g_a * y0 + g_b * y1),
        uyx * t0 + uyy * t1 + uyz * t2 + (g_b * y0 + g_d * y1),
    )
    omega_dot = (uxx * qa + uyx * qb + bx, uxy * qa + uyy * qb + by, uxz * qa + uyz * qb + bz)
    fa0, fa1, fa2 = f_a
    fin_force = (
        fa0 + kfx0 * qa + kfy0 * qb,
        fa1 + kfx1 * qa + kfy1 * qb,
        fa2 + kfx2 * qa + kfy2 * qb,
    )
    fin_moment = (
        ma0 + kmx0 * qa + kmy0 * qb,
        ma1 + kmx1 * qa + kmy1 * qb,
        ma2 + kmx2 * qa + kmy2 * qb,
    )
    restrictive, couple, wrench = loads_floats(
        model.body, inertia, rot, pose.directions, jac, pose.joints, geometry.pivot_xyz, omega,
        omega_dot, fin_force, fin_moment, forces,
    )  # fmt: skip
    return (
        (alpha_dot, beta_m_dot, qa, qb), wrench, ref.beta_sign * beta_m, ref.beta, gamma,
        pose.lengths,
        des_pose.lengths, d_dot, forces, fin_force, fin_moment, restrictive, couple, fin_axis,
    )  # fmt: skip


def _ideal_step(
    model: PropulsionModel,
    ref: FlappingReference,
    pose: PoseLists,
    u_x: Vec,
    u_y: Vec,
    omega: Vec,
    omega_dot: Vec,
    nu: Sequence[float],
    nu_dot: Sequence[float] | None,
) -> tuple:
    """Beta exact: the platform follows the reference; limb forces by inverse dynamics.

    Returns the fields of :class:`PropulsionOutput` in their order, as floats and tuples.
    """
    rot, jac = pose.rotation, pose.jacobian
    fin_axis = (rot[0][2], rot[1][2], rot[2][2])  # e_axis = z_M; n_plate = x_M
    fin_force, fin_moment = model.fin_load.load(
        fin_axis, (rot[0][0], rot[1][0], rot[2][0]), omega, omega_dot, nu, nu_dot
    )
    inertia = body_inertia_floats(model.body, rot)
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    wx, wy, wz = omega
    ax, ay, az = omega_dot
    hx = ixx * wx + ixy * wy + ixz * wz  # I_P omega
    hy = ixy * wx + iyy * wy + iyz * wz
    hz = ixz * wx + iyz * wy + izz * wz
    # Euler about the pivot: I_P omega_dot + omega x I_P omega - M_fin (required_joint_moment)
    required = (
        ixx * ax + ixy * ay + ixz * az + (wy * hz - wz * hy) - fin_moment[0],
        ixy * ax + iyy * ay + iyz * az + (wz * hx - wx * hz) - fin_moment[1],
        ixz * ax + iyz * ay + izz * az + (wx * hy - wy * hx) - fin_moment[2],
    )
    angles = (0.0, ref.beta_sign * ref.beta, ref.gamma)
    if model.joint == CARDAN:
        (uxx, uxy, uxz), (uyx, uyy, uyz) = u_x, u_y
        ju = []
        for jx, jy, jz in jac:
            ju.append((jx * uxx + jy * uxy + jz * uxz, jx * uyx + jy * uyy + jz * uyz))
        g_a, g_b, g_d = _free_axis_gram(ju, angles)
        m0, m1, m2 = required
        y0, y1 = solve2_floats(
            g_a, g_b, g_b, g_d, uxx * m0 + uxy * m1 + uxz * m2, uyx * m0 + uyy * m1 + uyz * m2
        )
        forces = [p * y0 + q * y1 for p, q in ju]
    else:
        j_arr = np.array(jac)
        cond = condition_number(j_arr)
        if not cond <= SINGULARITY_CONDITION:
            raise singular_pose_error(angles, "limb Jacobian of the spherical joint", cond)
        forces = np.linalg.solve(j_arr.T, np.array(required)).tolist()
    restrictive, couple, wrench = loads_floats(
        model.body, inertia, rot, pose.directions, jac, pose.joints, model.geometry.pivot_xyz,
        omega, omega_dot, fin_force, fin_moment, forces,
    )  # fmt: skip
    speeds = [jx * wx + jy * wy + jz * wz for jx, jy, jz in jac]
    return (
        (), wrench, ref.beta, ref.beta, ref.gamma, pose.lengths, pose.lengths, speeds, forces,
        fin_force, fin_moment, restrictive, couple, fin_axis,
    )  # fmt: skip


@dataclass(frozen=True)
class TrackingReport:
    """Tracking error of the limb controller over a run.

    beta_peak, beta_rms [rad]: of beta - beta_desired; limb_peak, limb_rms [m]: of
    d - d_desired over the three limbs.
    """

    beta_peak: float
    beta_rms: float
    limb_peak: float
    limb_rms: float

    def as_dict(self) -> dict[str, float]:
        """Plain values for result files (beta also in degrees)."""
        return {
            "beta_peak": self.beta_peak,
            "beta_rms": self.beta_rms,
            "beta_peak_deg": math.degrees(self.beta_peak),
            "beta_rms_deg": math.degrees(self.beta_rms),
            "limb_peak": self.limb_peak,
            "limb_rms": self.limb_rms,
        }


def tracking_report(
    beta: np.ndarray,
    beta_desired: np.ndarray,
    limb_lengths: np.ndarray,
    limb_lengths_desired: np.ndarray,
) -> TrackingReport:
    """Peak and RMS tracking errors from sampled beta [rad] and limb lengths [m] (n x 3)."""
    e_beta = np.asarray(beta, dtype=float) - np.asarray(beta_desired, dtype=float)
    e_limb = np.asarray(limb_lengths, dtype=float) - np.asarray(limb_lengths_desired, dtype=float)
    if e_beta.size == 0:
        return TrackingReport(0.0, 0.0, 0.0, 0.0)
    return TrackingReport(
        beta_peak=float(np.max(np.abs(e_beta))),
        beta_rms=float(np.sqrt(np.mean(e_beta**2))),
        limb_peak=float(np.max(np.abs(e_limb))),
        limb_rms=float(np.sqrt(np.mean(e_limb**2))),
    )
