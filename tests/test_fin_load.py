"""Caudal-fin load (Lighthill LAEBT): closed forms, invariants and recoil signs.

Every expected value is derived by hand in the comments (docs/model.md, "Propulsion:
caudal-fin load", has the general formulas); none is computed with the code under test.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy.integrate import quad
from scipy.special import j0, j1

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.fin_load import (
    CaudalFinLoad,
    FinLoadModel,
    caudal_fin_load,
    fin_added_mass_matrix,
    fin_load_model,
    fin_load_terms,
    mean_captive_side_force,
    mean_captive_thrust,
    mean_towed_force,
)
from tests.helpers import vehicle_with

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])
REST = np.zeros(6)

#: (axis a of the flapping rotation, fin axis e at beta = 0) of the two swimming modes.
#: Sideways: a = -z_b, so beta > 0 moves the trailing edge to starboard (+y_b).
#: Dorsoventral: the plate rotated 90 deg about e: a = +y_b, beta > 0 moves it down (+z_b).
MODES = {"sideways": (-Z, -X), "dorsoventral": (Y, -X)}


def rotate(axis: np.ndarray, angle: float, v: np.ndarray) -> np.ndarray:
    """Rodrigues' rotation of v about the unit axis by angle (test-side kinematics)."""
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + axis * np.dot(axis, v) * (1.0 - c)


