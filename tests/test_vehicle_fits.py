"""`bauv validate` checks that the mechanism fits the hull (issue 17, item 4)."""

from __future__ import annotations

import pytest
import yaml

from bauv_cli.config.loading import builtin_vehicle_path
from bauv_cli.config.schema import PIVOT_BEHIND_FRACTION, PIVOT_INSIDE_FRACTION
from tests.helpers import run_bauv

#: The paper's vehicle: hull length, and its pivot's distance inside the hull's aft end [m],
#: from the file's numbers (l; cb_x - l is the aft end; mu + ell aft of the CB is the pivot).
LENGTH = 0.6446
PIVOT_INSIDE = (0.6446 - 0.24195) - (0.130 + 0.192)  # 0.08065 m


def _vehicle(tmp_path, **changes) -> str:
    data = yaml.safe_load(builtin_vehicle_path().read_text())
    for dotted, value in changes.items():
        section, field = dotted.split("__")
        data[section][field] = value
    path = tmp_path / "v.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def _one_error(result) -> str:
    assert result.returncode == 2, result.stdout
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


def test_the_papers_pivot_sits_inside_the_tolerance():
    assert 0.0 < PIVOT_INSIDE < PIVOT_INSIDE_FRACTION * LENGTH


@pytest.mark.parametrize(
    ("mu", "where"),
    [
        (0.130 + PIVOT_INSIDE + 0.06 * LENGTH, "behind the hull's aft end"),  # 6 % of L behind the end
        (0.130 - (PIVOT_INSIDE_FRACTION * LENGTH - PIVOT_INSIDE) - 0.01, "inside the hull's aft end"),
    ],
)
def test_a_pivot_away_from_the_hulls_end_is_refused(tmp_path, mu, where):
    line = _one_error(run_bauv(["validate", _vehicle(tmp_path, mechanism__mu=mu)], tmp_path))
    assert "mechanism.mu" in line and where in line, line


def test_a_pivot_just_behind_the_end_is_accepted(tmp_path):
    mu = 0.130 + PIVOT_INSIDE + 0.5 * PIVOT_BEHIND_FRACTION * LENGTH
    result = run_bauv(["validate", _vehicle(tmp_path, mechanism__mu=mu, fin__root=0.0)], tmp_path)
    assert result.returncode == 0, result.stderr


def test_a_fin_that_ends_inside_the_hull_is_refused(tmp_path):
    line = _one_error(run_bauv(["validate", _vehicle(tmp_path, fin__length=0.07, fin__root=0.0)], tmp_path))
    assert "fin.length" in line and "ends inside the hull" in line, line


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_limbs_shorter_than_the_actuator_at_rest_are_a_warning_not_an_error(tmp_path):
    result = run_bauv(["validate", str(builtin_vehicle_path())], tmp_path)
    assert result.returncode == 0
    assert "with the fin at rest the limbs are 193.6-193.8 mm long" in result.stderr
    longer = _vehicle(tmp_path, actuator__max_length=0.30, actuator__stroke=0.14)  # range 160-300 mm
    result = run_bauv(["validate", longer], tmp_path)
    assert result.returncode == 0 and "at rest" not in result.stderr, result.stderr
