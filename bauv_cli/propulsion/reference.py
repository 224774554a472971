"""The propulsion step in readable matrix form (the reference of the compiled kernels).

Composes the array functions of :mod:`bauv_cli.propulsion.mechanism` (poses, Euler rates,
limb kinematics) and :mod:`bauv_cli.propulsion.transmission` (inverse dynamics, loads) with
the fin load written as vectors, as the equations read:

* pd limbs (Eqs. 28-31): f' = d_ddot_D + kp (d_D - d) + kv (d_dot_D - d_dot); the commanded
  free-axis acceleration q_cmd solves (J U) q = f' - J a_v - c in least squares; the limb
  forces are the minimum-norm ones for I_P omega_dot_cmd + omega x I_P omega (minus the fin
  load with ``feedforward_fin_load``); the moving part then obeys
  U^T [I_P omega_dot + omega x I_P omega - M_fin - J^T F] = 0, omega_dot = U q_ddot + a_v;
* ideal: the platform follows the reference, the limb forces by inverse dynamics.

It accepts any :class:`~bauv_cli.propulsion.controller.FinLoad` and both joint models,
and it is slow (numpy on 3-vectors). Runs use the kernels
(:mod:`bauv_cli.propulsion.step_kernels`); the tests hold the two to 1e-10.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from bauv_cli.propulsion.fin_load import FinLoadModel
from bauv_cli.propulsion.mechanism import (
    SINGULARITY_CONDITION,
    cross,
    gram_condition,
    limb_accelerations,
    limb_rates,
    limb_velocity_terms,
    mechanism_pose,
    platform_angular_acceleration,
    platform_angular_velocity,
    singular_pose_error,
    solve2,
    twist_locked_axes,
)
from bauv_cli.propulsion.transmission import (
    CARDAN,
    inertia_in_body,
    inverse_dynamics,
    limb_forces_cardan,
    loads_from_limb_forces,
)

#: 2-point Gauss-Legendre nodes at mid -/+ half/sqrt(3).
_INV_SQRT3 = 1.0 / math.sqrt(3.0)


def drag_integrals(w0: float, w1: float, a: float, b: float) -> tuple[float, float]:
    """Exact ∫ |w| w dsigma and ∫ sigma |w| w dsigma over [a, b] for w = w0 + w1 sigma.

    On each piece where w keeps its sign the integrands are polynomials of degree 2 and 3, so
    2-point Gauss-Legendre quadrature is exact; the interval is split at the zero of w.
    """
    cuts = [a, b]
    if w1 != 0.0:
        zero = -w0 / w1
        if a < zero < b:
            cuts = [a, zero, b]
    j0 = j1_ = 0.0
    for lo, hi in itertools.pairwise(cuts):
        half = 0.5 * (hi - lo)
        mid = 0.5 * (hi + lo)
        x1 = mid - _INV_SQRT3 * half
        x2 = mid + _INV_SQRT3 * half
        f1 = w0 + w1 * x1
        f2 = w0 + w1 * x2
        sign = 1.0 if w0 + w1 * mid >= 0.0 else -1.0
        j0 += sign * half * (f1 * f1 + f2 * f2)
        j1_ += sign * half * (x1 * f1 * f1 + x2 * f2 * f2)
    return j0, j1_


def reference_fin_load(
    model: FinLoadModel,
    e_axis: np.ndarray,
    n_plate: np.ndarray,
    omega_fin: np.ndarray,
    omega_fin_dot: np.ndarray,
    nu: np.ndarray,
    nu_dot: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The LAEBT fin load (Eqs. F2-F8) in vector form: force [N], moment about the pivot [N m].

    F = -dP/dt + m_v w u n - (1/2) m_v w^2 e - k int |w| w n,
    M = -dH/dt - V_O x P + L_f e x (m_v w u n) - k int sigma |w| w (e x n),
    P = (m0 w0 + m1 w1) n, H = (m1 w0 + m2 w1) s, s = e x n, w = w0 + w1 sigma.
    """
    e, n = np.asarray(e_axis, float), np.asarray(n_plate, float)
    nu = np.asarray(nu, float)
    nu_dot = np.zeros(6) if nu_dot is None else np.asarray(nu_dot, float)
    v, omega_b = nu[:3], nu[3:]
    r_p = np.asarray(model.pivot)
    s = cross(e, n)
    pivot_velocity = v + cross(omega_b, r_p)  # V_O (F2)
    fin_rate = omega_b + omega_fin  # inertial angular velocity of the fin
    w0, w1, u = pivot_velocity @ n, fin_rate @ s, pivot_velocity @ e
    pivot_acceleration = nu_dot[:3] + cross(nu_dot[3:], r_p) + cross(omega_b, pivot_velocity)
    fin_acceleration = nu_dot[3:] + omega_fin_dot + cross(omega_b, omega_fin)
    n_rate, s_rate = cross(fin_rate, n), cross(fin_rate, s)
    w0_rate = pivot_acceleration @ n + pivot_velocity @ n_rate  # (F6)
    w1_rate = fin_acceleration @ s
    m0, m1, m2, m = model.m0, model.m1, model.m2, model.virtual_mass
    momentum = (m0 * w0 + m1 * w1) * n  # (F3)
    angular = m1 * w0 + m2 * w1
    momentum_rate = (m0 * w0_rate + m1 * w1_rate) * n + (m0 * w0 + m1 * w1) * n_rate
    angular_rate = (m1 * w0_rate + m2 * w1_rate) * s + angular * s_rate
    w_te = w0 + model.length * w1
    trailing = m * w_te * u * n - 0.5 * m * w_te**2 * e  # (F4)
    force = -momentum_rate + trailing
    moment = -angular_rate - cross(pivot_velocity, momentum) + model.length * cross(e, m * w_te * u * n)
    if model.drag_per_length > 0.0:  # (F8)
        j0, j1 = drag_integrals(w0, w1, model.root, model.length)
        force = force - model.drag_per_length * j0 * n
        moment = moment - model.drag_per_length * j1 * s
    return force, moment


