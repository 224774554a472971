"""The paper's 2 s update (issue 18, item 6): the study script and the mechanism it documents.

docs/model.md, "The paper's 2 s update", explains why the `paper` law loses efficiency at a 2 s
update and why the law is not changed. These tests pin the figures that argument rests on
(turn per update against the dead-band, the lagging reversal, the missed passes at 2 s and
none at 0.5 s) and check the study script's own geometry against closed forms, so a change
of the law or the vehicle that moves them shows up here. Expected values come from geometry,
the dead-band and the issue's bands, not from the code under test.
"""

from __future__ import annotations

import importlib.util
import itertools
import math
import statistics
import sys
from pathlib import Path

import pytest

from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.guidance.characteristics import vehicle_characteristics
from bauv_cli.guidance.mission import guidance_settings
from bauv_cli.guidance.rules import decide
from bauv_cli.propulsion.flapping import SIDEWAYS, flapping_case

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "update_period_study.py"
DEADBAND_DEG = 10.0  # the shipped guidance.deadband_deg


@pytest.fixture(scope="module")
def study():
    spec = importlib.util.spec_from_file_location("update_period_study", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    yield module
    sys.modules.pop(spec.name, None)


@pytest.fixture(scope="module")
def settings(vehicle):
    return guidance_settings(vehicle, load_mission(builtin_missions()["paper-table4"]))


# -- the script's geometry (closed forms) ---------------------------------------------------
def test_arc_then_line_is_the_straight_line_for_a_target_ahead(study):
    assert study.arc_then_line((0.0, 0.0), 0.0, (10.0, 0.0), 0.8) == pytest.approx(10.0, abs=1e-3)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_arc_then_line_quarter_circle_then_line(study, side):
    # heading north (+x); a quarter turn of radius R ends at (R, side R) heading +-y, from
    # where a target L further on is straight ahead: the path is pi R / 2 + L
    radius, length = 0.8, 3.0
    target = (radius, side * (radius + length))
    expected = 0.5 * math.pi * radius + length
    assert study.arc_then_line((0.0, 0.0), 0.0, target, radius) == pytest.approx(expected, abs=1e-3)


def test_a_wider_turn_never_shortens_the_turn_limited_path(study):
    paths = [study.arc_then_line((1.0, 0.0), math.radians(-90.0), (-5.0, 15.0), r) for r in (0.5, 1.0, 1.5)]
    assert paths == sorted(paths)
    assert paths[0] > math.dist((1.0, 0.0), (-5.0, 15.0))


def test_rule_names_follow_the_command(study, settings):
    straight = flapping_case(SIDEWAYS, 1, settings.cruise_frequency)
    port = flapping_case(SIDEWAYS, 3, settings.turn_frequency)
    starboard = flapping_case(SIDEWAYS, 2, settings.cruise_frequency)
    assert study.rule_name(straight, settings) == "straight"
    sign = "+" if settings.turn_sign > 0 else "-"
    other = "-" if sign == "+" else "+"
    assert study.rule_name(starboard, settings) == f"gentle {sign}"
    assert study.rule_name(port, settings) == f"sharp {other}"


@pytest.mark.parametrize("kind", ["horizon", "sharp", "predicted", "frequency"])
def test_the_changes_tried_leave_the_shipped_law_at_half_a_second(study, settings, kind):
    rule = study.candidate_rule(kind, 0.458)
    errors = [math.radians(a) for a in (-170, -60, -25, -12, -3, 0, 4, 15, 40, 120)]
    for error, distance, rate in itertools.product(errors, (0.3, 1.0, 4.0, 12.0), (-0.4, 0.0, 0.3)):
        assert rule(settings, error, distance, rate) == decide(settings, error, distance, rate)


def test_the_changes_tried_do_change_the_law_at_two_seconds(study, settings):
    from dataclasses import replace

    slow = replace(settings, update_period=2.0)
    rule = study.candidate_rule("sharp", 0.458)
    # a 40 deg error far out: the shipped law turns at 3.5 Hz, the candidate at the cruise
    # frequency, since 40 deg is less than 0.458 rad/s x 2 s = 52.5 deg
    error = math.radians(40.0)
    assert decide(slow, error, 12.0, 0.0).frequency == slow.turn_frequency
    assert rule(slow, error, 12.0, 0.0).frequency == slow.cruise_frequency


# -- the mechanism (flies the missions) -------------------------------------------------------
@pytest.mark.slow
def test_turn_per_update_is_several_deadbands_only_at_two_seconds(vehicle):
    rate = math.degrees(vehicle_characteristics(vehicle).steady_yaw_rate)
    assert rate * 0.5 < 1.5 * DEADBAND_DEG
    assert rate * 2.0 > 5.0 * DEADBAND_DEG


@pytest.fixture(scope="module")
def flown(study, vehicle):
    return {period: study.fly(vehicle, "paper-table5", period) for period in (0.5, 2.0)}


@pytest.mark.slow
def test_table5_at_two_seconds_misses_the_bands_that_half_a_second_meets(flown):
    _, quick, _ = flown[0.5]
    _, slow, _ = flown[2.0]
    assert quick.completed and slow.completed
    assert min(leg.efficiency for leg in quick.legs) >= 70.0
    assert 80.0 <= quick.average_efficiency <= 95.0
    assert slow.average_efficiency < 80.0
    assert min(leg.efficiency for leg in slow.legs) < 70.0


@pytest.mark.slow
def test_the_loops_at_two_seconds_are_missed_passes(study, flown):
    for period, (run, table, _) in flown.items():
        misses = {leg.index: study.missed_passes(run, leg, run.settings.radius) for leg in table.legs}
        if period == 0.5:
            assert all(not found for found in misses.values())
        else:
            low = [leg.index for leg in table.legs if leg.efficiency < 70.0]
            assert low and all(misses[index] for index in low)
            # a missed pass is a pass outside the acceptance radius but within a turning diameter
            for found in misses.values():
                assert all(run.settings.radius < closest < 2.0 * 0.7634 for _, closest in found)


@pytest.mark.slow
def test_gentle_turns_overshoot_the_band_at_two_seconds_only(flown):
    for period, (_, _, decisions) in flown.items():
        gentle = [d for d in decisions if d.rule.startswith("gentle") and d.hold >= 0.999 * period]
        gentle = [d for d in gentle if not math.isnan(d.next_error)]
        turn = statistics.median(abs(d.turn) for d in gentle)
        over = sum(1 for d in gentle if d.error * d.next_error < 0.0 and abs(d.next_error) > d.band)
        if period == 0.5:
            assert turn < DEADBAND_DEG and over < 0.2 * len(gentle)
        else:
            assert turn > 2.0 * DEADBAND_DEG and over > 0.5 * len(gentle)


@pytest.mark.slow
def test_after_a_reversal_the_heading_first_goes_on_the_old_way(study, flown):
    _, _, decisions = flown[2.0]
    first = []
    for before, now in itertools.pairwise(decisions):
        side = study.side_of(now.rule)
        if side and study.side_of(before.rule) == -side and before.leg == now.leg:
            first.append(side * now.turn)
    assert len(first) >= 10
    assert statistics.median(first) < 0.0  # the previous turn still wins the first 2 s
