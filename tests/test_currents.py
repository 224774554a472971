"""Ocean currents (issue 11, item 1): the hydrodynamics see the water's velocity.

The state's nu is the velocity relative to the water (docs/model.md, "Currents"), so a uniform
current leaves every body-frame equation as in still water and only carries the vehicle along:
the motion relative to the water must be the still-water motion (Galilean invariance).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.errors import InputError
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.mission import Mission
from bauv_cli.config.overrides import replaced
from bauv_cli.config.scenario import Current
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.kernels import pack_current
from bauv_cli.dynamics.plant import build_plant, vehicle_derivatives
from bauv_cli.dynamics.reference import reference_vehicle_derivatives
from bauv_cli.guidance.mission import run_mission
from bauv_cli.propulsion.flapping import flapping_case, flapping_off
from bauv_cli.simulation.swim import build_swim_model, current_array, run_swim
from tests.helpers import run_bauv

TABLE4 = builtin_missions()["paper-table4"]


def _mission_in(current: dict) -> Mission:
    data = load_mission(TABLE4).model_dump()
    data["environment"] = {"current": current}
    return Mission.model_validate(data)


@pytest.mark.parametrize("shear", [(0.0, 0.0), (0.05, -0.08)])
def test_plant_kernel_in_a_current_matches_the_matrix_form(vehicle, shear):
    model = build_plant(vehicle, surface_radiation_damping=True)
    current = pack_current((0.21, -0.13), shear)
    rng = np.random.default_rng(21)
    for _ in range(200):
        eta = np.r_[
            rng.normal(size=2), rng.uniform(-0.12, 0.5), rng.uniform(-0.7, 0.7, 2), rng.uniform(-3, 3)
        ]
        nu = rng.normal(size=6) * [1.0, 0.3, 0.3, 1.0, 1.0, 1.0]
        tau = rng.normal(size=6) * 5.0
        compiled = vehicle_derivatives(model, eta, nu, tau, current)
        reference = reference_vehicle_derivatives(model, eta, nu, tau, current)
        assert np.max(np.abs(compiled - reference)) <= 1e-10 * np.max(np.abs(reference))


def test_a_uniform_current_changes_only_the_ground_track_kinematics(vehicle):
    """In the body frame a uniform current adds nothing: d nu_r/dt is the still-water one."""
    model = build_plant(vehicle)
    current = pack_current((0.3, 0.1), (0.0, 0.0))
    eta, nu, tau = (
        np.array([1.0, 2.0, 0.05, 0.1, -0.2, 0.7]),
        np.array([0.5, 0.1, 0, 0.2, 0.1, 0.3]),
        np.ones(6),
    )
    moving, still = (
        vehicle_derivatives(model, eta, nu, tau, current),
        vehicle_derivatives(model, eta, nu, tau),
    )
    np.testing.assert_array_equal(moving[3:], still[3:])
    np.testing.assert_allclose(moving[:3] - still[:3], [0.3, 0.1, 0.0], atol=1e-15)


def test_with_the_fin_off_the_vehicle_drifts_with_the_current(vehicle):
    model = build_swim_model(vehicle)
    current = current_array(Current(speed=0.4, direction_deg=30.0))
    settings = SimulationSettings(duration=20.0)
    eta0 = [1.0, -2.0, 0.5, 0.0, 0.0, 0.3]
    args = (model, eta0, np.zeros(6), [(0.0, flapping_off("sideways"))], settings)
    still, moving = run_swim(*args), run_swim(*args, current=current)
    drift = moving.states[:, :2] - still.states[:, :2]
    expected = moving.time[:, None] * 0.4 * np.array([math.cos(math.radians(30)), math.sin(math.radians(30))])
    np.testing.assert_allclose(drift, expected, atol=1e-9)  # (it also glides as it rises: 1.3 m)
    np.testing.assert_allclose(moving.states[:, 2:], still.states[:, 2:], atol=1e-12)


@pytest.mark.parametrize("controller", ["pd", "ideal"])
def test_a_mission_flown_in_a_uniform_current_moves_as_in_still_water_relative_to_it(vehicle, controller):
    """Galilean invariance: the still-water mission's fin commands, flown in a current."""
    mission = load_mission(TABLE4)
    mission = replaced(mission, {"simulation.limb_controller": controller})
    flown = run_mission(vehicle, mission)
    assert flown.reached
    model = build_swim_model(vehicle, controller=controller)
    sim = mission.simulation
    settings = SimulationSettings(dt=sim.dt, output_rate=sim.output_rate, duration=flown.result.final_time)
    eta0 = mission.initial_state.eta
    replay = run_swim(model, eta0, np.zeros(6), list(flown.schedule), settings)
    np.testing.assert_array_equal(replay.states, flown.result.states[:, : replay.states.shape[1]])
    current = current_array(Current(speed=0.3, direction_deg=60.0))
    moving = run_swim(model, eta0, np.zeros(6), list(flown.schedule), settings, current=current)
    carried = moving.time[:, None] * current[:2]
    assert np.max(np.abs(moving.states[:, :2] - carried - replay.states[:, :2])) < 1e-9
    assert np.max(np.abs(moving.states[:, 2:] - replay.states[:, 2:])) < 1e-9


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
def test_open_loop_runs_are_galilean_invariant(vehicle, mode):
    model = build_swim_model(vehicle)
    settings = SimulationSettings(duration=20.0)
    args = (
        model,
        [1, 0, 0, 0, 0, -math.pi / 2],
        np.zeros(6),
        [(0.0, flapping_case(mode, "full", 2.0))],
        settings,
    )
    still = run_swim(*args)
    current = current_array(Current(speed=0.25, direction_deg=-120.0))
    moving = run_swim(*args, current=current)
    assert (
        np.max(np.abs(moving.states[:, :2] - moving.time[:, None] * current[:2] - still.states[:, :2])) < 1e-9
    )
    assert np.max(np.abs(moving.states[:, 2:] - still.states[:, 2:])) < 1e-9
    assert np.max(np.abs(moving.outputs - still.outputs)) < 1e-9


def test_guidance_in_a_cross_current_reaches_the_waypoint(vehicle):
    run = run_mission(vehicle, _mission_in({"speed": 0.2, "direction_deg": 0.0}))
    assert run.reached and run.arrivals[0].time < 120.0


def test_a_current_faster_than_the_vehicle_says_why_the_waypoint_was_not_reached(vehicle):
    mission = _mission_in({"speed": 1.0, "direction_deg": 0.0})
    mission = replaced(mission, {"simulation.max_time": 30.0})
    run = run_mission(vehicle, mission)
    assert not run.reached
    assert "current of 1 m/s toward 0 deg" in run.reason and "max_time = 30 s ran out" in run.reason


@pytest.mark.parametrize(
    "current, field",
    [({"speed": -0.1}, "environment.current.speed"), ({"speed": 9.0}, "environment.current.speed"),
     ({"shear": 2.0}, "environment.current.shear"), ({"spead": 0.1}, "environment.current.spead")],
)  # fmt: skip
def test_bad_currents_are_refused_with_their_field(tmp_path, current, field):
    import yaml

    data = load_mission(TABLE4).model_dump(mode="json")
    data["environment"] = {"current": current}
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(data))
    from bauv_cli.config.loading import load_mission as load

    with pytest.raises(InputError) as error:
        load(path)
    assert error.value.field == field
    result = run_bauv(["validate", str(path)])
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    assert field in result.stderr
