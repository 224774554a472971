"""Depth control of 3-D missions (issue 19, item 3): the vertical loop and three depth laws.

The planar law (``los`` by default) keeps steering the heading; this module adds depth. A 3-D
mission flies every stroke at the depth block's ``frequency`` and decides every
``update_period`` (docs/model.md, "Depth control (issue 19, item 3)": the fin's authority grows
with f^2, and the loop must out-damp the hull's pitch anti-damping M_uq u).

1. **Vertical LOS.** The leg's depth reference glides: z_ref changes at the glide angle from
   the leg's start, then holds the waypoint's depth (a leg too short for the glide changes
   depth all along it); the commanded pitch is
   theta_d = theta_ref + atan((z - z_ref) / Delta_z) + theta_trim, with theta_ref the glide's
   own climb angle while it changes (0 after), Delta_z the vertical lookahead and theta_trim
   an integral of the depth error (the net buoyancy's trim), saturated at the mission's
   ``pitch_limit``.
2. **Pitch to bias.** b_z = pitch_sign clip(k_theta (theta_d - theta - T_theta q_mean),
   +-b_max): the vertical component of the fin's bias, in the dorsoventral naming (positive
   deflects the trailing edge to the bottom). ``pitch_sign`` is the sign of the nose-up pitch
   a positive (bottom) bias gives, from the propulsion model (:func:`pitch_sign`).
3. **The depth law** chooses the swimming plane and combines b_z with the planar law's bias b_y
   (sideways naming, positive starboard):

   * ``paper``: one swimming mode per leg, chosen when the leg starts: dorsoventral on a
     straight leg (heading error under ``sharp_turn``) that needs vertical control (a target
     below the surface or a depth change), sideways otherwise. Dorsoventral flies b_z alone
     (no yaw authority), sideways b_y alone (no pitch authority).
   * ``switch``: dorsoventral while the heading error is under ``switch_heading_in`` and the
     depth error over ``switch_depth_in`` (and sideways has lasted ``switch_dwell``); back to
     sideways once the heading error exceeds ``switch_heading_out`` or the depth error falls
     under ``switch_depth_out``.
   * ``oblique``: the plane angle gamma and the bias b chosen together so that the deflection
     b t(gamma) of the fin's centre line equals (b_y, b_z) (the mean fin force is opposite the
     deflection and proportional to it: tests/test_oblique_plane.py), gamma on a grid of
     ``oblique_step``, its line tilted at most ``oblique_max_tilt`` from the horizontal (the
     top of the band of planes that damp both sway-yaw and heave-pitch: ``plane_angle_stability``),
     changed only when the wanted plane is a step or more closer to the demand (each change
     holds beta at 0 while gamma rotates); gamma may run over a whole turn, +-180 deg, so the
     plane rotates continuously through the vertical.

All functions are pure; the state they need lives in :class:`~bauv_cli.guidance.mission.MissionState`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from bauv_cli.config.mission import Depth
from bauv_cli.config.nomenclature import DORSOVENTRAL, SIDEWAYS
from bauv_cli.propulsion.flapping import (
    MAX_BETA_DEG,
    FlappingGenerator,
    FlappingParameters,
    ModeTransition,
    flapping_case,
    nearest_mode,
    plane_beta_sign,
)

#: Bias below which a depth law flaps full range (symmetric) [rad].
SMALLEST_DEPTH_BIAS = math.radians(0.01)


@dataclass(frozen=True)
class DepthSettings:
    """A mission's depth settings in SI units (:class:`~bauv_cli.config.mission.Depth`)."""

    law: str
    frequency: float
    max_depth: float
    pitch_limit: float
    surface_at_end: bool
    vertical_lookahead: float
    pitch_gain: float
    pitch_lead_time: float
    depth_integral_gain: float
    heading_in: float
    heading_out: float
    depth_in: float
    depth_out: float
    dwell: float
    max_gamma: float
    gamma_step: float
    update_period: float = 0.25
    glide: float = math.tan(math.radians(6.0))
    pitch_sign: float = -1.0

    @classmethod
    def from_file(cls, depth: Depth, pitch_sign: float) -> DepthSettings:
        """Settings of a validated ``depth`` block (degrees to radians, the glide as a slope)."""
        return cls(
            law=depth.law, frequency=depth.frequency, max_depth=depth.max_depth,
            pitch_limit=math.radians(depth.pitch_limit),
            surface_at_end=depth.surface_at_end, vertical_lookahead=depth.vertical_lookahead,
            pitch_gain=depth.pitch_gain, pitch_lead_time=depth.pitch_lead_time,
            depth_integral_gain=math.radians(depth.depth_integral_gain),
            heading_in=math.radians(depth.switch_heading_in),
            heading_out=math.radians(depth.switch_heading_out),
            depth_in=depth.switch_depth_in, depth_out=depth.switch_depth_out,
            dwell=depth.switch_dwell, max_gamma=math.radians(depth.oblique_max_tilt),
            gamma_step=math.radians(depth.oblique_step), update_period=depth.update_period,
            glide=math.tan(math.radians(depth.glide_angle)), pitch_sign=pitch_sign,
        )  # fmt: skip


