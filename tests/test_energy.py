"""Energy integrated with the run (issue 20, item 1): the summary's ``energy`` block, the power
columns of trajectory.csv, per-leg energy, campaign rows, and the states' bookkeeping.

The acceptance: an open-loop run's ``energy.limb_work`` within 1 % of sum integral
max(F_i d_dot_i, 0) dt recomputed from trajectory.csv at its output rate; ``cost_of_transport``
= limb_work / (W distance) within 1 %; a mission's per-leg limb_work sums to its total.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from bauv_cli.config.loading import load_vehicle
from bauv_cli.config.nomenclature import ENERGY_STATES
from tests.helpers import run_bauv, stored_and_older

#: Table 1's weight of the paper's vehicle [N] (configs/bauv.yaml: mass.W).
PAPER_WEIGHT = 39.24
SCENARIO = """name: energy-cruise
initial_state:
  position: [1.0, 0.0, 0.0]
  attitude_deg: [0.0, 0.0, -90.0]
schedule:
  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}
simulation: {duration: 10.0}
"""


def _series(path) -> dict[str, np.ndarray]:
    table = np.genfromtxt(path, delimiter=",", names=True)
    return {name: table[name] for name in table.dtype.names}


@pytest.fixture(scope="module")
def openloop(tmp_path_factory):
    folder = tmp_path_factory.mktemp("openloop")
    (folder / "cruise.yaml").write_text(SCENARIO)
    done = run_bauv(["openloop", "cruise.yaml", "--out", "out", "--quiet"], cwd=folder)
    assert done.returncode == 0, done.stderr
    summary = json.loads((folder / "out" / "summary.json").read_text())
    return summary, _series(folder / "out" / "trajectory.csv")


def test_the_vehicle_weighs_what_table_1_says():
    assert load_vehicle(None).mass.W == PAPER_WEIGHT


def test_limb_work_matches_the_trajectory_within_one_percent(openloop):
    summary, track = openloop
    positive = sum(np.maximum(track[f"F_{i}"] * track[f"d_dot_{i}"], 0.0) for i in (1, 2, 3))
    recomputed = float(np.trapezoid(positive, track["t"]))
    work = summary["energy"]["limb_work"]
    assert recomputed > 1.0  # the fin flapped for 10 s: joules, not round-off
    assert work == pytest.approx(recomputed, rel=0.01)
    net = float(np.trapezoid(track["limb_power"], track["t"]))
    assert summary["energy"]["limb_work_net"] == pytest.approx(net, rel=0.01)
    assert summary["energy"]["limb_work_net"] <= work


def test_cost_of_transport_is_limb_work_over_weight_times_distance(openloop):
    summary, track = openloop
    steps = np.diff(np.column_stack([track["x"], track["y"], track["z"]]), axis=0)
    distance = float(np.sum(np.linalg.norm(steps, axis=1)))
    energy = summary["energy"]
    assert distance > 1.0
    assert energy["cost_of_transport"] == pytest.approx(
        energy["limb_work"] / (PAPER_WEIGHT * distance), rel=0.01
    )


def test_the_power_columns_are_the_limbs_and_the_wrench_on_the_hull(openloop):
    summary, track = openloop
    limbs = sum(track[f"F_{i}"] * track[f"d_dot_{i}"] for i in (1, 2, 3))
    # trajectory.csv holds 10 significant digits: the products agree to those
    np.testing.assert_allclose(track["limb_power"], limbs, rtol=1e-6, atol=1e-9)
    wrench = ("F_X", "F_Y", "F_Z", "K", "M", "N")
    hull = sum(track[f] * track[v] for f, v in zip(wrench, ("u", "v", "w", "p", "q", "r"), strict=True))
    np.testing.assert_allclose(track["hull_power"], hull, rtol=1e-6, atol=1e-9)
    mean = float(np.trapezoid(hull, track["t"]) / (track["t"][-1] - track["t"][0]))
    assert summary["energy"]["hull_power"] == pytest.approx(mean, rel=1e-6)
    positive = sum(np.maximum(track[f"F_{i}"] * track[f"d_dot_{i}"], 0.0) for i in (1, 2, 3))
    assert summary["energy"]["peak_power"] == pytest.approx(float(positive.max()), rel=1e-6)
    assert summary["energy"]["mean_power"] == pytest.approx(summary["energy"]["limb_work"] / 10.0, rel=1e-12)
    assert summary["units"]["limb_work"] == "J" and summary["units"]["hull_power"] == "W"


def test_the_propulsive_efficiency_is_the_drag_power_at_the_mean_speed_over_the_limb_power(openloop):
    summary, track = openloop
    from bauv_cli.coefficients import compute_coefficients

    energy = summary["energy"]
    speed = np.sqrt(track["u"] ** 2 + track["v"] ** 2 + track["w"] ** 2)
    mean_speed = float(np.trapezoid(speed, track["t"]) / 10.0)
    assert energy["mean_speed"] == pytest.approx(mean_speed, rel=1e-6)
    x_uu = compute_coefficients(load_vehicle(None))["X_uu"]
    assert x_uu < 0.0
    expected = -x_uu * mean_speed**3 / energy["mean_power"]
    assert energy["propulsive_efficiency"] == pytest.approx(expected, rel=1e-5)
    assert 0.0 < energy["propulsive_efficiency"] < 1.0


def test_the_columns_keep_their_order_and_end_with_the_powers(openloop):
    _, track = openloop
    names = list(track)
    contract = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "beta",
                "F_X", "F_Y", "F_Z", "K", "M", "N"]  # fmt: skip
    assert names[: len(contract)] == contract
    assert names[-2:] == ["limb_power", "hull_power"]


# -- missions -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def table5(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mission")
    done = run_bauv(["mission", "paper-table5", "--out", "out"], cwd=folder)
    assert done.returncode == 0, done.stderr
    summary = json.loads((folder / "out" / "summary.json").read_text())
    return summary, _series(folder / "out" / "trajectory.csv"), done.stdout


def test_a_missions_legs_sum_to_its_limb_work(table5):
    summary, _, _ = table5
    works = [leg["limb_work"] for leg in summary["legs"]]
    assert len(works) == 4 and all(w > 1.0 for w in works)
    assert sum(works) == pytest.approx(summary["energy"]["limb_work"], rel=1e-12)


def test_a_legs_cost_of_transport_is_its_work_over_weight_times_its_path(table5):
    summary, _, _ = table5
    for leg in summary["legs"]:
        expected = leg["limb_work"] / (PAPER_WEIGHT * leg["real_distance"])
        assert leg["cost_of_transport"] == pytest.approx(expected, rel=1e-9)


def test_a_missions_limb_work_matches_its_trajectory(table5):
    summary, track, _ = table5
    positive = sum(np.maximum(track[f"F_{i}"] * track[f"d_dot_{i}"], 0.0) for i in (1, 2, 3))
    assert summary["energy"]["limb_work"] == pytest.approx(
        float(np.trapezoid(positive, track["t"])), rel=0.01
    )
    distance = float(track["path_length"][-1])
    cot = summary["energy"]["limb_work"] / (PAPER_WEIGHT * distance)
    assert summary["energy"]["cost_of_transport"] == pytest.approx(cot, rel=1e-9)
    # the first leg's work: the samples up to its arrival
    t1 = summary["legs"][0]["arrival_time"]
    before = track["t"] <= t1
    first = float(np.trapezoid(positive[before], track["t"][before]))
    assert summary["legs"][0]["limb_work"] == pytest.approx(first, rel=0.01)


def test_the_leg_table_shows_the_energy(table5):
    _, _, stdout = table5
    assert "W+ J" in stdout and "COT" in stdout
    table = stdout.split("Legs beyond")[1]
    assert "mission" in table and "missi…" not in table  # the 200-column runner shows it whole


# -- bookkeeping: the extra states change no other state ---------------------------------------


def test_the_limb_power_rates_by_hand():
    from bauv_cli.propulsion.kernels import R_FORCES, R_SPEEDS, RESULT_SIZE
    from bauv_cli.simulation.kernels import limb_powers
    from bauv_cli.simulation.swim import limb_power_rates

    forces, speeds = np.array([1.0, -2.0, 3.0]), np.array([1.0, 1.0, -1.0])  # products 1, -2, -3
    assert limb_power_rates(forces, speeds) == (1.0, -4.0)
    res = np.zeros(RESULT_SIZE)
    res[R_FORCES : R_FORCES + 3], res[R_SPEEDS : R_SPEEDS + 3] = forces, speeds
    assert limb_powers(res) == (1.0, -4.0)


@pytest.fixture(scope="module")
def short_runs():
    from bauv_cli.config.settings import SimulationSettings
    from bauv_cli.propulsion.flapping import flapping_case
    from bauv_cli.simulation.swim import build_swim_model, run_swim

    model = build_swim_model(load_vehicle(None))
    schedule = [
        (0.0, flapping_case("sideways", "full", 2.0)),
        (1.2, flapping_case("sideways", "starboard", 3.0)),
    ]
    args = (
        model,
        [1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2],
        np.zeros(6),
        schedule,
        SimulationSettings(duration=2.0),
    )
    return {
        "plain": run_swim(*args),
        "compiled": run_swim(*args, energy=True),
        "reference": run_swim(*args, use_compiled=False, energy=True),
    }


def test_the_energy_states_leave_the_vehicle_states_bit_identical(short_runs):
    plain, compiled = short_runs["plain"], short_runs["compiled"]
    n = plain.states.shape[1]
    assert compiled.state_names[n:] == ENERGY_STATES
    np.testing.assert_array_equal(compiled.states[:, :n], plain.states)
    np.testing.assert_array_equal(compiled.outputs, plain.outputs)


def test_the_compiled_and_reference_paths_integrate_the_same_work(short_runs):
    compiled, reference = short_runs["compiled"], short_runs["reference"]
    for name in ENERGY_STATES:
        a, b = compiled.state(name), reference.state(name)
        assert a[-1] > 0.1 or name == "limb_work_net"
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-9)


def test_the_compiled_and_reference_missions_integrate_the_same_work():
    from bauv_cli.config.loading import builtin_missions, load_mission
    from bauv_cli.guidance.mission import run_mission

    vehicle = load_vehicle(None)
    mission = load_mission(builtin_missions()["paper-table4"])
    mission = mission.model_copy(
        update={"simulation": mission.simulation.model_copy(update={"max_time": 6.0})}
    )
    compiled, reference = run_mission(vehicle, mission), run_mission(vehicle, mission, use_compiled=False)
    for name in ENERGY_STATES:
        assert compiled.result.state(name)[-1] == pytest.approx(reference.result.state(name)[-1], rel=1e-6)
    assert compiled.result.state("limb_work")[-1] > 1.0


# -- campaign rows ------------------------------------------------------------------------------


def test_a_campaign_row_carries_the_energy(campaign_row):
    _, row = campaign_row
    assert row["status"] == "reached", row.get("error")
    assert row["limb_work"] > 1.0
    expected = row["limb_work"] / (PAPER_WEIGHT * row["distance_travelled"])
    assert row["cost_of_transport"] == pytest.approx(expected, rel=1e-9)


def test_a_part_written_before_the_energy_reads_back_with_empty_cells(campaign_row, tmp_path):
    from bauv_cli.io.campaign import LATER_COLUMNS, UNITS

    assert {"limb_work", "cost_of_transport"} <= LATER_COLUMNS and UNITS["limb_work"] == "J"
    prepared, row = campaign_row
    stored, back = stored_and_older(prepared, row, tmp_path, ["limb_work", "cost_of_transport"])
    assert stored.column("limb_work").to_pylist() == [pytest.approx(row["limb_work"])]
    assert back.column("limb_work").to_pylist() == [None]
    assert back.column("cost_of_transport").to_pylist() == [None]
