"""Issue 15, area C: ``bauv report`` and ``bauv plot`` read result files bounded and checked.

Wrong items 4 and 5 (unbounded reads; tracebacks on damaged or extreme files), ``bauv report
FILE``, the final-state table, and the property test of issue 8 extended to result
directories: damaged mission, open-loop, sweep, coefficients and campaign results give exit 0
or 2, never a traceback, and one line on stderr for exit 2.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.helpers import call_bauv, run_bauv

SCENARIO = """name: short
initial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, -90.0]}
schedule:
  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}
simulation: {duration: 0.5}
"""

MISSION = """name: plan
initial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}
waypoints:
  - [2.0, 0.0, 0.0]
guidance: {}
simulation: {max_time: 0.6, coast_time: 0.1}
"""

CAMPAIGN = """name: tiny
base: {mission: plan.yaml}
design: grid
axes:
  - path: mission.guidance.deadband_deg
    values: [5.0, 20.0]
  - path: mission.guidance.law
    values: [paper, proportional]
"""

#: The summary document and its time series (or table) of each kind of result.
LAYOUT = {
    "mission": ("summary.json", "trajectory.csv"),
    "openloop": ("summary.json", "trajectory.csv"),
    "sweep": ("sweep.json", "sweep.csv"),
    "coeffs": ("coeffs.json", "coeffs.csv"),
    "campaign": ("campaign.json", "campaign.parquet"),
}


@pytest.fixture(scope="module")
def made(tmp_path_factory) -> dict[str, Path]:
    """One short valid result directory of each kind, made once for the module.

    In this process (:func:`call_bauv`, the same command line without a subprocess' start-up),
    but the campaign, which starts a local cluster: a subprocess of its own, as a user runs it.
    """
    base = tmp_path_factory.mktemp("results")
    (base / "scenario.yaml").write_text(SCENARIO)
    (base / "plan.yaml").write_text(MISSION)
    (base / "campaign.yaml").write_text(CAMPAIGN)
    commands = {
        "openloop": ["openloop", str(base / "scenario.yaml"), "--out", str(base / "openloop")],
        "mission": ["mission", str(base / "plan.yaml"), "--out", str(base / "mission")],
        "sweep": ["sweep", "--out", str(base / "sweep")],
        "coeffs": ["coeffs", "--out", str(base / "coeffs")],
    }
    for kind, args in commands.items():
        assert call_bauv(args) in (0, 1), kind
        assert (base / kind / LAYOUT[kind][0]).is_file(), kind
    campaign = ["campaign", "campaign.yaml", "--out", "campaign", "--workers", "1"]
    done = run_bauv(campaign, cwd=base, timeout=600)
    assert done.returncode in (0, 1), done.stderr
    assert (base / "campaign" / LAYOUT["campaign"][0]).is_file(), done.stderr
    return {kind: base / kind for kind in LAYOUT}


def _copy(made: dict[str, Path], kind: str, target: Path) -> Path:
    out = target / kind
    shutil.copytree(made[kind], out, symlinks=True)
    shutil.rmtree(out / "figures", ignore_errors=True)
    return out


def _restamp(directory: Path, summary: str, member: str) -> None:
    """Record ``member``'s present size and checksum in the summary (a forger's recomputation)."""
    document = json.loads((directory / summary).read_text())
    data = (directory / member).read_bytes()
    document["files"][member] = {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
    (directory / summary).write_text(json.dumps(document))


def _refused(done, *words: str) -> str:
    """The one stderr line of a refusal (exit 2), which must contain every word."""
    assert done.returncode == 2, (done.returncode, done.stdout[-500:], done.stderr[-2000:])
    assert "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    for word in words:
        assert word in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("command", ["report", "plot"])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_fifo_series_is_refused_without_blocking(made, tmp_path, command):
    out = _copy(made, "openloop", tmp_path)
    (out / "trajectory.csv").unlink()
    os.mkfifo(out / "trajectory.csv")
    done = run_bauv([command, str(out)], timeout=60)
    _refused(done, "trajectory.csv", "FIFO")


@pytest.mark.parametrize("command", ["report", "plot"])
def test_a_link_to_dev_zero_is_refused(made, tmp_path, command):
    out = _copy(made, "mission", tmp_path)
    (out / "trajectory.csv").unlink()
    (out / "trajectory.csv").symlink_to("/dev/zero")
    done = run_bauv([command, str(out)], timeout=60)
    _refused(done, "trajectory.csv", "outside the result directory")


def test_a_link_out_of_the_directory_is_refused_even_to_the_right_file(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    elsewhere = tmp_path / "elsewhere.csv"
    shutil.move(out / "trajectory.csv", elsewhere)
    (out / "trajectory.csv").symlink_to(elsewhere)
    _refused(run_bauv(["report", str(out)], timeout=60), "trajectory.csv", "outside the result directory")


def test_a_link_inside_the_directory_is_followed(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    (out / "trajectory.csv").rename(out / "kept.csv")
    (out / "trajectory.csv").symlink_to("kept.csv")
    done = run_bauv(["report", str(out)], timeout=120)
    assert done.returncode == 0, done.stderr
    assert "state after" in done.stdout


def test_a_link_loop_is_refused(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    (out / "trajectory.csv").unlink()
    (out / "trajectory.csv").symlink_to("trajectory.csv")
    _refused(run_bauv(["report", str(out)], timeout=60), "trajectory.csv")


@pytest.mark.parametrize("name", ["/dev/zero", "../outside.csv", "sub/trajectory.csv", ".."])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_member_names_must_be_plain_names_inside_the_directory(made, tmp_path, name):
    out = _copy(made, "openloop", tmp_path)
    (tmp_path / "outside.csv").write_text("t\n0\n")
    document = json.loads((out / "summary.json").read_text())
    document["files"] = {name: {"bytes": 1, "sha256": "0" * 64}, **document["files"]}
    (out / "summary.json").write_text(json.dumps(document))
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=60), "summary.json", repr(name), "plain file name")


def test_the_size_is_checked_against_the_summary_before_reading(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    with open(out / "trajectory.csv", "a") as handle:
        handle.write("0,0\n")
    recorded = json.loads((out / "summary.json").read_text())["files"]["trajectory.csv"]["bytes"]
    line = _refused(run_bauv(["report", str(out)], timeout=60), "summary.json", "trajectory.csv")
    assert f"{recorded + 4} bytes, not the {recorded} it recorded" in line


def test_a_series_beyond_the_stated_maximum_is_refused_unread(made, tmp_path):
    """A sparse 1 GiB + 1 byte trajectory.csv, its size recorded in the summary: no byte read."""
    out = _copy(made, "openloop", tmp_path)
    size = (1 << 30) + 1
    with open(out / "trajectory.csv", "r+b") as handle:
        handle.truncate(size)
    document = json.loads((out / "summary.json").read_text())
    document["files"]["trajectory.csv"]["bytes"] = size
    (out / "summary.json").write_text(json.dumps(document))
    for command in ("report", "plot"):
        line = _refused(run_bauv([command, str(out)], timeout=60), "trajectory.csv")
        assert f"is {size} bytes, more than the {1 << 30}" in line


def test_a_summary_that_is_not_a_regular_file_is_refused(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "summary.json").symlink_to("/dev/zero")
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=60), "summary.json")


def _csv_column_set(path: Path, column: str, values: tuple[str, str]) -> None:
    lines = path.read_text().splitlines()
    index = lines[0].split(",").index(column)
    rows = [line.split(",") for line in lines[1:]]
    for k, row in enumerate(rows):
        row[index] = values[k % 2]
    path.write_text("\n".join([lines[0], *(",".join(row) for row in rows)]) + "\n")


@pytest.mark.parametrize("kind", ["mission", "openloop"])
def test_positions_beyond_any_run_are_refused(made, tmp_path, kind):
    out = _copy(made, kind, tmp_path)
    _csv_column_set(out / "trajectory.csv", "x", ("1e308", "-1e308"))
    _restamp(out, "summary.json", "trajectory.csv")
    _refused(run_bauv(["plot", str(out)], timeout=120), "trajectory.csv", "x", "beyond")


def test_a_long_line_in_a_series_is_refused(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    with open(out / "trajectory.csv", "a") as handle:
        handle.write("0" * 10_000 + "\n")
    _restamp(out, "summary.json", "trajectory.csv")
    _refused(run_bauv(["plot", str(out)], timeout=120), "trajectory.csv", "longer than")


def test_too_many_samples_are_refused(tmp_path, monkeypatch):
    from bauv_cli.config.errors import InputError
    from bauv_cli.io import results

    path = tmp_path / "series.csv"
    path.write_text("t,x\n" + "".join(f"{k},0\n" for k in range(12)))
    monkeypatch.setattr(results, "MAX_SAMPLES", 11)
    with pytest.raises(InputError, match="more than the 11 samples"):
        results.read_series(path, ("t", "x"))
    monkeypatch.setattr(results, "MAX_SAMPLES", 12)
    assert len(results.read_series(path, ("t", "x"))["t"]) == 12


@pytest.mark.parametrize("kind", ["openloop", "campaign"])
def test_a_summary_nested_100000_deep_is_refused(made, tmp_path, kind):
    out = _copy(made, kind, tmp_path)
    summary = out / LAYOUT[kind][0]
    text = summary.read_text()
    summary.write_text(text.replace('"schema"', '"deep": ' + "[" * 100_000 + "]" * 100_000 + ', "schema"', 1))
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=120), summary.name, "nested deeper than 64")


def test_nesting_of_65_levels_is_refused_and_64_accepted(tmp_path):
    from bauv_cli.config.errors import InputError
    from bauv_cli.io.reading import load_json_document

    with pytest.raises(InputError, match="nested deeper than 64"):
        load_json_document(tmp_path / "x.json", b"[" * 65 + b"]" * 65)
    deepest: list = []
    for _ in range(63):
        deepest = [deepest]
    assert load_json_document(tmp_path / "x.json", b"[" * 64 + b"]" * 64) == deepest


@pytest.mark.parametrize("literal", ["1e400", "-1e400", "NaN", "Infinity", "1e308", "1" * 40])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_numbers_that_are_not_finite_or_beyond_the_bounds_are_refused(made, tmp_path, literal):
    out = _copy(made, "campaign", tmp_path)
    summary = out / "campaign.json"
    document = json.loads(summary.read_text())
    document["counts"]["total"] = "@NUMBER@"
    summary.write_text(json.dumps(document).replace('"@NUMBER@"', literal))
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=120), "campaign.json", "damaged")


@pytest.mark.parametrize("value", [10**18, -3, 2.5, True])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_campaign_counts_are_whole_numbers_of_runs_within_the_bound(made, tmp_path, value):
    out = _copy(made, "campaign", tmp_path)
    summary = out / "campaign.json"
    document = json.loads(summary.read_text())
    path = next(iter(document["axes"]))
    document["axes"][path]["points"][0]["runs"] = value
    for point in document["axes"][path]["points"]:
        point["mean"] = 1e99
    summary.write_text(json.dumps(document))
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=120), "campaign.json", f"axes.{path}.points.0.runs")


def test_campaign_means_near_the_float_limit_with_many_runs_are_refused(made, tmp_path):
    """Issue 15: means of +-1e308 with 10^30 runs ended in numpy's arange."""
    out = _copy(made, "campaign", tmp_path)
    summary = out / "campaign.json"
    document = json.loads(summary.read_text())
    for axis in document["axes"].values():
        for k, point in enumerate(axis["points"]):
            point["runs"], point["mean"] = 10**30, (1e308 if k % 2 else -1e308)
            point["mean_ci"] = [-1e308, 1e308]
    summary.write_text(json.dumps(document))
    for command in ("report", "plot"):
        _refused(run_bauv([command, str(out)], timeout=120), "campaign.json", "damaged")


