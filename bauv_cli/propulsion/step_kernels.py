"""Compiled propulsion step: limb controllers (Eqs. 28-31) and transmission (Eqs. 24-27).

The pd step is computed-torque control in limb space with the moving part's rotation about
the twist-locked pivot as its plant (docs/model.md, "Propulsion: transmission and limb
controller"); the ideal step makes beta exact and finds the limb forces by inverse dynamics.
Both write a :class:`~bauv_cli.propulsion.controller.PropulsionOutput` into ``res`` at the
``R_*`` offsets of :mod:`bauv_cli.propulsion.kernels`. The readable reference is
:mod:`bauv_cli.propulsion.reference`.

The parts a step calls once or twice per evaluation (``inline="always"``, here and for the pose
and the fin terms) are inlined by numba into their caller: each call of a kernel passes every
array as seven machine words and LLVM does not inline kernels of this size itself. Measured on
the Table 4 mission (numba's JIT, the run loop's borrowed views): kernels 55.4 -> 47.2 ms per
run, the runs bit for bit the same, a cold compile of all kernels 22 -> 28 s (docs/model.md,
"The run loop: no reference counting, inlined steps, the core's CPU level").
"""

from __future__ import annotations

import math

from bauv_cli.dynamics.jit import njit  # numba's, deferred (or the ahead-of-time core)
from bauv_cli.dynamics.kernels import KERNEL_OPTIONS
from bauv_cli.propulsion.kernels import (
    FIN_LOAD_NOT_FINITE,
    M_COM,
    M_ENFORCE,
    M_FEEDFORWARD,
    M_IDEAL,
    M_INERTIA,
    M_KP,
    M_KV,
    M_MASS,
    M_MAX_FORCE,
    M_MAX_SPEED,
    M_PIVOT,
    M_ROT,
    POSE_SIZE,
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
    SINGULAR_POSE,
    SINGULAR_SYSTEM,
    SINGULARITY_CONDITION,
    WORKSPACE,
    WORKSPACE_LIMIT,
    fin_terms_kernel,
    flapping_reference_kernel,
    pose_kernel,
)  # fmt: skip

#: Work buffer of a step: actual pose, desired pose, fin-load terms, 3-vector scratch.
WORK_SIZE = 2 * POSE_SIZE + 24 + 18 + 9
_DESIRED = POSE_SIZE
_TERMS = 2 * POSE_SIZE
_SCRATCH = 2 * POSE_SIZE + 24  # 12 for the fin load's vectors
_JU = _SCRATCH + 12  # rows (p_i, q_i) of J U
_LIMIT = _JU + 6  # enforced actuators: limb rates of gamma_dot and of q_dot_c, d_ddot_D


@njit(**KERNEL_OPTIONS)
def solve2_kernel(a, b, c, d, r0, r1, status, info):
    """[[a, b], [c, d]] x = (r0, r1) by Cramer's rule; SINGULAR_SYSTEM when singular."""
    det = a * d - b * c
    scale = abs(a * d) + abs(b * c)
    if not (math.isfinite(det) and abs(det) > 1e-14 * scale):
        status[0] = SINGULAR_SYSTEM
        info[0] = det
        return 0.0, 0.0
    return (d * r0 - b * r1) / det, (a * r1 - c * r0) / det


@njit(**KERNEL_OPTIONS, inline="always")
def free_axis_gram_kernel(ju, alpha, beta, gamma, status, info):
    """(J U)^T (J U) = [[a, b], [b, d]], SINGULAR_POSE when cond(J U) > 100."""
    a = ju[0] * ju[0] + ju[2] * ju[2] + ju[4] * ju[4]
    b = ju[0] * ju[1] + ju[2] * ju[3] + ju[4] * ju[5]
    d = ju[1] * ju[1] + ju[3] * ju[3] + ju[5] * ju[5]
    mean, half = 0.5 * (a + d), math.hypot(0.5 * (a - d), b)
    lo, hi = mean - half, mean + half
    cond = math.sqrt(hi / lo) if lo > 0.0 else math.inf
    if not cond <= SINGULARITY_CONDITION:
        status[0] = SINGULAR_POSE
        info[0], info[1], info[2], info[3] = alpha, beta, gamma, cond
    return a, b, d


