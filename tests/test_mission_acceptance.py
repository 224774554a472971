"""Set 3 with the shipped vehicle and guidance: the acceptance of the missions issue.

Every expected value here comes from the paper (Tables 4-5) or from the issue's bands, never
from the code under test.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.mission import Mission
from bauv_cli.guidance.mission import run_mission
from bauv_cli.metrics.legs import leg_table

pytestmark = pytest.mark.slow


def _fly(vehicle, mission: Mission):
    run = run_mission(vehicle, mission)
    return run, leg_table(run)


@pytest.fixture(scope="module")
def table4(vehicle):
    return _fly(vehicle, load_mission(builtin_missions()["paper-table4"]))


@pytest.fixture(scope="module")
def table5(vehicle):
    return _fly(vehicle, load_mission(builtin_missions()["paper-table5"]))


@pytest.fixture(scope="module")
def square(vehicle):
    return _fly(vehicle, load_mission(builtin_missions()["square"]))


def _no_orbit(run, table):
    """No leg flies more than twice its ideal distance (an orbit adds laps of 2 pi R)."""
    for leg in table.legs:
        assert leg.reached, (run.name, leg)
        assert leg.real_distance < 2.0 * leg.ideal_distance, (run.name, leg)


def test_table4_is_reproduced(table4):
    run, table = table4
    (leg,) = table.legs
    assert leg.reached
    assert 18.0 <= leg.arrival_time <= 54.0  # the paper's 36 s +- 50 %
    assert 75.0 <= leg.efficiency <= 95.0  # the paper's 83.96 %
    assert leg.accuracy <= 0.2 + 1e-9
    assert leg.ideal_distance == pytest.approx(16.1555, abs=1e-4)  # Table 4's I_D
    _no_orbit(run, table)


def test_table5_is_reproduced(table5):
    run, table = table5
    assert [leg.reached for leg in table.legs] == [True] * 4
    for leg, ideal in zip(table.legs, (16.1555, 15.8114, 15.8114, 15.8114), strict=True):
        assert leg.ideal_distance == pytest.approx(ideal, abs=1e-4)  # Table 5's I_D
        assert leg.accuracy <= 0.2 + 1e-9
        assert leg.efficiency >= 70.0
    assert 80.0 <= table.average_efficiency <= 95.0  # the paper's 85.1 %
    _no_orbit(run, table)


def test_square_is_flown(square):
    run, table = square
    assert run.reached
    _no_orbit(run, table)


def test_the_fin_follows_its_command_on_every_mission(table4, table5, square):
    for run, _ in (table4, table5, square):
        assert run.tracking.beta_peak < math.radians(5.0), run.name


def test_no_shipped_mission_leaves_lighthills_range(table4, table5, square):
    """The flow along the fin never reverses on a shipped mission (docs/model.md)."""
    for run, _ in (table4, table5, square):
        assert run.fin_flow.reversed_fraction == 0.0, run.name


def test_real_distance_is_the_integrated_speed(table5):
    """R_D (Eq. 54) integrated with the states equals the polyline of the samples."""
    run, table = table5
    xyz = run.result.states[:, :3]
    polyline = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))))
    assert run.path_length[-1] == pytest.approx(polyline[-1], rel=1e-3)
    for leg in table.legs:
        assert leg.efficiency == pytest.approx(100.0 * leg.ideal_distance / leg.real_distance)


def test_the_fin_stops_after_the_last_waypoint_and_the_vehicle_coasts(table4):
    run, table = table4
    (leg,) = table.legs
    assert run.result.final_time == pytest.approx(leg.arrival_time + run.coast_time, abs=0.01)
    late = run.result.time > leg.arrival_time + 1.0
    assert np.max(np.abs(run.result.output("beta")[late])) < 1e-9
    assert leg.accuracy_after_coast is not None and leg.accuracy_after_coast > leg.accuracy
