"""Issue 15, area A1: the CLI's last-resort handler, ``--quiet``, and a cleaner terminal.

Every expected text here is written out by hand from the issue (one line for an unexpected
error, one actuator warning on stderr, the compile notice only when compiling, every problem
of an invalid file), never taken from the code under test.
"""

from __future__ import annotations

import ast
import importlib
import json
import sys
import tomllib
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest
import yaml
from packaging.specifiers import SpecifierSet

import bauv_cli.cli  # noqa: F401 - registers every command
from bauv_cli.config.errors import InputError
from bauv_cli.config.loading import builtin_vehicle_path, load_mission
from bauv_cli.propulsion.actuator import actuator_check
from tests.helpers import run_bauv

#: The module (``bauv_cli.cli.app`` is also the name of the Typer application it holds).
cli_app = importlib.import_module("bauv_cli.cli.app")

ROOT = Path(__file__).resolve().parents[1]

#: A 0.2 s open-loop run: the actuator check fails for it as for every paper flapping.
SHORT_SCENARIO = (
    "name: short\ninitial_state: {position: [0, 0, 0]}\n"
    "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\nsimulation: {duration: 0.2}\n"
)


def _builtin_vehicle() -> dict:
    return yaml.safe_load(builtin_vehicle_path().read_text())


def _main(monkeypatch, capsys, *args: str) -> tuple[int, str, str]:
    """Run ``bauv ARGS`` in this process through the console-script entry point."""
    monkeypatch.setattr(cli_app.signal, "signal", lambda *_: None)  # keep pytest's handlers
    monkeypatch.setattr(sys, "argv", ["bauv", *args])
    with pytest.raises(SystemExit) as stopped:
        cli_app.main()
    out, err = capsys.readouterr()
    return stopped.value.code, out, err


def _raise_runtime_error(*args, **kwargs):
    raise RuntimeError("loader exploded\nin two lines")


# --- 1. the last-resort handler ------------------------------------------------------------


