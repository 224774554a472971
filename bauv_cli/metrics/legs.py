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

Beyond the paper (docs/model.md, "Leg metrics beyond the paper"):

* ``cross_track_max``, ``cross_track_rms``: the 3-D distance of the trajectory to the straight
  segment from the leg's start to its target, over the leg's time window (departure to arrival,
  or to the run's end), its largest value and its time-weighted RMS (trapezoid over the
  samples in the window and the exact states at its ends);
* ``turn_limited_distance``: the shortest arc-then-line path from the departure pose to the
  target's acceptance circle with the vehicle's steady turning radius
  (:mod:`bauv_cli.metrics.turn_limited`), ``turn_limited_efficiency`` = 100 x it / R_D;
* ``speed_made_good`` = I_D / (arrival - departure time);
* ``depth_error`` = z of the vehicle at the leg's ``accuracy`` instant (the closest approach
  of the arrival pass; the end of the run for a leg not reached) minus the waypoint's z [m],
  signed: + below the waypoint (z down). The table's ``max_depth_error`` is the largest
  |depth_error| over every leg listed;
* ``limb_work``, ``cost_of_transport``: the positive limb work over the leg's window (the run
  partitioned at the arrivals, the last leg listed to the end of the run: the legs sum to the
  mission's) and it over (W R_D) (:mod:`bauv_cli.metrics.energy`).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from bauv_cli.config.nomenclature import VEHICLE_STATE_NAMES
from bauv_cli.guidance.mission import MissionRun
from bauv_cli.guidance.mission_log import Arrival
from bauv_cli.metrics.energy import LIMB_WORK, leg_works
from bauv_cli.metrics.turn_limited import turn_limited_distance

#: Columns of x, y, z and psi in a state vector.
POSE_COLUMNS = tuple(VEHICLE_STATE_NAMES.index(name) for name in ("x", "y", "z", "psi"))
#: A leg "goes around" when R_D exceeds this many turn-limited distances.
GO_AROUND_FACTOR = 2.0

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
    cross_track_max: float | None = None
    cross_track_rms: float | None = None
    turn_limited_distance: float | None = None
    turn_limited_efficiency: float | None = None
    speed_made_good: float | None = None
    depth_error: float | None = None
    limb_work: float | None = None
    cost_of_transport: float | None = None


@dataclass(frozen=True)
class LegTable:
    """The legs of a mission and their means over the reached legs.

    ``speed_made_good`` is the mission's: the sum of I_D over the sum of leg times (reached
    legs); ``go_arounds`` counts the legs (reached or not) whose R_D exceeds :data:`GO_AROUND_FACTOR`
    turn-limited distances.
    """

    legs: tuple[Leg, ...]
    average_efficiency: float | None
    average_accuracy: float | None
    average_turn_limited_efficiency: float | None = None
    min_turn_limited_efficiency: float | None = None
    speed_made_good: float | None = None
    max_cross_track_rms: float | None = None
    go_arounds: int | None = None
    max_depth_error: float | None = None

    @property
    def completed(self) -> bool:
        """Whether every leg was reached."""
        return all(leg.reached for leg in self.legs)


def cross_track(
    times: np.ndarray, points: np.ndarray, start: Sequence[float], target: Sequence[float]
) -> tuple[float, float]:
    """Largest and time-weighted RMS 3-D distance of ``points`` (n, 3) to the segment start-target.

    The RMS is sqrt(integral e^2 dt / duration) by the trapezoid rule over ``times``; a window
    of one instant gives that sample's distance.
    """
    a, b = np.asarray(start, dtype=float), np.asarray(target, dtype=float)
    span = b - a
    length2 = float(span @ span)
    along = np.zeros(len(points)) if length2 == 0.0 else np.clip((points - a) @ span / length2, 0.0, 1.0)
    error = np.linalg.norm(points - (a + along[:, None] * span), axis=1)
    duration = float(times[-1] - times[0])
    if duration <= 0.0:
        return float(error.max()), float(error[-1])
    squared = np.sum(0.5 * (error[1:] ** 2 + error[:-1] ** 2) * np.diff(times))
    return float(error.max()), float(math.sqrt(squared / duration))


