"""The generic fixed-step RK4 integrator, its sampling, events, checks and settings."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from bauv_cli.config import SimulationError
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.simulation import (
    EventOutcome,
    PeriodicEvent,
    StateEvent,
    rk4_step,
    simulate,
)


def oscillator(t, x, params):
    """x'' = -omega^2 x with omega = params (default 1)."""
    omega = 1.0 if params is None else params
    return np.array([x[1], -omega * omega * x[0]])


def test_rk4_is_fourth_order_on_a_harmonic_oscillator() -> None:
    errors = []
    for dt in (0.1, 0.05):
        result = simulate(oscillator, [1.0, 0.0], SimulationSettings(dt=dt, duration=10.0, output_rate=1))
        errors.append(abs(result.final_state[0] - math.cos(10.0)))
    assert errors[0] / errors[1] == pytest.approx(16.0, rel=0.1)
    assert errors[1] < 1e-5


def test_state_of_any_size_and_sampling_independent_of_the_step() -> None:
    def decay(t, x, params):
        return -np.arange(1, 31) * x * 0.1

    for dt in (0.002, 0.004):
        result = simulate(decay, np.ones(30), SimulationSettings(dt=dt, duration=1.0))
        assert result.states.shape == (51, 30)  # 50 Hz over 1 s, both ends included
        np.testing.assert_allclose(result.time, np.linspace(0.0, 1.0, 51), atol=1e-12)
        np.testing.assert_allclose(result.states[-1], np.exp(-np.arange(1, 31) * 0.1), rtol=1e-9)
        assert result.state_names[:2] == ("x", "y") and result.state_names[12] == "s12"
        assert result.stop_reason == "duration"


def test_a_duration_that_is_not_whole_steps_ends_exactly() -> None:
    result = simulate(oscillator, [1.0, 0.0], SimulationSettings(dt=0.01, duration=1.005, output_rate=10))
    assert result.final_time == pytest.approx(1.005, abs=1e-12)
    assert result.final_state[0] == pytest.approx(math.cos(1.005), abs=1e-9)
    assert result.steps == 101


def test_periodic_event_changes_the_parameters_seen_by_the_rhs() -> None:
    """Every 2 s the 'controller' doubles omega; the run is rebuilt analytically piecewise."""
    calls = []

    def update(t, x, params):
        calls.append(round(t, 9))
        return EventOutcome(params=2.0 * params, info={"omega": 2.0 * params})

    result = simulate(
        oscillator,
        [1.0, 0.0],
        SimulationSettings(dt=0.001, duration=5.0),
        params=0.5,
        periodic_events=[PeriodicEvent("guidance", 2.0, update)],
    )
    assert calls == [0.0, 2.0, 4.0]
    assert result.params == 4.0
    assert [record.info["omega"] for record in result.events] == [1.0, 2.0, 4.0]
    # analytic: omega 1 on [0, 2], 2 on [2, 4], 4 on [4, 5]
    x, v = 1.0, 0.0
    for omega, span in ((1.0, 2.0), (2.0, 2.0), (4.0, 1.0)):
        c, s = math.cos(omega * span), math.sin(omega * span)
        x, v = x * c + v / omega * s, -x * omega * s + v * c
    np.testing.assert_allclose(result.final_state, [x, v], atol=1e-8)


def test_state_event_is_located_by_interpolation_and_can_stop_the_run() -> None:
    def ramp(t, x, params):
        return np.array([1.0, 0.0])

    arrival = StateEvent("arrival", lambda t, x, p: 0.5037 - x[0], direction=-1, terminal=True)
    result = simulate(ramp, [0.0, 0.0], SimulationSettings(dt=0.01, duration=2.0), state_events=[arrival])
    (record,) = result.events
    assert record.located_time == pytest.approx(0.5037, abs=1e-9)
    assert record.state[0] == pytest.approx(0.5037, abs=1e-9)
    assert record.time == pytest.approx(0.51) and record.terminal
    assert result.stop_reason == "event arrival"
    assert result.final_time == pytest.approx(0.51)


def test_state_event_action_changes_params_and_the_event_is_re_armed() -> None:
    """Waypoints at x = 0.3, 0.6, 0.9: each arrival moves the target to the next one."""

    def ramp(t, x, params):
        return np.array([1.0])

    def next_target(t, x, params):
        return EventOutcome(params=params + 1, terminal=params + 1 == 3)

    event = StateEvent("waypoint", lambda t, x, p: 0.3 * (p + 1) - x[0], action=next_target, direction=-1)
    result = simulate(ramp, [0.0], SimulationSettings(dt=0.01, duration=5.0), params=0, state_events=[event])
    assert [round(r.located_time, 9) for r in result.events] == [0.3, 0.6, 0.9]
    assert result.params == 3 and result.stop_reason == "event waypoint"


def test_event_reset_of_the_state() -> None:
    def bounce(t, x, params):
        return EventOutcome(state=np.array([x[0], -x[1]]))

    def fall(t, x, params):
        return np.array([x[1], -9.81])

    floor = StateEvent("floor", lambda t, x, p: x[0], action=bounce, direction=-1)
    result = simulate(fall, [1.0, 0.0], SimulationSettings(dt=0.001, duration=1.0), state_events=[floor])
    assert len(result.events) == 1
    assert result.events[0].located_time == pytest.approx(math.sqrt(2.0 / 9.81), abs=1e-4)
    assert result.final_state[1] > 0.0 or result.final_state[0] > 0.0


def test_non_finite_state_stops_with_time_state_and_value() -> None:
    def blow_up(t, x, params):
        return np.array([x[0] ** 2 * 1e3, 0.0])

    with pytest.raises(SimulationError, match=r"t = [0-9.]+ s: state 's0' = (nan|inf)"):
        simulate(blow_up, [1.0, 0.0], SimulationSettings(dt=0.01, duration=10.0))


def test_leaving_the_sane_bounds_stops_the_run() -> None:
    x0 = np.zeros(12)
    x0[6] = 1.0

    def accelerate(t, x, params):
        out = np.zeros(12)
        out[0], out[6] = x[6], 10.0
        return out

    with pytest.raises(SimulationError, match=r"t = 1\.9\d+ s: state 'u' = 20\.0\d* leaves"):
        simulate(accelerate, x0, SimulationSettings(duration=5.0, max_speed=20.0))


def test_runs_are_pure_functions_of_their_inputs() -> None:
    run = SimulationSettings(dt=0.01, duration=3.0, output_rate=100.0)  # every step
    first = simulate(oscillator, [1.0, 0.5], run, params=1.3)
    second = simulate(oscillator, [1.0, 0.5], run, params=1.3)
    np.testing.assert_array_equal(first.states, second.states)
    assert first.state_names == ("s0", "s1")
    step = rk4_step(oscillator, 0.0, np.array([1.0, 0.5]), 0.01, 1.3)
    np.testing.assert_array_equal(step, first.states[1])


def test_settings_validate_their_fields() -> None:
    defaults = SimulationSettings()
    assert (defaults.dt, defaults.output_rate, defaults.output_every) == (0.004, 50.0, 5)
    with pytest.raises(ValidationError, match="extra"):
        SimulationSettings(step=0.01)
    with pytest.raises(ValidationError, match="whole number of steps"):
        SimulationSettings(dt=0.003, output_rate=50.0)
    with pytest.raises(ValidationError):
        SimulationSettings(output_rate=0.5)
    with pytest.raises(ValidationError):
        SimulationSettings(dt=0.0)
