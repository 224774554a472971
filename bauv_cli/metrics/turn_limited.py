"""The turn-limited distance of a leg: the shortest arc-then-line path to the waypoint's circle.

A vehicle at (x, y) heading psi (NED: x north, y east, psi from x toward y) that turns at most
on a circle of radius R (its steady turning radius) reaches the acceptance disc of radius r
around the target (x_t, y_t) at the earliest by

1. turning on its starboard circle (centre at R to its right) or its port circle by an angle
   theta in [0, 2 pi), then
2. going straight until the line first touches the disc.

The length is R theta + t (t the straight part); the arc alone may enter the disc first (t = 0).
:func:`turn_limited_distance` minimises it over both sides and over theta:

* on a grid of theta (:data:`GRID_STEP`, vectorised), zoomed in around the best grid point
  (:data:`REFINE_ROUNDS` rounds of :data:`REFINE_POINTS` points over the two cells beside it);
* with the exact candidates the grid can miss when the disc is small: the line aimed at the
  target's centre (the stationary point of R theta + t: the heading leaves the circle along
  its tangent through the target) and the arc's own first entry into the disc.

A target inside the turning circle of one side (farther than r inside it) cannot be reached by
a line tangent to that circle (such a line lies outside the circle): on that side only the arc
itself can reach it, when it passes within r; otherwise the other side's turn reaches it (the
two circles touch at the vehicle and do not overlap, so a target is outside at least one).
A depth change dz stretches the planar length L into sqrt(L^2 + dz^2).

It is a lower bound of what the vehicle can fly along that family: the turn starts at once on
the steady circle (no entry transient, no speed loss in the turn). Pure numpy.
"""

from __future__ import annotations

import math

import numpy as np

from bauv_cli.guidance.los import arc_then_line

#: Step of the theta grid [rad] (0.05 deg).
GRID_STEP = math.radians(0.05)
#: Zoom rounds around the best grid point, and points per round.
REFINE_ROUNDS = 4
REFINE_POINTS = 101
#: Turning sides: +1 starboard (psi increasing), -1 port.
SIDES = (1.0, -1.0)


def _right_normal(heading: np.ndarray | float) -> np.ndarray:
    """Unit vector(s) to starboard of a heading (NED plane: x north, y east)."""
    return np.stack([-np.sin(heading), np.cos(heading)], axis=-1)


def _direction(heading: np.ndarray | float) -> np.ndarray:
    return np.stack([np.cos(heading), np.sin(heading)], axis=-1)


def arc_line_lengths(
    start: np.ndarray,
    psi: float,
    target: np.ndarray,
    radius: float,
    turn_radius: float,
    side: float,
    theta: np.ndarray,
) -> np.ndarray:
    """Length of turn theta on ``side`` then the straight line to the disc (inf if it misses).

    A turn that ends inside the disc counts as R theta (the line has no length), which is at
    least the arc's first entry (:func:`arc_entry_length`).
    """
    centre = start + side * turn_radius * _right_normal(psi)
    heading = psi + side * theta
    corner = centre - side * turn_radius * _right_normal(heading)  # (n, 2)
    to_target = target - corner
    along = np.sum(to_target * _direction(heading), axis=-1)
    gap2 = np.sum(to_target * to_target, axis=-1)
    offset2 = np.maximum(gap2 - along * along, 0.0)
    line = along - np.sqrt(np.maximum(radius * radius - offset2, 0.0))
    hits = (along > 0.0) & (offset2 <= radius * radius)
    line = np.where(gap2 <= radius * radius, 0.0, np.where(hits, line, np.inf))
    return turn_radius * theta + line


