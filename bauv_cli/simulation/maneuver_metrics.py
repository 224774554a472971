"""Figures of merit of the manoeuvring trials (ITTC 7.5-04-02-01), from sampled trajectories.

Pure functions of arrays (SI, angles in rad): the trial code (:mod:`bauv_cli.guidance.maneuver`)
and the tests call them alike. The definitions and their adaptations to a flapping fin are in
docs/model.md, "Manoeuvring trials".

* The *approach heading* psi_0 is the time-mean heading over the :data:`APPROACH_WINDOW` s
  before the execute time (the fin wobbles the heading every stroke).
* *Advance* and *transfer*: the displacement of the centre of buoyancy from the execute point,
  along the approach heading and across it toward the turn, when the heading has changed by
  90 deg; the *tactical diameter* is the transfer at 180 deg. Crossing times are the first at
  which the heading change reaches the angle, interpolated linearly between samples.
* The *steady* turn: a least-squares circle through the positions of the last ``window``
  seconds (:func:`fit_circle`), the mean yaw rate (heading change over the window divided by
  its length) and the time-mean horizontal speed over the window.
* Zig-zag: the *overshoot* after the k-th command reversal is the largest heading deviation
  beyond the execute angle, on the side of that reversal, before the next reversal; the
  *period* is the time from the first reversal to the third (one full cycle).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

#: Window of the approach heading and speed before the execute time [s] (the issue's 5 s).
APPROACH_WINDOW = 5.0


def time_mean(t: np.ndarray, values: np.ndarray, start: float, end: float) -> float:
    """Time-mean of a sampled signal over [start, end] (trapezoids, ends interpolated)."""
    inside = (t > start) & (t < end)
    times = np.concatenate(([start], t[inside], [end]))
    samples = np.concatenate(([np.interp(start, t, values)], values[inside], [np.interp(end, t, values)]))
    return float(np.trapezoid(samples, times) / (end - start))


def first_crossing(t: np.ndarray, values: np.ndarray, level: float) -> float:
    """The first time a sampled signal reaches ``level`` from below, interpolated (nan if never)."""
    above = np.nonzero(values >= level)[0]
    if above.size == 0:
        return math.nan
    k = int(above[0])
    if k == 0:
        return float(t[0])
    fraction = (level - values[k - 1]) / (values[k] - values[k - 1])
    return float(t[k - 1] + fraction * (t[k] - t[k - 1]))


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle (Kasa: algebraic) through points; returns (x_c, y_c, R) [m]."""
    design = np.column_stack((x, y, np.ones_like(x)))
    (a, b, c), *_ = np.linalg.lstsq(design, x * x + y * y, rcond=None)
    x_c, y_c = 0.5 * a, 0.5 * b
    return float(x_c), float(y_c), float(math.sqrt(c + x_c * x_c + y_c * y_c))


@dataclass(frozen=True)
class Track:
    """A sampled horizontal track: times [s], positions [m], heading [rad, unwrapped], speed [m/s]."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    speed: np.ndarray

    def at(self, time: float) -> tuple[float, float]:
        """The position at ``time``, interpolated linearly between samples [m]."""
        return float(np.interp(time, self.t, self.x)), float(np.interp(time, self.t, self.y))


def approach_heading(track: Track, execute_time: float) -> float:
    """psi_0: the time-mean heading over the :data:`APPROACH_WINDOW` before execute [rad]."""
    return time_mean(track.t, track.psi, execute_time - APPROACH_WINDOW, execute_time)


def turn_offsets(
    track: Track, execute_time: float, psi0: float, sign: float, angle: float
) -> tuple[float, ...]:
    """(time after execute, along, across toward the turn) when the heading change is ``angle``.

    ``sign`` is +1 for a turn to starboard (psi growing), -1 to port; nan when never reached.
    """
    after = track.t >= execute_time
    t_cross = first_crossing(track.t[after], sign * (track.psi[after] - psi0), angle)
    if math.isnan(t_cross):
        return (math.nan, math.nan, math.nan)
    x_e, y_e = track.at(execute_time)
    x_c, y_c = track.at(t_cross)
    dx, dy = x_c - x_e, y_c - y_e
    along = dx * math.cos(psi0) + dy * math.sin(psi0)
    across = sign * (-dx * math.sin(psi0) + dy * math.cos(psi0))
    return (t_cross - execute_time, along, across)


def steady_turn(track: Track, window: float) -> dict[str, Any]:
    """Fitted circle (radius, centre), mean yaw rate and mean speed over the last ``window`` s."""
    end = float(track.t[-1])
    start = end - window
    inside = track.t >= start
    x_c, y_c, radius = fit_circle(track.x[inside], track.y[inside])
    heading_change = float(np.interp(end, track.t, track.psi) - np.interp(start, track.t, track.psi))
    return {
        "steady_radius": radius,
        "steady_centre": [x_c, y_c],
        "steady_yaw_rate": heading_change / window,
        "steady_speed": time_mean(track.t, track.speed, start, end),
    }


def turning_circle_figures(track: Track, execute_time: float, sign: float, window: float) -> dict[str, Any]:
    """The turning-circle keys of ``summary.json`` from a track (module docstring)."""
    psi0 = approach_heading(track, execute_time)
    t90, advance, transfer = turn_offsets(track, execute_time, psi0, sign, 0.5 * math.pi)
    t180, _, tactical = turn_offsets(track, execute_time, psi0, sign, math.pi)
    return {
        "execute_time": execute_time,
        "approach_heading_deg": math.degrees(psi0),
        "approach_speed": time_mean(track.t, track.speed, execute_time - APPROACH_WINDOW, execute_time),
        "advance": advance,
        "transfer": transfer,
        "tactical_diameter": tactical,
        **steady_turn(track, window),
        "time_to_90": t90,
        "time_to_180": t180,
    }


def zigzag_reversals(
    t: np.ndarray, psi: np.ndarray, psi0: float, execute: float, sign: float, start: float
) -> list[float]:
    """Times at which the zig-zag rule reverses the command (from samples, interpolated).

    After ``start`` the first reversal is where sign (psi - psi0) reaches ``execute``, the next
    where -sign (psi - psi0) does, and so on alternately.
    """
    times: list[float] = []
    side, t_from = sign, start
    while True:
        after = t >= t_from
        crossing = first_crossing(t[after], side * (psi[after] - psi0), execute)
        if math.isnan(crossing):
            return times
        times.append(crossing)
        side, t_from = -side, crossing + 1e-12


def zigzag_figures(
    t: np.ndarray, psi: np.ndarray, psi0: float, execute: float, sign: float, reversals: list[float]
) -> dict[str, object]:
    """Overshoots [deg] (one per reversal followed by another) and the period [s]."""
    overshoots = []
    for k in range(len(reversals) - 1):
        side = sign if k % 2 == 0 else -sign
        inside = (t >= reversals[k]) & (t <= reversals[k + 1])
        peak = float(np.max(side * (psi[inside] - psi0)))
        overshoots.append(math.degrees(peak - execute))
    period = reversals[2] - reversals[0] if len(reversals) >= 3 else math.nan
    return {"overshoot_deg": overshoots, "period": period}


@dataclass(frozen=True)
class SpeedSamples:
    """The samples of a straight speed-trial run that its figures use (SI, angles in rad).

    ``power`` is the limb power sum_i F_i d_i_dot [W] at each sample; ``beta`` the fin angle.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    psi: np.ndarray
    theta: np.ndarray
    beta: np.ndarray
    power: np.ndarray


