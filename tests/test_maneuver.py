"""Manoeuvring trials (issue 17, item 1): the figures of merit on synthetic tracks with known
answers, and ``bauv maneuver`` on the built-in vehicle against its own trajectory.csv.

The expected values are computed here, in plain numpy, without the trial code.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from bauv_cli.simulation.maneuver_metrics import (
    Track,
    fit_circle,
    turning_circle_figures,
    zigzag_figures,
    zigzag_reversals,
)
from tests.helpers import call_bauv, run_bauv

RADIUS, SPEED, PSI0 = 0.8, 0.4, math.radians(30.0)
T_EXECUTE = 10.0


def circle_track(sign: float, wobble_deg: float = 2.0) -> Track:
    """Straight along PSI0 (heading wobbling at 2 Hz, zero mean over whole strokes), then a
    circle of RADIUS entered at T_EXECUTE to starboard (sign +1) or port (-1)."""
    t = np.arange(0.0, 60.0 + 1e-9, 0.004)
    omega = SPEED / RADIUS
    straight = t <= T_EXECUTE
    psi = np.where(straight, PSI0 + math.radians(wobble_deg) * np.sin(4 * math.pi * t), 0.0)
    psi[~straight] = PSI0 + sign * omega * (t[~straight] - T_EXECUTE)
    x_e, y_e = 2.0 + SPEED * T_EXECUTE * math.cos(PSI0), -1.0 + SPEED * T_EXECUTE * math.sin(PSI0)
    x = np.where(straight, 2.0 + SPEED * t * math.cos(PSI0), 0.0)
    y = np.where(straight, -1.0 + SPEED * t * math.sin(PSI0), 0.0)
    centre_x, centre_y = x_e - sign * RADIUS * math.sin(PSI0), y_e + sign * RADIUS * math.cos(PSI0)
    x[~straight] = centre_x + sign * RADIUS * np.sin(psi[~straight])
    y[~straight] = centre_y - sign * RADIUS * np.cos(psi[~straight])
    return Track(t, x, y, psi, np.full_like(t, SPEED))


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_circle_entered_from_a_straight_line_gives_the_itt_c_figures(sign):
    figures = turning_circle_figures(circle_track(sign), T_EXECUTE, sign, window=20.0)
    omega = SPEED / RADIUS
    # an instant circle: at 90 deg the CB is R ahead and R across, at 180 deg 2 R across
    assert figures["advance"] == pytest.approx(RADIUS, rel=1e-5)
    assert figures["transfer"] == pytest.approx(RADIUS, rel=1e-5)
    assert figures["tactical_diameter"] == pytest.approx(2 * RADIUS, rel=1e-5)
    assert figures["steady_radius"] == pytest.approx(RADIUS, rel=1e-9)
    assert figures["steady_yaw_rate"] == pytest.approx(sign * omega, rel=1e-9)
    assert figures["steady_speed"] == pytest.approx(SPEED, rel=1e-12)
    assert figures["approach_speed"] == pytest.approx(SPEED, rel=1e-12)
    assert figures["time_to_90"] == pytest.approx(0.5 * math.pi / omega, abs=1e-6)
    assert figures["time_to_180"] == pytest.approx(math.pi / omega, abs=1e-6)
    assert figures["approach_heading_deg"] == pytest.approx(30.0, abs=1e-6)  # the wobble averages out


def test_the_circle_fit_recovers_a_known_circle_from_an_arc():
    angle = np.linspace(0.3, 2.0, 200)
    x_c, y_c, radius = fit_circle(3.0 + 1.7 * np.cos(angle), -2.0 + 1.7 * np.sin(angle))
    assert (x_c, y_c, radius) == pytest.approx((3.0, -2.0, 1.7), abs=1e-9)


def test_a_sine_heading_gives_the_zigzag_overshoots_and_period():
    amplitude, execute, period = math.radians(15.0), math.radians(10.0), 6.0
    t = np.arange(0.0, 40.0, 0.004)
    psi = 0.2 + np.where(t >= 5.0, amplitude * np.sin(2 * math.pi * (t - 5.0) / period), 0.0)
    reversals = zigzag_reversals(t, psi, 0.2, execute, 1.0, 5.0)
    first = 5.0 + math.asin(execute / amplitude) * period / (2 * math.pi)
    assert reversals[0] == pytest.approx(first, abs=1e-5)
    assert reversals[1] == pytest.approx(5.0 + period / 2 + (first - 5.0), abs=1e-5)
    figures = zigzag_figures(t, psi, 0.2, execute, 1.0, reversals)
    assert len(figures["overshoot_deg"]) == len(reversals) - 1 >= 2
    assert figures["overshoot_deg"] == pytest.approx([5.0] * (len(reversals) - 1), abs=1e-4)
    assert figures["period"] == pytest.approx(period, abs=1e-5)


# -- the built-in vehicle, recomputed from its own trajectory.csv ----------------------------------


def read_csv(path):
    header = path.read_text().splitlines()[0].split(",")
    table = np.loadtxt(path, delimiter=",", skiprows=1)
    return {name: table[:, k] for k, name in enumerate(header)}


def approach_heading(series, t_execute):
    t, psi = series["t"], series["psi"]
    inside = (t >= t_execute - 5.0 - 1e-9) & (t <= t_execute + 1e-9)
    return np.trapezoid(psi[inside], t[inside]) / (t[inside][-1] - t[inside][0])


def point_at_heading_change(series, t_execute, psi0, angle):
    t, psi = series["t"], series["psi"]
    for k in range(1, t.size):
        if t[k] > t_execute and psi[k] - psi0 >= angle:
            f = (psi0 + angle - psi[k - 1]) / (psi[k] - psi[k - 1])
            return [series[c][k - 1] + f * (series[c][k] - series[c][k - 1]) for c in ("x", "y")]
    raise AssertionError("never reached")


def geometric_circle_radius(x, y):
    """Gauss-Newton on sum (|p - c| - R)^2, started at the centroid."""
    c = np.array([x.mean(), y.mean()])
    for _ in range(50):
        d = np.hypot(x - c[0], y - c[1])
        radius = d.mean()
        jac = -np.column_stack(((x - c[0]) / d, (y - c[1]) / d)) + np.column_stack(
            ((x - c[0]) / d, (y - c[1]) / d)
        ).mean(axis=0)
        step, *_ = np.linalg.lstsq(jac, -(d - radius), rcond=None)
        c = c + step
    return np.hypot(x - c[0], y - c[1]).mean()


@pytest.fixture(scope="module")
def trials(tmp_path_factory):
    root = tmp_path_factory.mktemp("maneuver")
    done = {}
    for kind in ("turning-circle", "zigzag"):
        out = root / kind
        proc = run_bauv(["maneuver", kind, "--out", str(out)], cwd=root)
        done[kind] = (proc, out)
    return done


@pytest.mark.slow
def test_the_turning_circle_agrees_with_its_own_trajectory(trials):
    proc, out = trials["turning-circle"]
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["schema"] == "bauv.maneuver/1" and summary["settled"] is True
    series = read_csv(out / "trajectory.csv")
    t_e = summary["execute_time"]
    psi0 = approach_heading(series, t_e)
    x_e, y_e = (np.interp(t_e, series["t"], series[c]) for c in ("x", "y"))
    forward, starboard = (
        np.array([math.cos(psi0), math.sin(psi0)]),
        np.array([-math.sin(psi0), math.cos(psi0)]),
    )
    at_90 = np.array(point_at_heading_change(series, t_e, psi0, math.pi / 2)) - (x_e, y_e)
    at_180 = np.array(point_at_heading_change(series, t_e, psi0, math.pi)) - (x_e, y_e)
    assert summary["advance"] == pytest.approx(at_90 @ forward, rel=0.05)
    assert summary["transfer"] == pytest.approx(at_90 @ starboard, rel=0.05)
    assert summary["tactical_diameter"] == pytest.approx(at_180 @ starboard, rel=0.05)
    last = series["t"] >= series["t"][-1] - 20.0 - 1e-9
    radius = geometric_circle_radius(series["x"][last], series["y"][last])
    assert summary["steady_radius"] == pytest.approx(radius, rel=0.05)
    heading_change = series["psi"][-1] - psi0
    assert heading_change >= 3 * math.pi  # 540 deg
    assert all(summary["units"][k] == "m" for k in ("advance", "transfer", "tactical_diameter"))


def zigzag_overshoots(series, psi0, execute, t_execute):
    t, deviation = series["t"], series["psi"] - psi0
    side, start, switches = 1.0, t_execute, []
    while True:
        later = np.nonzero((t > start) & (side * deviation >= execute))[0]
        if later.size == 0:
            break
        start = t[later[0]]
        switches.append(later[0])
        side = -side
    return [
        math.degrees(max((1 if k % 2 == 0 else -1) * deviation[switches[k] : switches[k + 1] + 1]) - execute)
        for k in range(len(switches) - 1)
    ]


@pytest.mark.slow
def test_the_zigzag_agrees_with_its_own_trajectory(trials):
    proc, out = trials["zigzag"]
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["kind"] == "zigzag" and summary["execute_deg"] == 10.0
    series = read_csv(out / "trajectory.csv")
    psi0 = approach_heading(series, summary["execute_time"])
    mine = zigzag_overshoots(series, psi0, math.radians(10.0), summary["execute_time"])
    assert len(summary["overshoot_deg"]) >= 2 and len(mine) >= 2
    assert summary["overshoot_deg"][:2] == pytest.approx(mine[:2], abs=0.5)
    assert summary["period"] > 0.0


@pytest.mark.slow
def test_report_prints_a_trial_again(trials):
    _, out = trials["turning-circle"]
    proc = run_bauv(["report", str(out)])
    assert proc.returncode == 0, proc.stderr
    assert "tactical_diameter" in proc.stdout and "steady_radius" in proc.stdout


def test_an_unknown_trial_is_bad_input(tmp_path):
    proc = run_bauv(["maneuver", "pullout", "--out", str(tmp_path / "x")], cwd=tmp_path)
    assert proc.returncode == 2
    assert "turning-circle" in proc.stderr and not (tmp_path / "x").exists()


@pytest.mark.slow
def test_a_turn_that_cannot_settle_in_time_exits_1_with_its_results(tmp_path, monkeypatch):
    import bauv_cli.guidance.maneuver as maneuver

    monkeypatch.setattr(maneuver, "MAX_TRIAL_TIME", 12.0)  # 540 deg needs about 21 s
    code = call_bauv(["--quiet", "maneuver", "turning-circle", "--out", str(tmp_path / "tc")])
    assert code == 1
    summary = json.loads((tmp_path / "tc" / "summary.json").read_text())
    assert summary["settled"] is False and "did not settle" in summary["reason"]
    assert summary["tactical_diameter"] > 0.0  # the 180 deg point was reached
    assert summary["steady_radius"] is None  # 12 s of turn hold no 20 s steady window
    assert call_bauv(["--quiet", "plot", str(tmp_path / "tc")]) == 0
    assert (tmp_path / "tc" / "figures" / "maneuver_turning_circle.png").exists()


@pytest.mark.slow
def test_plot_draws_each_trial_from_its_files(trials):
    for kind, name in (("turning-circle", "maneuver_turning_circle"), ("zigzag", "maneuver_zigzag")):
        _, out = trials[kind]
        proc = run_bauv(["plot", str(out)])
        assert proc.returncode == 0, proc.stderr
        assert (out / "figures" / f"{name}.png").stat().st_size > 10_000


@pytest.mark.slow
def test_another_vehicle_flies_the_turning_circle_with_its_own_figures(tmp_path, trials):
    from bauv_cli.config.loading import builtin_vehicle_path

    text = builtin_vehicle_path().read_text()
    assert "  span: 0.0593" in text
    wide = tmp_path / "wide-fin.yaml"
    wide.write_text(text.replace("  span: 0.0593", "  span: 0.0800"))
    proc = run_bauv(["maneuver", "turning-circle", "--vehicle", str(wide), "--out", str(tmp_path / "tc")])
    assert proc.returncode == 0, proc.stderr
    mine = json.loads((tmp_path / "tc" / "summary.json").read_text())
    paper = json.loads((trials["turning-circle"][1] / "summary.json").read_text())
    # the wider fin cruises faster and turns wider (calibration: 0.954 m/s, 0.88 m at s = 0.08 m)
    assert mine["approach_speed"] > paper["approach_speed"] + 0.1
    assert mine["steady_radius"] > paper["steady_radius"] + 0.05
    series = read_csv(tmp_path / "tc" / "trajectory.csv")
    last = series["t"] >= series["t"][-1] - 20.0 - 1e-9
    assert mine["steady_radius"] == pytest.approx(
        geometric_circle_radius(series["x"][last], series["y"][last]), rel=0.05
    )


def test_the_cli_offers_the_registered_trials():
    from bauv_cli.config.nomenclature import MANEUVER_KINDS
    from bauv_cli.guidance.maneuver import TRIALS

    assert set(MANEUVER_KINDS) == set(TRIALS) >= {"turning-circle", "zigzag"}
    proc = run_bauv(["maneuver", "--help"])
    assert proc.returncode == 0 and "turning-circle" in proc.stdout and "--execute-deg" in proc.stdout