def test_an_unexpected_exception_is_one_line_and_exit_1(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr("bauv_cli.config.loading.load_vehicle", _raise_runtime_error)
    code, out, err = _main(monkeypatch, capsys, "coeffs", "--out", str(tmp_path / "c"))
    assert code == 1
    assert err.splitlines() == [
        "internal error: RuntimeError: loader exploded in two lines; run with --debug for the traceback"
    ]
    assert "Traceback" not in out + err
    assert not (tmp_path / "c").exists()


def test_with_debug_an_unexpected_exception_shows_its_traceback(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr("bauv_cli.config.loading.load_vehicle", _raise_runtime_error)
    code, _, err = _main(monkeypatch, capsys, "coeffs", "--out", str(tmp_path / "c"), "--debug")
    assert code == 1
    assert "Traceback (most recent call last)" in err
    assert "_raise_runtime_error" in err  # the frame that raised
    assert err.splitlines()[-1] == "internal error: RuntimeError: loader exploded in two lines"


def test_usage_errors_still_behave(tmp_path):
    unknown = run_bauv(["coeffs", "--bogus"], cwd=tmp_path)
    assert unknown.returncode == 2
    assert len(unknown.stderr.splitlines()) == 1 and unknown.stderr.startswith("bauv coeffs: ")
    assert "--bogus" in unknown.stderr and "Traceback" not in unknown.stderr
    bad_value = run_bauv(["sweep", "--mode", "sideway"], cwd=tmp_path)
    assert bad_value.returncode == 2
    assert len(bad_value.stderr.splitlines()) == 1 and "'sideway'" in bad_value.stderr
    missing = run_bauv(["openloop"], cwd=tmp_path)
    assert (
        missing.returncode == 2
        and missing.stderr.strip() == "bauv openloop: Missing argument 'SCENARIO.yaml'."
    )
    bare = run_bauv([], cwd=tmp_path)
    assert bare.returncode == 0 and bare.stdout.startswith("Usage: bauv") and bare.stderr == ""
    empty = run_bauv(["mission", "square", "--out="], cwd=tmp_path)
    assert empty.returncode == 2
    assert empty.stderr.strip() == "bauv: --out: an empty path is not an output directory"
    assert list(tmp_path.iterdir()) == []


def test_bauv_imports_no_private_module_of_a_library():
    """``typer._click`` (gone from some releases) or any other library's ``_private`` module."""
    private = []
    for path in sorted((ROOT / "bauv_cli").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            for name in names:
                if name.split(".")[0] not in ("bauv_cli", "__future__") and "._" in f".{name}":
                    private.append(f"{path.relative_to(ROOT)}: {name}")
    assert private == []


def test_the_installed_typer_is_in_the_pinned_range():
    dependencies = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    (typer_pin,) = [d for d in dependencies if d.split(">")[0].split("<")[0].strip() == "typer"]
    specifier = SpecifierSet(typer_pin[len("typer") :])
    assert specifier.contains("0.22.0") and specifier.contains("0.29.3")  # the versions tried
    assert not specifier.contains("1.0")
    assert specifier.contains(version("typer")), (version("typer"), typer_pin)


@pytest.mark.slow  # a whole calibration
def test_calibrate_of_a_fin_that_starts_beyond_the_paper_landscape_lengths(tmp_path):
    """The issue's `bauv calibrate --vehicle` (the vehicle x2): a model constructor's ValueError.

    The landscape used to fly fins 0.12 to 0.16 m long, and a plate starting 0.13 m from the
    pivot (legal for this vehicle's 0.2 m fin) was refused as bad input. Issue 17 removes the
    cause: the landscape's lengths are sized to the vehicle's own fin (0.18, 0.2, 0.22 m), all
    longer than the root. (The one-line refusal of a constructor's ValueError is checked in
    tests/test_calibration_any_vehicle.py.)
    """
    data = _builtin_vehicle()
    data["fin"].update(root=0.13, length=0.2)
    vehicle = tmp_path / "long_root.yaml"
    vehicle.write_text(yaml.safe_dump(data))
    result = run_bauv(["calibrate", "--vehicle", str(vehicle), "--out", "cal"], cwd=tmp_path)
    assert "Traceback" not in result.stderr
    document = json.loads((tmp_path / "cal" / "calibration.json").read_text())
    assert sorted({round(p["length"], 6) for p in document["landscape"]}) == [0.18, 0.2, 0.22]
    assert result.returncode == 0 and document["qualified"], result.stderr


# --- 2. --quiet ------------------------------------------------------------------------------


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_quiet_anywhere_leaves_the_results_and_drops_warnings_and_notices(tmp_path):
    (tmp_path / "s.yaml").write_text(SHORT_SCENARIO)
    loud = run_bauv(["openloop", "s.yaml", "--out", "loud"], cwd=tmp_path)
    assert loud.returncode == 0, loud.stderr
    assert "warning:" in loud.stderr
    for args in (
        ["--quiet", "openloop", "s.yaml", "--out", "q1"],
        ["openloop", "s.yaml", "--out", "q2", "--quiet"],
    ):
        quiet = run_bauv(args, cwd=tmp_path)
        assert quiet.returncode == 0, quiet.stderr
        assert quiet.stderr == ""
        assert "Actuator demand against Table A1" in quiet.stdout and "wrote " in quiet.stdout
    report = run_bauv(["report", "q1", "--quiet"], cwd=tmp_path)
    assert report.returncode == 0 and report.stderr == "" and "Actuator demand" in report.stdout
    assert "--quiet" in run_bauv(["--help"], cwd=tmp_path).stdout


def test_quiet_keeps_errors(tmp_path):
    result = run_bauv(["--quiet", "mission", "no-such-mission.yaml"], cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith("no-such-mission.yaml: file does not exist")


def test_quiet_drops_validate_advisories(tmp_path):
    data = _builtin_vehicle()
    data["mass"]["W"] = 50.0  # above B = 44.54 N: legal, and warned about
    heavy = tmp_path / "heavy.yaml"
    heavy.write_text(yaml.safe_dump(data))
    loud = run_bauv(["validate", str(heavy)], cwd=tmp_path)
    assert loud.returncode == 0 and "sinks when the fin stops" in loud.stderr
    quiet = run_bauv(["validate", str(heavy), "--quiet"], cwd=tmp_path)
    assert quiet.returncode == 0 and quiet.stderr == ""
    assert "valid vehicle file" in quiet.stdout


@pytest.mark.parametrize(
    "args",
    [
        ["coeffs", "--out", "c"],
        ["warm"],
        ["validate", "sideways"],
        ["campaign", "missing.yaml", "--out", "camp"],  # bad input: the error still prints
        ["plot", "missing-dir"],
        ["report", "missing-dir"],
        ["calibrate", "--speed", "9", "--out", "cal"],  # refused before any run
        ["sweep", "--speed", "9"],
        ["mission", "missing.yaml"],
    ],
)
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_every_command_accepts_quiet(tmp_path, args):
    loud = run_bauv(args, cwd=tmp_path)
    quiet = run_bauv([*args, "--quiet"], cwd=tmp_path)
    assert quiet.returncode == loud.returncode, quiet.stderr
    assert "No such option" not in quiet.stderr
    if loud.returncode == 0:
        assert quiet.stderr == ""
    else:  # errors print in quiet mode too
        assert quiet.stderr.strip() and quiet.stderr.splitlines()[0] == loud.stderr.splitlines()[0]


@pytest.mark.slow
def test_a_quiet_campaign_prints_its_tables_and_nothing_on_stderr(tmp_path):
    (tmp_path / "tiny.yaml").write_text(
        "name: tiny\nbase: {mission: paper-table4}\n"
        "axes:\n  - {path: mission.guidance.deadband_deg, values: [5.0, 10.0]}\n"
    )
    result = run_bauv(["campaign", "tiny.yaml", "--out", "c", "--workers", "1", "--quiet"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # no "runs to fly" notice, no progress, no library warnings
    assert "campaign tiny (mission)" in result.stdout and "wrote " in result.stdout


# --- 3. one limb warning, on stderr ----------------------------------------------------------


def test_the_actuator_warnings_are_one_line_on_stderr(tmp_path):
    (tmp_path / "s.yaml").write_text(SHORT_SCENARIO)
    result = run_bauv(["openloop", "s.yaml", "--out", "o"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1, result.stderr
    assert "Actuonix L16, 150:1" in warnings[0] and "rated speed" in warnings[0]
    assert "run proceeds anyway" in warnings[0]
    assert "warning" not in result.stdout
    assert "Actuator demand against Table A1" in result.stdout  # the table stays with the results
    document = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert len(document["actuator"]["warnings"]) >= 2  # the per-limb list is still a result


def test_a_constant_limb_length_is_not_a_span(vehicle):
    speeds = np.zeros((2, 3))
    forces = np.zeros((2, 3))
    lengths = np.array([[0.19, 0.25, 0.30], [0.19, 0.26, 0.40]])  # limb 1 stays at 190 mm
    report = actuator_check(vehicle.actuator, speeds, forces, lengths)
    assert report.warnings == (
        "limb 1 stays at 190.0 mm, outside the actuator's length range 208.0-348.0 mm",
        "limb 3 spans 300.0-400.0 mm, outside the actuator's length range 208.0-348.0 mm",
    )


# --- 4. the compile notice -------------------------------------------------------------------


#: The kernels that an open-loop run, then a captive sweep, call from Python: missing from the
#: cache, the run compiles them (the kernels they call load from the cache). Not the kernels
#: that only kernels call (vehicle_rates_kernel, fin_terms_kernel, propulsion_kernel in these
#: runs): numba does not compile those again while their callers are cached.
SWIM_KERNELS = ("advance_kernel", "swim_outputs_kernel")
CAPTIVE_KERNELS = ("captive_advance_kernel", "captive_outputs_kernel")


@pytest.mark.slow
def test_the_compile_notice_prints_only_when_the_run_compiles(tmp_path, cold_numba_cache):
    """The run's kernels not cached: the first run compiles and says so, the same run again does not.

    A copy of the session's cold `bauv warm` cache (``cold_numba_cache``) without the cache
    files of the kernels these runs call, so that each first run compiles them (a few seconds,
    not the whole core).
    """
    assert cold_numba_cache.returncode == 0, cold_numba_cache.stderr
    cache = cold_numba_cache.copy(tmp_path / "cache")
    for name in (*SWIM_KERNELS, *CAPTIVE_KERNELS):
        files = [path for path in cache.glob("*/*") if f".{name}-" in path.name]
        assert any(path.suffix == ".nbi" for path in files) and any(path.suffix == ".nbc" for path in files)
        for path in files:
            path.unlink()
    env = {"NUMBA_CACHE_DIR": str(cache), "BAUV_AOT": "0"}  # numba's cache, not a shipped core
    (tmp_path / "s.yaml").write_text(SHORT_SCENARIO)
    notice = "compiling the simulation core"
    first = run_bauv(["openloop", "s.yaml", "--out", "o1"], cwd=tmp_path, env=env, timeout=600)
    assert first.returncode == 0, first.stderr
    assert notice in first.stderr
    again = run_bauv(["openloop", "s.yaml", "--out", "o2"], cwd=tmp_path, env=env, timeout=600)
    assert again.returncode == 0, again.stderr
    assert notice not in again.stderr
    # a captive sweep steps in its own kernel (issue 23): compiled, and said, on its first run only
    sweep = run_bauv(["sweep", "--out", "sw"], cwd=tmp_path, env=env, timeout=600)
    assert sweep.returncode == 0, sweep.stderr
    assert notice in sweep.stderr
    sweep = run_bauv(["sweep", "--out", "sw2"], cwd=tmp_path, env=env, timeout=600)
    assert sweep.returncode == 0, sweep.stderr
    assert notice not in sweep.stderr


# --- 5. coeffs of another vehicle ------------------------------------------------------------


def test_coeffs_of_another_vehicle_leaves_out_the_papers_columns(tmp_path):
    data = _builtin_vehicle()
    data["hull"]["b"] = 2 * data["hull"]["b"]  # another hull: Appendix B is not its reference
    data["hull"]["l"] = data["hull"]["l"] + data["hull"]["b"] / 2
    data["mechanism"]["mu"] += data["hull"]["b"] / 2  # the fin stays at the longer hull's end
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(data))
    result = run_bauv(["coeffs", "--vehicle", str(other), "--out", "o"], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "rel. diff." not in result.stdout
    assert "for its own vehicle, not this one" in " ".join(result.stdout.split())
    document = json.loads((tmp_path / "o" / "coeffs.json").read_text())
    assert document["paper_vehicle"] is False
    assert set(document["paper"]) == set(document["coefficients"])  # the block stays in the file
    again = run_bauv(["report", "o"], cwd=tmp_path)
    assert again.returncode == 0 and "rel. diff." not in again.stdout
    paper = run_bauv(["coeffs", "--out", "p"], cwd=tmp_path)
    assert paper.returncode == 0 and "rel. diff." in paper.stdout
    assert json.loads((tmp_path / "p" / "coeffs.json").read_text())["paper_vehicle"] is True


# --- 6. validate: every problem, and the closest key -----------------------------------------


BAD_MISSION = """\
name: bad
initial_state: {position: [0, 0, 0]}
waypoints: [[0, 0, 0], [5, 0, 0]]
guidance: {deadbnd_deg: 3, radius: -1}
simulation: {max_tme: 50}
"""


def test_validate_lists_every_problem_with_the_closest_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD_MISSION)
    result = run_bauv(["validate", str(bad)], cwd=tmp_path)
    assert result.returncode == 2
    assert sorted(result.stderr.splitlines()) == sorted(
        [
            f"{bad}: guidance.radius: Input should be greater than 0",
            f"{bad}: guidance.deadbnd_deg: unknown key (not part of the schema); did you mean deadband_deg?",
            f"{bad}: simulation.max_tme: unknown key (not part of the schema); did you mean max_time?",
        ]
    )


def test_other_commands_print_the_first_problem_with_its_suggestion(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(BAD_MISSION.replace("radius: -1", "radius: 0.2").replace("max_tme", "max_time"))
    result = run_bauv(["mission", str(bad), "--out", "o"], cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.splitlines() == [
        f"{bad}: guidance.deadbnd_deg: unknown key (not part of the schema); did you mean deadband_deg?"
    ]
    assert not (tmp_path / "o").exists()


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_suggestion_inside_a_list_an_optional_section_and_a_vehicle(tmp_path):
    data = _builtin_vehicle()
    data["mechanism"]["kpp"] = data["mechanism"].pop("kp")
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(yaml.safe_dump(data))
    result = run_bauv(["validate", str(vehicle)], cwd=tmp_path)
    assert result.returncode == 2
    assert sorted(result.stderr.splitlines()) == [
        f"{vehicle}: mechanism.kp: required field is missing",
        f"{vehicle}: mechanism.kpp: unknown key (not part of the schema); did you mean kp?",
    ]
    scenario = tmp_path / "s.yaml"
    scenario.write_text(SHORT_SCENARIO.replace("frequency:", "frequncy:"))
    result = run_bauv(["validate", str(scenario)], cwd=tmp_path)
    assert result.stderr.splitlines() == [
        f"{scenario}: schedule.0.frequncy: unknown key (not part of the schema); did you mean frequency?"
    ]
    mission = tmp_path / "m.yaml"
    current = BAD_MISSION.replace(
        "guidance: {deadbnd_deg: 3, radius: -1}", "environment: {current: {sped: 0}}"
    )
    mission.write_text(current.replace("max_tme", "max_time"))
    result = run_bauv(["validate", str(mission)], cwd=tmp_path)
    assert result.stderr.splitlines() == [
        f"{mission}: environment.current.sped: unknown key (not part of the schema); did you mean speed?"
    ]


def test_a_mission_file_with_one_problem_has_no_problem_list(tmp_path):
    good = tmp_path / "good.yaml"
    good.write_text(
        BAD_MISSION.replace("deadbnd_deg: 3, radius: -1", "radius: -1").replace("max_tme", "max_time")
    )
    with pytest.raises(InputError) as error:
        load_mission(good)
    assert error.value.lines() == [f"{good}: guidance.radius: Input should be greater than 0"]