@njit(**KERNEL_OPTIONS, inline="always")
def body_inertia_kernel(mech, pose):
    """(Ixx, Iyy, Izz, Ixy, Ixz, Iyz) of R I_P R^T in body axes (Eqs. 30-31)."""
    xx, yy, zz = mech[M_INERTIA], mech[M_INERTIA + 1], mech[M_INERTIA + 2]
    xy, xz, yz = mech[M_INERTIA + 3], mech[M_INERTIA + 4], mech[M_INERTIA + 5]
    a0, a1, a2, b0, b1, b2 = pose[0], pose[1], pose[2], pose[3], pose[4], pose[5]
    c0, c1, c2 = pose[6], pose[7], pose[8]
    ta0, ta1, ta2 = a0 * xx + a1 * xy + a2 * xz, a0 * xy + a1 * yy + a2 * yz, a0 * xz + a1 * yz + a2 * zz
    tb0, tb1, tb2 = b0 * xx + b1 * xy + b2 * xz, b0 * xy + b1 * yy + b2 * yz, b0 * xz + b1 * yz + b2 * zz
    tc0, tc1, tc2 = c0 * xx + c1 * xy + c2 * xz, c0 * xy + c1 * yy + c2 * yz, c0 * xz + c1 * yz + c2 * zz
    return (
        ta0 * a0 + ta1 * a1 + ta2 * a2, tb0 * b0 + tb1 * b1 + tb2 * b2, tc0 * c0 + tc1 * c1 + tc2 * c2,
        ta0 * b0 + ta1 * b1 + ta2 * b2, ta0 * c0 + ta1 * c1 + ta2 * c2, tb0 * c0 + tb1 * c1 + tb2 * c2,
    )  # fmt: skip


@njit(**KERNEL_OPTIONS, inline="always")
def loads_kernel(mech, inertia, pose, omega, omega_dot, res):
    """Restrictive force, joint couple and vehicle wrench from the limb forces in ``res``.

    Newton-Euler of the moving assembly (restrictive_force, joint_couple) and Eqs. 24-27
    (vehicle_wrench); the fin load and the limb forces are read from ``res``.
    """
    wx, wy, wz = omega
    ax, ay, az = omega_dot
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    hx = ixx * wx + ixy * wy + ixz * wz
    hy = ixy * wx + iyy * wy + iyz * wz
    hz = ixz * wx + iyz * wy + izz * wz
    cx = ixx * ax + ixy * ay + ixz * az + wy * hz - wz * hy - res[R_FIN_MOMENT]
    cy = ixy * ax + iyy * ay + iyz * az + wz * hx - wx * hz - res[R_FIN_MOMENT + 1]
    cz = ixz * ax + iyz * ay + izz * az + wx * hy - wy * hx - res[R_FIN_MOMENT + 2]
    q0, q1, q2 = mech[M_COM], mech[M_COM + 1], mech[M_COM + 2]
    qx = pose[0] * q0 + pose[1] * q1 + pose[2] * q2
    qy = pose[3] * q0 + pose[4] * q1 + pose[5] * q2
    qz = pose[6] * q0 + pose[7] * q1 + pose[8] * q2
    vx, vy, vz = wy * qz - wz * qy, wz * qx - wx * qz, wx * qy - wy * qx
    acx = ay * qz - az * qy + wy * vz - wz * vy
    acy = az * qx - ax * qz + wz * vx - wx * vz
    acz = ax * qy - ay * qx + wx * vy - wy * vx
    m = mech[M_MASS]
    frx = m * acx - res[R_FIN_FORCE]
    fry = m * acy - res[R_FIN_FORCE + 1]
    frz = m * acz - res[R_FIN_FORCE + 2]
    fx = fy = fz = mx = my = mz = 0.0
    for i in range(3):
        o = 9 + 16 * i
        f = res[R_FORCES + i]
        lx, ly, lz = f * pose[o + 9], f * pose[o + 10], f * pose[o + 11]
        frx, fry, frz = frx - lx, fry - ly, frz - lz
        cx, cy, cz = cx - f * pose[o + 12], cy - f * pose[o + 13], cz - f * pose[o + 14]
        fx, fy, fz = fx - lx, fy - ly, fz - lz
        bx, by, bz = pose[o + 3], pose[o + 4], pose[o + 5]
        mx -= by * lz - bz * ly
        my -= bz * lx - bx * lz
        mz -= bx * ly - by * lx
    px, py, pz = mech[M_PIVOT], mech[M_PIVOT + 1], mech[M_PIVOT + 2]
    res[R_RESTRICTIVE], res[R_RESTRICTIVE + 1], res[R_RESTRICTIVE + 2] = frx, fry, frz
    res[R_COUPLE], res[R_COUPLE + 1], res[R_COUPLE + 2] = cx, cy, cz
    res[R_WRENCH], res[R_WRENCH + 1], res[R_WRENCH + 2] = fx - frx, fy - fry, fz - frz
    res[R_WRENCH + 3] = mx - (py * frz - pz * fry) - cx
    res[R_WRENCH + 4] = my - (pz * frx - px * frz) - cy
    res[R_WRENCH + 5] = mz - (px * fry - py * frx) - cz


