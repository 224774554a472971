"""Line-of-sight path following (law ``los``, beyond the paper): pure functions.

The paper steers the heading at the active waypoint (Eqs. 51-52, Figure 10). The ``los`` law
follows the straight leg from the previous waypoint (the start for the first leg) to the active
one instead, as a path-following AUV does (Fossen 2021, *Handbook of Marine Craft
Hydrodynamics and Motion Control*, 2nd ed., Section 12.4: LOS and integral LOS guidance):

1. **Leg frame.** With the leg's direction pi_p, the along-track distance s and the
   cross-track error y_e = -(x - x_k) sin pi_p + (y - y_k) cos pi_p (> 0: to starboard of the
   leg, NED).
2. **Course command (ILOS).** chi_d = pi_p - atan((y_e + kappa y_int) / Delta), the
   lookahead Delta from the vehicle's turning radius; y_int integrates
   U Delta y_e / (Delta^2 + (y_e + kappa y_int)^2) (Fossen's ILOS, bounded, and clamped so
   that kappa y_int never exceeds Delta: anti-windup). Within Delta of the waypoint's foot on
   the leg the lookahead point is the waypoint itself (pure pursuit of the centre), so the
   vehicle ends the leg heading at the waypoint, not past it.
3. **Heading command (crab).** The course over ground is what the leg needs; in a current the
   heading must differ from it: psi_d = chi_d - asin(V_c sin(beta_c - chi_d) / U) with the
   current V_c toward beta_c and the speed through the water U (the triangle of velocities).
   The current is the guidance's estimate (:func:`current_estimate`, from the velocity over
   ground, as a DVL or GNSS gives it) unless ``current_known``.
4. **Heading controller.** The bias b = clip(k_e (e - T_lead r_mean), +-b_max) on the heading
   error e = psi_d - psi predicted ``lead_time`` ahead (as the paper law predicts it: the hull
   keeps turning about a second after the bias stops; T_lead comes from the vehicle's
   time to 90 deg), at the cruise frequency, or the turn frequency when |e| exceeds
   ``sharp_turn`` or the command brakes a fast turn
   (:func:`~bauv_cli.guidance.rules.los_frequency`).
5. **Turn anticipation.** In the last lead time before a waypoint it is on course to pass, the
   law already steers for the next leg (``_Mission.steering_leg`` in
   :mod:`bauv_cli.guidance.mission`).
6. **No orbit.** A target inside the turning circle on the side the command turns to
   (:func:`~bauv_cli.guidance.rules.inside_turning_circle`) is first opened by swimming
   straight, as the paper law does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from bauv_cli.propulsion.flapping import FlappingParameters
from bauv_cli.simulation.waypoints import wrap_angle

#: Turning radius the los law plans its turns with, in steady turning radii [-]: the turn's
#: entry transient flies wider than the steady circle (docs/model.md, "The los law").
PLANNING_RADII = 1.3
#: Distance to which the los law opens a waypoint it cannot turn to, in planning radii [-].
OPEN_RADII = 3.0
#: Course error beyond which the side of a sharp turn is the side of the shorter
#: turn-then-straight path to the waypoint rather than the sign of the error [rad].
AMBIGUOUS_TURN = math.radians(150.0)
#: Largest crab angle the heading command takes [rad] (a current faster than the vehicle
#: across the leg cannot be crabbed out: the command then heads straight into it).
MAX_CRAB = math.radians(80.0)


@dataclass(frozen=True)
class LegFrame:
    """A straight leg from ``start`` to ``target`` (horizontal, SI).

    Attributes
    ----------
    x0, y0
        Start of the leg [m].
    x1, y1
        The waypoint [m].
    direction
        pi_p, the leg's direction from north toward east [rad].
    length
        Horizontal length [m].
    """

    x0: float
    y0: float
    x1: float
    y1: float
    direction: float
    length: float

    @classmethod
    def between(cls, start: tuple[float, float], target: tuple[float, float]) -> LegFrame:
        """The leg from ``start`` (x, y) to ``target`` (x, y)."""
        dx, dy = target[0] - start[0], target[1] - start[1]
        return cls(start[0], start[1], target[0], target[1], math.atan2(dy, dx), math.hypot(dx, dy))

    def along_and_cross(self, x: float, y: float) -> tuple[float, float]:
        """(s, y_e): along-track distance from the start and cross-track error (> 0 starboard) [m]."""
        c, s = math.cos(self.direction), math.sin(self.direction)
        dx, dy = x - self.x0, y - self.y0
        return dx * c + dy * s, -dx * s + dy * c


def los_course(leg: LegFrame, x: float, y: float, lookahead: float, offset: float = 0.0) -> float:
    """The ILOS course command chi_d [rad] at (x, y) (module docstring, item 2).

    ``offset`` is the integral term kappa y_int [m]. Once the along-track distance left is less
    than ``lookahead`` the command points at the waypoint (pure pursuit), without the offset.
    """
    along, cross = leg.along_and_cross(x, y)
    if leg.length - along <= lookahead:
        return math.atan2(leg.y1 - y, leg.x1 - x)
    return wrap_angle(leg.direction - math.atan((cross + offset) / lookahead))


def integral_step(integral: float, cross: float, lookahead: float, kappa: float, distance: float) -> float:
    """y_int [m] after ``distance`` = U dt [m] swum of Fossen's ILOS law, with anti-windup.

    dy_int/dt = U Delta y_e / (Delta^2 + (y_e + kappa y_int)^2): the rate falls as the
    corrected error grows, and |kappa y_int| is clamped to the lookahead (a 45 deg course bias).
    """
    if kappa <= 0.0:
        return 0.0
    rate = lookahead * cross / (lookahead * lookahead + (cross + kappa * integral) ** 2)
    bound = lookahead / kappa
    return max(-bound, min(bound, integral + rate * distance))


def crab_heading(course: float, current: tuple[float, float], speed: float) -> float:
    """The heading psi_d that makes good ``course`` [rad] in ``current`` (v_x, v_y) [m/s].

    psi_d = chi_d - asin(V_c sin(beta_c - chi_d) / U) (module docstring, item 3), the crab
    angle limited to :data:`MAX_CRAB`; ``speed`` U is the speed through the water [m/s].
    """
    if speed <= 0.0:
        return course
    across = -current[0] * math.sin(course) + current[1] * math.cos(course)  # V_c sin(beta_c - chi_d)
    ratio = max(-math.sin(MAX_CRAB), min(math.sin(MAX_CRAB), across / speed))
    return wrap_angle(course - math.asin(ratio))


def current_estimate(
    previous: tuple[float, float],
    ground_velocity: tuple[float, float],
    heading: float,
    speed: float,
    weight: float,
) -> tuple[float, float]:
    """The guidance's estimate of the current after one update (v_x, v_y) [m/s].

    The mean velocity over ground of the last period (position change over time, as a DVL or
    GNSS fix gives it) minus the velocity through the water along the mean heading (the
    vehicle's own speed log), low-pass filtered: new = previous + weight (measured - previous),
    ``weight`` in [0, 1] (0: keep the estimate, e.g. in a turn, where the hull's drift angle
    would read as a current).
    """
    measured_x = ground_velocity[0] - speed * math.cos(heading)
    measured_y = ground_velocity[1] - speed * math.sin(heading)
    return (
        previous[0] + weight * (measured_x - previous[0]),
        previous[1] + weight * (measured_y - previous[1]),
    )


def turn_centre(x: float, y: float, psi: float, radius: float, side: int) -> tuple[float, float]:
    """Centre of the turning circle of ``radius`` on ``side`` (+1 starboard): p + side R n [m]."""
    return x - side * radius * math.sin(psi), y + side * radius * math.cos(psi)


def turn_centre_distance(
    x: float, y: float, psi: float, target: tuple[float, float], radius: float, side: int
) -> float:
    """Distance from the centre of the turning circle on ``side`` to ``target`` [m]."""
    cx, cy = turn_centre(x, y, psi, radius, side)
    return math.hypot(target[0] - cx, target[1] - cy)


def arc_then_line(
    x: float, y: float, psi: float, target: tuple[float, float], radius: float, side: int
) -> float:
    """Length of the turn-then-straight path to ``target`` on one side [m] (inf if none).

    The vehicle at (x, y) heading ``psi`` turns on a circle of ``radius`` R to ``side`` (+1:
    starboard, psi growing; -1: port) until it heads at the target, then goes straight. With
    the circle's centre c = p + side R n (n = (-sin psi, cos psi), starboard), the target at
    distance d_c and bearing beta from c, the departure heading is beta + side asin(R / d_c)
    and the length R theta + sqrt(d_c^2 - R^2); a target inside the circle (d_c < R) has none.
    """
    cx, cy = turn_centre(x, y, psi, radius, side)
    wx, wy = target[0] - cx, target[1] - cy
    centre_distance = math.hypot(wx, wy)
    if centre_distance <= radius:
        return math.inf
    departure = math.atan2(wy, wx) + side * math.asin(radius / centre_distance)
    arc = (side * (departure - psi)) % (2.0 * math.pi)
    if arc > 2.0 * math.pi - 1e-9:  # dead ahead, one rounding below the heading: no arc
        arc = 0.0
    return radius * arc + math.sqrt(centre_distance**2 - radius**2)


def shorter_turn_side(x: float, y: float, psi: float, target: tuple[float, float], radius: float) -> int:
    """The side (+1 starboard, -1 port) whose turn-then-straight path to ``target`` is shorter."""
    starboard = arc_then_line(x, y, psi, target, radius, 1)
    port = arc_then_line(x, y, psi, target, radius, -1)
    return 1 if starboard <= port else -1


def committed_error(error: float, side: int) -> float:
    """The heading error ``error`` [rad] measured the way round of ``side`` (0: as it is)."""
    if side == 0 or error * side >= 0.0:
        return error
    return error + side * 2.0 * math.pi


def is_straight(command: FlappingParameters, max_bias: float) -> bool:
    """Whether a command swims nearly straight (|b| under a fifth of the largest bias)."""
    return abs(command.bias) <= 0.2 * max_bias
