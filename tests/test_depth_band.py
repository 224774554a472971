"""The band of stable oblique planes, the glide-angle depth reference and the 3-D decision rate
(issue 19, item 3, second round: docs/model.md, "Depth control (issue 19, item 3)")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bauv_cli.config.loading import load_vehicle, resolve_vehicle_file
from bauv_cli.config.mission import Mission
from bauv_cli.dynamics.plant import build_plant
from bauv_cli.guidance.depth import VerticalLeg
from bauv_cli.propulsion.controller import IDEAL, build_propulsion_model
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_load_model
from bauv_cli.simulation.stability import mode_stability, plane_angle_stability

DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def trimmed():
    vehicle = load_vehicle(resolve_vehicle_file("bauv-trimmed"))
    plant = build_plant(vehicle)
    propulsion = build_propulsion_model(vehicle, CaudalFinLoad(fin_load_model(vehicle)), controller=IDEAL)
    return vehicle, plant, propulsion


def _at(trimmed, gamma_deg: float, speed: float, frequency: float):
    vehicle, plant, propulsion = trimmed
    return plane_angle_stability(
        vehicle, gamma_deg * DEG, speed, frequency=frequency, plant=plant, propulsion=propulsion
    )


@pytest.mark.parametrize(("gamma_deg", "mode"), [(0.0, "sideways"), (90.0, "dorsoventral")])
def test_the_modes_planes_agree_with_mode_stability(trimmed, gamma_deg, mode):
    """In the two modes' planes each 2 x 2 block is mode_stability's (a separate code path)."""
    vehicle, plant, propulsion = trimmed
    found = _at(trimmed, gamma_deg, 0.4, 3.5)
    reference = mode_stability(vehicle, mode, 0.4, plant=plant, frequency=3.5, propulsion=propulsion)
    assert found.sway_yaw == pytest.approx(reference.sway_yaw.growth, abs=1e-9)
    assert found.heave_pitch == pytest.approx(reference.heave_pitch.growth, abs=1e-9)
    # in a plane of symmetry the fin couples nothing: the coupled rate is the worse block's
    assert found.growth == pytest.approx(max(found.sway_yaw, found.heave_pitch), abs=1e-6)


def test_the_fin_couples_the_planes_only_in_an_oblique_one(trimmed):
    """d(Z, M)/d(v, r) and d(Y, N)/d(w, q) of the fin: zero in the modes' planes, not at 30 deg."""
    cross = [(0, 1), (0, 2), (1, 0), (1, 3), (2, 0), (2, 3), (3, 1), (3, 2)]  # (row, column) in (v, w, q, r)

    def largest(gamma_deg: float) -> float:
        block = np.array(_at(trimmed, gamma_deg, 0.4, 3.5).fin).reshape(4, 4)
        return max(abs(block[i, j]) for i, j in cross)

    assert largest(0.0) < 1e-6 and largest(90.0) < 1e-6
    assert largest(30.0) > 1e-2


def test_a_band_of_tilted_planes_is_stable_where_neither_mode_is(trimmed):
    """At 3.5 Hz and 0.4 m/s: sideways is pitch-unstable, dorsoventral yaw-unstable; 20-30 deg
    planes damp both (the fin's yaw damping goes with cos^2 gamma, its pitch damping with sin^2)."""
    assert _at(trimmed, 0.0, 0.4, 3.5).growth > 0.0
    assert _at(trimmed, 90.0, 0.4, 3.5).growth > 0.0
    for gamma_deg in (20.0, 30.0):
        assert _at(trimmed, gamma_deg, 0.4, 3.5).growth < 0.0, gamma_deg
    assert _at(trimmed, 60.0, 0.4, 3.5).growth > 0.0  # too steep: the yaw damping is lost


def test_the_glide_reference_changes_depth_at_the_glide_then_holds():
    glide = math.tan(6 * DEG)
    leg = VerticalLeg(0.0, 0.0, 0.0, 20.0, 0.0, 1.0, glide)
    assert leg.reference_depth(5.0, 3.0) == pytest.approx(5.0 * glide)
    assert leg.reference_depth(15.0, 0.0) == pytest.approx(1.0)  # 1 m needs 9.5 m at 6 deg
    assert leg.climb_angle_at(1.0, 0.0) == pytest.approx(-6 * DEG)  # descending: nose down
    assert leg.climb_angle_at(15.0, 0.0) == 0.0
    climb = VerticalLeg(0.0, 0.0, 2.0, 20.0, 0.0, 1.0, glide)
    assert climb.reference_depth(5.0, 0.0) == pytest.approx(2.0 - 5.0 * glide)
    assert climb.climb_angle_at(0.0, 0.0) == pytest.approx(6 * DEG)
    short = VerticalLeg(0.0, 0.0, 0.0, 5.0, 0.0, 1.0, glide)  # too short for the glide
    assert short.reference_depth(2.5, 0.0) == pytest.approx(0.5)
    assert VerticalLeg(0.0, 0.0, 0.0, 20.0, 0.0, 1.0).reference_depth(5.0, 0.0) == pytest.approx(0.25)


def test_a_3d_mission_flaps_at_the_depth_frequency_and_decides_at_its_period(trimmed):
    from bauv_cli.guidance.mission import run_mission

    mission = Mission.model_validate(
        {
            "name": "short-dive", "vehicle": "bauv-trimmed",
            "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
            "waypoints": [[30.0, 0.0, 1.0]],
            "guidance": {"radius": 0.5, "turn_radius": 0.76, "lead_time": 1.0, "approach_distance": 6.9,
                         "cruise_frequency": 2.0, "turn_frequency": 3.5, "lookahead": 4.6},
            "depth": {"frequency": 4.0, "update_period": 0.4},
            "simulation": {"max_time": 6.0, "coast_time": 0.0},
        }
    )  # fmt: skip
    run = run_mission(trimmed[0], mission)
    frequencies = {params.frequency for _, params in run.schedule if params.amplitude > 0.0}
    assert frequencies == {4.0}
    assert run.settings.update_period == pytest.approx(0.4)
    updates = [r.time for r in run.result.events if r.name == "update"]
    assert len(updates) >= 10  # 6 s at 0.4 s
    assert np.allclose(np.diff(updates), 0.4, atol=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["lawnmower-2m", "staircase", "descending-square"])
def test_the_other_3d_missions_reach_every_waypoint_in_3d(tmp_path, name):
    """The same law and settings as the tour: every waypoint within the radius in 3-D,
    recomputed from trajectory.csv, and mean E_rel >= 75 %."""
    import json
    from pathlib import Path

    from bauv_cli.config.loading import load_mission
    from tests.helpers import run_bauv
    from tests.test_depth_control import _entries_in_3d, _trajectory

    mission_file = Path(__file__).resolve().parents[1] / "missions" / f"{name}.yaml"
    mission = load_mission(mission_file)
    assert mission.depth is None or mission.depth.law == "oblique"
    out = tmp_path / name
    result = run_bauv(["mission", str(mission_file), "--out", str(out), "--quiet"], tmp_path, timeout=900)
    assert (out / "trajectory.csv").exists(), result.stderr
    entries = _entries_in_3d(_trajectory(out), mission.waypoints, mission.guidance.radius)
    assert all(t is not None for t in entries), entries
    efficiencies = [leg["efficiency"] for leg in json.loads((out / "summary.json").read_text())["legs"]]
    assert None not in efficiencies and np.mean(efficiencies) >= 75.0
    assert result.returncode == 0