@njit(**KERNEL_OPTIONS)
def _frame_axes(mech, gamma):
    """u_y = R_B^F Rz(gamma) e_y, the free axis of beta_M, in body axes."""
    cg, sg = math.cos(gamma), math.sin(gamma)
    f = mech[M_ROT : M_ROT + 9]
    return f[0] * -sg + f[1] * cg, f[3] * -sg + f[4] * cg, f[6] * -sg + f[7] * cg


@njit(**KERNEL_OPTIONS, inline="always")
def desired_motion_kernel(mech, ref):
    """(u_y, omega, omega_dot) of the reference motion alpha = 0, beta_M = s beta (Eq. 10)."""
    _, beta_dot, beta_ddot, gamma, gamma_dot, gamma_ddot, s = ref
    b_dot, b_ddot = s * beta_dot, s * beta_ddot
    cg, sg = math.cos(gamma), math.sin(gamma)
    bg = b_dot * gamma_dot
    edq0, edq1 = -bg * cg, bg * -sg  # E_dot q_dot in {O_F} (z component 0)
    f = mech[M_ROT : M_ROT + 9]
    uyx, uyy, uyz = _frame_axes(mech, gamma)
    omega = (uyx * b_dot + f[2] * gamma_dot, uyy * b_dot + f[5] * gamma_dot, uyz * b_dot + f[8] * gamma_dot)
    omega_dot = (
        uyx * b_ddot + (f[0] * edq0 + f[1] * edq1 + f[2] * gamma_ddot),
        uyy * b_ddot + (f[3] * edq0 + f[4] * edq1 + f[5] * gamma_ddot),
        uyz * b_ddot + (f[6] * edq0 + f[7] * edq1 + f[8] * gamma_ddot),
    )
    return (uyx, uyy, uyz), omega, omega_dot


@njit(**KERNEL_OPTIONS, inline="always")
def platform_motion_kernel(mech, pose, beta_m, gamma, alpha_dot, beta_m_dot, gamma_dot, gamma_ddot):
    """(u_y, omega, a_v) of a platform motion: omega_dot = u_x alpha_ddot + u_y beta_M_ddot + a_v.

    The relations of euler_rate_matrix and euler_rate_product (Eqs. 8, 19, 22-23).
    """
    cb, sb = math.cos(beta_m), math.sin(beta_m)
    cg, sg = math.cos(gamma), math.sin(gamma)
    uxf0, uxf1, uxf2 = cg * cb, sg * cb, -sb
    uyf0, uyf1 = -sg, cg
    wp0, wp1 = beta_m_dot * uyf0, beta_m_dot * uyf1
    bg = beta_m_dot * gamma_dot
    edq0 = -bg * uyf1 + alpha_dot * (wp1 * uxf2 - gamma_dot * uxf1)
    edq1 = bg * uyf0 + alpha_dot * (gamma_dot * uxf0 - wp0 * uxf2)
    edq2 = alpha_dot * (wp0 * uxf1 - wp1 * uxf0)
    f = mech[M_ROT : M_ROT + 9]
    uxx, uxy, uxz = pose[0], pose[3], pose[6]
    uyx, uyy, uyz = f[0] * uyf0 + f[1] * uyf1, f[3] * uyf0 + f[4] * uyf1, f[6] * uyf0 + f[7] * uyf1
    omega = (
        uxx * alpha_dot + uyx * beta_m_dot + f[2] * gamma_dot,
        uxy * alpha_dot + uyy * beta_m_dot + f[5] * gamma_dot,
        uxz * alpha_dot + uyz * beta_m_dot + f[8] * gamma_dot,
    )
    bias = (
        f[0] * edq0 + f[1] * edq1 + f[2] * edq2 + f[2] * gamma_ddot,
        f[3] * edq0 + f[4] * edq1 + f[5] * edq2 + f[5] * gamma_ddot,
        f[6] * edq0 + f[7] * edq1 + f[8] * edq2 + f[8] * gamma_ddot,
    )
    return (uyx, uyy, uyz), omega, bias


