"""The free-swimming vehicle: plant and propulsion coupled."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.settings import SimulationSettings
from bauv_cli.propulsion.controller import build_propulsion_model
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_flow_report, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case, flapping_off
from bauv_cli.simulation.swim import (
    SWIM_OUTPUT_NAMES,
    build_swim_model,
    captive_time_series,
    limb_reports,
    run_swim,
)


@pytest.fixture(scope="module")
def pd_model(vehicle):
    return build_swim_model(vehicle, controller="pd")


def test_sideways_free_swim_is_straight_at_a_paper_like_cruise(pd_model):
    """The missions issue's acceptance: full range 2 Hz sideways, free, 0.53-1.0 m/s, no circle.

    From the paper's start (1, 0, 0), psi = -90 deg, 60 s with the default pd limbs. The span
    was calibrated on a 30 s swim from psi = 0 (docs/calibration.md); this is another start and
    twice the time, and the band is the issue's, not the calibration target.
    """
    result = run_swim(
        pd_model, [1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2], [0.0] * 6,
        [(0.0, flapping_case("sideways", "full", 2.0))], SimulationSettings(duration=60.0),
    )  # fmt: skip
    late = result.time > 30.0
    speed = np.hypot(np.gradient(result.state("x"), result.time), np.gradient(result.state("y"), result.time))
    assert 0.53 <= float(np.mean(speed[late])) <= 1.0
    psi = result.state("psi")
    assert float(np.max(np.abs(psi[late] + math.pi / 2))) < math.radians(5.0)  # straight on
    assert float(np.max(np.abs(result.state("x") - 1.0))) < 0.5  # along -y, as started


def test_port_and_starboard_bias_mirror_the_trajectory(pd_model):
    settings = SimulationSettings(duration=4.0)

    def run(case: str):
        return run_swim(pd_model, [0.0] * 6, [0.3, 0, 0, 0, 0, 0],
                        [(0.0, flapping_case("sideways", case, 3.5))], settings)  # fmt: skip

    starboard, port = run("starboard"), run("port")
    # mirror about the x-z plane: y, phi, psi, v, p, r change sign
    mirror = np.array([1, -1, 1, -1, 1, -1, 1, -1, 1, -1, 1, -1], dtype=float)
    diff = starboard.states[:, :12] * mirror - port.states[:, :12]
    assert float(np.max(np.abs(diff))) < 1e-9
    # starboard bias turns the nose to starboard (psi grows), as Table 3's naming needs
    assert starboard.state("psi")[-1] > 0.0 > port.state("psi")[-1]


def test_stopping_the_fin_lets_the_buoyant_vehicle_float_up(pd_model):
    result = run_swim(
        pd_model, [0.0, 0.0, 0.5, 0.0, 0.0, 0.0], [0.4, 0, 0, 0, 0, 0],
        [(0.0, flapping_case("sideways", "full", 2.0)), (1.0, flapping_off())],
        SimulationSettings(duration=12.0),
    )  # fmt: skip
    beta = result.output("beta")
    assert float(np.max(np.abs(beta[result.time > 3.0]))) < math.radians(0.5)
    assert result.state("z")[-1] < 0.1  # back at the surface (floats with z ~ 0.035 m)
    assert any(r.name.startswith("schedule@") for r in result.events)


def test_every_run_reports_the_actuator_demand(vehicle, pd_model):
    result = run_swim(pd_model, [0.0] * 6, [0.0] * 6,
                      [(0.0, flapping_case("sideways", "full", 2.0))],
                      SimulationSettings(duration=2.0))  # fmt: skip
    report, tracking = limb_reports(vehicle, result.output)
    assert tracking.beta_peak > 0.0  # pd limbs starting at rest lag the reference
    assert not report.speed_ok and report.speed_ratio > 15


def test_a_step_too_long_for_the_limb_gains_is_refused(vehicle):
    from bauv_cli.config.errors import InputError
    from tests.helpers import vehicle_with

    stiff = build_swim_model(vehicle_with(vehicle, mechanism={"kp": 1e8}))
    with pytest.raises(InputError, match=r"mechanism\.kp") as error:
        run_swim(stiff, [0.0] * 6, [0.0] * 6, [(0.0, flapping_case("sideways", "full", 2.0))],
                 SimulationSettings(duration=1.0))  # fmt: skip
    assert "dt <= 0.0001" in error.value.message


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize("controller", ["ideal", "pd"])
def test_fin_axial_flow_is_the_towing_speed_along_the_fin(vehicle, mode, controller):
    """Towed straight at U (no rotation): V_O = (U, 0, 0) and the fin axis e has e_x = -cos(beta)
    cos(alpha) (it points aft), so the flow along the fin is U cos(beta) for alpha = 0; backing
    (U < 0) reverses it everywhere, which the flow report counts."""
    propulsion = build_propulsion_model(
        vehicle, CaudalFinLoad(fin_load_model(vehicle)), controller=controller
    )
    settings = SimulationSettings(duration=1.0, output_rate=250.0)
    for speed in (0.4, -0.3):
        generator = FlappingGenerator.start(flapping_case(mode, "full", 2.0))
        rows = captive_time_series(propulsion, generator, (speed, 0, 0, 0, 0, 0), settings)
        beta = rows[:, 1 + SWIM_OUTPUT_NAMES.index("beta")]
        flow = rows[:, 1 + SWIM_OUTPUT_NAMES.index("fin_axial_flow")]
        tolerance = 1e-12 if controller == "ideal" else 2e-3 * abs(speed)  # pd: alpha ~ 0
        np.testing.assert_allclose(flow, speed * np.cos(beta), atol=tolerance)
        report = fin_flow_report(flow)
        assert report.reversed_fraction == (1.0 if speed < 0 else 0.0)
        assert (report.warning() is None) == (speed > 0)