def _fin_load(model: Any, pose: Any, omega: np.ndarray, omega_dot: np.ndarray, nu: np.ndarray, nu_dot: Any):
    """The propulsion model's fin load at the pose's axes (e = z_M, n = x_M)."""
    e, n = pose.rotation[:, 2], pose.rotation[:, 0]
    model_fin = getattr(model.fin_load, "model", None)
    if isinstance(model_fin, FinLoadModel):
        return reference_fin_load(model_fin, e, n, omega, omega_dot, nu, nu_dot)
    force, moment = model.fin_load.load(
        tuple(e), tuple(n), tuple(omega), tuple(omega_dot), list(nu), None if nu_dot is None else list(nu_dot)
    )
    return np.array(force), np.array(moment)


def _fin_load_maps(model, pose, omega, omega_dot, nu, nu_dot):
    """The fin load at omega_dot and its linear maps in the fin's angular acceleration."""
    force, moment = _fin_load(model, pose, omega, omega_dot, nu, nu_dot)
    force_map, moment_map = np.zeros((3, 3)), np.zeros((3, 3))
    for k, unit in enumerate(np.eye(3)):
        f_k, m_k = _fin_load(model, pose, omega, omega_dot + unit, nu, nu_dot)
        force_map[:, k], moment_map[:, k] = f_k - force, m_k - moment
    return force, moment, force_map, moment_map


def _desired(model: Any, ref: Any):
    """Pose, angular velocity and acceleration of the reference motion (alpha = 0, Eq. 10)."""
    s = ref.beta_sign
    angles = np.array([0.0, s * ref.beta, ref.gamma])
    rates = np.array([0.0, s * ref.beta_dot, ref.gamma_dot])
    accelerations = np.array([0.0, s * ref.beta_ddot, ref.gamma_ddot])
    geometry = model.geometry
    pose = mechanism_pose(geometry, *angles.tolist())
    omega = platform_angular_velocity(geometry, angles, rates)
    omega_dot = platform_angular_acceleration(geometry, angles, rates, accelerations)
    return pose, omega, omega_dot


def reference_ideal_step(model: Any, ref: Any, nu: np.ndarray, nu_dot: Any = None) -> dict:
    """The ``ideal`` controller: beta exact, limb forces by inverse dynamics (Eqs. 24-27)."""
    pose, omega, omega_dot = _desired(model, ref)
    fin_force, fin_moment = _fin_load(model, pose, omega, omega_dot, nu, nu_dot)
    s = ref.beta_sign
    axes = twist_locked_axes(model.geometry, s * ref.beta, ref.gamma)
    loads = inverse_dynamics(
        model.body, pose, model.geometry.pivot, omega, omega_dot, fin_force, fin_moment,
        joint=model.joint, axes=axes if model.joint == CARDAN else None,
    )  # fmt: skip
    return _output(
        np.zeros(0), loads, ref.beta, ref.beta, ref.gamma, pose, pose, omega, fin_force, fin_moment
    )


