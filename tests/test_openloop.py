"""Open-loop scenarios (Set 2): schema, command, result files."""

from __future__ import annotations

import csv
import itertools
import json
import math
from pathlib import Path

import pytest

from bauv_cli.config.errors import InputError
from bauv_cli.config.loading import builtin_scenarios, builtin_vehicle_path, load_scenario
from bauv_cli.simulation.openloop import run_open_loop
from tests.helpers import run_bauv

ROOT = Path(__file__).resolve().parent.parent

SHORT = """name: short
vehicle: {vehicle}
initial_state:
  position: [1.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, -90.0]
schedule:
  - {{t: 0.0, mode: sideways, case: starboard, frequency: 3.5}}
  - {{t: 1.0, mode: off}}
simulation: {{duration: 2.0}}
"""


@pytest.fixture
def short_scenario(tmp_path):
    path = tmp_path / "short.yaml"
    path.write_text(SHORT.format(vehicle=builtin_vehicle_path()))
    return path


@pytest.mark.parametrize("name", ["sideways.yaml", "dorsoventral.yaml"])
def test_shipped_scenarios_are_valid(name):
    scenario = load_scenario(ROOT / "scenarios" / name)
    assert scenario.simulation.duration == 60.0
    assert scenario.initial_state.eta[5] == pytest.approx(-math.pi / 2)


