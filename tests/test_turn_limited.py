"""The turn-limited distance (bauv_cli.metrics.turn_limited) against answers worked out by hand.

Frame: NED plane, x north, y east, psi from x toward y; a starboard turn from psi = 0 has its
centre at (0, R), a port turn at (0, -R).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.metrics.turn_limited import grid_minimum, turn_limited_distance

R = 0.76


def tangent_closed_form(target: tuple[float, float], r: float, side: float) -> float:
    """Arc to the tangent point, then the tangent to the target, minus r (pose at the origin, psi 0).

    Seen from the turning centre C, the vehicle starts at angle a_S and the target lies at a_T
    and distance rho; the tangent point is phi = acos(R / rho) back from the target along the
    motion, so the turn is beta - phi with beta = a_T - a_S measured along the motion; the
    tangent is sqrt(rho^2 - R^2) long.
    """
    cx, cy = 0.0, side * R
    a_s = math.atan2(-cy, -cx)
    a_t = math.atan2(target[1] - cy, target[0] - cx)
    rho = math.hypot(target[0] - cx, target[1] - cy)
    beta = (side * (a_t - a_s)) % (2 * math.pi)  # a starboard turn runs counterclockwise in (x, y)
    theta = (beta - math.acos(R / rho)) % (2 * math.pi)
    return R * theta + math.sqrt(rho * rho - R * R) - r


def test_straight_ahead_is_the_distance_less_the_radius():
    assert turn_limited_distance(0.0, 0.0, 0.0, (10.0, 0.0), 0.2, R) == pytest.approx(9.8, abs=1e-12)
    # any pose: 2 m heading north-east toward a target on that line
    d = turn_limited_distance(1.0, 2.0, math.pi / 4, (1.0 + 3.0, 2.0 + 3.0), 0.5, R)
    assert d == pytest.approx(math.hypot(3.0, 3.0) - 0.5, abs=1e-9)


@pytest.mark.parametrize("r", [1e-6, 1e-3, 0.05])
def test_a_target_on_the_circle_abeam_is_the_quarter_arc_to_the_disc(r):
    # (R, R) is on the starboard circle, a quarter turn on. The arc enters the disc a chord r
    # earlier (the angle 2 asin(r / 2R)); a line leaving the circle earlier is longer (its
    # length grows with the turn left out, by hand: dL/d(delta) > 0 once Q is outside the disc).
    expected = R * (math.pi / 2 - 2 * math.asin(r / (2 * R)))
    assert turn_limited_distance(0.0, 0.0, 0.0, (R, R), r, R) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("distance", [2.0 * R + 0.01, 5.0, 20.0])
@pytest.mark.parametrize("r", [1e-6, 0.2])
def test_a_target_behind_turns_past_half_a_turn_then_runs_the_distance(distance, r):
    # Centre (0, R), target (-D, 0): the tangent from the centre is sqrt(D^2 + R^2 - R^2) = D
    # long, and the line through the target is reached after pi + 2 atan(R / D) (the circle
    # offsets the vehicle to starboard, so it turns past pi to aim back across the x axis).
    expected = R * (math.pi + 2.0 * math.atan(R / distance)) + distance - r
    assert turn_limited_distance(0.0, 0.0, 0.0, (-distance, 0.0), r, R) == pytest.approx(expected, abs=1e-9)


def test_a_target_abeam_far_out_matches_the_tangent_construction():
    y = 3.0
    rho = y - R
    expected = R * (math.pi - math.acos(R / rho)) + math.sqrt(rho * rho - R * R) - 0.2
    assert turn_limited_distance(0.0, 0.0, 0.0, (0.0, y), 0.2, R) == pytest.approx(expected, abs=1e-9)
    assert tangent_closed_form((0.0, y), 0.2, 1.0) == pytest.approx(expected, abs=1e-12)


def test_mirroring_the_target_across_the_heading_gives_the_same_distance():
    rng = np.random.default_rng(18)
    for x, y in rng.uniform(-8.0, 8.0, size=(40, 2)):
        a = turn_limited_distance(0.0, 0.0, 0.0, (x, y), 0.2, R)
        b = turn_limited_distance(0.0, 0.0, 0.0, (x, -y), 0.2, R)
        assert a == pytest.approx(b, abs=1e-9), (x, y)


def test_moving_and_rotating_the_whole_picture_changes_nothing():
    base = turn_limited_distance(0.0, 0.0, 0.0, (-2.0, 3.0), 0.2, R)
    angle, shift = 1.1, np.array([4.0, -7.0])
    rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    target = rotation @ np.array([-2.0, 3.0]) + shift
    moved = turn_limited_distance(*shift, angle, tuple(target), 0.2, R)
    assert moved == pytest.approx(base, abs=1e-9)


def test_never_shorter_than_the_straight_distance_less_the_radius():
    rng = np.random.default_rng(7)
    for x, y, psi in zip(*rng.uniform(-6.0, 6.0, size=(2, 200)), rng.uniform(-4, 4, 200), strict=True):
        d = turn_limited_distance(0.0, 0.0, psi, (x, y), 0.3, R)
        assert d >= math.hypot(x, y) - 0.3 - 1e-12


def test_inside_the_disc_already_is_zero_and_depth_stretches_the_path():
    assert turn_limited_distance(0.0, 0.0, 2.0, (0.1, -0.1), 0.2, R) == 0.0
    planar = turn_limited_distance(0.0, 0.0, 0.0, (-5.0, 0.0), 0.2, R)
    assert turn_limited_distance(0.0, 0.0, 0.0, (-5.0, 0.0), 0.2, R, dz=3.0) == pytest.approx(
        math.hypot(planar, 3.0), abs=1e-12
    )


def test_a_target_inside_the_starboard_circle_is_reached_by_the_port_turn():
    # (0.3, 0.5) is 0.40 m from the starboard centre (0, R): inside it by more than r, and the
    # arc passes 0.36 m > r from it. The port turn's tangent construction reaches it.
    target = (0.3, 0.5)
    assert math.hypot(0.3, 0.5 - R) < R - 0.2
    expected = tangent_closed_form(target, 0.2, -1.0)
    assert turn_limited_distance(0.0, 0.0, 0.0, target, 0.2, R) == pytest.approx(expected, abs=1e-9)
    assert grid_minimum(np.zeros(2), 0.0, np.array(target), 0.2, R, 1.0) == math.inf


def test_a_target_inside_the_circle_near_the_arc_is_reached_by_the_arc():
    # (R - 0.05, R): 0.05 m inside the starboard circle at the quarter turn, r = 0.2: the arc
    # enters the disc where its distance to the target is r (law of cosines at the centre).
    r, target = 0.2, (R - 0.05, R)
    rho = R - 0.05  # seen from the centre (0, R) the target is at the quarter turn's angle
    half = math.acos((R * R + rho * rho - r * r) / (2 * R * rho))
    assert turn_limited_distance(0.0, 0.0, 0.0, target, r, R) == pytest.approx(
        R * (math.pi / 2 - half), abs=1e-12
    )


def test_the_grid_and_its_zoom_find_the_tangent_closed_form():
    # Targets whose disc neither the straight line ahead nor either arc touches: on each side
    # the minimum is the tangent construction; the grid alone (0.05 deg, zoomed) must find it.
    rng = np.random.default_rng(3)
    checked = 0
    for x, y in rng.uniform(-10.0, 10.0, size=(200, 2)):
        r = 0.2
        clear = all(math.hypot(x, y - s * R) - R > r for s in (1.0, -1.0))
        if not clear or (x > 0 and abs(y) <= r):
            continue
        for side in (1.0, -1.0):
            found = grid_minimum(np.zeros(2), 0.0, np.array([x, y]), r, R, side)
            assert found == pytest.approx(tangent_closed_form((x, y), r, side), abs=1e-9), (x, y, side)
        expected = min(tangent_closed_form((x, y), r, s) for s in (1.0, -1.0))
        assert turn_limited_distance(0.0, 0.0, 0.0, (x, y), r, R) == pytest.approx(expected, abs=1e-9)
        checked += 1
    assert checked > 150


def test_bad_radii_are_refused():
    with pytest.raises(ValueError):
        turn_limited_distance(0.0, 0.0, 0.0, (1.0, 0.0), 0.2, 0.0)
