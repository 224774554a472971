"""Compiled propulsion kernels (numba, no I/O): the one fast copy of the propulsion equations.

The flapping law and its mode transitions (Eq. 10, Table 3), the mechanism pose (Eqs. 8,
21-23), the LAEBT fin load (docs/model.md, Eqs. F2-F8), the moving assembly's inertia, the
pd limb controller with its plant (Eqs. 28-31) and the ``ideal`` controller, and the
transmission to the vehicle (Eqs. 24-27). The readable reference forms are the array
functions of :mod:`bauv_cli.propulsion.mechanism`, :mod:`bauv_cli.propulsion.transmission`,
:mod:`bauv_cli.propulsion.reference` and :func:`~bauv_cli.propulsion.fin_load.fin_load_terms`;
the tests hold these kernels to them.

Packed constants (once per run, :mod:`bauv_cli.propulsion.packing`):

* ``mech`` (:data:`MECH_SIZE`): R_B^F by rows, the pivot, B_i^M (x, y), A_i (body), the
  moving assembly's inertia about the pivot (xx, yy, zz, xy, xz, yz) in {O_M} axes, its centre
  of mass and mass, kp, kv, the controller (0 pd, 1 ideal), the feedforward flag and the
  enforced actuators (flag, rated speed, rated force; docs/model.md, "Enforced actuators");
* ``fin`` (:data:`FIN_SIZE`): m_v, L_f, root, k, m_v int sigma^k (k = 0, 1, 2), r_P;
* ``gen`` (n x 10): the flapping generator's segments (:data:`SEGMENT_COLUMNS`).

A step writes the fields of :class:`~bauv_cli.propulsion.controller.PropulsionOutput` into a
result array at the ``R_*`` offsets. Failures set ``status[0]`` and ``info`` (see
:mod:`bauv_cli.simulation.compiled` for the messages).
"""

from __future__ import annotations

import math

from bauv_cli.dynamics.jit import njit  # numba's, deferred (or the ahead-of-time core)

# status codes: one table for every kernel
from bauv_cli.dynamics.kernel_status import DEGENERATE_LIMB as DEGENERATE_LIMB
from bauv_cli.dynamics.kernel_status import FIN_LOAD_NOT_FINITE as FIN_LOAD_NOT_FINITE
from bauv_cli.dynamics.kernel_status import SINGULAR_POSE as SINGULAR_POSE
from bauv_cli.dynamics.kernel_status import SINGULAR_SYSTEM as SINGULAR_SYSTEM
from bauv_cli.dynamics.kernel_status import WORKSPACE as WORKSPACE
from bauv_cli.dynamics.kernels import KERNEL_OPTIONS

#: Largest |alpha|, |beta_M| of the platform [rad] (controller.WORKSPACE_LIMIT).
WORKSPACE_LIMIT = math.radians(60.0)
#: Largest condition number of J U (mechanism.SINGULARITY_CONDITION).
SINGULARITY_CONDITION = 100.0

# mech offsets
M_ROT, M_PIVOT, M_PLATFORM, M_BASE = 0, 9, 12, 18
M_INERTIA, M_COM, M_MASS, M_KP, M_KV, M_IDEAL, M_FEEDFORWARD = 27, 33, 36, 37, 38, 39, 40
# enforced actuators (issue 20, item 4): flag (0 report, 1 enforce), rated speed [m/s], force [N]
M_ENFORCE, M_MAX_SPEED, M_MAX_FORCE = 41, 42, 43
MECH_SIZE = 44
# fin offsets
F_MV, F_LENGTH, F_ROOT, F_DRAG, F_M0, F_M1, F_M2, F_PIVOT = 0, 1, 2, 3, 4, 5, 6, 7
FIN_SIZE = 10
#: Columns of a packed generator segment.
SEGMENT_COLUMNS = (
    "kind", "t0", "amplitude", "omega", "phase", "bias", "gamma", "sign", "gamma_to", "duration",
)  # fmt: skip
LAW, TRANSITION = 0.0, 1.0
# pose buffer: rotation (9, row-major), then per limb 16 values
POSE_LEVER, POSE_JOINT, POSE_LIMB, POSE_DIRECTION, POSE_JACOBIAN, POSE_LENGTH = 0, 3, 6, 9, 12, 15
POSE_SIZE = 9 + 3 * 16
# result offsets (PropulsionOutput's fields)
R_RATES, R_WRENCH, R_BETA, R_BETA_D, R_GAMMA = 0, 4, 10, 11, 12
R_LENGTHS, R_LENGTHS_D, R_SPEEDS, R_FORCES = 13, 16, 19, 22
R_FIN_FORCE, R_FIN_MOMENT, R_RESTRICTIVE, R_COUPLE, R_FIN_AXIS = 25, 28, 31, 34, 37
RESULT_SIZE = 40
_INV_SQRT3 = 1.0 / math.sqrt(3.0)


