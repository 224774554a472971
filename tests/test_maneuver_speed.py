"""The speed-power curve (issue 20, item 3): ``bauv maneuver speed``.

The figures on a synthetic straight run with known answers; each settled point of the trial
against ``bauv openloop`` of the same case and frequency (within 1 %, recomputed here from the
open loop's trajectory.csv in plain numpy); 3.5 Hz full range porpoises and is not averaged.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from bauv_cli.config.loading import load_vehicle
from bauv_cli.config.scaling import scale_vehicle
from bauv_cli.guidance.maneuver import SpeedSettings
from bauv_cli.simulation.maneuver_metrics import SpeedSamples, speed_figures
from tests.helpers import run_bauv

#: Table 1's weight [N] and the paper vehicle's fin length, pivot to trailing edge [m].
WEIGHT, FIN_LENGTH = 39.24, 0.140


def test_a_straight_run_gives_its_speed_power_strouhal_and_wobble():
    f, speed, heading = 2.0, 0.6, math.radians(40.0)
    t = np.arange(0.0, 12.0 + 1e-9, 0.0025)  # samples on the fin's peaks
    wobble, pitch = math.radians(3.0), math.radians(0.5)
    samples = SpeedSamples(
        t=t, x=1.0 + speed * t * math.cos(heading), y=-2.0 + speed * t * math.sin(heading),
        psi=heading + wobble * np.sin(2 * math.pi * f * t), theta=pitch * np.cos(2 * math.pi * f * t),
        beta=math.radians(30.0) * np.sin(2 * math.pi * f * t),
        power=1.5 + 0.8 * np.sin(4 * math.pi * f * t),
    )  # fmt: skip
    boundaries = np.arange(2.0, 12.0 + 1e-9, 1.0 / f)
    limits = (math.radians(-30.0), math.radians(30.0))
    figures = speed_figures(samples, boundaries, f, FIN_LENGTH, WEIGHT, limits)
    excursion = 2 * FIN_LENGTH * math.sin(math.radians(30.0))  # the fin sweeps +-30 deg
    assert figures["speed"] == pytest.approx(speed, rel=1e-12)
    assert figures["mean_power"] == pytest.approx(1.5, rel=1e-6)  # the ripple averages out
    assert figures["cost_of_transport"] == pytest.approx(1.5 / (WEIGHT * speed), rel=1e-6)
    assert figures["trailing_edge_excursion"] == pytest.approx(excursion, rel=1e-12)
    assert figures["trailing_edge_excursion_sampled"] == pytest.approx(excursion, rel=1e-9)
    assert figures["strouhal"] == pytest.approx(f * excursion / speed, rel=1e-6)
    assert figures["distance_per_beat"] == pytest.approx(speed / f, rel=1e-12)
    assert figures["heading_swing_deg"] == pytest.approx(6.0, rel=1e-4)
    assert figures["pitch_swing_deg"] == pytest.approx(1.0, rel=1e-4)


def test_a_circling_run_gives_its_speed_along_the_circle_not_the_chord():
    f, speed, radius = 2.0, 0.15, 0.4  # a half-span case circles: 0.375 rad of heading a stroke
    t = np.arange(0.0, 20.0 + 1e-9, 0.0025)
    psi = speed / radius * t
    samples = SpeedSamples(
        t=t, x=radius * np.sin(psi), y=radius * (1.0 - np.cos(psi)), psi=psi, theta=0.0 * t,
        beta=math.radians(15.0) * (1.0 + np.sin(2 * math.pi * f * t)), power=0.2 + 0.0 * t,
    )  # fmt: skip
    boundaries = np.arange(5.0, 15.0 + 1e-9, 1.0 / f)  # 10 s: 0.6 turns, a chord of 0.37 m
    figures = speed_figures(samples, boundaries, f, FIN_LENGTH, WEIGHT, (0.0, math.radians(30.0)))
    assert figures["speed"] == pytest.approx(speed, rel=1e-9)
    assert figures["heading_swing_deg"] == pytest.approx(math.degrees(speed / radius / f), rel=1e-9)
    assert figures["trailing_edge_excursion"] == pytest.approx(FIN_LENGTH * 0.5, rel=1e-12)


def test_the_default_frequencies_window_and_time_limit_scale_with_froude():
    paper = SpeedSettings().resolved(load_vehicle())
    assert paper.frequencies == (1.0, 1.5, 2.0, 2.5, 3.0, 3.5)
    assert (paper.window, paper.max_time, paper.case) == (10.0, 120.0, "full")
    big = SpeedSettings().resolved(scale_vehicle(load_vehicle(), 4.0))  # L x 4: f / 2, t x 2
    assert big.frequencies == pytest.approx((0.5, 0.75, 1.0, 1.25, 1.5, 1.75), rel=1e-5)
    assert (big.window, big.max_time) == pytest.approx((20.0, 240.0), rel=1e-4)
    given = SpeedSettings(frequencies=(2.0,), case="starboard").resolved(load_vehicle())
    assert (given.frequencies, given.case) == ((2.0,), "starboard")


@pytest.mark.parametrize(
    "args, field",
    [(["--frequencies", "0.2"], "--frequencies"), (["--frequencies", "1,two"], "--frequencies"),
     (["--frequencies", "nan"], "--frequencies"), (["--case", "bow"], "--case")],
)  # fmt: skip
def test_bad_speed_options_are_bad_input_and_write_nothing(tmp_path, args, field):
    out = tmp_path / "out"
    done = run_bauv(["maneuver", "speed", *args, "--out", str(out)], cwd=tmp_path)
    assert done.returncode == 2
    assert field in done.stderr and "Traceback" not in done.stderr
    assert not out.exists()


def _open_loop(tmp_path, frequency: float, duration: float) -> dict[str, np.ndarray]:
    """``bauv openloop`` of full range at ``frequency`` from rest at the origin; its samples."""
    scenario = tmp_path / f"f{frequency:g}.yaml"
    scenario.write_text(
        f"name: speed-{frequency:g}\n"
        "initial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}\n"
        f"schedule:\n  - {{t: 0.0, mode: sideways, case: full, frequency: {frequency!r}}}\n"
        f"simulation: {{duration: {duration!r}}}\n"
    )
    out = tmp_path / f"open-{frequency:g}"
    done = run_bauv(["openloop", str(scenario), "--out", str(out), "--quiet"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    table = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    return {name: table[name] for name in table.dtype.names}


def _window_figures(series: dict[str, np.ndarray], frequency: float, start: float, end: float) -> dict:
    """Speed made good, mean limb power, COT, St and the stroke-mean speed band, in plain numpy."""
    t = series["t"]
    inside = (t >= start - 1e-9) & (t <= end + 1e-9)
    x, y = np.interp([start, end], t, series["x"]), np.interp([start, end], t, series["y"])
    speed = math.hypot(x[1] - x[0], y[1] - y[0]) / (end - start)
    power = sum(series[f"F_{i}"] * series[f"d_dot_{i}"] for i in (1, 2, 3))
    mean_power = np.trapezoid(power[inside], t[inside]) / (t[inside][-1] - t[inside][0])
    sine = np.sin(series["beta"][inside])
    strokes = np.linspace(start, end, round((end - start) * frequency) + 1)
    xs, ys = np.interp(strokes, t, series["x"]), np.interp(strokes, t, series["y"])
    stroke_speeds = np.hypot(np.diff(xs), np.diff(ys)) * frequency
    return {
        "speed": speed, "mean_power": mean_power, "cost_of_transport": mean_power / (WEIGHT * speed),
        "strouhal": frequency * 2 * FIN_LENGTH * math.sin(math.radians(30.0)) / speed,  # Table 3: +-30 deg
        "trailing_edge_excursion_sampled": FIN_LENGTH * (sine.max() - sine.min()),
        "band": np.ptp(stroke_speeds) / np.mean(stroke_speeds),
    }  # fmt: skip


@pytest.mark.slow
def test_each_settled_point_is_the_open_loop_run_of_its_case_and_35_hz_porpoises(tmp_path):
    out = tmp_path / "speed"
    done = run_bauv(["maneuver", "speed", "--frequencies", "1.5,2,3.5", "--out", str(out)], cwd=tmp_path)
    assert done.returncode == 1, done.stderr  # 3.5 Hz never settles: the trial failed, written
    assert "3.5 Hz" in done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["schema"] == "bauv.maneuver/1" and summary["kind"] == "speed"
    assert summary["settled"] is False
    points = summary["points"]
    assert [(p["frequency"], p["case"], p["settled"]) for p in points] == [
        (1.5, "full", True), (2.0, "full", True), (3.5, "full", False)
    ]  # fmt: skip
    for point in points[:2]:
        f = point["frequency"]
        end = point["settle_time"]
        start = end - math.ceil(10.0 * f - 1e-9) / f  # the 10 s window of whole strokes
        expected = _window_figures(_open_loop(tmp_path, f, end), f, start, end)
        for key in (
            "speed",
            "mean_power",
            "cost_of_transport",
            "strouhal",
            "trailing_edge_excursion_sampled",
        ):
            assert point[key] == pytest.approx(expected[key], rel=0.01), (f, key)
        assert expected["band"] <= 0.005  # settled on the open-loop run as well
        assert 0.36 < expected["speed"] / f < 0.39  # the 0.375 m per beat
    porpoise = points[2]
    for key in ("speed", "mean_power", "cost_of_transport", "strouhal", "settle_time"):
        assert porpoise[key] is None  # not averaged
    assert porpoise["theta_min_deg"] < -45.0  # the issue: theta down to -54 deg
    assert "did not settle" in porpoise["reason"]
    assert (out / "trajectory.csv").is_file()
    drawn = run_bauv(["plot", str(out)], cwd=tmp_path)
    assert drawn.returncode == 0, drawn.stderr
    assert (out / "figures" / "maneuver_speed.png").stat().st_size > 0
    shown = run_bauv(["report", str(out)], cwd=tmp_path)
    assert shown.returncode == 0 and "speed-power curve" in shown.stdout
