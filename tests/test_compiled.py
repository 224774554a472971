"""The compiled kernels against the readable matrix-form reference (issue 9).

One copy of the equations runs (the kernels); the reference composes the array functions of
``dynamics.matrices``, ``dynamics.kinematics``, ``dynamics.hydrostatics``,
``propulsion.mechanism``, ``propulsion.transmission`` and the vector fin load. They must agree
to 1e-10 (relative) at random states and to 1e-9 m over 2 s of runs from random states.
"""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np
import pytest

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.plant import build_plant, vehicle_derivatives
from bauv_cli.dynamics.reference import reference_vehicle_derivatives
from bauv_cli.propulsion.controller import PropulsionOutput, propulsion_step, reference_step
from bauv_cli.propulsion.fin_load import caudal_fin_load, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case
from bauv_cli.propulsion.kernels import flapping_reference_kernel
from bauv_cli.propulsion.reference import reference_fin_load
from bauv_cli.simulation.swim import build_swim_model, run_swim
from tests.helpers import vehicle_with

RELATIVE = 1e-10


def _close(actual, expected, scale=None) -> float:
    """max |a - e| / max(|e|) (a relative error of the vector as a whole)."""
    actual, expected = np.atleast_1d(actual), np.atleast_1d(expected)
    scale = max(float(np.max(np.abs(expected))), 1e-12) if scale is None else scale
    return float(np.max(np.abs(actual - expected))) / scale


def _random_vehicle_state(rng):
    eta = np.r_[rng.normal(size=2), rng.uniform(-0.12, 0.3), rng.uniform(-0.8, 0.8, 2), rng.uniform(-3, 3)]
    nu = rng.normal(size=6) * [1.0, 0.3, 0.3, 1.0, 1.0, 1.0]
    return eta, nu


@pytest.mark.parametrize("radiation", [False, True])
def test_plant_kernel_matches_the_matrix_form(vehicle, radiation):
    model = build_plant(vehicle, surface_radiation_damping=radiation)
    rng = np.random.default_rng(7)
    piercing = 0
    for _ in range(300):
        eta, nu = _random_vehicle_state(rng)
        tau = rng.normal(size=6) * 5.0
        piercing += abs(eta[2]) < 0.15
        compiled = vehicle_derivatives(model, eta, nu, tau)
        reference = reference_vehicle_derivatives(model, eta, nu, tau)
        assert _close(compiled[:6], reference[:6]) < RELATIVE
        assert _close(compiled[6:], reference[6:]) < RELATIVE
    assert piercing > 100  # the free-surface slices were exercised


def _random_flapping(rng, mode):
    case = rng.choice(["full", "starboard", "port"] if mode == "sideways" else ["full", "bottom", "top"])
    generator = FlappingGenerator.start(flapping_case(mode, str(case), float(rng.uniform(0.5, 5.0))))
    if rng.uniform() < 0.5:  # a pending change of mode: the quintic transition
        other = "dorsoventral" if mode == "sideways" else "sideways"
        generator = generator.request(flapping_case(other, "full", 2.0), float(rng.uniform(0.0, 0.3)))
    return generator


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize("controller,feedforward", [("pd", True), ("pd", False), ("ideal", None)])
def test_propulsion_kernel_matches_the_matrix_form(vehicle, mode, controller, feedforward):
    built = vehicle_with(vehicle, mechanism={"fin_load_feedforward": bool(feedforward)})
    model = build_swim_model(built, controller=controller).propulsion
    rng = np.random.default_rng(11)
    for _ in range(60):
        generator = _random_flapping(rng, mode)
        t = float(rng.uniform(0.0, 1.5))
        ref = generator.reference(t)
        state = np.r_[
            rng.normal(0, 0.05), ref.beta_sign * ref.beta + rng.normal(0, 0.05), rng.normal(0, 1, 2)
        ]
        nu = rng.normal(size=6) * [0.8, 0.2, 0.2, 0.5, 0.5, 0.5]
        nu_dot = rng.normal(size=6) if rng.uniform() < 0.3 else None
        compiled = propulsion_step(model, t, state, nu, generator, nu_dot)
        reference = PropulsionOutput(**reference_step(model, t, state, nu, generator, nu_dot))
        for field in fields(PropulsionOutput):
            a, b = getattr(compiled, field.name), getattr(reference, field.name)
            if np.size(b):
                assert _close(a, b) < RELATIVE, field.name


def test_fin_load_kernel_matches_the_vector_form(vehicle):
    model = fin_load_model(vehicle)
    rng = np.random.default_rng(3)
    for _ in range(200):
        e = rng.normal(size=3)
        e /= np.linalg.norm(e)
        n = np.cross(e, rng.normal(size=3))
        n /= np.linalg.norm(n)
        args = (e, n, rng.normal(size=3), rng.normal(size=3) * 10, rng.normal(size=6))
        nu_dot = rng.normal(size=6) if rng.uniform() < 0.5 else None
        force, moment = caudal_fin_load(model, *args, nu_dot)
        ref_force, ref_moment = reference_fin_load(model, *args, nu_dot)
        assert _close(force, ref_force) < RELATIVE and _close(moment, ref_moment) < RELATIVE


