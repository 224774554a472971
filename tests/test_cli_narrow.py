"""Tables stay readable at 80 columns and in a pipe: no number is cut (issue 8, item 5)."""

from __future__ import annotations

import pytest

from tests.helpers import run_bauv


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_sweep_tables_are_whole_at_80_columns(tmp_path):
    result = run_bauv(["sweep", "--out", "s"], tmp_path, columns=80)
    assert result.returncode == 0, result.stderr
    assert "…" not in result.stdout, result.stdout
    assert "583.0" in run_bauv(["report", "s"], tmp_path, columns=80).stdout  # full range 2 Hz, mN


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_open_loop_and_coefficient_tables_are_whole_at_80_columns(tmp_path):
    (tmp_path / "s.yaml").write_text(
        "name: s\ninitial_state: {position: [1.0, 0, 0], attitude_deg: [0, 0, -90]}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\n"
        "simulation: {duration: 1.0}\n"
    )
    for args in (["openloop", "s.yaml", "--out", "o"], ["report", "o"], ["coeffs", "--out", "c"]):
        result = run_bauv(args, tmp_path, columns=80)
        assert result.returncode == 0, result.stderr
        assert "…" not in result.stdout, result.stdout
    report = run_bauv(["report", "o"], tmp_path, columns=80).stdout
    assert "│ psi   │ -90." in report  # the final state, one row per state, in degrees
