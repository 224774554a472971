"""3UCU-1S kinematics (Eqs. 13-19, 21-23): hand-checked poses, finite differences, mirror."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.flapping import DORSOVENTRAL, SIDEWAYS, beta_sign, mode_gamma
from bauv_cli.propulsion.mechanism import (
    check_regular,
    condition_number,
    dh,
    euler_rate_matrix,
    euler_rotation,
    limb_accelerations,
    limb_rates,
    mechanism_geometry,
    mechanism_pose,
    platform_angular_acceleration,
    platform_angular_velocity,
    platform_transform,
    twist_locked_axes,
)

DEG = math.pi / 180.0
R_A, R_B, MU, ELL = 0.05, 0.025, 0.13, 0.192


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _hand_lengths(beta_m: float, gamma: float = 0.0) -> np.ndarray:
    """Limb lengths worked in {O_F}: B_i = (0, 0, ell) + Rz(gamma) Ry(beta_M) B_i^M."""
    out = []
    for a_deg, b_deg in ((90, 90), (210, 198), (330, 342)):
        a = np.array([R_A * math.cos(a_deg * DEG), R_A * math.sin(a_deg * DEG), 0.0])
        b = np.array([R_B * math.cos(b_deg * DEG), R_B * math.sin(b_deg * DEG), 0.0])
        out.append(np.linalg.norm(np.array([0, 0, ELL]) + _rz(gamma) @ _ry(beta_m) @ b - a))
    return np.array(out)


@pytest.fixture(scope="module")
def geom(vehicle):
    return mechanism_geometry(vehicle)


def test_frames_of_eq16_and_eq19(geom):
    assert np.allclose(geom.origin_fixed, [-0.13, 0.0, 0.0], atol=1e-15)
    assert np.allclose(geom.pivot, [-0.322, 0.0, 0.0], atol=1e-15)
    # x_F = -y_b, y_F = +z_b, z_F = -x_b (pointing aft)
    assert np.allclose(geom.rotation_fixed, [[0, 0, -1], [-1, 0, 0], [0, 1, 0]], atol=1e-15)
    # A_1 sits on y_F, i.e. below the axis; A_2 to starboard and up, A_3 to port and up
    assert np.allclose(geom.joints_base[0], [-0.13, 0.0, 0.05], atol=1e-15)
    assert geom.joints_base[1, 1] > 0 > geom.joints_base[2, 1]
    assert geom.joints_base[1, 2] == pytest.approx(-0.025)


def test_dh_and_euler_are_the_textbook_products():
    th, d, eps, al = 0.3, 0.2, 0.1, -0.7
    rot_z = np.eye(4)
    rot_z[:3, :3] = _rz(th)
    tz, tx = np.eye(4), np.eye(4)
    tz[2, 3], tx[0, 3] = d, eps
    rot_x = np.eye(4)
    rot_x[:3, :3] = _rx(al)
    assert np.allclose(dh(th, d, eps, al), rot_z @ tz @ tx @ rot_x, atol=1e-15)
    a, b, g = 0.1, -0.4, 1.2
    assert np.allclose(euler_rotation(a, b, g), _rz(g) @ _ry(b) @ _rx(a), atol=1e-15)
    t = platform_transform(a, b, g, ELL)
    assert np.allclose(t[:3, 3], [0, 0, ELL]) and np.allclose(t[:3, :3], _rz(g) @ _ry(b) @ _rx(a))


def test_rest_lengths(geom):
    pose = mechanism_pose(geom, 0.0, 0.0, 0.0)
    assert pose.lengths[0] == pytest.approx(math.hypot(0.025, 0.192), abs=1e-12)  # 0.19362
    assert np.allclose(pose.lengths, _hand_lengths(0.0), atol=1e-12)
    assert np.allclose(pose.lengths, [0.19362, 0.19376, 0.19376], atol=1e-5)


@pytest.mark.parametrize("beta_m", [-30.0, -12.0, 7.0, 30.0])
@pytest.mark.parametrize("gamma", [0.0, 90.0, 33.0])
def test_lengths_match_hand_geometry(geom, beta_m, gamma):
    pose = mechanism_pose(geom, 0.0, beta_m * DEG, gamma * DEG)
    assert np.allclose(pose.lengths, _hand_lengths(beta_m * DEG, gamma * DEG), atol=1e-12)
    assert np.allclose(np.linalg.norm(pose.directions, axis=1), 1.0)


def test_sideways_limb1_constant_and_limbs_2_3_move_12_mm(geom):
    rest = mechanism_pose(geom, 0.0, 0.0, 0.0).lengths
    for beta in np.linspace(-30, 30, 13) * DEG:
        d = mechanism_pose(geom, 0.0, beta, 0.0).lengths
        assert d[0] == pytest.approx(rest[0], abs=1e-14)
    d30 = mechanism_pose(geom, 0.0, 30 * DEG, 0.0).lengths - rest
    assert 0.011 < d30[1] < 0.0125 and -0.0125 < d30[2] < -0.011  # +12.1 / -11.4 mm


def test_sign_convention_of_table3(geom):
    """With Eqs. 13-19 kept literally, +beta_M is port sideways but bottom dorsoventrally."""
    side = mechanism_pose(geom, 0.0, 30 * DEG, mode_gamma(SIDEWAYS)).rotation[:, 2]
    assert np.allclose(side, [-math.cos(30 * DEG), -0.5, 0.0], atol=1e-12)  # y < 0: port
    dorso = mechanism_pose(geom, 0.0, 30 * DEG, mode_gamma(DORSOVENTRAL)).rotation[:, 2]
    assert np.allclose(dorso, [-math.cos(30 * DEG), 0.0, 0.5], atol=1e-12)  # z > 0: bottom
    # beta_M = beta_sign * beta: positive beta is starboard (+y_b) and bottom (+z_b)
    e = mechanism_pose(geom, 0.0, beta_sign(SIDEWAYS) * 30 * DEG, 0.0).rotation[:, 2]
    assert e[1] == pytest.approx(0.5)
    e = mechanism_pose(geom, 0.0, beta_sign(DORSOVENTRAL) * 30 * DEG, math.pi / 2).rotation[:, 2]
    assert e[2] == pytest.approx(0.5)


@pytest.mark.parametrize("gamma", [0.0, 90.0])
def test_limb_speed_at_2_hz_full_range(geom, gamma):
    omega_f = 4 * math.pi
    amp = 30 * DEG
    peak = np.zeros(3)
    for t in np.linspace(0, 0.5, 2001):
        ang = np.array([0.0, amp * math.sin(omega_f * t), gamma * DEG])
        rates = np.array([0.0, amp * omega_f * math.cos(omega_f * t), 0.0])
        pose = mechanism_pose(geom, *ang)
        speed = limb_rates(pose, platform_angular_velocity(geom, ang, rates))
        peak = np.maximum(peak, np.abs(speed))
    assert peak[0] < 1e-12
    assert peak[1] == pytest.approx(0.155, abs=0.006) and peak[2] == pytest.approx(0.155, abs=0.006)


def _trajectory(q0, qd, qdd, t):
    return q0 + qd * t + 0.5 * qdd * t * t, qd + qdd * t


@pytest.mark.parametrize("seed", range(6))
def test_rates_and_accelerations_match_finite_differences(geom, seed):
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(-0.5, 0.5, 3) + np.array([0, 0, rng.choice([0.0, math.pi / 2])])
    qd = rng.uniform(-8, 8, 3)
    qdd = rng.uniform(-200, 200, 3)
    h = 1e-5

    def lengths(t):
        q, _ = _trajectory(q0, qd, qdd, t)
        return mechanism_pose(geom, *q).lengths

    def rotation(t):
        q, _ = _trajectory(q0, qd, qdd, t)
        return mechanism_pose(geom, *q).rotation

    pose = mechanism_pose(geom, *q0)
    omega = platform_angular_velocity(geom, q0, qd)
    omega_dot = platform_angular_acceleration(geom, q0, qd, qdd)
    # omega from the rotation: R_dot R^T = skew(omega)
    r_dot = (rotation(h) - rotation(-h)) / (2 * h)
    skew = r_dot @ pose.rotation.T
    assert np.allclose([skew[2, 1], skew[0, 2], skew[1, 0]], omega, rtol=1e-6, atol=1e-6)
    # omega_dot from finite differences of omega along the trajectory
    w_p = platform_angular_velocity(geom, *_trajectory(q0, qd, qdd, h))
    w_m = platform_angular_velocity(geom, *_trajectory(q0, qd, qdd, -h))
    assert np.allclose((w_p - w_m) / (2 * h), omega_dot, rtol=1e-6, atol=1e-5)
    d_p, d_m = lengths(h), lengths(-h)
    assert np.allclose(limb_rates(pose, omega), (d_p - d_m) / (2 * h), rtol=1e-7, atol=1e-9)
    h2 = 1e-4
    dd = (lengths(h2) - 2 * lengths(0.0) + lengths(-h2)) / h2**2
    assert np.allclose(limb_accelerations(pose, omega, omega_dot), dd, rtol=1e-4, atol=2e-4)


def test_mirror_symmetry_swaps_limbs_2_and_3(geom):
    """(alpha, beta_M, gamma) and (alpha, -beta_M, -gamma) mirror about the x-z plane."""
    s = np.diag([1.0, -1.0, 1.0])
    swap = [0, 2, 1]
    rng = np.random.default_rng(7)
    for _ in range(10):
        a, b, g = rng.uniform(-0.5, 0.5, 3)
        p, m = mechanism_pose(geom, a, b, g), mechanism_pose(geom, a, -b, -g)
        assert np.allclose(m.lengths, p.lengths[swap], atol=1e-14)
        assert np.allclose(m.joints_platform, p.joints_platform[swap] @ s, atol=1e-14)
        assert np.allclose(m.directions, p.directions[swap] @ s, atol=1e-14)
        # r x n is a pseudo-vector: it mirrors as -S (r x n)
        assert np.allclose(m.jacobian, -p.jacobian[swap] @ s, atol=1e-14)
        w = rng.normal(size=3)
        assert np.allclose(limb_rates(m, -s @ w), limb_rates(p, w)[swap], atol=1e-14)


def test_euler_rate_matrix_is_regular_in_both_modes():
    for gamma in (0.0, math.pi / 2):
        for beta in np.linspace(-30, 30, 7) * DEG:
            e = euler_rate_matrix(beta, gamma)
            assert np.linalg.det(e) == pytest.approx(math.cos(beta))
            assert e[:, 0] @ e[:, 1] == pytest.approx(0.0, abs=1e-15)  # u_x perpendicular to u_y


def test_spherical_jacobian_is_singular_at_the_sideways_rest_pose(geom):
    """Any pose symmetric about the x-z plane maps 2 antisymmetric rotations to 1 limb motion."""
    rest = mechanism_pose(geom, 0.0, 0.0, 0.0)
    assert condition_number(rest.jacobian) > 1e12
    with pytest.raises(SimulationError, match="singular pose"):
        check_regular(rest.jacobian, rest, "limb Jacobian")
    # far from singular in dorsoventral mode, badly conditioned everywhere sideways
    dorso = mechanism_pose(geom, 0.0, 0.0, math.pi / 2)
    assert check_regular(dorso.jacobian, dorso, "limb Jacobian") < 5.0
    side = mechanism_pose(geom, 0.0, 30 * DEG, 0.0)
    assert 150.0 < condition_number(side.jacobian) < 250.0


def test_twist_locked_axes(geom):
    rng = np.random.default_rng(3)
    for _ in range(5):
        a, b, g = rng.uniform(-0.6, 0.6, 3)
        axes = twist_locked_axes(geom, b, g)
        pose = mechanism_pose(geom, a, b, g)
        e = geom.rotation_fixed @ euler_rate_matrix(b, g)
        assert np.allclose(axes @ axes.T, np.eye(3), atol=1e-14)
        assert np.allclose(axes[0], pose.rotation[:, 0], atol=1e-14)  # u_x = x_M
        assert np.allclose(axes[:2].T, e[:, :2], atol=1e-14)
        assert np.allclose(axes[2], np.cross(axes[0], axes[1]), atol=1e-14)
        assert np.allclose(
            twist_locked_axes(geom, b, g)[2], mechanism_pose(geom, 0.0, b, g).rotation[:, 2], atol=1e-14
        )