@njit(**KERNEL_OPTIONS)
def _velocity_term(pose, o, wx, wy, wz):
    """C = n . (omega x v) + (|v|^2 - (n . v)^2) / d with v = omega x r (limb_velocity_terms)."""
    rx, ry, rz = pose[o], pose[o + 1], pose[o + 2]
    nx, ny, nz = pose[o + 9], pose[o + 10], pose[o + 11]
    vx, vy, vz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
    ax, ay, az = wy * vz - wz * vy, wz * vx - wx * vz, wx * vy - wy * vx
    nv = nx * vx + ny * vy + nz * vz
    return nx * ax + ny * ay + nz * az + (vx * vx + vy * vy + vz * vz - nv * nv) / pose[o + 15]


@njit(**KERNEL_OPTIONS, inline="always")
def _store_pose(pose, desired, res, omega):
    """Limb lengths (actual, desired) and speeds d_dot = J omega into ``res``."""
    for i in range(3):
        o = 9 + 16 * i
        res[R_LENGTHS + i] = pose[o + 15]
        res[R_LENGTHS_D + i] = desired[o + 15]
        res[R_SPEEDS + i] = pose[o + 12] * omega[0] + pose[o + 13] * omega[1] + pose[o + 14] * omega[2]
    res[R_FIN_AXIS], res[R_FIN_AXIS + 1], res[R_FIN_AXIS + 2] = pose[2], pose[5], pose[8]


@njit(**KERNEL_OPTIONS, inline="always")
def fin_load_kernel(fin, pose, omega, omega_dot, nu, nu_dot, work, status):
    """The fin load at the pose's axes (e = z_M, n = x_M): force and moment about the pivot."""
    s = work[_SCRATCH : _SCRATCH + 12]
    s[0], s[1], s[2] = pose[2], pose[5], pose[8]
    s[3], s[4], s[5] = pose[0], pose[3], pose[6]
    s[6], s[7], s[8] = omega
    s[9], s[10], s[11] = omega_dot
    t = work[_TERMS : _TERMS + 24]
    fin_terms_kernel(fin, s[0:3], s[3:6], s[6:9], s[9:12], nu, nu_dot, t)
    force = (t[0] + t[3] + t[6], t[1] + t[4] + t[7], t[2] + t[5] + t[8])
    moment = (t[9] + t[12] + t[15], t[10] + t[13] + t[16], t[11] + t[14] + t[17])
    if not math.isfinite(force[0] + force[1] + force[2] + moment[0] + moment[1] + moment[2]):
        status[0] = FIN_LOAD_NOT_FINITE
    return force, moment


@njit(**KERNEL_OPTIONS)
def propulsion_kernel(mech, fin, gen, t, xp, nu, nu_dot, res, work, status, info):
    """One propulsion evaluation at ``t`` into ``res`` (pd or ideal per ``mech``).

    ``xp``: the pd state (alpha, beta_M, alpha_dot, beta_M_dot), ignored for ideal.
    """
    ref = flapping_reference_kernel(gen, t)
    desired = work[_DESIRED : _DESIRED + POSE_SIZE]
    pose_kernel(mech, 0.0, ref[6] * ref[0], ref[3], desired, status, info)
    if status[0] != 0:
        return
    if mech[M_IDEAL] != 0.0:
        _ideal_step(mech, fin, ref, desired, nu, nu_dot, res, work, status, info)
    else:
        _pd_step(mech, fin, t, ref, xp, desired, nu, nu_dot, res, work, status, info)


