"""Calibration for any vehicle (issue 17, items 2 and 5): Froude scaling, the sized landscape,
the qualifying fin, the calibrated vehicle file, and vehicles of other sizes.

Expected values come from the units (the coefficients' exponents are read from the unit
strings of the nomenclature with this file's own parser), from the paper's numbers, or from the
original vehicle's own run: never from the code under test.
"""

from __future__ import annotations

import json
import math
import re
import subprocess

import numpy as np
import pytest
import yaml
from pydantic import BaseModel

from bauv_cli.coefficients import compute_coefficients
from bauv_cli.config.errors import SimulationError
from bauv_cli.config.loading import load_vehicle
from bauv_cli.config.nomenclature import COEFFICIENT_NAMES, COEFFICIENT_UNITS
from bauv_cli.config.overrides import replaced
from bauv_cli.config.scaling import FIELD_EXPONENTS, scale_vehicle
from bauv_cli.config.schema import Vehicle
from bauv_cli.simulation.calibration import (
    SwimMetrics,
    calibrate_span,
    default_target_speed,
    landscape_lengths,
    landscape_spans,
    rejection_reasons,
)
from tests.helpers import call_bauv

PAPER_LENGTH = 0.6446


# -- scale_vehicle ----------------------------------------------------------------------------
def _leaf_paths(model: type[BaseModel], prefix: str = "") -> set[str]:
    paths = set()
    for name, field in model.model_fields.items():
        annotation = field.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            paths |= _leaf_paths(annotation, f"{prefix}{name}.")
        else:
            paths.add(f"{prefix}{name}")
    return paths


def test_every_field_of_the_vehicle_schema_has_an_explicit_exponent():
    """A new field of the schema fails here until it is given its Froude exponent."""
    assert _leaf_paths(Vehicle) == set(FIELD_EXPONENTS)


def _exponent_from_unit(unit: str) -> int:
    """kg^a m^b / ... -> 3a + b (rad counts nothing): this test's own reading of the unit."""
    numerator, _, denominator = unit.partition("/")

    def power(text: str) -> int:
        total = 0
        for term in text.split("·"):
            term = term.strip()
            if term.startswith("kg"):
                total += 3
            elif term.startswith("m"):
                total += {"m": 1, "m²": 2, "m³": 3}[term]
        return total

    return power(numerator) - power(denominator)


def test_unit_reading_by_hand():
    assert _exponent_from_unit(COEFFICIENT_UNITS["X_udot"]) == 3  # kg
    assert _exponent_from_unit(COEFFICIENT_UNITS["Y_rdot"]) == 4  # kg m
    assert _exponent_from_unit(COEFFICIENT_UNITS["N_rdot"]) == 5  # kg m^2
    assert _exponent_from_unit(COEFFICIENT_UNITS["X_uu"]) == 2  # kg/m
    assert _exponent_from_unit(COEFFICIENT_UNITS["K_pp"]) == 5  # kg m^2/rad^2


@pytest.mark.parametrize("k", [0.55, 2.0])
def test_all_36_coefficients_scale_by_the_exponent_of_their_unit(vehicle, k):
    original = compute_coefficients(vehicle)
    scaled = compute_coefficients(scale_vehicle(vehicle, k))
    assert len(COEFFICIENT_NAMES) == 36
    for name in COEFFICIENT_NAMES:
        expected = original[name] * k ** _exponent_from_unit(COEFFICIENT_UNITS[name])
        assert scaled[name] == pytest.approx(expected, rel=1e-9, abs=1e-15), name


def test_scaled_fields_by_their_units(vehicle):
    k = 2.0
    s = scale_vehicle(vehicle, k)
    assert s.hull.l == pytest.approx(2 * 0.6446)
    assert pytest.approx(8 * 39.24) == s.mass.W and pytest.approx(8 * 44.54) == s.mass.B
    assert s.hydrodynamics.A_f == pytest.approx(4 * 0.0168)
    assert s.hydrodynamics.K_pp == pytest.approx(32 * -0.13)
    assert s.mechanism.kp == pytest.approx(2500 / 2) and s.mechanism.kv == pytest.approx(100 / math.sqrt(2))
    assert s.mechanism.moving_inertia[0] == pytest.approx(32 * 2e-4)
    assert s.actuator.max_force == pytest.approx(8 * 200) and s.actuator.max_speed == pytest.approx(
        8e-3 * math.sqrt(2)
    )
    assert s.fin.root == pytest.approx(2 * 0.081) and s.fin.beta_c == 1.0
    assert s.environment.g == 9.81 and s.mechanism.A_angles_deg == vehicle.mechanism.A_angles_deg
    # the tail cubic r = k3 x^3 + k2 x^2 + k1 x + d/2 keeps its shape: r(kx) = k r(x)
    x = np.linspace(0.0, vehicle.hull.c, 7)
    assert np.allclose(
        s.hull.radius(s.hull.midbody_end + k * x), k * vehicle.hull.radius(vehicle.hull.midbody_end + x)
    )


