"""Bad mission files: exit 2, one line naming the file, the field and the problem, no files."""

from __future__ import annotations

import json

import pytest
import yaml

from bauv_cli.config.loading import builtin_missions
from tests.helpers import run_bauv

TABLE5 = yaml.safe_load(builtin_missions()["paper-table5"].read_text())


def _mission(**changes) -> dict:
    data = yaml.safe_load(builtin_missions()["paper-table5"].read_text())
    for key, value in changes.items():
        section, _, field = key.partition("__")
        if field:
            data.setdefault(section, {})[field] = value
        else:
            data[section] = value
    return data


NAN = float("nan")
CASES = {
    "repeated_waypoint": (_mission(waypoints=[[-5, 15, 0], [-5, 15, 0]]), "", "repeated"),
    "waypoint_within_two_radii": (_mission(waypoints=[[5, 0, 0], [4.75, 0, 0]]), "", "twice"),
    "waypoint_inside_start_radius": (_mission(waypoints=[[1.1, 0.0, 0.0]]), "", "waypoints.0"),
    "empty_waypoints": (_mission(waypoints=[]), "waypoints", "at least 1"),
    "non_numeric_waypoint": (_mission(waypoints=[["a", 1, 0]]), "waypoints.0.0", "number"),
    "short_waypoint": (_mission(waypoints=[[1, 2]]), "waypoints.0.2", "missing"),
    "nan_waypoint": (_mission(waypoints=[[NAN, 1, 0]]), "waypoints.0.0", "finite"),
    "inf_waypoint": (_mission(waypoints=[[float("inf"), 1, 0]]), "waypoints.0.0", "finite"),
    "nan_radius": (_mission(guidance__radius=NAN), "guidance.radius", "finite"),
    "zero_radius": (_mission(guidance__radius=0.0), "guidance.radius", "greater than 0"),
    "negative_radius": (_mission(guidance__radius=-0.2), "guidance.radius", "greater than 0"),
    "zero_update_period": (_mission(guidance__update_period=0.0), "guidance.update_period", "greater than 0"),
    "negative_update_period": (
        _mission(guidance__update_period=-2.0),
        "guidance.update_period",
        "greater than 0",
    ),
    "waypoint_above_surface": (_mission(waypoints=[[-5, 15, -1.0]]), "", "above the surface"),
    "unknown_key": (_mission(guidance__dead_band=5), "guidance.dead_band", "unknown"),
    "unknown_top_key": (_mission(speed=1.0), "speed", "unknown"),
    "unknown_law": (_mission(guidance__law="pid"), "guidance.law", ""),
    "nan_max_time": (_mission(simulation__max_time=NAN), "simulation.max_time", "finite"),
    "string_number": (_mission(guidance__deadband_deg="10"), "guidance.deadband_deg", "number"),
}


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_bad_mission_file_is_refused(tmp_path, case):
    data, field, words = CASES[case]
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    for args in (["mission", str(bad), "--out", str(out)], ["validate", str(bad)]):
        result = run_bauv(args, tmp_path)
        assert result.returncode == 2, (args, result.stdout, result.stderr)
        assert result.stderr.count("\n") == 1 and result.stderr.endswith("\n"), result.stderr
        line = result.stderr.rstrip("\n")
        assert line.startswith(f"{bad}: "), line
        if field:
            assert f": {field}: " in line, line
        assert words in line, line
        assert "Traceback" not in result.stderr
        assert not out.exists()
        assert not (tmp_path / "outputs").exists()


def test_missing_mission_names_the_built_in_ones(tmp_path):
    result = run_bauv(["mission", "nowhere"], tmp_path)
    assert result.returncode == 2
    assert "built-in missions: dive-tour, paper-table4, paper-table5, square" in result.stderr


@pytest.mark.parametrize("paper", [[{"efficiency": 1.0}], [1]])
def test_report_refuses_a_damaged_mission_summary(tmp_path, paper):
    out = tmp_path / "o"
    out.mkdir()
    document = {
        "schema": "bauv.mission/1", "name": "m", "completed": True, "sim_time": 1.0,
        "wall_time": 1.0, "legs": [{"index": 1, "start": [0, 0, 0], "target": [1, 0, 0],
        "ideal_distance": 1.0, "real_distance": 1.0, "efficiency": 100.0, "accuracy": 0.2,
        "arrival_time": 1.0, "reached": True}] * 2, "average_efficiency": 100.0,
        "average_accuracy": 0.2, "paper": paper,
    }  # fmt: skip
    (out / "summary.json").write_text(json.dumps(document))
    result = run_bauv(["report", str(out)], tmp_path)
    assert result.returncode == 2, result.stdout + result.stderr
    assert "incomplete or altered result file" in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_shipped_missions_validate(tmp_path):
    for name in ("paper-table4", "paper-table5", "square"):
        result = run_bauv(["validate", name], tmp_path)
        assert result.returncode == 0, result.stderr
        assert "valid mission file" in result.stdout


def test_an_unknown_law_on_the_command_line_is_refused(tmp_path):
    result = run_bauv(["mission", "paper-table4", "--law", "pid", "--out", "o"], tmp_path)
    assert result.returncode == 2
    assert "--law" in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "o").exists()


def test_user_text_in_a_mission_is_printed_literally(tmp_path):
    data = _mission(name="[/bold]x\x1b[31m", waypoints=[[3.0, 0.0, 0.0]])
    data["initial_state"] = {"position": [0.0, 0.0, 0.0]}
    data["simulation"] = {"max_time": 30.0, "coast_time": 0.0}
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run_bauv(["mission", str(path), "--out", str(tmp_path / "o")], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "[/bold]x\\x1b[31m" in result.stdout
    assert "\x1b" not in result.stdout


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_mission_out_of_time_exits_1_with_its_results_and_report_shows_them(tmp_path):
    data = _mission(simulation={"max_time": 4.0, "coast_time": 0.0})
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "o"
    result = run_bauv(["mission", str(path), "--out", str(out)], tmp_path)
    assert result.returncode == 1, result.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["schema"] == "bauv.mission/1"
    assert summary["completed"] is False and summary["reached"] is False
    assert "max_time = 4 s ran out with 0 of 4 waypoints" in summary["reason"]
    assert summary["legs"][0]["reached"] is False and summary["legs"][0]["efficiency"] is None
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    contract = (
        "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
        "beta", "F_X", "F_Y", "F_Z", "K", "M", "N",
    )  # fmt: skip
    assert tuple(header[:20]) == contract
    assert header[20:24] == ["waypoint", "psi_d", "heading_error", "E_d"]
    report = run_bauv(["report", str(out)], tmp_path)
    assert report.returncode == 0, report.stderr
    assert "NOT completed" in report.stdout and "max_time = 4 s ran out" in report.stdout
