"""Limb controller (Eqs. 28-31) and the assembled propulsion model.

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
load, which is affine in the fin's angular acceleration (its added mass): the compiled step
takes its linear map in closed form (``step_kernels._fin_maps``), the reference by evaluation
(``reference._fin_load_maps``), so the plant is solved for without an algebraic loop. The ``ideal``
controller makes beta exact: the platform follows the reference and the limb forces come from
the inverse dynamics (no extra states).

:func:`propulsion_step` (all outputs, as arrays) and :func:`propulsion_rates` (the state rates
and the wrench) call the compiled kernels (:mod:`bauv_cli.propulsion.step_kernels`) for the
LAEBT fin load and the twist-locked pivot, and the matrix-form reference
(:mod:`bauv_cli.propulsion.reference`, :func:`reference_step`) for any other fin load or joint;
runs take their steps inside the compiled core. :class:`PropulsionModel` holds every per-run
constant, packed once for the kernels.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from bauv_cli.config.schema import Vehicle
from bauv_cli.propulsion.flapping import FlappingGenerator
from bauv_cli.propulsion.kernels import (
    R_BETA,
    R_BETA_D,
    R_COUPLE,
    R_FIN_AXIS,
    R_FIN_FORCE,
    R_FIN_MOMENT,
    R_FORCES,
    R_GAMMA,
    R_LENGTHS,
    R_LENGTHS_D,
    R_RATES,
    R_RESTRICTIVE,
    R_SPEEDS,
    R_WRENCH,
)  # fmt: skip
from bauv_cli.propulsion.mechanism import (
    WORKSPACE_LIMIT,
    MechanismGeometry,
    Vec,
    mechanism_geometry,
    workspace_error,
)
from bauv_cli.propulsion.packing import ENFORCE, compilable, kernel_step, pack_mechanism
from bauv_cli.propulsion.reference import reference_ideal_step, reference_pd_step
from bauv_cli.propulsion.transmission import CARDAN, JOINT_MODELS, MovingBody, moving_body

#: fin_load(e_axis, n_plate, omega_fin, omega_fin_dot, nu, nu_dot) -> (force [N],
#: moment about the pivot [N m]), body frame, numpy arrays (e.g. ``no_fin_load``; the
#: hand-made loads of the tests). :class:`EvaluatedFinLoad` adapts one to the propulsion step.
FinLoadFunction = Callable[
    [np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray | None],
    tuple[np.ndarray, np.ndarray],
]


@runtime_checkable
class FinLoad(Protocol):
    """The water load on the fin as the propulsion step uses it (plain floats, body frame).

    ``load`` takes (e_axis, n_plate, omega_fin, omega_fin_dot) as 3-tuples and (nu, nu_dot)
    as 6-sequences, as :func:`~bauv_cli.propulsion.fin_load.caudal_fin_load` does; e.g.
    :class:`~bauv_cli.propulsion.fin_load.CaudalFinLoad` (the LAEBT load, which runs take in
    the compiled kernels) or :class:`EvaluatedFinLoad` (any :data:`FinLoadFunction`, which
    the matrix-form reference takes). The load must be affine in omega_fin_dot (an added
    mass, as every fin load is): the reference finds its linear part by evaluation.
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


