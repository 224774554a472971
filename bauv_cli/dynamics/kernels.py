"""Compiled plant kernel: Eqs. 7-9 and 50 with the free-surface slices (numba, no I/O).

The one fast copy of the vehicle's equations of motion. The readable reference forms are
:mod:`bauv_cli.dynamics.matrices`, :mod:`bauv_cli.dynamics.kinematics` and
:func:`bauv_cli.dynamics.hydrostatics.submerged_part`; the tests hold this kernel to them
(1e-10 relative). Constants are packed once per run (:func:`pack_plant`) into

* ``plant`` (float64, :data:`PLANT_SIZE`): mass properties, the 26 coefficients of Tables
  A3-A4, W, B, M^-1 row-major and the slice scalars, at the ``P_*`` offsets below, then the
  dorsoventral deltas: the 26 coefficients' change from sideways to dorsoventral swimming
  and that of the mass matrix's (v, r) block (docs/model.md, "Dorsoventral physics");
* ``slices`` (float64, :data:`SLICE_ROWS` x n, one column per Gauss-Legendre node): the rows
  1/r, x/r, w r^2, w r^2 x, (2/3) w r^3, 4 w r^2, 4 w r^2 x, 4 w r^2 x^2, then three scratch
  rows that :func:`slice_sums_kernel` writes. :func:`pack_plant` returns a read-only template;
  each run calls the kernels with its own writable copy (:func:`slice_work_table`).

Kernels signal failure through ``status`` (int64 array: code, then the state index where
relevant) and ``info`` (float64 array), never by raising: :mod:`bauv_cli.simulation.compiled`
turns a status into the same :class:`~bauv_cli.config.errors.SimulationError` as the
reference path.
"""

from __future__ import annotations

import math

import numpy as np

from bauv_cli.dynamics.jit import KERNEL_OPTIONS as KERNEL_OPTIONS  # cache, numpy's error model, nogil
from bauv_cli.dynamics.jit import njit

# status codes: one table for every kernel (kernel_status.py)
from bauv_cli.dynamics.kernel_status import OK as OK
from bauv_cli.dynamics.kernel_status import PITCH_SINGULARITY as PITCH_SINGULARITY
from bauv_cli.dynamics.kinematics import PITCH_SINGULARITY_COS

# offsets in the packed plant constants
P_MASS, P_XG, P_YG, P_ZG, P_IXX, P_IYY, P_IZZ = 0, 1, 2, 3, 4, 5, 6
P_HYDRO = 7  # 26 coefficients in plant.HYDRO_ORDER
P_WEIGHT, P_BUOYANCY = 33, 34
P_MINV = 35  # 36 entries, row-major
P_XMIN, P_XMAX, P_RMAX, P_CENTROID, P_BPV, P_RADIATION = 71, 72, 73, 74, 75, 76
P_MRB = 77  # M_RB, 36 entries, row-major (the rigid body that a sheared current's rate carries)
P_DHYDRO = 113  # 26 entries: c_dorsoventral - c_sideways in plant.HYDRO_ORDER
P_DMASS = 139  # 4 entries: M_dorsoventral - M_sideways in rows/columns (v, r), row-major
PLANT_SIZE = 143
#: Rows of the slice table: 8 constants, then the scratch rows of :func:`slice_sums_kernel`
#: (A / r^2, 1 - (d / r)^2 and its square root per slice).
S_SHAPE, S_CHORD, S_ROOT = 8, 9, 10
SLICE_ROWS = 11
#: The current as the kernels read it: earth-frame (v_x, v_y) at the surface and their rates
#: with depth (d v_x/dz, d v_y/dz) [m/s, 1/s].
CURRENT_SIZE = 4


def pack_current(surface: tuple[float, float], shear: tuple[float, float]) -> np.ndarray:
    """The current's kernel array from its surface velocity and depth gradient (earth x, y)."""
    current = np.array([surface[0], surface[1], shear[0], shear[1]], dtype=float)
    current.flags.writeable = False
    return current


#: Still water.
STILL_WATER = pack_current((0.0, 0.0), (0.0, 0.0))