@njit(**KERNEL_OPTIONS, inline="always")
def _limb_commands(mech, pose, desired, omega, bias, u_y, des_omega, des_accel, ju):
    """Per limb f' = d_ddot_D + kp e + kv e_dot (Eqs. 28-29) and the rows of J U into ``ju``.

    Returns (J U)^T (f' - J a_v - c), the right-hand side of the least-squares q_cmd.
    """
    kp, kv = mech[M_KP], mech[M_KV]
    wx, wy, wz = omega
    dwx, dwy, dwz = des_omega
    dax, day, daz = des_accel
    r0 = r1 = 0.0
    for i in range(3):
        o = 9 + 16 * i
        jx, jy, jz = pose[o + 12], pose[o + 13], pose[o + 14]
        jdx, jdy, jdz = desired[o + 12], desired[o + 13], desired[o + 14]
        c = _velocity_term(pose, o, wx, wy, wz)
        cd = _velocity_term(desired, o, dwx, dwy, dwz)
        speed = jx * wx + jy * wy + jz * wz
        command = (
            jdx * dax + jdy * day + jdz * daz + cd + kp * (desired[o + 15] - pose[o + 15])
            + kv * (jdx * dwx + jdy * dwy + jdz * dwz - speed)
        )  # fmt: skip
        p = jx * pose[0] + jy * pose[3] + jz * pose[6]  # row of J U
        q = jx * u_y[0] + jy * u_y[1] + jz * u_y[2]
        rest = command - (jx * bias[0] + jy * bias[1] + jz * bias[2]) - c
        r0 += p * rest
        r1 += q * rest
        ju[2 * i], ju[2 * i + 1] = p, q
    return r0, r1


@njit(**KERNEL_OPTIONS)
def _rate_scale(g, h, v_max):
    """Largest s in [0, 1] with |g_i + s h_i| <= v_max for every limb (0 if g alone exceeds it)."""
    scale = 1.0
    for i in range(3):
        if abs(g[i] + h[i]) <= v_max:
            continue
        if h[i] == 0.0:
            return 0.0
        bound = v_max if h[i] > 0.0 else -v_max
        scale = min(scale, max(0.0, (bound - g[i]) / h[i]))
    return scale


@njit(**KERNEL_OPTIONS)
def _enforced_limb_commands(
    mech, pose, desired, omega, bias, u_y, des_omega, des_accel, gamma_rate, work, status, info
):
    """:func:`_limb_commands` with the commanded limb rates held within the rated speed.

    Eq. 28 as a cascade, f' = d_ddot_D + kv (w - d_dot), w = d_dot_D + (kp / kv) e: the
    commanded rates w are those of a platform rate q_dot_c (least squares in J U, plus the
    imposed gamma_dot's share g); when a limb's |w| would exceed max_speed, q_dot_c is scaled
    down (its direction kept) until none does; the feed-forward d_ddot_D is kept only while
    w + d_ddot_D / kv stays within the rating too (docs/model.md, "Enforced actuators (issue
    20, item 4)"). Unsaturated with a feasible feed-forward, this is Eq. 28.
    """
    kp, kv, v_max = mech[M_KP], mech[M_KV], mech[M_MAX_SPEED]
    wx, wy, wz = omega
    dwx, dwy, dwz = des_omega
    dax, day, daz = des_accel
    ju, g, h = work[_JU : _JU + 6], work[_LIMIT : _LIMIT + 3], work[_LIMIT + 3 : _LIMIT + 6]
    feedforward = work[_LIMIT + 6 : _LIMIT + 9]
    s0 = s1 = 0.0
    for i in range(3):
        o = 9 + 16 * i
        jx, jy, jz = pose[o + 12], pose[o + 13], pose[o + 14]
        jdx, jdy, jdz = desired[o + 12], desired[o + 13], desired[o + 14]
        ju[2 * i] = jx * pose[0] + jy * pose[3] + jz * pose[6]  # row of J U
        ju[2 * i + 1] = jx * u_y[0] + jy * u_y[1] + jz * u_y[2]
        g[i] = jx * gamma_rate[0] + jy * gamma_rate[1] + jz * gamma_rate[2]
        feedforward[i] = jdx * dax + jdy * day + jdz * daz + _velocity_term(desired, o, dwx, dwy, dwz)
        v_c = jdx * dwx + jdy * dwy + jdz * dwz + kp / kv * (desired[o + 15] - pose[o + 15])
        s0 += ju[2 * i] * (v_c - g[i])
        s1 += ju[2 * i + 1] * (v_c - g[i])
    a = ju[0] * ju[0] + ju[2] * ju[2] + ju[4] * ju[4]
    b = ju[0] * ju[1] + ju[2] * ju[3] + ju[4] * ju[5]
    d = ju[1] * ju[1] + ju[3] * ju[3] + ju[5] * ju[5]
    qd0, qd1 = solve2_kernel(a, b, b, d, s0, s1, status, info)
    for i in range(3):
        h[i] = ju[2 * i] * qd0 + ju[2 * i + 1] * qd1
    scale = _rate_scale(g, h, v_max)
    keep = scale == 1.0  # the feed-forward, if it keeps the rates within the rating for 1 / kv
    for i in range(3):
        keep = keep and abs(g[i] + h[i] + feedforward[i] / kv) <= v_max
    r0 = r1 = 0.0
    for i in range(3):
        o = 9 + 16 * i
        jx, jy, jz = pose[o + 12], pose[o + 13], pose[o + 14]
        command = (feedforward[i] if keep else 0.0) + kv * (
            g[i] + scale * h[i] - (jx * wx + jy * wy + jz * wz)
        )
        rest = command - (jx * bias[0] + jy * bias[1] + jz * bias[2]) - _velocity_term(pose, o, wx, wy, wz)
        r0 += ju[2 * i] * rest
        r1 += ju[2 * i + 1] * rest
    return r0, r1