def pitch_sign(turn_sign: float) -> float:
    """Sign of the nose-up pitch that a positive (bottom) dorsoventral bias gives [-].

    The fin is symmetric about its plate, so dorsoventral flapping is sideways flapping turned
    by 90 deg about the body x axis: a bottom bias makes the mean force along -z what a
    starboard bias makes along -y, F_z = F_y. Its moment about the CB from the pivot at x_P
    is N = x_P F_y sideways but M = -x_P F_z dorsoventrally, so the pitch sign is the
    opposite of the turn sign (:func:`~bauv_cli.guidance.rules.turn_sign`): the rudder-like
    fin of this model pitches nose down under a bottom bias (the lead's open-loop runs).
    """
    return -turn_sign


@dataclass(frozen=True)
class VerticalLeg:
    """A leg's depth profile: from (x0, y0, z0) to (x1, y1, z1) [m], horizontal length L.

    ``glide``: the tangent of the glide angle the depth changes at (0: spread over the whole
    leg, z_ref interpolated along it). With a glide, z_ref changes at that slope from the
    leg's start and holds z1 from where it gets there (or over the whole leg if it is too
    short for the glide), so that the vehicle is at the waypoint's depth before it arrives.
    """

    x0: float
    y0: float
    z0: float
    x1: float
    y1: float
    z1: float
    glide: float = 0.0

    @property
    def length(self) -> float:
        """Horizontal length L [m]."""
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)

    @property
    def slope(self) -> float:
        """The reference's slope |dz_ref/ds| while it changes [-]."""
        length = self.length
        if length <= 1e-9:
            return 0.0
        linear = abs(self.z1 - self.z0) / length
        return max(linear, self.glide)

    def along(self, x: float, y: float) -> float:
        """Horizontal distance s of the foot of (x, y) from the leg's start, within [0, L] [m]."""
        length = self.length
        if length <= 1e-9:
            return 0.0
        s = ((x - self.x0) * (self.x1 - self.x0) + (y - self.y0) * (self.y1 - self.y0)) / length
        return min(length, max(0.0, s))

    def climb_angle_at(self, x: float, y: float) -> float:
        """The reference's own climb angle at (x, y) [rad] (> 0 climbing; 0 once it holds z1)."""
        slope = self.slope
        if slope == 0.0:
            return 0.0
        if abs(self.reference_depth(x, y) - self.z1) <= 1e-12:
            return 0.0
        return math.copysign(math.atan(slope), self.z0 - self.z1)

    @property
    def climb_angle(self) -> float:
        """The leg's climb angle at its start [rad] (> 0 climbing)."""
        return self.climb_angle_at(self.x0, self.y0)

    def reference_depth(self, x: float, y: float) -> float:
        """z_ref at the foot of (x, y) on the leg [m]."""
        if self.length <= 1e-9:
            return self.z1
        change = self.slope * self.along(x, y)
        if self.z1 >= self.z0:
            return min(self.z1, self.z0 + change)
        return max(self.z1, self.z0 - change)


def commanded_pitch(
    settings: DepthSettings, leg: VerticalLeg, x: float, y: float, z: float, trim: float
) -> float:
    """theta_d [rad] of the vertical LOS law (module docstring, item 1), within +-pitch_limit.

    Deeper than the reference (z > z_ref) commands nose up; ``trim`` is theta_trim [rad].
    """
    error = z - leg.reference_depth(x, y)
    theta = leg.climb_angle_at(x, y) + math.atan(error / settings.vertical_lookahead) + trim
    return max(-settings.pitch_limit, min(settings.pitch_limit, theta))


