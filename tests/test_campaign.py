"""Campaign files, designs, keys, axis paths, summaries and the row store (no cluster here)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError
from scipy.special import ndtr, ndtri

from bauv_cli.campaigns.design import Design, distinct_runs, run_key
from bauv_cli.campaigns.runner import FAILED, REACHED, UNREACHED, run_case
from bauv_cli.campaigns.setup import prepare_campaign
from bauv_cli.campaigns.summary import group_summary, mean_interval, wilson_interval
from bauv_cli.config.campaign import Campaign, Range
from bauv_cli.config.errors import InputError
from bauv_cli.config.mission import Mission
from bauv_cli.config.overrides import PathError, apply_overrides, check_path, parse_path
from bauv_cli.config.schema import Vehicle
from tests.helpers import call_bauv

ROOT = Path(__file__).resolve().parent.parent
SCHEMAS = {"vehicle": Vehicle, "mission": Mission}


def _campaign(**changes) -> Campaign:
    data = {"name": "t", "base": {"mission": "paper-table4"}, "axes": [{"path": "mission.guidance.radius",
            "values": [0.2, 0.3]}]}  # fmt: skip
    return Campaign.model_validate({**data, **changes})


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "campaign.yaml"
    path.write_text(textwrap.dedent(text))
    return path


# -- the file -----------------------------------------------------------------------------------


def test_range_points_include_the_stop_and_are_rounded():
    assert Range(start=0.25, stop=2.25, step=0.25).points() == tuple(0.25 * k for k in range(1, 10))
    assert Range(start=0.1, stop=0.3, step=0.1).points() == (0.1, 0.2, 0.3)
    assert Range(start=1.0, stop=0.0, num=3).points() == (1.0, 0.5, 0.0)
    with pytest.raises(ValidationError, match="exactly one of step and num"):
        Range(start=0.0, stop=1.0)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"runs": 3}, "the grid has 2 runs, not 3"),
        ({"design": "random", "runs": 5}, "needs a seed"),
        ({"design": "random", "seed": 1}, "needs a run count"),
        ({"axes": [{"path": "mission.guidance.radius", "values": [0.2, 0.2]}]}, "listed twice"),
        ({"axes": [{"path": "vehicle.fin.span", "distribution": {"law": "uniform", "low": 0.05,
          "high": 0.07}}]}, "needs design: random"),
        ({"axes": [{"path": "a.b", "values": [1], "range": {"start": 0, "stop": 1, "num": 2}}]},
         "exactly one"),
        ({"axes": [{"path": "a.b", "values": [1]}, {"path": "a.b", "values": [2]}]}, "varied twice"),
        ({"design": "random", "runs": 5, "seed": 1, "axes": [{"path": "vehicle.fin.span", "distribution":
          {"law": "normal", "mean": 0.1, "std": 0.01, "low": 0.05, "high": 0.07}}]}, "outside"),
    ],
)  # fmt: skip
def test_bad_campaign_definitions_are_refused(changes, message):
    with pytest.raises(ValidationError, match=message):
        _campaign(**changes)


# -- designs and keys ---------------------------------------------------------------------------


def test_a_grid_enumerates_every_combination_last_axis_fastest():
    gain = {"path": "mission.guidance.gain", "range": {"start": 1, "stop": 3, "step": 1}}
    design = Design(_campaign(axes=[{"path": "mission.guidance.radius", "values": [0.2, 0.3]}, gain]))
    assert len(design) == 6
    assert [tuple(v for _, v in run) for run in design] == [
        (0.2, 1.0), (0.2, 2.0), (0.2, 3.0), (0.3, 1.0), (0.3, 2.0), (0.3, 3.0)
    ]  # fmt: skip
    assert len({key for _, key, _ in distinct_runs(design)}) == 6


def test_random_designs_follow_the_seed_and_keep_to_the_bounds():
    axes = [
        {"path": "vehicle.fin.span", "distribution": {"law": "normal", "mean": 0.06, "std": 0.01,
                                                      "low": 0.055, "high": 0.08}},
        {"path": "mission.guidance.radius", "distribution": {"law": "uniform", "low": 0.1, "high": 0.3}},
        {"path": "mission.initial_state.attitude_deg.2", "values": [-90.0, 0.0, 90.0]},
    ]  # fmt: skip
    first = Design(_campaign(design="random", runs=2000, seed=7, axes=axes))
    again = Design(_campaign(design="random", runs=2000, seed=7, axes=axes))
    other = Design(_campaign(design="random", runs=2000, seed=8, axes=axes))
    assert list(first) == list(again) and list(first) != list(other)
    span = np.array([run[0][1] for run in first])
    radius = np.array([run[1][1] for run in first])
    assert span.min() >= 0.055 and span.max() <= 0.08 and radius.min() >= 0.1 and radius.max() <= 0.3
    median = 0.06 + 0.01 * ndtri(0.5 * (ndtr(-0.5) + ndtr(2.0)))  # of the normal truncated to the bounds
    assert abs(np.median(span) - median) < 0.001 and np.sum(span == 0.055) == 0  # truncated, not clipped
    assert {run[2][1] for run in first} == {-90.0, 0.0, 90.0}
    # adding an axis leaves the others' draws alone
    fewer = Design(_campaign(design="random", runs=2000, seed=7, axes=axes[:2]))
    assert [run[:2] for run in first] == list(fewer)


def test_repeated_draws_of_list_axes_are_one_run():
    design = Design(_campaign(design="random", runs=50, seed=1))  # two values, 50 draws
    assert len(design) == 50 and {v for run in design for _, v in run} == {0.2, 0.3}
    distinct = list(distinct_runs(design))
    assert sorted(run for _, _, run in distinct) == [(("mission.guidance.radius", 0.2),),
                                                     (("mission.guidance.radius", 0.3),)]  # fmt: skip
    assert distinct[0][0] == 0  # the first draw of each is kept


def test_run_keys_depend_on_the_parameters_only():
    a = run_key((("mission.guidance.radius", 2), ("vehicle.fin.span", 0.06)))
    assert a == run_key((("vehicle.fin.span", 0.06), ("mission.guidance.radius", 2.0)))
    assert a != run_key((("mission.guidance.radius", 2.0), ("vehicle.fin.span", 0.0600001)))
    assert run_key((("x.y", True),)) != run_key((("x.y", 1),))


# -- axis paths ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "path",
    ["mission.guidance.deadband_deg", "mission.initial_state.attitude_deg.2", "mission.waypoints.0.1",
     "vehicle.fin.span", "vehicle.mass.inertia.0", "vehicle.hydrodynamics.overrides.N_rr",
     "mission.simulation.dt"],
)  # fmt: skip
def test_paths_into_the_schemas_are_accepted(path):
    check_path(parse_path(path), SCHEMAS)


@pytest.mark.parametrize(
    ("path", "message"),
    [
        ("mission.guidance.deadband", "'deadband' is not part of mission.guidance (fields: law"),
        ("mission.initial_state.attitude_deg.3", "a list of 3: an index 0 to 2"),
        ("vehicle.fin.span.x", "a value: nothing below it"),
        ("scenario.simulation.duration", "starts with vehicle. or mission."),
        ("mission.vehicle", "set base.vehicle"),
        ("mission", "whole mission file"),
        ("mission..radius", "empty part"),
    ],
)
def test_paths_outside_the_schemas_are_refused(path, message):
    with pytest.raises(PathError, match=message.replace("(", r"\(").replace(".", r"\.")):
        check_path(parse_path(path), SCHEMAS)


def test_overrides_copy_only_what_they_change():
    data = {"a": {"b": (1.0, 2.0, 3.0)}, "c": {"d": 1}, "e": None}
    changed = apply_overrides(data, [(("a", "b", 2), 9.0), (("e", "f"), 5)])
    assert changed == {"a": {"b": [1.0, 2.0, 9.0]}, "c": {"d": 1}, "e": {"f": 5}}
    assert data["a"]["b"] == (1.0, 2.0, 3.0) and changed["c"] is data["c"]
    with pytest.raises(PathError, match="no index 5"):
        apply_overrides(data, [(("a", "b", 5), 1.0)])


# -- checks before any run (the command line) ---------------------------------------------------

BAD = [
    ("mission.guidance.deadband\n    values: [5.0]", "axes.0.path: mission.guidance.deadband: 'deadband'"),
    ("mission.guidance.deadband_deg\n    values: [5.0, 120.0]",
     "axes.0.values.1: mission.guidance.deadband_deg = 120.0 is refused: mission.guidance.deadband_deg: "
     "Input should be less than or equal to 90"),
    ("vehicle.fin.span\n    range: {start: -0.01, stop: 0.07, num: 3}",
     "axes.0.range: vehicle.fin.span = -0.01"),
    ("mission.guidance.law\n    values: [paper, pid]", "axes.0.values.1: mission.guidance.law = 'pid'"),
]  # fmt: skip


@pytest.mark.parametrize(("axis", "message"), BAD)
def test_a_bad_axis_exits_2_with_one_line_before_any_run(axis, message, tmp_path, monkeypatch, capsys):
    import bauv_cli.campaigns.engine as engine

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(engine, "local_client", no_cluster)
    file = _write(tmp_path, f"name: bad\nbase: {{mission: paper-table4}}\naxes:\n  - path: {axis}\n")
    out = tmp_path / "out"
    assert call_bauv(["campaign", str(file), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{file}: ") and message in err[0], err
    assert not out.exists()
    assert call_bauv(["validate", str(file)]) == 2
    assert message in capsys.readouterr().err


def test_the_shipped_campaign_validates(monkeypatch, capsys):
    assert call_bauv(["validate", str(ROOT / "missions" / "campaign-guidance.yaml")]) == 0
    out = capsys.readouterr().out
    assert "valid campaign file (campaign-guidance, grid design, 270 runs over 3 axes" in out


def test_a_missing_base_is_named(tmp_path):
    axis = "{path: mission.guidance.radius, values: [0.3]}"
    file = _write(tmp_path, f"name: x\nbase: {{mission: nowhere.yaml}}\naxes:\n  - {axis}\n")
    with pytest.raises(InputError, match=r"base\.mission: nowhere\.yaml: file does not exist"):
        prepare_campaign(file)


# -- one run ------------------------------------------------------------------------------------


def test_a_run_the_vehicle_cannot_fly_is_a_failed_row_with_its_reason(tmp_path):
    file = _write(tmp_path, "name: x\nbase: {mission: paper-table4}\naxes:\n  - {path: vehicle.mechanism.kp, "
                            "values: [1.0e8]}\n")  # fmt: skip
    prepared = prepare_campaign(file)
    (index, key, overrides), = prepared.runs()  # fmt: skip
    row = run_case(prepared.base, index, key, overrides)
    assert row["status"] == FAILED and row["key"] == key and row["vehicle.mechanism.kp"] == 1.0e8
    assert "mechanism.kp: the limb controller's rate" in row["error"]


# -- summaries ----------------------------------------------------------------------------------


def test_intervals():
    low, high = wilson_interval(8, 10)
    assert low == pytest.approx(0.4902, abs=1e-4) and high == pytest.approx(0.9433, abs=1e-4)
    assert wilson_interval(0, 0) is None
    mean, ci = mean_interval([1.0, 2.0, 3.0])
    assert mean == 2.0 and ci == pytest.approx((2.0 - 2.4842, 2.0 + 2.4842), abs=1e-4)  # t(2) = 4.303
    assert mean_interval([5.0]) == (5.0, None) and mean_interval([]) == (None, None)


def test_a_group_counts_success_over_the_runs_that_finished():
    columns = {"status": [REACHED, REACHED, UNREACHED, FAILED], "mean_efficiency": [80.0, 90.0, None, None],
               "mean_accuracy": [0.2, 0.2, None, None]}  # fmt: skip
    summary = group_summary("mission", columns, np.array([True, True, True, True]))
    assert (summary["runs"], summary["failed"], summary["completed"], summary["reached"]) == (4, 1, 3, 2)
    assert summary["success_rate"] == pytest.approx(2 / 3) and summary["mean"] == 85.0


# -- the row store ------------------------------------------------------------------------------


def test_the_store_keeps_one_row_per_key_and_refuses_another_campaigns_directory(tmp_path):
    from bauv_cli.campaigns.runner import failed_row
    from bauv_cli.io.campaign import CampaignStore

    axis = "{path: mission.guidance.radius, values: [0.2, 0.3, 0.4]}"
    prepared = prepare_campaign(
        _write(tmp_path, f"name: s\nbase: {{mission: paper-table4}}\naxes:\n  - {axis}\n")
    )
    runs = prepared.runs()
    out = tmp_path / "out"
    store = CampaignStore(out, prepared, len(runs), batch_rows=2)
    for index, key, overrides in runs:
        store.add(failed_row(index, key, overrides, "first"))
    store.flush()
    assert len(list((out / "parts").glob("part-*.parquet"))) == 2  # a batch of 2, then the rest
    index, key, overrides = runs[1]
    store.add(failed_row(index, key, overrides, "again"))  # a retried run: the last row wins
    store.flush()
    table = store.stored()
    assert table.column("key").to_pylist() == [key for _, key, _ in runs]
    assert table.column("error").to_pylist() == ["first", "again", "first"]
    assert table.column("mission.guidance.radius").to_pylist() == [0.2, 0.3, 0.4]

    axis = "{path: mission.guidance.radius, values: [0.2, 0.5]}"
    other = prepare_campaign(
        _write(tmp_path, f"name: s\nbase: {{mission: paper-table4}}\naxes:\n  - {axis}\n")
    )
    with pytest.raises(InputError, match="holds the results of another campaign"):
        CampaignStore(out, other, 2, batch_rows=2).stored()


def test_the_embedded_workers_run_without_dask_s_profiler():
    import dask.config

    from bauv_cli.campaigns.engine import local_client

    before = dask.config.get("distributed.worker.profile.enabled")
    with local_client(1) as client:
        said = client.run(lambda: dask.config.get("distributed.worker.profile.enabled"))
    assert list(said.values()) == [False]  # the worker's statistical profiler is off
    assert dask.config.get("distributed.worker.profile.enabled") == before  # the caller's own


@pytest.mark.parametrize(
    ("name", "runs"), [("guidance-1000", 1000), ("headings-1000", 1000), ("guidance-10000", 10000)]
)
def test_the_benchmark_campaigns_are_valid_table_4_campaigns(name, runs):
    from bauv_cli.campaigns.setup import prepare_campaign

    prepared = prepare_campaign(ROOT / "bench" / "campaigns" / f"{name}.yaml")
    assert len(prepared.runs()) == runs  # bench/results.md extrapolates and measures on these
    assert prepared.campaign.base.mission == "paper-table4"
