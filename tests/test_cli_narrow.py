"""Tables stay readable at 80 columns and in a pipe: no number is cut (issue 8, item 5)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "bauv_cli", *args], cwd=cwd, capture_output=True, text=True,
        env={**os.environ, "COLUMNS": "80"}, timeout=300,
    )  # fmt: skip


def test_sweep_tables_are_whole_at_80_columns(tmp_path):
    result = _run(["sweep", "--out", "s"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "…" not in result.stdout, result.stdout
    assert "583.0" in _run(["report", "s"], tmp_path).stdout  # full range 2 Hz, mN


def test_open_loop_and_coefficient_tables_are_whole_at_80_columns(tmp_path):
    (tmp_path / "s.yaml").write_text(
        "name: s\ninitial_state: {position: [1.0, 0, 0], attitude_deg: [0, 0, -90]}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\n"
        "simulation: {duration: 1.0}\n"
    )
    for args in (["openloop", "s.yaml", "--out", "o"], ["report", "o"], ["coeffs", "--out", "c"]):
        result = _run(args, tmp_path)
        assert result.returncode == 0, result.stderr
        assert "…" not in result.stdout, result.stdout
    report = _run(["report", "o"], tmp_path).stdout
    assert "│ psi   │ -90." in report  # the final state, one row per state, in degrees
