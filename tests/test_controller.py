"""Limb controller (Eqs. 28-31) and the assembled propulsion step; actuator check (Table A1)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.actuator import actuator_check, speed_margin_text
from bauv_cli.propulsion.controller import (
    IDEAL,
    PD,
    EvaluatedFinLoad,
    build_propulsion_model,
    initial_state,
    no_fin_load,
    propulsion_rates,
    propulsion_step,
    tracking_report,
)
from bauv_cli.propulsion.fin_load import CaudalFinLoad, caudal_fin_load, fin_load_model
from bauv_cli.propulsion.flapping import (
    DORSOVENTRAL,
    SIDEWAYS,
    FlappingGenerator,
    FlappingParameters,
    flapping_case,
    flapping_off,
)
from bauv_cli.propulsion.mechanism import (
    mechanism_pose,
    platform_angular_acceleration,
    platform_angular_velocity,
)
from tests.helpers import vehicle_with
from tests.mechanism_helpers import expected_wrench, linear_fin_load

DEG = math.pi / 180.0
NU = np.zeros(6)
S = np.diag([1.0, -1.0, 1.0])


def _run(model, gen, t_end, x0, t_eval, rtol=1e-9, atol=1e-11):
    """Integrate the propulsion states piecewise between the generator's switch times."""
    breaks = sorted({0.0, t_end, *(t for t in gen.switch_times() if 0.0 < t < t_end)})
    states, x = [], np.asarray(x0, dtype=float)
    for t_a, t_b in itertools.pairwise(breaks):
        sol = solve_ivp(
            lambda t, y: propulsion_step(model, t, y, NU, gen).state_derivative,
            (t_a, t_b), x, method="RK45", rtol=rtol, atol=atol, max_step=2e-3, dense_output=True,
        )  # fmt: skip
        assert sol.success, sol.message
        x = sol.y[:, -1]
        states.append((t_a, t_b, sol.sol))
    out = []
    for t in t_eval:
        for t_a, t_b, dense in states:
            if t_a <= t <= t_b:
                out.append((t, dense(t)))
                break
    return out


def _outputs(model, gen, samples):
    return [propulsion_step(model, t, x, NU, gen) for t, x in samples]


def test_pd_without_water_tracks_exactly_and_matches_ideal(vehicle):
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0))
    pd = build_propulsion_model(vehicle, no_fin_load, controller=PD)
    ideal = build_propulsion_model(vehicle, no_fin_load, controller=IDEAL)
    assert (pd.n_states, ideal.n_states) == (4, 0)
    t_eval = np.linspace(0.0, 1.0, 101)
    out = _outputs(pd, gen, _run(pd, gen, 1.0, initial_state(pd, gen, on_reference=True), t_eval))
    ref = [propulsion_step(ideal, t, np.zeros(0), NU, gen) for t in t_eval]
    beta = np.array([o.beta for o in out])
    assert np.max(np.abs(beta - [r.beta for r in ref])) < 1e-7
    forces = np.array([o.limb_forces for o in out])
    assert np.allclose(forces, [r.limb_forces for r in ref], rtol=0, atol=1e-4)
    wrench = np.array([o.wrench for o in out])
    assert np.allclose(wrench, [r.wrench for r in ref], rtol=0, atol=1e-4)


