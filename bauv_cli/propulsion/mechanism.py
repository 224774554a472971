"""Kinematics of the 3UCU-1S parallel mechanism (Eqs. 11-19, 21-23), in the body frame.

Frames (docs/model.md, "Propulsion: flapping law and mechanism"): the fixed platform {O_F} is
F_B T = DH(90, 0, 0, -90) DH(0, mu, 0, 0) DH(180, 0, 0, 0) (Eq. 16), i.e. at (-mu, 0, 0) with
x_F = -y_b, y_F = +z_b, z_F = -x_b (aft); the moving platform {O_M} is
M_F T = DH(0, ell, 0, 0) [R_F^M 0; 0 1] (Eq. 19) with R_F^M = Rz(gamma) Ry(beta_M) Rx(alpha)
(the Euler convention of Eq. 8), so its centre, the pivot of the restrictive limb's spherical
joint, sits at (-(mu + ell), 0, 0). Joints A_i (Eq. 14) are fixed to {O_F}, joints B_i
(Eq. 17) to {O_M}; both become body-frame points by Eqs. 22-23. The fin lies along z_M.

Everything here is a pure function of numpy arrays; :class:`MechanismGeometry` holds the
per-run constants and :class:`MechanismPose` one evaluated configuration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.kinematics import J1

#: Condition number of a limb Jacobian above which a pose is treated as singular [-]. At 100
#: the weakest direction of the joint moment needs 100 times the limb force of the strongest;
#: the twist-locked Jacobian of the paper's mechanism stays below 1.6 over the whole workspace.
SINGULARITY_CONDITION = 100.0


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product a x b of 3-vectors, or row by row of (n, 3) arrays; (3,) broadcasts.

    Plain float arithmetic: for 3-vectors it is several times faster than ``numpy.cross``.
    """
    la, lb = a.tolist(), b.tolist()
    if a.ndim == 1 and b.ndim == 1:
        x1, y1, z1 = la
        x2, y2, z2 = lb
        return np.array((y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2))
    if a.ndim == 1:
        la = [la] * len(lb)
    elif b.ndim == 1:
        lb = [lb] * len(la)
    return np.array(
        [
            (y1 * z2 - z1 * y2, z1 * x2 - x1 * z2, x1 * y2 - y1 * x2)
            for (x1, y1, z1), (x2, y2, z2) in zip(la, lb, strict=True)
        ]
    )


def solve2_floats(a: float, b: float, c: float, d: float, r0: float, r1: float) -> tuple[float, float]:
    """Solve [[a, b], [c, d]] x = (r0, r1) by Cramer's rule (plain floats).

    Raises
    ------
    SimulationError
        The matrix is singular (zero or non-finite determinant).
    """
    det = a * d - b * c
    scale = abs(a * d) + abs(b * c)
    if not (math.isfinite(det) and abs(det) > 1e-14 * scale):
        raise singular_system_error(det)
    return (d * r0 - b * r1) / det, (a * r1 - c * r0) / det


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


def singular_system_error(det: float) -> SimulationError:
    """A singular 2 x 2 system of the limb controller (determinant ``det``)."""
    return SimulationError(f"mechanism: singular 2 x 2 system (determinant {det:.3g})")


def degenerate_limb_error(d: float, alpha: float, beta: float, gamma: float) -> SimulationError:
    """A limb of length ``d`` [m] that is zero or not finite at the platform angles [rad]."""
    return SimulationError(
        f"mechanism: a limb length of {d!r} m at platform angles (alpha, beta_M, gamma)"
        f" = ({alpha:.4g}, {beta:.4g}, {gamma:.4g}) rad is degenerate or not finite"
    )


def gram_condition(a: float, b: float, d: float) -> float:
    """Condition number of a matrix M from its Gram matrix M^T M = [[a, b], [b, d]] [-]."""
    mean, half = 0.5 * (a + d), math.hypot(0.5 * (a - d), b)
    lo, hi = mean - half, mean + half
    return math.sqrt(hi / lo) if lo > 0.0 else math.inf


