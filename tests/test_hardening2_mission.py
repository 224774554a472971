"""Issue 15, area D (missions): 3-D arrival and E_d, the closest approach, honest failures.

Every expected value is computed here from the inputs or from the written trajectory (x, y, z
of trajectory.csv), never by the code under test.
"""

from __future__ import annotations

import csv
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.propulsion.flapping import flapping_case
from bauv_cli.simulation.swim import build_swim_model, run_swim
from tests.helpers import run_bauv, vehicle_with

RADIUS = 0.2


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def _mission(path: Path, start, waypoints, *, psi=0.0, max_time=40.0, coast=3.0, extra="") -> Path:
    points = "\n".join(f"  - [{w[0]}, {w[1]}, {w[2]}]" for w in waypoints)
    return _write(
        path,
        f"name: {path.stem}\ninitial_state:\n  position: [{start[0]}, {start[1]}, {start[2]}]\n"
        f"  attitude_deg: [0.0, 0.0, {psi}]\nwaypoints:\n{points}\n"
        f"simulation: {{max_time: {max_time}, coast_time: {coast}}}\n{extra}",
    )


def _trajectory(directory: Path) -> dict[str, np.ndarray]:
    with (directory / "trajectory.csv").open(newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], np.array(rows[1:], dtype=float)
    return {name: body[:, k] for k, name in enumerate(header)}


def test_a_deep_waypoint_is_honestly_unreached_and_e_d_is_3d(tmp_path):
    """A waypoint 3 m deep straight ahead: the paper's 5.3 N buoyant vehicle cannot dive, and
    since issue 19 the command refuses it before flying (exit 2, one line, nothing written).
    Flown in-process it is honestly unreached, with E_d in 3-D: tests/test_depth_metrics.py."""
    target = (6.0, 0.0, 3.0)
    file = _mission(tmp_path / "deep.yaml", (1.0, 0.0, 0.0), [target], max_time=40.0)
    out = tmp_path / "out"
    done = run_bauv(["mission", str(file), "--out", str(out)], cwd=tmp_path)
    assert done.returncode == 2, done.stdout + done.stderr
    assert "all waypoints reached" not in done.stdout
    assert len(done.stderr.strip().splitlines()) == 1 and "net buoyancy" in done.stderr
    assert not out.exists()


