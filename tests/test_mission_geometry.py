"""Guidance beyond the paper's missions: awkward bearings, a random tour, symmetry, robustness."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.mission import Mission
from bauv_cli.config.overrides import replaced
from bauv_cli.guidance.mission import guidance_settings, run_mission
from bauv_cli.metrics.legs import leg_table

pytestmark = pytest.mark.slow


def _mission(start, psi_deg, waypoints, max_time=300.0, **guidance) -> Mission:
    return Mission.model_validate(
        {
            "name": "test", "initial_state": {"position": list(start), "attitude_deg": [0, 0, psi_deg]},
            "waypoints": [list(w) for w in waypoints], "guidance": guidance,
            "simulation": {"max_time": max_time, "coast_time": 0.0},
        }
    )  # fmt: skip


def _reaches_every_waypoint(vehicle, mission):
    run = run_mission(vehicle, mission)
    table = leg_table(run)
    assert run.reached, run.reason
    for leg in table.legs:  # no orbit: an orbit adds laps of 2 pi R to a leg
        assert leg.real_distance < 2.0 * leg.ideal_distance + 8.0, leg
    return run, table


@pytest.mark.parametrize(
    "waypoint", [(-3.0, 0.0, 0.0), (0.0, 1.5, 0.0), (0.0, -1.5, 0.0)],
    ids=["3 m behind", "1.5 m to starboard", "1.5 m to port"],
)  # fmt: skip
def test_awkward_bearings_are_reached(vehicle, waypoint):
    _reaches_every_waypoint(vehicle, _mission((0.0, 0.0, 0.0), 0.0, [waypoint], max_time=120.0))


def test_a_random_tour_in_a_20_m_box_is_flown(vehicle):
    rng = np.random.default_rng(20261216)
    points = [(0.0, 0.0)]
    while len(points) < 11:
        p = tuple(rng.uniform(-10.0, 10.0, 2))
        if math.dist(p, points[-1]) > 1.0:
            points.append(p)
    waypoints = [(x, y, 0.0) for x, y in points[1:]]
    _reaches_every_waypoint(vehicle, _mission((0.0, 0.0, 0.0), 0.0, waypoints, max_time=900.0))


def _transformed(mission: Mission, shift=(0.0, 0.0), turn_deg=0.0, mirror=False) -> Mission:
    """Translate, rotate about the start (with psi0) or mirror about x-z (y, psi0 negated)."""
    start = np.array(mission.initial_state.position[:2])
    c, s = math.cos(math.radians(turn_deg)), math.sin(math.radians(turn_deg))

    def move(p):
        d = np.array(p[:2]) - start
        d = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
        if mirror:
            d[1] = -d[1]
        q = start + d + np.array(shift)
        return (float(q[0]), float(q[1]), p[2])

    psi = mission.initial_state.attitude_deg[2] + turn_deg
    return _mission(
        move(mission.initial_state.position), -psi if mirror else psi,
        [move(w) for w in mission.waypoints], max_time=mission.simulation.max_time,
        law=mission.guidance.law,
    )  # fmt: skip


@pytest.fixture(scope="module")
def table5_legs(vehicle):
    return _reaches_every_waypoint(vehicle, load_mission(builtin_missions()["paper-table5"]))[1]


@pytest.mark.parametrize(
    "transform", [{"shift": (10.0, -5.0)}, {"turn_deg": 60.0}, {"mirror": True}],
    ids=["translated", "rotated", "mirrored"],
)  # fmt: skip
def test_moved_missions_fly_the_same_legs(vehicle, table5_legs, transform):
    mission = _transformed(load_mission(builtin_missions()["paper-table5"]), **transform)
    _, table = _reaches_every_waypoint(vehicle, mission)
    assert table.average_efficiency == pytest.approx(table5_legs.average_efficiency, abs=1.5)
    for leg, reference in zip(table.legs, table5_legs.legs, strict=True):
        assert leg.arrival_time == pytest.approx(reference.arrival_time, abs=3.0)


#: The shipped guidance's thresholds for the built-in vehicle (config/mission.py; lead_time,
#: turn_radius, approach_distance from its turning-circle trial, guidance.characteristics);
#: each is moved by -50 % and +50 %.
DEFAULTS = {"deadband_deg": 10.0, "update_period": 0.5, "lead_time": 1.0, "turn_radius": 0.7634,
            "radius": 0.2, "sharp_turn_deg": 30.0, "approach_distance": 6.871}  # fmt: skip
NEIGHBOURS = [(name, factor * value) for name, value in DEFAULTS.items() for factor in (0.5, 1.5)]


def test_the_neighbours_are_those_of_the_shipped_defaults(vehicle):
    settings = guidance_settings(vehicle, load_mission(builtin_missions()["paper-table4"]))
    in_file_units = {**vars(settings), "deadband_deg": math.degrees(settings.deadband),
                     "sharp_turn_deg": math.degrees(settings.sharp_turn)}  # fmt: skip
    assert {name: in_file_units[name] for name in DEFAULTS} == pytest.approx(DEFAULTS)


@pytest.mark.parametrize("name", ["paper-table4", "paper-table5", "square"])
@pytest.mark.parametrize(("field", "value"), NEIGHBOURS, ids=[f"{n}={v:g}" for n, v in NEIGHBOURS])
def test_neighbouring_guidance_settings_still_reach_every_waypoint(vehicle, name, field, value):
    mission = load_mission(builtin_missions()[name])
    _reaches_every_waypoint(vehicle, replaced(mission, {f"guidance.{field}": value}))
