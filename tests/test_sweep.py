"""Set 1 sweeps (issue 4 acceptance): thrust and moment staircases of the captive fin."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from bauv_cli.propulsion.fin_load import fin_load_model, mean_towed_force
from bauv_cli.simulation.sweep import (
    FULL_RANGE_FREQUENCIES,
    HALF_SPAN_FREQUENCIES,
    run_sweep,
)
from tests.golden.regenerate import GOLDEN as GOLDEN_PATH
from tests.golden.regenerate import sweep_summary
from tests.helpers import run_bauv

FULL, STARBOARD, PORT = 1, 2, 3


@pytest.fixture(scope="module")
def sideways_pd(vehicle):
    return run_sweep(vehicle, "sideways", 0.0, controller="pd")


@pytest.fixture(scope="module")
def dorsoventral_pd(vehicle):
    return run_sweep(vehicle, "dorsoventral", 0.0, controller="pd")


@pytest.fixture(scope="module")
def sideways_ideal(lighthill_vehicle):
    return run_sweep(lighthill_vehicle, "sideways", 0.0, controller="ideal")


def _means(result, case, name):
    return {s.frequency: s.mean[name] for s in result.segments if s.case == case}


@pytest.mark.parametrize("which", ["sideways_pd", "sideways_ideal", "dorsoventral_pd"])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_full_range_thrust_is_positive_and_rises_with_frequency(which, request):
    means = _means(request.getfixturevalue(which), FULL, "F_X")
    values = [means[f] for f in FULL_RANGE_FREQUENCIES]
    assert all(v > 0 for v in values)
    assert all(b > a for a, b in itertools.pairwise(values))


@pytest.mark.parametrize("which", ["sideways_pd", "sideways_ideal", "dorsoventral_pd"])
def test_half_span_gives_less_thrust_than_full_range(which, request):
    result = request.getfixturevalue(which)
    full = _means(result, FULL, "F_X")
    for case in (STARBOARD, PORT):
        half = _means(result, case, "F_X")
        for f in FULL_RANGE_FREQUENCIES:
            assert 0 < half[f] < full[f]


@pytest.mark.parametrize("which", ["sideways_pd", "sideways_ideal"])
def test_biased_yaw_moments_are_opposite_and_full_range_has_almost_none(which, request):
    result = request.getfixturevalue(which)
    starboard, port = _means(result, STARBOARD, "N"), _means(result, PORT, "N")
    full = _means(result, FULL, "N")
    for f in HALF_SPAN_FREQUENCIES:
        assert starboard[f] > 0 > port[f]  # trailing edge to starboard: nose to starboard
        assert abs(starboard[f] + port[f]) <= 0.05 * abs(starboard[f])
    for f in FULL_RANGE_FREQUENCIES:
        assert abs(full[f]) < 0.2 * abs(starboard[f])
    # at the paper's operating points: full range at 2 Hz, half span at 3.5 Hz
    assert abs(full[2.0]) < 0.2 * abs(starboard[3.5])


def test_port_and_starboard_mirror_side_force_and_yaw(sideways_pd):
    for name in ("F_Y", "N", "K"):
        starboard, port = _means(sideways_pd, STARBOARD, name), _means(sideways_pd, PORT, name)
        for f in HALF_SPAN_FREQUENCIES:
            assert port[f] == pytest.approx(-starboard[f], rel=1e-6, abs=1e-9)
    for name in ("F_X", "F_Z", "M"):
        starboard, port = _means(sideways_pd, STARBOARD, name), _means(sideways_pd, PORT, name)
        for f in HALF_SPAN_FREQUENCIES:
            assert port[f] == pytest.approx(starboard[f], rel=1e-6, abs=1e-9)


def test_dorsoventral_heave_force_follows_the_bias(dorsoventral_pd):
    bottom, top = _means(dorsoventral_pd, STARBOARD, "F_Z"), _means(dorsoventral_pd, PORT, "F_Z")
    full = _means(dorsoventral_pd, FULL, "F_Z")
    for f in HALF_SPAN_FREQUENCIES:
        # trailing edge biased to the bottom (b > 0) pushes the tail down and the thrust vector
        # up (F_Z < 0, z down); biased to the top it dives (the paper's Figure 16)
        assert bottom[f] < 0 < top[f]
        assert abs(bottom[f] + top[f]) <= 0.05 * abs(bottom[f])
    for f in FULL_RANGE_FREQUENCIES:
        assert abs(full[f]) < 0.2 * abs(bottom[f])
    # dorsoventral flapping pitches: the yaw moment (from the mechanism's top-bottom asymmetry
    # under the pd controller only) stays below 1 % of the pitch moment of the biased cases
    pitch = max(abs(s.mean["M"]) for s in dorsoventral_pd.segments if s.case != FULL)
    assert all(abs(s.mean["N"]) < 0.01 * pitch for s in dorsoventral_pd.segments)


def test_ideal_sweep_matches_the_closed_form_cycle_means(lighthill_vehicle, sideways_ideal):
    model = fin_load_model(lighthill_vehicle)
    amplitudes = {FULL: (30.0, 0.0), STARBOARD: (15.0, 15.0), PORT: (15.0, -15.0)}
    for seg in sideways_ideal.segments:
        a, b = (math.radians(v) for v in amplitudes[seg.case])
        thrust, side = mean_towed_force(model, a, b, seg.frequency)
        assert seg.mean["F_X"] == pytest.approx(thrust, rel=1e-3, abs=1e-7)
        # "side" is along the trailing edge's motion for increasing beta: +y_b (starboard)
        assert seg.mean["F_Y"] == pytest.approx(side, rel=1e-3, abs=1e-7)
        assert seg.mean["N"] == pytest.approx(-0.322 * seg.mean["F_Y"], rel=1e-3, abs=1e-7)


def test_towing_lowers_the_thrust_as_the_closed_form_says(lighthill_vehicle):
    towed = run_sweep(lighthill_vehicle, "sideways", 0.55, controller="ideal")
    model = fin_load_model(lighthill_vehicle)
    seg = next(s for s in towed.segments if s.case == FULL and s.frequency == 2.0)
    thrust, _ = mean_towed_force(model, math.radians(30.0), 0.0, 2.0, speed=0.55)
    assert seg.mean["F_X"] == pytest.approx(thrust, rel=1e-3)
    assert towed.speed == 0.55


def test_tracking_error_is_reported(sideways_pd, sideways_ideal):
    # the pd controller does not know the water load: the fin overshoots by a few degrees
    assert math.radians(0.5) < sideways_pd.tracking.beta_peak < math.radians(10.0)
    assert sideways_ideal.tracking.beta_peak == 0.0
    assert all(s.beta_error_peak <= sideways_pd.tracking.beta_peak for s in sideways_pd.segments)


@pytest.mark.parametrize("which", ["sideways_pd", "dorsoventral_pd"])
def test_steady_limb_demand_rises_with_frequency_and_transients_are_kept_apart(which, request):
    """Steady peaks (settled 2 s) grow with f in every case; a law switch only adds to them."""
    result = request.getfixturevalue(which)
    for case in (FULL, STARBOARD, PORT):
        steps = [s for s in result.segments if s.case == case]
        speeds = [s.peak_limb_speed for s in steps]
        assert all(b > a for a, b in itertools.pairwise(speeds)), (case, speeds)
        for s in steps:
            assert s.peak_step_limb_speed >= s.peak_limb_speed
            assert s.peak_step_limb_force >= s.peak_limb_force
            assert s.beta_error_peak_step >= s.beta_error_peak
            assert all(s.peak_step[name] >= s.peak[name] for name in s.peak)
    # the switch from full range at 2 Hz (beta_dot = A omega) to the half span (beta_dot = 0)
    first_half = next(s for s in result.segments if s.case == STARBOARD)
    assert first_half.peak_step_limb_speed > 2.0 * first_half.peak_limb_speed


def test_actuator_block_says_the_limbs_are_too_slow(sideways_pd):
    report = sideways_pd.actuator
    assert not report.feasible and not report.speed_ok
    assert report.speed_ratio > 15  # the paper's flapping needs ~20x the rated 8 mm/s
    assert any("rated" in w for w in report.warnings)


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_sweep_command_writes_the_contract_files(tmp_path):
    result = run_bauv(["sweep", "--controller", "ideal"], tmp_path)
    assert result.returncode == 0, result.stderr
    out = tmp_path / "outputs" / "sweep" / "sideways"
    doc = json.loads((out / "sweep.json").read_text())
    assert doc["schema"] == "bauv.sweep/1" and doc["mode"] == "sideways" and doc["speed"] == 0.0
    assert len(doc["segments"]) == 4 + 7 + 7
    first = doc["segments"][0]
    assert set(first) >= {
        "case",
        "frequency",
        "t_start",
        "t_end",
        "mean",
        "peak_limb_speed",
        "peak_limb_force",
    }
    assert set(first["mean"]) == {"F_X", "F_Y", "F_Z", "K", "M", "N"}
    assert doc["actuator"]["feasible"] is False
    assert doc["tracking"]["beta_peak"] == 0.0  # ideal limbs
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[:9] == ["t", "beta", "beta_desired", "F_X", "F_Y", "F_Z", "K", "M", "N"]
    assert "warning" in result.stderr and "warning" not in result.stdout  # warnings: stderr


def test_sweep_command_refuses_a_bad_mode(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "bauv_cli", "sweep", "--mode", "sideway"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 2
    assert not (tmp_path / "outputs").exists()


@pytest.mark.parametrize("which, mode", [("sideways_pd", "sideways"), ("dorsoventral_pd", "dorsoventral")])
def test_sweep_matches_its_reviewed_regression_golden(which, mode, request):
    """bauv's own numbers, not the paper's: regenerated only by `python -m tests.golden.regenerate`
    (then reviewed in the diff), so any change of the physics or numerics fails here first."""
    golden = json.loads(GOLDEN_PATH.read_text())["sweeps"][mode]
    actual = sweep_summary(request.getfixturevalue(which))
    assert [(r["case"], r["frequency"]) for r in actual] == [(r["case"], r["frequency"]) for r in golden]
    names = [k for k in golden[0] if k not in ("case", "frequency")]
    got = np.array([[row[k] for k in names] for row in actual])
    want = np.array([[row[k] for k in names] for row in golden])
    np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-10)
