"""Free-swimming calibration of the caudal fin (issue 7): the landscape and the shipped point.

The paper gives no fin load, only its outcome: Table 4's 19.24 m in about 36 s. A fin
calibrated towed, without recoil, passes every closed form and yet leaves the free vehicle
spinning: the fin's lateral reaction, which scales with its virtual mass m_v and the speed, is
what keeps a hull with a destabilising Munk moment on course. So the fin is calibrated here the
way the vehicle is used: free, sideways, with recoil, with the default limb controller (whose
feedforward carries the fin's load, so the fin follows its command).

* :func:`free_swim_metrics` measures one fin: full-range 2 Hz sideways flapping from rest for
  :data:`STRAIGHT_TIME` (cruise speed over the last half, whether it swims straight or circles
  and the circle's radius, heading wobble per stroke, tracking error, limb demand), then from
  that state half-span starboard flapping at 3.5 Hz for :data:`TURN_TIME` (steady yaw rate,
  turning radius and speed over the last half).
* :func:`fin_landscape` maps it over spans x fin lengths (the table of docs/calibration.md).
* :func:`calibrate_span` solves, at the vehicle's fin length, for the effective span s with
  beta_c = 1 (the slender-body value: the plate's virtual mass is (pi/4) rho s^2 per length)
  whose straight cruise is the target speed (Brent's method between two straight-swimming
  spans of the landscape).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from scipy.optimize import brentq

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.nomenclature import TARGET_CRUISE_SPEED
from bauv_cli.config.overrides import replaced
from bauv_cli.config.schema import Vehicle
from bauv_cli.config.settings import DEFAULT_DT, SimulationSettings
from bauv_cli.dynamics.plant import PlantModel, build_plant
from bauv_cli.propulsion.flapping import flapping_case
from bauv_cli.simulation.swim import build_swim_model, run_swim

#: Straight swim from rest, and the biased turn after it [s], for the paper's hull; metrics over
#: the last half. Every time, frequency and rate of the calibration is Froude-scaled by
#: sqrt(L / REFERENCE_LENGTH) for a hull of length L (:func:`swim_plan`).
STRAIGHT_TIME = 30.0
TURN_TIME = 20.0
#: Mean yaw rate below which a swim counts as straight [rad/s] (a circle of > 100 m at 1 m/s).
STRAIGHT_YAW_RATE = 0.01
#: The cruise command (full range) and the turn command (half span, starboard) [Hz].
CRUISE_FREQUENCY = 2.0
TURN_FREQUENCY = 3.5
#: Output rate of the calibration's runs [Hz] (scaled like a frequency).
OUTPUT_RATE = 50.0
#: The paper's hull length [m]: the reference of the Froude scaling.
REFERENCE_LENGTH = 0.6446
#: Spans and fin lengths of the paper's landscape [m]; for another hull the spans are these
#: times L / REFERENCE_LENGTH and the lengths the vehicle's own L_f and L_f -+ LENGTH_STEP L / L_ref.
LANDSCAPE_SPANS = (0.04, 0.05, 0.06, 0.07, 0.08, 0.10, 0.14)
LANDSCAPE_LENGTHS = (0.12, 0.14, 0.16)
LENGTH_STEP = 0.02
#: The shortest plate (length - root) the landscape flies, as a fraction of the hull length.
MIN_PLATE_FRACTION = 0.01
#: Relative tolerance of the solved span.
SPAN_RTOL = 1e-4


@dataclass(frozen=True)
class SwimPlan:
    """The calibration's runs for one hull, Froude-scaled from the paper's (:func:`swim_plan`)."""

    cruise_frequency: float
    turn_frequency: float
    straight_time: float
    turn_time: float
    dt: float
    output_rate: float
    straight_yaw_rate: float


def time_scale(vehicle: Vehicle) -> float:
    """sqrt(L / REFERENCE_LENGTH): how the calibration's times scale for this hull (1 for the paper's)."""
    return math.sqrt(vehicle.hull.l / REFERENCE_LENGTH)


def swim_plan(vehicle: Vehicle) -> SwimPlan:
    """The paper's runs Froude-scaled to the vehicle's hull.

    The step is never coarser than the default; the output interval is the scaled one rounded
    to a whole number of steps (exact for a hull no longer than the paper's).
    """
    tau = time_scale(vehicle)
    dt = DEFAULT_DT * min(1.0, tau)
    steps = max(1, round(tau / (OUTPUT_RATE * dt)))
    return SwimPlan(
        cruise_frequency=CRUISE_FREQUENCY / tau, turn_frequency=TURN_FREQUENCY / tau,
        straight_time=STRAIGHT_TIME * tau, turn_time=TURN_TIME * tau, dt=dt,
        output_rate=1.0 / (steps * dt), straight_yaw_rate=STRAIGHT_YAW_RATE / tau,
    )  # fmt: skip


def default_target_speed(vehicle: Vehicle) -> float:
    """The paper's cruise target Froude-scaled: 0.75 sqrt(L / 0.6446) m/s."""
    return TARGET_CRUISE_SPEED * time_scale(vehicle)


def landscape_spans(vehicle: Vehicle) -> tuple[float, ...]:
    """The landscape's spans: the paper's, relative to the hull length [m]."""
    ratio = vehicle.hull.l / REFERENCE_LENGTH
    return tuple(span * ratio for span in LANDSCAPE_SPANS)


def landscape_lengths(vehicle: Vehicle) -> tuple[float, ...]:
    """The landscape's fin lengths [m]: the vehicle's own, and one step of 0.02 L / L_ref either side.

    A length whose plate (length - ``fin.root``) would be shorter than
    :data:`MIN_PLATE_FRACTION` of the hull is left out; the vehicle's own length always stays.
    """
    own, root = vehicle.fin.length, vehicle.fin.root
    step = LENGTH_STEP * vehicle.hull.l / REFERENCE_LENGTH
    shortest = root + MIN_PLATE_FRACTION * vehicle.hull.l
    return tuple(sorted({own} | {length for length in (own - step, own + step) if length > shortest}))


@dataclass(frozen=True)
class AcceptanceLimits:
    """What a fin must do to qualify: swim straight and steer (non-dimensional limits).

    ``max_wobble_deg``: heading swing per stroke; ``max_tracking_deg``: peak |beta - beta_d|;
    ``max_turn_radius``: the steady radius under the turn command / hull length L;
    ``max_force_ratio``: peak limb force / the actuator's rated force.
    """

    max_wobble_deg: float = 5.0
    max_tracking_deg: float = 5.0
    max_turn_radius: float = 2.0
    max_force_ratio: float = 1.0


DEFAULT_LIMITS = AcceptanceLimits()


@dataclass(frozen=True)
class SwimMetrics:
    """What one fin does on the free vehicle (SI; angles in degrees where named ``_deg``).

    Attributes
    ----------
    span, length
        The fin's effective span s and length L_f [m].
    cruise_speed
        Mean horizontal speed over the last half of the straight swim [m/s].
    straight
        Whether the mean yaw rate stayed below :data:`STRAIGHT_YAW_RATE`.
    circle_radius
        cruise_speed / |mean yaw rate| [m] (inf when the yaw rate is zero).
    sideslip_deg
        Mean sideslip angle atan2(v, u) over the same window [deg] (crabbing).
    wobble_deg
        Heading swing within a stroke (peak to peak after removing the trend, mean) [deg].
    tracking_error_deg
        Peak |beta - beta_desired| over both phases [deg].
    turn_yaw_rate, turn_radius, turn_speed
        Steady yaw rate [rad/s], radius [m] and speed [m/s] under half-span 3.5 Hz flapping.
    peak_limb_force, peak_limb_speed
        Over both phases [N, m/s].
    """

    span: float
    length: float
    cruise_speed: float
    straight: bool
    circle_radius: float
    sideslip_deg: float
    wobble_deg: float
    tracking_error_deg: float
    turn_yaw_rate: float
    turn_radius: float
    turn_speed: float
    peak_limb_force: float
    peak_limb_speed: float

    def as_dict(self) -> dict[str, float | bool]:
        """Plain mapping (inf radii as None) for result files."""
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in asdict(self).items()
        }


