"""Unbounded work is refused or made cheap (issue 8, item 3)."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from bauv_cli.config.settings import MAX_STEPS, MIN_DT, SimulationSettings
from tests.helpers import run_bauv

SCENARIO = (
    "name: s\ninitial_state: {{position: [0, 0, 0]}}\n"
    "schedule: [{{t: 0.0, mode: sideways, case: full, frequency: 2.0}}]\n"
    "simulation: {{duration: {duration}, dt: {dt}}}\n"
)


@pytest.mark.parametrize(("dt", "words"), [("1.0e-300", "greater than or equal to 0.00001"),
                                          ("1.0e-7", "greater than or equal to 0.00001")])  # fmt: skip
def test_a_vanishing_step_is_refused(tmp_path, dt, words):
    (tmp_path / "s.yaml").write_text(SCENARIO.format(duration=60.0, dt=dt))
    for command in ("validate", "openloop"):
        result = run_bauv([command, "s.yaml"], tmp_path)
        assert result.returncode == 2
        assert result.stderr.strip() == f"s.yaml: simulation.dt: Input should be {words}"
    assert not (tmp_path / "outputs").exists()


def test_too_many_steps_are_refused_with_their_count(tmp_path):
    (tmp_path / "s.yaml").write_text(SCENARIO.format(duration=60.0, dt=2.0e-5))
    result = run_bauv(["openloop", "s.yaml"], tmp_path)
    assert result.returncode == 2
    assert "is 3e+06 steps, more than the 1,250,000 a run may take" in result.stderr
    assert not (tmp_path / "outputs").exists()


def test_the_step_bounds_hold_in_the_settings_themselves():
    assert SimulationSettings(dt=MIN_DT, duration=MAX_STEPS * MIN_DT, output_rate=1000.0)
    with pytest.raises(ValidationError):
        SimulationSettings(dt=MIN_DT / 2, duration=1.0, output_rate=1000.0)
    with pytest.raises(ValidationError, match="steps, more than"):
        SimulationSettings(dt=0.004, duration=0.004 * (MAX_STEPS + 10))


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_long_schedule_costs_one_comparison_per_step(tmp_path):
    """20,000 entries over 2 s: every entry used to be a state event checked at every step."""
    entries = "".join(f"  - {{t: {0.001 + 1e-4 * k:.4f}, mode: off}}\n" for k in range(20_000))
    (tmp_path / "long.yaml").write_text(
        "name: long\ninitial_state: {position: [0, 0, 0]}\nschedule:\n"
        "  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}\n" + entries
        + "simulation: {duration: 2.5}\n"
    )  # fmt: skip
    result = run_bauv(["openloop", "long.yaml", "--out", "o"], tmp_path, timeout=120)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "o" / "summary.json").is_file()
