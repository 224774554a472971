"""The leg table of a waypoint mission (Eqs. 53-56, Tables 4-5).

Per leg i (from the departure point to waypoint i):

* I_D (Eq. 56): the straight 3-D distance from the leg's start to its target. As in Table 5,
  a leg starts at the previous *waypoint* (the first one at the mission's start): the paper's
  I_D of 15.8114 m is waypoint to waypoint, not from where the vehicle was when it switched.
  ``ideal_distance_from_departure`` gives the distance from the vehicle's actual position at
  the switch as well.
* R_D (Eq. 54): the path length from the departure (the previous arrival, or t = 0) to the
  arrival, integrated with the states (ds/dt = |d(x, y, z)/dt|).
* E_rel = I_D / R_D x 100 (Eq. 55). It can exceed 100 % on a straight leg: I_D runs to the
  waypoint's centre while the leg ends on the acceptance circle, up to r short of it.
* E_d (Eq. 53, here 3-D: with the depth): ``accuracy`` is the closest approach on the arrival
  pass (from the switch until E_d grows again, at step resolution; docs/model.md, "Waypoint
  missions"), ``accuracy_at_switch`` E_d at the switch itself (the radius, by construction,
  with arrival detected at every step); for the last leg also ``accuracy_after_coast``, E_d
  at the end of the run (the paper computes E_d "between the target and the vehicle's final
  position").
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bauv_cli.guidance.mission import MissionRun

#: The paper's Table 5 (whose first row is Table 4): (start, target, I_D [m], R_D [m],
#: E_rel [%], E_d [m]).
PAPER_TABLE5: tuple[tuple[tuple[float, ...], tuple[float, ...], float, float, float, float], ...] = (
    ((1.0, 0.0, 0.0), (-5.0, 15.0, 0.0), 16.1555, 19.2415, 83.96, 0.1150),
    ((-5.0, 15.0, 0.0), (0.0, 30.0, 0.0), 15.8114, 19.2798, 82.01, 0.1580),
    ((0.0, 30.0, 0.0), (5.0, 15.0, 0.0), 15.8114, 17.5905, 89.89, 0.1850),
    ((5.0, 15.0, 0.0), (0.0, 0.0, 0.0), 15.8114, 18.7031, 84.54, 0.0730),
)
#: The paper's arrival time of Table 4's mission (Figure 19: the fin stops at 36 s) [s].
PAPER_TABLE4_ARRIVAL = 36.0


@dataclass(frozen=True)
class Leg:
    """One row of the leg table (SI; efficiency in percent).

    ``real_distance`` of a leg that was not reached is the path flown on it until the run
    ended; its ``efficiency``, ``arrival_time`` and ``accuracy_at_switch`` are None and
    ``accuracy`` is E_d at the end. Distances to the target are 3-D.
    """

    index: int
    start: tuple[float, float, float]
    target: tuple[float, float, float]
    ideal_distance: float
    ideal_distance_from_departure: float
    real_distance: float
    efficiency: float | None
    accuracy: float
    accuracy_after_coast: float | None
    departure_time: float
    arrival_time: float | None
    reached: bool
    accuracy_at_switch: float | None = None


@dataclass(frozen=True)
class LegTable:
    """The legs of a mission and their means over the reached legs."""

    legs: tuple[Leg, ...]
    average_efficiency: float | None
    average_accuracy: float | None

    @property
    def completed(self) -> bool:
        """Whether every leg was reached."""
        return all(leg.reached for leg in self.legs)


def leg_table(run: MissionRun) -> LegTable:
    """The leg table of a finished mission (see the module docstring)."""
    result = run.result
    final = result.final_state
    path_end = float(run.path_length[-1])
    legs: list[Leg] = []
    depart_time, depart_path = float(result.time[0]), 0.0
    depart_xyz = tuple(float(v) for v in run.start)
    arrivals = {a.leg: a for a in run.arrivals}
    n = len(run.waypoints)
    for index, target in enumerate(run.waypoints):
        start = run.start if index == 0 else run.waypoints[index - 1]
        ideal = math.dist(start, target)
        from_departure = math.dist(depart_xyz, target)
        arrival = arrivals.get(index)
        if arrival is None:
            e_end = math.dist(target, final[:3])
            legs.append(
                Leg(
                    index + 1, tuple(start), tuple(target), ideal, from_departure,
                    path_end - depart_path, None, e_end, None, depart_time, None, False,
                )
            )  # fmt: skip
            break
        real = arrival.path_length - depart_path
        after = math.dist(target, final[:3]) if index == n - 1 else None
        legs.append(
            Leg(
                index + 1, tuple(start), tuple(target), ideal, from_departure, real,
                100.0 * ideal / real, arrival.closest, after, depart_time, arrival.time, True,
                accuracy_at_switch=arrival.distance,
            )
        )  # fmt: skip
        depart_time, depart_path = arrival.time, arrival.path_length
        depart_xyz = tuple(float(v) for v in arrival.state[:3])
    reached = [leg for leg in legs if leg.reached]
    return LegTable(
        legs=tuple(legs),
        average_efficiency=_mean([leg.efficiency for leg in reached]),
        average_accuracy=_mean([leg.accuracy for leg in reached]),
    )


def _mean(values: Sequence[float | None]) -> float | None:
    numbers = [v for v in values if v is not None]
    return float(np.mean(numbers)) if numbers else None


def paper_legs(
    start: Sequence[float], waypoints: Sequence[Sequence[float]]
) -> tuple[dict[str, float], ...] | None:
    """The paper's rows for a mission that is (a prefix of) Table 5's, else None."""
    if len(waypoints) > len(PAPER_TABLE5):
        return None
    points = [tuple(start), *(tuple(w) for w in waypoints)]
    rows = []
    for (a, b), row in zip(itertools.pairwise(points), PAPER_TABLE5, strict=False):
        if not (np.allclose(a, row[0]) and np.allclose(b, row[1])):
            return None
        rows.append(
            {"ideal_distance": row[2], "real_distance": row[3], "efficiency": row[4],
             "accuracy": row[5]}
        )  # fmt: skip
    return tuple(rows)
