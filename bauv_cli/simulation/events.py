"""Event hooks of the fixed-step integrator.

A run carries, beside the continuous state x, a *discrete parameter* ``params`` (any object,
preferably a frozen dataclass: the fin schedule, the guidance state, the current waypoint).
The right-hand side reads it, and only events change it, so a run stays a pure function of
its inputs. Two kinds of events, both evaluated at step ends (never inside an RK4 step):

* :class:`PeriodicEvent`: fires at t_start + offset + k * period (at the first step end
  within 1e-9 dt of that time), e.g. a guidance update every 2 s.
* :class:`TimedEvent`: fires once, at the first step end at or after its time (a schedule
  entry); only the next pending one is compared with the clock.
* :class:`StateEvent`: fires when its function g(t, x, params) changes sign over a step in
  the chosen direction, e.g. g = distance to the waypoint - radius (direction -1). With
  ``locate`` the crossing time is estimated by linear interpolation of g over the step, and the
  state at that time by linear interpolation of x (both O(dt^2)); the action itself is
  applied at the step end. A *closest-approach* event (:meth:`StateEvent.closest`) fires instead at
  the first step end at which its g (a distance) has grown since the step end before; it is
  located at that earlier step end, the smallest g at step resolution.

An action returns an :class:`EventOutcome` (or ``None`` for "nothing to change"): a new
``params``, a new state (a reset), and/or ``terminal=True`` to end the run after this step.
Every firing is logged as an :class:`EventRecord`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bauv_cli.simulation.waypoints import distance_from_state


class _Unchanged:
    """Marker: the event leaves ``params`` as it is."""

    def __repr__(self) -> str:
        return "UNCHANGED"


#: Default of :attr:`EventOutcome.params`: keep the current parameters.
UNCHANGED: Any = _Unchanged()


@dataclass(frozen=True)
class EventOutcome:
    """What an event action asks the integrator to do.

    Attributes
    ----------
    params
        The new discrete parameters, or :data:`UNCHANGED`.
    state
        A new continuous state (same size), or ``None`` to keep it.
    terminal
        End the run after this step.
    info
        Anything worth logging (copied into the :class:`EventRecord`).
    """

    params: Any = UNCHANGED
    state: np.ndarray | None = None
    terminal: bool = False
    info: Mapping[str, Any] = field(default_factory=dict)


#: An event action: (t [s], x, params) -> outcome or None.
EventAction = Callable[[float, np.ndarray, Any], EventOutcome | None]


@dataclass(frozen=True)
class PeriodicEvent:
    """A discrete event every ``period`` seconds.

    Attributes
    ----------
    name
        Name in the event log.
    period
        Interval between firings [s] (> 0).
    action
        Called at each firing.
    offset
        First firing at t_start + offset [s]; 0 fires before the first step.
    """

    name: str
    period: float
    action: EventAction
    offset: float = 0.0

    def __post_init__(self) -> None:
        if not self.period > 0.0:
            raise ValueError(f"event {self.name!r}: period must be positive, got {self.period}")
        if not self.offset >= 0.0:
            raise ValueError(f"event {self.name!r}: offset must be >= 0, got {self.offset}")


@dataclass(frozen=True)
class TimedEvent:
    """A discrete event at one given time, e.g. a schedule entry.

    Fires at the first step end at or after ``time``. The integrator keeps timed events sorted
    and compares only the next pending one with the clock, so a schedule of many entries
    costs one comparison per step.

    Attributes
    ----------
    name
        Name in the event log.
    time
        When it fires [s].
    action
        Called when it fires.
    """

    name: str
    time: float
    action: EventAction


@dataclass(frozen=True)
class StateEvent:
    """An event triggered when g(t, x, params) crosses zero.

    Attributes
    ----------
    name
        Name in the event log.
    function
        g(t, x, params) -> float, evaluated at every step end.
    action
        Called when the event fires (``None``: only log it).
    direction
        +1 fires when g goes from < 0 to >= 0, -1 from > 0 to <= 0, 0 both.
    terminal
        End the run when it fires (in addition to what the action says).
    locate
        Estimate the crossing time and state by linear interpolation over the step.
    due
        Set by :meth:`clock`: the time at which g = t - due(params) crosses zero, so that the
        compiled integrator can take the steps before it without calling Python.
    target
        Set by :meth:`within` and :meth:`closest`: the watched point and radius
        (x_d, y_d, z_d, r) [m] or ``None``, which the compiled integrator checks after every
        step.
    at_minimum
        Set by :meth:`closest`: fire when g grows from one step end to the next (see the
        module docstring) instead of at a sign change.

    A state event with neither is evaluated in Python after every step (the compiled
    integrator then takes one step at a time).
    """

    name: str
    function: Callable[[float, np.ndarray, Any], float]
    action: EventAction | None = None
    direction: int = 0
    terminal: bool = False
    locate: bool = True
    due: Callable[[Any], float] | None = None
    target: Callable[[Any], tuple[float, float, float, float] | None] | None = None
    at_minimum: bool = False

    def __post_init__(self) -> None:
        if self.direction not in (-1, 0, 1):
            raise ValueError(f"event {self.name!r}: direction must be -1, 0 or 1")

    @classmethod
    def clock(
        cls, name: str, due: Callable[[Any], float], action: EventAction | None = None, *,
        terminal: bool = False,
    ) -> StateEvent:  # fmt: skip
        """An event at the first step end at or after ``due(params)`` [s] (g = t - due)."""

        def function(t: float, x: np.ndarray, params: Any) -> float:
            return t - due(params)

        return cls(name, function, action, direction=1, terminal=terminal, locate=False, due=due)

    @classmethod
    def within(
        cls, name: str, target: Callable[[Any], tuple[float, float, float, float] | None],
        action: EventAction | None = None, *, terminal: bool = False, locate: bool = True,
    ) -> StateEvent:  # fmt: skip
        """An event when the 3-D distance to ``target(params)`` falls to its radius.

        g = |(x_d, y_d, z_d) - (x, y, z)| - r (E_d minus the radius), +1 while there is no
        target.
        """

        def function(t: float, x: np.ndarray, params: Any) -> float:
            aim = target(params)
            if aim is None:
                return 1.0
            x_d, y_d, z_d, radius = aim
            return distance_from_state(x, x_d, y_d, z_d) - radius

        return cls(name, function, action, direction=-1, terminal=terminal, locate=locate, target=target)

    @classmethod
    def closest(
        cls, name: str, target: Callable[[Any], tuple[float, float, float, float] | None],
        action: EventAction | None = None,
    ) -> StateEvent:  # fmt: skip
        """An event at the first step end at which the 3-D distance to ``target(params)`` grows.

        g = |(x_d, y_d, z_d) - (x, y, z)| (inf while there is no target; the target's fourth
        number is ignored). The record's located time and state are those of the step end
        before: the closest approach at step resolution.
        """

        def function(t: float, x: np.ndarray, params: Any) -> float:
            aim = target(params)
            if aim is None:
                return math.inf
            return distance_from_state(x, aim[0], aim[1], aim[2])

        return cls(name, function, action, locate=True, target=target, at_minimum=True)

    def fraction(self, before: float, after: float) -> float:
        """Where in the step (0 at its start, 1 at its end) a firing is located."""
        if self.at_minimum:
            return 0.0
        return before / (before - after)

    def crossed(self, before: float, after: float) -> bool:
        """Whether g going from ``before`` to ``after`` over a step fires this event."""
        if self.at_minimum:
            return math.isfinite(before) and math.isfinite(after) and after > before
        rising = before < 0.0 <= after
        falling = before > 0.0 >= after
        if self.direction > 0:
            return rising
        if self.direction < 0:
            return falling
        return rising or falling


@dataclass(frozen=True)
class EventRecord:
    """One firing of an event, as logged in the result.

    Attributes
    ----------
    name
        The event's name.
    kind
        ``"periodic"`` or ``"state"``.
    time
        Step-end time at which the action was applied [s].
    located_time
        Estimated crossing time (state events with ``locate``), else ``time`` [s].
    state
        Continuous state at ``located_time`` (interpolated for located state events),
        before any reset by the action.
    terminal
        Whether the firing ended the run.
    info
        What the action logged.
    """

    name: str
    kind: str
    time: float
    located_time: float
    state: np.ndarray
    terminal: bool
    info: Mapping[str, Any]
