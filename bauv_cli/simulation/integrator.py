"""Deterministic fixed-step RK4 over a state vector of any size, with event hooks.

The state is a flat float array: the 12 vehicle states of
:data:`bauv_cli.dynamics.plant.VEHICLE_STATE_NAMES` first, then whatever the caller appends
(limb lengths and rates, ...). The right-hand side is ``rhs(t, x, params) -> dx/dt`` where
``params`` is the run's discrete parameter, changed only by events
(:mod:`bauv_cli.simulation.events`). Nothing global is read or written: a run is a pure
function of (rhs, x0, settings, params, events).

Per step: four RK4 stages; then the state is checked (finite and inside its sane bounds, else
:class:`SimulationError` naming time, state and value); then state events, then periodic
events, then the output sample (every ``settings.output_every`` steps and at the end).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.kinematics import PitchSingularityError
from bauv_cli.dynamics.plant import VEHICLE_STATE_NAMES
from bauv_cli.simulation.events import (
    UNCHANGED,
    EventOutcome,
    EventRecord,
    PeriodicEvent,
    StateEvent,
    TimedEvent,
)
from bauv_cli.simulation.results import SimulationResult

#: Right-hand side of the ODE: (t [s], x, params) -> dx/dt.
Rhs = Callable[[float, np.ndarray, Any], np.ndarray]

#: Algebraic outputs sampled with the state: (t [s], x, params) -> values.
OutputFunction = Callable[[float, np.ndarray, Any], Sequence[float] | np.ndarray]

#: Fraction of a step under which two times are taken as equal (event times, the last step).
TIME_TOLERANCE = 1e-9


def vehicle_state_bounds(settings: SimulationSettings) -> np.ndarray:
    """Sane bounds of |state| for the 12 vehicle states (12,) [m, rad, m/s, rad/s].

    Positions: ``max_distance``; roll and yaw: unbounded (only finiteness is checked; pitch
    is bounded by the J2 singularity check); body velocities ``max_speed``; body rates
    ``max_rate``.
    """
    d, s, w = settings.max_distance, settings.max_speed, settings.max_rate
    return np.array([d, d, d, np.inf, np.inf, np.inf, s, s, s, w, w, w])


def rk4_step(rhs: Rhs, t: float, x: np.ndarray, h: float, params: Any) -> np.ndarray:
    """One classical Runge-Kutta step of size ``h`` [s] from (t, x); returns the new state."""
    half = 0.5 * h
    k1 = rhs(t, x, params)
    k2 = rhs(t + half, x + half * k1, params)
    k3 = rhs(t + half, x + half * k2, params)
    k4 = rhs(t + h, x + h * k3, params)
    return x + (h / 6.0) * (k1 + k4 + 2.0 * (k2 + k3))


def _bound_violation(t: float, x: np.ndarray, bounds: np.ndarray, names: Sequence[str]) -> SimulationError:
    for index, value in enumerate(x.tolist()):
        name = names[index]
        if not math.isfinite(value):
            return SimulationError(f"t = {t:.4f} s: state {name!r} = {value} is not finite")
        if abs(value) > bounds[index]:
            return SimulationError(
                f"t = {t:.4f} s: state {name!r} = {value:.6g} leaves its sane bound "
                f"|{name}| <= {bounds[index]:g}"
            )
    return SimulationError(f"t = {t:.4f} s: the state left its sane bounds")  # pragma: no cover


def _with_time(exc: Exception, t: float) -> SimulationError:
    if isinstance(exc, PitchSingularityError):
        return exc.at_time(t)
    return SimulationError(f"t = {t:.4f} s: {exc}")


def _safe_step(rhs: Rhs, t: float, x: np.ndarray, h: float, params: Any) -> np.ndarray:
    try:
        # overflow and invalid values become inf/NaN, which the bound check after the step
        # reports with time, state and value (instead of a RuntimeWarning)
        with np.errstate(over="ignore", invalid="ignore"):
            return rk4_step(rhs, t, x, h, params)
    except PitchSingularityError as exc:
        if exc.time is not None:
            raise
        raise exc.at_time(t) from None
    except (ArithmeticError, SimulationError) as exc:
        # OverflowError, ZeroDivisionError, FloatingPointError from float maths
        raise _with_time(exc, t) from None


def simulate(
    rhs: Rhs,
    x0: Sequence[float] | np.ndarray,
    settings: SimulationSettings,
    *,
    params: Any = None,
    t_start: float = 0.0,
    state_names: Sequence[str] | None = None,
    state_bounds: Sequence[float] | np.ndarray | None = None,
    periodic_events: Sequence[PeriodicEvent] = (),
    state_events: Sequence[StateEvent] = (),
    timed_events: Sequence[TimedEvent] = (),
    outputs: OutputFunction | None = None,
    output_names: Sequence[str] = (),
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Integrate ``rhs`` from ``x0`` over ``settings.duration`` with fixed RK4 steps.

    Parameters
    ----------
    rhs
        dx/dt = rhs(t, x, params).
    x0
        Initial state (n_x,).
    settings
        Step ``dt``, ``output_rate`` and ``duration``. The last step is shortened when the
        duration is not a whole number of steps.
    params
        Initial discrete parameters (changed only by events).
    t_start
        Initial time [s].
    state_names
        Names of the states (for messages and the result); default: the 12 vehicle states
        followed by ``s12, s13, ...`` (``s0, s1, ...`` for fewer than 12 states).
    state_bounds
        Sane bounds of |x_i| (n_x,); ``inf`` checks finiteness only. Default: the vehicle
        bounds of :func:`vehicle_state_bounds` for the first 12 states (when there are at
        least 12), ``inf`` elsewhere.
    periodic_events, state_events, timed_events
        Event hooks (:mod:`bauv_cli.simulation.events`); timed events fire, in time order,
        before the state events of the same step.
    outputs
        Algebraic outputs evaluated at every sample, named by ``output_names``.
    progress
        Called with the simulated time [s] at every output sample (e.g. a progress bar);
        it must not change anything.

    Raises
    ------
    SimulationError
        When the state becomes non-finite or leaves its bounds, at the pitch singularity, or
        when the right-hand side raises it; the message names the time.
    ValueError
        On inconsistent arguments (sizes, names).
    """
    x = np.array(x0, dtype=float)
    if x.ndim != 1 or x.size == 0:
        raise ValueError("x0 must be a non-empty 1-D state vector")
    n_x = x.size
    names = _state_names(state_names, n_x)
    bounds = _state_bounds(state_bounds, settings, n_x)
    check_bounds = np.where(np.isfinite(bounds), bounds, np.finfo(float).max)
    if not np.all(np.abs(x) <= check_bounds):
        raise _bound_violation(t_start, x, bounds, names)
    output_names = tuple(output_names)

    dt = settings.dt
    n_full = math.floor(settings.duration / dt + TIME_TOLERANCE)
    remainder = settings.duration - n_full * dt
    n_steps = n_full + (1 if remainder > TIME_TOLERANCE * dt else 0)
    every = settings.output_every
    capacity = n_steps // every + 2
    times = np.empty(capacity)
    samples = np.empty((capacity, n_x))
    sampled_outputs = np.empty((capacity, len(output_names)))
    log: list[EventRecord] = []

    def sample(index: int, t: float, state: np.ndarray, p: Any) -> None:
        times[index] = t
        samples[index] = state
        if outputs is not None:
            values = np.asarray(outputs(t, state, p), dtype=float)
            if values.shape != (len(output_names),):
                raise ValueError(
                    f"outputs returned {values.shape[0] if values.ndim else 0} values for "
                    f"{len(output_names)} output names"
                )
            sampled_outputs[index] = values

    next_periodic = [t_start + event.offset for event in periodic_events]
    t = t_start
    terminal_name = ""

    def apply(outcome: EventOutcome | None, state: np.ndarray, p: Any) -> tuple:
        if outcome is None:
            return state, p, False, {}
        if outcome.state is not None:
            new_state = np.array(outcome.state, dtype=float)
            if new_state.shape != state.shape:
                raise ValueError("an event returned a state of the wrong size")
            state = new_state
        if outcome.params is not UNCHANGED:
            p = outcome.params
        return state, p, outcome.terminal, dict(outcome.info)

    def fire(name: str, kind: str, action: Any, t_now: float, state: np.ndarray, p: Any) -> tuple:
        """Apply one periodic or timed event at the step end ``t_now`` and log it."""
        record_state = state.copy()
        try:
            outcome = action(t_now, state, p)
        except SimulationError as exc:
            raise _with_time(exc, t_now) from None
        state, p, terminal, info = apply(outcome, state, p)
        log.append(EventRecord(name, kind, t_now, t_now, record_state, terminal, info))
        return state, p, terminal

    def run_periodic(t_now: float, state: np.ndarray, p: Any) -> tuple:
        stop, fired = "", False
        for index, event in enumerate(periodic_events):
            if t_now >= next_periodic[index] - TIME_TOLERANCE * dt:
                fired = True
                state, p, terminal = fire(event.name, "periodic", event.action, t_now, state, p)
                # next firing: the first multiple of the period after now
                k = math.floor((t_now - t_start - event.offset) / event.period + TIME_TOLERANCE)
                next_periodic[index] = t_start + event.offset + (k + 1) * event.period
                if terminal and not stop:
                    stop = event.name
        return state, p, stop, fired

    timed = sorted(timed_events, key=lambda event: event.time)
    next_timed = 0

    def run_timed(t_now: float, state: np.ndarray, p: Any) -> tuple:
        nonlocal next_timed
        stop, fired = "", False
        while next_timed < len(timed) and t_now >= timed[next_timed].time:
            event = timed[next_timed]
            next_timed += 1
            fired = True
            state, p, terminal = fire(event.name, "timed", event.action, t_now, state, p)
            if terminal and not stop:
                stop = event.name
        return state, p, stop, fired

    p = params
    x, p, terminal_name, _ = run_periodic(t, x, p)
    g_previous = [event.function(t, x, p) for event in state_events]
    count = 0
    sample(count, t, x, p)
    count += 1
    steps_taken = 0
    for step in range(n_steps):
        if terminal_name:
            break
        h = dt if step < n_full else remainder
        t_end = t_start + (step + 1) * dt if step < n_full else t_start + settings.duration
        x_previous = x
        x = _safe_step(rhs, t, x, h, p)
        steps_taken += 1
        if not np.all(np.abs(x) <= check_bounds):
            raise _bound_violation(t_end, x, bounds, names)
        x, p, stop, changed = run_timed(t_end, x, p)
        if stop and not terminal_name:
            terminal_name = stop
        for index, event in enumerate(state_events):
            g_now = event.function(t_end, x, p)
            if event.crossed(g_previous[index], g_now):
                if event.locate:
                    fraction = g_previous[index] / (g_previous[index] - g_now)
                    t_cross = t + fraction * h
                    x_cross = x_previous + fraction * (x - x_previous)
                else:
                    t_cross, x_cross = t_end, x.copy()
                outcome = None
                if event.action is not None:
                    try:
                        outcome = event.action(t_end, x, p)
                    except SimulationError as exc:
                        raise _with_time(exc, t_end) from None
                x, p, terminal, info = apply(outcome, x, p)
                terminal = terminal or event.terminal
                log.append(EventRecord(event.name, "state", t_end, t_cross, x_cross, terminal, info))
                changed = True
                if terminal and not terminal_name:
                    terminal_name = event.name
            g_previous[index] = g_now
        t = t_end
        x, p, stop, fired = run_periodic(t, x, p)
        if stop and not terminal_name:
            terminal_name = stop
        if changed or fired:
            # parameters or state may have changed: re-arm the state events at this point
            g_previous = [event.function(t, x, p) for event in state_events]
        if (step + 1) % every == 0 or step + 1 == n_steps or terminal_name:
            sample(count, t, x, p)
            count += 1
            if progress is not None:
                progress(t)
    return SimulationResult(
        time=times[:count].copy(),
        states=samples[:count].copy(),
        state_names=names,
        outputs=sampled_outputs[:count].copy(),
        output_names=output_names,
        events=tuple(log),
        params=p,
        stop_reason=f"event {terminal_name}" if terminal_name else "duration",
        dt=dt,
        steps=steps_taken,
    )


def _state_names(state_names: Sequence[str] | None, n_x: int) -> tuple[str, ...]:
    if state_names is None:
        base = VEHICLE_STATE_NAMES if n_x >= len(VEHICLE_STATE_NAMES) else ()
        return (*base, *(f"s{i}" for i in range(len(base), n_x)))
    names = tuple(state_names)
    if len(names) != n_x:
        raise ValueError(f"{len(names)} state names for {n_x} states")
    return names


def _state_bounds(
    state_bounds: Sequence[float] | np.ndarray | None, settings: SimulationSettings, n_x: int
) -> np.ndarray:
    if state_bounds is None:
        bounds = np.full(n_x, np.inf)
        if n_x >= len(VEHICLE_STATE_NAMES):
            bounds[: len(VEHICLE_STATE_NAMES)] = vehicle_state_bounds(settings)
        return bounds
    bounds = np.array(state_bounds, dtype=float)
    if bounds.shape != (n_x,):
        raise ValueError(f"state_bounds has shape {bounds.shape}, expected ({n_x},)")
    if np.any(np.isnan(bounds)) or np.any(bounds <= 0.0):
        raise ValueError("state_bounds must be positive (inf for unbounded)")
    return bounds