def trim_step(settings: DepthSettings, trim: float, depth_error: float, elapsed: float) -> float:
    """theta_trim [rad] after ``elapsed`` [s] with ``depth_error`` z - z_ref [m] (anti-windup).

    d theta_trim / dt = k_i (z - z_ref): a vehicle held too shallow by its buoyancy trims
    nose down; |theta_trim| stays within half the pitch limit.
    """
    bound = 0.5 * settings.pitch_limit
    return max(-bound, min(bound, trim + settings.depth_integral_gain * depth_error * elapsed))


def vertical_bias(
    settings: DepthSettings, theta_d: float, theta: float, pitch_rate: float, max_bias: float
) -> float:
    """b_z [rad] (dorsoventral naming, > 0 bottom): the vertical component of the bias.

    b_z = pitch_sign clip(k_theta (theta_d - theta - T_theta q_mean), +-b_max).
    """
    error = theta_d - theta - settings.pitch_lead_time * pitch_rate
    return settings.pitch_sign * max(-max_bias, min(max_bias, settings.pitch_gain * error))


def biased_law(mode: str, bias: float, frequency: float, gamma: float | None = None) -> FlappingParameters:
    """Flapping in ``mode`` (or the plane ``gamma``) with bias ``bias``, amplitude 30 deg - |b|.

    Full range (Table 3 case 1) when |b| is negligible; |b| is limited to 15 deg.
    """
    if abs(bias) < SMALLEST_DEPTH_BIAS:
        law = flapping_case(mode, 1, frequency)
        return law if gamma is None else FlappingParameters(
            mode=mode, amplitude=law.amplitude, frequency=frequency, case=1, gamma=gamma
        )  # fmt: skip
    limit = math.radians(MAX_BETA_DEG)
    bias = max(-0.5 * limit, min(0.5 * limit, bias))
    amplitude = limit - abs(bias)
    phase = -math.asin(bias / amplitude)
    return FlappingParameters(
        mode=mode, amplitude=amplitude, frequency=frequency, phase=phase, bias=bias, gamma=gamma
    )


def deflection_direction(gamma: float) -> tuple[float, float]:
    """(starboard, bottom) components of positive beta's trailing-edge deflection at ``gamma``.

    beta_M > 0 deflects along (0, -cos gamma, sin gamma) (body y, z), and beta_M = s beta
    (:func:`~bauv_cli.propulsion.flapping.plane_beta_sign`).
    """
    s = plane_beta_sign(gamma)
    return (-s * math.cos(gamma), s * math.sin(gamma))


def line_angle(b_y: float, b_z: float) -> float:
    """Angle of the line through (b_y, b_z) from the horizontal (starboard) axis [rad], in [0, pi)."""
    return math.atan2(b_z, b_y) % math.pi


def plane_line(gamma: float) -> float:
    """Angle of the line a plane at ``gamma`` deflects along, from starboard toward bottom [rad], [0, pi)."""
    t_y, t_z = deflection_direction(gamma)
    return math.atan2(t_z, t_y) % math.pi


def line_gap(line_a: float, line_b: float) -> float:
    """Angle between two lines (angles mod pi) [rad], in [0, pi/2]."""
    gap = abs(line_a - line_b) % math.pi
    return min(gap, math.pi - gap)


def nearest_plane(line: float, gamma_now: float) -> float:
    """The plane angle within +-180 deg nearest ``gamma_now`` whose deflection lies on ``line`` [rad].

    The deflection of beta_M > 0 at gamma is along (-cos gamma, sin gamma) (starboard,
    bottom), the line at angle pi - gamma; gamma and gamma +- pi give the same line, so the
    plane can rotate continuously through the vertical instead of jumping 180 deg.
    """
    base = math.pi - line
    k = round((gamma_now - base) / math.pi)
    gamma = base + k * math.pi
    if gamma > math.pi:
        gamma -= 2.0 * math.pi
    elif gamma < -math.pi:
        gamma += 2.0 * math.pi
    return gamma


def limited_line(line: float, max_tilt: float) -> float:
    """``line`` (from the horizontal, [0, pi)) limited to at most ``max_tilt`` from the horizontal."""
    if line <= max_tilt or line >= math.pi - max_tilt:
        return line
    return max_tilt if line < 0.5 * math.pi else math.pi - max_tilt


