"""An arbitrary swimming plane gamma (issue 19, item 3): the generator, the sign of beta, the
mechanism's workspace over gamma and the mean fin force in an oblique plane."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bauv_cli.config.loading import load_vehicle, resolve_vehicle_file
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.guidance.depth import biased_law, deflection_direction, line_angle, nearest_plane, plane_line
from bauv_cli.propulsion.controller import build_propulsion_model
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_load_model
from bauv_cli.propulsion.flapping import (
    DORSOVENTRAL,
    MODE_SWITCH_DURATION,
    SIDEWAYS,
    FlappingGenerator,
    FlappingParameters,
    ModeTransition,
    beta_sign,
    flapping_case,
    mode_gamma,
    pack_generator,
    plane_beta_sign,
    transition_duration_for,
)
from bauv_cli.propulsion.kernels import flapping_reference_kernel
from bauv_cli.propulsion.mechanism import (
    SINGULARITY_CONDITION,
    condition_number,
    mechanism_geometry,
    mechanism_pose,
    twist_locked_axes,
)
from bauv_cli.simulation.swim import SWIM_OUTPUT_NAMES, captive_time_series

DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def trimmed():
    return load_vehicle(resolve_vehicle_file("bauv-trimmed"))


def _trailing_edge(geometry, beta: float, gamma: float) -> np.ndarray:
    """Body-frame direction of the fin's axis at (beta_M = s beta, gamma): where it points."""
    return mechanism_pose(geometry, 0.0, plane_beta_sign(gamma) * beta, gamma).rotation[:, 2]


@pytest.mark.parametrize("gamma_deg", [-170.0, -135.0, -90.0, -45.0, -10.0, 10.0, 45.0, 90.0, 135.0, 170.0])
def test_positive_beta_pushes_the_trailing_edge_down_in_every_tilted_plane(trimmed, gamma_deg):
    """The convention: + beta deflects the trailing edge toward +z_b wherever the plane tilts."""
    geometry = mechanism_geometry(trimmed)
    gamma = gamma_deg * DEG
    rest = _trailing_edge(geometry, 0.0, gamma)
    moved = _trailing_edge(geometry, 20 * DEG, gamma) - rest
    assert moved[2] > 0.0  # the fin's axis (toward the trailing edge) moves to the bottom
    # and along (starboard, bottom) = deflection_direction (the oblique law's model of it)
    t_y, t_z = deflection_direction(gamma)
    lateral = np.array([moved[1], moved[2]]) / np.hypot(moved[1], moved[2])
    assert lateral == pytest.approx([t_y, t_z], abs=1e-6)


def test_the_two_modes_keep_their_table3_signs(trimmed):
    """gamma = 0: + beta starboard; gamma = 90 deg: + beta bottom (the modes' beta_sign)."""
    geometry = mechanism_geometry(trimmed)
    assert plane_beta_sign(0.0) == beta_sign(SIDEWAYS) == -1.0
    assert plane_beta_sign(0.5 * math.pi) == beta_sign(DORSOVENTRAL) == 1.0
    side = _trailing_edge(geometry, 20 * DEG, 0.0) - _trailing_edge(geometry, 0.0, 0.0)
    assert side[1] > 0.0 and abs(side[2]) < 1e-12  # starboard
    down = _trailing_edge(geometry, 20 * DEG, 0.5 * math.pi) - _trailing_edge(geometry, 0.0, 0.5 * math.pi)
    assert down[2] > 0.0 and abs(down[1]) < 1e-12  # bottom


def test_a_law_with_the_modes_gamma_is_the_mode_bit_for_bit():
    """gamma = None and the mode's own gamma pack the same rows (planar runs unchanged)."""
    law = flapping_case(DORSOVENTRAL, 2, 3.5)
    explicit = FlappingParameters(
        mode=DORSOVENTRAL, amplitude=law.amplitude, frequency=3.5, phase=law.phase, bias=law.bias,
        case=2, gamma=0.5 * math.pi,
    )  # fmt: skip
    assert np.array_equal(FlappingGenerator.start(law).packed, FlappingGenerator.start(explicit).packed)


def test_gamma_out_of_one_turn_is_refused():
    with pytest.raises(ValueError, match="gamma"):
        FlappingParameters(mode=SIDEWAYS, amplitude=0.3, frequency=2.0, gamma=3.2)
    with pytest.raises(ValueError, match="finite"):
        FlappingParameters(mode=SIDEWAYS, amplitude=0.3, frequency=2.0, gamma=math.nan)


def test_transition_between_two_oblique_planes_scales_with_the_rotation():
    """A 45 deg -> -30 deg request: beta held at 0 while gamma turns 75 deg in 75/90 x 0.5 s."""
    start = biased_law(SIDEWAYS, 10 * DEG, 2.0, gamma=45 * DEG)
    gen = FlappingGenerator.start(start)
    gen = gen.request(biased_law(SIDEWAYS, -5 * DEG, 2.0, gamma=-30 * DEG), t=0.1)
    transition = gen.segments[1]
    assert isinstance(transition, ModeTransition)
    assert transition.duration == pytest.approx(MODE_SWITCH_DURATION * 75.0 / 90.0)
    assert transition_duration_for(0.0, 0.5 * math.pi) == MODE_SWITCH_DURATION
    table = pack_generator(gen)
    for t in np.linspace(transition.t0, transition.end, 9):
        ref = gen.reference(float(t))
        assert ref.beta == 0.0
        assert flapping_reference_kernel(table, float(t)) == pytest.approx(tuple(ref), abs=1e-12)
    assert gen.reference(transition.t0).gamma == pytest.approx(45 * DEG)
    assert gen.reference(transition.end).gamma == pytest.approx(-30 * DEG)
    assert gen.reference(transition.end).beta_sign == -1.0  # the next law's sign (gamma < 0)
    # gamma monotone from 45 to -30 deg (quintic, no overshoot)
    gammas = [gen.reference(float(t)).gamma for t in np.linspace(transition.t0, transition.end, 50)]
    assert all(b <= a + 1e-15 for a, b in itertools.pairwise(gammas))


