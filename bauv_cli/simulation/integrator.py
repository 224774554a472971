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
from bauv_cli.config.nomenclature import SWIM_OUTPUT_NAMES
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.kinematics import PitchSingularityError
from bauv_cli.dynamics.plant import VEHICLE_STATE_NAMES
from bauv_cli.simulation.compiled import (
    WATCH_KINDS,
    WATCH_ROWS,
    WATCH_SIZE,
    CompiledSwim,
    finite_bounds,
    first_step_at,
    state_error,
    step_end,
)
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

#: A check of every step's end state beyond its bounds, (t [s], x) -> None; raises
#: SimulationError (the compiled kernels make the same check themselves).
StateCheck = Callable[[float, np.ndarray], None]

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
        if not math.isfinite(value) or abs(value) > bounds[index]:
            return state_error(t, names[index], value, float(bounds[index]))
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
    rhs: Rhs | None,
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
    compiled: CompiledSwim | None = None,
    state_check: StateCheck | None = None,
) -> SimulationResult:
    """Integrate ``rhs`` from ``x0`` over ``settings.duration`` with fixed RK4 steps.

    Parameters
    ----------
    rhs
        dx/dt = rhs(t, x, params) (unused with ``compiled``).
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
        Algebraic outputs evaluated at every sample, named by ``output_names`` (with
        ``compiled``: its own outputs, SWIM_OUTPUT_NAMES).
    progress
        Called with the simulated time [s] after output samples (e.g. a progress bar); it
        must not change anything.
    compiled
        Take the steps in compiled code (:mod:`bauv_cli.simulation.compiled`): every step
        on which no event can fire runs inside the kernel, the others here, so the result
        is the reference loop's step for step.
    state_check
        Called with every step's end (t, x) on the reference path, after the bounds (the
        compiled kernels check the same themselves, ``CompiledSwim.min_fraction``).

    Raises
    ------
    SimulationError
        When the state becomes non-finite or leaves its bounds, at the pitch singularity, or
        when the right-hand side raises it; the message names the time.
    ValueError
        On inconsistent arguments (sizes, names).
    """
    run = _Run(x0, settings, params, t_start, state_names, state_bounds, compiled)
    run.state_check = state_check
    run.events(periodic_events, state_events, timed_events)
    run.output_function(compiled.outputs if compiled is not None else outputs, output_names)
    return run.execute(rhs, progress)