@dataclass(frozen=True)
class EvaluatedFinLoad:
    """A :data:`FinLoadFunction` as a :class:`FinLoad` (hand-made loads of the tests).

    The load must be affine in omega_fin_dot (an added mass, as every fin load is): the
    reference step (:mod:`bauv_cli.propulsion.reference`) takes its linear map's columns as
    the load at omega_fin_dot + e_k minus the load at omega_fin_dot.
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


def _vec(values: object) -> Vec:
    x, y, z = np.asarray(values, dtype=float).tolist()
    return (x, y, z)


PD = "pd"
IDEAL = "ideal"
#: Limb controller options.
CONTROLLERS = (PD, IDEAL)
REPORT = "report"
#: ``simulation.actuators``: report the limbs' demand (default) or saturate them at Table A1.
ACTUATOR_MODES = (REPORT, ENFORCE)
#: Number of propulsion states of the ``pd`` controller: (alpha, beta_M, alpha_dot, beta_M_dot).
PD_STATES = 4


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
        The water load on the fin, a :class:`FinLoad` (:func:`build_propulsion_model`
        wraps a :data:`FinLoadFunction` in :class:`EvaluatedFinLoad`).
    controller
        ``"pd"`` (computed torque, Eqs. 28-31) or ``"ideal"`` (beta exact).
    feedforward_fin_load
        ``pd`` only: the controller's model includes the true fin load.
    joint
        Restrictive joint model, ``"cardan"`` (twist locked) or ``"spherical"`` (``ideal``
        only; singular in sideways mode).
    actuators
        ``"report"`` (limbs unlimited; the run reports their demand) or ``"enforce"`` (``pd``
        only: each limb's commanded rate is held within ``max_speed`` and its force within
        ``max_force``; docs/model.md, "Enforced actuators (issue 20, item 4)").
    max_speed, max_force
        The actuator's ratings (Table A1) [m/s, N]; used with ``enforce``.
    """

    geometry: MechanismGeometry
    body: MovingBody
    kp: float
    kv: float
    fin_load: FinLoad
    controller: str = PD
    feedforward_fin_load: bool = False
    joint: str = CARDAN
    actuators: str = REPORT
    max_speed: float = math.inf
    max_force: float = math.inf
    packed: np.ndarray | None = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            known = ", ".join(CONTROLLERS)
            raise ValueError(f"limb controller {self.controller!r} is unknown; use one of {known}")
        if self.joint not in JOINT_MODELS:
            known = ", ".join(JOINT_MODELS)
            raise ValueError(f"joint model {self.joint!r} is unknown; use one of {known}")
        if self.controller == PD and self.joint != CARDAN:
            raise ValueError("the pd limb controller needs the twist-locked (cardan) joint")
        self._check_actuators()
        if not isinstance(self.fin_load, FinLoad):
            raise TypeError(
                "PropulsionModel.fin_load must have load() (FinLoad); wrap a "
                "plain fin-load function in EvaluatedFinLoad"
            )
        for name in ("kp", "kv"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"limb gain {name} = {value!r} must be > 0")

        packed = pack_mechanism(self) if compilable(self) else None
        object.__setattr__(self, "packed", packed)

    def _check_actuators(self) -> None:
        if self.actuators not in ACTUATOR_MODES:
            known = ", ".join(ACTUATOR_MODES)
            raise ValueError(f"actuators {self.actuators!r} is unknown; use one of {known}")
        if self.actuators != ENFORCE:
            return
        if self.controller != PD:
            raise ValueError(
                "actuators: enforce needs the pd limb controller (the ideal controller has "
                "no limb dynamics to saturate)"
            )
        for name in ("max_speed", "max_force"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"actuator rating {name} = {value!r} must be finite and > 0")

    @property
    def n_states(self) -> int:
        """Number of propulsion states appended to the vehicle's 12 (4 for pd, 0 ideal)."""
        return PD_STATES if self.controller == PD else 0