def test_a_change_of_bias_in_the_same_oblique_plane_needs_no_transition():
    gen = FlappingGenerator.start(biased_law(SIDEWAYS, 10 * DEG, 2.0, gamma=30 * DEG))
    gen = gen.request(biased_law(SIDEWAYS, -10 * DEG, 2.0, gamma=30 * DEG), t=0.2)
    assert not any(isinstance(s, ModeTransition) for s in gen.segments)


def test_the_mechanism_is_regular_over_a_whole_turn_of_gamma(trimmed):
    """Measured workspace: every gamma in [-180, 180] deg holds |beta| <= 30 deg regularly."""
    geometry = mechanism_geometry(trimmed)
    worst, lengths = 0.0, []
    for gamma in np.radians(np.arange(-180.0, 181.0, 15.0)):
        for beta in np.radians(np.linspace(-30.0, 30.0, 13)):
            beta_m = plane_beta_sign(float(gamma)) * float(beta)
            pose = mechanism_pose(geometry, 0.0, beta_m, float(gamma))
            axes = twist_locked_axes(geometry, beta_m, float(gamma))
            worst = max(worst, condition_number(pose.jacobian @ axes[:2].T))
            lengths.extend(pose.lengths)
    assert worst < 1.6 < SINGULARITY_CONDITION  # measured 1.50 at gamma = +-90..105 deg
    assert min(lengths) > 0.18 and max(lengths) < 0.22  # m: 182-216 mm over the turn


def test_the_oblique_law_finds_the_plane_of_a_demand():
    """nearest_plane: the deflection along the demand's line, continuous through 90 deg."""
    for b_y, b_z in [(1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (-1.0, 1.0), (-1.0, -0.5), (0.3, -2.0)]:
        gamma = nearest_plane(line_angle(b_y, b_z), 0.0)
        t_y, t_z = deflection_direction(gamma)
        assert abs(t_y * b_z - t_z * b_y) < 1e-12  # on the demand's line
    assert plane_line(nearest_plane(math.radians(95.0), math.radians(-80.0))) == pytest.approx(
        math.radians(95.0)
    )
    # from gamma = -80 deg the line at 95 deg is reached by turning to -95 deg, not by jumping to +85
    assert nearest_plane(math.radians(95.0), math.radians(-80.0)) == pytest.approx(math.radians(-95.0))


def _mean_wrench(propulsion, params, speed=0.4, duration=4.0):
    rows = captive_time_series(
        propulsion, FlappingGenerator.start(params), [speed, 0, 0, 0, 0, 0],
        SimulationSettings(dt=1e-3, output_rate=100, duration=duration),
    )  # fmt: skip
    settled = rows[:, 0] >= duration - 2.0 * 2.0 / params.frequency  # the last two periods
    return {n: float(rows[settled, 1 + SWIM_OUTPUT_NAMES.index(n)].mean()) for n in ("F_Y", "F_Z", "M", "N")}


@pytest.mark.parametrize(("gamma_deg", "side"), [(45.0, -1.0), (-45.0, 1.0)])
def test_an_oblique_bias_gives_a_lateral_and_a_vertical_mean_force(trimmed, gamma_deg, side):
    """Towed at 0.4 m/s, +15 deg bias at 45 deg: the mean fin force opposes the deflection.

    gamma = -45 deg deflects the trailing edge starboard and down (side +1): the mean force
    points to port and up (F_Y < 0, F_Z < 0), the yaw moment turns the nose to starboard
    (N > 0) and the pitch moment is nose down (M < 0); gamma = +45 deg (port and down) mirrors
    the lateral part. Both components are cos 45 of the pure modes' (0.50 N at 3.5 Hz).
    """
    propulsion = build_propulsion_model(trimmed, CaudalFinLoad(fin_load_model(trimmed)))
    oblique = _mean_wrench(propulsion, biased_law(SIDEWAYS, 15 * DEG, 3.5, gamma=gamma_deg * DEG))
    pure = _mean_wrench(propulsion, biased_law(SIDEWAYS, 15 * DEG, 3.5))
    assert np.sign(oblique["F_Y"]) == -side and oblique["F_Z"] < 0.0
    assert np.sign(oblique["N"]) == side and oblique["M"] < 0.0
    reference = abs(pure["F_Y"])
    assert abs(oblique["F_Y"]) == pytest.approx(reference * math.cos(45 * DEG), rel=0.02)
    assert abs(oblique["F_Z"]) == pytest.approx(reference * math.sin(45 * DEG), rel=0.02)


def test_the_modes_gamma_functions_agree():
    assert mode_gamma(SIDEWAYS) == 0.0 and mode_gamma(DORSOVENTRAL) == 0.5 * math.pi