def reference_pd_step(
    model: Any, ref: Any, state: Sequence[float], nu: np.ndarray, nu_dot: Any = None
) -> dict:
    """The pd limbs (Eqs. 28-31) and the moving part's rotation about the twist-locked pivot."""
    alpha, beta_m, alpha_dot, beta_m_dot = (float(value) for value in state)
    geometry, gamma = model.geometry, ref.gamma
    angles = np.array([alpha, beta_m, gamma])
    rates = np.array([alpha_dot, beta_m_dot, ref.gamma_dot])
    pose = mechanism_pose(geometry, alpha, beta_m, gamma)
    axes = twist_locked_axes(geometry, beta_m, gamma)
    free = axes[:2].T  # U = [u_x, u_y]
    omega = platform_angular_velocity(geometry, angles, rates)
    bias = platform_angular_acceleration(geometry, angles, rates, np.array([0.0, 0.0, ref.gamma_ddot]))
    desired, omega_d, omega_dot_d = _desired(model, ref)
    enforce = model.actuators == "enforce"
    if enforce:
        free_now = twist_locked_axes(geometry, beta_m, gamma)[:2].T
        gamma_rate = geometry.rotation_fixed[:, 2] * ref.gamma_dot
        command = _enforced_command(model, pose, omega, desired, omega_d, omega_dot_d, free_now, gamma_rate)
    else:
        command = (
            limb_accelerations(desired, omega_d, omega_dot_d)
            + model.kp * (desired.lengths - pose.lengths)
            + model.kv * (limb_rates(desired, omega_d) - limb_rates(pose, omega))
        )  # Eq. 28
    ju = pose.jacobian @ free
    gram = ju.T @ ju
    cond = gram_condition(gram[0, 0], gram[0, 1], gram[1, 1])
    if not cond <= SINGULARITY_CONDITION:
        raise singular_pose_error(tuple(angles), "twist-locked limb Jacobian J U", cond)
    rest = command - pose.jacobian @ bias - limb_velocity_terms(pose, omega)
    q_cmd = solve2(gram, ju.T @ rest)
    inertia = inertia_in_body(model.body.inertia_pivot, pose.rotation)
    f_a, m_a, k_f, k_m = _fin_load_maps(model, pose, omega, bias, nu, nu_dot)
    moment = inertia @ (free @ q_cmd + bias) + cross(omega, inertia @ omega)  # Eqs. 30-31
    if model.feedforward_fin_load:
        moment = moment - (m_a + k_m @ free @ q_cmd)
    forces, _ = limb_forces_cardan(pose, axes, moment)
    if enforce:
        forces = np.clip(forces, -model.max_force, model.max_force)
    plant = free.T @ (inertia - k_m) @ free
    plant_rhs = free.T @ (m_a - cross(omega, inertia @ omega) - inertia @ bias + pose.jacobian.T @ forces)
    q_ddot = solve2(plant, plant_rhs)
    omega_dot = free @ q_ddot + bias
    fin_force, fin_moment = f_a + k_f @ free @ q_ddot, m_a + k_m @ free @ q_ddot
    loads = loads_from_limb_forces(
        model.body, pose, geometry.pivot, omega, omega_dot, fin_force, fin_moment, forces
    )
    rates_out = np.array([alpha_dot, beta_m_dot, *q_ddot.tolist()])
    beta = ref.beta_sign * beta_m
    return _output(rates_out, loads, beta, ref.beta, gamma, pose, desired, omega, fin_force, fin_moment)


def _enforced_command(
    model: Any, pose: Any, omega, desired: Any, omega_d, omega_dot_d, free, gamma_rate
) -> np.ndarray:
    """Eq. 28 as f' = d_ddot_D + kv (w - d_dot), w = d_dot_D + (kp / kv) e, rate-limited.

    w is the limb rates of a platform rate q_dot_c (least squares in J U) plus those of the
    imposed gamma_dot (g); when a limb's |w| would exceed the rated speed, q_dot_c is scaled
    down until none does; the feed-forward d_ddot_D is kept only while w + d_ddot_D / kv
    stays within the rating too (docs/model.md, "Enforced actuators (issue 20, item 4)").
    """
    ju = pose.jacobian @ free
    g = pose.jacobian @ gamma_rate
    rate_command = limb_rates(desired, omega_d) + model.kp / model.kv * (desired.lengths - pose.lengths)
    h = ju @ solve2(ju.T @ ju, ju.T @ (rate_command - g))
    scale = 1.0
    for g_i, h_i in zip(g.tolist(), h.tolist(), strict=True):
        if abs(g_i + h_i) > model.max_speed and h_i == 0.0:
            scale = 0.0
        elif abs(g_i + h_i) > model.max_speed:
            bound = math.copysign(model.max_speed, h_i)
            scale = min(scale, max(0.0, (bound - g_i) / h_i))
    feedforward = limb_accelerations(desired, omega_d, omega_dot_d)
    if not (scale == 1.0 and np.all(np.abs(g + h + feedforward / model.kv) <= model.max_speed)):
        feedforward = np.zeros(3)
    return feedforward + model.kv * (g + scale * h - limb_rates(pose, omega))


def _output(rates, loads, beta, beta_desired, gamma, pose, desired, omega, fin_force, fin_moment) -> dict:
    """The fields of PropulsionOutput by name."""
    return {
        "state_derivative": rates, "wrench": loads.wrench, "beta": beta, "beta_desired": beta_desired,
        "gamma": gamma, "limb_lengths": pose.lengths, "limb_lengths_desired": desired.lengths,
        "limb_speeds": limb_rates(pose, omega), "limb_forces": loads.limb_forces,
        "fin_force": fin_force, "fin_moment": fin_moment, "restrictive_force": loads.restrictive_force,
        "joint_couple": loads.joint_couple, "fin_axis": pose.rotation[:, 2].copy(),
    }  # fmt: skip
