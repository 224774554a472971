"""The terms of the equations of motion against independent forms (Fossen, Newton-Euler)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.errors import InputError
from bauv_cli.dynamics.matrices import (
    added_mass_matrix,
    coriolis_matrix_from_mass,
    damping_matrix,
    hydrodynamic_force,
    restoring_force,
    rigid_body_coriolis_force,
    rigid_body_mass_matrix,
)
from bauv_cli.dynamics.plant import build_plant, vehicle_derivatives, vehicle_forces
from bauv_cli.hull import mass_properties
from tests.dynamics_support import DRAG_NAMES, rotation
from tests.helpers import vehicle_with


def no_lift_no_drag(vehicle, **mass):
    """c_beta = 0, no S_fin (the paper's file has none) and every drag coefficient 0."""
    return vehicle_with(
        vehicle,
        mass={**mass},
        hydrodynamics={"c_beta": 0.0, "overrides": dict.fromkeys(DRAG_NAMES, 0.0)},
    )


def test_table_a3_terms_without_lift_are_fossens_added_mass_coriolis(vehicle) -> None:
    """Prestero's right-hand-side terms (Eq. 34 / Table A3) equal -C_A(nu) nu of Fossen."""
    plain = no_lift_no_drag(vehicle)
    coefficients = compute_coefficients(plain).values
    assert plain.hydrodynamics.S_fin is None
    m_a = added_mass_matrix(coefficients)
    np.testing.assert_array_equal(m_a, m_a.T)  # symmetric vehicle (Eq. 38's relations)
    rng = np.random.default_rng(3)
    for _ in range(200):
        nu = rng.uniform(-2.0, 2.0, 6)
        expected = -coriolis_matrix_from_mass(m_a, nu) @ nu
        np.testing.assert_allclose(hydrodynamic_force(coefficients, nu), expected, atol=1e-12)


def test_plant_coriolis_equals_kirchhoff_form_of_the_whole_mass_matrix(vehicle) -> None:
    """W = B at the CB and no lift or drag: the plant's forces are -C(M_RB + M_A)(nu) nu."""
    plain = no_lift_no_drag(vehicle, B=vehicle.mass.W, cg=list(vehicle.mass.cb))
    model = build_plant(plain)
    rng = np.random.default_rng(4)
    for _ in range(100):
        nu = rng.uniform(-2.0, 2.0, 6)
        eta = np.concatenate([rng.uniform(-5, 5, 2), [20.0], rng.uniform(-1.2, 1.2, 3)])
        expected = -coriolis_matrix_from_mass(model.mass_matrix, nu) @ nu
        np.testing.assert_allclose(vehicle_forces(model, eta, nu), expected, atol=1e-12)
        assert float(nu @ np.array(vehicle_forces(model, eta, nu))) == pytest.approx(0, abs=1e-12)


def test_rigid_body_coriolis_of_eq_33_is_newton_euler() -> None:
    """Eq. 33's velocity terms against the vector form m w x (v + w x r_g), w x I w + ..."""
    rng = np.random.default_rng(5)
    for _ in range(100):
        mass = rng.uniform(1.0, 10.0)
        r_g = rng.uniform(-0.1, 0.1, 3)
        inertia = rng.uniform(0.01, 0.5, 3)
        nu = rng.uniform(-2.0, 2.0, 6)
        v, w = nu[:3], nu[3:]
        linear = mass * (np.cross(w, v) + np.cross(w, np.cross(w, r_g)))
        angular = np.cross(w, inertia * w) + mass * np.cross(r_g, np.cross(w, v))
        expected = -np.concatenate([linear, angular])
        np.testing.assert_allclose(rigid_body_coriolis_force(mass, r_g, inertia, nu), expected, atol=1e-12)
        m_rb = rigid_body_mass_matrix(mass, r_g, inertia)
        np.testing.assert_allclose(-coriolis_matrix_from_mass(m_rb, nu) @ nu, expected, atol=1e-12)


def test_mass_matrix_is_eq_39(vehicle) -> None:
    model = build_plant(vehicle)
    c = compute_coefficients(vehicle).values
    props = mass_properties(vehicle)
    m, z_g = props.mass, props.r_g[2]
    assert (m, z_g) == pytest.approx((4.0, 0.05))
    i_xx, i_yy, i_zz = props.inertia
    expected = np.array(
        [
            [m - c["X_udot"], 0, 0, 0, z_g * m, 0],
            [0, m - c["Y_vdot"], 0, -z_g * m, 0, -c["Y_rdot"]],
            [0, 0, m - c["Z_wdot"], 0, -c["Z_qdot"], 0],
            [0, -z_g * m, 0, i_xx - c["K_pdot"], 0, 0],
            [z_g * m, 0, -c["M_wdot"], 0, i_yy - c["M_qdot"], 0],
            [0, -c["N_vdot"], 0, 0, 0, i_zz - c["N_rdot"]],
        ]
    )
    np.testing.assert_allclose(model.mass_matrix, expected, atol=1e-15)
    assert model.mass_matrix[0, 0] == pytest.approx(4.2239, abs=1e-4)  # m - X_udot, Table A2
    np.testing.assert_allclose(model.mass_matrix @ model.mass_inverse, np.eye(6), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(model.mass_matrix) > 0)


def test_inertia_estimate_moves_to_the_cb_with_the_parallel_axis_theorem(vehicle) -> None:
    props = mass_properties(vehicle)
    i_xx, i_yy, i_zz = props.inertia
    # the solid of revolution has I_yy = I_zz about its centroid; z_g = 0.05 m below the CB
    # adds m z_g^2 = 0.01 kg m^2 to I_xx and I_yy only
    assert i_yy - i_zz == pytest.approx(4.0 * 0.05**2, rel=1e-9)
    assert (i_xx, i_yy, i_zz) == pytest.approx((0.0161, 0.1251, 0.1151), abs=1e-4)
    given = vehicle_with(vehicle, mass={"inertia": [0.02, 0.2, 0.19]})
    assert build_plant(given).inertia == (0.02, 0.2, 0.19)


def test_drag_dissipates_and_d_of_eq_47_carries_the_fixed_sign(vehicle) -> None:
    c = compute_coefficients(vehicle).values
    rng = np.random.default_rng(6)
    for _ in range(50):
        nu = rng.uniform(-2.0, 2.0, 6)
        d = damping_matrix(c, nu)
        assert np.all(np.diag(d) >= 0.0)  # Fossen's D(nu) >= 0 on the left-hand side
        drag_only = {name: (c[name] if name in DRAG_NAMES else 0.0) for name in c}
        np.testing.assert_allclose(hydrodynamic_force(drag_only, nu), -d @ nu, atol=1e-12)
        assert float(nu @ (-d @ nu)) <= 0.0
    surge = hydrodynamic_force(drag_only, [1.0, 0, 0, 0, 0, 0])[0]
    assert surge == pytest.approx(c["X_uu"]) and surge < 0.0  # drag opposes forward motion


def fossen_g(w_, b_, r_g, r_b, phi, theta):
    """Fossen (2011) Eq. 4.6, typed out (left-hand-side g(eta))."""
    x_g, y_g, z_g = r_g
    x_b, y_b, z_b = r_b
    sf, cf, s, c = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return np.array(
        [
            (w_ - b_) * s,
            -(w_ - b_) * c * sf,
            -(w_ - b_) * c * cf,
            -(y_g * w_ - y_b * b_) * c * cf + (z_g * w_ - z_b * b_) * c * sf,
            (z_g * w_ - z_b * b_) * s + (x_g * w_ - x_b * b_) * c * cf,
            -(x_g * w_ - x_b * b_) * c * sf - (y_g * w_ - y_b * b_) * s,
        ]
    )


def paper_eq_49(w_, b_, r_g, r_b, phi, theta):
    """Eq. 49 as printed."""
    x_g, y_g, z_g = r_g
    x_b, y_b, z_b = r_b
    sf, cf, s, c = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return np.array(
        [
            (w_ - b_) * s,
            -(w_ - b_) * c * sf,
            -(w_ - b_) * c * cf,
            (z_g * w_ - z_b * b_) * c * sf + (y_g * w_ - y_b * b_) * c * cf,
            (z_g * w_ - z_b * b_) * s + (x_g * w_ - x_b * b_) * c * cf,
            (x_g * w_ - x_b * b_) * c * sf + (y_g * w_ - y_b * b_) * s,
        ]
    )


def test_restoring_forces_are_fossens_and_eq_49_for_the_papers_vehicle() -> None:
    rng = np.random.default_rng(8)
    for _ in range(50):
        phi, theta = rng.uniform(-1.5, 1.5, 2)
        r_g, r_b = rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.1, 0.1, 3)
        ours = restoring_force(39.24, 44.54, r_g, r_b, phi, theta)
        np.testing.assert_allclose(ours, -fossen_g(39.24, 44.54, r_g, r_b, phi, theta), atol=1e-12)
        # weight along earth +z, buoyancy along -z, rotated into the body frame (scipy)
        down = rotation(phi, theta, 0.3).T @ np.array([0.0, 0.0, 1.0])
        moment = np.cross(r_g, 39.24 * down) + np.cross(r_b, -44.54 * down)
        np.testing.assert_allclose(ours[3:], moment, atol=1e-12)
        paper = (0.0, 0.0, 0.05)
        np.testing.assert_allclose(
            restoring_force(39.24, 44.54, paper, (0, 0, 0), phi, theta),
            -paper_eq_49(39.24, 44.54, paper, (0, 0, 0), phi, theta),
            atol=1e-12,
        )
    # with y_g != 0 Eq. 49's K row has the opposite sign of the y_g term (a sign slip)
    off_axis = (0.0, 0.02, 0.0)
    k_ours = restoring_force(39.24, 39.24, off_axis, (0, 0, 0), 0.0, 0.0)[3]
    k_paper = -paper_eq_49(39.24, 39.24, off_axis, (0, 0, 0), 0.0, 0.0)[3]
    assert k_ours == pytest.approx(39.24 * 0.02) and k_paper == pytest.approx(-39.24 * 0.02)


