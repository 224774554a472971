"""Transmission through the mechanism (Eqs. 20-27): limb forces, restrictive limb, wrench."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.mechanism import (
    mechanism_geometry,
    mechanism_pose,
    twist_locked_axes,
)
from bauv_cli.propulsion.transmission import (
    CARDAN,
    SPHERICAL,
    inverse_dynamics,
    joint_couple,
    limb_forces_cardan,
    limb_forces_spherical,
    loads_from_limb_forces,
    moving_body_from_parameters,
    restrictive_force,
    vehicle_wrench,
)
from tests.mechanism_helpers import expected_wrench

DEG = math.pi / 180.0
S = np.diag([1.0, -1.0, 1.0])  # mirror about the x-z plane
SWAP = [0, 2, 1]


@pytest.fixture(scope="module")
def geom(vehicle):
    return mechanism_geometry(vehicle)


FIN = (0.3, 0.06, (3e-4, 5e-4, 1.5e-4), 0.05)  # deliberately unequal inertias, heavy rods


@pytest.fixture(scope="module")
def body(geom):
    m, c, inertia, rod = FIN
    return moving_body_from_parameters(m, c, inertia, rod, geom.joints_platform)


def test_moving_assembly_by_hand(geom):
    """Platform + fin with c along z_M plus three point masses at the B_i (z = 0 in {O_M})."""
    m, c, (ixx, iyy, izz), rod = FIN
    body = moving_body_from_parameters(m, c, (ixx, iyy, izz), rod, geom.joints_platform)
    b = np.array([[math.cos(a), math.sin(a)] for a in np.radians([90, 198, 342])]) * 0.025
    sx, sy, sxy = (b[:, 0] ** 2).sum(), (b[:, 1] ** 2).sum(), (b[:, 0] * b[:, 1]).sum()
    assert body.mass == pytest.approx(m + 3 * rod)
    first_moment = np.array([rod * b[:, 0].sum(), rod * b[:, 1].sum(), m * c])
    assert np.allclose(body.com, first_moment / body.mass)
    expected = np.array(
        [
            [ixx + m * c * c + rod * sy, -rod * sxy, 0.0],
            [-rod * sxy, iyy + m * c * c + rod * sx, 0.0],
            [0.0, 0.0, izz + rod * (sx + sy)],
        ]
    )
    assert np.allclose(body.inertia_pivot, expected, rtol=1e-12, atol=1e-15)
    with pytest.raises(ValueError, match="joint positions"):
        moving_body_from_parameters(m, c, (ixx, iyy, izz), rod)


def _random_case(geom, rng, gamma):
    ang = np.array([rng.uniform(-0.2, 0.2), rng.uniform(-0.55, 0.55), gamma + rng.uniform(-0.3, 0.3)])
    pose = mechanism_pose(geom, *ang)
    omega = rng.normal(scale=5.0, size=3)
    omega_dot = rng.normal(scale=100.0, size=3)
    f_fin = rng.normal(scale=3.0, size=3)
    m_fin = rng.normal(scale=0.5, size=3)
    return ang, pose, omega, omega_dot, f_fin, m_fin


@pytest.mark.parametrize("joint", [CARDAN, SPHERICAL])
@pytest.mark.parametrize("seed", range(12))
def test_wrench_equals_fin_load_minus_inertial_reaction(geom, body, joint, seed):
    rng = np.random.default_rng(seed)
    # the spherical joint is regular only away from the sideways poses: use dorsoventral
    gamma = math.pi / 2 if joint == SPHERICAL or seed % 2 else 0.0
    ang, pose, omega, omega_dot, f_fin, m_fin = _random_case(geom, rng, gamma)
    axes = twist_locked_axes(geom, ang[1], ang[2])
    loads = inverse_dynamics(body, pose, geom.pivot, omega, omega_dot, f_fin, m_fin, joint=joint, axes=axes)
    expected = expected_wrench(*FIN, pose, geom.pivot, omega, omega_dot, f_fin, m_fin)
    scale = 1.0 + np.abs(expected).max()
    assert np.allclose(loads.wrench, expected, rtol=0.0, atol=1e-9 * scale)
    if joint == SPHERICAL:
        assert np.allclose(loads.joint_couple, 0.0, atol=1e-9 * scale)
    else:  # the twist-locked joint's couple acts along c only
        assert np.allclose(axes[:2] @ loads.joint_couple, 0.0, atol=1e-9 * scale)


def test_cardan_forces_are_the_minimum_norm_solution(geom):
    rng = np.random.default_rng(11)
    for gamma in (0.0, math.pi / 2):
        pose = mechanism_pose(geom, 0.05, 0.3, gamma)
        axes = twist_locked_axes(geom, 0.3, gamma)
        moment = rng.normal(size=3)
        forces, couple = limb_forces_cardan(pose, axes, moment)
        g = axes[:2] @ pose.jacobian.T
        assert np.allclose(g @ forces, axes[:2] @ moment, atol=1e-12)
        null = np.cross(g[0], g[1])  # forces that load only the twist lock
        assert abs(forces @ null) < 1e-9 * np.linalg.norm(forces) * np.linalg.norm(null)
        assert np.allclose(pose.jacobian.T @ forces + couple, moment, atol=1e-12)


def test_hand_load_at_sideways_rest(geom):
    """1 N sideways on the trailing edge, 0.16 m aft of the pivot, fin at rest."""
    body = moving_body_from_parameters(0.1, 0.05, (2e-4, 2e-4, 1e-4), 0.02, geom.joints_platform)
    pose = mechanism_pose(geom, 0.0, 0.0, 0.0)
    axes = twist_locked_axes(geom, 0.0, 0.0)
    f_fin = np.array([0.0, 1.0, 0.0])
    m_fin = np.cross(0.16 * pose.rotation[:, 2], f_fin)  # (0, 0, -0.16) N m
    assert np.allclose(m_fin, [0.0, 0.0, -0.16])
    zero = np.zeros(3)
    loads = inverse_dynamics(body, pose, geom.pivot, zero, zero, f_fin, m_fin, axes=axes)
    # static: the vehicle feels the fin load itself, transported to the CB
    assert np.allclose(loads.wrench, [0.0, 1.0, 0.0, 0.0, 0.0, -0.322 - 0.16], atol=1e-12)
    # limbs 2 and 3 balance the yaw moment 0.16 N m with equal and opposite forces; limb 1,
    # on the flapping axis, carries nothing; the lever arm (r x n) . z_b is worked by hand
    r2 = geom.joints_platform[1] @ geom.rotation_fixed.T
    a2 = geom.joints_base[1]
    b2 = geom.pivot + r2
    n2 = (b2 - a2) / np.linalg.norm(b2 - a2)
    lever = np.cross(r2, n2)[2]
    assert lever == pytest.approx(0.023560, abs=1e-6)
    assert np.allclose(loads.limb_forces, [0.0, 0.16 / (2 * lever), -0.16 / (2 * lever)])
    assert loads.limb_forces[1] == pytest.approx(3.3956, abs=1e-4)
    # the twist that the limbs cannot resist sideways goes to the twist lock (5.7 % of it)
    assert loads.joint_couple[0] == pytest.approx(-0.16 * np.cross(r2, n2)[0] / lever, rel=1e-9)
    # the restrictive limb takes the force: F_R = -F_fin - sum F_i n_i
    assert np.allclose(loads.restrictive_force, -f_fin - loads.limb_forces @ pose.directions, atol=1e-14)


def test_spherical_joint_is_singular_sideways(geom):
    pose = mechanism_pose(geom, 0.0, 0.0, 0.0)
    with pytest.raises(SimulationError, match="singular pose"):
        limb_forces_spherical(pose, np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="axes"):
        inverse_dynamics(
            moving_body_from_parameters(0.1, 0.05, (1e-4, 1e-4, 1e-4), 0.0),
            pose,
            geom.pivot,
            *(np.zeros(3),) * 4,
        )


@pytest.mark.parametrize("joint", [CARDAN, SPHERICAL])
def test_mirrored_pose_mirrors_limb_forces_and_wrench(geom, body, joint):
    rng = np.random.default_rng(5)
    for _ in range(6):
        gamma = math.pi / 2 if joint == SPHERICAL else rng.choice([0.0, math.pi / 2])
        ang, pose, omega, omega_dot, f_fin, m_fin = _random_case(geom, rng, gamma)
        mir = np.array([ang[0], -ang[1], -ang[2]])
        pose_m = mechanism_pose(geom, *mir)
        # polar vectors mirror as S v, angular (pseudo) vectors as -S v
        w_m, wd_m, f_m, m_m = -S @ omega, -S @ omega_dot, S @ f_fin, -S @ m_fin
        loads = inverse_dynamics(
            body,
            pose,
            geom.pivot,
            omega,
            omega_dot,
            f_fin,
            m_fin,
            joint=joint,
            axes=twist_locked_axes(geom, ang[1], ang[2]),
        )
        loads_m = inverse_dynamics(
            body,
            pose_m,
            geom.pivot,
            w_m,
            wd_m,
            f_m,
            m_m,
            joint=joint,
            axes=twist_locked_axes(geom, mir[1], mir[2]),
        )
        scale = 1.0 + np.abs(loads.limb_forces).max()
        assert np.allclose(loads_m.limb_forces, loads.limb_forces[SWAP], atol=1e-9 * scale)
        mirrored = np.concatenate((S @ loads.wrench[:3], -S @ loads.wrench[3:]))
        assert np.allclose(loads_m.wrench, mirrored, atol=1e-9 * scale)


def test_bad_moving_part_parameters_raise():
    with pytest.raises(ValueError, match="moving part"):
        moving_body_from_parameters(-0.1, 0.05, (1e-4, 1e-4, 1e-4), 0.0)
    with pytest.raises(ValueError, match="moving part"):
        moving_body_from_parameters(0.1, math.nan, (1e-4, 1e-4, 1e-4), 0.0)


def test_plain_float_loads_match_the_numpy_helpers(geom, body):
    rng = np.random.default_rng(21)
    for _ in range(5):
        _, pose, omega, omega_dot, f_fin, m_fin = _random_case(geom, rng, 0.0)
        forces = rng.normal(scale=20.0, size=3)
        loads = loads_from_limb_forces(body, pose, geom.pivot, omega, omega_dot, f_fin, m_fin, forces)
        f_r = restrictive_force(body, pose, omega, omega_dot, f_fin, forces)
        couple = joint_couple(body, pose, omega, omega_dot, m_fin, forces)
        assert np.allclose(loads.restrictive_force, f_r, rtol=1e-12, atol=1e-12)
        assert np.allclose(loads.joint_couple, couple, rtol=1e-12, atol=1e-12)
        assert np.allclose(loads.wrench, vehicle_wrench(pose, geom.pivot, forces, f_r, couple), atol=1e-12)
