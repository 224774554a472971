"""Flapping law (Eq. 10, Table 3) and the neutral-position switching of its generator."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bauv_cli.config.errors import InputError
from bauv_cli.propulsion.flapping import (
    DORSOVENTRAL,
    SIDEWAYS,
    FlappingGenerator,
    FlappingLaw,
    FlappingParameters,
    ModeTransition,
    beta_sign,
    flapping_case,
    flapping_off,
    flapping_parameters,
    mode_gamma,
)

DEG = math.pi / 180.0


def _sample(law_or_gen, t: np.ndarray) -> np.ndarray:
    ev = law_or_gen.evaluate if hasattr(law_or_gen, "evaluate") else law_or_gen.reference
    return np.array([ev(float(x)) for x in t])


@pytest.mark.parametrize(
    ("mode", "case", "lo", "hi"),
    [
        (SIDEWAYS, "full", -30.0, 30.0),
        (SIDEWAYS, "starboard", 0.0, 30.0),
        (SIDEWAYS, "port", -30.0, 0.0),
        (DORSOVENTRAL, "full", -30.0, 30.0),
        (DORSOVENTRAL, "bottom", 0.0, 30.0),
        (DORSOVENTRAL, "top", -30.0, 0.0),
        (SIDEWAYS, 1, -30.0, 30.0),
        (DORSOVENTRAL, 2, 0.0, 30.0),
        (SIDEWAYS, "3", -30.0, 0.0),
    ],
)
def test_table3_ranges_and_start_at_neutral(mode, case, lo, hi):
    f = 2.0
    law = FlappingLaw(flapping_case(mode, case, f), t0=0.7)
    t = 0.7 + np.linspace(0.0, 1.0 / f, 4001)
    ref = _sample(law, t)
    beta = ref[:, 0] / DEG
    assert beta[0] == pytest.approx(0.0, abs=1e-12)
    assert beta.min() == pytest.approx(lo, abs=1e-4)
    assert beta.max() == pytest.approx(hi, abs=1e-4)
    assert np.all(ref[:, 3] == mode_gamma(mode))
    assert np.all(ref[:, 6] == beta_sign(mode))


def test_table3_parameters_literally():
    p = flapping_case(SIDEWAYS, "starboard", 3.5)
    assert (p.amplitude, p.bias, p.phase, p.case) == (15 * DEG, 15 * DEG, -math.pi / 2, 2)
    p = flapping_case(DORSOVENTRAL, "top", 3.5)
    assert (p.amplitude, p.bias, p.phase, p.case) == (15 * DEG, -15 * DEG, math.pi / 2, 3)
    assert mode_gamma(SIDEWAYS) == 0.0
    assert mode_gamma(DORSOVENTRAL) == pytest.approx(math.pi / 2)
    assert (beta_sign(SIDEWAYS), beta_sign(DORSOVENTRAL)) == (-1.0, 1.0)


@pytest.mark.parametrize("case", [1, 2, 3])
def test_analytic_derivatives_match_finite_differences(case):
    law = FlappingLaw(flapping_case(SIDEWAYS, case, 1.7), t0=0.3)
    h = 1e-5
    for t in np.linspace(0.3, 2.0, 37):
        b_m, b_0, b_p = (law.evaluate(t + k * h) for k in (-1, 0, 1))
        assert b_0.beta_dot == pytest.approx((b_p.beta - b_m.beta) / (2 * h), rel=1e-7, abs=1e-7)
        assert b_0.beta_ddot == pytest.approx((b_p.beta_dot - b_m.beta_dot) / (2 * h), rel=1e-6, abs=1e-5)
        assert b_0.beta_ddot == pytest.approx((b_p.beta - 2 * b_0.beta + b_m.beta) / h**2, rel=1e-3, abs=1e-2)


@pytest.mark.parametrize("f", [0.49, 5.01, 0.0, -1.0, math.nan])
def test_out_of_range_frequency_raises(f):
    with pytest.raises(ValueError, match="frequency"):
        flapping_case(SIDEWAYS, "full", f)


def test_out_of_range_amplitude_and_offset_start_raise():
    with pytest.raises(ValueError, match="exceeds"):
        FlappingParameters(SIDEWAYS, amplitude=31 * DEG, frequency=1.0)
    with pytest.raises(ValueError, match="exceeds"):
        FlappingParameters(SIDEWAYS, amplitude=20 * DEG, frequency=1.0, phase=-math.pi / 2, bias=20 * DEG)
    with pytest.raises(ValueError, match="neutral"):
        FlappingParameters(SIDEWAYS, amplitude=10 * DEG, frequency=1.0, phase=0.3)
    with pytest.raises(ValueError, match="unknown"):
        flapping_case(SIDEWAYS, "bottom", 1.0)
    with pytest.raises(ValueError, match="Table 3"):
        flapping_case(SIDEWAYS, 4, 1.0)
    with pytest.raises(ValueError, match="mode"):
        flapping_case("sidewise", 1, 1.0)


def test_file_request_raises_input_error_naming_field():
    with pytest.raises(InputError) as info:
        flapping_parameters("sideways", "full", 7.0, file="s.yaml", field="schedule.0.frequency")
    assert info.value.field == "schedule.0.frequency"
    assert "s.yaml: schedule.0.frequency: " in str(info.value)
    assert "5" in info.value.message
    with pytest.raises(ValueError):
        flapping_parameters("sideways", "full", 7.0)
    assert flapping_parameters("off").is_off


def test_change_waits_for_upward_neutral_and_restarts_clock():
    f = 2.0
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", f), 0.0)
    gen2 = gen.request(flapping_case(SIDEWAYS, "starboard", 3.5), t=0.1)
    # full range passes 0 upward at t = k/f and downward at (k + 1/2)/f: next upward is 0.5 s
    assert gen2.switch_times() == pytest.approx((0.5,))
    assert gen2.reference(0.49).beta == pytest.approx(gen.reference(0.49).beta)
    assert gen2.reference(0.5).beta == pytest.approx(0.0, abs=1e-12)
    law = gen2.segment_at(0.6)
    assert isinstance(law, FlappingLaw) and law.t0 == pytest.approx(0.5)
    assert law.params.case == 2
    # case 3 starts downward: it waits for the downward passage at 0.25 s
    gen3 = gen.request(flapping_case(SIDEWAYS, "port", 3.5), t=0.1)
    assert gen3.switch_times() == pytest.approx((0.25,))
    # full -> full at another frequency never reverses the fin: upward passage only
    gen4 = gen.request(flapping_case(SIDEWAYS, "full", 1.0), t=0.26)
    assert gen4.switch_times() == pytest.approx((0.5,))
    assert gen4.reference(0.5).beta_dot > 0.0


def test_biased_to_biased_switch_is_smooth_in_beta_dot():
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "starboard", 2.0), 0.0)
    gen = gen.request(flapping_case(SIDEWAYS, "port", 3.5), t=0.2)
    (t_star,) = gen.switch_times()
    assert t_star == pytest.approx(0.5)  # case 2 touches 0 (stationary) at t = k/f
    before, after = gen.reference(t_star - 1e-9), gen.reference(t_star)
    assert after.beta == pytest.approx(0.0, abs=1e-12)
    assert before.beta_dot == pytest.approx(0.0, abs=1e-6)
    assert after.beta_dot == pytest.approx(0.0, abs=1e-12)


def test_same_request_is_a_no_op_and_cancels_pending():
    full = flapping_case(SIDEWAYS, "full", 2.0)
    gen = FlappingGenerator.start(full, 0.0)
    assert gen.request(full, 0.3) == gen
    pending = gen.request(flapping_case(SIDEWAYS, "port", 3.5), 0.3)
    assert pending.switch_times()
    cancelled = pending.request(full, 0.31)
    assert cancelled.switch_times() == ()
    assert cancelled.reference(0.8).beta == pytest.approx(gen.reference(0.8).beta)
    # a second pending request replaces the first
    replaced = pending.request(flapping_case(SIDEWAYS, "starboard", 3.5), 0.32)
    assert replaced.switch_times() == pytest.approx((0.5,))
    assert replaced.parameters_at(0.6).case == 2


def test_off_switches_immediately_and_holds_zero():
    gen = FlappingGenerator.start(flapping_off(), 0.0)
    assert gen.reference(1.0).beta == 0.0
    gen = gen.request(flapping_case(SIDEWAYS, "full", 2.0), t=1.234)
    assert gen.switch_times() == pytest.approx((1.234,))
    assert gen.reference(1.234 + 0.125).beta == pytest.approx(30 * DEG)
    off = gen.request(flapping_off(), t=1.3)  # any passage: next one is the downward at 1.484
    assert off.switch_times() == pytest.approx((1.484,))
    assert off.reference(2.0).beta == 0.0
    assert off.parameters_at(2.0).mode == SIDEWAYS


def test_mode_change_inserts_smooth_gamma_rotation():
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0), 0.0)
    gen = gen.request(flapping_case(DORSOVENTRAL, "full", 2.0), t=0.3, transition_duration=0.4)
    t_star, t_law = gen.switch_times()
    assert t_star == pytest.approx(0.5)  # the next passage of either direction
    assert t_law == pytest.approx(0.9)
    transition = gen.segment_at(0.6)
    assert isinstance(transition, ModeTransition)
    t = np.linspace(t_star, t_law, 4001)
    ref = _sample(gen, t)
    assert np.all(ref[:, 0] == 0.0)
    assert ref[0, 3] == pytest.approx(0.0) and ref[-1, 3] == pytest.approx(math.pi / 2)
    assert ref[0, 4] == 0.0 and ref[-1, 4] == 0.0
    # gamma_dot and gamma_ddot are the derivatives of gamma (central differences, whose
    # truncation error h^2 max|gamma'''|/6 is 2.5e-6 and h^2 max|gamma''''|/6 3.7e-5 here)
    h = t[1] - t[0]
    assert np.allclose(ref[1:-1, 4], (ref[2:, 3] - ref[:-2, 3]) / (2 * h), rtol=0, atol=3e-6)
    assert np.allclose(ref[1:-1, 5], (ref[2:, 4] - ref[:-2, 4]) / (2 * h), rtol=0, atol=5e-5)
    # peak gamma_dot of the quintic is 15/8 of the mean rate
    assert ref[:, 4].max() == pytest.approx(1.875 * (math.pi / 2) / 0.4, rel=1e-4)
    assert gen.parameters_at(0.6) is None
    assert gen.reference(1.0).beta_sign == 1.0
    # a request during the transition waits for its end
    again = gen.request(flapping_case(DORSOVENTRAL, "top", 3.5), t=0.6)
    assert again.switch_times() == pytest.approx((0.9,))


_requests = st.lists(
    st.tuples(
        st.floats(0.0, 1.5),  # time after the previous request
        st.sampled_from([SIDEWAYS, DORSOVENTRAL]),
        st.sampled_from([1, 2, 3, 0]),  # 0 = off
        st.sampled_from([0.5, 1.0, 2.0, 3.5, 5.0]),
    ),
    min_size=1,
    max_size=8,
)


@settings(max_examples=40, deadline=None)
@given(_requests)
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_random_request_sequences_never_make_beta_jump(requests):
    gen = FlappingGenerator.start(flapping_case(SIDEWAYS, "full", 2.0), 0.0)
    t = 0.0
    for dt, mode, case, f in requests:
        t += dt
        params = flapping_off(mode) if case == 0 else flapping_case(mode, case, f)
        gen_new = gen.request(params, t)
        # the reference between the running segment's start and the request is unchanged
        lo = max(gen.segment_at(t).t0, t - 0.3)
        for tau in np.linspace(lo, t - 1e-6, 7) if t - 1e-6 > lo else ():
            assert gen_new.reference(tau) == gen.reference(tau)
        gen = gen_new
        for segment in gen.segments[1:]:  # every new segment starts at beta = 0
            assert segment.evaluate(segment.t0).beta == pytest.approx(0.0, abs=1e-9)
    grid = np.linspace(0.0, t + 3.0, 20001)
    ref = _sample(gen, grid)
    beta, beta_dot = ref[:, 0], ref[:, 1]
    assert np.all(np.abs(beta) <= 30 * DEG + 1e-12)
    step = grid[1] - grid[0]
    peak_rate = 2 * math.pi * 5.0 * 30 * DEG
    assert np.max(np.abs(np.diff(beta))) <= peak_rate * step * 1.0001
    assert np.max(np.abs(beta_dot)) <= peak_rate * 1.0001