@njit(**KERNEL_OPTIONS)
def _dot3(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(**KERNEL_OPTIONS)
def _inertia_times(inertia, v):
    """I_P v for the symmetric inertia (Ixx, Iyy, Izz, Ixy, Ixz, Iyz)."""
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    return (
        ixx * v[0] + ixy * v[1] + ixz * v[2],
        ixy * v[0] + iyy * v[1] + iyz * v[2],
        ixz * v[0] + iyz * v[1] + izz * v[2],
    )


@njit(**KERNEL_OPTIONS)
def _cross3(a, b):
    return a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]


@njit(**KERNEL_OPTIONS)
def _fin_maps(fin, u_x, u_y, e):
    """K_f u_x, K_f u_y, K_m u_x, K_m u_y: the fin load's maps along the free axes.

    d force / d omega_dot = -m_v int sigma n s^T, d moment / d omega_dot = -m_v int sigma^2 s s^T
    (n = u_x, s = e x n; Eqs. F3-F6: omega_dot enters only the added-mass reaction).
    """
    s = _cross3(e, u_x)
    s_ux, s_uy = _dot3(s, u_x), _dot3(s, u_y)
    f1, m2 = -fin[5], -fin[6]
    kfx = (f1 * u_x[0] * s_ux, f1 * u_x[1] * s_ux, f1 * u_x[2] * s_ux)
    kfy = (f1 * u_x[0] * s_uy, f1 * u_x[1] * s_uy, f1 * u_x[2] * s_uy)
    kmx = (m2 * s[0] * s_ux, m2 * s[1] * s_ux, m2 * s[2] * s_ux)
    kmy = (m2 * s[0] * s_uy, m2 * s[1] * s_uy, m2 * s[2] * s_uy)
    return kfx, kfy, kmx, kmy


@njit(**KERNEL_OPTIONS, inline="always")
def _plant_accelerations(inertia, u_x, u_y, bias, gyro, m_a, kmx, kmy, limb_load, status, info):
    """q_ddot of U^T (I_P - K_m) U q_ddot = U^T (m_a - omega x I_P omega - I_P a_v) + (J U)^T F.

    ``limb_load``: (J U)^T F, the limb forces' generalised forces on the free axes.
    """
    i_bias = _inertia_times(inertia, bias)
    t = (m_a[0] - gyro[0] - i_bias[0], m_a[1] - gyro[1] - i_bias[1], m_a[2] - gyro[2] - i_bias[2])
    iux, iuy = _inertia_times(inertia, u_x), _inertia_times(inertia, u_y)
    return solve2_kernel(
        _dot3(u_x, iux) - _dot3(u_x, kmx), _dot3(u_x, iuy) - _dot3(u_x, kmy),
        _dot3(u_y, iux) - _dot3(u_y, kmx), _dot3(u_y, iuy) - _dot3(u_y, kmy),
        _dot3(u_x, t) + limb_load[0], _dot3(u_y, t) + limb_load[1], status, info,
    )  # fmt: skip


