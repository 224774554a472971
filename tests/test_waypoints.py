"""Eqs. 51-53 in one place (simulation/waypoints.py): floats and arrays alike, every caller the same."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.simulation import waypoints


def test_floats_in_floats_out_with_known_values():
    assert waypoints.distance_to(1.0, 2.0, 3.0, 4.0, 6.0, 15.0) == 13.0  # 3, 4, 12
    assert type(waypoints.distance_to(0.0, 0.0, 0.0, 1.0, 1.0, 1.0)) is float
    assert waypoints.desired_heading(0.0, 0.0, 1.0, 1.0) == pytest.approx(math.pi / 4)
    assert waypoints.heading_error(-3.0, 3.0) == pytest.approx(2 * math.pi - 6.0)
    assert waypoints.wrap_angle(-math.pi) == pytest.approx(math.pi)
    assert type(waypoints.wrap_angle(1.0)) is float


def test_arrays_give_what_each_float_gives():
    rng = np.random.default_rng(3)
    x, y, z, psi = rng.normal(scale=10.0, size=(4, 50))
    x_d, y_d, z_d = rng.normal(scale=10.0, size=(3, 50))
    psi_d = waypoints.desired_heading(x, y, x_d, y_d)
    error = waypoints.heading_error(psi_d, psi)
    distance = waypoints.distance_to(x, y, z, x_d, y_d, z_d)
    for k in range(50):
        assert psi_d[k] == pytest.approx(math.atan2(y_d[k] - y[k], x_d[k] - x[k]), abs=1e-15)
        assert error[k] == pytest.approx(waypoints.heading_error(float(psi_d[k]), float(psi[k])), abs=1e-12)
        assert -math.pi < error[k] <= math.pi
        expected = math.dist((x[k], y[k], z[k]), (x_d[k], y_d[k], z_d[k]))
        assert distance[k] == pytest.approx(expected, rel=1e-14)


def test_the_guidance_and_the_events_use_this_module():
    from bauv_cli.guidance import rules
    from bauv_cli.simulation import events

    assert rules.distance_to is waypoints.distance_to and rules.heading_error is waypoints.heading_error
    assert rules.desired_heading is waypoints.desired_heading
    assert events.distance_from_state is waypoints.distance_from_state