def pack_plant(
    rigid: tuple[float, ...],
    hydro: tuple[float, ...],
    weight: float,
    buoyancy: float,
    mass_inverse: np.ndarray,
    rigid_mass: np.ndarray,
    slices: object,
    buoyancy_per_volume: float,
    radiation_coefficient: float,
    hydro_delta: tuple[float, ...] | None = None,
    mass_delta: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Pack a plant's constants into the kernel's two arrays (once per run).

    ``hydro_delta`` (26) and ``mass_delta`` (2 x 2, rows/columns v, r): the dorsoventral
    deltas (``None``: zero, no change with the flapping plane).
    """
    plant = np.zeros(PLANT_SIZE)
    plant[P_MASS : P_IZZ + 1] = rigid
    plant[P_HYDRO : P_HYDRO + 26] = hydro
    plant[P_WEIGHT], plant[P_BUOYANCY] = weight, buoyancy
    plant[P_MINV : P_MINV + 36] = np.asarray(mass_inverse, dtype=float).ravel()
    plant[P_MRB : P_MRB + 36] = np.asarray(rigid_mass, dtype=float).ravel()
    plant[P_XMIN], plant[P_XMAX] = slices.x_min, slices.x_max
    plant[P_RMAX], plant[P_CENTROID] = slices.radius_max, slices.centroid_x
    plant[P_BPV], plant[P_RADIATION] = buoyancy_per_volume, radiation_coefficient
    if hydro_delta is not None:
        plant[P_DHYDRO : P_DHYDRO + 26] = hydro_delta
    if mass_delta is not None:
        plant[P_DMASS : P_DMASS + 4] = np.asarray(mass_delta, dtype=float).ravel()
    table = np.zeros((SLICE_ROWS, slices.inverse_radius.size))
    table[:S_SHAPE] = (
        slices.inverse_radius, slices.x_over_radius, slices.area_weights[0],
        slices.area_weights[1], slices.moment_weights, slices.beam_weights[0],
        slices.beam_weights[1], slices.beam_weights[2],
    )  # fmt: skip
    plant.flags.writeable = False
    table.flags.writeable = False
    return plant, table


def slice_work_table(table: np.ndarray) -> np.ndarray:
    """A writable copy of a packed slice table: the kernels write its scratch rows.

    One per run (or per call): two runs at the same time must not share one (the kernels
    release the GIL under numba, so threads can run them side by side; the ahead-of-time
    core keeps it).
    """
    return np.array(table, dtype=float, order="C", copy=True)


#: asin(s) = s + s z P(z), z = s^2 on [0, 1/4]: P's coefficients (degree 11, z^0 first), fitted
#: to the Taylor series of asin (docs/model.md, "Waterline sums: a vectorised asin polynomial").
ASIN_COEFFICIENTS = (
    0.16666666666666657, 0.07500000000021159, 0.04464285710232609, 0.03038194745001728,
    0.022372044698945225, 0.01735531833382674, 0.013928941550512499, 0.011881001721001596,
    0.007775749283688381, 0.016118527714692542, -0.010891716567486125, 0.028274811243650555,
)  # fmt: skip
_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9, _A10, _A11 = ASIN_COEFFICIENTS
HALF_PI = 0.5 * math.pi
#: |asin_kernel(x) - asin(x)| over [-1, 1]: measured 3.33e-16 (1.5 ulp of pi/2) against 120-bit
#: mpmath on 6.5e4 points and against math.asin on 1e5 (tests/test_waterline.py).
ASIN_ERROR_BOUND = 3.4e-16
#: |A/r^2 - (pi - acos(d) + d sqrt(1 - d^2))| over d in [-1, 1], both in float64 with the same
#: p = d sqrt(1 - d^2): the inner sums are within 0.6e-16 (pi/2) + ASIN_ERROR_BOUND + 2.2e-16
#: (half an ulp below 4) = 6.2e-16, and 1.2e-16 (pi) + 4.4e-16 (acos, 1 ulp) + 2.2e-16 = 7.8e-16,
#: of pi/2 + asin(d); adding p rounds each by 2.2e-16: 1.84e-15 < 2e-15 (measured 8.9e-16).
SHAPE_ERROR_BOUND = 2e-15


@njit(**KERNEL_OPTIONS)
def asin_kernel(x):
    """asin(x) for x in [-1, 1] without a branch or a call, within :data:`ASIN_ERROR_BOUND`.

    |x| <= 1/2: asin(x) = x + x z P(z), z = x^2; above: asin(t) = pi/2 - 2 asin(sqrt((1 - t) / 2))
    (1 - t exact), the reduction of Cephes and fdlibm.
    """
    t = abs(x)
    big = t > 0.5
    z = (1.0 - t) * 0.5 if big else t * t
    s = math.sqrt(z) if big else t
    p = _A11
    p = p * z + _A10
    p = p * z + _A9
    p = p * z + _A8
    p = p * z + _A7
    p = p * z + _A6
    p = p * z + _A5
    p = p * z + _A4
    p = p * z + _A3
    p = p * z + _A2
    p = p * z + _A1
    p = p * z + _A0
    r = s + s * z * p
    r = HALF_PI - 2.0 * r if big else r
    return math.copysign(r, x)


@njit(**KERNEL_OPTIONS)
def slice_sums_kernel(slices, z, st, ct):
    """Submerged volume, its moments and the waterline-beam moments of the slices.

    Returns (V, S_x, S_n, R_0, R_1, R_2) as
    :func:`~bauv_cli.dynamics.hydrostatics.slice_sums` (docs/model.md, "Free surface"), with
    A / r^2 = pi/2 + asin(d/r) + (d/r) sqrt(1 - (d/r)^2) (:func:`asin_kernel`, within
    :data:`SHAPE_ERROR_BOUND` of the acos form). Two passes: the first has no call and no
    sum, so it runs on vector registers, and writes A / r^2, the chord 1 - (d/r)^2 and its
    root into ``slices``' scratch rows; the second sums in slice order (the same order on
    every machine, whatever its vector width). The chord, root, S_n and R_k are those of the
    acos form bit for bit.
    """
    inverse_ct = 1.0 / ct
    n = slices.shape[1]
    for i in range(n):
        ratio = (z * slices[0, i] - st * slices[1, i]) * inverse_ct  # d / r
        ratio = min(max(ratio, -1.0), 1.0)
        chord = 1.0 - ratio * ratio
        root = math.sqrt(chord)
        slices[S_SHAPE, i] = HALF_PI + asin_kernel(ratio) + ratio * root  # A / r^2
        slices[S_CHORD, i] = chord
        slices[S_ROOT, i] = root
    volume = first_x = first_n = beam0 = beam1 = beam2 = 0.0
    for i in range(n):
        shape, chord = slices[S_SHAPE, i], slices[S_CHORD, i]
        volume += slices[2, i] * shape
        first_x += slices[3, i] * shape
        first_n += slices[4, i] * chord * slices[S_ROOT, i]
        beam0 += slices[5, i] * chord
        beam1 += slices[6, i] * chord
        beam2 += slices[7, i] * chord
    return volume, first_x, first_n, beam0, beam1, beam2


@njit(**KERNEL_OPTIONS)
def _hydro(c, h, u, v, w, p, q, r):
    """tau_hydro(nu) (Tables A3-A4, Eq. 41) of the 26 coefficients at ``c[h:h+26]``."""
    f0 = c[h] * u * abs(u) + c[h + 1] * v * r + c[h + 2] * w * q + c[h + 3] * q * q + c[h + 4] * r * r
    f1 = (
        c[h + 5] * v * abs(v) + c[h + 6] * u * r + c[h + 7] * u * v + c[h + 8] * w * p
        + c[h + 9] * p * q
    )  # fmt: skip
    f2 = (
        c[h + 10] * w * abs(w) + c[h + 11] * u * q + c[h + 12] * u * w + c[h + 13] * v * p
        + c[h + 14] * r * p
    )  # fmt: skip
    f3 = c[h + 15] * p * abs(p)
    f4 = (
        c[h + 16] * q * abs(q) + c[h + 17] * u * q + c[h + 18] * u * w + c[h + 19] * v * p
        + c[h + 20] * r * p
    )  # fmt: skip
    f5 = (
        c[h + 21] * r * abs(r) + c[h + 22] * u * r + c[h + 23] * u * v + c[h + 24] * w * p
        + c[h + 25] * p * q
    )  # fmt: skip
    return f0, f1, f2, f3, f4, f5


@njit(**KERNEL_OPTIONS)
def _rigid_and_hydro(c, u, v, w, p, q, r):
    """-C_RB(nu) nu (Eq. 33) plus tau_hydro(nu) (Tables A3-A4, Eq. 41); nu relative to the water."""
    m, x_g, y_g, z_g = c[P_MASS], c[P_XG], c[P_YG], c[P_ZG]
    i_xx, i_yy, i_zz = c[P_IXX], c[P_IYY], c[P_IZZ]
    a_u = -v * r + w * q
    a_v = -w * p + u * r
    a_w = -u * q + v * p
    f0 = -m * (a_u - x_g * (q * q + r * r) + y_g * p * q + z_g * p * r)
    f1 = -m * (a_v - y_g * (p * p + r * r) + z_g * q * r + x_g * q * p)
    f2 = -m * (a_w - z_g * (p * p + q * q) + x_g * r * p + y_g * r * q)
    f3 = -((i_zz - i_yy) * q * r + m * (y_g * a_w - z_g * a_v))
    f4 = -((i_xx - i_zz) * p * r + m * (z_g * a_u - x_g * a_w))
    f5 = -((i_yy - i_xx) * p * q + m * (x_g * a_v - y_g * a_u))
    h0, h1, h2, h3, h4, h5 = _hydro(c, P_HYDRO, u, v, w, p, q, r)
    return f0 + h0, f1 + h1, f2 + h2, f3 + h3, f4 + h4, f5 + h5


@njit(**KERNEL_OPTIONS)
def _plane_correction(c, plane, y, u, v, w, p, q, r):
    """Turn M^-1 g of the sideways plant into that of the plane sin^2(gamma) = ``plane``, in place.

    ``y`` (6): M_0^-1 g on entry, with g the sideways forces; adds plane * tau_hydro(nu) of
    the dorsoventral coefficient deltas and solves with M(gamma) = M_0 + plane E D E^T (E the
    v and r unit columns, D the 2 x 2 mass delta) by Woodbury's identity:
    M^-1 = M_0^-1 - M_0^-1 E S (I + E^T M_0^-1 E S)^-1 E^T M_0^-1, S = plane D. Exact.
    """
    d = _hydro(c, P_DHYDRO, u, v, w, p, q, r)
    for i in range(6):
        row = P_MINV + 6 * i
        extra = 0.0
        for j in range(6):
            extra += c[row + j] * d[j]
        y[i] += plane * extra
    s00, s01 = plane * c[P_DMASS], plane * c[P_DMASS + 1]
    s10, s11 = plane * c[P_DMASS + 2], plane * c[P_DMASS + 3]
    a11, a15 = c[P_MINV + 7], c[P_MINV + 11]
    a51, a55 = c[P_MINV + 31], c[P_MINV + 35]
    k00, k01 = 1.0 + a11 * s00 + a15 * s10, a11 * s01 + a15 * s11  # I + P S
    k10, k11 = a51 * s00 + a55 * s10, 1.0 + a51 * s01 + a55 * s11
    det = k00 * k11 - k01 * k10
    y1, y5 = y[1], y[5]
    t0, t1 = (k11 * y1 - k01 * y5) / det, (k00 * y5 - k10 * y1) / det  # K^-1 E^T y
    z0, z1 = s00 * t0 + s01 * t1, s10 * t0 + s11 * t1  # S K^-1 E^T y
    for i in range(6):
        y[i] -= c[P_MINV + 6 * i + 1] * z0 + c[P_MINV + 6 * i + 5] * z1


@njit(**KERNEL_OPTIONS)
def _restoring(c, slices, z, sf, cf, st, ct, u, v, w, q, r):
    """Weight at r_g and the buoyancy of the submerged slices with its radiation damping.

    Fossen's g(eta) (Eq. 49 up to its sign slips) with B from the free-surface model.
    """
    x_g, y_g, z_g = c[P_XG], c[P_YG], c[P_ZG]
    e1, e2, e3 = -st, ct * sf, ct * cf  # earth "down" in the body frame
    weight = c[P_WEIGHT]
    f0, f1, f2 = weight * e1, weight * e2, weight * e3
    f3 = weight * (y_g * e3 - z_g * e2)
    f4 = weight * (z_g * e1 - x_g * e3)
    f5 = weight * (x_g * e2 - y_g * e1)
    highest = max(c[P_XMIN] * st, c[P_XMAX] * st)
    if z - highest >= c[P_RMAX] * ct:  # every slice submerged: B at the CB, no moment
        buoyancy = c[P_BUOYANCY]
        return f0 - buoyancy * e1, f1 - buoyancy * e2, f2 - buoyancy * e3, f3, f4, f5
    volume, s_x, s_n, beam0, beam1, beam2 = slice_sums_kernel(slices, z, st, ct)
    k = c[P_BPV]
    buoyancy = k * volume
    l1 = k * (s_x - volume * c[P_CENTROID])  # lever of B_sub about the CB
    l2 = k * s_n * sf
    l3 = k * s_n * cf
    f0 -= buoyancy * e1
    f1 -= buoyancy * e2
    f2 -= buoyancy * e3
    f3 += e2 * l3 - e3 * l2
    f4 += e3 * l1 - e1 * l3
    f5 += e1 * l2 - e2 * l1
    c_rad = c[P_RADIATION]
    if c_rad > 0.0 and beam0 > 0.0:
        # strip radiation damping of the piercing slices on V_z(x) = v0 + x v1
        v0 = e1 * u + e2 * v + e3 * w
        v1 = ct * (sf * r - cf * q)
        heave = -c_rad * (v0 * beam0 + v1 * beam1)
        lever = -c_rad * (v0 * beam1 + v1 * beam2)
        f0 += heave * e1
        f1 += heave * e2
        f2 += heave * e3
        f4 -= lever * e3
        f5 += lever * e2
    return f0, f1, f2, f3, f4, f5


@njit(**KERNEL_OPTIONS)
def body_current_kernel(x, current):
    """The water's velocity at the vehicle in body axes, R^T v_c(z) (3 floats) [m/s].

    v_c(z) = (v_x + z dv_x/dz, v_y + z dv_y/dz, 0) in the earth frame, R = J1 (Eq. 8).
    """
    z, phi, theta, psi = x[2], x[3], x[4], x[5]
    cx, cy = current[0] + current[2] * z, current[1] + current[3] * z
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    sp, cp = math.sin(psi), math.cos(psi)
    return (
        ct * cp * cx + ct * sp * cy,
        (sf * st * cp - cf * sp) * cx + (sf * st * sp + cf * cp) * cy,
        (cf * st * cp + sf * sp) * cx + (cf * st * sp - sf * cp) * cy,
    )


@njit(**KERNEL_OPTIONS)
def vehicle_forces_kernel(c, slices, x, out, status, info):
    """-C_RB nu + tau_hydro + g_restoring + surface terms into ``out[0:6]`` (Eq. 50 without tau).

    ``x[0:12]`` the vehicle state; PITCH_SINGULARITY as :func:`vehicle_rates_kernel`.
    """
    theta = x[4]
    ct = math.cos(theta)
    if ct < PITCH_SINGULARITY_COS:
        status[0] = PITCH_SINGULARITY
        info[0] = theta
        return
    st, sf, cf = math.sin(theta), math.sin(x[3]), math.cos(x[3])
    u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    a = _rigid_and_hydro(c, u, v, w, p, q, r)
    b = _restoring(c, slices, x[2], sf, cf, st, ct, u, v, w, q, r)
    for i in range(6):
        out[i] = a[i] + b[i]


@njit(**KERNEL_OPTIONS)
def vehicle_rates_kernel(c, slices, x, tau, current, plane, out, status, info):
    """d/dt [eta, nu] into ``out[0:12]`` (Eqs. 7-9 and 50); ``x[0:12]`` the vehicle state.

    ``plane``: sin^2 of the flapping plane's angle gamma; 0 (sideways) takes the packed
    Table A2-A4 plant as it is, anything else the blended lateral terms
    (:func:`_plane_correction`; docs/model.md, "Dorsoventral physics").

    ``tau``: the input wrench (6,) about the CB; ``current``: :data:`CURRENT_SIZE` values
    (:func:`pack_current`). The state's nu is the velocity relative to the water, nu_r
    (docs/model.md, "Currents"): the kinematics add the water's velocity nu_c, and a sheared
    current adds -M_RB [R^T (dv_c/dz) z_dot, 0] to the forces (a uniform current adds nothing:
    the water's frame is inertial). Sets ``status[0] = PITCH_SINGULARITY`` and
    ``info[0] = theta`` when |cos theta| < PITCH_SINGULARITY_COS (and leaves ``out``).
    """
    z, phi, theta, psi = x[2], x[3], x[4], x[5]
    u, v, w, p, q, r = x[6], x[7], x[8], x[9], x[10], x[11]
    ct = math.cos(theta)
    if ct < PITCH_SINGULARITY_COS:
        status[0] = PITCH_SINGULARITY
        info[0] = theta
        return
    st, sf, cf = math.sin(theta), math.sin(phi), math.cos(phi)
    sp, cp = math.sin(psi), math.cos(psi)
    a0, a1, a2, a3, a4, a5 = _rigid_and_hydro(c, u, v, w, p, q, r)
    b0, b1, b2, b3, b4, b5 = _restoring(c, slices, z, sf, cf, st, ct, u, v, w, q, r)
    if current[0] != 0.0 or current[1] != 0.0 or current[2] != 0.0 or current[3] != 0.0:
        water = body_current_kernel(x, current)  # nu = nu_r + nu_c over ground (Eq. 8)
        u, v, w = u + water[0], v + water[1], w + water[2]
    # Eq. 8: J1 (u, v, w)
    out[0] = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    out[1] = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    out[2] = -st * u + sf * ct * v + cf * ct * w
    # Eq. 9: J2 (p, q, r)
    out[3] = p + (sf * q + cf * r) * (st / ct)
    out[4] = cf * q - sf * r
    out[5] = (sf * q + cf * r) / ct
    # Eq. 50: nu_dot = M^-1 [forces + tau]
    g0 = a0 + b0 + tau[0]
    g1 = a1 + b1 + tau[1]
    g2 = a2 + b2 + tau[2]
    g3 = a3 + b3 + tau[3]
    g4 = a4 + b4 + tau[4]
    g5 = a5 + b5 + tau[5]
    if current[2] != 0.0 or current[3] != 0.0:  # the water accelerates along the path: shear
        d0, d1, d2 = body_current_kernel(x, (current[2] * out[2], current[3] * out[2], 0.0, 0.0))
        g0 -= c[P_MRB] * d0 + c[P_MRB + 1] * d1 + c[P_MRB + 2] * d2
        g1 -= c[P_MRB + 6] * d0 + c[P_MRB + 7] * d1 + c[P_MRB + 8] * d2
        g2 -= c[P_MRB + 12] * d0 + c[P_MRB + 13] * d1 + c[P_MRB + 14] * d2
        g3 -= c[P_MRB + 18] * d0 + c[P_MRB + 19] * d1 + c[P_MRB + 20] * d2
        g4 -= c[P_MRB + 24] * d0 + c[P_MRB + 25] * d1 + c[P_MRB + 26] * d2
        g5 -= c[P_MRB + 30] * d0 + c[P_MRB + 31] * d1 + c[P_MRB + 32] * d2
    for i in range(6):
        row = P_MINV + 6 * i
        out[6 + i] = (
            c[row] * g0 + c[row + 1] * g1 + c[row + 2] * g2 + c[row + 3] * g3 + c[row + 4] * g4
            + c[row + 5] * g5
        )  # fmt: skip
    if plane != 0.0:
        _plane_correction(c, plane, out[6:12], x[6], x[7], x[8], x[9], x[10], x[11])


#: :func:`vehicle_rates_kernel` for the swimming right-hand side, inlined there by numba.
vehicle_rates_inlined = njit(**KERNEL_OPTIONS, inline="always")(vehicle_rates_kernel.py_func)