def _window(
    run: MissionRun, t0: float, state0: np.ndarray, t1: float, state1: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Times and positions of the samples within [t0, t1], with the exact states at both ends."""
    time, xyz = run.result.time, run.result.states[:, :3]
    inside = (time > t0) & (time < t1)
    times = np.concatenate([[t0], time[inside], [t1]])
    points = np.vstack([state0[:3], xyz[inside], state1[:3]])
    return times, points


def depth_at(run: MissionRun, t: float) -> float:
    """The vehicle's z at time ``t`` [m], linear between the samples (the final z after them)."""
    time, z = run.result.time, run.result.states[:, 2]
    if t >= float(time[-1]):
        return float(run.result.final_state[2])
    return float(np.interp(t, time, z))


def _closest_z(run: MissionRun, arrival: Arrival) -> float:
    """The depth z at the arrival pass's closest approach: the switch's state, else the samples' z then."""
    t = float(arrival.closest_time)
    if not math.isfinite(t) or t <= float(arrival.time):
        return float(arrival.state[2])
    return depth_at(run, t)


def _beyond_paper(
    run: MissionRun, leg: Leg, state0: np.ndarray, state1: np.ndarray, t1: float, z_accuracy: float
) -> Leg:
    """The leg with its metrics beyond the paper (module docstring)."""
    times, points = _window(run, leg.departure_time, state0, t1, state1)
    xte_max, xte_rms = cross_track(times, points, leg.start, leg.target)
    tl = tl_eff = smg = None
    if run.steady_radius is not None:
        x, y, z, psi = (float(state0[k]) for k in POSE_COLUMNS)
        tl = turn_limited_distance(
            x, y, psi, leg.target, run.settings.radius, run.steady_radius, dz=leg.target[2] - z
        )
        tl_eff = 100.0 * tl / leg.real_distance if leg.reached and leg.real_distance > 0.0 else None
    if leg.reached and leg.arrival_time is not None and leg.arrival_time > leg.departure_time:
        smg = leg.ideal_distance / (leg.arrival_time - leg.departure_time)
    return replace(
        leg, cross_track_max=xte_max, cross_track_rms=xte_rms, turn_limited_distance=tl,
        turn_limited_efficiency=tl_eff, speed_made_good=smg,
        depth_error=z_accuracy - float(leg.target[2]),
    )  # fmt: skip


def leg_table(run: MissionRun) -> LegTable:
    """The leg table of a finished mission (see the module docstring)."""
    result = run.result
    final = result.final_state
    path_end = float(run.path_length[-1])
    legs: list[Leg] = []
    depart_time, depart_path = float(result.time[0]), 0.0
    depart_state = np.asarray(result.states[0], dtype=float)
    arrivals = {a.leg: a for a in run.arrivals}
    n = len(run.waypoints)
    for index, target in enumerate(run.waypoints):
        start = run.start if index == 0 else run.waypoints[index - 1]
        ideal = math.dist(start, target)
        from_departure = math.dist(depart_state[:3], target)
        arrival = arrivals.get(index)
        if arrival is None:
            e_end = math.dist(target, final[:3])
            leg = Leg(
                index + 1, tuple(start), tuple(target), ideal, from_departure,
                path_end - depart_path, None, e_end, None, depart_time, None, False,
            )  # fmt: skip
            legs.append(_beyond_paper(run, leg, depart_state, final, result.final_time, float(final[2])))
            break
        real = arrival.path_length - depart_path
        after = math.dist(target, final[:3]) if index == n - 1 else None
        leg = Leg(
            index + 1, tuple(start), tuple(target), ideal, from_departure, real,
            100.0 * ideal / real, arrival.closest, after, depart_time, arrival.time, True,
            accuracy_at_switch=arrival.distance,
        )  # fmt: skip
        legs.append(
            _beyond_paper(
                run, leg, depart_state, np.asarray(arrival.state), arrival.time, _closest_z(run, arrival)
            )
        )
        depart_time, depart_path = arrival.time, arrival.path_length
        depart_state = np.asarray(arrival.state, dtype=float)
    return _with_means(_with_energy(run, legs))


def _with_energy(run: MissionRun, legs: list[Leg]) -> tuple[Leg, ...]:
    """The legs with their limb work and cost of transport (:mod:`bauv_cli.metrics.energy`)."""
    if LIMB_WORK not in getattr(run.result, "state_names", ()):  # a run without the energy states
        return tuple(legs)
    arrivals = [leg.arrival_time for leg in legs if leg.arrival_time is not None]
    works = leg_works(run.result, arrivals, len(legs))
    return tuple(
        replace(leg, limb_work=work, cost_of_transport=_cost(work, run.weight, leg.real_distance))
        for leg, work in zip(legs, works, strict=True)
    )


def _cost(work: float, weight: float, distance: float) -> float | None:
    """The limb work over (W distance), None over no distance (or an unknown weight)."""
    value = work / (weight * distance) if distance > 0.0 else None
    return value if value is not None and math.isfinite(value) else None


def _with_means(legs: tuple[Leg, ...]) -> LegTable:
    """The table of ``legs`` with its means (the reached legs) and counts."""
    reached = [leg for leg in legs if leg.reached]
    limited = [leg.turn_limited_efficiency for leg in reached if leg.turn_limited_efficiency is not None]
    leg_time = sum(leg.arrival_time - leg.departure_time for leg in reached if leg.arrival_time is not None)
    bounded = [leg for leg in legs if leg.turn_limited_distance is not None]
    go_arounds = sum(
        1 for leg in bounded if leg.real_distance > GO_AROUND_FACTOR * (leg.turn_limited_distance or 0.0)
    )
    return LegTable(
        legs=legs,
        average_efficiency=_mean([leg.efficiency for leg in reached]),
        average_accuracy=_mean([leg.accuracy for leg in reached]),
        average_turn_limited_efficiency=_mean(limited),
        min_turn_limited_efficiency=min(limited) if limited else None,
        speed_made_good=sum(leg.ideal_distance for leg in reached) / leg_time if leg_time > 0.0 else None,
        max_cross_track_rms=max(
            (leg.cross_track_rms for leg in legs if leg.cross_track_rms is not None), default=None
        ),
        go_arounds=go_arounds if bounded else None,
        max_depth_error=max(
            (abs(leg.depth_error) for leg in legs if leg.depth_error is not None), default=None
        ),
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
