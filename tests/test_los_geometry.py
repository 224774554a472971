"""The los law's pure functions (bauv_cli.guidance.los) against hand-worked answers.

NED plane: x north, y east, headings from north toward east; starboard of a heading psi is
n = (-sin psi, cos psi). Every expected value below is worked out in the comment beside it
(closed forms with exact angles where possible: 3-4-5 triangles, 30/45/60 degrees).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bauv_cli.guidance.los import (
    MAX_CRAB,
    LegFrame,
    arc_then_line,
    committed_error,
    crab_heading,
    current_estimate,
    integral_step,
    los_course,
    shorter_turn_side,
    turn_centre_distance,
)
from bauv_cli.guidance.rules import inside_turning_circle
from bauv_cli.metrics.turn_limited import turn_limited_distance


def _wrapped_difference(a: float, b: float) -> float:
    """a - b wrapped to (-pi, pi] (written here, not taken from the code under test)."""
    return math.remainder(a - b, 2.0 * math.pi)


coordinate = st.floats(-50.0, 50.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


# -- LegFrame -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("start", "target", "direction", "length"),
    [
        ((0.0, 0.0), (10.0, 0.0), 0.0, 10.0),  # north
        ((0.0, 0.0), (0.0, 5.0), 0.5 * math.pi, 5.0),  # east
        ((1.0, 1.0), (-2.0, 1.0), math.pi, 3.0),  # south
        ((0.0, 0.0), (0.0, -7.0), -0.5 * math.pi, 7.0),  # west
        ((0.0, 0.0), (3.0, 4.0), math.atan2(4.0, 3.0), 5.0),  # a 3-4-5 leg east of north
        ((2.0, -1.0), (3.0, 0.0), 0.25 * math.pi, math.sqrt(2.0)),  # north-east
    ],
    ids=["north", "east", "south", "west", "3-4-5", "north-east"],
)
def test_leg_direction_and_length(start, target, direction, length):
    leg = LegFrame.between(start, target)
    assert leg.direction == pytest.approx(direction, abs=1e-12)
    assert leg.length == pytest.approx(length, rel=1e-12)
    assert (leg.x0, leg.y0, leg.x1, leg.y1) == (*start, *target)


@pytest.mark.parametrize(
    ("target", "point", "along", "cross"),
    [
        # heading north, starboard is east (+y)
        ((10.0, 0.0), (3.0, 2.0), 3.0, 2.0),
        ((10.0, 0.0), (3.0, -2.0), 3.0, -2.0),
        # heading east, starboard is south (-x): 1 m south is +1
        ((0.0, 10.0), (-1.0, 4.0), 4.0, 1.0),
        ((0.0, 10.0), (1.0, 4.0), 4.0, -1.0),
        # heading south, starboard is west (-y)
        ((-10.0, 0.0), (-3.0, -2.0), 3.0, 2.0),
        # heading west, starboard is north (+x)
        ((0.0, -10.0), (1.0, -4.0), 4.0, 1.0),
        # heading north-east, starboard is south-east (-1, 1)/sqrt2:
        # 2 m east is sqrt2 along and sqrt2 to starboard
        ((5.0, 5.0), (0.0, 2.0), math.sqrt(2.0), math.sqrt(2.0)),
        # behind the start (negative along) and on the line
        ((10.0, 0.0), (-2.0, 0.0), -2.0, 0.0),
    ],
    ids=["N stbd", "N port", "E stbd", "E port", "S stbd", "W stbd", "NE stbd", "behind"],
)
def test_along_and_cross_signs_in_ned(target, point, along, cross):
    leg = LegFrame.between((0.0, 0.0), target)
    s, y_e = leg.along_and_cross(*point)
    assert s == pytest.approx(along, abs=1e-12)
    assert y_e == pytest.approx(cross, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    start=st.tuples(coordinate, coordinate),
    target=st.tuples(coordinate, coordinate),
    point=st.tuples(coordinate, coordinate),
    shift=st.tuples(coordinate, coordinate),
    turn=angle,
)
def test_along_and_cross_are_invariant_under_translation_and_rotation(start, target, point, shift, turn):
    if math.dist(start, target) < 0.1:
        return
    c, s = math.cos(turn), math.sin(turn)

    def moved(p):
        return (c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1])

    leg, moved_leg = LegFrame.between(start, target), LegFrame.between(moved(start), moved(target))
    assert moved_leg.length == pytest.approx(leg.length, rel=1e-9)
    assert _wrapped_difference(moved_leg.direction, leg.direction + turn) == pytest.approx(0.0, abs=1e-9)
    assert moved_leg.along_and_cross(*moved(point)) == pytest.approx(leg.along_and_cross(*point), abs=1e-9)
    # mirrored about the x axis (y -> -y): the same along, the cross-track error to the other side
    mirrored = LegFrame.between((start[0], -start[1]), (target[0], -target[1]))
    along, cross = leg.along_and_cross(*point)
    assert mirrored.along_and_cross(point[0], -point[1]) == pytest.approx((along, -cross), abs=1e-9)


# -- los_course -----------------------------------------------------------------------------------
NORTH_LEG = LegFrame.between((0.0, 0.0), (100.0, 0.0))
EAST_LEG = LegFrame.between((0.0, 0.0), (0.0, 100.0))


def test_on_the_line_the_course_is_the_leg_direction():
    assert los_course(NORTH_LEG, 10.0, 0.0, 2.0) == pytest.approx(0.0, abs=1e-12)
    assert los_course(EAST_LEG, 0.0, 40.0, 2.0) == pytest.approx(0.5 * math.pi, abs=1e-12)
    south_west = LegFrame.between((5.0, 5.0), (-5.0, -5.0))
    assert los_course(south_west, 0.0, 0.0, 3.0) == pytest.approx(-0.75 * math.pi, abs=1e-12)


@pytest.mark.parametrize(
    ("leg", "point", "lookahead", "expected"),
    [
        # 2 m to starboard (east) of a north leg, lookahead 2 m: steer 45 deg to port
        (NORTH_LEG, (10.0, 2.0), 2.0, -0.25 * math.pi),
        # 2 m to port: 45 deg to starboard
        (NORTH_LEG, (10.0, -2.0), 2.0, 0.25 * math.pi),
        # 2 sqrt3 m to starboard with 2 m: atan(sqrt3) = 60 deg to port
        (NORTH_LEG, (10.0, 2.0 * math.sqrt(3.0)), 2.0, -math.pi / 3.0),
        # 1 m south (starboard) of an east leg, lookahead sqrt3 m: 90 - 30 deg (toward north)
        (EAST_LEG, (-1.0, 30.0), math.sqrt(3.0), math.pi / 3.0),
    ],
    ids=["N 2 stbd", "N 2 port", "N 60 deg", "E 30 deg"],
)
def test_off_the_line_the_course_is_direction_minus_atan(leg, point, lookahead, expected):
    assert los_course(leg, *point, lookahead) == pytest.approx(expected, abs=1e-12)


def test_the_offset_shifts_the_course_as_atan_of_the_corrected_error():
    # y_e = 1.5 m, offset 0.5 m, Delta = 2 m: atan(2/2) = 45 deg to port
    assert los_course(NORTH_LEG, 10.0, 1.5, 2.0, offset=0.5) == pytest.approx(-0.25 * math.pi, abs=1e-12)
    # y_e = 1 m, offset 0.5, Delta = 2: atan(1.5 / 2) = atan(3/4), the 3-4-5 angle
    assert los_course(NORTH_LEG, 10.0, 1.0, 2.0, offset=0.5) == pytest.approx(
        -math.atan2(3.0, 4.0), abs=1e-12
    )
    # an offset that cancels the error: the leg direction
    assert los_course(NORTH_LEG, 10.0, 1.0, 2.0, offset=-1.0) == pytest.approx(0.0, abs=1e-12)


def test_within_the_lookahead_of_the_end_the_course_is_the_bearing_of_the_waypoint():
    leg = LegFrame.between((0.0, 0.0), (10.0, 0.0))
    # 1.5 m short of the end (< 2 m lookahead), 0.5 m west: bearing atan2(-0.5, 1.5) = -atan(1/3)
    assert los_course(leg, 8.5, 0.5, 2.0) == pytest.approx(math.atan2(-0.5, 1.5), abs=1e-12)
    # the offset does not apply there
    assert los_course(leg, 8.5, 0.5, 2.0, offset=1.7) == pytest.approx(math.atan2(-0.5, 1.5), abs=1e-12)
    # 3 m short of the end, 3 m east: the waypoint is 45 deg to port
    assert los_course(leg, 7.0, 3.0, 4.0) == pytest.approx(-0.25 * math.pi, abs=1e-12)
    # just outside the pursuit zone (the last lookahead) the line law holds: 2.5 m short, 1 m east,
    # Delta 2 -> -atan(1/2)
    assert los_course(leg, 7.5, 1.0, 2.0) == pytest.approx(-math.atan(0.5), abs=1e-12)


# -- integral_step ----------------------------------------------------------------------------------
def test_zero_kappa_has_no_integral():
    assert integral_step(3.0, 1.0, 2.0, 0.0, 0.5) == 0.0
    assert integral_step(0.0, -4.0, 2.0, 0.0, 10.0) == 0.0


@pytest.mark.parametrize("cross", [0.3, -0.3, 2.0, -5.0])
def test_the_integral_follows_the_sign_of_the_cross_track_error(cross):
    grown = integral_step(0.0, cross, 2.0, 0.5, 0.1)
    assert math.copysign(1.0, grown) == math.copysign(1.0, cross) and grown != 0.0


def test_one_step_by_hand():
    # Delta 2, y_e 1, kappa 0.5, y_int 2: rate = 2 * 1 / (4 + (1 + 1)^2) = 0.25; dt 0.1 -> 2.025
    assert integral_step(2.0, 1.0, 2.0, 0.5, 0.1) == pytest.approx(2.025, abs=1e-15)
    # Delta 3, y_e -1, kappa 1, y_int 0: rate = 3 * -1 / (9 + 1) = -0.3; dt 0.5 -> -0.15
    assert integral_step(0.0, -1.0, 3.0, 1.0, 0.5) == pytest.approx(-0.15, abs=1e-15)


@settings(max_examples=200, deadline=None)
@given(
    integral=st.floats(-20.0, 20.0),
    cross=st.floats(-10.0, 10.0),
    lookahead=st.floats(0.5, 5.0),
    kappa=st.floats(0.05, 2.0),
    steps=st.integers(1, 50),
)
def test_anti_windup_keeps_the_offset_within_the_lookahead(integral, cross, lookahead, kappa, steps):
    y_int = max(-lookahead / kappa, min(lookahead / kappa, integral))
    for _ in range(steps):
        y_int = integral_step(y_int, cross, lookahead, kappa, 5.0)
        assert abs(kappa * y_int) <= lookahead * (1.0 + 1e-12)


def test_a_long_step_saturates_at_the_lookahead():
    # Delta 2, kappa 0.5: the bound is y_int = 4 (kappa y_int = Delta)
    assert integral_step(0.0, 1.0, 2.0, 0.5, 1e6) == pytest.approx(4.0, abs=1e-12)
    assert integral_step(0.0, -1.0, 2.0, 0.5, 1e6) == pytest.approx(-4.0, abs=1e-12)


# -- crab_heading -------------------------------------------------------------------------------
@pytest.mark.parametrize("course", [0.0, 0.3, -2.0, math.pi])
def test_still_water_and_a_current_along_the_course_need_no_crab(course):
    assert _wrapped_difference(crab_heading(course, (0.0, 0.0), 0.7), course) == pytest.approx(0.0, abs=1e-12)
    along = (0.2 * math.cos(course), 0.2 * math.sin(course))
    assert _wrapped_difference(crab_heading(course, along, 0.7), course) == pytest.approx(0.0, abs=1e-12)
    against = (-0.2 * math.cos(course), -0.2 * math.sin(course))
    assert _wrapped_difference(crab_heading(course, against, 0.7), course) == pytest.approx(0.0, abs=1e-12)


def test_a_cross_current_is_crabbed_into_on_the_right_side():
    # course north, current 0.1 m/s toward east, U = 0.2 m/s: head asin(1/2) = 30 deg west of north
    assert crab_heading(0.0, (0.0, 0.1), 0.2) == pytest.approx(-math.pi / 6.0, abs=1e-12)
    # current toward west: 30 deg east of north
    assert crab_heading(0.0, (0.0, -0.1), 0.2) == pytest.approx(math.pi / 6.0, abs=1e-12)
    # course east, current toward north: head 30 deg south of east, 120 deg
    assert crab_heading(0.5 * math.pi, (0.1, 0.0), 0.2) == pytest.approx(2.0 * math.pi / 3.0, abs=1e-12)
    # course north, a current of 0.1 toward east with 0.1 against: the crab uses the cross part only
    assert crab_heading(0.0, (-0.1, 0.1), 0.2) == pytest.approx(-math.pi / 6.0, abs=1e-12)


def test_the_crab_is_limited_to_max_crab():
    # a 0.3 m/s current across a 0.2 m/s vehicle cannot be crabbed out: 80 deg into it
    assert math.degrees(MAX_CRAB) == pytest.approx(80.0)
    assert crab_heading(0.0, (0.0, 0.3), 0.2) == pytest.approx(-math.radians(80.0), abs=1e-12)
    assert crab_heading(0.0, (0.0, -0.3), 0.2) == pytest.approx(math.radians(80.0), abs=1e-12)
    assert crab_heading(1.0, (0.0, 0.0), 0.0) == 1.0  # no speed through the water: no crab


@settings(max_examples=300, deadline=None)
@given(course=angle, toward=angle, current=st.floats(0.0, 0.5), speed=st.floats(0.1, 1.5))
def test_the_velocity_triangle_makes_good_the_course(course, toward, current, speed):
    v = (current * math.cos(toward), current * math.sin(toward))
    if abs(current * math.sin(toward - course)) > 0.98 * speed * math.sin(MAX_CRAB):
        return  # beyond the crab limit the triangle has no solution
    psi = crab_heading(course, v, speed)
    ground = (speed * math.cos(psi) + v[0], speed * math.sin(psi) + v[1])
    # parallel: no component across the course
    assert -ground[0] * math.sin(course) + ground[1] * math.cos(course) == pytest.approx(0.0, abs=1e-9)
    # and the crab is the smaller of the two solutions: the heading within 90 deg of the course
    assert abs(_wrapped_difference(psi, course)) < 0.5 * math.pi


# -- arc_then_line / shorter_turn_side ------------------------------------------------------------
R = 1.0


@pytest.mark.parametrize(
    ("target", "side", "expected"),
    [
        # 2R abeam to starboard of the starboard circle's centre (0, R): departure heading
        # pi/2 + asin(1/2) = 120 deg, tangent sqrt(4 - 1) R
        ((0.0, 3.0), 1, (2.0 * math.pi / 3.0 + math.sqrt(3.0)) * R),
        # the same target on the port circle (centre (0, -R), target 4R from it): departure
        # pi/2 - asin(1/4), reached turning to port by 2 pi - (pi/2 - asin(1/4))
        ((0.0, 3.0), -1, (1.5 * math.pi + math.asin(0.25)) * R + math.sqrt(15.0) * R),
        # (R, R): on the starboard circle itself: no path that side
        ((1.0, 1.0), 1, math.inf),
        # (R, R) on the port circle: from (0, -R) the target is (R, 2R) away, tangent 2R,
        # departure atan(2) - atan(1/2) = atan(3/4), reached turning to port by 2 pi - atan(3/4)
        ((1.0, 1.0), -1, (2.0 * math.pi - math.atan2(3.0, 4.0)) * R + 2.0 * R),
        # D = 4 directly behind: centre (0, R), target (-4, -R) from it, tangent 4; departure
        # -pi + 2 atan(1/4), i.e. a turn of pi + 2 atan(1/4)
        ((-4.0, 0.0), 1, (math.pi + 2.0 * math.atan(0.25)) * R + 4.0),
        ((-4.0, 0.0), -1, (math.pi + 2.0 * math.atan(0.25)) * R + 4.0),
        # the centre of the starboard circle, a point inside it
        ((0.0, 1.0), 1, math.inf),
        ((0.5, 1.2), 1, math.inf),
    ],
    ids=[
        "abeam 3R stbd",
        "abeam 3R port",
        "(R,R) stbd",
        "(R,R) port",
        "behind stbd",
        "behind port",
        "centre",
        "inside",
    ],
)
def test_arc_then_line_closed_forms(target, side, expected):
    length = arc_then_line(0.0, 0.0, 0.0, target, R, side)
    if math.isinf(expected):
        assert math.isinf(length)
    else:
        assert length == pytest.approx(expected, abs=1e-12)


def test_arc_then_line_closed_forms_elsewhere():
    # the abeam case moved to (2, -1) heading east (pi/2): starboard is south, the target 3R
    # south of the vehicle: 120 deg of turn and a tangent of sqrt3 R
    assert arc_then_line(2.0, -1.0, 0.5 * math.pi, (-1.0, -1.0), R, 1) == pytest.approx(
        (2.0 * math.pi / 3.0 + math.sqrt(3.0)) * R, abs=1e-12
    )
    # a radius of 2: the target 3 radii abeam to port of a vehicle heading south
    assert arc_then_line(0.0, 0.0, math.pi, (0.0, 6.0), 2.0, -1) == pytest.approx(
        2.0 * (2.0 * math.pi / 3.0 + math.sqrt(3.0)), abs=1e-12
    )


@pytest.mark.parametrize("distance", [5.0, 4.0, 2.5])
@pytest.mark.parametrize("side", [1, -1])
def test_a_target_straight_ahead_on_a_unit_circle_is_its_distance(distance, side):
    # centre (0, side R), target (D, -side R) from it, tangent D, departure heading 0: no arc
    assert arc_then_line(0.0, 0.0, 0.0, (distance, 0.0), R, side) == pytest.approx(distance, abs=1e-12)


# (a bug found by this test and fixed: for a target dead ahead the departure heading came out one
# rounding below psi, and the modulo turned it into a full circle)


@pytest.mark.parametrize(
    ("distance", "radius"), [(1.0, 1.0), (5.0, 0.3), (13.3, 0.7634), (7.0, 1.0)]
)  # fmt: skip
def test_a_target_straight_ahead_needs_no_arc_for_any_radius(distance, radius):
    assert arc_then_line(0.0, 0.0, 0.0, (distance, 0.0), radius, 1) == pytest.approx(distance, abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(x=coordinate, y=coordinate, psi=angle, tx=coordinate, ty=coordinate, radius=st.floats(0.2, 3.0))
def test_arc_then_line_is_mirror_symmetric(x, y, psi, tx, ty, radius):
    for side in (1, -1):
        here = arc_then_line(x, y, psi, (tx, ty), radius, side)
        there = arc_then_line(x, -y, -psi, (tx, -ty), radius, -side)
        if math.isinf(here):
            assert math.isinf(there)
        else:
            assert there == pytest.approx(here, rel=1e-9, abs=1e-9)


def test_shorter_turn_side():
    # 3R abeam to starboard: (2pi/3 + sqrt3) R = 3.83 R against (3pi/2 + asin(1/4)) R + sqrt15 R = 8.84 R
    assert shorter_turn_side(0.0, 0.0, 0.0, (0.0, 3.0), R) == 1
    assert shorter_turn_side(0.0, 0.0, 0.0, (0.0, -3.0), R) == -1
    # (R, R) is on the starboard circle: only the port path exists
    assert shorter_turn_side(0.0, 0.0, 0.0, (1.0, 1.0), R) == -1
    assert shorter_turn_side(0.0, 0.0, 0.0, (1.0, -1.0), R) == 1
    # ahead and a little to port, heading east: port (toward north)
    assert shorter_turn_side(0.0, 0.0, 0.5 * math.pi, (1.0, 5.0), R) == -1


def _outside_both_circles(rng, radius):
    while True:
        x, y, psi = rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-math.pi, math.pi)
        target = (x + rng.uniform(-8, 8), y + rng.uniform(-8, 8))
        if all(turn_centre_distance(x, y, psi, target, radius, side) > radius + 1e-3 for side in (1, -1)):
            return x, y, psi, target


def test_arc_then_line_agrees_with_the_turn_limited_distance():
    """100 random poses and targets outside both circles: min over sides, r = 1e-6 m.

    turn_limited_distance stops at the acceptance disc, r short of the target along the final
    line: the arc-then-line length is that plus r.
    """
    rng = np.random.default_rng(1818)
    r = 1e-6
    for _ in range(100):
        radius = rng.uniform(0.3, 2.0)
        x, y, psi, target = _outside_both_circles(rng, radius)
        shortest = min(arc_then_line(x, y, psi, target, radius, side) for side in (1, -1))
        reference = turn_limited_distance(x, y, psi, target, r, radius) + r
        assert shortest == pytest.approx(reference, abs=1e-6), (x, y, psi, target, radius)


# -- committed_error, current_estimate, turn_centre_distance -------------------------------------
@pytest.mark.parametrize(
    ("error", "side", "expected"),
    [
        (0.5, 0, 0.5), (-3.0, 0, -3.0),  # no side: as it is
        (0.5, 1, 0.5), (-0.5, -1, -0.5), (0.0, -1, 0.0),  # the same sign: as it is
        (-3.0, 1, 2.0 * math.pi - 3.0),  # starboard committed: 3 rad to port is 2 pi - 3 to starboard
        (3.0, -1, 3.0 - 2.0 * math.pi),
        (-0.1, 1, 2.0 * math.pi - 0.1),
    ],
)  # fmt: skip
def test_committed_error(error, side, expected):
    assert committed_error(error, side) == pytest.approx(expected, abs=1e-15)


def test_current_estimate_weights():
    previous = (0.05, -0.02)
    # weight 0 keeps the estimate
    assert current_estimate(previous, (0.3, 0.1), 0.0, 0.2, 0.0) == previous
    # weight 1: ground (0.3, 0.1) - 0.2 (cos 0, sin 0) = (0.1, 0.1)
    assert current_estimate(previous, (0.3, 0.1), 0.0, 0.2, 1.0) == pytest.approx((0.1, 0.1), abs=1e-15)
    # heading east at 0.5 m/s, over ground (0.1, 0.3): the current is (0.1, -0.2)
    assert current_estimate((0.0, 0.0), (0.1, 0.3), 0.5 * math.pi, 0.5, 1.0) == pytest.approx(
        (0.1, -0.2), abs=1e-15
    )
    # weight 1/2 halfway from the previous to the measured
    assert current_estimate((0.0, 0.0), (0.3, 0.1), 0.0, 0.2, 0.5) == pytest.approx((0.05, 0.05), abs=1e-15)


def test_straight_swimming_in_a_known_current_recovers_it():
    current, heading, speed, weight = (0.12, -0.07), 0.8, 0.6, 0.2
    ground = (speed * math.cos(heading) + current[0], speed * math.sin(heading) + current[1])
    estimate = (0.0, 0.0)
    for n in range(1, 101):
        estimate = current_estimate(estimate, ground, heading, speed, weight)
        left = (1.0 - weight) ** n  # the share of the current not yet seen after n updates
        assert estimate == pytest.approx((current[0] * (1 - left), current[1] * (1 - left)), abs=1e-12)
    assert estimate == pytest.approx(current, abs=1e-9)


def test_turn_centre_distance_closed_form():
    # at (1, 2) heading east: the starboard centre is R south, (0.5, 2); the target (3.5, 6)
    # is (3, 4) from it: 5 m; the port centre (1.5, 2) is (2, 4) from it: sqrt 20
    assert turn_centre_distance(1.0, 2.0, 0.5 * math.pi, (3.5, 6.0), 0.5, 1) == pytest.approx(5.0, abs=1e-12)
    assert turn_centre_distance(1.0, 2.0, 0.5 * math.pi, (3.5, 6.0), 0.5, -1) == pytest.approx(
        math.sqrt(20.0), abs=1e-12
    )
    # heading north from the origin with R = 1: the starboard centre (0, 1)
    assert turn_centre_distance(0.0, 0.0, 0.0, (0.0, 1.0), 1.0, 1) == pytest.approx(0.0, abs=1e-15)
    assert turn_centre_distance(0.0, 0.0, 0.0, (0.0, 1.0), 1.0, -1) == pytest.approx(2.0, abs=1e-15)


# -- inside_turning_circle (rules) ------------------------------------------------------------------
@pytest.mark.parametrize(
    ("distance", "error_deg", "inside"),
    [
        (0.99, 30.0, True), (1.01, 30.0, False),  # 2 R sin 30 deg = 1 m for R = 1
        (1.7, -60.0, True), (1.75, -60.0, False),  # 2 sin 60 deg = 1.732
        (1.99, 90.0, True), (2.01, 90.0, False),  # abeam: the diameter
        (1.9, 150.0, True), (2.1, -170.0, False),  # behind: sin taken as 1
        (0.5, 0.0, False),  # dead ahead is never inside
    ],
)  # fmt: skip
def test_inside_turning_circle_closed_form(distance, error_deg, inside):
    assert inside_turning_circle(distance, math.radians(error_deg), 1.0) is inside


def test_inside_turning_circle_agrees_with_the_turn_centre_distance():
    """Up to 90 deg off the bow: d < 2 R sin|e| exactly when the target is within R of the centre."""
    rng = np.random.default_rng(7)
    for _ in range(500):
        radius, psi = rng.uniform(0.3, 2.0), rng.uniform(-math.pi, math.pi)
        distance, error = rng.uniform(0.01, 3.0 * radius), rng.uniform(-0.5 * math.pi, 0.5 * math.pi)
        if abs(distance - 2.0 * radius * math.sin(abs(error))) < 1e-9:
            continue
        target = (distance * math.cos(psi + error), distance * math.sin(psi + error))
        side = 1 if error > 0 else -1
        centre = turn_centre_distance(0.0, 0.0, psi, target, radius, side)
        assert inside_turning_circle(distance, error, radius) is (centre < radius)
