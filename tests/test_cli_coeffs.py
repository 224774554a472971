"""``bauv coeffs`` from a directory outside the checkout, with no arguments."""

from __future__ import annotations

import json
import os

import pytest

from bauv_cli.config.nomenclature import COEFFICIENT_NAMES
from tests.helpers import run_bauv

GOLDEN_PATH = os.path.join(os.path.dirname(__file__), "golden", "paper_appendix_b.json")


def test_coeffs_without_arguments_outside_the_checkout(tmp_path):
    result = run_bauv(["coeffs"], tmp_path)
    assert result.returncode == 0, result.stderr
    doc = json.loads((tmp_path / "outputs" / "coeffs" / "coeffs.json").read_text())
    assert doc["schema"] == "bauv.coeffs/1"
    assert list(doc["coefficients"]) == list(COEFFICIENT_NAMES)
    assert set(doc["units"]) == set(COEFFICIENT_NAMES) == set(doc["paper"])
    with open(GOLDEN_PATH) as handle:
        golden = json.load(handle)
    paper = {k: v for t in golden["tables"].values() for k, v in t.items()}
    relative = golden["tolerance"]["relative"]
    absolute = golden["tolerance"]["absolute_below_0.05"]
    for name, value in doc["coefficients"].items():
        # the acceptance rule: 1 % relative, or 1e-3 absolute for values below 0.05
        bound = absolute if abs(paper[name]) < 0.05 else relative * abs(paper[name])
        assert abs(value - paper[name]) <= bound, name
        assert doc["paper"][name] == paper[name]
    csv_lines = (tmp_path / "outputs" / "coeffs" / "coeffs.csv").read_text().splitlines()
    assert csv_lines[0] == "name,symbol,value,unit,paper,relative_difference,overridden"
    assert len(csv_lines) == 1 + len(COEFFICIENT_NAMES)
    assert "Y_vdot" in result.stdout and "inertia" in result.stdout
    assert doc["geometry"]["mass"] == pytest.approx(4.0)


def test_coeffs_marks_overrides(tmp_path):
    from bauv_cli.config.loading import builtin_vehicle_path

    text = builtin_vehicle_path().read_text().replace("overrides: {}", "overrides: {N_rr: -0.5}")
    vehicle = tmp_path / "v.yaml"
    vehicle.write_text(text)
    result = run_bauv(["coeffs", "--vehicle", str(vehicle), "--out", "o"], tmp_path)
    assert result.returncode == 0, result.stderr
    doc = json.loads((tmp_path / "o" / "coeffs.json").read_text())
    assert doc["overridden"] == ["N_rr"] and doc["coefficients"]["N_rr"] == -0.5
    assert "N_rr (override)" in result.stdout


def test_report_reprints_the_tables(tmp_path):
    assert run_bauv(["coeffs", "--out", "c"], tmp_path).returncode == 0
    result = run_bauv(["report", "c"], tmp_path)
    assert result.returncode == 0
    assert "X_udot" in result.stdout
