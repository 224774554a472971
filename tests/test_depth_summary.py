"""summary.json's ``depth`` block, and a mission naming a built-in vehicle (issue 19)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from bauv_cli.config.loading import builtin_vehicles, load_mission, scenario_vehicle_path
from tests.helpers import run_bauv

SHALLOW = """name: shallow
vehicle: {vehicle}
initial_state: {{position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}}
waypoints: [[4.0, 0.0, {z}]]
guidance: {{radius: 0.5, turn_radius: 0.76, lead_time: 1.0, approach_distance: 6.9,
           cruise_frequency: 2.0, turn_frequency: 3.5, lookahead: 4.6}}
{depth}simulation: {{max_time: 5.0}}
"""


def _write(folder: Path, vehicle: str, z: float, depth: str = "") -> Path:
    path = folder / "m.yaml"
    path.write_text(SHALLOW.format(vehicle=vehicle, z=z, depth=depth))
    return path


def test_a_mission_may_name_a_built_in_vehicle(tmp_path):
    path = _write(tmp_path, "bauv-trimmed", 0.0)
    assert scenario_vehicle_path(load_mission(path), path) == builtin_vehicles()["bauv-trimmed"]


def test_a_file_beside_the_mission_wins_over_the_built_in_name(tmp_path):
    (tmp_path / "bauv-trimmed").write_text("not a vehicle")  # the user's file, even a bad one
    path = _write(tmp_path, "bauv-trimmed", 0.0)
    assert scenario_vehicle_path(load_mission(path), path) == (tmp_path / "bauv-trimmed").resolve()


def test_a_missing_vehicle_that_is_no_built_in_is_an_error(tmp_path):
    path = _write(tmp_path, "no-such-vehicle.yaml", 0.0)
    done = run_bauv(["mission", str(path), "--out", str(tmp_path / "out")], cwd=tmp_path)
    assert done.returncode == 2
    assert "no-such-vehicle.yaml does not exist" in done.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_summary_depth_block_says_the_depth_law_and_planar_missions_have_none(tmp_path):
    deep = _write(tmp_path, "bauv-trimmed", 1.0, "depth: {law: oblique, pitch_limit: 15.0}\n")
    done = run_bauv(["mission", str(deep), "--out", str(tmp_path / "deep"), "--quiet"], cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr  # 5 s: the waypoint is not the point here
    document = json.loads((tmp_path / "deep" / "summary.json").read_text())
    assert document["vehicle"] == "paper-bauv-trimmed"
    assert document["depth"]["law"] == "oblique"
    assert document["depth"]["pitch_limit_deg"] == pytest.approx(15.0)
    assert document["depth"]["surface_at_end"] is False and document["depth"]["surfaced_at"] is None
    planar = _write(tmp_path, "bauv-trimmed", 0.0)
    done = run_bauv(["mission", str(planar), "--out", str(tmp_path / "flat"), "--quiet"], cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr
    assert json.loads((tmp_path / "flat" / "summary.json").read_text())["depth"] is None