def test_limb_error_decays_critically_damped(vehicle):
    """Exact model: e_ddot + kv e_dot + kp e = 0, omega_n = 50 rad/s, zeta = 1 (Eq. 28)."""
    model = build_propulsion_model(vehicle, no_fin_load, controller=PD)
    gen = FlappingGenerator.start(flapping_off(SIDEWAYS))
    beta0 = 0.01  # rad, initial platform error (beta held at 0)
    t_eval = np.linspace(0.0, 0.2, 41)
    samples = _run(model, gen, 0.2, [0.0, beta0, 0.0, 0.0], t_eval)
    wn = math.sqrt(vehicle.mechanism.kp)
    assert vehicle.mechanism.kv == pytest.approx(2 * wn)  # critically damped gains
    for t, x in samples:
        assert x[1] == pytest.approx(beta0 * (1 + wn * t) * math.exp(-wn * t), abs=2e-4 * beta0)
        assert abs(x[0]) < 1e-2 * beta0**2  # alpha is excited only at second order


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_lag_under_unknown_water_load_matches_linear_theory(vehicle):
    """Small flapping against a hand-made added inertia I_a and damping c the controller ignores.

    Linearised: (I_m + I_a) b'' + c b' = I_m (b_D'' + kp (b_D - b) + kv (b_D' - b')), with I_m
    the moving assembly's inertia about the flapping axis y_M (known to the controller): the
    platform + fin about the pivot plus the rods, point masses at B_i = R_B (cos, sin, 0).
    """
    mech = vehicle.mechanism
    b_x = mech.R_B * np.cos(np.radians(mech.B_angles_deg))
    i_m = (mech.moving_inertia[1] + mech.moving_mass * mech.moving_com_distance**2
           + mech.limb_mass * np.sum(b_x**2))  # fmt: skip
    i_a, damping = 2.0 * i_m, 0.01
    model = build_propulsion_model(
        vehicle, linear_fin_load(i_a, damping), controller=PD, feedforward_fin_load=False
    )
    amp, f = 2.0 * DEG, 2.0
    gen = FlappingGenerator.start(FlappingParameters(SIDEWAYS, amplitude=amp, frequency=f))
    t_eval = np.linspace(2.0, 3.0, 2001)  # two periods after the transient (tau ~ 0.03 s)
    samples = _run(model, gen, 3.0, initial_state(model, gen), t_eval, rtol=1e-8, atol=1e-10)
    assert initial_state(model, gen)[3] == 0.0  # the fin starts at rest
    beta = -np.array([x[1] for _, x in samples])  # sideways: beta = -beta_M
    w = 2 * math.pi * f
    sin_c = 2 * np.trapezoid(beta * np.sin(w * t_eval), t_eval) / (t_eval[-1] - t_eval[0])
    cos_c = 2 * np.trapezoid(beta * np.cos(w * t_eval), t_eval) / (t_eval[-1] - t_eval[0])
    kp, kv = mech.kp, mech.kv
    s = 1j * w
    h = i_m * (s * s + kv * s + kp) / ((i_m + i_a) * s * s + (damping + i_m * kv) * s + i_m * kp)
    assert math.hypot(sin_c, cos_c) / amp == pytest.approx(abs(h), rel=0.01)
    assert math.atan2(cos_c, sin_c) == pytest.approx(np.angle(h), abs=0.01)
    assert abs(h - 1.0) > 0.1  # a real, visible tracking error
    out = _outputs(model, gen, samples)
    report = tracking_report(
        [o.beta for o in out], [o.beta_desired for o in out],
        [o.limb_lengths for o in out], [o.limb_lengths_desired for o in out],
    )  # fmt: skip
    assert report.beta_peak == pytest.approx(amp * abs(h - 1.0), rel=0.03)
    assert report.beta_rms == pytest.approx(amp * abs(h - 1.0) / math.sqrt(2), rel=0.03)


def test_feedforward_of_the_true_load_tracks_exactly(vehicle):
    load = linear_fin_load(5e-3, 0.05, force_gain=0.3)
    model = build_propulsion_model(vehicle, load, controller=PD, feedforward_fin_load=True)
    gen = FlappingGenerator.start(flapping_case(DORSOVENTRAL, "full", 2.0))
    t_eval = np.linspace(0.0, 1.0, 51)
    x0 = initial_state(model, gen, on_reference=True)
    out = _outputs(model, gen, _run(model, gen, 1.0, x0, t_eval))
    assert max(abs(o.beta - o.beta_desired) for o in out) < 1e-6


