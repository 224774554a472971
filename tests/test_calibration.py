"""The fin calibration: free swimming (shipped), the towed closed form, the stability criterion."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from bauv_cli.config.errors import SimulationError
from bauv_cli.propulsion.fin_load import caudal_fin_load, fin_load_model
from bauv_cli.simulation.calibration import (
    TARGET_CRUISE_SPEED,
    SwimMetrics,
    calibrate_span,
    free_swim_metrics,
)
from bauv_cli.simulation.stability import criterion, sway_yaw_stability
from tests.helpers import vehicle_with
from tests.towed_calibration import calibrate_fin_virtual_mass

DOCS = Path(__file__).parent.parent / "docs"


@pytest.fixture(scope="module")
def shipped(vehicle):
    return free_swim_metrics(vehicle)


def test_shipped_fin_cruises_straight_at_the_calibration_target(vehicle, shipped):
    """The file's span is `bauv calibrate`'s: full range 2 Hz swims straight at U*."""
    assert shipped.straight
    assert shipped.cruise_speed == pytest.approx(TARGET_CRUISE_SPEED, rel=2e-3)
    # acceptance of the missions issue: 0.53-1.0 m/s without circling
    assert 0.53 <= shipped.cruise_speed <= 1.0
    assert abs(shipped.sideslip_deg) < 1.0


def test_shipped_fin_follows_its_command_and_turns(shipped):
    assert shipped.tracking_error_deg < 5.0
    assert 0.2 < shipped.turn_yaw_rate < 1.5  # starboard bias turns to starboard (psi grows)
    assert 0.3 < shipped.turn_radius < 2.0
    assert shipped.peak_limb_force < 200.0  # Table A1's rated force


def test_docs_calibration_matches_the_shipped_vehicle(vehicle):
    """docs/calibration.json is `bauv calibrate --out docs` for the shipped vehicle."""
    document = json.loads((DOCS / "calibration.json").read_text())
    assert document["schema"] == "bauv.calibration/2"
    assert document["target_speed"] == TARGET_CRUISE_SPEED
    assert vehicle.fin.span == pytest.approx(document["span"], abs=5e-5)
    assert vehicle.fin.beta_c == 1.0
    assert "| **effective span s (`fin.span`)** |" in (DOCS / "calibration.md").read_text()


def _metrics(span, speed, straight=True):
    return SwimMetrics(span, 0.14, speed, straight, math.inf, 0, 0, 0, 0, 1, 0, 0, 0)


def test_calibration_needs_a_straight_bracket(vehicle):
    circling = [_metrics(0.04, 0.5, straight=False), _metrics(0.06, 0.76), _metrics(0.08, 0.95)]
    with pytest.raises(SimulationError, match=r"enclose the cruise 0\.6"):
        calibrate_span(vehicle, circling, target_speed=0.6)
    with pytest.raises(SimulationError, match=r"enclose the cruise 1\.2"):
        calibrate_span(vehicle, circling, target_speed=1.2)


def test_towed_closed_form_calibration_balances_the_drag(lighthill_vehicle):
    """The closed-form towed calibration (F10): the load integrated over a cycle, towed at U*."""
    result = calibrate_fin_virtual_mass(lighthill_vehicle)
    model = fin_load_model(vehicle_with(lighthill_vehicle, fin={"beta_c": result.beta_c}))
    speed, amplitude, omega = result.target_speed, result.amplitude, 2 * math.pi * 2.0
    n = 4000
    thrust = 0.0
    for t in np.arange(n) / n * (2 * math.pi / omega):
        beta = amplitude * math.sin(omega * t)
        beta_dot = amplitude * omega * math.cos(omega * t)
        beta_ddot = -amplitude * omega**2 * math.sin(omega * t)
        e_axis = np.array([-math.cos(beta), math.sin(beta), 0.0])
        n_plate = np.array([math.sin(beta), math.cos(beta), 0.0])
        force, _ = caudal_fin_load(
            model,
            e_axis,
            n_plate,
            np.array([0, 0, -beta_dot]),
            np.array([0, 0, -beta_ddot]),
            np.array([speed, 0, 0, 0, 0, 0]),
        )
        thrust += force[0] / n
    drag = 0.5035464 * speed**2  # -X_uu U^2 with X_uu = -1/2 rho C_d A_f (Eq. 46)
    assert thrust == pytest.approx(drag, rel=1e-6)


def test_bad_closed_form_request_is_refused(vehicle):
    with pytest.raises(ValueError):
        calibrate_fin_virtual_mass(vehicle, target_speed=-1.0)
    with pytest.raises(ValueError, match="no thrust"):
        calibrate_fin_virtual_mass(vehicle, target_speed=50.0)


def test_criterion_by_hand():
    # C = Y_v (N_r - m x_g U) - N_v (Y_r - m U)
    assert criterion(4.0, 0.0, 0.5, (-3.0, 0.1, -3.0, 0.5)) == pytest.approx(-3.0 * 0.5 + 3.0 * (0.1 - 2.0))


def test_the_hull_alone_is_directionally_unstable_and_the_fin_stabilises_it(vehicle):
    s = sway_yaw_stability(vehicle, 0.5)
    # the hull's derivatives are Table A3's at u = U (Y_uv = -6.5211, N_uv from Eq. 41)
    assert s.hull[0] == pytest.approx(-6.5211 * 0.5, rel=1e-3)
    assert s.C_hull < 0.0  # Munk moment: unstable
    assert s.C > 0.0  # the fin's lateral reaction: stable at 0.5 m/s
    assert s.fin[0] < 0.0 and s.fin[3] < 0.0  # the fin damps sway and yaw
