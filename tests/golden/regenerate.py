"""Regenerate the regression goldens of bauv's own outputs (not the paper's numbers).

Run from the checkout, only on purpose, and review the diff before committing:

    python -m tests.golden.regenerate

It rewrites ``tests/golden/sweep_regression.json`` (the per-step mean wrench and steady limb
peaks of the captive sideways and dorsoventral sweeps, pd limbs, built-in vehicle) and
``tests/golden/mission_regression.json`` (the leg table of every shipped mission with the
shipped guidance). ``tests/test_sweep.py`` and ``tests/test_mission_regression.py`` compare
every run of the suite against them, so a change of the physics, the guidance or the numerics
shows up as a failing test and, once accepted, as a reviewed diff.
"""

from __future__ import annotations

import json
from pathlib import Path

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.guidance.mission import run_mission
from bauv_cli.metrics.legs import leg_table
from bauv_cli.simulation.sweep import WRENCH_NAMES, SweepResult, run_sweep

GOLDEN = Path(__file__).with_name("sweep_regression.json")
MISSION_GOLDEN = Path(__file__).with_name("mission_regression.json")
#: Compared fields of a leg.
LEG_FIELDS = (
    "arrival_time",
    "real_distance",
    "efficiency",
    "accuracy",
    "accuracy_at_switch",
    "accuracy_after_coast",
)
MODES = ("sideways", "dorsoventral")


def sweep_summary(result: SweepResult) -> list[dict[str, float]]:
    """The compared numbers of a sweep, one row per step (SI)."""
    return [
        {
            "case": s.case,
            "frequency": s.frequency,
            **{name: s.mean[name] for name in WRENCH_NAMES},
            "peak_limb_speed": s.peak_limb_speed,
            "peak_limb_force": s.peak_limb_force,
        }
        for s in result.segments
    ]


def mission_summary(vehicle, name: str) -> dict[str, object]:
    """The compared numbers of a shipped mission: per leg, and the final position (SI)."""
    run = run_mission(vehicle, load_mission(builtin_missions()[name]))
    table = leg_table(run)
    return {
        "reached": run.reached,
        "legs": [{field: getattr(leg, field) for field in LEG_FIELDS} for leg in table.legs],
        "final_position": [float(v) for v in run.result.final_state[:3]],
    }


def main() -> None:
    vehicle = load_vehicle()
    document = {
        "about": "bauv's own captive sweeps (pd limbs, built-in vehicle); regenerate with "
        "`python -m tests.golden.regenerate` and review the diff",
        "sweeps": {mode: sweep_summary(run_sweep(vehicle, mode, 0.0)) for mode in MODES},
    }
    GOLDEN.write_text(json.dumps(document, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {GOLDEN}")
    missions = {
        "about": "bauv's own shipped missions (shipped guidance, built-in vehicle); regenerate "
        "with `python -m tests.golden.regenerate` and review the diff",
        "missions": {name: mission_summary(vehicle, name) for name in sorted(builtin_missions())},
    }
    MISSION_GOLDEN.write_text(json.dumps(missions, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {MISSION_GOLDEN}")


if __name__ == "__main__":
    main()