@pytest.mark.parametrize(
    ("controller", "joint", "mode"),
    [(PD, "cardan", SIDEWAYS), (IDEAL, "cardan", SIDEWAYS), (IDEAL, "spherical", DORSOVENTRAL)],
)
def test_step_wrench_balances_fin_load_and_inertia(vehicle, controller, joint, mode):
    load = linear_fin_load(1e-3, 0.02, force_gain=0.5)
    model = build_propulsion_model(vehicle, load, controller=controller, joint=joint)
    gen = FlappingGenerator.start(flapping_case(mode, 2, 3.5))
    geom = model.geometry
    rng = np.random.default_rng(2)
    for t in (0.05, 0.1, 0.21):
        ref = gen.reference(t)
        if controller == PD:
            x = initial_state(model, gen, t, on_reference=True)
            x = x + rng.normal(scale=[0.02, 0.02, 0.5, 0.5])
        else:
            x = np.array([0.0, ref.beta_sign * ref.beta, 0.0, ref.beta_sign * ref.beta_dot])
        out = propulsion_step(model, t, x if controller == PD else np.zeros(0), NU, gen)
        qdd = out.state_derivative[2:] if controller == PD else [0.0, ref.beta_sign * ref.beta_ddot]
        ang = np.array([x[0], x[1], ref.gamma])
        rates = np.array([x[2], x[3], ref.gamma_dot])
        acc = np.array([qdd[0], qdd[1], ref.gamma_ddot])
        pose = mechanism_pose(geom, *ang)
        omega = platform_angular_velocity(geom, ang, rates)
        omega_dot = platform_angular_acceleration(geom, ang, rates, acc)
        f_fin, m_fin = load(pose.rotation[:, 2], pose.rotation[:, 0], omega, omega_dot, NU)
        assert np.allclose(out.fin_force, f_fin, atol=1e-12)
        assert np.allclose(out.fin_moment, m_fin, atol=1e-12)
        mech = vehicle.mechanism
        expected = expected_wrench(
            mech.moving_mass, mech.moving_com_distance, mech.moving_inertia, mech.limb_mass,
            pose, geom.pivot, omega, omega_dot, f_fin, m_fin,
        )  # fmt: skip
        assert np.allclose(out.wrench, expected, rtol=0, atol=1e-9 * (1 + np.abs(expected).max()))
        if joint == "cardan":  # the twist-locked joint's couple acts along c only
            assert abs(out.joint_couple @ pose.rotation[:, 0]) < 1e-9
        else:  # the spherical joint carries no couple
            assert np.allclose(out.joint_couple, 0.0, atol=1e-9)


@pytest.mark.parametrize(("controller", "feedforward"), [(PD, False), (PD, True), (IDEAL, False)])
def test_analytic_fin_load_split_matches_evaluating_the_load(vehicle, controller, feedforward):
    """The step with the LAEBT load's analytic linear part equals the step that finds it by
    evaluating the load (EvaluatedFinLoad: the matrix-form reference, which finds the linear part by
    evaluation)."""
    fin = fin_load_model(vehicle_with(vehicle, fin={"crossflow_drag_coefficient": 1.0}))
    options = {"controller": controller, "feedforward_fin_load": feedforward}
    analytic = build_propulsion_model(vehicle, CaudalFinLoad(fin), **options)
    evaluated = build_propulsion_model(vehicle, lambda *a: caudal_fin_load(fin, *a), **options)
    assert isinstance(evaluated.fin_load, EvaluatedFinLoad)
    gen = FlappingGenerator.start(flapping_case(DORSOVENTRAL, "bottom", 3.5))
    rng = np.random.default_rng(7)
    for t in (0.03, 0.11, 0.26):
        x = initial_state(analytic, gen, t, on_reference=True)
        if controller == PD:
            x = x + rng.normal(scale=[0.02, 0.02, 0.5, 0.5])
        nu = rng.normal(scale=[0.3, 0.05, 0.05, 0.1, 0.1, 0.2])
        nu_dot = rng.normal(size=6)
        a = propulsion_step(analytic, t, x, nu, gen, nu_dot)
        b = propulsion_step(evaluated, t, x, nu, gen, nu_dot)
        for name in ("state_derivative", "wrench", "limb_forces", "fin_force", "fin_moment"):
            va, vb = getattr(a, name), getattr(b, name)
            assert np.allclose(va, vb, rtol=0, atol=1e-12 * (1 + np.abs(vb).sum())), name
        if controller == PD:
            assert abs(a.state_derivative[3]) > 1.0  # the fin load matters here
        rates, wrench = propulsion_rates(analytic, t, x, nu, gen, nu_dot)  # the integrator's
        assert np.array_equal(rates, a.state_derivative) and np.array_equal(wrench, a.wrench)


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_port_and_starboard_runs_mirror(vehicle):
    load = linear_fin_load(1e-3, 0.02, force_gain=0.5)
    model = build_propulsion_model(vehicle, load, controller=PD)
    runs = []
    t_eval = np.linspace(0.0, 0.6, 31)
    for case in ("starboard", "port"):
        gen = FlappingGenerator.start(flapping_case(SIDEWAYS, case, 3.5))
        x0 = initial_state(model, gen)
        runs.append(_outputs(model, gen, _run(model, gen, 0.6, x0, t_eval)))
    for a, b in zip(*runs, strict=True):
        assert b.beta == pytest.approx(-a.beta, abs=1e-8)
        assert np.allclose(b.limb_forces, a.limb_forces[[0, 2, 1]], atol=1e-5)
        mirrored = np.concatenate((S @ a.wrench[:3], -S @ a.wrench[3:]))
        assert np.allclose(b.wrench, mirrored, atol=1e-5)


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_mode_change_and_beta_dot_jump_are_smoothed_by_the_pd_law(vehicle):
    """Full range stops at beta = 0 (a jump of beta_dot_D), gamma turns, bottom case starts."""
    model = build_propulsion_model(vehicle, no_fin_load, controller=PD)
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0))
    gen = gen.request(flapping_case(DORSOVENTRAL, "bottom", 3.5), t=0.3)
    t_switch, t_law = gen.switch_times()
    t_eval = np.linspace(0.0, t_law + 0.5, 401)
    x0 = initial_state(model, gen, on_reference=True)
    out = _outputs(model, gen, _run(model, gen, t_law + 0.5, x0, t_eval))
    gammas = np.array([o.gamma for o in out])
    assert gammas[0] == 0.0 and gammas[-1] == pytest.approx(math.pi / 2)
    err = np.array([o.beta - o.beta_desired for o in out])
    after = (t_eval > t_switch) & (t_eval < t_switch + 0.1)
    # the desired beta_dot drops from 2 pi f A = 6.6 rad/s to 0: the achieved beta overshoots
    # by about A w / (e omega_n) = 2.8 deg (critically damped response to a rate step)
    assert 2.0 * DEG < np.max(np.abs(err[after])) < 3.5 * DEG
    late = t_eval > t_law + 0.3
    assert np.max(np.abs(err[late])) < 1e-3
    assert min(o.beta for o, ok in zip(out, late, strict=True) if ok) > -1e-3