def test_plant_equals_the_reference_terms_with_lift_and_drag(vehicle) -> None:
    """Deep water, paper vehicle (B > W, lift on): nu_dot = M^-1 (sum of reference terms)."""
    model = build_plant(vehicle)
    c = compute_coefficients(vehicle).values
    props = mass_properties(vehicle)
    rng = np.random.default_rng(9)
    for _ in range(50):
        eta = np.concatenate([rng.uniform(-5, 5, 2), [5.0], rng.uniform(-1.2, 1.2, 3)])
        nu, tau = rng.uniform(-1.5, 1.5, 6), rng.uniform(-2.0, 2.0, 6)
        total = (
            rigid_body_coriolis_force(props.mass, props.r_g, props.inertia, nu)
            + hydrodynamic_force(c, nu)
            + restoring_force(vehicle.mass.W, vehicle.mass.B, props.r_g, (0, 0, 0), *eta[3:5])
            + tau
        )
        expected = np.linalg.solve(model.mass_matrix, total)
        np.testing.assert_allclose(
            vehicle_derivatives(model, eta, nu, tau)[6:], expected, rtol=1e-12, atol=1e-12
        )


def test_build_plant_refuses_a_mass_matrix_that_is_not_positive_definite(vehicle) -> None:
    bad = vehicle_with(vehicle, hydrodynamics={"overrides": {"X_udot": 10.0}})
    with pytest.raises(InputError, match="not positive definite"):
        build_plant(bad)
