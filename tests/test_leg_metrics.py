"""The leg metrics beyond the paper: cross-track error, turn-limited distance, speed made good.

A synthetic mission (a trajectory written by hand, no simulation) with answers worked out by
hand, then the shipped files through the command line: summary.json, the table, old summaries.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np
import pytest

from bauv_cli.guidance.mission import Arrival
from bauv_cli.metrics.legs import cross_track, leg_table
from tests.helpers import run_bauv, stored_and_older
from tests.test_nomenclature import _documented_names

RADIUS, TURN_RADIUS = 0.2, 0.76
T1, T2 = 20.0, 30.0  # leg 1 arrives at T1; the run ends at T2 on leg 2


@dataclass
class FakeResult:
    time: np.ndarray
    states: np.ndarray

    @property
    def final_state(self) -> np.ndarray:
        return self.states[-1]

    @property
    def final_time(self) -> float:
        return float(self.time[-1])


def synthetic_run(steady_radius: float | None = TURN_RADIUS) -> SimpleNamespace:
    """Leg 1 (0,0,0) -> (10,0,0): x = t / 2, y = 0.3 sin(pi t / 20), heading north at the start;
    it arrives at t = 20 at (10, 0, 0) heading east, after 20 m of path (a go-around: more
    than 2 x 9.8 m). Leg 2 (10,0,0) -> (10,5,0): y = 0.4 (t - 20), z = 0.2 sqrt((t - 20) / 10),
    not reached when the run ends at t = 30, 4 m further on."""
    t = np.linspace(0.0, T2, 301)  # every 0.1 s: T1 is a sample
    states = np.zeros((len(t), 12))
    first, second = t <= T1, t > T1
    states[first, 0] = t[first] / 2.0
    states[first, 1] = 0.3 * np.sin(np.pi * t[first] / T1)
    states[second, 0] = 10.0
    states[second, 1] = 0.4 * (t[second] - T1)
    states[second, 2] = 0.2 * np.sqrt((t[second] - T1) / (T2 - T1))
    states[second, 5] = math.pi / 2
    path = np.where(first, t, 20.0 + 0.4 * (t - T1))
    arrival_state = np.zeros(12)
    arrival_state[0], arrival_state[5] = 10.0, math.pi / 2
    arrival = Arrival(leg=0, time=T1, state=arrival_state, path_length=20.0, distance=0.0, closest=0.0)
    return SimpleNamespace(
        result=FakeResult(t, states), path_length=path, start=(0.0, 0.0, 0.0),
        waypoints=((10.0, 0.0, 0.0), (10.0, 5.0, 0.0)), arrivals=(arrival,),
        settings=SimpleNamespace(radius=RADIUS), steady_radius=steady_radius,
    )  # fmt: skip


def test_cross_track_is_the_3d_distance_to_the_segment_clamped_at_its_ends():
    times = np.array([0.0, 1.0, 2.0])
    points = np.array([[-3.0, 0.0, 4.0], [5.0, 0.0, -0.5], [12.0, 0.0, 0.0]])
    largest, _ = cross_track(times, points, (0.0, 0.0, 0.0), (10.0, 0.0, 0.0))
    assert largest == pytest.approx(5.0)  # before the start: to the start point, with the depth


def test_cross_track_rms_is_weighted_by_time_not_by_sample():
    # e^2 = 0, 1, 1 at t = 0, 1, 4: the trapezoid gives (0.5 + 3) / 4 (the sample mean: 2/3)
    times = np.array([0.0, 1.0, 4.0])
    points = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, -1.0, 0.0]])
    largest, rms = cross_track(times, points, (0.0, 0.0, 0.0), (10.0, 0.0, 0.0))
    assert (largest, rms) == pytest.approx((1.0, math.sqrt(3.5 / 4.0)))


def test_the_synthetic_legs_by_hand():
    table = leg_table(synthetic_run())
    first, second = table.legs
    # leg 1: e = 0.3 sin(pi t / T1) over a whole period of sin^2: RMS 0.3 / sqrt 2, exactly
    # by the trapezoid on equally spaced samples
    assert first.cross_track_max == pytest.approx(0.3, abs=1e-12)
    assert first.cross_track_rms == pytest.approx(0.3 / math.sqrt(2.0), abs=1e-12)
    assert first.turn_limited_distance == pytest.approx(10.0 - RADIUS, abs=1e-12)  # straight ahead
    assert first.turn_limited_efficiency == pytest.approx(100.0 * 9.8 / 20.0)
    assert first.speed_made_good == pytest.approx(10.0 / 20.0)
    # leg 2 departs from the arrival state (heading east, the target straight ahead); e = z,
    # e^2 linear in time: the trapezoid is exact, RMS 0.2 / sqrt 2
    assert second.turn_limited_distance == pytest.approx(5.0 - RADIUS, abs=1e-12)
    assert second.cross_track_max == pytest.approx(0.2, abs=1e-12)
    assert second.cross_track_rms == pytest.approx(0.2 / math.sqrt(2.0), abs=1e-12)
    assert not second.reached and second.turn_limited_efficiency is None and second.speed_made_good is None
    assert table.average_turn_limited_efficiency == pytest.approx(49.0)
    assert table.min_turn_limited_efficiency == pytest.approx(49.0)
    assert table.speed_made_good == pytest.approx(0.5)
    assert table.max_cross_track_rms == pytest.approx(0.3 / math.sqrt(2.0), abs=1e-12)
    assert table.go_arounds == 1  # leg 1: 20 m > 2 x 9.8 m; leg 2: 4 m < 2 x 4.8 m


def test_without_a_steady_radius_the_turn_limited_fields_are_none():
    table = leg_table(synthetic_run(steady_radius=None))
    assert all(
        leg.turn_limited_distance is None and leg.turn_limited_efficiency is None for leg in table.legs
    )
    assert table.go_arounds is None and table.average_turn_limited_efficiency is None
    assert table.legs[0].cross_track_max == pytest.approx(0.3, abs=1e-12)


NEW_LEG_FIELDS = (
    "cross_track_max", "cross_track_rms", "turn_limited_distance", "turn_limited_efficiency",
    "speed_made_good",
)  # fmt: skip


def test_the_nomenclature_lists_and_documents_the_leg_metrics():
    from bauv_cli.config.nomenclature import LEG_METRIC_NAMES, LEG_METRIC_UNITS

    assert set(NEW_LEG_FIELDS) <= set(LEG_METRIC_NAMES)
    missing = [name for name in LEG_METRIC_NAMES if name not in _documented_names()]
    assert not missing, missing
    assert LEG_METRIC_UNITS["turn_limited_efficiency"] == "%" and LEG_METRIC_UNITS["speed_made_good"] == "m/s"


@pytest.fixture(scope="module")
def table4(tmp_path_factory):
    out = tmp_path_factory.mktemp("t4") / "out"
    done = run_bauv(["mission", "paper-table4", "--out", str(out)], cwd=out.parent)
    assert done.returncode == 0, done.stderr
    return out, done


def test_the_mission_summary_and_table_carry_the_leg_metrics(table4):
    out, done = table4
    document = json.loads((out / "summary.json").read_text())
    leg = document["legs"][0]
    for name in NEW_LEG_FIELDS:
        assert isinstance(leg[name], float), name
    # Table 4 departs heading -90 deg toward (-5, 15): a turn, so more than the straight 16.16 - 0.2
    assert leg["turn_limited_distance"] > leg["ideal_distance"] - 0.2
    assert leg["turn_limited_efficiency"] == pytest.approx(
        100 * leg["turn_limited_distance"] / leg["real_distance"]
    )
    assert document["speed_made_good"] == pytest.approx(leg["ideal_distance"] / leg["arrival_time"])
    assert document["units"]["cross_track_rms"] == "m" and document["units"]["speed_made_good"] == "m/s"
    assert "XTE" in done.stdout and "TL eff" in done.stdout and "SMG" in done.stdout
    assert f"{leg['turn_limited_efficiency']:.1f}" in done.stdout


def test_report_reads_a_summary_written_before_the_leg_metrics(table4, tmp_path):
    out, _ = table4
    old = tmp_path / "old"
    old.mkdir()
    document = json.loads((out / "summary.json").read_text())
    for leg in document["legs"]:
        for name in NEW_LEG_FIELDS:
            del leg[name]
    for name in ("average_turn_limited_efficiency", "min_turn_limited_efficiency", "speed_made_good",
                 "max_cross_track_rms", "go_arounds"):  # fmt: skip
        document.pop(name, None)
    (old / "summary.json").write_text(json.dumps(document))
    (old / "trajectory.csv").write_bytes((out / "trajectory.csv").read_bytes())
    done = run_bauv(["report", str(old)], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "E_rel" in done.stdout and "TL eff" not in done.stdout
    fresh = run_bauv(["report", str(out)], cwd=tmp_path)
    assert fresh.returncode == 0 and "TL eff" in fresh.stdout


def test_the_figure_reader_takes_summaries_with_and_without_the_leg_metrics(table4, tmp_path):
    from bauv_cli.io.results import read_result_directory

    out, _ = table4
    fresh = read_result_directory(out).mission.legs[0]
    expected = json.loads((out / "summary.json").read_text())["legs"][0]
    assert fresh.turn_limited_efficiency == pytest.approx(expected["turn_limited_efficiency"])
    assert fresh.cross_track_rms == pytest.approx(expected["cross_track_rms"])
    old = tmp_path / "old"
    old.mkdir()
    document = json.loads((out / "summary.json").read_text())
    for name in NEW_LEG_FIELDS:
        del document["legs"][0][name]
    (old / "summary.json").write_text(json.dumps(document))
    (old / "trajectory.csv").write_bytes((out / "trajectory.csv").read_bytes())
    legacy = read_result_directory(old).mission.legs[0]
    assert legacy.turn_limited_distance is None and legacy.efficiency == pytest.approx(expected["efficiency"])


# -- campaign rows ------------------------------------------------------------------------------


def test_a_campaign_row_carries_the_leg_metrics(campaign_row):
    _, row = campaign_row
    assert row["status"] == "reached", row.get("error")
    tl, real = row["leg_turn_limited_distance"][0], row["leg_real_distance"][0]
    assert row["leg_turn_limited_efficiency"] == [pytest.approx(100.0 * tl / real)]
    assert (
        row["mean_turn_limited_efficiency"]
        == row["min_turn_limited_efficiency"]
        == pytest.approx(100.0 * tl / real)
    )
    assert row["speed_made_good"] == pytest.approx(row["leg_ideal_distance"][0] / row["arrival_time"])
    assert row["max_cross_track_rms"] == pytest.approx(row["leg_cross_track_rms"][0])
    assert row["leg_cross_track_max"][0] >= row["leg_cross_track_rms"][0] > 0.0
    assert row["go_arounds"] == (1 if real > 2.0 * tl else 0) == 0


def test_the_store_keeps_the_metrics_and_reads_rows_written_before_them(campaign_row, tmp_path):
    import pyarrow as pa

    def issue_18_columns(names: list[str]) -> set[str]:
        later = {name for name in names if "turn_limited" in name or "cross_track" in name}
        return later | {"speed_made_good", "leg_speed_made_good", "go_arounds"}

    prepared, row = campaign_row
    # and a part written before the metrics existed: its rows read back with those cells empty
    stored, back = stored_and_older(prepared, row, tmp_path, issue_18_columns)
    assert stored.column("go_arounds").to_pylist() == [0]
    assert stored.column("speed_made_good").to_pylist() == [pytest.approx(row["speed_made_good"])]
    assert back.column("go_arounds").to_pylist() == [None]
    assert back.column("mean_efficiency").to_pylist() == [pytest.approx(row["mean_efficiency"])]
    assert back.schema.field("leg_speed_made_good").type == pa.list_(pa.float64())
