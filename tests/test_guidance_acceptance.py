"""Issue 18's acceptance, measured: the default guidance law flies any planar mission.

* the shipped tour field test (``missions/campaign-tours.yaml``: 100 random tours, seed 18):
  every tour reached, no leg with R_D > 2x its turn-limited distance, turn-limited efficiency
  median >= 90 % and p10 >= 78 %, and a speed made good no lower than the paper law's on the
  same tours;
* the square and Table 4 in currents of 0.15, 0.3 and 0.45 m/s toward 8 directions: every
  waypoint reached, mean E_rel >= 80 % up to 0.3 m/s and >= 70 % at 0.45 m/s;
* the lawnmower survey (``missions/lawnmower.yaml``): on each line, from 2 m after its start
  to its end waypoint, the time-weighted cross-track RMS from the line <= 0.3 m.

The thresholds are the issue's, not ours; the numbers these runs give are in docs/results.md.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from bauv_cli.campaigns.tours import draw_tour, tour_overrides
from bauv_cli.config.campaign import Campaign
from bauv_cli.config.loading import load_mission, load_vehicle, read_yaml_mapping
from bauv_cli.config.overrides import replaced
from bauv_cli.dynamics.plant import build_plant
from bauv_cli.guidance.mission import run_mission
from bauv_cli.metrics.legs import leg_table

MISSIONS = Path(__file__).resolve().parent.parent / "missions"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


@pytest.fixture(scope="module")
def plant(vehicle):
    """The vehicle's plant, built once for the module's missions (as a campaign builds it once)."""
    return build_plant(vehicle)


def _tour_missions():
    spec = Campaign.model_validate(read_yaml_mapping(MISSIONS / "campaign-tours.yaml")).tours
    base = load_mission(MISSIONS / "tour-base.yaml")
    for index in range(spec.count):
        tour = draw_tour(spec, index)
        yield replaced(
            base, {path.removeprefix("mission."): value for path, value in tour_overrides(spec, tour)}
        )


def _flown_legs(vehicle, mission, plant):
    run = run_mission(vehicle, mission, plant=plant)
    return run.reached, leg_table(run).legs


@pytest.fixture(scope="module")
def tours_flown(vehicle, plant):
    """Each shipped tour flown with the default law and with the paper law: (reached, legs)."""
    flown = []
    for mission in _tour_missions():
        assert mission.guidance.law == "los"  # the shipped default
        paper = replaced(mission, {"guidance.law": "paper"})
        flown.append((_flown_legs(vehicle, mission, plant), _flown_legs(vehicle, paper, plant)))
    return flown


def _made_good(legs):
    done = [leg for leg in legs if leg.reached]
    return sum(leg.ideal_distance for leg in done) / sum(
        leg.arrival_time - leg.departure_time for leg in done
    )


@pytest.mark.slow
def test_the_default_law_flies_the_tour_field_test(tours_flown):
    reached = [los[0] for los, _ in tours_flown]
    assert all(reached), f"{reached.count(False)} of {len(reached)} tours not reached"
    legs = [leg for los, _ in tours_flown for leg in los[1]]
    efficiency = np.array([leg.turn_limited_efficiency for leg in legs])
    assert np.median(efficiency) >= 90.0
    assert np.percentile(efficiency, 10) >= 78.0
    assert _made_good(legs) >= _made_good([leg for _, paper in tours_flown for leg in paper[1]])


@pytest.mark.slow
def test_no_leg_of_the_tour_field_test_goes_round(tours_flown):
    go_arounds = [
        (tour, leg.index)
        for tour, (los, _) in enumerate(tours_flown)
        for leg in los[1]
        if leg.real_distance > 2.0 * leg.turn_limited_distance
    ]
    assert go_arounds == []


def _in_current(name: str, speed: float, direction: float):
    mission = load_mission(MISSIONS / f"{name}.yaml")
    return replaced(
        mission,
        {
            "guidance.law": "los",  # Table 4 pins the paper law; the acceptance is the default's
            "environment.current.speed": speed,
            "environment.current.direction_deg": direction,
            "simulation.max_time": 1500.0,
        },
    )


@pytest.mark.slow
@pytest.mark.parametrize("name", ["square", "paper-table4"])
@pytest.mark.parametrize(("speed", "least_mean"), [(0.15, 80.0), (0.3, 80.0), (0.45, 70.0)])
def test_the_default_law_reaches_every_waypoint_in_a_current(vehicle, plant, name, speed, least_mean):
    efficiencies = []
    for direction in range(0, 360, 45):
        ok, flown = _flown_legs(vehicle, _in_current(name, speed, float(direction)), plant)
        assert ok, f"{name} in {speed} m/s toward {direction} deg: not reached"
        efficiencies += [leg.efficiency for leg in flown]
    assert np.mean(efficiencies) >= least_mean


def _line_rms(run, start, end, t0, t1, skip=2.0):
    """Time-weighted cross-track RMS from the line start-end, from ``skip`` m along it to t1."""
    time, x, y = run.result.time, run.result.state("x"), run.result.state("y")
    a, b = np.asarray(start[:2]), np.asarray(end[:2])
    unit = (b - a) / np.linalg.norm(b - a)
    along = (x - a[0]) * unit[0] + (y - a[1]) * unit[1]
    cross = -(x - a[0]) * unit[1] + (y - a[1]) * unit[0]
    inside = (time >= t0) & (time <= t1) & (along >= skip)
    t, e = time[inside], cross[inside]
    return math.sqrt(np.sum(0.5 * (e[1:] ** 2 + e[:-1] ** 2) * np.diff(t)) / (t[-1] - t[0]))


@pytest.mark.slow
def test_the_default_law_holds_the_lines_of_a_lawnmower_survey(vehicle, plant):
    mission = load_mission(MISSIONS / "lawnmower.yaml")
    run = run_mission(vehicle, mission, plant=plant)
    assert run.reached
    arrivals = {a.leg: a.time for a in run.arrivals}
    for line in range(6):
        first, last = 2 * line, 2 * line + 1  # a line runs from waypoint 2k to waypoint 2k + 1
        rms = _line_rms(
            run, mission.waypoints[first], mission.waypoints[last], arrivals[first], arrivals[last]
        )
        assert rms <= 0.3, f"line {line + 1}: cross-track RMS {rms:.3f} m"