@njit(**KERNEL_OPTIONS, inline="always")
def _pd_step(mech, fin, t, ref, xp, desired, nu, nu_dot, res, work, status, info):
    """Computed-torque pd limbs (Eqs. 28-31) driving the moving part's rotation (plant)."""
    alpha, beta_m, alpha_dot, beta_m_dot = xp[0], xp[1], xp[2], xp[3]
    if not (abs(alpha) <= WORKSPACE_LIMIT and abs(beta_m) <= WORKSPACE_LIMIT):
        status[0] = WORKSPACE
        info[0], info[1], info[2] = t, alpha, beta_m
        return
    gamma = ref[3]
    pose = work[0:POSE_SIZE]
    pose_kernel(mech, alpha, beta_m, gamma, pose, status, info)
    if status[0] != 0:
        return
    u_y, omega, bias = platform_motion_kernel(
        mech, pose, beta_m, gamma, alpha_dot, beta_m_dot, ref[4], ref[5]
    )
    _, des_omega, des_accel = desired_motion_kernel(mech, ref)
    u_x, e = (pose[0], pose[3], pose[6]), (pose[2], pose[5], pose[8])
    ju = work[_JU : _JU + 6]
    enforce = mech[M_ENFORCE] != 0.0
    if enforce:
        f = mech[M_ROT : M_ROT + 9]
        gamma_rate = (f[2] * ref[4], f[5] * ref[4], f[8] * ref[4])  # omega of gamma_dot alone
        r0, r1 = _enforced_limb_commands(
            mech, pose, desired, omega, bias, u_y, des_omega, des_accel, gamma_rate, work, status, info
        )
        if status[0] != 0:
            return
    else:
        r0, r1 = _limb_commands(mech, pose, desired, omega, bias, u_y, des_omega, des_accel, ju)
    gram = free_axis_gram_kernel(ju, alpha, beta_m, gamma, status, info)
    if status[0] != 0:
        return
    g_a, g_b, g_d = gram
    qc = solve2_kernel(g_a, g_b, g_b, g_d, r0, r1, status, info)
    acc = _add3(_axpy3(u_x, qc[0], u_y, qc[1]), bias)  # omega_dot_cmd = U q_cmd + a_v
    inertia = body_inertia_kernel(mech, pose)
    gyro = _cross3(omega, _inertia_times(inertia, omega))  # omega x I_P omega
    # the true fin load at omega_dot = a_v, affine in the fin's angular acceleration
    f_a, m_a = fin_load_kernel(fin, pose, omega, bias, nu, nu_dot, work, status)
    if status[0] != 0:
        return
    kfx, kfy, kmx, kmy = _fin_maps(fin, u_x, u_y, e)
    moment = _add3(_inertia_times(inertia, acc), gyro)  # M_P f' + H (Eqs. 30-31)
    if mech[M_FEEDFORWARD] != 0.0:
        moment = _sub3(moment, _add3(m_a, _axpy3(kmx, qc[0], kmy, qc[1])))
    # minimum-norm limb forces for the free-axis components: F = (J U) y, G y = U^T moment
    y = solve2_kernel(g_a, g_b, g_b, g_d, _dot3(u_x, moment), _dot3(u_y, moment), status, info)
    if enforce:
        limb_load = _saturated_forces(mech, ju, y, res)
    else:
        for i in range(3):
            res[R_FORCES + i] = ju[2 * i] * y[0] + ju[2 * i + 1] * y[1]
        limb_load = (g_a * y[0] + g_b * y[1], g_b * y[0] + g_d * y[1])  # G y = (J U)^T F
    qa, qb = _plant_accelerations(inertia, u_x, u_y, bias, gyro, m_a, kmx, kmy, limb_load, status, info)
    if status[0] != 0:
        return
    omega_dot = _add3(_axpy3(u_x, qa, u_y, qb), bias)
    fin_force = _add3(f_a, _axpy3(kfx, qa, kfy, qb))
    fin_moment = _add3(m_a, _axpy3(kmx, qa, kmy, qb))
    for i in range(3):
        res[R_FIN_FORCE + i], res[R_FIN_MOMENT + i] = fin_force[i], fin_moment[i]
    loads_kernel(mech, inertia, pose, omega, omega_dot, res)
    res[R_RATES], res[R_RATES + 1], res[R_RATES + 2], res[R_RATES + 3] = alpha_dot, beta_m_dot, qa, qb
    res[R_BETA], res[R_BETA_D], res[R_GAMMA] = ref[6] * beta_m, ref[0], gamma
    _store_pose(pose, desired, res, omega)