def per_stroke_swing(t: np.ndarray, values: np.ndarray, boundaries: np.ndarray) -> np.ndarray:
    """The range (max - min) of a sampled signal within each stroke [boundaries[k], boundaries[k + 1]]."""
    swings = []
    for start, end in itertools.pairwise(boundaries):
        inside = (t > start) & (t < end)
        stroke = np.concatenate(([np.interp(start, t, values)], values[inside], [np.interp(end, t, values)]))
        swings.append(float(np.ptp(stroke)))
    return np.array(swings)


def speed_figures(
    samples: SpeedSamples, boundaries: np.ndarray, frequency: float, fin_length: float, weight: float,
    beta_limits: tuple[float, float],
) -> dict[str, float]:  # fmt: skip
    """The figures of one speed-trial point over the window of whole strokes ``boundaries``.

    * ``speed``: the horizontal distance over the window's strokes over its duration: each
      stroke's chord (positions interpolated at the boundaries), arc-corrected for the heading
      change over it as the settling test's stroke-mean speeds are (a turning case circles) [m/s];
    * ``mean_power``: time-mean of sum_i F_i d_i_dot over the window [W] (trapezoids);
    * ``cost_of_transport``: mean_power / (W speed) [-];
    * ``strouhal``: f A / speed with A the trailing edge's peak-to-peak excursion across the
      hull in the flapping law, fin_length (sin beta_max - sin beta_min) with ``beta_limits``
      = (beta_min, beta_max) of the law [m] (the sampled fin angle's, over the window, is
      ``trailing_edge_excursion_sampled``: the output samples miss the peaks by up to
      2 pi f / (2 output rate) in phase, so it reads up to about 1.5 % low at 3 Hz and 50 Hz);
    * ``heading_swing_deg``, ``pitch_swing_deg``: the mean over the window's strokes of the
      peak-to-peak heading and pitch within each stroke (the wobble).
    """
    t = samples.t
    start, end = float(boundaries[0]), float(boundaries[-1])
    chords = np.hypot(
        np.diff(np.interp(boundaries, t, samples.x)), np.diff(np.interp(boundaries, t, samples.y))
    )
    half = 0.5 * np.abs(np.diff(np.interp(boundaries, t, samples.psi)))
    arcs = np.where(half > 1e-9, chords * half / np.sin(np.maximum(half, 1e-9)), chords)
    speed = float(np.sum(arcs)) / (end - start)
    power = time_mean(t, samples.power, start, end)
    inside = (t >= start) & (t <= end)
    sine = np.sin(samples.beta[inside])
    excursion = fin_length * (math.sin(beta_limits[1]) - math.sin(beta_limits[0]))
    return {
        "speed": speed,
        "mean_power": power,
        "cost_of_transport": power / (weight * speed),
        "strouhal": frequency * excursion / speed,
        "trailing_edge_excursion": excursion,
        "trailing_edge_excursion_sampled": fin_length * float(np.max(sine) - np.min(sine)),
        "distance_per_beat": speed / frequency,
        "heading_swing_deg": math.degrees(float(np.mean(per_stroke_swing(t, samples.psi, boundaries)))),
        "pitch_swing_deg": math.degrees(float(np.mean(per_stroke_swing(t, samples.theta, boundaries)))),
    }