def test_platform_outside_workspace_raises(vehicle):
    model = build_propulsion_model(vehicle, no_fin_load, controller=PD)
    gen = FlappingGenerator.start(flapping_off(SIDEWAYS))
    with pytest.raises(SimulationError, match="workspace"):
        propulsion_step(model, 0.0, np.array([0.0, 70 * DEG, 0.0, 0.0]), NU, gen)
    with pytest.raises(SimulationError, match="workspace"):
        propulsion_step(model, 0.0, np.array([math.nan, 0.0, 0.0, 0.0]), NU, gen)


def test_bad_options_raise(vehicle):
    with pytest.raises(ValueError, match="controller"):
        build_propulsion_model(vehicle, no_fin_load, controller="pid")
    with pytest.raises(ValueError, match="cardan"):
        build_propulsion_model(vehicle, no_fin_load, controller=PD, joint="spherical")
    spherical = build_propulsion_model(vehicle, no_fin_load, controller=IDEAL, joint="spherical")
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0))
    with pytest.raises(SimulationError, match="singular"):
        propulsion_step(spherical, 0.0, np.zeros(0), NU, gen)


def test_actuator_check_of_the_paper_flapping(vehicle):
    model = build_propulsion_model(vehicle, no_fin_load, controller=IDEAL)
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0))
    out = [propulsion_step(model, t, np.zeros(0), NU, gen) for t in np.linspace(0, 0.5, 1001)]
    report = actuator_check(
        vehicle.actuator,
        [o.limb_speeds for o in out], [o.limb_forces for o in out], [o.limb_lengths for o in out],
    )  # fmt: skip
    assert report.peak_speed[1] == pytest.approx(0.1552, abs=5e-4)
    assert report.speed_ratio == pytest.approx(0.1552 / 0.008, rel=3e-3)  # 19.4x
    assert not report.speed_ok and not report.feasible
    assert report.stroke_ok and report.stroke_used[1] == pytest.approx(0.0235, abs=2e-4)
    assert report.force_ok  # in air the inertia alone needs ~1 N
    assert any("limb 2 needs 0.155 m/s, 19.4x the rated 0.008 m/s" in w for w in report.warnings)
    # the limbs (182-206 mm) are shorter than the L16-140's retracted 208 mm
    assert not report.length_ok
    assert "19.4x the rated speed" in speed_margin_text(report)
    assert report.as_dict()["peak_limb_speed"] == pytest.approx(max(report.peak_speed))


