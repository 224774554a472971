"""Flapping law of the caudal fin (Eq. 10, Table 3) and its generator for mid-run changes.

beta(t) = A_M sin(2 pi f t + phi) + b (Eq. 10) with the three cases of Table 3, in either
swimming mode: sideways (gamma = 0) or dorsoventral (gamma = 90 deg), alpha = 0 (Section 2.4).
Positive beta deflects the trailing edge to starboard (+y_b, sideways) or to the bottom
(+z_b, dorsoventral), as Table 3 names the cases; the mechanism's platform angle is
beta_M = beta_sign(mode) * beta (docs/model.md, "Propulsion: flapping law and mechanism").

Parameter changes never make beta jump: a request takes effect when the running law next
passes through the neutral position beta = 0 in a direction that does not reverse the fin
(the paper: "allowing the platform to reach a neutral position before receiving new
instructions"), and the new law's clock restarts there, so every Table 3 case starts at
beta = 0 exactly. A change of swimming mode inserts a smooth rotation of gamma with beta held
at 0. :class:`FlappingGenerator` is an immutable piecewise law: requests return a new
generator, and evaluating it (every integrator step) mutates nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

import numpy as np

from bauv_cli.config.errors import InputError
from bauv_cli.config.nomenclature import (
    CASE_ALIASES,
    DORSOVENTRAL,  # also re-exported: the mode names live in config.nomenclature
    MAX_FREQUENCY,
    MIN_FREQUENCY,
    SIDEWAYS,
    SWIMMING_MODES,
)
from bauv_cli.propulsion.kernels import LAW, SEGMENT_COLUMNS, TRANSITION

#: Largest fin deflection |beta| [deg] (Section 2.3.1: "a total range for beta from +-30 deg").
MAX_BETA_DEG = 30.0
#: Duration of a change of swimming mode (gamma rotates by 90 deg, beta held at 0) [s].
#: The paper gives none; 0.5 s is a quarter of the guidance period (docs/model.md).
MODE_SWITCH_DURATION = 0.5
#: Shortest change of plane angle [s]: a small rotation of gamma still stops the fin at the
#: neutral position and lasts at least this long (the quintic's peak gamma_ddot grows as
#: 1 / duration for a duration proportional to |delta gamma|; docs/model.md, "Oblique plane").
MIN_PLANE_CHANGE_DURATION = 0.1
#: Largest |gamma| a law may ask for [rad]: one full turn of the platform, [-180, 180] deg
#: (gamma and gamma + 180 deg are the same plane with beta reversed, so a law can rotate the
#: plane continuously through the vertical). The mechanism is regular over the whole turn:
#: the twist-locked limb Jacobian's condition number stays within 1.24-1.50 and the limbs
#: within 182-216 mm (tests/test_oblique_plane.py measures both).
MAX_PLANE_ANGLE = math.pi
#: Time tolerance of the neutral-position search [s].
NEUTRAL_TIME_TOLERANCE = 1e-9

#: Table 3: case -> (A_M [deg], phi [rad], b [deg]).
TABLE3: dict[int, tuple[float, float, float]] = {
    1: (30.0, 0.0, 0.0),
    2: (15.0, -0.5 * math.pi, 15.0),
    3: (15.0, 0.5 * math.pi, -15.0),
}


def mode_gamma(mode: str) -> float:
    """Platform angle gamma of a swimming mode [rad]: 0 sideways, pi/2 dorsoventral."""
    _check_mode(mode)
    return 0.0 if mode == SIDEWAYS else 0.5 * math.pi


def plane_beta_sign(gamma: float) -> float:
    """Sign s of beta_M = s beta in the plane at angle ``gamma`` [rad] (oblique planes) [-].

    A positive platform angle beta_M deflects the trailing edge along (0, -cos gamma,
    sin gamma) in body axes (port at gamma = 0, bottom at 90 deg). Positive beta is named as
    Table 3 names it at both ends and, in between, **toward the bottom** (+z_b): s = +1 for
    sin gamma > 0 (0 < gamma < 90 deg: port and down; 90-180 deg: starboard and down), s = -1
    for sin gamma <= 0 (gamma = 0: starboard; -90 < gamma < 0: starboard and down; -180 deg:
    port). So in every plane with a vertical component a positive beta pushes the trailing
    edge down, and in the horizontal one (gamma = 0) to starboard (docs/model.md, "Oblique
    plane"; tests/test_oblique_plane.py).
    """
    return 1.0 if math.sin(gamma) > 0.0 else -1.0


def nearest_mode(gamma: float) -> str:
    """The swimming mode closer to the plane at ``gamma`` [rad] (labels, |gamma| < 45 deg sideways)."""
    return SIDEWAYS if abs(math.sin(gamma)) < math.sqrt(0.5) else DORSOVENTRAL


def transition_duration_for(gamma_from: float, gamma_to: float) -> float:
    """Duration of a change of plane angle [s]: MODE_SWITCH_DURATION per 90 deg of rotation.

    At least :data:`MIN_PLANE_CHANGE_DURATION` (0 when the angle does not change).
    """
    delta = abs(gamma_to - gamma_from)
    if delta == 0.0:
        return 0.0
    return max(MIN_PLANE_CHANGE_DURATION, MODE_SWITCH_DURATION * delta / (0.5 * math.pi))


def beta_sign(mode: str) -> float:
    """Sign s of beta_M = s beta: -1 sideways, +1 dorsoventral [-].

    With the frames of Eqs. 16 and 19 kept literally, a positive platform angle beta_M swings
    the trailing edge to port in sideways mode but to the bottom in dorsoventral mode
    (checked in ``tests/test_mechanism.py``); Table 3 calls positive beta starboard/bottom.
    """
    _check_mode(mode)
    return -1.0 if mode == SIDEWAYS else 1.0


def _check_mode(mode: str) -> None:
    if mode not in SWIMMING_MODES:
        known = ", ".join(SWIMMING_MODES)
        raise ValueError(f"swimming mode {mode!r} is unknown; use one of {known}")


@dataclass(frozen=True)
class FlappingParameters:
    """Parameters of Eq. 10 in one swimming mode.

    Parameters
    ----------
    mode
        ``"sideways"`` or ``"dorsoventral"``; ``None`` only when off, meaning "keep the
        current mode".
    amplitude
        A_M [rad], 0 when off.
    frequency
        f [Hz], in [0.5, 5] unless off.
    phase
        phi [rad].
    bias
        b [rad].
    case
        The Table 3 case (1, 2, 3), or ``None`` for off or a custom law.
    gamma
        Plane angle [rad] overriding the mode's (0 sideways, pi/2 dorsoventral, oblique in
        between; negative: the planes whose positive beta goes starboard and down), in
        [-pi, pi]; ``None``: the mode's. Positive beta's direction: :func:`plane_beta_sign`.

    Raises
    ------
    ValueError
        |beta| could exceed 30 deg, f is outside [0.5, 5] Hz, beta(0) != 0 (every law must
        start at the neutral position, so that changes never make beta jump), or gamma is
        outside [-180, 180] deg.
    """

    mode: str | None
    amplitude: float
    frequency: float
    phase: float = 0.0
    bias: float = 0.0
    case: int | None = None
    gamma: float | None = None

    def __post_init__(self) -> None:
        if self.mode is not None:
            _check_mode(self.mode)
        if self.gamma is not None:
            if not math.isfinite(self.gamma):
                raise ValueError(f"flapping plane angle gamma = {self.gamma!r} must be finite")
            if abs(self.gamma) > MAX_PLANE_ANGLE * (1.0 + 1e-12):
                raise ValueError(
                    f"flapping plane angle gamma = {math.degrees(self.gamma):.4g} deg is outside "
                    "[-180, 180] deg (one turn of the platform holds every plane twice)"
                )
        for name in ("amplitude", "frequency", "phase", "bias"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"flapping {name} = {getattr(self, name)!r} must be finite")
        if self.amplitude < 0.0:
            raise ValueError(f"flapping amplitude A_M = {self.amplitude!r} rad must be >= 0")
        limit = math.radians(MAX_BETA_DEG)
        peak = self.amplitude + abs(self.bias)
        if peak > limit * (1.0 + 1e-12):
            raise ValueError(
                f"flapping range |A_M| + |b| = {math.degrees(peak):.3g} deg exceeds the "
                f"platform's {MAX_BETA_DEG:g} deg"
            )
        if self.is_off:
            if self.bias != 0.0:
                raise ValueError("flapping off holds beta at 0: the bias must be 0")
            return
        if self.mode is None:
            raise ValueError("a flapping law needs a swimming mode (sideways or dorsoventral)")
        if not MIN_FREQUENCY <= self.frequency <= MAX_FREQUENCY:
            raise ValueError(
                f"flapping frequency f = {self.frequency:g} Hz is outside the mechanism's "
                f"[{MIN_FREQUENCY:g}, {MAX_FREQUENCY:g}] Hz"
            )
        start = self.amplitude * math.sin(self.phase) + self.bias
        if abs(start) > 1e-9:
            raise ValueError(
                f"flapping law starts at beta = {math.degrees(start):.3g} deg; every law must "
                "start at the neutral position beta = 0 (A_M sin(phi) + b = 0)"
            )

    @property
    def is_off(self) -> bool:
        """Whether beta is held at 0."""
        return self.amplitude == 0.0

    @property
    def plane_angle(self) -> float:
        """The plane angle gamma this law flaps in [rad] (the mode's unless ``gamma`` is set)."""
        if self.gamma is not None:
            return self.gamma
        return mode_gamma(self.mode or SIDEWAYS)

    @property
    def plane_sign(self) -> float:
        """Sign s of beta_M = s beta in this law's plane [-] (the mode's unless ``gamma`` is set)."""
        if self.gamma is not None:
            return plane_beta_sign(self.gamma)
        return beta_sign(self.mode or SIDEWAYS)

    @property
    def omega(self) -> float:
        """Angular frequency 2 pi f [rad/s]."""
        return 2.0 * math.pi * self.frequency

    def start_direction(self) -> int:
        """Direction in which beta leaves 0 at the law's start: +1, -1, or 0 when off."""
        if self.is_off:
            return 0
        cos_phi = math.cos(self.phase)
        if abs(cos_phi) > 1e-9:  # beta_dot(0) = A w cos(phi)
            return 1 if cos_phi > 0.0 else -1
        return 1 if math.sin(self.phase) < 0.0 else -1  # beta_ddot(0) = -A w^2 sin(phi)


def flapping_case(mode: str, case: int | str, frequency: float) -> FlappingParameters:
    """Parameters of a Table 3 case.

    Parameters
    ----------
    mode
        ``"sideways"`` or ``"dorsoventral"``.
    case
        1, 2, 3, or an alias: full/starboard/port (sideways), full/bottom/top (dorsoventral).
    frequency
        f [Hz], in [0.5, 5].

    Raises
    ------
    ValueError
        Unknown mode or case, or frequency out of range.
    """
    _check_mode(mode)
    aliases = CASE_ALIASES[mode]
    if isinstance(case, str) and not case.isdigit():
        if case not in aliases:
            raise ValueError(
                f"flapping case {case!r} is unknown in {mode} mode; use 1, 2, 3 or " + ", ".join(aliases)
            )
        number = aliases[case]
    else:
        number = int(case)
        if number not in TABLE3:
            raise ValueError(f"flapping case {case!r} is not a case of Table 3 (1, 2 or 3)")
    amplitude_deg, phase, bias_deg = TABLE3[number]
    return FlappingParameters(
        mode=mode,
        amplitude=math.radians(amplitude_deg),
        frequency=float(frequency),
        phase=phase,
        bias=math.radians(bias_deg),
        case=number,
    )


def flapping_off(mode: str | None = None) -> FlappingParameters:
    """Beta held at 0 (``mode`` None keeps the current swimming mode)."""
    return FlappingParameters(mode=mode, amplitude=0.0, frequency=0.0)


def flapping_parameters(
    mode: str,
    case: int | str | None = None,
    frequency: float | None = None,
    *,
    file: str | Path | None = None,
    field: str = "",
) -> FlappingParameters:
    """Parameters from a schedule entry (``mode``, ``case``, ``frequency``).

    ``mode`` may be ``"off"`` (case and frequency are then ignored). When ``file`` or
    ``field`` is given the request came from a file, and a bad value raises
    :class:`InputError` naming them; otherwise :class:`ValueError`.
    """
    try:
        if mode == "off":
            return flapping_off()
        if case is None or frequency is None:
            raise ValueError(f"{mode} flapping needs a case and a frequency")
        return flapping_case(mode, case, float(frequency))
    except ValueError as exc:
        if file is not None or field:
            raise InputError(file, field, str(exc)) from None
        raise


class FlappingReference(NamedTuple):
    """Desired fin motion at one instant.

    beta, beta_dot, beta_ddot [rad, rad/s, rad/s^2] (Eq. 10 and its derivatives); gamma and
    its derivatives (the swimming mode); beta_sign s with beta_M = s beta [-].
    """

    beta: float
    beta_dot: float
    beta_ddot: float
    gamma: float
    gamma_dot: float
    gamma_ddot: float
    beta_sign: float


@dataclass(frozen=True)
class FlappingLaw:
    """Eq. 10 running with its clock started at ``t0`` [s]: beta(t0) = 0."""

    params: FlappingParameters
    t0: float
    # per law, for evaluate (hot path): gamma [rad], beta_sign [-], omega = 2 pi f [rad/s]
    _constants: tuple[float, float, float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        params = replace(self.params, mode=self.mode)
        constants = (params.plane_angle, params.plane_sign, self.params.omega)
        object.__setattr__(self, "_constants", constants)

    @property
    def mode(self) -> str:
        """Swimming mode of this law."""
        return self.params.mode or SIDEWAYS

    @property
    def gamma(self) -> float:
        """Plane angle of this law [rad]."""
        return self._constants[0]

    @property
    def sign(self) -> float:
        """Sign s of beta_M = s beta of this law [-]."""
        return self._constants[1]

    def evaluate(self, t: float) -> FlappingReference:
        """Beta and its analytic derivatives at time ``t`` [s] (Eq. 10)."""
        p = self.params
        gamma, sign, w = self._constants
        a = p.amplitude
        if a == 0.0:  # off (FlappingParameters.is_off)
            return FlappingReference(0.0, 0.0, 0.0, gamma, 0.0, 0.0, sign)
        theta = w * (t - self.t0) + p.phase
        s, c = math.sin(theta), math.cos(theta)
        return FlappingReference(a * s + p.bias, a * w * c, -a * w * w * s, gamma, 0.0, 0.0, sign)

    def next_neutral_time(self, t: float, direction: int = 0) -> float:
        """Earliest time >= t [s] at which beta = 0 and the fin is not moving against ``direction``.

        ``direction`` +1 accepts upward passages (beta_dot >= 0), -1 downward ones, 0 any; a
        passage with beta_dot = 0 (the biased cases touch 0 at their extreme) suits every
        direction. Off: ``t`` itself.
        """
        p = self.params
        if p.is_off:
            return t
        w = p.omega
        x = max(-1.0, min(1.0, -p.bias / p.amplitude))
        base = math.asin(x)
        if abs(x) > 1.0 - 1e-9:
            roots = [base]  # tangent: one stationary zero per period
        else:
            roots = []
            if direction >= 0:
                roots.append(base)  # upward passage, beta_dot = A w cos > 0
            if direction <= 0:
                roots.append(math.pi - base)  # downward passage
        theta_now = w * (t - self.t0) + p.phase - w * NEUTRAL_TIME_TOLERANCE
        best = math.inf
        for root in roots:
            k = math.ceil((theta_now - root) / (2.0 * math.pi))
            best = min(best, self.t0 + (root + 2.0 * math.pi * k - p.phase) / w)
        return best


@dataclass(frozen=True)
class ModeTransition:
    """Change of swimming mode: beta held at 0, gamma rotates smoothly (quintic).

    gamma(s) = gamma_from + (gamma_to - gamma_from)(10 s^3 - 15 s^4 + 6 s^5), s = (t - t0)/T,
    so gamma_dot and gamma_ddot are zero at both ends.
    """

    mode_from: str
    mode_to: str
    t0: float
    duration: float
    #: Plane angles at the ends [rad] (None: the modes'), and the sign of the law that follows.
    gamma_from: float | None = None
    gamma_to: float | None = None
    sign_to: float | None = None

    @property
    def mode(self) -> str:
        """The mode reached at the end of the transition."""
        return self.mode_to

    @property
    def start_gamma(self) -> float:
        """Plane angle at the start [rad]."""
        return mode_gamma(self.mode_from) if self.gamma_from is None else self.gamma_from

    @property
    def gamma(self) -> float:
        """Plane angle at the end [rad] (the plane of the law that follows)."""
        return mode_gamma(self.mode_to) if self.gamma_to is None else self.gamma_to

    @property
    def sign(self) -> float:
        """Sign s of the law that follows [-]."""
        return beta_sign(self.mode_to) if self.sign_to is None else self.sign_to

    @property
    def end(self) -> float:
        """Time at which the transition is complete [s]."""
        return self.t0 + self.duration

    def evaluate(self, t: float) -> FlappingReference:
        """Beta (0) and gamma with its derivatives at time ``t`` [s]."""
        g0, g1 = self.start_gamma, self.gamma
        delta, big_t = g1 - g0, self.duration
        s = min(1.0, max(0.0, (t - self.t0) / big_t))
        inside = 0.0 < s < 1.0
        s2 = s * s
        gamma = g0 + delta * s2 * s * (10.0 - 15.0 * s + 6.0 * s2)
        gamma_dot = delta / big_t * 30.0 * s2 * (1.0 - s) ** 2 if inside else 0.0
        gamma_ddot = delta / big_t**2 * 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) if inside else 0.0
        return FlappingReference(0.0, 0.0, 0.0, gamma, gamma_dot, gamma_ddot, self.sign)


Segment = FlappingLaw | ModeTransition


@dataclass(frozen=True)
class FlappingGenerator:
    """Immutable piecewise flapping law: the running segment and any scheduled ones.

    ``segments`` are ordered by start time ``t0``; at time t the last segment with
    ``t0 <= t`` is in force. Build with :meth:`start`, change with :meth:`request`.
    """

    segments: tuple[Segment, ...]

    def __post_init__(self) -> None:
        if not self.segments:
            raise ValueError("a flapping generator needs at least one segment")

    @classmethod
    def start(cls, params: FlappingParameters, t0: float = 0.0) -> FlappingGenerator:
        """Return a generator running ``params`` from ``t0`` [s] (off with no mode: sideways)."""
        if params.mode is None:
            params = replace(params, mode=SIDEWAYS)
        return cls((FlappingLaw(params, float(t0)),))

    @cached_property
    def packed(self) -> np.ndarray:
        """The segments as the compiled kernels read them (:func:`pack_generator`)."""
        return pack_generator(self)

    def segment_at(self, t: float) -> Segment:
        """Return the segment in force at time ``t`` [s]."""
        for segment in reversed(self.segments):
            if segment.t0 <= t:
                return segment
        return self.segments[0]

    def reference(self, t: float) -> FlappingReference:
        """Desired beta, gamma and their derivatives at time ``t`` [s] (hot path)."""
        return self.segment_at(t).evaluate(t)

    def parameters_at(self, t: float) -> FlappingParameters | None:
        """Parameters in force at ``t`` [s]; ``None`` during a change of mode."""
        segment = self.segment_at(t)
        return segment.params if isinstance(segment, FlappingLaw) else None

    def switch_times(self) -> tuple[float, ...]:
        """Start times of every segment after the first [s] (for integrator break points)."""
        return tuple(segment.t0 for segment in self.segments[1:])

    def request(
        self,
        params: FlappingParameters,
        t: float,
        *,
        transition_duration: float | None = None,
    ) -> FlappingGenerator:
        """Return a generator in which ``params`` take over at the next suitable neutral point.

        The running law (the one in force at ``t`` [s]) continues until beta next passes 0 in
        a direction that does not reverse the fin: for a law starting upward (cases 1 and 2)
        an upward passage, for case 3 a downward one, any passage for off or a change of mode;
        stationary zeros (the biased cases) suit all. The new law's clock starts there. Any
        earlier request not yet in force is replaced. A request equal to the running law
        cancels pending requests and changes nothing else. A change of plane angle (of
        swimming mode, or of ``gamma``) holds beta at 0 while gamma rotates for
        ``transition_duration`` [s] (default: :func:`transition_duration_for`,
        MODE_SWITCH_DURATION per 90 deg).
        """
        current = self.segment_at(t)
        if params.mode is None:
            params = replace(params, mode=current.mode)
        if isinstance(current, FlappingLaw) and current.params == params:
            return FlappingGenerator((current,))
        gamma_to = params.plane_angle
        changes_mode = gamma_to != current.gamma
        if transition_duration is None:
            transition_duration = transition_duration_for(current.gamma, gamma_to)
        elif changes_mode and not (math.isfinite(transition_duration) and transition_duration > 0.0):
            raise ValueError(f"transition_duration = {transition_duration!r} s must be > 0")
        if isinstance(current, ModeTransition):
            t_star = max(current.end, t)
        else:
            direction = 0 if changes_mode else params.start_direction()
            t_star = current.next_neutral_time(t, direction)
        segments: list[Segment] = [current]
        if changes_mode:
            segments.append(
                ModeTransition(
                    current.mode, params.mode, t_star, transition_duration,
                    gamma_from=current.gamma, gamma_to=gamma_to, sign_to=params.plane_sign,
                )
            )  # fmt: skip
            t_star += transition_duration
        segments.append(FlappingLaw(params, t_star))
        return FlappingGenerator(tuple(segments))


def pack_generator(generator: FlappingGenerator) -> np.ndarray:
    """The generator's segments as the compiled kernels read them, one row each.

    Columns in :data:`~bauv_cli.propulsion.kernels.SEGMENT_COLUMNS` order (read-only array).
    """
    table = np.zeros((len(generator.segments), len(SEGMENT_COLUMNS)))
    for row, segment in zip(table, generator.segments, strict=True):
        row[1] = segment.t0
        if isinstance(segment, FlappingLaw):
            p = segment.params
            row[0], row[2], row[3], row[4], row[5] = LAW, p.amplitude, p.omega, p.phase, p.bias
            row[6], row[7] = segment.gamma, segment.sign
        else:
            row[0], row[6], row[8] = TRANSITION, segment.start_gamma, segment.gamma
            row[7], row[9] = segment.sign, segment.duration
    table.flags.writeable = False
    return table