def arc_entry_length(
    start: np.ndarray, psi: float, target: np.ndarray, radius: float, turn_radius: float, side: float
) -> float:
    """Arc length until the turning circle itself first enters the disc (inf if it never does)."""
    centre = start + side * turn_radius * _right_normal(psi)
    span = float(np.hypot(*(target - centre)))
    if span < 1e-15:
        return math.inf  # the circle is concentric with the disc: all in or all out (start checked)
    # the half-angle at the centre between the two crossings, from the law of cosines written
    # as 1 - cos = 2 sin^2(half / 2) (exact for a small disc, where acos loses its digits)
    reach = (radius - turn_radius + span) * (radius + turn_radius - span)
    if reach < 0.0:
        return math.inf
    half = 2.0 * math.asin(min(math.sqrt(reach / (4.0 * turn_radius * span)), 1.0))
    # the vehicle's angle on the circle, seen from the centre, and the target's
    here = math.atan2(*(start - centre)[::-1])
    there = math.atan2(*(target - centre)[::-1])
    # the vehicle moves on the circle at +side rad per rad of turn
    entries = [(side * (there + sign * half - here)) % (2.0 * math.pi) for sign in (-1.0, 1.0)]
    return turn_radius * min(entries)


def aimed_length(
    start: np.ndarray, psi: float, target: np.ndarray, radius: float, turn_radius: float, side: float
) -> float:
    """The turn after which the line leaves the circle along its tangent through the target.

    The guidance's turn-then-straight path to the centre
    (:func:`~bauv_cli.guidance.los.arc_then_line`: R theta + l, l the tangent length
    sqrt(rho^2 - R^2)) less the radius r, where the line meets the disc; inf when the target is
    within R of the circle's centre or the tangent point is inside the disc (the arc entered it
    first).
    """
    centre = start + side * turn_radius * _right_normal(psi)
    gap = target - centre
    tangent2 = float(gap @ gap) - turn_radius**2
    if tangent2 <= 0.0 or tangent2 < radius**2:
        return math.inf
    x, y = float(start[0]), float(start[1])
    goal = (float(target[0]), float(target[1]))
    return arc_then_line(x, y, psi, goal, turn_radius, int(side)) - radius


def grid_minimum(
    start: np.ndarray, psi: float, target: np.ndarray, radius: float, turn_radius: float, side: float
) -> float:
    """The minimum over theta of :func:`arc_line_lengths` on one side: the grid, then the zoom."""
    theta = np.arange(0.0, 2.0 * math.pi, GRID_STEP)
    step = GRID_STEP
    for _ in range(REFINE_ROUNDS + 1):
        lengths = arc_line_lengths(start, psi, target, radius, turn_radius, side, theta)
        best = int(np.argmin(lengths))
        if not np.isfinite(lengths[best]):
            return math.inf
        centre_theta = float(theta[best])
        theta = np.linspace(max(centre_theta - step, 0.0), centre_theta + step, REFINE_POINTS)
        step = 2.0 * step / (REFINE_POINTS - 1)
    return float(lengths[best])


def turn_limited_distance(
    x: float,
    y: float,
    psi: float,
    target: tuple[float, ...] | np.ndarray,
    radius: float,
    turn_radius: float,
    dz: float = 0.0,
) -> float:
    """The shortest arc-then-line path from the pose to the target's acceptance disc [m].

    Parameters
    ----------
    x, y, psi
        Departure pose: position [m] (NED plane) and heading [rad].
    target
        The target (x_t, y_t) [m] (a third coordinate is ignored: pass ``dz``).
    radius
        The acceptance radius r [m].
    turn_radius
        The vehicle's steady turning radius R [m] (> 0).
    dz
        Depth change to the target [m]: the result is sqrt(L^2 + dz^2).

    Returns
    -------
    float
        The length (module docstring); 0 when the pose is inside the disc already.
    """
    start = np.array([x, y], dtype=float)
    goal = np.array(target[:2], dtype=float)
    if turn_radius <= 0.0 or radius < 0.0:
        raise ValueError("turn_radius must be > 0 and radius >= 0")
    if float(np.hypot(*(goal - start))) <= radius:
        planar = 0.0
    else:
        planar = min(
            min(
                grid_minimum(start, psi, goal, radius, turn_radius, side),
                aimed_length(start, psi, goal, radius, turn_radius, side),
                arc_entry_length(start, psi, goal, radius, turn_radius, side),
            )
            for side in SIDES
        )
    return math.hypot(planar, dz)