def test_packed_generator_follows_the_python_one():
    rng = np.random.default_rng(5)
    for mode in ("sideways", "dorsoventral"):
        for _ in range(10):
            generator = _random_flapping(rng, mode)
            for t in rng.uniform(-0.5, 2.0, 50):
                assert flapping_reference_kernel(generator.packed, float(t)) == pytest.approx(
                    tuple(generator.reference(float(t))), rel=1e-12, abs=1e-12
                )


@pytest.mark.parametrize("mode", ["sideways", "dorsoventral"])
@pytest.mark.parametrize("controller", ["pd", "ideal"])
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_compiled_trajectories_follow_the_reference_for_2s(vehicle, mode, controller, seed):
    rng = np.random.default_rng(seed)
    model = build_swim_model(vehicle, controller=controller)
    eta0 = [
        *rng.normal(size=2),
        float(rng.uniform(0.0, 0.3)),
        *rng.uniform(-0.2, 0.2, 2),
        float(rng.uniform(-3, 3)),
    ]
    nu0 = rng.normal(size=6) * [0.5, 0.1, 0.1, 0.2, 0.2, 0.2]
    law = flapping_case(mode, "full", float(rng.uniform(1.0, 4.0)))
    later = flapping_case(mode, "starboard" if mode == "sideways" else "bottom", 3.0)
    args = (model, eta0, nu0, [(0.0, law), (0.7, later)], SimulationSettings(duration=2.0))
    compiled, reference = run_swim(*args), run_swim(*args, use_compiled=False)
    assert compiled.steps == reference.steps == 500
    np.testing.assert_array_equal(compiled.time, reference.time)
    assert np.max(np.abs(compiled.states[:, :3] - reference.states[:, :3])) < 1e-9
    assert _close(compiled.states, reference.states) < 1e-9
    assert [e.time for e in compiled.events] == [e.time for e in reference.events]


def test_kernel_errors_read_as_the_reference_path(vehicle):
    model = build_swim_model(vehicle)
    schedule = [(0.0, flapping_case("sideways", "full", 2.0))]
    eta0 = [0.0, 0.0, 1.0, 0.0, math.radians(89.99), 0.0]
    settings = SimulationSettings(duration=0.1)
    messages = []
    for use_compiled in (True, False):
        with pytest.raises(SimulationError) as error:
            run_swim(model, eta0, np.zeros(6), schedule, settings, use_compiled=use_compiled)
        messages.append(str(error.value))
    assert messages[0] == messages[1] and "singularity" in messages[0]
    fast = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    messages = []
    for use_compiled in (True, False):
        with pytest.raises(SimulationError) as error:
            bounded = SimulationSettings(duration=2.0, max_distance=1.0)
            run_swim(model, fast, [2.0, 0, 0, 0, 0, 0], schedule, bounded, use_compiled=use_compiled)
        messages.append(str(error.value))
    assert messages[0] == messages[1] and "sane bound" in messages[0]


@pytest.mark.slow
def test_a_whole_mission_agrees_with_the_reference_path(vehicle):
    """Table 4 flown both ways: the same path to 1e-6 m and the same leg metrics to 0.1 %."""
    from bauv_cli.config.loading import builtin_missions, load_mission
    from bauv_cli.guidance.mission import run_mission
    from bauv_cli.metrics.legs import leg_table

    mission = load_mission(builtin_missions()["paper-table4"])
    compiled, reference = run_mission(vehicle, mission), run_mission(vehicle, mission, use_compiled=False)
    assert compiled.reached and reference.reached
    assert compiled.result.steps == reference.result.steps
    assert np.max(np.abs(compiled.result.states[:, :3] - reference.result.states[:, :3])) < 1e-6
    for a, b in zip(leg_table(compiled).legs, leg_table(reference).legs, strict=True):
        assert a.efficiency == pytest.approx(b.efficiency, rel=1e-3)
        assert a.accuracy == pytest.approx(b.accuracy, rel=1e-3)


@pytest.mark.slow
def test_a_spinning_dorsoventral_run_stays_at_round_off(vehicle):
    """The dorsoventral open loop spins (docs/model.md); the two paths still agree to 1e-6 m.

    20 s, not 30 s: the spin speeds up, the yaw has turned 180 deg by 13.4 s and 353 deg by
    20 s (642 deg by 30 s), so the run spins past the asserted half turn with a margin of
    almost two, and the reference path (Python, the cost of this test) flies two thirds.
    """
    model = build_swim_model(vehicle)
    schedule = [(0.0, flapping_case("dorsoventral", "full", 2.0))]
    args = (model, [1, 0, 0, 0, 0, -math.pi / 2], np.zeros(6), schedule, SimulationSettings(duration=20.0))
    compiled, reference = run_swim(*args), run_swim(*args, use_compiled=False)
    assert abs(compiled.states[-1, 5] - compiled.states[0, 5]) > math.radians(180)  # it does spin
    assert np.max(np.abs(compiled.states[:, :3] - reference.states[:, :3])) < 1e-6