def with_fin(vehicle: Vehicle, **fields: float) -> Vehicle:
    """The vehicle with some fin fields replaced, the whole vehicle re-validated (:func:`replaced`)."""
    return replaced(vehicle, {f"fin.{name}": value for name, value in fields.items()})


def _window_stats(time: np.ndarray, states: np.ndarray, t_from: float) -> tuple[float, float, float]:
    keep = time >= t_from
    t, x, y = time[keep], states[keep, 0], states[keep, 1]
    speed = float(np.mean(np.hypot(np.gradient(x, t), np.gradient(y, t))))
    psi = np.unwrap(states[keep, 5])
    yaw_rate = float((psi[-1] - psi[0]) / (t[-1] - t[0]))
    sideslip = float(np.degrees(np.mean(np.arctan2(states[keep, 7], states[keep, 6]))))
    return speed, yaw_rate, sideslip


def stroke_wobble(time: np.ndarray, psi: np.ndarray, t_from: float, frequency: float) -> float:
    """Mean peak-to-peak heading swing within a stroke after removing the trend [deg]."""
    keep = time >= t_from
    t, heading = time[keep], np.unwrap(psi[keep])
    period, swings = 1.0 / frequency, []
    for k in range(int((t[-1] - t[0]) / period)):
        inside = (t >= t[0] + k * period) & (t < t[0] + (k + 1) * period)
        if np.count_nonzero(inside) < 3:
            continue
        trend = np.polyval(np.polyfit(t[inside], heading[inside], 1), t[inside])
        swings.append(float(np.ptp(heading[inside] - trend)))
    return math.degrees(float(np.mean(swings))) if swings else 0.0