def test_accuracy_is_the_closest_approach_on_the_arrival_pass(tmp_path):
    """accuracy: the least 3-D E_d after the switch; accuracy_at_switch: the radius."""
    target = (4.0, 0.05, 0.0)
    file = _mission(tmp_path / "pass.yaml", (0.0, 0.0, 0.0), [target], coast=3.0)
    out = tmp_path / "out"
    done = run_bauv(["mission", str(file), "--out", str(out)], cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    (leg,) = json.loads((out / "summary.json").read_text())["legs"]
    assert leg["reached"]
    assert leg["accuracy_at_switch"] == pytest.approx(RADIUS, abs=1e-5)
    series = _trajectory(out)
    distance = np.sqrt(
        (target[0] - series["x"]) ** 2 + (target[1] - series["y"]) ** 2 + (target[2] - series["z"]) ** 2
    )
    after = series["t"] >= leg["arrival_time"]
    nearest = float(np.min(distance[after]))
    assert nearest < RADIUS - 0.05  # the vehicle does pass closer than the radius
    # the steps are 5 times finer than the 50 Hz samples: never farther, at most a few mm nearer
    assert nearest - 2e-3 <= leg["accuracy"] <= nearest + 1e-9
    assert leg["accuracy"] < leg["accuracy_at_switch"]


@pytest.mark.slow
def test_the_closest_approach_agrees_between_the_kernel_and_the_reference(vehicle, tmp_path):
    from bauv_cli.config.loading import load_mission
    from bauv_cli.guidance.mission import run_mission

    file = _mission(tmp_path / "agree.yaml", (0.0, 0.0, 0.0), [(2.5, 0.05, 0.0)], max_time=20.0, coast=1.5)
    mission = load_mission(file)
    compiled, reference = run_mission(vehicle, mission), run_mission(vehicle, mission, use_compiled=False)
    assert compiled.reached and reference.reached
    assert compiled.result.steps == reference.result.steps
    ((a,), (b,)) = compiled.arrivals, reference.arrivals
    assert a.closest == pytest.approx(b.closest, abs=1e-9)
    assert a.closest_time == pytest.approx(b.closest_time, abs=1e-9)
    assert a.closest < a.distance


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_waypoint_spacing_is_3d(tmp_path):
    """Above one another but far apart in depth: not within the radius (was refused in 2-D).
    On the trimmed vehicle: the paper's cannot dive, and validate refuses its depths (issue 19)."""
    trimmed = Path(__file__).resolve().parent.parent / "configs" / "bauv-trimmed.yaml"
    file = _mission(
        tmp_path / "spaced.yaml",
        (0.0, 0.0, 0.0),
        [(0.1, 0.0, 2.0), (0.1, 0.1, 3.0)],
        extra=f"vehicle: {trimmed}\n",
    )
    done = run_bauv(["validate", str(file)], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    close = _mission(tmp_path / "close.yaml", (0.0, 0.0, 0.0), [(3.0, 0.0, 1.0), (3.0, 0.0, 1.3)])
    done = run_bauv(["validate", str(close)], cwd=tmp_path)
    assert done.returncode == 2 and "waypoints.1" in done.stderr


def test_the_leg_table_wraps_between_points_at_80_columns(tmp_path):
    file = _mission(
        tmp_path / "rotated.yaml",
        (1.991, 17.99, 0.0),
        [(9.659, 17.649, 0.0), (1.991, 17.99, 0.0)],
        max_time=5.0,
    )
    done = run_bauv(["mission", str(file), "--out", str(tmp_path / "out")], cwd=tmp_path, columns=80)
    assert done.returncode == 1, done.stderr
    lines = done.stdout.splitlines()
    table = [line for line in lines if line.startswith("│")]
    assert table
    for line in table:
        assert line.count("(") == line.count(")"), line  # no tuple split across lines
    assert re.search(r"\(9\.659,17\.649,0\)", done.stdout)
    assert "E_d after the coast" in done.stdout.replace("\n", " ")  # the caption explains it


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_sheared_current_deep_down_is_refused(tmp_path):
    extra = "environment: {current: {speed: 0.1, shear: 1.0}}\n"
    deep = _mission(tmp_path / "deep.yaml", (1.0, 0.0, 0.0), [(-5.0, 15.0, 50.0)], extra=extra)
    done = run_bauv(["validate", str(deep)], cwd=tmp_path)
    assert done.returncode == 2
    assert len(done.stderr.strip().splitlines()) == 1
    assert "environment.current.shear" in done.stderr and str(deep) in done.stderr
    shallow = _mission(tmp_path / "shallow.yaml", (1.0, 0.0, 0.0), [(-5.0, 15.0, 0.0)], extra=extra)
    assert run_bauv(["validate", str(shallow)], cwd=tmp_path).returncode == 0
    scenario = _write(
        tmp_path / "scenario.yaml",
        "name: s\ninitial_state:\n  position: [0.0, 0.0, 40.0]\n  attitude_deg: [0, 0, 0]\n"
        "schedule:\n  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}\n"
        f"simulation: {{duration: 1.0}}\n{extra}",
    )
    done = run_bauv(["validate", str(scenario)], cwd=tmp_path)
    assert done.returncode == 2 and "environment.current.shear" in done.stderr


def _leaping_vehicle(vehicle):
    return vehicle_with(vehicle, fin={"span": 10.0 * vehicle.fin.span})


def test_a_vehicle_that_leaves_the_water_fails_on_both_paths(vehicle):
    model = build_swim_model(_leaping_vehicle(vehicle))
    schedule = [(0.0, flapping_case("sideways", "full", 2.0))]
    eta0 = [1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2]
    messages = []
    for use_compiled in (True, False):
        with pytest.raises(SimulationError) as error:
            run_swim(
                model,
                eta0,
                np.zeros(6),
                schedule,
                SimulationSettings(duration=4.0),
                use_compiled=use_compiled,
            )
        messages.append(str(error.value))
    assert messages[0] == messages[1]
    assert "left the water" in messages[0]


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_leaping_vehicle_does_not_arrive(vehicle, tmp_path):
    import yaml

    data = _leaping_vehicle(vehicle).model_dump(mode="json")
    path = _write(tmp_path / "leaping.yaml", yaml.safe_dump(data))
    done = run_bauv(
        ["mission", "paper-table4", "--vehicle", str(path), "--out", str(tmp_path / "o")], cwd=tmp_path
    )
    assert done.returncode == 1, done.stdout + done.stderr
    assert "left the water" in done.stdout + done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_validate_checks_a_vehicles_gains_at_the_default_step(vehicle, tmp_path):
    import yaml

    data = vehicle_with(vehicle, mechanism={"kp": 2.5e7}).model_dump(mode="json")
    path = _write(tmp_path / "stiff.yaml", yaml.safe_dump(data))
    done = run_bauv(["validate", str(path)], cwd=tmp_path)
    # a vehicle file has no step of its own: valid (a file may set a fine enough simulation.dt),
    # but told that every run at the default step refuses it
    assert done.returncode == 0, done.stderr
    said = done.stdout + done.stderr
    assert "mechanism.kp" in said and "default step" in said and "0.0002" in said
    # gains that no step a file may set can resolve are an error
    data = vehicle_with(vehicle, mechanism={"kv": 1.0e6}).model_dump(mode="json")  # kv MIN_DT = 10
    hopeless = _write(tmp_path / "hopeless.yaml", yaml.safe_dump(data))
    done = run_bauv(["validate", str(hopeless)], cwd=tmp_path)
    assert done.returncode == 2 and "mechanism.kv" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    # a mission that sets a step fine enough for those gains is valid (its own step)
    fine = _mission(
        tmp_path / "fine.yaml", (1.0, 0.0, 0.0), [(-5.0, 15.0, 0.0)],
        extra="vehicle: stiff.yaml\n",
    ).read_text().replace("coast_time: 3.0}", "coast_time: 3.0, dt: 0.0001}")  # fmt: skip
    fine_file = _write(tmp_path / "fine.yaml", fine)
    done = run_bauv(["validate", str(fine_file)], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