@njit(**KERNEL_OPTIONS)
def flapping_reference_kernel(gen, t):
    """Desired (beta, beta_dot, beta_ddot, gamma, gamma_dot, gamma_ddot, s) at ``t`` (Eq. 10).

    The last segment with t0 <= t is in force (the first one before it), as
    :meth:`~bauv_cli.propulsion.flapping.FlappingGenerator.reference`.
    """
    k = 0
    for i in range(gen.shape[0] - 1, -1, -1):
        if gen[i, 1] <= t:
            k = i
            break
    sign = gen[k, 7]
    if gen[k, 0] == LAW:
        gamma, a = gen[k, 6], gen[k, 2]
        if a == 0.0:
            return 0.0, 0.0, 0.0, gamma, 0.0, 0.0, sign
        w = gen[k, 3]
        theta = w * (t - gen[k, 1]) + gen[k, 4]
        s, c = math.sin(theta), math.cos(theta)
        return a * s + gen[k, 5], a * w * c, -a * w * w * s, gamma, 0.0, 0.0, sign
    # change of mode: beta held at 0, quintic gamma with zero rate and acceleration at the ends
    g0, delta, big_t = gen[k, 6], gen[k, 8] - gen[k, 6], gen[k, 9]
    s = min(1.0, max(0.0, (t - gen[k, 1]) / big_t))
    s2 = s * s
    gamma = g0 + delta * s2 * s * (10.0 - 15.0 * s + 6.0 * s2)
    gamma_dot = gamma_ddot = 0.0
    if 0.0 < s < 1.0:
        gamma_dot = delta / big_t * 30.0 * s2 * (1.0 - s) ** 2
        gamma_ddot = delta / big_t**2 * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
    return 0.0, 0.0, 0.0, gamma, gamma_dot, gamma_ddot, sign


@njit(**KERNEL_OPTIONS, inline="always")
def pose_kernel(mech, alpha, beta, gamma, out, status, info):
    """Mechanism pose at platform angles (alpha, beta_M, gamma) into ``out`` (POSE_SIZE).

    R_B^M = R_B^F Rz(gamma) Ry(beta) Rx(alpha) (Eq. 8 form), B_i (Eq. 23), limb vectors,
    lengths, unit vectors n_i (Eq. 21) and Jacobian rows r_i x n_i.
    """
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    c00, c01, c02 = cg * cb, sg * cb, -sb
    c10, c11, c12 = cg * sb * sa - sg * ca, sg * sb * sa + cg * ca, cb * sa
    c20, c21, c22 = cg * sb * ca + sg * sa, sg * sb * ca - cg * sa, cb * ca
    for i in range(3):
        f0, f1, f2 = mech[M_ROT + 3 * i], mech[M_ROT + 3 * i + 1], mech[M_ROT + 3 * i + 2]
        out[3 * i] = f0 * c00 + f1 * c01 + f2 * c02
        out[3 * i + 1] = f0 * c10 + f1 * c11 + f2 * c12
        out[3 * i + 2] = f0 * c20 + f1 * c21 + f2 * c22
    x0, y0, x1, y1, x2, y2 = out[0], out[1], out[3], out[4], out[6], out[7]
    px, py, pz = mech[M_PIVOT], mech[M_PIVOT + 1], mech[M_PIVOT + 2]
    for i in range(3):
        bx, by = mech[M_PLATFORM + 2 * i], mech[M_PLATFORM + 2 * i + 1]
        ax, ay, az = mech[M_BASE + 3 * i], mech[M_BASE + 3 * i + 1], mech[M_BASE + 3 * i + 2]
        rx, ry, rz = bx * x0 + by * y0, bx * x1 + by * y1, bx * x2 + by * y2  # B_i^M: z = 0
        jx, jy, jz = px + rx, py + ry, pz + rz  # B_i (Eq. 23)
        lx, ly, lz = jx - ax, jy - ay, jz - az
        d = math.sqrt(lx * lx + ly * ly + lz * lz)
        if not (d > 1e-9 and math.isfinite(d)):
            status[0] = DEGENERATE_LIMB
            info[0], info[1], info[2], info[3] = d, alpha, beta, gamma
            return
        nx, ny, nz = lx / d, ly / d, lz / d
        o = 9 + 16 * i
        out[o], out[o + 1], out[o + 2] = rx, ry, rz
        out[o + 3], out[o + 4], out[o + 5] = jx, jy, jz
        out[o + 6], out[o + 7], out[o + 8] = lx, ly, lz
        out[o + 9], out[o + 10], out[o + 11] = nx, ny, nz
        out[o + 12], out[o + 13], out[o + 14] = ry * nz - rz * ny, rz * nx - rx * nz, rx * ny - ry * nx
        out[o + 15] = d


@njit(**KERNEL_OPTIONS)
def drag_integrals_kernel(w0, w1, a, b):
    """Exact int |w| w and int sigma |w| w over [a, b], w = w0 + w1 sigma (F8).

    2-point Gauss-Legendre on each piece where w keeps its sign (exact for these degrees).
    """
    zero = -w0 / w1 if w1 != 0.0 else a
    pieces = 2 if a < zero < b else 1
    j0 = j1 = 0.0
    for k in range(pieces):
        lo = a if k == 0 else zero
        hi = (zero if pieces == 2 else b) if k == 0 else b
        half = 0.5 * (hi - lo)
        mid = 0.5 * (hi + lo)
        x1 = mid - _INV_SQRT3 * half
        x2 = mid + _INV_SQRT3 * half
        f1 = w0 + w1 * x1
        f2 = w0 + w1 * x2
        sign = 1.0 if w0 + w1 * mid >= 0.0 else -1.0
        j0 += sign * half * (f1 * f1 + f2 * f2)
        j1 += sign * half * (x1 * f1 * f1 + x2 * f2 * f2)
    return j0, j1


