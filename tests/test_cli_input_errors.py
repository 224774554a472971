"""Bad vehicle files are refused: exit 2, one line naming file and field, no output files."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
import yaml

from bauv_cli.config.loading import builtin_vehicle_path
from tests.helpers import run_bauv

BASE = yaml.safe_load(builtin_vehicle_path().read_text())


def _with(path: tuple[str, ...], value=None, delete: bool = False) -> dict:
    data = yaml.safe_load(builtin_vehicle_path().read_text())
    node = data
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value
    return data


CASES = {
    "missing_field": (yaml.safe_dump(_with(("hull", "d"), delete=True)), "hull.d", "missing"),
    "unknown_key": (yaml.safe_dump(_with(("hull", "diameter"), 0.1)), "hull.diameter", "unknown"),
    "negative_length": (yaml.safe_dump(_with(("hull", "b"), -0.3)), "hull.b", "greater than 0"),
    "non_number": (yaml.safe_dump(_with(("mass", "W"), "heavy")), "mass.W", "number"),
    "inconsistent_sections": (yaml.safe_dump(_with(("hull", "l"), 0.70)), "hull.l", "differs"),
    "density_typo": (yaml.safe_dump(_with(("environment", "rho"), 1.03e-3)), "environment.rho", ""),
    "hf_inside_hull": (yaml.safe_dump(_with(("hydrodynamics", "hf"), 0.03)), "hydrodynamics.hf", "exceed"),
    "unknown_override": (
        yaml.safe_dump(_with(("hydrodynamics", "overrides"), {"N_rrr": 1.0})),
        "hydrodynamics.overrides",
        "unknown coefficient",
    ),
    "malformed_yaml": ("hull: {a: 0.059\nmass: [\n", "", "malformed YAML"),
    "empty_file": ("", "", "empty"),
    "not_a_mapping": ("- 1\n- 2\n", "", "mapping"),
    "boolean_number": (yaml.safe_dump(_with(("hull", "b"), True)), "hull.b", "valid number"),
    "string_number": (yaml.safe_dump(_with(("hull", "n"), "2")), "hull.n", "valid number"),
    "number_flag": (
        yaml.safe_dump(_with(("hydrodynamics", "surface_radiation_damping"), 1)),
        "hydrodynamics.surface_radiation_damping",
        "valid boolean",
    ),
    "duplicate_key": (
        builtin_vehicle_path().read_text().replace("\nhull:", "\nhull:\n  d: 0.2  #", 1),
        "hull.d",
        "duplicate key",
    ),
    "pectoral_fin_off_the_hull": (
        yaml.safe_dump(_with(("hydrodynamics", "x_fin"), 19.0)),
        "hydrodynamics.x_fin",
        "outside",
    ),
    "recursive_alias": ("name: &x [*x]\n", "", ""),
    "moved_key": (yaml.safe_dump(_with(("fin", "mass"), 0.1)), "fin.mass", "now mechanism.moving_mass"),
    "buoyancy_beyond_displacement": (yaml.safe_dump(_with(("mass", "B"), 1000.0)), "mass.B", "can displace"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_vehicle_file_is_refused(tmp_path, case):
    text, field, words = CASES[case]
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    out = tmp_path / "out"
    result = run_bauv(["coeffs", "--vehicle", str(bad), "--out", str(out)], tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.endswith("\n"), result.stderr
    line = result.stderr.rstrip("\n")
    assert line.startswith(f"{bad}: ")
    if field:
        assert f": {field}: " in line
    assert words in line
    assert "Traceback" not in result.stderr
    assert not out.exists()
    assert result.stdout == ""


def test_missing_file_is_refused(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    result = run_bauv(["coeffs", "--vehicle", str(missing), "--out", str(tmp_path / "o")], tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == f"{missing}: file does not exist"
    assert not (tmp_path / "o").exists()


def test_validate_reports_the_same_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_with(("hull", "b"), -0.3)))
    result = run_bauv(["validate", str(bad)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{bad}: hull.b: ")


def test_validate_accepts_the_paper_vehicle(tmp_path):
    result = run_bauv(["validate", str(builtin_vehicle_path())], tmp_path)
    assert result.returncode == 0
    assert "valid vehicle file" in result.stdout


def test_debug_flag_shows_the_traceback(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("")
    result = run_bauv(["--debug", "validate", str(bad)], tmp_path)
    assert result.returncode == 2
    assert "Traceback" in result.stderr


@pytest.mark.parametrize(
    "args, words",
    [
        (["sweep", "--mode", "foo"], "bauv sweep: Invalid value for '--mode'"),
        (["sweep", "--speed", "9"], "bauv sweep: Invalid value for '--speed'"),
        (["sweep", "--speed", "nan"], "bauv sweep: Invalid value for '--speed': nan is not a finite"),
        (["nothing"], "bauv: No such command 'nothing'"),
        (["validate"], "bauv validate: Missing argument"),
    ],
)
def test_usage_errors_are_one_line(tmp_path, args, words):
    result = run_bauv(args, tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(words), result.stderr
    assert not (tmp_path / "outputs").exists()


def test_non_finite_numbers_are_refused(tmp_path):
    bad = tmp_path / "nan.yaml"
    bad.write_text(yaml.safe_dump(_with(("mass", "cg"), [0.24195, float("nan"), 0.05])))
    result = run_bauv(["coeffs", "--vehicle", str(bad), "--out", str(tmp_path / "o")], tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == f"{bad}: mass.cg.1: Input should be a finite number"
    assert not (tmp_path / "o").exists()


def test_a_vehicle_whose_mass_matrix_is_not_positive_definite_is_bad_input(tmp_path):
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(yaml.safe_dump(_with(("hydrodynamics", "overrides"), {"Y_vdot": 100.0})))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: s\nvehicle: v.yaml\ninitial_state: {position: [0, 0, 0]}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\n"
        "simulation: {duration: 1.0}\n"
    )
    result = run_bauv(["openloop", str(scenario)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip().startswith(f"{vehicle}: hydrodynamics.overrides: mass matrix")
    assert not (tmp_path / "outputs").exists()


@pytest.mark.parametrize(
    "text, words",
    [
        ("{", "not JSON"),
        ('{"schema": "x"}', "schema: not a bauv result file"),
        ('{"schema": "bauv.coeffs/1"}', "incomplete or altered result file"),
    ],
)
def test_report_refuses_broken_result_files(tmp_path, text, words):
    (tmp_path / "coeffs.json").write_text(text)
    result = run_bauv(["report", str(tmp_path)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == f"{tmp_path / 'coeffs.json'}: {words}" or words in result.stderr
    assert "Traceback" not in result.stderr


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_vehicle_file_alone_is_not_judged_by_a_step_it_does_not_have(tmp_path):
    """Fast limb gains need a small simulation.dt, which only a scenario sets."""
    fast = tmp_path / "fast.yaml"
    fast.write_text(yaml.safe_dump(_with(("mechanism", "kp"), 1.0e5)))  # sqrt(kp) dt = 1.26
    assert run_bauv(["validate", str(fast)], tmp_path).returncode == 0
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: s\nvehicle: fast.yaml\ninitial_state: {position: [0, 0, 0]}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\n"
        "simulation: {duration: 1.0, dt: 0.004}\n"
    )
    result = run_bauv(["validate", str(scenario)], tmp_path)
    assert result.returncode == 2 and f"{fast}: mechanism.kp: " in result.stderr
    scenario.write_text(scenario.read_text().replace("dt: 0.004", "dt: 0.001"))
    assert run_bauv(["validate", str(scenario)], tmp_path).returncode == 0


def test_a_closed_pipe_keeps_the_results_and_exits_quietly(tmp_path):
    command = f"{sys.executable} -m bauv_cli coeffs --out c | head -1"
    result = subprocess.run(
        ["bash", "-c", f"{command}; exit ${{PIPESTATUS[0]}}"], cwd=tmp_path,
        capture_output=True, text=True, env={**os.environ, "COLUMNS": "200"}, timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert (tmp_path / "c" / "coeffs.json").is_file() and (tmp_path / "c" / "coeffs.csv").is_file()


@pytest.mark.parametrize(
    "path, value, field, words",
    [
        (("mechanism", "B_angles_deg"), [90.0, 90.0, 90.0], "mechanism", "singular"),
        (("hydrodynamics", "overrides"), {"X_udot": 100.0}, "hydrodynamics.overrides", "positive definite"),
    ],
)
def test_validate_refuses_a_vehicle_that_no_run_could_fly(tmp_path, path, value, field, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_with(path, value)))
    result = run_bauv(["validate", str(bad)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{bad}: {field}: ") and words in result.stderr
    assert result.stderr.count("\n") == 1, result.stderr


def test_an_output_directory_that_cannot_be_made_is_bad_input(tmp_path):
    blocker = tmp_path / "afile"
    blocker.write_text("")
    out = blocker / "sub"
    result = run_bauv(["coeffs", "--out", str(out)], tmp_path)
    assert result.returncode == 2
    assert result.stderr == f"{out}: output directory is not a directory ({blocker} is a file)\n"
    assert result.stdout == ""


def test_result_files_get_the_usual_permissions(tmp_path):
    env = {**os.environ, "COLUMNS": "200"}
    result = subprocess.run(
        ["sh", "-c", f"umask 022 && {sys.executable} -m bauv_cli coeffs --out o"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    for name in ("coeffs.json", "coeffs.csv"):
        assert (tmp_path / "o" / name).stat().st_mode & 0o777 == 0o644


def test_validate_warns_about_a_legal_but_unstable_or_sinking_vehicle(tmp_path):
    odd = tmp_path / "odd.yaml"
    data = _with(("mass", "cg"), [0.24195, 0.0, -0.01])  # 10 mm above the CB (z = 0)
    data["mass"]["W"] = 50.0  # above B = 44.54 N
    odd.write_text(yaml.safe_dump(data))
    result = run_bauv(["validate", str(odd)], tmp_path)
    assert result.returncode == 0, result.stderr
    # warnings go to stderr (issue 15: results on stdout, warnings and notices on stderr)
    assert "10.0 mm above the CB" in result.stderr and "sinks when the fin stops" in result.stderr
    plain = run_bauv(["validate", str(builtin_vehicle_path())], tmp_path)
    # the paper's vehicle: stable, buoyant; only its limbs at rest are shorter than the L16's range
    # (issue 17, item 4: a warning, docs/model.md "Actuator check")
    warnings = [line for line in plain.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "with the fin at rest the limbs are 193.6-193.8 mm" in warnings[0]
    assert plain.returncode == 0 and "warning" not in plain.stdout
