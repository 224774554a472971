"""Whole-plant runs against closed forms and invariants (issue 3 acceptance)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.settings import DEFAULT_DT, SimulationSettings
from bauv_cli.dynamics.plant import build_plant, kinetic_energy, vehicle_derivatives
from bauv_cli.hull import mass_properties
from bauv_cli.simulation import open_loop_rhs, simulate
from tests.dynamics_support import DRAG_NAMES
from tests.helpers import vehicle_with

NO_WRENCH = np.zeros(6)
#: Mirror about the body x-z plane: y, phi, psi, v, p, r change sign (and Y, K, N of tau).
MIRROR_STATE = np.array([1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1], dtype=float)
MIRROR_WRENCH = np.array([1, -1, 1, -1, 1, -1], dtype=float)


def neutral(vehicle, **hydrodynamics):
    """W = B with the CG at the CB: no restoring force or moment anywhere below the surface."""
    return vehicle_with(
        vehicle,
        mass={"B": vehicle.mass.W, "cg": list(vehicle.mass.cb)},
        hydrodynamics=hydrodynamics,
    )


#: The built-in vehicle's coefficients and mass properties the closed forms below use, written
#: out so that no expected value comes from the code under test. They are bauv's own values
#: (within 1 % of Tables A2-A4, checked by test_coefficients_golden.py against the paper);
#: test_the_written_out_inputs_are_the_vehicles guards them.
VEHICLE = {
    "m": 4.0, "z_g": 0.05, "W": 39.24,
    "I_xx": 0.0161305, "I_yy": 0.1251297, "I_zz": 0.1151297,
    "X_uu": -0.5035464, "X_udot": -0.2238821,
    "Y_vdot": -8.049853, "Y_rdot": 1.154083, "Z_wdot": -8.049853, "Z_qdot": -1.154083,
    "K_pdot": -0.009436282, "M_wdot": -1.154083, "M_qdot": -0.4949478,
    "N_vdot": 1.154083, "N_rdot": -0.4949478,
}  # fmt: skip


def test_the_written_out_inputs_are_the_vehicles(vehicle) -> None:
    c = compute_coefficients(vehicle).values
    props = mass_properties(vehicle)
    actual = {**c, "m": props.mass, "z_g": props.r_g[2], "W": vehicle.mass.W}
    actual.update(zip(("I_xx", "I_yy", "I_zz"), props.inertia, strict=True))
    for name, value in VEHICLE.items():
        assert actual[name] == pytest.approx(value, rel=1e-6), name


def test_surge_decay_follows_the_quadratic_drag_closed_form(vehicle) -> None:
    """u(t) = u0 / (1 + k u0 t), k = -X_uu / (m - X_udot), within 0.1 % over 60 s."""
    model = build_plant(neutral(vehicle))
    k = -VEHICLE["X_uu"] / (VEHICLE["m"] - VEHICLE["X_udot"])
    u0 = 1.0
    x0 = np.zeros(12)
    x0[2], x0[6] = 5.0, u0
    result = simulate(
        open_loop_rhs(model, NO_WRENCH),
        x0,
        SimulationSettings(dt=0.01, duration=60.0, output_rate=10),
    )
    expected = u0 / (1.0 + k * u0 * result.time)
    np.testing.assert_allclose(result.state("u"), expected, rtol=1e-3)
    assert result.state("u")[-1] < 0.25 * u0  # the decay is substantial: the test has teeth
    # and the distance travelled is the integral, ln(1 + k u0 t) / k
    assert result.state("x")[-1] == pytest.approx(math.log1p(k * u0 * 60.0) / k, rel=1e-3)
    np.testing.assert_allclose(result.state("z"), 5.0)
    np.testing.assert_allclose(result.states[:, [1, 3, 4, 5, 7, 8, 9, 10, 11]], 0.0, atol=1e-12)


def _nu_only_rhs(model):
    eta = np.array([0.0, 0.0, 50.0, 0.0, 0.0, 0.0])

    def rhs(t, nu, params):
        return vehicle_derivatives(model, eta, nu, NO_WRENCH)[6:]

    return rhs


def test_kinetic_energy_is_conserved_without_damping_lift_or_restoring(vehicle) -> None:
    """½ nu^T M nu constant to 1e-6 over 60 s of tumbling (-C_RB nu - C_A nu do no work).

    With W = B at the CB and the hull deep, nu_dot does not depend on eta, so the six body
    velocities are integrated alone: a tumbling body passes theta = 90 deg, where the Euler
    angles (not the physics) are singular.
    """
    plain = neutral(vehicle, c_beta=0.0, overrides=dict.fromkeys(DRAG_NAMES, 0.0))
    model = build_plant(plain)
    nu0 = np.array([0.5, 0.2, -0.1, 1.5, 0.3, 0.8])
    result = simulate(_nu_only_rhs(model), nu0, SimulationSettings(dt=0.01, duration=60.0, output_rate=10))
    energy = np.array([kinetic_energy(model, nu) for nu in result.states])
    assert np.max(np.abs(energy / energy[0] - 1.0)) < 1e-6
    # it does tumble: the pitch and yaw rates swing through large ranges
    assert np.ptp(result.states[:, 4]) > 1.0 and np.ptp(result.states[:, 5]) > 1.0


def test_kinetic_energy_never_increases_with_damping(vehicle) -> None:
    plain = neutral(vehicle, c_beta=0.0)
    model = build_plant(plain)
    x0 = np.zeros(12)
    x0[2] = 50.0
    x0[6:] = [0.6, 0.05, -0.05, 1.0, 0.2, 0.4]
    result = simulate(
        open_loop_rhs(model, NO_WRENCH),
        x0,
        SimulationSettings(dt=0.005, duration=60.0, output_rate=20),
    )
    energy = np.array([kinetic_energy(model, state[6:]) for state in result.states])
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])
    assert energy[-1] < 0.01 * energy[0]


def _small_angle_period(dof: str) -> float:
    """T = 2 pi / sqrt(z_g W [M_sub^-1]_angle) of the coupled linearised subsystem.

    Roll couples with sway (M_RB's -m z_g) and, through sway, with yaw (Y_rdot); pitch with
    surge (+m z_g) and heave (Z_qdot). With W = B nothing restores sway, surge or heave, so
    M_sub xi_dot = (0, -z_g W angle, 0) and the angle's effective inertia is 1 / [M_sub^-1].
    """
    c = VEHICLE
    m, z_g = c["m"], c["z_g"]
    i_xx, i_yy, i_zz = c["I_xx"], c["I_yy"], c["I_zz"]
    if dof == "roll":  # (v, p, r)
        angle = 1
        sub = np.array(
            [
                [m - c["Y_vdot"], -m * z_g, -c["Y_rdot"]],
                [-m * z_g, i_xx - c["K_pdot"], 0.0],
                [-c["N_vdot"], 0.0, i_zz - c["N_rdot"]],
            ]
        )
    else:  # pitch: (u, w, q)
        angle = 2
        sub = np.array(
            [
                [m - c["X_udot"], 0.0, m * z_g],
                [0.0, m - c["Z_wdot"], -c["Z_qdot"]],
                [m * z_g, -c["M_wdot"], i_yy - c["M_qdot"]],
            ]
        )
    return 2.0 * math.pi / math.sqrt(z_g * c["W"] * np.linalg.inv(sub)[angle, angle])


def _mean_period(time: np.ndarray, signal: np.ndarray) -> float:
    up = np.where((signal[:-1] < 0.0) & (signal[1:] >= 0.0))[0]
    crossings = time[up] - signal[up] * (time[up + 1] - time[up]) / (signal[up + 1] - signal[up])
    return float(np.mean(np.diff(crossings)))


@pytest.mark.parametrize(("dof", "index"), [("roll", 3), ("pitch", 4)])
def test_roll_and_pitch_swing_about_the_metacentric_height(vehicle, dof, index) -> None:
    """W = B, CG 50 mm below the CB, deep: a 3 deg offset swings with the small-angle period."""
    plain = vehicle_with(vehicle, mass={"B": vehicle.mass.W})
    model = build_plant(plain)
    expected = _small_angle_period(dof)
    x0 = np.zeros(12)
    x0[2], x0[index] = 20.0, math.radians(3.0)
    result = simulate(
        open_loop_rhs(model, NO_WRENCH),
        x0,
        SimulationSettings(dt=0.002, duration=6.0 * expected, output_rate=500),
    )
    measured = _mean_period(result.time, result.states[:, index])
    # acceptance asks 5 %; the coupled estimate holds to 1 %, the uncoupled
    # 2 pi sqrt((I - K_pdot) / (z_g W)) would be 9-11 % off
    assert measured == pytest.approx(expected, rel=0.01)


def test_mirroring_the_start_and_the_wrench_mirrors_the_trajectory(vehicle) -> None:
    model = build_plant(vehicle)
    x0 = np.array([1.0, 0.5, 0.02, 0.1, -0.05, 0.4, 0.3, 0.1, -0.05, 0.2, 0.1, -0.15])
    tau = np.array([1.0, 0.3, -0.5, 0.02, -0.05, 0.03])
    run = SimulationSettings(duration=20.0)
    original = simulate(open_loop_rhs(model, tau), x0, run)
    mirrored = simulate(open_loop_rhs(model, tau * MIRROR_WRENCH), x0 * MIRROR_STATE, run)
    assert np.ptp(original.state("z")) > 0.01 and np.ptp(original.state("psi")) > 1.0
    np.testing.assert_allclose(mirrored.states, original.states * MIRROR_STATE, rtol=0, atol=1e-9)


def test_halving_the_step_moves_the_60_s_end_position_by_less_than_1_mm(vehicle) -> None:
    """At the surface (the paper's missions) with surge thrust and a yaw moment."""
    model = build_plant(vehicle)
    tau = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.02])
    ends = []
    for dt in (DEFAULT_DT, DEFAULT_DT / 2):
        result = simulate(open_loop_rhs(model, tau), np.zeros(12), SimulationSettings(dt=dt, duration=60.0))
        ends.append(result.final_state[:3])
    assert np.linalg.norm(ends[0][:2]) > 0.5  # it travelled
    assert np.linalg.norm(ends[0] - ends[1]) < 1e-3