def free_swim_metrics(
    vehicle: Vehicle, dt: float | None = None, *, plant: PlantModel | None = None
) -> SwimMetrics:
    """Straight swim from rest, then a biased turn, of the vehicle's fin (see module doc).

    The runs are the paper's Froude-scaled to the hull (:func:`swim_plan`); ``dt`` replaces
    the plan's step. ``plant``: the vehicle's plant if the caller has it already; the plant
    does not depend on the caudal fin, so every fin of a landscape shares the one of the base
    vehicle.
    """
    plan = swim_plan(vehicle)
    step = plan.dt if dt is None else dt
    model = build_swim_model(vehicle, plant=plant)
    straight = run_swim(
        model, (0.0,) * 6, (0.0,) * 6, [(0.0, flapping_case("sideways", "full", plan.cruise_frequency))],
        SimulationSettings(dt=step, output_rate=plan.output_rate, duration=plan.straight_time),
    )  # fmt: skip
    end = straight.final_state
    turn = run_swim(
        model, end[:6], end[6:12], [(0.0, flapping_case("sideways", "starboard", plan.turn_frequency))],
        SimulationSettings(dt=step, output_rate=plan.output_rate, duration=plan.turn_time),
    )  # fmt: skip
    speed, yaw_rate, sideslip = _window_stats(straight.time, straight.states, plan.straight_time / 2)
    turn_speed, turn_rate, _ = _window_stats(turn.time, turn.states, plan.turn_time / 2)

    def peak(name: str) -> float:
        columns = [f"{name}{i}" for i in (1, 2, 3)]
        return max(float(np.max(np.abs(r.output(c)))) for r in (straight, turn) for c in columns)

    error = max(float(np.max(np.abs(r.output("beta") - r.output("beta_desired")))) for r in (straight, turn))
    wobble = stroke_wobble(
        straight.time, straight.state("psi"), plan.straight_time / 2, plan.cruise_frequency
    )
    return SwimMetrics(
        span=vehicle.fin_span, length=vehicle.fin.length, cruise_speed=speed,
        straight=abs(yaw_rate) < plan.straight_yaw_rate,
        circle_radius=speed / abs(yaw_rate) if yaw_rate else math.inf, sideslip_deg=sideslip,
        wobble_deg=wobble, tracking_error_deg=math.degrees(error), turn_yaw_rate=turn_rate,
        turn_radius=turn_speed / abs(turn_rate) if turn_rate else math.inf,
        turn_speed=turn_speed, peak_limb_force=peak("F_"), peak_limb_speed=peak("d_dot_"),
    )  # fmt: skip


def rejection_reasons(
    metrics: SwimMetrics, vehicle: Vehicle, limits: AcceptanceLimits = DEFAULT_LIMITS
) -> tuple[str, ...]:
    """Why a fin does not qualify (empty: it swims straight and steers within ``limits``)."""
    m, length = metrics, vehicle.hull.l
    if math.isnan(m.cruise_speed):
        return ("the run diverged",)
    reasons = []
    if not m.straight:
        reasons.append(f"circles (R = {m.circle_radius / length:.3g} L)")
    if m.wobble_deg > limits.max_wobble_deg:
        reasons.append(f"wobbles {m.wobble_deg:.2f}° per stroke (limit {limits.max_wobble_deg:g}°)")
    if m.tracking_error_deg > limits.max_tracking_deg:
        reasons.append(f"tracks within {m.tracking_error_deg:.2f}° (limit {limits.max_tracking_deg:g}°)")
    if not m.turn_yaw_rate > 0.0:
        reasons.append("does not turn to starboard under the turn command")
    elif m.turn_radius / length > limits.max_turn_radius:
        reasons.append(f"turns wide (R = {m.turn_radius / length:.2f} L, limit {limits.max_turn_radius:g} L)")
    ratio = m.peak_limb_force / vehicle.actuator.max_force
    if ratio > limits.max_force_ratio:
        reasons.append(f"limb force {ratio:.2f}x the rating (limit {limits.max_force_ratio:g}x)")
    return tuple(reasons)