class _Run:
    """The integrator's loop state for one call of :func:`simulate` (not shared)."""

    def __init__(
        self, x0: Sequence[float] | np.ndarray, settings: SimulationSettings, params: Any,
        t_start: float, state_names: Sequence[str] | None,
        state_bounds: Sequence[float] | np.ndarray | None, compiled: CompiledSwim | None,
    ) -> None:  # fmt: skip
        x = np.array(x0, dtype=float)
        if x.ndim != 1 or x.size == 0:
            raise ValueError("x0 must be a non-empty 1-D state vector")
        if compiled is not None and x.size != compiled.n_states:
            raise ValueError(f"x0 has {x.size} states, the compiled model {compiled.n_states}")
        self.x, self.n_x, self.p, self.t_start = x, x.size, params, t_start
        self.names = _state_names(state_names, self.n_x)
        self.bounds = _state_bounds(state_bounds, settings, self.n_x)
        self.check_bounds = finite_bounds(self.bounds)
        if not np.all(np.abs(x) <= self.check_bounds):
            raise _bound_violation(t_start, x, self.bounds, self.names)
        self.compiled = compiled
        self.dt = dt = settings.dt
        self.duration = settings.duration
        self.n_full = math.floor(settings.duration / dt + TIME_TOLERANCE)
        self.remainder = settings.duration - self.n_full * dt
        self.n_steps = self.n_full + (1 if self.remainder > TIME_TOLERANCE * dt else 0)
        self.every = settings.output_every
        capacity = self.n_steps // self.every + 2
        self.times = np.empty(capacity)
        self.samples = np.empty((capacity, self.n_x))
        self.log: list[EventRecord] = []
        self.count = 0
        self.terminal_name = ""
        self.max_chunk = max(self.every, round(1.0 / dt))

    # -- set-up -----------------------------------------------------------------------------
    def events(
        self, periodic: Sequence[PeriodicEvent], state: Sequence[StateEvent], timed: Sequence[TimedEvent]
    ) -> None:
        self.periodic = tuple(periodic)
        self.next_periodic = [self.t_start + event.offset for event in self.periodic]
        self.state_events = tuple(state)
        self.timed = sorted(timed, key=lambda event: event.time)
        self.next_timed = 0
        self.watched = [i for i, event in enumerate(self.state_events) if event.target is not None]
        self.opaque = any(e.due is None and e.target is None for e in self.state_events)

    def output_function(self, outputs: OutputFunction | None, names: Sequence[str]) -> None:
        self.outputs = outputs
        self.output_names = tuple(names) if self.compiled is None else SWIM_OUTPUT_NAMES
        self.sampled_outputs = np.empty((self.times.size, len(self.output_names)))

    def sample(self, t: float) -> None:
        index = self.count
        self.times[index] = t
        self.samples[index] = self.x
        if self.outputs is not None:
            values = np.asarray(self.outputs(t, self.x, self.p), dtype=float)
            if values.shape != (len(self.output_names),):
                raise ValueError(
                    f"outputs returned {values.shape[0] if values.ndim else 0} values for "
                    f"{len(self.output_names)} output names"
                )
            self.sampled_outputs[index] = values
        self.count += 1

    # -- events -----------------------------------------------------------------------------
    def apply(self, outcome: EventOutcome | None) -> tuple[bool, dict]:
        if outcome is None:
            return False, {}
        if outcome.state is not None:
            new_state = np.array(outcome.state, dtype=float)
            if new_state.shape != self.x.shape:
                raise ValueError("an event returned a state of the wrong size")
            self.x = new_state
        if outcome.params is not UNCHANGED:
            self.p = outcome.params
        return outcome.terminal, dict(outcome.info)

    def fire(self, name: str, kind: str, action: Any, t_now: float) -> bool:
        """Apply one periodic or timed event at the step end ``t_now`` and log it."""
        record_state = self.x.copy()
        try:
            outcome = action(t_now, self.x, self.p)
        except SimulationError as exc:
            raise _with_time(exc, t_now) from None
        terminal, info = self.apply(outcome)
        self.log.append(EventRecord(name, kind, t_now, t_now, record_state, terminal, info))
        return terminal

    def stop(self, name: str) -> None:
        if name and not self.terminal_name:
            self.terminal_name = name

    def run_periodic(self, t_now: float) -> bool:
        fired = False
        for index, event in enumerate(self.periodic):
            if t_now >= self.next_periodic[index] - TIME_TOLERANCE * self.dt:
                fired = True
                if self.fire(event.name, "periodic", event.action, t_now):
                    self.stop(event.name)
                # next firing: the first multiple of the period after now
                k = math.floor((t_now - self.t_start - event.offset) / event.period + TIME_TOLERANCE)
                self.next_periodic[index] = self.t_start + event.offset + (k + 1) * event.period
        return fired

    def run_timed(self, t_now: float) -> bool:
        fired = False
        while self.next_timed < len(self.timed) and t_now >= self.timed[self.next_timed].time:
            event = self.timed[self.next_timed]
            self.next_timed += 1
            fired = True
            if self.fire(event.name, "timed", event.action, t_now):
                self.stop(event.name)
        return fired

    def run_state_events(self, t: float, t_end: float, h: float, x_previous: np.ndarray) -> bool:
        changed = False
        for index, event in enumerate(self.state_events):
            g_now = event.function(t_end, self.x, self.p)
            before = self.g_previous[index]
            if event.crossed(before, g_now):
                if event.locate:
                    fraction = event.fraction(before, g_now)
                    t_cross = t + fraction * h
                    x_cross = x_previous + fraction * (self.x - x_previous)
                else:
                    t_cross, x_cross = t_end, self.x.copy()
                outcome = None
                if event.action is not None:
                    try:
                        outcome = event.action(t_end, self.x, self.p)
                    except SimulationError as exc:
                        raise _with_time(exc, t_end) from None
                terminal, info = self.apply(outcome)
                terminal = terminal or event.terminal
                self.log.append(EventRecord(event.name, "state", t_end, t_cross, x_cross, terminal, info))
                changed = True
                if terminal:
                    self.stop(event.name)
            self.g_previous[index] = g_now
        return changed

    def arm(self, t: float, x: np.ndarray) -> None:
        self.g_previous = [event.function(t, x, self.p) for event in self.state_events]

    # -- steps ------------------------------------------------------------------------------
    def step_end(self, step: int) -> float:
        return step_end(self.t_start, step, self.dt, self.n_full, self.duration)

    def chunk_end(self, step: int) -> int:
        """The last step of the chunk from ``step``: before it no event can fire."""
        if self.opaque or len(self.watched) > WATCH_ROWS:
            return step
        last = min(self.n_steps - 1, step + self.max_chunk - 1)

        def at(due: float) -> int:
            return first_step_at(due, step, self.n_steps, self.t_start, self.dt, self.n_full, self.duration)

        if self.next_timed < len(self.timed):
            last = min(last, at(self.timed[self.next_timed].time))
        for due in self.next_periodic:
            last = min(last, at(due - TIME_TOLERANCE * self.dt))
        for index, event in enumerate(self.state_events):
            if event.due is not None and self.g_previous[index] < 0.0:
                last = min(last, at(event.due(self.p)))
        return last

    def compiled_chunk(self, step: int, clock: np.ndarray, watch: np.ndarray) -> tuple[int, np.ndarray]:
        """Advance through the chunk from ``step``; returns its last step and x before it."""
        last = self.chunk_end(step)
        clock[2], clock[3] = step, last - step + 1
        watch[:, 0] = 0.0
        for row, index in enumerate(self.watched):
            event = self.state_events[index]
            aim = event.target(self.p)
            if aim is not None:
                watch[row, 0], watch[row, 5] = WATCH_KINDS[event.at_minimum], self.g_previous[index]
                watch[row, 1:5] = aim
        x_previous = np.empty(self.n_x)
        self.x = self.x.copy()  # events may hold the previous array
        done, self.count = self.compiled.advance(
            self.x, x_previous, self.p, clock, watch, self.check_bounds, self.names,
            (self.times, self.samples, self.sampled_outputs), self.count,
        )  # fmt: skip
        last = step + done - 1
        if done > 1:  # the chunk's inner steps: no event fired, g as after step last - 1
            self.arm(self.t_start + last * self.dt, x_previous)
        return last, x_previous

    def execute(self, rhs: Rhs | None, progress: Callable[[float], None] | None) -> SimulationResult:
        t = self.t_start
        self.run_periodic(t)
        self.arm(t, self.x)
        self.sample(t)
        steps_taken = step = 0
        clock = np.array([self.t_start, self.dt, 0, 0, self.n_full, self.remainder, self.duration,
                          self.n_steps, self.every], dtype=float)  # fmt: skip
        watch = np.zeros((WATCH_ROWS, WATCH_SIZE))
        while step < self.n_steps and not self.terminal_name:
            count_before = self.count
            if self.compiled is None:
                last, x_previous = step, self.x
                self.x = _safe_step(rhs, t, self.x, self.dt if step < self.n_full else self.remainder, self.p)
                if not np.all(np.abs(self.x) <= self.check_bounds):
                    raise _bound_violation(self.step_end(step), self.x, self.bounds, self.names)
                if self.state_check is not None:
                    self.state_check(self.step_end(step), self.x)
            else:
                last, x_previous = self.compiled_chunk(step, clock, watch)
            steps_taken += last - step + 1
            t = self.t_start + last * self.dt if last > 0 else self.t_start
            h = self.dt if last < self.n_full else self.remainder
            t_end = self.step_end(last)
            changed = self.run_timed(t_end)
            changed = self.run_state_events(t, t_end, h, x_previous) or changed
            t = t_end
            fired = self.run_periodic(t)
            if changed or fired:
                # parameters or state may have changed: re-arm the state events at this point
                self.arm(t, self.x)
            if (last + 1) % self.every == 0 or last + 1 == self.n_steps or self.terminal_name:
                self.sample(t)
            if progress is not None and self.count > count_before:
                progress(t)
            step = last + 1
        count = self.count
        return SimulationResult(
            time=self.times[:count].copy(),
            states=self.samples[:count].copy(),
            state_names=self.names,
            outputs=self.sampled_outputs[:count].copy(),
            output_names=self.output_names,
            events=tuple(self.log),
            params=self.p,
            stop_reason=f"event {self.terminal_name}" if self.terminal_name else "duration",
            dt=self.dt,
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
