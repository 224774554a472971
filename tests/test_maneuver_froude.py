"""Froude similarity of the manoeuvring trials (issue 17, item 5): the paper's vehicle scaled by k,
flown at frequencies x 1/sqrt(k) with times and steps x sqrt(k), gives the same non-dimensional
figures of merit (lengths / L, overshoot angles) within 1 %."""

from __future__ import annotations

import math

import pytest

from bauv_cli.config.loading import load_vehicle
from bauv_cli.config.scaling import scale_vehicle
from bauv_cli.guidance.maneuver import ManeuverSettings, run_trial

LENGTHS = ("advance", "transfer", "tactical_diameter", "steady_radius")


def _figures(k: float) -> tuple[dict, dict, float]:
    vehicle = load_vehicle() if k == 1.0 else scale_vehicle(load_vehicle(), k)
    tau = math.sqrt(k)
    figures = {}
    for kind in ("turning-circle", "zigzag"):
        settings = ManeuverSettings(
            kind=kind, frequency=2.0 / tau, dt=0.004 * tau, output_rate=50.0 / tau, steady_window=20.0 * tau
        )  # the turn frequency is Froude-scaled by the trial itself: 3.5 sqrt(0.6446 / L) Hz
        run = run_trial(vehicle, settings)
        assert run.settled, run.reason
        figures[kind] = run.figures
    return figures["turning-circle"], figures["zigzag"], vehicle.hull.l


@pytest.mark.slow
@pytest.mark.parametrize("k", [0.55, 2.0])
def test_scaled_vehicles_turn_and_zigzag_alike(k):
    circle, zigzag, length = _figures(1.0)
    scaled_circle, scaled_zigzag, scaled_length = _figures(k)
    assert scaled_length == pytest.approx(k * length, rel=1e-12)
    for name in LENGTHS:
        assert scaled_circle[name] / scaled_length == pytest.approx(circle[name] / length, rel=0.01), name
    assert scaled_circle["time_to_180"] / math.sqrt(k) == pytest.approx(circle["time_to_180"], rel=0.01)
    for scaled, original in zip(scaled_zigzag["overshoot_deg"][:2], zigzag["overshoot_deg"][:2], strict=True):
        assert scaled == pytest.approx(original, rel=0.01)
    assert scaled_zigzag["period"] / math.sqrt(k) == pytest.approx(zigzag["period"], rel=0.01)
