"""Guidance rules (Eqs. 51-53, Figure 10) as pure functions, and the turning side."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from bauv_cli.config.mission import Guidance
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.guidance.rules import (
    GuidanceSettings,
    approach_deadband,
    biased_flapping,
    desired_heading,
    distance_to,
    heading_error,
    inside_turning_circle,
    paper_rule,
    proportional_rule,
    turn_sign,
    wrap_angle,
)
from bauv_cli.propulsion.fin_load import fin_load_model
from bauv_cli.propulsion.flapping import flapping_case
from bauv_cli.simulation.swim import build_swim_model, run_swim

DEG = math.pi / 180.0


def _settings(**changes) -> GuidanceSettings:
    return GuidanceSettings.from_file(Guidance(**changes), 1.0)


def test_desired_heading_and_distance_by_hand():
    # Table 4: from (1, 0) to (-5, 15): atan2(15, -6) = 111.80 deg, 16.1555 m
    assert desired_heading(1.0, 0.0, -5.0, 15.0) == pytest.approx(math.radians(111.8014), abs=1e-6)
    assert distance_to(1.0, 0.0, 0.0, -5.0, 15.0, 0.0) == pytest.approx(16.1555, abs=1e-4)
    # heading -90 deg: the error is 201.8 deg, wrapped to -158.2 deg (a turn to port)
    assert heading_error(math.radians(111.8014), -math.pi / 2) == pytest.approx(
        math.radians(-158.1986), abs=1e-6
    )


@given(st.floats(-1e3, 1e3, allow_nan=False))
def test_wrapped_angles_lie_in_the_half_open_interval(angle):
    wrapped = wrap_angle(angle)
    assert -math.pi < wrapped <= math.pi
    assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-9)
    assert math.isclose(math.sin(wrapped), math.sin(angle), abs_tol=1e-9)


def test_wrap_keeps_pi_and_maps_minus_pi_to_pi():
    assert wrap_angle(math.pi) == pytest.approx(math.pi)
    assert wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)


def test_turning_circle_geometry():
    # the circle's centre is R abeam; a target at (d, e) is inside iff d < 2 R sin|e|
    r = 1.0
    for d, e in ((0.5, 30 * DEG), (1.5, 60 * DEG), (1.99, 89 * DEG), (0.3, 170 * DEG)):
        centre = np.array([0.0, r])  # turning to starboard (+y) from heading +x
        target = d * np.array([math.cos(abs(e)), math.sin(abs(e))])
        inside_by_distance = np.linalg.norm(target - centre) < r
        if abs(e) <= math.pi / 2:
            assert inside_turning_circle(d, e, r) == inside_by_distance
    assert inside_turning_circle(1.5, 170 * DEG, r)  # behind counts as abeam: open it first
    assert not inside_turning_circle(2.5, 170 * DEG, r)


def test_paper_rule_cases():
    s = _settings()
    assert paper_rule(s, 5 * DEG, 10.0).case == 1  # inside the dead-band: full range
    assert paper_rule(s, 5 * DEG, 10.0).frequency == 2.0
    sharp = paper_rule(s, 60 * DEG, 10.0)
    assert sharp.case == 2 and sharp.frequency == 3.5  # starboard, turn frequency
    assert paper_rule(s, -60 * DEG, 10.0).case == 3
    gentle = paper_rule(s, 20 * DEG, 10.0)
    assert gentle.case == 2 and gentle.frequency == 2.0  # below the sharp-turn error
    assert paper_rule(s, 60 * DEG, 1.0).case == 1  # inside the turning circle: open it
    # the predicted error e - T r: turning fast toward the target already, fly straight
    assert paper_rule(s, 20 * DEG, 10.0, mean_yaw_rate=20 * DEG).case == 1
    # ... and brake when the prediction overshoots
    assert paper_rule(s, 5 * DEG, 10.0, mean_yaw_rate=40 * DEG).case == 3


def test_paper_rule_side_follows_the_turn_sign():
    flipped = GuidanceSettings.from_file(Guidance(), -1.0)
    assert paper_rule(flipped, 60 * DEG, 10.0).case == 3


def test_approach_deadband():
    s = _settings()
    assert approach_deadband(s, 10.0) == pytest.approx(10 * DEG)
    assert approach_deadband(s, 2.0) == pytest.approx(math.asin(0.05))  # asin(r / 2d)
    assert approach_deadband(s, 0.3) == pytest.approx(10 * DEG)  # never looser than 10 deg
    assert approach_deadband(_settings(approach_distance=0.0), 2.0) == pytest.approx(10 * DEG)


def test_biased_flapping_is_table3_at_fifteen_degrees():
    for bias, case in ((15 * DEG, "starboard"), (-15 * DEG, "port")):
        law, table = biased_flapping(bias, 2.0), flapping_case("sideways", case, 2.0)
        assert law.amplitude == pytest.approx(table.amplitude)
        assert law.phase == pytest.approx(table.phase)
        assert law.bias == pytest.approx(table.bias)


@given(st.floats(-0.3, 0.3))
def test_biased_flapping_starts_at_neutral_and_stays_in_range(bias):
    law = biased_flapping(bias, 2.0)  # FlappingParameters validates both
    assert abs(law.amplitude) + abs(law.bias) <= math.radians(30.0) + 1e-12


def test_proportional_rule():
    s = _settings(law="proportional")
    assert proportional_rule(s, 0.0, 0.0).case == 1
    small = proportional_rule(s, 5 * DEG, 0.0)
    assert small.bias == pytest.approx(5 * DEG) and small.amplitude == pytest.approx(25 * DEG)
    assert proportional_rule(s, 90 * DEG, 0.0).bias == pytest.approx(15 * DEG)  # saturated
    damped = proportional_rule(s, 10 * DEG, 10 * DEG)  # 10 - 0.5 * 10 = 5 deg
    assert damped.bias == pytest.approx(5 * DEG)


def test_turn_sign_of_the_shipped_fin_matches_a_free_swim(vehicle):
    """A starboard (case 2) bias turns the free vehicle toward increasing psi."""
    sign = turn_sign(fin_load_model(vehicle), 3.5)
    model = build_swim_model(vehicle)
    run = run_swim(
        model, (0.0,) * 6, (0.7, 0, 0, 0, 0, 0), [(0.0, flapping_case("sideways", "starboard", 3.5))],
        SimulationSettings(duration=6.0),
    )  # fmt: skip
    turned = run.final_state[5] - run.state("psi")[0]
    assert sign == 1.0
    assert math.copysign(1.0, turned) == sign and abs(turned) > math.radians(45.0)