@njit(**KERNEL_OPTIONS)
def _saturated_forces(mech, ju, y, res):
    """Limb forces F = (J U) y clipped at +-max_force into ``res``; returns (J U)^T F."""
    f_max = mech[M_MAX_FORCE]
    l0 = l1 = 0.0
    for i in range(3):
        force = min(f_max, max(-f_max, ju[2 * i] * y[0] + ju[2 * i + 1] * y[1]))
        res[R_FORCES + i] = force
        l0 += ju[2 * i] * force
        l1 += ju[2 * i + 1] * force
    return l0, l1


@njit(**KERNEL_OPTIONS)
def _add3(a, b):
    return a[0] + b[0], a[1] + b[1], a[2] + b[2]


@njit(**KERNEL_OPTIONS)
def _sub3(a, b):
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


@njit(**KERNEL_OPTIONS)
def _axpy3(a, x, b, y):
    """The 3-tuple a x + b y (a, b 3-tuples, x, y scalars)."""
    return a[0] * x + b[0] * y, a[1] * x + b[1] * y, a[2] * x + b[2] * y


@njit(**KERNEL_OPTIONS)
def _ideal_step(mech, fin, ref, pose, nu, nu_dot, res, work, status, info):
    """Beta exact: the platform follows the reference; limb forces by inverse dynamics."""
    u_y, omega, omega_dot = desired_motion_kernel(mech, ref)
    (fa0, fa1, fa2), (ma0, ma1, ma2) = fin_load_kernel(fin, pose, omega, omega_dot, nu, nu_dot, work, status)
    if status[0] != 0:
        return
    inertia = body_inertia_kernel(mech, pose)
    ixx, iyy, izz, ixy, ixz, iyz = inertia
    wx, wy, wz = omega
    ax, ay, az = omega_dot
    hx = ixx * wx + ixy * wy + ixz * wz
    hy = ixy * wx + iyy * wy + iyz * wz
    hz = ixz * wx + iyz * wy + izz * wz
    # Euler about the pivot: I_P omega_dot + omega x I_P omega - M_fin (required_joint_moment)
    m0 = ixx * ax + ixy * ay + ixz * az + (wy * hz - wz * hy) - ma0
    m1 = ixy * ax + iyy * ay + iyz * az + (wz * hx - wx * hz) - ma1
    m2 = ixz * ax + iyz * ay + izz * az + (wx * hy - wy * hx) - ma2
    uxx, uxy, uxz = pose[0], pose[3], pose[6]
    uyx, uyy, uyz = u_y
    ju = work[_JU : _JU + 6]
    for i in range(3):
        o = 9 + 16 * i
        jx, jy, jz = pose[o + 12], pose[o + 13], pose[o + 14]
        ju[2 * i], ju[2 * i + 1] = jx * uxx + jy * uxy + jz * uxz, jx * uyx + jy * uyy + jz * uyz
    g_a, g_b, g_d = free_axis_gram_kernel(ju, 0.0, ref[6] * ref[0], ref[3], status, info)
    if status[0] != 0:
        return
    y0, y1 = solve2_kernel(
        g_a, g_b, g_b, g_d, uxx * m0 + uxy * m1 + uxz * m2, uyx * m0 + uyy * m1 + uyz * m2, status, info
    )
    if status[0] != 0:
        return
    for i in range(3):
        res[R_FORCES + i] = ju[2 * i] * y0 + ju[2 * i + 1] * y1
    res[R_FIN_FORCE], res[R_FIN_FORCE + 1], res[R_FIN_FORCE + 2] = fa0, fa1, fa2
    res[R_FIN_MOMENT], res[R_FIN_MOMENT + 1], res[R_FIN_MOMENT + 2] = ma0, ma1, ma2
    loads_kernel(mech, inertia, pose, omega, omega_dot, res)
    res[R_BETA], res[R_BETA_D], res[R_GAMMA] = ref[0], ref[0], ref[3]
    _store_pose(pose, pose, res, omega)
