"""Issue 19, item 4: sway-yaw and heave-pitch stability per swimming mode, and the veer's onset.

The linear algebra is checked against closed forms (2 x 2 eigenvalues, a cubic's roots); the
derivatives against Table A3's coefficients times U; the growth rate against the open-loop
dorsoventral swims it must predict (slow).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.loading import load_scenario, resolve_scenario_file
from bauv_cli.config.overrides import replaced
from bauv_cli.dynamics.plant import build_plant
from bauv_cli.simulation.openloop import run_open_loop
from bauv_cli.simulation.stability import (
    growth_rate,
    mode_stability,
    predicted_onset,
    veer_onset,
)


@pytest.fixture(scope="module")
def plant(vehicle):
    return build_plant(vehicle)


def test_growth_rate_of_two_states_is_the_closed_form_eigenvalue():
    mass = np.array([[12.0, 0.5], [0.4, 0.6]])
    damping = np.array([[-2.0, -4.0], [-1.5, 0.3]])
    a = np.linalg.inv(mass) @ damping
    tr, det = a[0, 0] + a[1, 1], a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    disc = tr * tr - 4 * det
    expected = (tr + math.sqrt(disc)) / 2 if disc >= 0 else tr / 2
    assert growth_rate(mass, damping) == pytest.approx(expected, rel=1e-12)


def test_growth_rate_with_pitch_stiffness_is_the_largest_root_of_the_cubic():
    mass = np.array([[10.0, 0.2], [0.2, 0.4]])
    damping = np.array([[-3.0, 4.0], [2.0, -0.8]])
    k = -1.96  # M_theta = -W z_g
    # det(s M - D) s - s^0 terms: s (m11 s - d11)(m22 s - d22) - s (m12 s - d12)(m21 s - d21)
    #   - k (m11 s - d11) = 0 (theta = q / s)
    m11, m12, m21, m22 = mass.ravel()
    d11, d12, d21, d22 = damping.ravel()
    cubic = np.polysub(
        np.polysub(
            np.polymul([1, 0], np.polymul([m11, -d11], [m22, -d22])),
            np.polymul([1, 0], np.polymul([m12, -d12], [m21, -d21])),
        ),
        np.polymul([k], [m11, -d11]),
    )
    assert growth_rate(mass, damping, k) == pytest.approx(max(np.roots(cubic).real), rel=1e-10)


@pytest.mark.parametrize("mode, angle", [("sideways", 0.0), ("dorsoventral", 0.5 * math.pi)])
def test_hull_derivatives_and_mass_blocks_are_table_a3_in_the_modes_plane(vehicle, plant, mode, angle):
    speed = 0.5
    s = mode_stability(vehicle, mode, speed, plant=plant)
    c = compute_coefficients(vehicle, angle)
    m, (x_g, _, _), (_, i_yy, i_zz) = plant.mass, plant.r_g, plant.inertia
    assert s.sway_yaw.hull == pytest.approx(
        (c["Y_uv"] * speed, c["Y_ur"] * speed, c["N_uv"] * speed, c["N_ur"] * speed), rel=1e-12
    )
    assert s.heave_pitch.hull == pytest.approx(
        (c["Z_uw"] * speed, c["Z_uq"] * speed, c["M_uw"] * speed, c["M_uq"] * speed), rel=1e-12
    )
    assert s.sway_yaw.mass == pytest.approx(
        (m - c["Y_vdot"], m * x_g - c["Y_rdot"], m * x_g - c["N_vdot"], i_zz - c["N_rdot"]), rel=1e-12
    )
    assert s.heave_pitch.mass == pytest.approx(
        (m - c["Z_wdot"], -m * x_g - c["Z_qdot"], -m * x_g - c["M_wdot"], i_yy - c["M_qdot"]), rel=1e-12
    )
    assert s.heave_pitch.stiffness == pytest.approx(-vehicle.mass.W * plant.r_g[2], rel=1e-12)
    # Table A3 (sideways) and the rotated section (dorsoventral): the yaw terms
    n_uv, n_ur = (-6.6718, 1.1541) if mode == "sideways" else (-4.5979, 0.3577)
    assert s.sway_yaw.hull[2] == pytest.approx(n_uv * speed, abs=1e-4)
    assert s.sway_yaw.hull[3] == pytest.approx(n_ur * speed, abs=1e-4)


def test_the_criterion_and_the_growth_rate_agree_and_the_hulls_rate_scales_with_speed(vehicle, plant):
    for mode in ("sideways", "dorsoventral"):
        slow, fast = (mode_stability(vehicle, mode, u, plant=plant) for u in (0.3, 0.6))
        assert fast.sway_yaw.growth_hull == pytest.approx(2 * slow.sway_yaw.growth_hull, rel=1e-12)
        for s in (slow, fast):  # det(M^-1 D) = C / det M: C < 0 <=> one real positive root
            for plane in (s.sway_yaw,):
                assert (plane.C_hull < 0) == (plane.growth_hull > 0)
                assert (plane.C < 0) == (plane.growth > 0)


def test_each_mode_has_the_fin_authority_of_its_plane_only(vehicle, plant):
    side = mode_stability(vehicle, "sideways", 0.4, plant=plant, frequency=3.5)
    dorso = mode_stability(vehicle, "dorsoventral", 0.4, plant=plant, frequency=3.5)
    # sideways: the hull veers alone (issue: ~0.9 /s at 0.4 m/s), the fin's lateral reaction
    # stabilises it; the fin leaves heave-pitch as the hull has it
    assert side.sway_yaw.growth_hull == pytest.approx(0.89, abs=0.01) and side.sway_yaw.growth < -0.5
    assert side.heave_pitch.growth == pytest.approx(side.heave_pitch.growth_hull, abs=1e-3)
    # dorsoventral: the plate is horizontal, nothing but the hull acts in yaw: it veers at
    # ~1.0 /s (the lateral section bare: less added mass, less Munk moment, faster), and the
    # fin damps heave-pitch instead
    assert dorso.sway_yaw.growth == pytest.approx(dorso.sway_yaw.growth_hull, rel=1e-2)
    assert dorso.sway_yaw.growth == pytest.approx(0.99, abs=0.01)
    assert abs(dorso.sway_yaw.fin[0]) < 1e-6 and abs(dorso.sway_yaw.fin[3]) < 1e-6
    assert dorso.heave_pitch.growth_hull > 0 and dorso.heave_pitch.growth < -0.5
    # the mirror: the fin's derivatives of one mode's plane are the other's, axes turned
    assert dorso.heave_pitch.fin[0] == pytest.approx(side.sway_yaw.fin[0], rel=1e-6)
    assert dorso.heave_pitch.fin[3] == pytest.approx(side.sway_yaw.fin[3], rel=1e-6)


def test_an_override_of_n_ur_stabilises_the_dorsoventral_yaw(vehicle):
    damped = replaced(vehicle, {"hydrodynamics.overrides": {"N_ur": -5.0}})
    assert mode_stability(damped, "dorsoventral", 0.5).sway_yaw.growth < 0


def test_veer_onset_and_the_predicted_onset_of_a_pure_exponential():
    sigma, r0, t = 0.8, 1e-9, np.linspace(0.0, 40.0, 40001)
    psi = -math.pi / 2 + r0 / sigma * (np.exp(sigma * t) - 1)
    expected = math.log(1 + math.radians(10.0) * sigma / r0) / sigma
    assert veer_onset(t, psi) == pytest.approx(expected, abs=2e-3)
    speeds = np.full_like(t, 0.5)
    onset = predicted_onset(t, speeds, r0, 0.0, np.array([0.0, 1.0]), np.array([0.0, 1.6]))
    assert onset == pytest.approx(expected, abs=2e-3)
    assert veer_onset(t, np.zeros_like(t)) == math.inf


def _measured_and_predicted(vehicle, controller: str) -> tuple[float, float, float, float]:
    scenario = load_scenario(resolve_scenario_file("dorsoventral"))
    scenario = replaced(scenario, {"simulation.duration": 30.5, "simulation.limb_controller": controller})
    run = run_open_loop(vehicle, scenario).result
    t, states = run.time, run.states
    speeds = np.hypot(states[:, 6], states[:, 7])
    plant = build_plant(vehicle)
    grid = np.linspace(0.0, 0.9, 10)
    rates = [
        mode_stability(vehicle, "dorsoventral", u, plant=plant, frequency=3.5).sway_yaw.growth if u else 0.0
        for u in grid
    ]
    seed = int(np.searchsorted(t, 6.0))
    predicted = predicted_onset(t, speeds, states[seed, 11], 6.0, grid, np.array(rates))
    a, b = (int(np.searchsorted(t, x)) for x in (10.0, 12.0))  # measured e-folding vs sigma(U)
    measured_rate = math.log(abs(states[b, 11] / states[a, 11])) / (t[b] - t[a])
    sigma = float(np.interp(np.mean(speeds[a : b + 1]), grid, rates))
    return veer_onset(t, states[:, 5]), predicted, measured_rate, sigma


@pytest.mark.parametrize("controller, onset", [("pd", 17.0), ("ideal", 26.1)])
def test_the_growth_rate_predicts_the_dorsoventral_veer(vehicle, controller, onset):
    """`bauv openloop dorsoventral` veers: measured onsets 17.0 s (pd) and 26.1 s (ideal limbs).

    The seed is the yaw rate at 6 s (pd: ~2e-8 rad/s from the limbs' out-of-plane coupling;
    ideal: ~5e-15 rad/s, round-off); from it sigma(U) along the measured speed predicts the
    onset within 0.6 s, and the measured e-folding rate over 10-12 s is sigma within 3 %.
    """
    measured, predicted, rate, sigma = _measured_and_predicted(vehicle, controller)
    assert measured == pytest.approx(onset, abs=0.2)
    assert predicted == pytest.approx(measured, abs=0.6)
    assert rate == pytest.approx(sigma, rel=0.03)