def oblique_choice(
    settings: DepthSettings, b_y: float, b_z: float, gamma_now: float, max_bias: float
) -> tuple[float, float]:
    """(gamma, bias) of the oblique law (module docstring, item 3) [rad].

    The wanted line is the demand's (b_y, b_z), tilted at most ``max_gamma`` from the
    horizontal and rounded to the grid; the running plane ``gamma_now`` is kept unless its line
    is a grid step or more further from the demand's than the wanted one. The new plane is the
    one nearest ``gamma_now`` on that line (:func:`nearest_plane`). A demand longer than
    ``max_bias`` is scaled down along its direction; the bias is the demand's projection on
    the plane's deflection.
    """
    magnitude = math.hypot(b_y, b_z)
    if magnitude > max_bias:  # the demand's direction kept
        b_y, b_z = b_y * max_bias / magnitude, b_z * max_bias / magnitude
    gamma = gamma_now
    if magnitude >= SMALLEST_DEPTH_BIAS:
        raw = line_angle(b_y, b_z)
        step, tilt = settings.gamma_step, settings.max_gamma
        wanted = (step * round(limited_line(raw, tilt) / step)) % math.pi
        wanted = limited_line(wanted, tilt)
        if line_gap(raw, plane_line(gamma_now)) - line_gap(raw, wanted) >= step - 1e-9:
            gamma = nearest_plane(wanted, gamma_now)
    t_y, t_z = deflection_direction(gamma)
    bias = b_y * t_y + b_z * t_z
    return gamma + 0.0, max(-max_bias, min(max_bias, bias))


def needs_vertical_control(z_vehicle: float, z_target: float, radius: float) -> bool:
    """Whether a leg needs depth control: a submerged target, or a depth change over half the radius."""
    return z_target > 0.5 * radius or abs(z_target - z_vehicle) > 0.5 * radius


def paper_leg_mode(settings_sharp_turn: float, heading_error: float, needs_depth: bool) -> str:
    """The ``paper`` law's one swimming mode for a leg (module docstring, item 3)."""
    if needs_depth and abs(heading_error) <= settings_sharp_turn:
        return DORSOVENTRAL
    return SIDEWAYS


def switch_mode(
    settings: DepthSettings, mode: str, heading_error: float, depth_error: float, time_in_mode: float
) -> str:
    """The ``switch`` law's swimming mode at an update (hysteresis and dwell)."""
    if mode == DORSOVENTRAL:
        if abs(heading_error) > settings.heading_out or abs(depth_error) < settings.depth_out:
            return SIDEWAYS
        return DORSOVENTRAL
    ready = time_in_mode >= settings.dwell
    if ready and abs(heading_error) < settings.heading_in and abs(depth_error) > settings.depth_in:
        return DORSOVENTRAL
    return SIDEWAYS


def oblique_law(
    settings: DepthSettings, b_y: float, b_z: float, gamma_now: float, frequency: float, max_bias: float
) -> FlappingParameters:
    """The ``oblique`` law's flapping parameters (plane and bias, :func:`oblique_choice`)."""
    gamma, bias = oblique_choice(settings, b_y, b_z, gamma_now, max_bias)
    return biased_law(nearest_mode(gamma), bias, frequency, gamma=gamma)


def plane_history(
    schedule: Sequence[tuple[float, FlappingParameters]], times: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The plane angle gamma [rad] in force at ``times`` [s] and whether a plane change is under way.

    Replays the flown requests (:func:`~bauv_cli.guidance.mission_log.flown_schedule`) through
    a :class:`~bauv_cli.propulsion.flapping.FlappingGenerator` exactly as the mission made them:
    between two requests the generator of the earlier one is in force. Returns (gamma,
    in_transition) arrays shaped like ``times``.
    """
    times = np.asarray(times, dtype=float)
    gamma = np.zeros_like(times)
    moving = np.zeros(times.shape, dtype=bool)
    t0, first = schedule[0]
    generator = FlappingGenerator.start(first, t0)
    edges = [float(t) for t, _ in schedule[1:]] + [math.inf]
    start = 0
    for k, end in enumerate(edges):
        stop = int(np.searchsorted(times, end, side="left"))
        for i in range(start, stop):
            segment = generator.segment_at(float(times[i]))
            gamma[i] = generator.reference(float(times[i])).gamma
            moving[i] = isinstance(segment, ModeTransition) and segment.t0 <= times[i] < segment.end
        start = stop
        if k + 1 < len(schedule):
            generator = generator.request(schedule[k + 1][1], schedule[k + 1][0])
    return gamma, moving


def runs_of(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last + 1) index pairs of the runs of True in ``mask``."""
    padded = np.concatenate(([False], np.asarray(mask, dtype=bool), [False]))
    changes = np.flatnonzero(padded[1:] != padded[:-1])
    return [(int(a), int(b)) for a, b in zip(changes[::2], changes[1::2], strict=True)]