@njit(**KERNEL_OPTIONS, inline="always")
def fin_terms_kernel(fin, e, n, omega_fin, omega_fin_dot, nu, nu_dot, out):
    """The parts of the fin load (24 values, FinLoadTerms order) into ``out`` (Eqs. F2-F8).

    ``e``, ``n``, ``omega_fin``, ``omega_fin_dot``: 3-arrays; ``nu``, ``nu_dot``: 6-arrays,
    body frame, relative to still water.
    """
    ex, ey, ez = e[0], e[1], e[2]
    nx, ny, nz = n[0], n[1], n[2]
    ofx, ofy, ofz = omega_fin[0], omega_fin[1], omega_fin[2]
    vx, vy, vz, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    dvx, dvy, dvz, dp, dq, dr = nu_dot[0], nu_dot[1], nu_dot[2], nu_dot[3], nu_dot[4], nu_dot[5]
    px, py, pz = fin[F_PIVOT], fin[F_PIVOT + 1], fin[F_PIVOT + 2]
    length, m = fin[F_LENGTH], fin[F_MV]
    m0, m1, m2 = fin[F_M0], fin[F_M1], fin[F_M2]
    sx, sy, sz = ey * nz - ez * ny, ez * nx - ex * nz, ex * ny - ey * nx  # span s = e x n
    Vx, Vy, Vz = vx + q * pz - r * py, vy + r * px - p * pz, vz + p * py - q * px  # V_O (F2)
    Wx, Wy, Wz = p + ofx, q + ofy, r + ofz  # fin angular velocity (inertial)
    w0 = Vx * nx + Vy * ny + Vz * nz  # w(sigma) = w0 + w1 sigma (F2)
    w1 = Wx * sx + Wy * sy + Wz * sz
    u = Vx * ex + Vy * ey + Vz * ez
    ax = dvx + dq * pz - dr * py + q * Vz - r * Vy  # pivot acceleration
    ay = dvy + dr * px - dp * pz + r * Vx - p * Vz
    az = dvz + dp * py - dq * px + p * Vy - q * Vx
    Ax = dp + omega_fin_dot[0] + q * ofz - r * ofy  # Omega_dot (inertial)
    Ay = dq + omega_fin_dot[1] + r * ofx - p * ofz
    Az = dr + omega_fin_dot[2] + p * ofy - q * ofx
    onx, ony, onz = Wy * nz - Wz * ny, Wz * nx - Wx * nz, Wx * ny - Wy * nx  # Omega x n
    osx, osy, osz = Wy * sz - Wz * sy, Wz * sx - Wx * sz, Wx * sy - Wy * sx  # Omega x s
    dw0 = ax * nx + ay * ny + az * nz + Vx * onx + Vy * ony + Vz * onz  # (F6)
    dw1 = Ax * sx + Ay * sy + Az * sz
    cp, ch = m0 * w0 + m1 * w1, m1 * w0 + m2 * w1  # P = cp n, H = ch s (F3)
    Px, Py, Pz = cp * nx, cp * ny, cp * nz
    cdp, cdh = m0 * dw0 + m1 * dw1, m1 * dw0 + m2 * dw1
    out[0], out[1], out[2] = -(cdp * nx + cp * onx), -(cdp * ny + cp * ony), -(cdp * nz + cp * onz)
    wte = w0 + length * w1  # trailing edge (F4, F5)
    cn, ce = m * wte * u, -0.5 * m * wte * wte
    out[3], out[4], out[5] = cn * nx + ce * ex, cn * ny + ce * ey, cn * nz + ce * ez
    k = fin[F_DRAG]
    j0 = j1 = 0.0
    if k > 0.0:  # resistive crossflow drag -k |w| w n (F8)
        j0, j1 = drag_integrals_kernel(w0, w1, fin[F_ROOT], length)
    out[6], out[7], out[8] = -k * j0 * nx, -k * j0 * ny, -k * j0 * nz
    out[9] = -(cdh * sx + ch * osx) - (Vy * Pz - Vz * Py)  # -dH/dt - V_O x P (F5)
    out[10] = -(cdh * sy + ch * osy) - (Vz * Px - Vx * Pz)
    out[11] = -(cdh * sz + ch * osz) - (Vx * Py - Vy * Px)
    cm = length * cn
    out[12], out[13], out[14] = cm * sx, cm * sy, cm * sz
    out[15], out[16], out[17] = -k * j1 * sx, -k * j1 * sy, -k * j1 * sz
    out[18], out[19], out[20] = Px, Py, Pz
    out[21], out[22], out[23] = ch * sx, ch * sy, ch * sz