def fin_landscape(
    vehicle: Vehicle,
    spans: Sequence[float] | None = None,
    lengths: Sequence[float] | None = None,
    progress: Callable[[int, int], None] | None = None,
    *,
    plant: PlantModel | None = None,
) -> tuple[SwimMetrics, ...]:
    """:func:`free_swim_metrics` over spans x fin lengths (beta_c and the rest of the fin kept).

    ``spans`` and ``lengths`` default to the landscape sized to the vehicle
    (:func:`landscape_spans`, :func:`landscape_lengths`). The fins share one plant (``plant``,
    else the vehicle's, built once): only the fin changes.
    """
    spans = landscape_spans(vehicle) if spans is None else spans
    lengths = landscape_lengths(vehicle) if lengths is None else lengths
    if plant is None:
        plant = build_plant(vehicle)
    rows, total = [], len(spans) * len(lengths)
    for length in lengths:
        for span in spans:
            try:
                rows.append(free_swim_metrics(with_fin(vehicle, span=span, length=length), plant=plant))
            except SimulationError:
                rows.append(_failed(span, length))
            if progress is not None:
                progress(len(rows), total)
    return tuple(rows)


def _failed(span: float, length: float) -> SwimMetrics:
    nan = math.nan
    return SwimMetrics(span, length, nan, False, nan, nan, nan, nan, nan, nan, nan, nan, nan)


@dataclass(frozen=True)
class SpanCalibration:
    """The calibrated span and the fin it gives."""

    target_speed: float
    span: float
    metrics: SwimMetrics


def calibrate_span(
    vehicle: Vehicle,
    landscape: Sequence[SwimMetrics],
    target_speed: float | None = None,
    *,
    plant: PlantModel | None = None,
    limits: AcceptanceLimits = DEFAULT_LIMITS,
) -> SpanCalibration:
    """The smallest span at the vehicle's fin length that qualifies and cruises at ``target_speed``.

    The bracket is the first (smallest) pair of neighbouring spans of the landscape at that
    length, both qualifying (:func:`rejection_reasons` empty) whose cruise speeds enclose the target;
    cruise speed is not monotonic in span, so the smallest such pair is taken. The solved fin
    must qualify too. ``target_speed`` defaults to :func:`default_target_speed`. Every span
    tried shares one plant (``plant``, else the vehicle's, built once).

    Raises
    ------
    SimulationError
        When no such pair exists, or the solved fin does not qualify (with the reasons).
    """
    target = default_target_speed(vehicle) if target_speed is None else target_speed
    length = vehicle.fin.length
    row = sorted((m for m in landscape if math.isclose(m.length, length)), key=lambda m: m.span)
    qualifies = {id(m): not rejection_reasons(m, vehicle, limits) for m in row}
    for low, high in itertools.pairwise(row):
        both = qualifies[id(low)] and qualifies[id(high)]
        if both and (low.cruise_speed - target) * (high.cruise_speed - target) <= 0.0:
            break
    else:
        speeds = ", ".join(f"s = {m.span:.4g} m: {m.cruise_speed:.3f} m/s" for m in row if qualifies[id(m)])
        raise SimulationError(
            f"calibration: no two neighbouring qualifying spans at L_f = {length:g} m enclose the "
            f"cruise {target:g} m/s (qualifying: {speeds or 'none swims straight and steers'})"
        )

    if plant is None:
        plant = build_plant(vehicle)

    def residual(span: float) -> float:
        return free_swim_metrics(with_fin(vehicle, span=span), plant=plant).cruise_speed - target

    span = float(brentq(residual, low.span, high.span, rtol=SPAN_RTOL))
    metrics = free_swim_metrics(with_fin(vehicle, span=span), plant=plant)
    reasons = rejection_reasons(metrics, vehicle, limits)
    if reasons:
        raise SimulationError(
            f"calibration: the span {span:.4g} m that cruises at {target:g} m/s does not qualify: "
            + "; ".join(reasons)
        )
    return SpanCalibration(target, span, metrics)