def test_scale_refuses_a_bad_factor(vehicle):
    with pytest.raises(ValueError, match="positive finite"):
        scale_vehicle(vehicle, 0.0)


# -- the landscape sized to the vehicle, the acceptance -------------------------------------
def test_paper_vehicle_keeps_its_landscape_and_target(vehicle):
    assert landscape_spans(vehicle) == pytest.approx((0.04, 0.05, 0.06, 0.07, 0.08, 0.10, 0.14))
    assert landscape_lengths(vehicle) == pytest.approx((0.12, 0.14, 0.16))
    assert default_target_speed(vehicle) == 0.75


def test_landscape_is_relative_to_the_hull_and_holds_the_own_fin(vehicle):
    s = scale_vehicle(vehicle, 2.0)
    assert landscape_spans(s) == pytest.approx(
        tuple(2 * x for x in (0.04, 0.05, 0.06, 0.07, 0.08, 0.10, 0.14))
    )
    assert landscape_lengths(s) == pytest.approx((0.24, 0.28, 0.32))  # all longer than root 0.162
    assert default_target_speed(s) == pytest.approx(0.75 * math.sqrt(2))
    odd = replaced(vehicle, {"fin.length": 0.09})  # root 0.081: 0.07 m has no plate, 0.11 m stays
    assert landscape_lengths(odd) == pytest.approx((0.09, 0.11))


def _point(
    span, speed, *, straight=True, wobble=1.0, tracking=1.0, turn_rate=0.4, turn_radius=0.7, force=30.0
):
    return SwimMetrics(
        span, 0.14, speed, straight, math.inf, 0.0, wobble, tracking, turn_rate, turn_radius, 0.3, force, 0.1
    )


def test_each_limit_rejects_with_its_reason(vehicle):
    assert rejection_reasons(_point(0.06, 0.75), vehicle) == ()
    L = vehicle.hull.l
    cases = {
        "circles": _point(0.06, 0.75, straight=False),
        "wobbles": _point(0.06, 0.75, wobble=5.5),
        "tracks": _point(0.06, 0.75, tracking=6.0),
        "turns wide": _point(0.06, 0.75, turn_radius=2.1 * L),
        "does not turn": _point(0.06, 0.75, turn_rate=-0.1),
        "limb force 1.10x": _point(0.06, 0.75, force=220.0),  # Table A1: 200 N
    }
    for word, point in cases.items():
        (reason,) = rejection_reasons(point, vehicle)
        assert word in reason


def test_a_wobbling_bracket_is_not_taken(vehicle):
    """0.75 m/s is enclosed by 0.06-0.08 m only through a fin that wobbles: no qualifying pair."""
    landscape = [_point(0.06, 0.70), _point(0.08, 0.90, wobble=8.0), _point(0.10, 1.0)]
    with pytest.raises(SimulationError, match="no two neighbouring qualifying spans"):
        calibrate_span(vehicle, landscape, target_speed=0.75)


# -- through the command line ---------------------------------------------------------------
def _write(vehicle: Vehicle, path):
    path.write_text(yaml.safe_dump(vehicle.model_dump(mode="json", exclude_none=True), sort_keys=False))
    return path