def test_the_checkout_scenarios_are_the_packaged_ones():
    """One source of truth: scenarios/*.yaml link to the files shipped in the package."""
    packaged = builtin_scenarios()
    assert sorted(packaged) == ["dorsoventral", "sideways"]
    for name, path in packaged.items():
        checkout = ROOT / "scenarios" / f"{name}.yaml"
        assert checkout.is_symlink()
        assert checkout.read_text() == path.read_text()


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_builtin_scenario_runs_by_name_from_any_directory(tmp_path):
    result = run_bauv(["validate", "sideways"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "paper-figure-14-sideways" in result.stdout
    elsewhere = tmp_path / "elsewhere" / "scenarios" / "sideways.yaml"  # a typo'd real path
    result = run_bauv(["openloop", str(elsewhere)], tmp_path)
    assert result.returncode == 2 and result.stderr.startswith(f"{elsewhere}: file does not exist")
    missing = run_bauv(["validate", "sideway"], tmp_path)
    assert missing.returncode == 2
    assert missing.stderr == "sideway: file does not exist\n"
    typo = run_bauv(["openloop", "sideway"], tmp_path)
    assert typo.stderr == "sideway: file does not exist (built-in scenarios: dorsoventral, sideways)\n"


def test_openloop_command_writes_the_contract_files(tmp_path, short_scenario):
    result = run_bauv(["openloop", str(short_scenario)], tmp_path)
    assert result.returncode == 0, result.stderr
    out = tmp_path / "outputs" / "openloop" / "short"
    doc = json.loads((out / "summary.json").read_text())
    assert doc["schema"] == "bauv.openloop/1" and doc["name"] == "short"
    assert doc["sim_time"] == pytest.approx(2.0)
    assert doc["wall_time"] > 0
    states = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    assert list(doc["final_state"]) == states
    assert doc["actuator"]["feasible"] is False and doc["actuator"]["warnings"]
    # from rest the flow along the fin is the vehicle's own, forward: never reversed in 2 s
    assert doc["fin_flow"]["reversed_fraction"] == 0.0 and doc["fin_flow"]["mean_axial_flow"] > 0
    rows = list(csv.reader((out / "trajectory.csv").open()))
    # issue 20 appends the power columns after every earlier one
    assert rows[0][-4:] == ["fin_axial_flow", "gamma", "limb_power", "hull_power"]
    assert rows[0][:20] == ["t", *states, "beta", "F_X", "F_Y", "F_Z", "K", "M", "N"]
    times = [float(r[0]) for r in rows[1:]]
    assert times[0] == 0.0 and times[-1] == pytest.approx(2.0)
    assert max(b - a for a, b in itertools.pairwise(times)) <= 0.02 + 1e-9  # >= 50 Hz
    assert "warning" in result.stderr and "warning" not in result.stdout  # warnings: stderr


def test_the_schedule_turns_the_fin_off(vehicle, short_scenario):
    run = run_open_loop(vehicle, load_scenario(short_scenario))
    beta = run.result.output("beta")
    late = run.result.time > 1.6
    # starboard bias at 3.5 Hz (period 0.29 s) reaches beta = 0 again before t = 1.3 s
    assert max(abs(b) for b in beta[late]) < math.radians(1.0)
    assert run.result.state("psi")[-1] > -math.pi / 2  # the starboard bias turned the nose


BAD = {
    "alias": ("case: starboard", "case: bottom", "schedule.0.case"),
    "frequency": ("frequency: 3.5}", "frequency: 9.0}", "schedule.0.frequency"),
    "unknown": ("simulation: {duration: 2.0}", "simulation: {duration: 2.0, speed: 1}", "simulation.speed"),
    "first_time": ("{t: 0.0, mode: sideways", "{t: 0.5, mode: sideways", "schedule.0.t"),
    "pitch": ("[0.0, 0.0, -90.0]", "[0.0, 90.0, -90.0]", "initial_state.attitude_deg"),
    "boolean_frequency": ("frequency: 3.5}", "frequency: true}", "schedule.0.frequency"),
    "string_frequency": ("frequency: 3.5}", "frequency: '3.5'}", "schedule.0.frequency"),
    "real_case": ("case: starboard", "case: 2.0", "schedule.0.case"),
    "order": ("{t: 1.0, mode: off}", "{t: 0.0, mode: off}", "schedule.1.t"),
    "after_end": ("{t: 1.0, mode: off}", "{t: 2.0, mode: off}", "schedule.1.t"),
    "far_away": ("[1.0, 0.0, 0.0]", "[1e6, 0.0, 0.0]", "initial_state.position"),
    "union_member_of_a_mapping": ("case: starboard", "case: {a: 1}", "schedule.0.case"),
    "signed_leading_dot": ("frequency: 3.5}", "frequency: -.5}", "schedule.0.frequency"),
    "duplicate_key": (
        "simulation: {duration: 2.0}",
        "simulation: {duration: 2.0, duration: 3}",
        "simulation.duration",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_scenarios_are_refused(tmp_path, short_scenario, case):
    old, new, field = BAD[case]
    text = short_scenario.read_text()
    assert old in text
    short_scenario.write_text(text.replace(old, new, 1))
    with pytest.raises(InputError) as error:
        load_scenario(short_scenario)
    assert error.value.field == field
    assert "more problem" not in error.value.message  # one problem, counted once
    result = run_bauv(["openloop", str(short_scenario)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{short_scenario}: {field}: ")
    assert result.stderr.count("\n") == 1 and result.stderr.endswith("\n"), result.stderr
    assert not (tmp_path / "outputs").exists()


def test_numbers_in_exponent_form_are_numbers(tmp_path, short_scenario):
    """YAML 1.1 reads 1e6 as a string; bauv reads it as the number YAML 1.2 (and users) mean."""
    text = short_scenario.read_text().replace("[1.0, 0.0, 0.0]", "[1e1, 0.0, 25e-1]")
    short_scenario.write_text(text)
    assert load_scenario(short_scenario).initial_state.position == (10.0, 0.0, 2.5)


def test_a_vehicle_too_fast_for_the_step_is_refused_before_the_run(tmp_path, short_scenario):
    vehicle = tmp_path / "fast.yaml"
    vehicle.write_text(builtin_vehicle_path().read_text().replace("kp: 2500.0", "kp: 1.0e+7"))
    assert "1.0e+7" in vehicle.read_text()
    result = run_bauv(["openloop", str(short_scenario), "--vehicle", str(vehicle)], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{vehicle}: mechanism.kp: ")
    assert result.stderr.count("\n") == 1, result.stderr
    assert not (tmp_path / "outputs").exists()


def test_missing_scenario_vehicle_is_refused(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SHORT.format(vehicle="nowhere.yaml"))
    result = run_bauv(["validate", str(path)], tmp_path)
    assert result.returncode == 2 and ": vehicle: " in result.stderr


def test_validate_accepts_a_scenario(tmp_path, short_scenario):
    result = run_bauv(["validate", str(short_scenario)], tmp_path)
    assert result.returncode == 0 and "valid scenario file" in result.stdout
