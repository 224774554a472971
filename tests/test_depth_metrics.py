"""The per-leg depth error (issue 19, item 1) and no waypoint reported reached unless it was, in 3-D.

A synthetic mission with answers by hand, then a real flight to a waypoint 3 m deep with the
paper's (5.3 N positively buoyant) vehicle, flown in-process past the command's refusal, its
summary checked against its own trajectory.csv.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from bauv_cli.metrics.legs import leg_table
from tests.helpers import stored_and_older
from tests.test_leg_metrics import T1, T2, synthetic_run
from tests.test_nomenclature import _documented_names


def deep_synthetic_run(closest_time: float = math.nan) -> SimpleNamespace:
    """The synthetic run of test_leg_metrics (z = 0 on leg 1, z = 0.2 sqrt((t - 20) / 10) on
    leg 2) with waypoints at z = 0.5 and 1.0 m, its arrival's closest approach at ``closest_time``."""
    run = synthetic_run()
    arrival = run.arrivals[0]
    run.arrivals = (replace(arrival, closest_time=closest_time),)
    run.waypoints = ((10.0, 0.0, 0.5), (10.0, 5.0, 1.0))
    return run


def test_the_depth_error_by_hand():
    table = leg_table(deep_synthetic_run())
    first, second = table.legs
    assert first.depth_error == pytest.approx(0.0 - 0.5, abs=1e-12)  # at the switch, 0.5 m above
    assert second.depth_error == pytest.approx(0.2 - 1.0, abs=1e-12)  # unreached: the end, z = 0.2
    assert table.max_depth_error == pytest.approx(0.8, abs=1e-12)


def test_the_depth_error_is_taken_at_the_closest_approach_not_at_the_switch():
    # closest approach at t = 25 s, on leg 2's samples: z = 0.2 sqrt(0.5)
    table = leg_table(deep_synthetic_run(closest_time=0.5 * (T1 + T2)))
    assert table.legs[0].depth_error == pytest.approx(0.2 * math.sqrt(0.5) - 0.5, abs=1e-3)


def test_below_the_waypoint_is_positive():
    run = deep_synthetic_run()
    run.waypoints = ((10.0, 0.0, 0.0), (10.0, 5.0, 0.05))
    table = leg_table(run)
    assert table.legs[1].depth_error == pytest.approx(0.15, abs=1e-12)  # z = 0.2 under 0.05


def test_the_names_are_in_the_nomenclature_and_documented():
    from bauv_cli.config.nomenclature import LEG_METRIC_NAMES, LEG_METRIC_UNITS
    from bauv_cli.io.campaign import LATER_COLUMNS, ROW_COLUMNS, UNITS

    assert {"depth_error", "max_depth_error"} <= set(LEG_METRIC_NAMES)
    assert LEG_METRIC_UNITS["depth_error"] == "m" and LEG_METRIC_UNITS["max_depth_error"] == "m"
    assert {"depth_error", "max_depth_error"} <= _documented_names()
    columns = dict(ROW_COLUMNS)
    assert {"max_depth_error", "leg_depth_error"} <= set(columns) and {
        "max_depth_error",
        "leg_depth_error",
    } <= LATER_COLUMNS
    assert UNITS["leg_depth_error"] == "m"


def test_an_old_summary_shows_no_depth_error():
    from bauv_cli.io.mission import leg_metrics_table

    leg = {"index": 1, "cross_track_rms": 0.1, "cross_track_max": 0.2}
    table = leg_metrics_table({"legs": [leg]})
    cells = [list(column.cells) for column in table.columns]
    assert cells[-1][0] == "–" and cells[-1][1] == ""  # the leg's Δz, the mission's max


# -- a real flight: the paper's vehicle asked for 3 m ----------------------------------------


DEEP = {"x": 6.0, "y": 0.0, "z": 3.0}


@pytest.fixture(scope="module")
def surface_flight(tmp_path_factory):
    """Fly the paper's vehicle to (6, 0, 3) in-process (the command would refuse it) and write it."""
    from bauv_cli.config.loading import load_vehicle
    from bauv_cli.config.mission import Mission
    from bauv_cli.guidance.mission import run_mission
    from bauv_cli.io.mission import mission_document, write_mission

    plan = Mission.model_validate(
        {
            "name": "deep3",
            "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
            "waypoints": [[DEEP["x"], DEEP["y"], DEEP["z"]]],
            "guidance": {"radius": 0.2},
            "simulation": {"max_time": 60.0},
        }
    )
    run = run_mission(load_vehicle(), plan)
    out = tmp_path_factory.mktemp("deep") / "out"
    write_mission(out, run, mission_document(run, 0.0, "paper"))
    return out


def _trajectory(out) -> dict[str, np.ndarray]:
    with (out / "trajectory.csv").open() as stream:
        rows = list(csv.DictReader(stream))
    return {name: np.array([float(row[name]) for row in rows]) for name in ("t", "x", "y", "z", "E_d")}


def test_a_waypoint_3m_deep_is_not_reached_from_the_surface(surface_flight):
    document = json.loads((surface_flight / "summary.json").read_text())
    track = _trajectory(surface_flight)
    radius = document["guidance"]["radius"]
    distance = np.sqrt(sum((track[k] - DEEP[k]) ** 2 for k in ("x", "y", "z")))
    assert track["z"].max() < DEEP["z"] - radius  # it stayed near the surface
    assert distance.min() > radius  # so never within the radius, in 3-D
    assert document["completed"] is False and document["reached"] is False
    assert [leg["reached"] for leg in document["legs"]] == [False]
    assert "all waypoints reached" not in json.dumps(document)
    assert np.allclose(track["E_d"], distance, rtol=1e-6, atol=1e-9)  # E_d is 3-D
    assert document["legs"][0]["accuracy"] == pytest.approx(distance[-1], rel=1e-6)


def test_the_depth_error_agrees_with_the_trajectory(surface_flight):
    document = json.loads((surface_flight / "summary.json").read_text())
    track = _trajectory(surface_flight)
    leg = document["legs"][0]
    # unreached: E_d and the depth error at the end of the run, the trajectory's last row
    assert leg["depth_error"] == pytest.approx(track["z"][-1] - DEEP["z"], abs=1e-6)
    assert leg["depth_error"] < -2.5  # far above the waypoint
    assert document["max_depth_error"] == pytest.approx(abs(leg["depth_error"]))
    assert document["units"]["depth_error"] == "m"


# -- campaign rows ------------------------------------------------------------------------------


def test_a_campaign_row_carries_the_depth_errors(campaign_row):
    _, row = campaign_row
    assert row["status"] == "reached", row.get("error")
    (depth,) = row["leg_depth_error"]
    # Table 4's waypoint is at the surface and the vehicle floats a few cm down: + below it
    assert 0.0 < depth < 0.1
    assert row["max_depth_error"] == pytest.approx(abs(depth))


def test_a_part_written_before_the_depth_errors_reads_back_with_empty_cells(campaign_row, tmp_path):
    prepared, row = campaign_row
    stored, back = stored_and_older(prepared, row, tmp_path, ["max_depth_error", "leg_depth_error"])
    assert stored.column("max_depth_error").to_pylist() == [pytest.approx(row["max_depth_error"])]
    assert back.column("max_depth_error").to_pylist() == [None]
    assert back.column("leg_depth_error").to_pylist() == [None]
    assert back.column("mean_efficiency").to_pylist() == [pytest.approx(row["mean_efficiency"])]