def solve2(matrix: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve a 2 x 2 linear system by Cramer's rule (no LAPACK call: hot path).

    Raises
    ------
    SimulationError
        The matrix is singular (zero or non-finite determinant).
    """
    (a, b), (c, d) = matrix.tolist()
    r0, r1 = rhs.tolist()
    return np.array(solve2_floats(a, b, c, d, r0, r1))


def dh(theta: float, d: float, eps: float, alpha: float) -> np.ndarray:
    """Denavit-Hartenberg transform of Eq. 13 (angles in rad, lengths in m).

    DH = Rot(z, theta) Tran(z, d) Tran(x, eps) Rot(x, alpha).
    """
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, eps * ct],
            [st, ct * ca, -sa * ct, eps * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def euler_rotation(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """R_F^M = Rz(gamma) Ry(beta) Rx(alpha): the roll-pitch-yaw rotation of Eq. 8 [-]."""
    return J1(alpha, beta, gamma)


def euler_rate_matrix(beta: float, gamma: float) -> np.ndarray:
    """E with omega_F = E (alpha_dot, beta_dot, gamma_dot) in {O_F} axes [-].

    Columns: the x_M axis Rz(gamma) Ry(beta) e_x (alpha), the intermediate axis
    Rz(gamma) e_y (beta) and e_z (gamma). det E = cos(beta): regular for |beta| < 90 deg, in
    both swimming modes.
    """
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    return np.array([[cg * cb, -sg, 0.0], [sg * cb, cg, 0.0], [-sb, 0.0, 1.0]])


def euler_rate_product(beta: float, gamma: float, rates: np.ndarray) -> np.ndarray:
    """E_dot q_dot in {O_F} axes [rad/s^2], so that omega_dot_F = E q_ddot + E_dot q_dot.

    E_dot q_dot = beta_dot gamma_dot (e_z x u_y) + alpha_dot (gamma_dot e_z + beta_dot u_y) x u_x,
    from du_y/dt = gamma_dot e_z x u_y and du_x/dt = (gamma_dot e_z + beta_dot u_y) x u_x.
    """
    a_dot, b_dot, g_dot = float(rates[0]), float(rates[1]), float(rates[2])
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    ux = (cg * cb, sg * cb, -sb)
    uy = (-sg, cg, 0.0)
    w = (b_dot * uy[0], b_dot * uy[1], g_dot)  # gamma_dot e_z + beta_dot u_y
    return np.array(
        [
            -b_dot * g_dot * uy[1] + a_dot * (w[1] * ux[2] - w[2] * ux[1]),
            b_dot * g_dot * uy[0] + a_dot * (w[2] * ux[0] - w[0] * ux[2]),
            a_dot * (w[0] * ux[1] - w[1] * ux[0]),
        ]
    )


@dataclass(frozen=True)
class MechanismGeometry:
    """Per-run constants of the mechanism, body frame (origin at the CB) unless stated.

    Parameters
    ----------
    fixed_transform
        F_B T of Eq. 16 (4 x 4).
    rotation_fixed
        Its rotation R_B^F: columns x_F, y_F, z_F in body axes [-].
    origin_fixed
        {O_F} [m].
    pivot
        {O_M}, the centre of the moving platform and of the spherical joint [m].
    ell
        Restrictive limb height [m].
    joints_fixed
        Rows A_i in {O_F} (Eq. 14) [m].
    joints_platform
        Rows B_i in {O_M} (Eq. 17) [m].
    joints_base
        Rows A_i in the body frame (Eq. 22) [m].
    """

    fixed_transform: np.ndarray
    rotation_fixed: np.ndarray
    origin_fixed: np.ndarray
    pivot: np.ndarray
    ell: float
    joints_fixed: np.ndarray
    joints_platform: np.ndarray
    joints_base: np.ndarray


def geometry_from_parameters(
    R_A: float,
    R_B: float,
    mu: float,
    ell: float,
    A_angles: np.ndarray | tuple[float, float, float],
    B_angles: np.ndarray | tuple[float, float, float],
) -> MechanismGeometry:
    """Build the mechanism constants (radii and lengths in m, angles in rad).

    Eq. 16 gives F_B T; Eq. 14 the A_i = R_A (cos, sin, 0) in {O_F}; Eq. 17 the
    B_i = R_B (cos, sin, 0) in {O_M}; Eq. 22 the A_i in the body frame; the pivot {O_M} is
    F_B T DH(0, ell, 0, 0) applied to the origin (Eq. 19 at rest, Eq. 23).
    """
    for name, value in (("R_A", R_A), ("R_B", R_B), ("ell", ell)):
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"mechanism.{name} = {value!r} must be a positive length [m]")
    if not (math.isfinite(mu) and mu >= 0.0):
        raise ValueError(f"mechanism.mu = {mu!r} must be >= 0 m")
    half = 0.5 * math.pi
    fixed = dh(half, 0.0, 0.0, -half) @ dh(0.0, mu, 0.0, 0.0) @ dh(math.pi, 0.0, 0.0, 0.0)
    a = np.asarray(A_angles, dtype=float)
    b = np.asarray(B_angles, dtype=float)
    joints_fixed = np.stack([R_A * np.cos(a), R_A * np.sin(a), np.zeros(3)], axis=1)
    joints_platform = np.stack([R_B * np.cos(b), R_B * np.sin(b), np.zeros(3)], axis=1)
    rotation = fixed[:3, :3].copy()
    origin = fixed[:3, 3].copy()
    pivot = (fixed @ dh(0.0, ell, 0.0, 0.0))[:3, 3].copy()
    return MechanismGeometry(
        fixed_transform=fixed,
        rotation_fixed=rotation,
        origin_fixed=origin,
        pivot=pivot,
        ell=float(ell),
        joints_fixed=joints_fixed,
        joints_platform=joints_platform,
        joints_base=origin + joints_fixed @ rotation.T,
    )


def mechanism_geometry(vehicle: Vehicle) -> MechanismGeometry:
    """Mechanism constants of a vehicle (its ``mechanism`` section)."""
    m = vehicle.mechanism
    return geometry_from_parameters(m.R_A, m.R_B, m.mu, m.ell, m.A_angles_rad, m.B_angles_rad)


def platform_transform(alpha: float, beta: float, gamma: float, ell: float) -> np.ndarray:
    """M_F T = DH(0, ell, 0, 0) [R_F^M 0; 0 1] of Eq. 19 (4 x 4)."""
    rot = np.eye(4)
    rot[:3, :3] = euler_rotation(alpha, beta, gamma)
    return dh(0.0, ell, 0.0, 0.0) @ rot


@dataclass(frozen=True)
class MechanismPose:
    """One configuration of the mechanism, body frame.

    Parameters
    ----------
    angles
        (alpha, beta_M, gamma) [rad].
    rotation
        R_B^M: columns x_M, y_M, z_M (z_M: pivot -> trailing edge) in body axes [-].
    joints_platform
        Rows B_i (Eq. 23) [m].
    levers
        Rows r_i = B_i - O_M [m].
    limbs
        Rows A_i -> B_i [m].
    lengths
        d_i = |B_i - A_i| [m].
    directions
        Rows n_i = (B_i - A_i) / d_i (Eq. 21) [-].
    jacobian
        Rows (r_i x n_i): d_dot = J omega for the platform's angular velocity omega [m].
    """

    angles: tuple[float, float, float]
    rotation: np.ndarray
    joints_platform: np.ndarray
    levers: np.ndarray
    limbs: np.ndarray
    lengths: np.ndarray
    directions: np.ndarray
    jacobian: np.ndarray


Vec = tuple[float, float, float]


def mechanism_pose(geometry: MechanismGeometry, alpha: float, beta: float, gamma: float) -> MechanismPose:
    """Evaluate the mechanism at platform angles (alpha, beta_M, gamma) [rad] (matrix form).

    B_i = F_B T M_F T B_i^M (Eq. 23) with M_F T of Eq. 19, limb vectors A_i B_i and unit
    vectors n_AB (Eq. 21), lengths d_i, and the limb Jacobian J with rows r_i x n_i,
    r_i = B_i - O_M, because d_dot_i = n_i . (omega x r_i) = (r_i x n_i) . omega. The
    compiled :func:`~bauv_cli.propulsion.kernels.pose_kernel` is held to this.

    Raises
    ------
    SimulationError
        A limb has zero length or a non-finite value appears.
    """
    transform = geometry.fixed_transform @ platform_transform(alpha, beta, gamma, geometry.ell)
    rotation = transform[:3, :3]
    points = np.column_stack((geometry.joints_platform, np.ones(3)))
    joints = (points @ transform.T)[:, :3]
    limbs = joints - geometry.joints_base
    lengths = np.sqrt(np.sum(limbs * limbs, axis=1))
    for d in lengths.tolist():
        if not (d > 1e-9 and math.isfinite(d)):
            raise degenerate_limb_error(d, alpha, beta, gamma)
    directions = limbs / lengths[:, None]
    levers = joints - geometry.pivot
    return MechanismPose(
        angles=(float(alpha), float(beta), float(gamma)),
        rotation=rotation,
        joints_platform=joints,
        levers=levers,
        limbs=limbs,
        lengths=lengths,
        directions=directions,
        jacobian=np.cross(levers, directions),
    )


def platform_angular_velocity(
    geometry: MechanismGeometry, angles: np.ndarray, rates: np.ndarray
) -> np.ndarray:
    """Angular velocity of {O_M} relative to the hull, body axes [rad/s], from Euler rates."""
    e = euler_rate_matrix(float(angles[1]), float(angles[2]))
    return geometry.rotation_fixed @ (e @ rates)


def platform_angular_acceleration(
    geometry: MechanismGeometry, angles: np.ndarray, rates: np.ndarray, accelerations: np.ndarray
) -> np.ndarray:
    """Angular acceleration of {O_M} relative to the hull, body axes [rad/s^2].

    omega_dot = R_B^F (E q_ddot + E_dot q_dot); the body axes are fixed to the hull, so the
    derivative of the body components is the derivative in the hull frame.
    """
    beta, gamma = float(angles[1]), float(angles[2])
    e = euler_rate_matrix(beta, gamma)
    return geometry.rotation_fixed @ (e @ accelerations + euler_rate_product(beta, gamma, rates))


def limb_rates(pose: MechanismPose, omega: np.ndarray) -> np.ndarray:
    """Limb speeds d_dot = J omega [m/s] for the platform angular velocity ``omega`` [rad/s]."""
    return pose.jacobian @ omega


def limb_velocity_terms(pose: MechanismPose, omega: np.ndarray) -> np.ndarray:
    """Velocity-product part c of the limb accelerations, d_ddot = J omega_dot + c [m/s^2].

    With v_i = omega x r_i: d_ddot_i = n_i . (omega_dot x r_i + omega x v_i)
    + (|v_i|^2 - d_dot_i^2) / d_i (the derivative of n_i . v_i, n_i turning with the limb).
    """
    wx, wy, wz = omega.tolist()
    out = []
    for (rx, ry, rz), (nx, ny, nz), d in zip(
        pose.levers.tolist(), pose.directions.tolist(), pose.lengths.tolist(), strict=True
    ):
        vx, vy, vz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx
        ax, ay, az = wy * vz - wz * vy, wz * vx - wx * vz, wx * vy - wy * vx
        d_dot = nx * vx + ny * vy + nz * vz
        out.append(nx * ax + ny * ay + nz * az + (vx * vx + vy * vy + vz * vz - d_dot * d_dot) / d)
    return np.array(out)


def limb_accelerations(pose: MechanismPose, omega: np.ndarray, omega_dot: np.ndarray) -> np.ndarray:
    """Limb accelerations d_ddot = J omega_dot + c [m/s^2]."""
    return pose.jacobian @ omega_dot + limb_velocity_terms(pose, omega)


def condition_number(matrix: np.ndarray) -> float:
    """2-norm condition number sigma_max / sigma_min (inf when singular) [-]."""
    sigma = np.linalg.svd(matrix, compute_uv=False)
    return math.inf if sigma[-1] <= sigma[0] * 1e-300 else float(sigma[0] / sigma[-1])


def check_regular(
    matrix: np.ndarray, pose: MechanismPose, what: str, threshold: float = SINGULARITY_CONDITION
) -> float:
    """Return cond(matrix) or raise :class:`SimulationError` if it exceeds ``threshold``."""
    cond = condition_number(matrix)
    if not cond <= threshold:
        raise singular_pose_error(pose.angles, what, cond, threshold)
    return cond


def singular_pose_error(
    angles: tuple[float, float, float],
    what: str,
    cond: float,
    threshold: float = SINGULARITY_CONDITION,
) -> SimulationError:
    """Build the error for a (near-)singular pose (alpha, beta_M, gamma) [rad]."""
    a, b, g = (math.degrees(x) for x in angles)
    return SimulationError(
        f"mechanism: singular pose (alpha, beta_M, gamma) = ({a:.3g}, {b:.3g}, {g:.3g}) deg: "
        f"the {what} has condition number {cond:.3g} > {threshold:g}, so the limbs cannot "
        "hold the platform (docs/model.md, 'Propulsion: flapping law and mechanism')"
    )


def twist_locked_axes(geometry: MechanismGeometry, beta: float, gamma: float) -> np.ndarray:
    """Axes of the twist-locked (Cardan) pivot, body frame: rows u_x, u_y, c [-].

    With gamma held, the platform turns about u_y = R_B^F Rz(gamma) e_y (beta_M) and about
    u_x = x_M (alpha); these are orthonormal, and the joint's constraint couple acts along
    c = u_x x u_y = R_B^F Rz(gamma) Ry(beta_M) e_z, which is z_M when alpha = 0.
    """
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    local = np.array([[cg * cb, sg * cb, -sb], [-sg, cg, 0.0], [cg * sb, sg * sb, cb]])
    return local @ geometry.rotation_fixed.T