def build_propulsion_model(
    vehicle: Vehicle,
    fin_load: FinLoad | FinLoadFunction,
    *,
    controller: str = PD,
    feedforward_fin_load: bool | None = None,
    joint: str = CARDAN,
    actuators: str = REPORT,
) -> PropulsionModel:
    """Build the propulsion model of a vehicle once per run.

    ``actuators``: ``"report"`` or ``"enforce"`` (the vehicle's ``actuator`` ratings, Table
    A1, saturate the limbs). ``fin_load`` is e.g. ``CaudalFinLoad(fin_load_model(vehicle))``
    (the LAEBT load with its analytic linear part) or a :data:`FinLoadFunction`, which is wrapped in
    :class:`EvaluatedFinLoad`.
    """
    if not isinstance(fin_load, FinLoad):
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
        actuators=actuators,
        max_speed=vehicle.actuator.max_speed,
        max_force=vehicle.actuator.max_force,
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
    if compilable(model):
        res = kernel_step(model, t, state, nu, generator, nu_dot)
        return PropulsionOutput(
            state_derivative=res[R_RATES : R_RATES + model.n_states].copy(),
            wrench=res[R_WRENCH : R_WRENCH + 6].copy(),
            beta=float(res[R_BETA]),
            beta_desired=float(res[R_BETA_D]),
            gamma=float(res[R_GAMMA]),
            limb_lengths=res[R_LENGTHS : R_LENGTHS + 3].copy(),
            limb_lengths_desired=res[R_LENGTHS_D : R_LENGTHS_D + 3].copy(),
            limb_speeds=res[R_SPEEDS : R_SPEEDS + 3].copy(),
            limb_forces=res[R_FORCES : R_FORCES + 3].copy(),
            fin_force=res[R_FIN_FORCE : R_FIN_FORCE + 3].copy(),
            fin_moment=res[R_FIN_MOMENT : R_FIN_MOMENT + 3].copy(),
            restrictive_force=res[R_RESTRICTIVE : R_RESTRICTIVE + 3].copy(),
            joint_couple=res[R_COUPLE : R_COUPLE + 3].copy(),
            fin_axis=res[R_FIN_AXIS : R_FIN_AXIS + 3].copy(),
        )
    return PropulsionOutput(**reference_step(model, t, state, nu, generator, nu_dot))


def reference_step(
    model: PropulsionModel,
    t: float,
    state: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    generator: FlappingGenerator,
    nu_dot: Sequence[float] | np.ndarray | None = None,
) -> dict:
    """:func:`propulsion_step` by the matrix-form reference (any fin load, both joints).

    Returns the fields of :class:`PropulsionOutput` by name (:mod:`bauv_cli.propulsion.reference`).
    """
    nu = np.asarray(nu, dtype=float)
    nu_dot = None if nu_dot is None else np.asarray(nu_dot, dtype=float)
    ref = generator.reference(t)
    if model.controller == IDEAL:
        return reference_ideal_step(model, ref, nu, nu_dot)
    alpha, beta_m = float(state[0]), float(state[1])
    if not (abs(alpha) <= WORKSPACE_LIMIT and abs(beta_m) <= WORKSPACE_LIMIT):
        raise workspace_error(t, alpha, beta_m)
    return reference_pd_step(model, ref, state, nu, nu_dot)


def fin_axial_flow(model: PropulsionModel, output: PropulsionOutput, nu: Sequence[float]) -> float:
    """Speed of the water along the fin, from the pivot toward the trailing edge [m/s] (F2).

    -u = -V_O . e with V_O = v + omega_b x r_P the pivot's velocity and e the fin axis of the
    step's achieved pose (``output.fin_axis``), the u of the fin load. Positive in forward
    swimming; negative means the flow at the fin is reversed (the trailing edge leads), where
    Lighthill's wake term, which sheds vorticity at the trailing edge, is outside its range
    (docs/model.md, "Known limits").
    """
    nu = np.asarray(nu, dtype=float)
    pivot_velocity = nu[:3] + np.cross(nu[3:], model.geometry.pivot)
    return -float(pivot_velocity @ output.fin_axis)


def propulsion_rates(
    model: PropulsionModel,
    t: float,
    state: Sequence[float] | np.ndarray,
    nu: Sequence[float] | np.ndarray,
    generator: FlappingGenerator,
    nu_dot: Sequence[float] | np.ndarray | None = None,
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Return d x_p / dt and the propulsion wrench (X, Y, Z, K, M, N) [N, N m], plain floats.

    What an integrator needs of :func:`propulsion_step` (arguments and errors as there).
    """
    if compilable(model):
        res = kernel_step(model, t, state, nu, generator, nu_dot).tolist()
        return tuple(res[R_RATES : R_RATES + model.n_states]), tuple(res[R_WRENCH : R_WRENCH + 6])
    out = reference_step(model, t, state, nu, generator, nu_dot)
    return tuple(out["state_derivative"].tolist()), tuple(out["wrench"].tolist())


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