def own_vehicle(base: Vehicle, length: float, k: float, buoyancy_ratio: float, name: str) -> Vehicle:
    """The paper's hull scaled by k, its midbody stretched to ``length``, B = 80 % of the
    displacement, W = B / buoyancy_ratio, the paper's actuator and limb gains unscaled."""
    s = scale_vehicle(base, k, name=name)
    extra = length - s.hull.l
    shift = 0.5 * extra
    own = replaced(s, {
        "hull.b": s.hull.b + extra, "hull.l": length,
        "mass.cb": [s.mass.cb[0] + shift, 0.0, 0.0], "mass.cg": [s.mass.cg[0] + shift, 0.0, s.mass.cg[2]],
        "mechanism.mu": s.mechanism.mu + extra - shift, "actuator": base.actuator.model_dump(),
        "mechanism.kp": base.mechanism.kp, "mechanism.kv": base.mechanism.kv,
    })  # fmt: skip
    x = np.linspace(0.0, length, 4001)
    volume = float(np.trapezoid(np.pi * own.hull.radius(x) ** 2, x))
    buoyancy = 0.8 * own.environment.rho * own.environment.g * volume
    return replaced(own, {"mass.B": buoyancy, "mass.W": buoyancy / buoyancy_ratio})


def _bauv(capsys, args: list[str]) -> subprocess.CompletedProcess:
    """``bauv ARGS`` in this process (:func:`call_bauv`): its exit code and what it printed.

    The same command line as ``run_bauv``'s subprocess, without a second interpreter's
    start-up and kernel loads (about 1 s of CPU a command, four commands a vehicle here).
    """
    capsys.readouterr()
    code = call_bauv(args)
    printed = capsys.readouterr()
    return subprocess.CompletedProcess(["bauv", *args], code, printed.out, printed.err)


def _calibrated(tmp_path, capsys, vehicle: Vehicle, tag: str):
    source = _write(vehicle, tmp_path / f"{tag}.yaml")
    assert _bauv(capsys, ["validate", str(source)]).returncode == 0
    out = tmp_path / f"cal-{tag}"
    done = _bauv(capsys, ["calibrate", "--vehicle", str(source), "--out", str(out)])
    return done, out