def test_actuator_check_by_hand(vehicle):
    speeds = np.array([[0.001, -0.004, 0.002], [0.0, 0.008, -0.009]])
    forces = np.array([[10.0, -250.0, 0.0], [5.0, 20.0, 30.0]])
    lengths = np.array([[0.25, 0.25, 0.25], [0.30, 0.26, 0.25]])
    r = actuator_check(vehicle.actuator, speeds, forces, lengths)
    assert r.peak_speed == (0.001, 0.008, 0.009)
    assert r.peak_force == (10.0, 250.0, 30.0)
    assert r.stroke_used == pytest.approx((0.05, 0.01, 0.0))
    assert r.speed_ratio == pytest.approx(0.009 / 0.008) and r.force_ratio == pytest.approx(1.25)
    assert (r.speed_ok, r.force_ok, r.stroke_ok, r.length_ok) == (False, False, True, True)
    assert len(r.warnings) == 2
    with pytest.raises(ValueError, match=r"\(n, 3\)"):
        actuator_check(vehicle.actuator, speeds[:, :2], forces, lengths)
    with pytest.raises(ValueError, match="non-finite"):
        actuator_check(vehicle.actuator, speeds * np.nan, forces, lengths)


def test_tracking_report_by_hand():
    r = tracking_report([0.1, -0.2, 0.0], [0.0, 0.0, 0.0], np.ones((3, 3)), np.ones((3, 3)))
    assert r.beta_peak == pytest.approx(0.2)
    assert r.beta_rms == pytest.approx(math.sqrt(0.05 / 3))
    assert r.limb_peak == 0.0 and r.as_dict()["beta_peak_deg"] == pytest.approx(0.2 / DEG)


@pytest.mark.parametrize("mode", [SIDEWAYS, DORSOVENTRAL])
@pytest.mark.parametrize(("case", "f"), [(1, 2.0), (2, 3.5), (3, 3.5)])
@pytest.mark.parametrize("speed", [0.0, 0.55])
def test_cycle_mean_wrench_with_the_real_fin_load(lighthill_vehicle, mode, case, f, speed):
    """Ideal flapping: the tail's inertial reaction averages out, so the cycle-mean wrench is
    the fin load's closed-form mean (fin_load.mean_towed_force) acting at the pivot."""
    import functools

    from bauv_cli.propulsion.fin_load import caudal_fin_load, fin_load_model, mean_towed_force

    vehicle = lighthill_vehicle
    fin = fin_load_model(vehicle)
    model = build_propulsion_model(vehicle, functools.partial(caudal_fin_load, fin), controller=IDEAL)
    params = flapping_case(mode, case, f)
    gen = FlappingGenerator.start(params)
    nu = np.array([speed, 0.0, 0.0, 0.0, 0.0, 0.0])
    n = 1000
    times = np.arange(n) / (n * f)  # one period, rectangle rule (spectral for periodic data)
    mean = np.mean([propulsion_step(model, t, np.zeros(0), nu, gen).wrench for t in times], 0)
    thrust, side = mean_towed_force(fin, params.amplitude, params.bias, f, speed)
    x_pivot = model.geometry.pivot[0]
    scale = 1e-9 + 1e-7 * abs(thrust)
    assert mean[0] == pytest.approx(thrust, abs=scale)
    if mode == SIDEWAYS:  # +beta moves the trailing edge to +y_b
        assert mean[1] == pytest.approx(side, abs=scale)
        assert mean[5] == pytest.approx(x_pivot * side, abs=scale)
        assert abs(mean[2]) < 1e-3 * abs(thrust)
    else:  # +beta moves it to +z_b
        assert mean[2] == pytest.approx(side, abs=scale)
        assert mean[4] == pytest.approx(-x_pivot * side, abs=scale)
        assert abs(mean[1]) < 1e-3 * abs(thrust)
