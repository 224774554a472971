"""Refusing what cannot be flown (issue 19, item 1): the vertical-authority trial and its verdicts.

The paper's vehicle is 5.3 N positively buoyant; the issue measured what its fin and hull can
push down: 0.12 N in the captive sweep, 0.4-1.0 N in free swims, about 1.3 N of hull lift at
20 deg of pitch. A mission asking it for 3 m is refused (exit 2, one line, nothing written);
the trimmed vehicle (0.22 N) is not.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import yaml

from bauv_cli.config.loading import builtin_vehicles, load_vehicle
from bauv_cli.config.mission import Mission
from bauv_cli.guidance import vertical
from tests.helpers import run_bauv, vehicle_with

#: The paper vehicle's guidance defaults (its turning-circle trial), written into the files so
#: that the trimmed vehicle's missions do not depend on its own turning-circle trial.
GUIDANCE = {"radius": 0.2, "turn_radius": 0.7634, "lead_time": 1.0, "approach_distance": 6.871,
            "cruise_frequency": 2.0, "turn_frequency": 3.5, "lookahead": 4.58}  # fmt: skip


def mission_data(depth: float, max_time: float = 30.0) -> dict:
    return {
        "name": f"deep{depth:g}",
        "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
        "waypoints": [[4.0, 0.0, 1.0], [8.0, 0.0, depth]],
        "guidance": GUIDANCE,
        "simulation": {"max_time": max_time},
    }


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    """Every test measures (or reads) the trial in its own cache directory."""
    monkeypatch.setenv("BAUV_CACHE_DIR", str(tmp_path / "cache"))
    vertical._MEMORY.clear()
    return tmp_path / "cache"


@pytest.fixture(scope="module")
def paper_authority():
    return vertical.measure_authority(load_vehicle())


def test_the_paper_vehicles_authority_lies_within_the_issues_measurements(paper_authority):
    # more than the captive sweep's 0.12 N and the free swims' lower 0.4 N, less than the hull's
    # lift at 20 deg (1.3 N): the trial pitches the vehicle less than that
    assert 0.4 <= paper_authority.authority <= 1.3
    assert 0.0 < paper_authority.pitch_deg < 20.0  # nose down, less than 20 deg
    assert paper_authority.dive_case == 2.0  # the bottom bias dives (measured by the lead)


def _dives(vehicle_data, net: float, authority) -> bool:
    """Independently of the bisection: a copy with B - W = net, swum as the trial swims, ends deeper."""
    from bauv_cli.propulsion.flapping import flapping_parameters
    from bauv_cli.simulation.integrator import SimulationSettings
    from bauv_cli.simulation.swim import build_swim_model, run_swim

    copy = vehicle_with(vehicle_data, mass={"B": vehicle_data.mass.W + net})
    eta0 = [0.0, 0.0, authority.start_depth, 0.0, 0.0, 0.0]
    schedule = [(0.0, flapping_parameters("dorsoventral", "bottom", authority.frequency))]
    result = run_swim(
        build_swim_model(copy), eta0, [0.0] * 6, schedule, SimulationSettings(duration=authority.duration)
    )
    last = result.time >= authority.duration - 2.0 / authority.frequency
    return float(np.polyfit(result.time[last], result.states[last, 2], 1)[0]) > 0.0


def test_below_the_authority_it_dives_above_it_rises(paper_authority):
    paper = load_vehicle()
    assert _dives(paper, 0.9 * paper_authority.authority, paper_authority)
    assert not _dives(paper, 1.1 * paper_authority.authority, paper_authority)
    assert not _dives(paper, paper.mass.B - paper.mass.W, paper_authority)  # the paper's 5.3 N


def test_the_trial_is_cached_on_disk_and_a_damaged_file_is_measured_again(private_cache, monkeypatch):
    trimmed = load_vehicle(builtin_vehicles()["bauv-trimmed"])
    first = vertical.vertical_authority(trimmed)
    files = list(private_cache.glob("vertical-*.txt"))
    assert len(files) == 1
    vertical._MEMORY.clear()

    def no_trial(vehicle):
        raise AssertionError("the trial ran again")

    monkeypatch.setattr(vertical, "measure_authority", no_trial)
    assert vertical.vertical_authority(trimmed) == first  # read back from the file, exactly
    files[0].write_text("authority = nan\n")
    vertical._MEMORY.clear()
    with pytest.raises(AssertionError, match="ran again"):
        vertical.vertical_authority(trimmed)


def test_the_verdicts(paper_authority, monkeypatch):
    monkeypatch.setattr(vertical, "vertical_authority", lambda vehicle: paper_authority)
    paper = load_vehicle()
    plan = Mission.model_validate(mission_data(3.0))
    refused = vertical.depth_feasibility(paper, plan)
    assert refused.status == "refused" and refused.waypoint == 0  # 1 m is below the surface layer already
    assert refused.net_buoyancy == pytest.approx(44.54 - 39.24)
    shallow = Mission.model_validate({**mission_data(0.1), "waypoints": [[4.0, 0.0, 0.1], [8.0, 0.0, 0.0]]})
    assert vertical.depth_feasibility(paper, shallow).status == "surface"  # 0.1 m: within the floating layer
    a = paper_authority.authority
    marginal = vehicle_with(paper, mass={"W": paper.mass.B - 1.2 * a})
    assert vertical.depth_feasibility(marginal, plan).status == "marginal"
    fine = vehicle_with(paper, mass={"W": paper.mass.B - 0.8 * a})
    assert vertical.depth_feasibility(fine, plan).status == "ok"
    heavy = vehicle_with(paper, mass={"W": paper.mass.B + 1.0})
    sinks = vertical.depth_feasibility(heavy, plan)
    assert sinks.status == "not_buoyant" and sinks.waypoint == 0  # it sinks: nothing to refuse


def test_the_surface_layer_is_the_floating_depth_plus_the_radius():
    paper = load_vehicle()
    layer = vertical.surface_layer(paper, 0.2)
    # 88 % of a 0.114 m hull submerged: its axis a little below the surface, less than a radius
    assert 0.2 < layer < 0.2 + 0.5 * paper.hull.d
    assert math.isinf(vertical.surface_layer(vehicle_with(paper, mass={"B": paper.mass.W}), 0.2))


def _write(folder, data) -> str:
    file = folder / "deep.yaml"
    file.write_text(yaml.safe_dump(data))
    return file.name


def test_the_paper_vehicle_asked_for_3m_is_refused_in_one_line(tmp_path):
    name = _write(tmp_path, mission_data(3.0))
    done = run_bauv(["mission", name, "--out", "out"], cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr
    line = lines[0]
    assert line.startswith(f"{name}: waypoints.0: ")
    assert "net buoyancy 5.3 N" in line and "largest steady downward force" in line
    assert "--vehicle bauv-trimmed" in line
    assert not (tmp_path / "out").exists()  # nothing written
    checked = run_bauv(["validate", name], cwd=tmp_path)
    assert checked.returncode == 2 and checked.stderr.strip().splitlines() == lines


def test_the_trimmed_vehicle_is_flown(tmp_path):
    name = _write(tmp_path, mission_data(3.0, max_time=10.0))
    done = run_bauv(["mission", name, "--vehicle", "bauv-trimmed", "--out", "out"], cwd=tmp_path)
    assert done.returncode in (0, 1), done.stderr  # flown (reaching is helper guide's depth control)
    document = json.loads((tmp_path / "out" / "summary.json").read_text())
    check = document["depth_check"]
    assert check["status"] == "ok" and check["net_buoyancy"] == pytest.approx(0.22)
    assert check["authority"] > check["net_buoyancy"]
    assert "net buoyancy" not in document["reason"]  # within its authority: no buoyancy excuse
    valid = run_bauv(["validate", name], cwd=tmp_path)  # its own vehicle: the paper's, refused
    assert valid.returncode == 2


def test_a_marginal_vehicle_is_flown_and_its_reason_says_the_buoyancy(tmp_path, paper_authority):
    paper = load_vehicle()
    data = yaml.safe_load(builtin_vehicles()["bauv-trimmed"].read_text())
    data["mass"]["W"] = round(paper.mass.B - 1.15 * paper_authority.authority, 4)
    data["mass"]["B"] = paper.mass.B
    (tmp_path / "marginal.yaml").write_text(yaml.safe_dump(data))
    name = _write(tmp_path, mission_data(3.0, max_time=15.0))
    done = run_bauv(["mission", name, "--vehicle", "marginal.yaml", "--out", "out"], cwd=tmp_path)
    document = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert document["depth_check"]["status"] == "marginal", document["depth_check"]
    assert done.returncode == 1 and not document["completed"]
    assert "net buoyancy" in document["reason"] and "largest steady downward force" in document["reason"]
    assert "net buoyancy" in done.stdout and "within the margin: flown" in done.stdout


def test_the_trial_keeps_to_the_frequencies_the_guidance_flies():
    paper = load_vehicle()
    assert vertical.trial_frequency_grid(paper) == (2.5, 2.75, 3.0, 3.25, 3.5)  # up to its 3.5 Hz turn
    from bauv_cli.config.scaling import scale_vehicle

    grid = vertical.trial_frequency_grid(scale_vehicle(paper, 2.0))  # twice as long: 1/sqrt(2) slower
    assert max(grid) == pytest.approx(3.5 / math.sqrt(2.0), rel=1e-3) and min(grid) < 2.5


def test_a_mission_that_forbids_the_trials_dive_is_marginal_with_the_reason(paper_authority, monkeypatch):
    monkeypatch.setattr(vertical, "vertical_authority", lambda vehicle: paper_authority)
    paper = load_vehicle()
    fine = vehicle_with(paper, mass={"W": paper.mass.B - 0.5 * paper_authority.authority})
    plan = Mission.model_validate(mission_data(3.0))
    assert vertical.depth_feasibility(fine, plan).status == "ok"
    without = Mission.model_validate({**mission_data(3.0), "depth": {"law": "none"}})
    verdict = vertical.depth_feasibility(fine, without)
    assert verdict.status == "marginal" and "depth.law: none" in verdict.note()
    limit = 0.5 * paper_authority.pitch_deg  # the trial pitched further down than this
    capped = Mission.model_validate({**mission_data(3.0), "depth": {"pitch_limit": limit}})
    verdict = vertical.depth_feasibility(fine, capped)
    assert verdict.status == "marginal" and "depth.pitch_limit" in verdict.caveat


def test_the_trial_key_holds_the_trial_and_the_physics(monkeypatch):
    paper = load_vehicle()
    key = vertical.trial_key(paper)
    monkeypatch.setattr(vertical, "TRIAL_DURATION", vertical.TRIAL_DURATION + 1.0)
    assert vertical.trial_key(paper) != key  # a changed trial is measured again
    monkeypatch.setattr(vertical, "TRIAL_DURATION", vertical.TRIAL_DURATION - 1.0)
    assert vertical.trial_key(paper) == key
    monkeypatch.setattr(vertical, "physics_fingerprint", lambda: "other physics")
    assert vertical.trial_key(paper) != key  # so is one on changed physics
    assert len(vertical.PHYSICS_SOURCES) >= 5


def test_implausible_cached_figures_are_measured_again(private_cache, monkeypatch):
    trimmed = load_vehicle("bauv-trimmed")
    path = private_cache / f"vertical-{vertical.trial_key(trimmed)}.txt"
    good = vertical.VerticalAuthority(0.9, 3.5, 15.0, 5.2, 2.0, 13.0, 0.5, 27.0)
    vertical.write_cached(path, good, "test")
    assert vertical.is_cached(trimmed) and vertical.vertical_authority(trimmed) == good
    for bad in ({"authority": -0.1}, {"frequency": 0.0}, {"dive_case": 7.0}):
        vertical._MEMORY.clear()
        vertical.write_cached(path, vertical.VerticalAuthority(**{**good.__dict__, **bad}), "test")
        assert not vertical.is_cached(trimmed)


def test_a_swim_that_stops_does_not_dive(monkeypatch):
    from bauv_cli.config.errors import SimulationError

    def stops(*args, **kwargs):
        raise SimulationError("pitch angle reached the Euler-angle singularity")

    monkeypatch.setattr(vertical, "run_swim", stops)
    rate, pitch, speed = vertical._swim(load_vehicle(), 0.0, "bottom", 3.5, 1.0)
    assert rate == -math.inf and math.isnan(pitch) and math.isnan(speed)
    with pytest.raises(SimulationError, match="vertical-authority trial of paper-bauv"):
        vertical.measure_authority(load_vehicle())