@pytest.fixture(scope="module")
def paper_calibration(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("paper")
    assert call_bauv(["calibrate", "--out", str(tmp / "cal")]) == 0  # in this process, as _bauv
    return json.loads((tmp / "cal" / "calibration.json").read_text())


@pytest.mark.slow
@pytest.mark.parametrize("k", [0.55, 2.0])
def test_scaled_vehicle_calibrates_to_the_same_span_per_length(
    tmp_path, capsys, vehicle, paper_calibration, k
):
    """Froude similarity: same s / L (within 1 %), cruise at 0.75 sqrt(k) m/s."""
    done, out = _calibrated(tmp_path, capsys, scale_vehicle(vehicle, k), f"x{k:g}")
    assert done.returncode == 0, done.stderr
    document = json.loads((out / "calibration.json").read_text())
    assert document["span"] / (k * PAPER_LENGTH) == pytest.approx(
        paper_calibration["span"] / PAPER_LENGTH, rel=0.01
    )
    assert document["metrics"]["cruise_speed"] == pytest.approx(0.75 * math.sqrt(k), rel=2e-3)
    assert document["metrics"]["wobble_deg"] == pytest.approx(
        paper_calibration["metrics"]["wobble_deg"], rel=0.05
    )
    for scaled, paper in zip(document["landscape"], paper_calibration["landscape"], strict=True):
        assert scaled["span"] == pytest.approx(k * paper["span"]) and scaled["length"] == pytest.approx(
            k * paper["length"]
        )
        assert scaled["cruise_speed"] / math.sqrt(k) == pytest.approx(paper["cruise_speed"], rel=0.01)
        assert scaled["turn_radius"] / k == pytest.approx(paper["turn_radius"], rel=0.01)
        assert scaled["wobble_deg"] == pytest.approx(paper["wobble_deg"], rel=0.1)  # sampled per stroke
    calibrated = out / "vehicle.yaml"
    assert _bauv(capsys, ["validate", str(calibrated)]).returncode == 0
    assert load_vehicle(calibrated).fin.span == pytest.approx(document["span"])


@pytest.mark.slow
@pytest.mark.parametrize(
    ("length", "k", "ratio"), [(0.9, 1.25, 1.05), (0.4, 0.62, 1.10)], ids=["0.9m-B/W1.05", "0.4m-B/W1.10"]
)
def test_own_vehicle_calibrates_and_writes_a_valid_vehicle(tmp_path, capsys, vehicle, length, k, ratio):
    own = own_vehicle(vehicle, length, k, ratio, name=f"own-{length:g}m")
    assert own.hull.l == pytest.approx(length) and pytest.approx(ratio) == own.mass.B / own.mass.W
    done, out = _calibrated(tmp_path, capsys, own, "own")
    assert done.returncode == 0, done.stdout + done.stderr
    document = json.loads((out / "calibration.json").read_text())
    assert document["target_speed"] == pytest.approx(0.75 * math.sqrt(length / PAPER_LENGTH))
    assert document["metrics"]["cruise_speed"] == pytest.approx(document["target_speed"], rel=2e-3)
    span = document["span"]
    smaller = [
        p
        for p in document["landscape"]
        if p["qualifies"] and p["length"] == own.fin.length and p["span"] < span
    ]
    assert all(p["cruise_speed"] < document["target_speed"] for p in smaller)  # the smallest that reaches it
    text = (out / "vehicle.yaml").read_text()
    assert text.startswith("# Calibrated vehicle:") and "bauv calibrate --vehicle" in text.splitlines()[0]
    assert _bauv(capsys, ["validate", str(out / "vehicle.yaml")]).returncode == 0
    calibrated = load_vehicle(out / "vehicle.yaml")
    assert calibrated.fin.span == pytest.approx(span)
    assert replaced(calibrated, {"fin.span": own.fin_span}) == own  # only the fin changed
    _flies_a_square_of_15_lengths(tmp_path, capsys, out / "vehicle.yaml", length)


def _flies_a_square_of_15_lengths(tmp_path, capsys, vehicle_file, length):
    """Acceptance of issue 17: the square of 15 L (radius 0.31 L), default guidance otherwise."""
    side, corners = 15 * length, [[1, 0], [1, 1], [0, 1], [0, 0]]
    mission = {
        "name": "square-15L",
        "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
        "waypoints": [[side * x, side * y, 0.0] for x, y in corners],
        "guidance": {"radius": 0.31 * length},
        "simulation": {"max_time": 600.0, "coast_time": 5.0},
    }
    (tmp_path / "square.yaml").write_text(yaml.safe_dump(mission))
    square, sq = tmp_path / "square.yaml", tmp_path / "sq"
    done = _bauv(capsys, ["mission", str(square), "--vehicle", str(vehicle_file), "--out", str(sq)])
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "sq" / "summary.json").read_text())
    assert all(leg["reached"] for leg in summary["legs"]) and len(summary["legs"]) == 4
    assert summary["average_efficiency"] >= 80.0
    assert min(leg["efficiency"] for leg in summary["legs"]) >= 60.0


@pytest.mark.slow
def test_no_qualifying_fin_writes_the_landscape_with_reasons_and_exits_1(tmp_path, capsys):
    """3 m/s is beyond every straight, steering fin of the paper's vehicle."""
    out = tmp_path / "cal"
    done = _bauv(capsys, ["calibrate", "--speed", "3", "--out", str(out)])
    assert done.returncode == 1
    assert "no two neighbouring qualifying spans" in done.stderr and "Traceback" not in done.stderr
    document = json.loads((out / "calibration.json").read_text())
    assert document["qualified"] is False and document["span"] is None
    assert all(p["reasons"] for p in document["landscape"] if not p["qualifies"])
    assert "wobbles" in (out / "calibration.md").read_text()
    assert not (out / "vehicle.yaml").exists()


def test_a_model_constructors_value_error_is_one_line_naming_the_field(tmp_path, monkeypatch, capsys):
    import bauv_cli.simulation.calibration as calibration

    def broken(*args, **kwargs):
        raise ValueError("FinLoadModel.root = 0.162 is invalid: need 0 <= root < length")

    monkeypatch.setattr(calibration, "fin_landscape", broken)
    # the error line alone: on a machine whose kernels are not compiled yet (a fresh CI clone,
    # depending on the order the tests run in) the compile notice would come first
    monkeypatch.setattr("bauv_cli.simulation.warm.kernels_cached", lambda kernels: True)
    code = call_bauv(["calibrate", "--out", str(tmp_path / "cal")])
    err = capsys.readouterr().err
    assert code == 2
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert re.search(r"fin\.root", err) and "0.162" in err
    assert not (tmp_path / "cal").exists()
