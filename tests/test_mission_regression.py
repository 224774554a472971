"""bauv's shipped missions against their reviewed regression golden.

Tolerances: 1e-6 relative on every leg number and 1e-6 m on the final position. The runs are
deterministic (fixed-step RK4, no randomness), so on the same floating-point platform they
repeat to the last bit; the tolerance only admits round-off from another BLAS. Regenerate on
purpose with ``python -m tests.golden.regenerate`` and review the diff.
"""

from __future__ import annotations

import json

import pytest

from tests.golden.regenerate import LEG_FIELDS, MISSION_GOLDEN, mission_summary

pytestmark = pytest.mark.slow
GOLDEN = json.loads(MISSION_GOLDEN.read_text())["missions"]


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_shipped_mission_matches_its_regression_golden(vehicle, name):
    fresh, expected = mission_summary(vehicle, name), GOLDEN[name]
    assert fresh["reached"] == expected["reached"]
    assert len(fresh["legs"]) == len(expected["legs"])
    for leg, reference in zip(fresh["legs"], expected["legs"], strict=True):
        for field in LEG_FIELDS:
            if reference[field] is None:
                assert leg[field] is None
            else:
                assert leg[field] == pytest.approx(reference[field], rel=1e-6), field
    assert fresh["final_position"] == pytest.approx(expected["final_position"], abs=1e-6)