def fin_pose(mode: str, beta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(e, n, a) for a fin at angle beta: e = R(a, beta) e0, n = a x e = de/dbeta, s = a."""
    a, e0 = MODES[mode]
    e = rotate(a, beta, e0)
    return e, np.cross(a, e), a


def model(m_v: float = 2.0, length: float = 0.3, pivot=(-0.3, 0.0, 0.0), **kw) -> FinLoadModel:
    return FinLoadModel(virtual_mass=m_v, length=length, pivot=pivot, **kw)


def flapping(amplitude, bias, omega, phase=0.0):
    def state(t):
        th = omega * t + phase
        return (
            amplitude * math.sin(th) + bias,
            amplitude * omega * math.cos(th),
            -amplitude * omega**2 * math.sin(th),
        )

    return state


def cycle_mean(fun, period: float, periods: int = 3, samples: int = 3000) -> np.ndarray:
    """Rectangle rule over whole periods: spectrally accurate for smooth periodic integrands."""
    ts = np.arange(periods * samples) * (period / samples)
    return np.mean([fun(t) for t in ts], axis=0)


# -- construction from the vehicle -----------------------------------------------------------


def test_model_from_vehicle(vehicle):
    plain = {"span": None, "root": 0.0, "crossflow_drag_coefficient": 0.0}
    fm = fin_load_model(vehicle_with(vehicle, fin={**plain, "beta_c": 1.0, "length": 0.16}))
    # m_v = (pi/4) rho s^2 beta_c with s = 2 hf = 0.278 m, rho = 1030, beta_c = 1:
    # 0.785398 * 1030 * 0.077284 = 62.5197 kg/m
    assert fm.virtual_mass == pytest.approx(62.5197, rel=1e-5)
    assert fm.length == pytest.approx(0.160)
    assert fm.pivot == pytest.approx((-0.322, 0.0, 0.0))
    assert fm.root == 0.0 and fm.drag_per_length == 0.0
    wide = fin_load_model(vehicle_with(vehicle, fin={**plain, "span": 0.2, "beta_c": 0.5}))
    assert wide.virtual_mass == pytest.approx(0.25 * math.pi * 1030 * 0.04 * 0.5)
    drag = fin_load_model(vehicle_with(vehicle, fin=plain), crossflow_drag_coefficient=1.2)
    assert drag.drag_per_length == pytest.approx(0.5 * 1030 * 1.2 * 0.278)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"m_v": 0.0},
        {"m_v": -1.0},
        {"length": 0.0},
        {"m_v": math.nan},
        {"root": 0.3},
        {"root": -0.1},
        {"drag_per_length": -1.0},
        {"pivot": (0.0, math.inf, 0.0)},
    ],
)
def test_bad_model_parameters_are_refused(kwargs):
    with pytest.raises(ValueError, match="FinLoadModel"):
        model(**kwargs)


def test_bad_inputs_are_refused(vehicle):
    fm = model()
    e, n, _ = fin_pose("sideways", 0.2)
    with pytest.raises(ValueError, match="orthonormal"):
        caudal_fin_load(fm, e, e, Z, Z, REST)
    with pytest.raises(ValueError, match="orthonormal"):
        caudal_fin_load(fm, 2.0 * e, n, Z, Z, REST)
    with pytest.raises(ValueError, match="orthonormal"):
        caudal_fin_load(fm, np.full(3, math.nan), n, Z, Z, REST)
    with pytest.raises(ValueError, match="nu"):
        caudal_fin_load(fm, e, n, Z, Z, np.zeros(5))
    with pytest.raises(SimulationError, match="not finite"):
        caudal_fin_load(fm, e, n, Z, Z, np.array([math.nan, 0, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match="crossflow_drag_coefficient"):
        fin_load_model(vehicle, crossflow_drag_coefficient=-0.1)
    with pytest.raises(ValueError, match="frequency"):
        mean_captive_thrust(fm, 0.5, 0.0, -1.0)


# -- captive fin at rest ---------------------------------------------------------------------


@pytest.mark.parametrize("amplitude", [0.1, 0.5, 1.0, 2.0])
def test_bessel_identity(amplitude):
    # Derivation: d/dth sin(A sin th) = A cos th cos(A sin th), so integrating by parts
    # <cos^2 th cos(A sin th)> = (1/A) <sin th sin(A sin th)> = J1(A)/A, because
    # sin(A sin th) = 2 sum_k J_{2k+1}(A) sin((2k+1) th).
    th = np.arange(4096) * (2.0 * math.pi / 4096)
    mean = np.mean(np.cos(th) ** 2 * np.cos(amplitude * np.sin(th)))
    assert mean == pytest.approx(j1(amplitude) / amplitude, rel=1e-12)


def test_mean_captive_thrust_hand_value():
    # m_v = 1, L = 1, A = pi/6, f = 1 Hz: (1/2) A (2 pi)^2 J1(A), with J1 from its power
    # series sum_k (-1)^k (A/2)^(2k+1) / (k! (k+1)!) (independent of scipy): 0.25292957
    a = math.pi / 6.0
    j1_series = sum(
        (-1) ** k * (a / 2.0) ** (2 * k + 1) / (math.factorial(k) * math.factorial(k + 1)) for k in range(12)
    )
    assert j1_series == pytest.approx(0.25292957, abs=1e-8)
    fm = model(m_v=1.0, length=1.0)
    assert mean_captive_thrust(fm, a, 0.0, 1.0) == pytest.approx(
        0.5 * a * (2.0 * math.pi) ** 2 * j1_series, rel=1e-12
    )
    assert mean_captive_side_force(fm, a, 0.0, 1.0) == 0.0


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize(
    ("amplitude_deg", "bias_deg", "phase", "frequency"),
    [
        (30.0, 0.0, 0.0, 2.0),  # Table 3 case 1 (full range)
        (15.0, 15.0, -0.5 * math.pi, 3.5),  # case 2 (center to starboard / bottom)
        (15.0, -15.0, 0.5 * math.pi, 3.5),  # case 3 (center to port / top)
        (40.0, 25.0, 0.3, 1.0),
    ],
)
def test_captive_cycle_mean_matches_closed_form(mode, amplitude_deg, bias_deg, phase, frequency):
    # At rest the TE terms give -(1/2) m_v L^2 beta_dot^2 e (u = 0, w_TE = L beta_dot) and the
    # added-mass reaction has zero mean. With e = (-cos b, sin b) in the flapping plane,
    # <beta_dot^2 cos beta> = A^2 w^2 cos b J1(A)/A and <beta_dot^2 sin beta> = the same with
    # sin b (the odd parts vanish), so the mean thrust along +x is (m L^2/2) A w^2 J1(A) cos b
    # and the mean force along the TE-deflection direction is -(m L^2/2) A w^2 J1(A) sin b.
    fm = model(m_v=3.0, length=0.25, pivot=(-0.3, 0.01, -0.02))
    amplitude, bias = math.radians(amplitude_deg), math.radians(bias_deg)
    omega = 2.0 * math.pi * frequency
    beta_of = flapping(amplitude, bias, omega, phase)

    def force(t):
        beta, rate, acc = beta_of(t)
        e, n, a = fin_pose(mode, beta)
        return caudal_fin_load(fm, e, n, rate * a, acc * a, REST)[0]

    mean = cycle_mean(force, 2.0 * math.pi / omega)
    scale = 0.5 * 3.0 * 0.25**2 * amplitude * omega**2 * j1(amplitude)
    side = Y if mode == "sideways" else Z
    assert mean @ X == pytest.approx(scale * math.cos(bias), rel=1e-9)
    assert mean @ side == pytest.approx(-scale * math.sin(bias), rel=1e-9, abs=1e-12 * scale)
    assert abs(mean @ np.cross(X, side)) < 1e-12 * scale
    assert mean_captive_thrust(fm, amplitude, bias, frequency) == pytest.approx(
        scale * math.cos(bias), rel=1e-12
    )
    assert mean_captive_side_force(fm, amplitude, bias, frequency) == pytest.approx(
        -scale * math.sin(bias), rel=1e-12, abs=1e-15
    )


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize("root", [0.0, 0.1])
def test_captive_instantaneous_closed_form(mode, root):
    # Rigid plate pitching about its end at rest: w(sigma) = sigma beta_dot, u = 0, and with
    # I1 = (L^2 - a^2)/2, I2 = (L^3 - a^3)/3 (a = root): P = m I1 beta_dot n,
    # dP/dt = m I1 (beta_ddot n + beta_dot^2 s x n) = m I1 (beta_ddot n - beta_dot^2 e);
    # H = m I2 beta_dot s, dH/dt = m I2 beta_ddot s (Omega || s); TE: -(1/2) m L^2 beta_dot^2 e,
    # no moment. For a = 0 the centripetal part cancels the TE suction: F = -m (L^2/2) beta_ddot n.
    m_v, length = 4.0, 0.2
    fm = model(m_v=m_v, length=length, root=root)
    i1 = (length**2 - root**2) / 2.0
    i2 = (length**3 - root**3) / 3.0
    beta_of = flapping(0.5, 0.1, 2.0 * math.pi * 1.5)
    for t in (0.0, 0.05, 0.13, 0.29):
        beta, rate, acc = beta_of(t)
        e, n, s = fin_pose(mode, beta)
        parts = fin_load_terms(fm, e, n, rate * s, acc * s, REST)
        force, moment = caudal_fin_load(fm, e, n, rate * s, acc * s, REST)
        np.testing.assert_allclose(
            parts.added_mass_force, -m_v * i1 * (acc * n - rate**2 * e), rtol=1e-12, atol=1e-12
        )
        np.testing.assert_allclose(
            parts.trailing_edge_force, -0.5 * m_v * length**2 * rate**2 * e, atol=1e-12
        )
        np.testing.assert_allclose(force, -m_v * i1 * acc * n - 0.5 * m_v * root**2 * rate**2 * e, atol=1e-12)
        np.testing.assert_allclose(moment, -m_v * i2 * acc * s, atol=1e-12)
        np.testing.assert_allclose(parts.trailing_edge_moment, 0.0, atol=1e-15)


def test_added_mass_reaction_has_zero_cycle_mean():
    fm = model(m_v=2.0, length=0.3)
    omega = 2.0 * math.pi * 2.0
    beta_of = flapping(0.5, 0.2, omega)

    def parts(t):
        beta, rate, acc = beta_of(t)
        e, n, a = fin_pose("sideways", beta)
        p = fin_load_terms(fm, e, n, rate * a, acc * a, REST)
        return np.concatenate((p.added_mass_force, p.added_mass_moment))

    peak = 2.0 * 0.3**2 / 2.0 * 0.5 * omega**2  # m I1 A omega^2, the beta_ddot amplitude
    np.testing.assert_allclose(cycle_mean(parts, 1.0 / 2.0), 0.0, atol=1e-12 * peak)


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize(
    ("amplitude_deg", "bias_deg", "phase", "frequency", "speed"),
    [
        (30.0, 0.0, 0.0, 2.0, 0.55),
        (15.0, 15.0, -0.5 * math.pi, 3.5, 0.55),
        (15.0, -15.0, 0.5 * math.pi, 3.5, 0.3),
        (40.0, 25.0, 0.3, 1.0, 1.2),
    ],
)
def test_towed_flapping_cycle_mean_matches_closed_form(
    mode, amplitude_deg, bias_deg, phase, frequency, speed
):
    # Towed at U: V_O = U x, w(sigma) = U sin(beta) + sigma beta_dot, u = -U cos(beta). The
    # added-mass reaction averages to zero; in the TE terms every U L beta_dot cross term is an
    # exact time derivative (e.g. beta_dot sin(beta) cos(beta)), so
    #   <F_x> = (m L^2/2) <beta_dot^2 cos beta> - (m U^2/2) <sin^2 beta cos beta>,
    #   <F_d> = -(m L^2/2) <beta_dot^2 sin beta> - m U^2 <sin beta - (1/2) sin^3 beta>,
    # and with cos^3 x = (3 cos x + cos 3x)/4, sin^3 x = (3 sin x - sin 3x)/4 and
    # <cos(k beta)> = J0(kA) cos(kb), <sin(k beta)> = J0(kA) sin(kb):
    #   <sin^2 beta cos beta> = (J0(A) cos b - J0(3A) cos 3b)/4,
    #   <sin beta - sin^3 beta / 2> = (5 J0(A) sin b + J0(3A) sin 3b)/8.
    # The moment about the pivot: -V_O x P and L e x (m w u n) have opposite means, so 0.
    m_v, length = 3.0, 0.25
    fm = model(m_v=m_v, length=length, pivot=(-0.3, 0.0, 0.0))
    amplitude, bias = math.radians(amplitude_deg), math.radians(bias_deg)
    omega = 2.0 * math.pi * frequency
    beta_of = flapping(amplitude, bias, omega, phase)
    nu = np.array([speed, 0.0, 0.0, 0.0, 0.0, 0.0])

    def load(t):
        beta, rate, acc = beta_of(t)
        e, n, a = fin_pose(mode, beta)
        return np.concatenate(caudal_fin_load(fm, e, n, rate * a, acc * a, nu))

    mean = cycle_mean(load, 2.0 * math.pi / omega)
    flap = 0.5 * m_v * length**2 * amplitude * omega**2 * j1(amplitude)
    ja, j3a = j0(amplitude), j0(3.0 * amplitude)
    thrust = flap * math.cos(bias) - m_v * speed**2 / 8 * (ja * math.cos(bias) - j3a * math.cos(3 * bias))
    side = -flap * math.sin(bias) - m_v * speed**2 / 8 * (5 * ja * math.sin(bias) + j3a * math.sin(3 * bias))
    side_axis = Y if mode == "sideways" else Z
    scale = abs(flap) + m_v * speed**2
    assert mean[:3] @ X == pytest.approx(thrust, rel=1e-9)
    assert mean[:3] @ side_axis == pytest.approx(side, rel=1e-9, abs=1e-12 * scale)
    np.testing.assert_allclose(mean[3:], 0.0, atol=1e-11 * scale)
    closed = mean_towed_force(fm, amplitude, bias, frequency, speed)
    assert closed == pytest.approx((thrust, side), rel=1e-12, abs=1e-15)


@settings(max_examples=40, deadline=None)
@given(hnp.arrays(np.float64, 6, elements=st.floats(-1.0, 1.0, allow_nan=False)))
def test_trailing_edge_terms_reduce_to_lighthills_planar_form(values):
    # In the plane of the motion (sideways mode, x-y plane), with e = (c, s), its rotation
    # R e = (-s, c) and the TE velocity V = (V_x, V_y), w = V . R e, u = V . e: since
    # u R e = (V . e) R e = R V - w R(R e) = R V + w e, the TE force m w u n - (1/2) m w^2 e
    # equals Lighthill's large-amplitude form m w R V + (1/2) m w^2 e
    # (P = m w dz/dt - (1/2) m w^2 dx/da, Q = -m w dx/dt + (1/2) m w^2 dz/da).
    m_v, length = 1.7, 0.2
    fm = model(m_v=m_v, length=length)
    beta = values[0] * 1.2
    e, n, a = fin_pose("sideways", beta)
    nu = np.array([values[1], values[2] * 0.5, 0.0, 0.0, 0.0, values[3] * 2.0])
    rate = values[4] * 5.0
    parts = fin_load_terms(fm, e, n, rate * a, values[5] * 50.0 * a, nu)
    omega = nu[3:] + rate * a
    v_te = nu[:3] + np.cross(nu[3:], fm.pivot) + length * np.cross(omega, e)
    r_e = np.array([-e[1], e[0], 0.0])
    r_v = np.array([-v_te[1], v_te[0], 0.0])
    w = v_te @ r_e
    np.testing.assert_allclose(
        parts.trailing_edge_force, m_v * w * r_v + 0.5 * m_v * w**2 * e, rtol=1e-12, atol=1e-13
    )


# -- towed fin ---------------------------------------------------------------------------------


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
def test_towed_aligned_fin_has_no_load(mode):
    fm = model(drag_per_length=5.0)
    e, n, a = fin_pose(mode, 0.0)
    force, moment = caudal_fin_load(fm, e, n, 0 * a, 0 * a, np.array([0.7, 0, 0, 0, 0, 0]))
    np.testing.assert_array_equal(force, 0.0)
    np.testing.assert_array_equal(moment, 0.0)


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize("beta", [0.05, 0.3, -0.4])
def test_towed_fixed_fin_angle_is_lighthill_steady_force(mode, beta):
    # Towed at U with the fin held at beta: w = U sin(beta) uniform, u = -U cos(beta), P constant
    # and Omega = 0, so only the TE terms act: F = m w u n - (1/2) m w^2 e
    #   thrust  F_x = -m U^2 sin^2 b cos b + (1/2) m U^2 sin^2 b cos b = -(1/2) m U^2 sin^2 b cos b
    #   side    F_d = -m U^2 sin b cos^2 b - (1/2) m U^2 sin^3 b   (along the TE deflection)
    # independent of L (slender-wing theory: the load sits where m_v jumps, at the pivot), and
    # the moment about the pivot is -V_O x P + L e x (m w u n) = 0.
    m_v, speed = 2.5, 0.8
    fm = model(m_v=m_v, length=0.4, pivot=(-0.3, 0.0, 0.05))
    e, n, a = fin_pose(mode, beta)
    force, moment = caudal_fin_load(fm, e, n, 0 * a, 0 * a, np.array([speed, 0, 0, 0, 0, 0]))
    side = Y if mode == "sideways" else Z
    sb, cb = math.sin(beta), math.cos(beta)
    assert force @ X == pytest.approx(-0.5 * m_v * speed**2 * sb**2 * cb, rel=1e-12)
    assert force @ side == pytest.approx(-m_v * speed**2 * (sb * cb**2 + 0.5 * sb**3), rel=1e-12)
    assert abs(force @ np.cross(X, side)) < 1e-14
    np.testing.assert_allclose(moment, 0.0, atol=1e-13)
    # a deflected trailing edge works like a rudder: the side force points away from it
    assert np.sign(force @ side) == -np.sign(beta)


def test_sway_recoil_is_damped():
    # Towed at U, fin aligned (e = -x, n = y), sway v: w = v, u = -U, so
    # F = -m U v y + (1/2) m v^2 x, and the moment about the pivot is
    # -V_O x P + L e x (m w u n) = -(U x)(m L v y) + L (-x) x (-m U v y) = 0.
    m_v, speed, sway = 2.0, 0.6, 0.05
    fm = model(m_v=m_v, length=0.3)
    e, n, a = fin_pose("sideways", 0.0)
    force, moment = caudal_fin_load(fm, e, n, 0 * a, 0 * a, np.array([speed, sway, 0, 0, 0, 0]))
    np.testing.assert_allclose(force, [0.5 * m_v * sway**2, -m_v * speed * sway, 0.0], atol=1e-14)
    np.testing.assert_allclose(moment, 0.0, atol=1e-14)
    assert force[1] * sway < 0.0  # resists the sway


def test_yaw_recoil_is_damped():
    # Towed at U, fin aligned, yaw rate r, pivot at x_P < 0: the fin point at sigma moves
    # sideways at r (x_P - sigma), so w0 = r x_P, w1 = -r, u = -U, steady. By hand:
    #   F_y = u m w_TE = m U r (L - x_P),
    #   M_O,z = -(V_O x P)_z + L u m w_TE (s_z = -1) = -U m r (L x_P - L^2/2) + L U m r (x_P - L)
    #         = -m U r L^2 / 2,
    #   N about the CB = M_O,z + x_P F_y = -m U r ((x_P - L/2)^2 + L^2/4) < 0.
    m_v, speed, rate, x_p, length = 2.0, 0.5, 0.3, -0.32, 0.16
    fm = model(m_v=m_v, length=length, pivot=(x_p, 0.0, 0.0))
    e, n, a = fin_pose("sideways", 0.0)
    force, moment = caudal_fin_load(fm, e, n, 0 * a, 0 * a, np.array([speed, 0, 0, 0, 0, rate]))
    assert force[1] == pytest.approx(m_v * speed * rate * (length - x_p), rel=1e-12)
    assert moment[2] == pytest.approx(-m_v * speed * rate * length**2 / 2.0, rel=1e-12)
    yaw_cb = moment[2] + x_p * force[1]
    expected = -m_v * speed * rate * ((x_p - length / 2.0) ** 2 + length**2 / 4.0)
    assert yaw_cb == pytest.approx(expected, rel=1e-12)
    assert yaw_cb * rate < 0.0  # resists the yaw rate


# -- resistive crossflow drag ------------------------------------------------------------------


def test_crossflow_drag_closed_form_and_zero_crossing():
    k, length = 3.0, 0.25
    fm = model(length=length, drag_per_length=k)
    e, n, s = fin_pose("sideways", 0.3)
    # at rest, steady rotation: w = sigma beta_dot, so
    # F = -k beta_dot|beta_dot| L^3/3 n, M = -k beta_dot|beta_dot| L^4/4 s
    rate = -2.0
    parts = fin_load_terms(fm, e, n, rate * s, 0 * s, REST)
    np.testing.assert_allclose(parts.resistive_force, k * 4.0 * length**3 / 3.0 * n, rtol=1e-12)
    np.testing.assert_allclose(parts.resistive_moment, k * 4.0 * length**4 / 4.0 * s, rtol=1e-12)
    # a sway velocity against the rotation makes w change sign along the fin; compare with
    # adaptive quadrature of -k |w| w over the plate
    nu = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    nu[:3] = 0.2 * n  # pivot moves along n at 0.2 m/s: w = 0.2 + rate sigma, zero at 0.1 m
    parts = fin_load_terms(fm, e, n, rate * s, 0 * s, nu)
    j0 = quad(lambda x: abs(0.2 + rate * x) * (0.2 + rate * x), 0, length, points=[0.1])[0]
    j1_ = quad(lambda x: x * abs(0.2 + rate * x) * (0.2 + rate * x), 0, length, points=[0.1])[0]
    np.testing.assert_allclose(parts.resistive_force, -k * j0 * n, rtol=1e-12)
    np.testing.assert_allclose(parts.resistive_moment, -k * j1_ * s, rtol=1e-12)


def test_crossflow_drag_damps_sway_at_rest():
    # Lighthill's reactive terms give no side force for sway at U = 0 (u = 0); the resistive
    # term gives -k L |v| v.
    k, length, sway = 3.0, 0.25, -0.1
    fm = model(length=length, drag_per_length=k)
    e, n, a = fin_pose("sideways", 0.0)
    force, _ = caudal_fin_load(fm, e, n, 0 * a, 0 * a, np.array([0, sway, 0, 0, 0, 0]))
    assert force[1] == pytest.approx(-k * length * abs(sway) * sway, rel=1e-12)


# -- consistency in the rotating body frame ----------------------------------------------------

# A general motion for the finite-difference checks: the body turns about the fixed body axis
# k at phi(t) (so the attitude is exactly R(k, phi)), translates with body-frame velocity v(t),
# and flaps about the body-fixed axis a.
K_AXIS = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
A_AXIS = np.array([0.1, 0.2, -0.97]) / np.linalg.norm([0.1, 0.2, -0.97])
E0 = np.cross(A_AXIS, np.array([0.2, 1.0, 0.1]))
E0 = np.cross(E0, A_AXIS)
E0 = -E0 * np.sign(E0[0]) / np.linalg.norm(E0)  # perpendicular to a, pointing aft


def derivative(fun, t: float, h: float = 1e-4):
    """Five-point central difference (error O(h^4))."""
    return (-fun(t + 2 * h) + 8 * fun(t + h) - 8 * fun(t - h) + fun(t - 2 * h)) / (12 * h)


def general_state(t: float):
    phi, phi_d, phi_dd = 0.4 * t + 0.8 * t**2, 0.4 + 1.6 * t, 1.6
    v = np.array([0.5 + 0.3 * t, -0.2 + 0.1 * math.sin(3 * t), 0.1 * t**2])
    v_d = np.array([0.3, 0.3 * math.cos(3 * t), 0.2 * t])
    beta, rate, acc = flapping(0.45, 0.1, 2.0 * math.pi * 1.3)(t)
    e = rotate(A_AXIS, beta, E0)
    n = np.cross(A_AXIS, e)
    nu = np.concatenate((v, phi_d * K_AXIS))
    nu_dot = np.concatenate((v_d, phi_dd * K_AXIS))
    return phi, e, n, rate * A_AXIS, acc * A_AXIS, nu, nu_dot


def test_added_mass_reaction_is_the_inertial_rate_of_water_momentum():
    # -dP/dt|_inertial and -dH_O/dt|_inertial (H about the moving pivot) by central differences
    # of R(t) P_body(t); the code's added-mass terms must match (F4, F5).
    fm = model(m_v=2.0, length=0.3, pivot=(-0.3, 0.02, -0.01), root=0.05)

    def inertial_momenta(t):
        phi, e, n, wf, wfd, nu, nud = general_state(t)
        p = fin_load_terms(fm, e, n, wf, wfd, nu, nud)
        rot = np.column_stack([rotate(K_AXIS, phi, b) for b in (X, Y, Z)])
        return np.concatenate((rot @ p.water_momentum, rot @ p.water_angular_momentum))

    for t in (0.1, 0.37, 0.8):
        phi, e, n, wf, wfd, nu, nud = general_state(t)
        rot = np.column_stack([rotate(K_AXIS, phi, b) for b in (X, Y, Z)])
        rates = derivative(inertial_momenta, t)
        dp, dh = rot.T @ rates[:3], rot.T @ rates[3:]
        p = fin_load_terms(fm, e, n, wf, wfd, nu, nud)
        v_pivot = nu[:3] + np.cross(nu[3:], fm.pivot)
        scale = np.abs(rates).max()
        np.testing.assert_allclose(p.added_mass_force, -dp, rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(
            p.added_mass_moment,
            -dh - np.cross(v_pivot, p.water_momentum),
            rtol=0,
            atol=1e-9 * scale,
        )


def test_power_balance_kinetic_energy_and_wake():
    # Energy (Lighthill 1971): the power the fin gives the water, -(F . V_O + M_O . Omega),
    # equals dE/dt + (1/2) m w_TE^2 (-u), E = (1/2) int m w^2 the water's kinetic energy.
    # This checks the moment against the force. E is a scalar, so no attitude is needed.
    m_v, length, root = 2.0, 0.3, 0.05
    fm = model(m_v=m_v, length=length, pivot=(-0.3, 0.02, -0.01), root=root)
    i0, i1, i2 = length - root, (length**2 - root**2) / 2, (length**3 - root**3) / 3

    def kinematics(t):
        _, e, n, wf, wfd, nu, nud = general_state(t)
        v_pivot = nu[:3] + np.cross(nu[3:], fm.pivot)
        omega = nu[3:] + wf
        w0, w1, u = v_pivot @ n, omega @ np.cross(e, n), v_pivot @ e
        energy = 0.5 * m_v * (i0 * w0**2 + 2 * i1 * w0 * w1 + i2 * w1**2)
        return e, n, wf, wfd, nu, nud, v_pivot, omega, w0 + length * w1, u, energy

    for t in (0.05, 0.4, 0.9):
        e, n, wf, wfd, nu, nud, v_pivot, omega, w_te, u, _ = kinematics(t)
        force, moment = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
        power_to_water = -(force @ v_pivot + moment @ omega)
        de_dt = derivative(lambda s: kinematics(s)[-1], t)
        scale = abs(force @ v_pivot) + abs(moment @ omega)
        assert abs(power_to_water - (de_dt - 0.5 * m_v * w_te**2 * u)) < 1e-10 * scale


def test_vehicle_acceleration_part_is_the_added_mass_matrix():
    fm = model(m_v=2.0, length=0.3, pivot=(-0.3, 0.02, -0.01), root=0.05)
    _, e, n, wf, wfd, nu, nud = general_state(0.3)
    full_f, full_m = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
    part_f, part_m = caudal_fin_load(fm, e, n, wf, wfd, nu)
    mf = fin_added_mass_matrix(fm, e, n)
    wrench = -mf @ nud  # about the body origin
    np.testing.assert_allclose(full_f - part_f, wrench[:3], rtol=1e-12, atol=1e-12)
    pivot = np.asarray(fm.pivot)
    np.testing.assert_allclose(
        (full_m - part_m) + np.cross(pivot, full_f - part_f), wrench[3:], rtol=1e-12, atol=1e-12
    )
    np.testing.assert_allclose(mf, mf.T, atol=1e-15)
    assert np.linalg.eigvalsh(mf).min() > -1e-12


def test_added_mass_matrix_of_the_aligned_fin():
    # e = -x, n = y: g(sigma) = (0, 1, 0, 0, 0, x_P - sigma), so M_vv = m L,
    # M_vr = m (L x_P - L^2/2), M_rr = m (x_P^2 L - x_P L^2 + L^3/3); all else zero.
    m_v, length, x_p = 60.0, 0.16, -0.322
    fm = model(m_v=m_v, length=length, pivot=(x_p, 0.0, 0.0))
    e, n, _ = fin_pose("sideways", 0.0)
    mf = fin_added_mass_matrix(fm, e, n)
    expected = np.zeros((6, 6))
    expected[1, 1] = m_v * length
    expected[1, 5] = expected[5, 1] = m_v * (length * x_p - length**2 / 2)
    expected[5, 5] = m_v * (x_p**2 * length - x_p * length**2 + length**3 / 3)
    np.testing.assert_allclose(mf, expected, atol=1e-12)


# -- symmetry properties -----------------------------------------------------------------------


def random_problem(values: np.ndarray):
    """A random, valid problem from 27 numbers in [-1, 1]."""
    e = values[0:3] + np.array([-2.0, 0.0, 0.0])  # keep e away from zero
    e /= np.linalg.norm(e)
    seed = values[3:6] + np.array([0.0, 0.0, 2.0])
    n = np.cross(e, seed)
    n /= np.linalg.norm(n)
    return (
        e,
        n,
        values[6:9] * 3.0,  # omega_fin
        values[9:12] * 30.0,  # omega_fin_dot
        np.concatenate((values[12:15] * 1.0, values[15:18] * 0.5)),  # nu
        np.concatenate((values[18:21], values[21:24])),  # nu_dot
        (values[24] * 0.2 - 0.3, values[25] * 0.05, values[26] * 0.05),  # pivot
    )


VALUES = hnp.arrays(np.float64, 31, elements=st.floats(-1.0, 1.0, allow_nan=False))


@settings(max_examples=60, deadline=None)
@given(VALUES)
def test_mirror_symmetry_about_the_xz_plane(values):
    # Mirroring y -> -y: polar vectors (e, n, v, pivot, force) map by S = diag(1, -1, 1),
    # axial vectors (angular velocities, moments) by -S, i.e. (p, q, r) -> (-p, q, -r).
    e, n, wf, wfd, nu, nud, pivot = random_problem(values[:27])
    fm = model(pivot=pivot, drag_per_length=abs(values[27]) * 4.0, root=abs(values[28]) * 0.2)
    s_polar = np.array([1.0, -1.0, 1.0])
    s_axial = -s_polar
    mirrored = dataclasses.replace(fm, pivot=tuple(s_polar * np.array(pivot)))
    force, moment = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
    m_force, m_moment = caudal_fin_load(
        mirrored,
        s_polar * e,
        s_polar * n,
        s_axial * wf,
        s_axial * wfd,
        np.concatenate((s_polar * nu[:3], s_axial * nu[3:])),
        np.concatenate((s_polar * nud[:3], s_axial * nud[3:])),
    )
    scale = 1.0 + np.abs(force).max() + np.abs(moment).max()
    np.testing.assert_allclose(m_force, s_polar * force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(m_moment, s_axial * moment, rtol=0, atol=1e-12 * scale)


@settings(max_examples=60, deadline=None)
@given(VALUES)
def test_rotating_the_whole_problem_rotates_the_load(values):
    e, n, wf, wfd, nu, nud, pivot = random_problem(values[:27])
    fm = model(pivot=pivot, drag_per_length=abs(values[27]) * 4.0, root=abs(values[28]) * 0.2)
    axis = values[28:31] + np.array([0.0, 0.0, 1.5])
    axis /= np.linalg.norm(axis)
    angle = values[27] * math.pi
    rot = np.column_stack([rotate(axis, angle, b) for b in (X, Y, Z)])
    rotated = dataclasses.replace(fm, pivot=tuple(rot @ np.array(pivot)))
    force, moment = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
    r_force, r_moment = caudal_fin_load(
        rotated,
        rot @ e,
        rot @ n,
        rot @ wf,
        rot @ wfd,
        np.concatenate((rot @ nu[:3], rot @ nu[3:])),
        np.concatenate((rot @ nud[:3], rot @ nud[3:])),
    )
    scale = 1.0 + np.abs(force).max() + np.abs(moment).max()
    np.testing.assert_allclose(r_force, rot @ force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(r_moment, rot @ moment, rtol=0, atol=1e-12 * scale)


@settings(max_examples=30, deadline=None)
@given(VALUES)
def test_plate_normal_sign_does_not_matter(values):
    e, n, wf, wfd, nu, nud, pivot = random_problem(values[:27])
    fm = model(pivot=pivot, drag_per_length=abs(values[27]) * 4.0)
    force, moment = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
    f2, m2 = caudal_fin_load(fm, e, -n, wf, wfd, nu, nud)
    scale = 1.0 + np.abs(force).max() + np.abs(moment).max()
    np.testing.assert_allclose(f2, force, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(m2, moment, rtol=0, atol=1e-12 * scale)


@settings(max_examples=60, deadline=None)
@given(VALUES)
def test_load_is_affine_in_the_fins_angular_acceleration(values):
    # omega_fin_dot enters only the added-mass reaction (F3-F6): the load at a + delta is the
    # load at a plus -m1 (s . delta) n (force) and -m2 (s . delta) s (moment), s = e x n; the
    # compiled step's plant uses these maps (step_kernels._fin_maps), the reference finds them
    # by evaluation (reference._fin_load_maps).
    e, n, wf, wfd, nu, nud, pivot = random_problem(values[:27])
    fm = model(pivot=pivot, drag_per_length=abs(values[27]) * 4.0, root=abs(values[28]) * 0.2)
    nud = nud if values[29] > 0.0 else None
    s_axis = np.cross(e, n)
    force, moment = caudal_fin_load(fm, e, n, wf, wfd, nu, nud)
    for delta in (values[28:31] + np.array([0.0, 1.5, 0.0]), np.array([0.0, 0.0, 1.0])):
        f_d, m_d = caudal_fin_load(fm, e, n, wf, wfd + delta, nu, nud)
        scale = 1.0 + np.abs(force).max() + np.abs(moment).max() + np.abs(f_d).max()
        np.testing.assert_allclose(f_d - force, -fm.m1 * (s_axis @ delta) * n, rtol=0, atol=1e-12 * scale)
        expected_moment = -fm.m2 * (s_axis @ delta) * s_axis
        np.testing.assert_allclose(m_d - moment, expected_moment, rtol=0, atol=1e-12 * scale)
    plain = (e.tolist(), n.tolist(), wf.tolist(), wfd.tolist(), nu.tolist())
    f_p, m_p = CaudalFinLoad(fm).load(*plain, None if nud is None else nud.tolist())
    np.testing.assert_allclose(f_p, force, rtol=0, atol=1e-14 * (1.0 + np.abs(force).max()))
    np.testing.assert_allclose(m_p, moment, rtol=0, atol=1e-14 * (1.0 + np.abs(moment).max()))


def test_added_mass_of_flapping_about_the_span(vehicle):
    # Sideways fin at beta = 0.3 rad, span s = a = -z_b: only the rate of w1 = Omega . s
    # carries the fin's angular acceleration, so the moment changes by -m_v I_2 (a . s) s and
    # the force by -m_v I_1 (a . s) n, with I_1 = (L^2 - r^2)/2, I_2 = (L^3 - r^3)/3 (F3-F6).
    m_v, length, root = 3.0, 0.2, 0.05
    fm = model(m_v=m_v, length=length, root=root)
    e, n, s = fin_pose("sideways", 0.3)
    i1, i2 = (length**2 - root**2) / 2, (length**3 - root**3) / 3
    zero = np.zeros(3)
    force, moment = caudal_fin_load(fm, e, n, zero, zero, np.zeros(6))
    for k, unit in enumerate(np.eye(3)):
        f_k, m_k = caudal_fin_load(fm, e, n, zero, unit, np.zeros(6))
        np.testing.assert_allclose(m_k - moment, -m_v * i2 * s[k] * s, atol=1e-15)
        np.testing.assert_allclose(f_k - force, -m_v * i1 * s[k] * n, atol=1e-15)


def test_vehicle_file_sets_root_and_drag(vehicle):
    v = vehicle_with(vehicle, fin={"span": None, "root": 0.081, "crossflow_drag_coefficient": 1.2})
    fm = fin_load_model(v)
    assert fm.root == 0.081
    assert fm.drag_per_length == pytest.approx(0.5 * 1030 * 1.2 * 0.278)
    assert fin_load_model(v, root=0.0).root == 0.0  # an explicit argument wins


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_towed_fin_drags_beyond_its_thrust_reversal_speed(lighthill_vehicle, mode):
    """Lighthill: towed fast enough, a flapping fin drags. For beta = A sin(omega t), b = 0,
    the towed mean thrust is (m_v L^2/2) A omega^2 J1(A) - (m_v U^2/8) (J0(A) - J0(3A)) (see
    test_towed_flapping_cycle_mean_matches_closed_form), zero at
    U* = L omega sqrt(4 A J1(A) / (J0(A) - J0(3A))), whatever m_v. The shipped fin (L = 0.14 m)
    at 2 Hz, +-30 deg: U* = 1.887 m/s."""
    vehicle = lighthill_vehicle
    fm = fin_load_model(vehicle)
    length, amplitude, omega = vehicle.fin.length, math.radians(30.0), 4.0 * math.pi
    reversal = (
        length * omega * math.sqrt(4.0 * amplitude * j1(amplitude) / (j0(amplitude) - j0(3.0 * amplitude)))
    )
    assert reversal == pytest.approx(1.887, abs=1e-3)
    beta_of = flapping(amplitude, 0.0, omega)
    for factor, sign in ((0.9, 1.0), (1.1, -1.0), (3.0 / 1.887, -1.0)):
        nu = np.array([factor * reversal, 0.0, 0.0, 0.0, 0.0, 0.0])

        def load(t, nu=nu):
            beta, rate, acc = beta_of(t)
            e, n, a = fin_pose(mode, beta)
            return np.concatenate(caudal_fin_load(fm, e, n, rate * a, acc * a, nu))

        thrust = cycle_mean(load, 2.0 * math.pi / omega)[:3] @ X
        assert sign * thrust > 0.0, (factor, thrust)
