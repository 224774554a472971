"""User text (paths, names) is printed literally: no rich markup, control characters visible."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from bauv_cli.config.loading import builtin_vehicle_path
from tests.helpers import run_bauv

MARKUP = "[/bold]x[red]"
ANSI = "\x1b[31mred"


def _vehicle(tmp_path: Path, name: str) -> Path:
    data = yaml.safe_load(builtin_vehicle_path().read_text())
    data["name"] = name
    path = tmp_path / "v.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_an_output_path_with_brackets_is_printed_as_given(tmp_path):
    for out in ("out[/x]", "results[v2]"):
        result = run_bauv(["coeffs", "--out", out], tmp_path)
        assert result.returncode == 0, result.stderr
        assert f"wrote {out}/coeffs.json, {out}/coeffs.csv" in result.stdout
        assert (tmp_path / out / "coeffs.json").is_file()


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_name_with_markup_is_printed_as_given(tmp_path):
    vehicle = _vehicle(tmp_path, MARKUP)
    result = run_bauv(["validate", str(vehicle)], tmp_path)
    assert result.returncode == 0, result.stderr
    assert f"valid vehicle file ({MARKUP})" in result.stdout
    result = run_bauv(["coeffs", "--vehicle", str(vehicle), "--out", "c"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert f"Hydrodynamic coefficients of {MARKUP}" in result.stdout
    report = run_bauv(["report", "c"], tmp_path)
    assert report.returncode == 0 and f"coefficients of {MARKUP}" in report.stdout
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        f"name: '{MARKUP}'\nvehicle: v.yaml\ninitial_state: {{position: [0, 0, 0]}}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\n"
        "simulation: {duration: 0.5}\n"
    )
    result = run_bauv(["openloop", str(scenario), "--out", "o"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert f"{MARKUP}: state after" in result.stdout
    assert f"{MARKUP}: state after" in run_bauv(["report", "o"], tmp_path).stdout


def test_a_missing_file_with_brackets_is_named_as_given(tmp_path):
    result = run_bauv(["validate", "a[/b].yaml"], tmp_path)
    assert result.returncode == 2
    assert result.stderr.startswith("a[/b].yaml: file does not exist"), result.stderr


def test_control_characters_in_a_name_are_made_visible(tmp_path):
    vehicle = _vehicle(tmp_path, ANSI)
    result = run_bauv(["validate", str(vehicle)], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "\x1b" not in result.stdout
    assert "\\x1b[31mred" in result.stdout