@pytest.mark.parametrize("command", ["report", "plot"])
def test_a_file_given_as_the_directory_is_called_a_file(made, tmp_path, command):
    out = _copy(made, "openloop", tmp_path)
    line = _refused(run_bauv([command, str(out / "summary.json")], timeout=60), "summary.json")
    assert "is a file, not a result directory" in line and "does not exist" not in line
    assert f"{out} holds a result" in line


def test_report_of_a_missing_directory_still_says_it_does_not_exist(tmp_path):
    _refused(run_bauv(["report", str(tmp_path / "nothing")], timeout=60), "directory does not exist")


def test_the_final_state_table_fits_80_columns_and_wraps_yaw(made, tmp_path):
    out = _copy(made, "openloop", tmp_path)
    document = json.loads((out / "summary.json").read_text())
    document["final_state"]["psi"] = math.radians(1599.8)  # 4 turns and 159.8 degrees
    document["final_state"]["phi"] = math.radians(-200.0)  # one turn the other way, 160 degrees
    document["name"] = "a dorsoventral trial, 2 Hz"  # a title of 44 characters
    (out / "summary.json").write_text(json.dumps(document))  # the summary itself is not hashed
    done = run_bauv(["report", str(out)], columns=80, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    title = next(k for k, line in enumerate(lines) if "state after" in line)
    assert "a dorsoventral trial, 2 Hz: state after 0.5 s" in lines[title]
    assert lines[title + 1].lstrip().startswith("┏")  # the title takes one line
    psi = next(line for line in lines if line.startswith("│ psi"))
    assert "159.8000 (+4 turns)" in psi and "1599.8" not in psi
    phi = next(line for line in lines if line.startswith("│ phi"))
    assert "160.0000 (-1 turn)" in phi
    assert "summary.json keeps the raw angles" in done.stdout
    end = next(k for k, line in enumerate(lines) if "summary.json keeps the raw angles" in line)
    assert end - title == 20  # title, 16 lines of table, 4 of caption: no line wrapped
    assert all(len(line) <= 80 for line in lines[title : end + 1])


def test_wrapped_degrees_of_known_angles():
    from bauv_cli.io.trajectory import wrapped_degrees

    for degrees, shown, turns in ((1599.8, 159.8, 4), (180.0, 180.0, 0), (-180.0, 180.0, -1),
                                  (540.0, 180.0, 1), (-181.0, 179.0, -1), (359.0, -1.0, 1)):  # fmt: skip
        value, whole = wrapped_degrees(math.radians(degrees))
        assert whole == turns and value == pytest.approx(shown, abs=1e-9), degrees


def test_the_stated_bounds_are_the_configuration_bounds():
    from bauv_cli.config.campaign import MAX_RUNS
    from bauv_cli.config.mission import MAX_COORDINATE
    from bauv_cli.config.settings import MAX_STEPS, SimulationSettings
    from bauv_cli.io import results

    largest = SimulationSettings.model_json_schema()["properties"]["max_distance"]["maximum"]
    assert largest == results.MAX_POSITION
    assert results.MAX_COORDINATE == MAX_COORDINATE
    assert results.MAX_RUNS == MAX_RUNS
    assert results.MAX_SAMPLES == MAX_STEPS + 1


# ---------------------------------------------------------------- the property test (issue 8)

#: Values a damaged number may take: huge, not finite, negative, tiny, of the wrong type.
HOSTILE = ["@1e400@", "@-1e400@", "@NaN@", "@Infinity@", 1e308, -1e308, 1e99, -1.0, -(10**30), 10**30,
           5e-324, 0, "text", "[b]x[/b]", None, True, [], {}, [1, [2, [3]]], {"a": {"b": None}}]  # fmt: skip


def _leaves(node, prefix=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield (*prefix, key)
            yield from _leaves(value, (*prefix, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield (*prefix, index)
            yield from _leaves(value, (*prefix, index))


def _summary_text(document) -> str:
    text = json.dumps(document)
    for literal in ("1e400", "-1e400", "NaN", "Infinity"):
        text = text.replace(f'"@{literal}@"', literal)
    return text.replace('"@DEEP@"', "[" * 5000 + "]" * 5000)


@st.composite
def damaged_summaries(draw, document):
    document = copy.deepcopy(document)
    for _ in range(draw(st.integers(1, 3))):
        paths = [path for path in _leaves(document) if path[:1] != ("files",)] or [("name",)]
        path = draw(st.sampled_from(paths))
        parent = document
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["replace", "replace", "replace", "delete", "deep"]))
        if action == "delete" and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            value = "@DEEP@" if action == "deep" else draw(st.sampled_from(HOSTILE))
            parent[path[-1]] = copy.deepcopy(value)  # never a shared object of HOSTILE
    return _summary_text(document)


def _damage_member(draw, out: Path, summary: str, member: str) -> None:
    path = out / member
    action = draw(st.sampled_from(["truncate", "numbers", "garbage", "link", "extra", "none"]))
    if action == "truncate":
        data = path.read_bytes()
        path.write_bytes(data[: draw(st.integers(0, max(len(data) - 1, 0)))])
    elif action == "numbers" and path.suffix == ".csv":
        lines = path.read_text().splitlines()
        row = draw(st.integers(1, max(len(lines) - 1, 1))) if len(lines) > 1 else 0
        fields = lines[row].split(",")
        column = draw(st.integers(0, len(fields) - 1))
        fields[column] = draw(st.sampled_from(["1e308", "-1e308", "nan", "inf", "1e400", "x", "", "1e99"]))
        lines[row] = ",".join(fields)
        path.write_text("\n".join(lines) + "\n")
    elif action == "garbage":
        path.write_bytes(bytes(draw(st.lists(st.integers(0, 255), max_size=64))))
    elif action == "link":
        path.unlink()
        path.symlink_to(draw(st.sampled_from(["/dev/zero", "/etc/hostname", summary, member, "missing"])))
    elif action == "extra":  # a stray file, perhaps one another kind of result would read
        names = [name for name in ("extra.csv", "trajectory.csv", "sweep.json", "notes") if name != summary]
        (out / draw(st.sampled_from(names))).write_text("x,y\n1,2\n")
    if action != "link" and path.is_file() and draw(st.booleans()):
        _restamp(out, summary, member)  # a forger who recomputes the checksum


# derandomized: CI draws the same 25 damages every run (a new draw that fails would stop a
# landing for a reason unrelated to it); explore more with --hypothesis-seed=N, as done for
# seeds 11-16 when this was set.
@settings(
    max_examples=25, deadline=None, derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)  # fmt: skip
@given(data=st.data())
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_damaged_result_directories_never_crash_report_or_plot(made, tmp_path, monkeypatch, capsys, data):
    kind = data.draw(st.sampled_from(sorted(LAYOUT)))
    summary, member = LAYOUT[kind]
    out = tmp_path / "case"
    shutil.rmtree(out, ignore_errors=True)  # hypothesis reuses tmp_path between examples
    shutil.copytree(made[kind], out)
    shutil.rmtree(out / "figures", ignore_errors=True)
    if data.draw(st.booleans()):
        _damage_member(data.draw, out, summary, member)
    if data.draw(st.booleans()):
        document = json.loads((out / summary).read_text())
        (out / summary).write_text(data.draw(damaged_summaries(document)))
    capsys.readouterr()
    for command in ("report", "plot"):
        code = call_bauv([command, str(out)])
        captured = capsys.readouterr()
        assert "Traceback" not in captured.err, captured.err
        assert code in (0, 2), (command, code, captured.err)
        if code == 2:
            assert len(captured.err.strip().splitlines()) == 1, captured.err


@pytest.mark.parametrize("where", ["point", "interval", "map"])
def test_campaign_success_rates_lie_between_0_and_1(made, tmp_path, where):
    out = _copy(made, "campaign", tmp_path)
    summary = out / "campaign.json"
    document = json.loads(summary.read_text())
    point = next(iter(document["axes"].values()))["points"][0]
    if where == "point":
        point["success_rate"] = 1.5
    elif where == "interval":
        point["success_ci"] = [-0.5, 0.5]
    else:
        document["maps"][0]["success_rate"][0][0] = 42.0
    summary.write_text(json.dumps(document))
    _refused(run_bauv(["plot", str(out)], timeout=120), "campaign.json", "outside 0 to 1")


def test_a_fifo_or_device_given_as_the_directory_says_what_it_is(tmp_path):
    os.mkfifo(tmp_path / "pipe")
    _refused(run_bauv(["report", str(tmp_path / "pipe")], timeout=60), "is a FIFO (named pipe), not a result")
    _refused(run_bauv(["plot", "/dev/null"], timeout=60), "/dev/null: is a device, not a result directory")


def test_a_campaign_summary_whose_axes_are_a_number_is_refused_by_plot(tmp_path):
    # found by the property test above: "axes": 5e-324 reached .items() (AttributeError, exit 1)
    from bauv_cli.config.errors import InputError
    from bauv_cli.io.results import _campaign_fields, _Fields

    document = {"kind": "mission", "axes": 5e-324, "maps": [], "counts": {"total": 1}}
    with pytest.raises(InputError) as refused:
        _campaign_fields(_Fields(tmp_path / "campaign.json", document))
    assert refused.value.field == "axes"


def test_a_value_rich_cannot_render_is_one_line_not_an_internal_error(tmp_path):
    # found by the property test in CI: a campaign table cell altered to a float
    # (rich's NotRenderableError, exit 1) is a damaged result (exit 2)
    from rich.errors import NotRenderableError

    from bauv_cli.cli.common import reported
    from bauv_cli.config.errors import InputError

    with pytest.raises(InputError) as refused, reported(tmp_path / "campaign.json"):
        raise NotRenderableError("unable to render float")
    assert "incomplete or altered result file" in refused.value.message
