"""A vehicle's vertical authority, and the missions whose depths it cannot reach (issue 19, item 1).

The vertical authority is the largest net buoyancy B - W against which the vehicle still dives:
the largest steady downward force its fin and its hull's lift make, over its trims. It is
measured, not assumed, by a short trial on copies of the vehicle (docs/model.md, "Vertical
authority and refused depths (issue 19, item 1)"):

* a copy with B := W + F (everything else the vehicle's) starts level and at rest at a depth
  of 8 hull lengths (well clear of the surface), flapping dorsoventrally with the bias that
  dives (of ``bottom`` and ``top``, the one with the larger depth rate when F = 0, at the turn
  frequency) at the frequency that dives best (of :data:`PAPER_FREQUENCIES`, Froude-scaled
  and up to the turn frequency, those that dive when F = 0, the one with the largest depth
  rate at the probe buoyancy F = 2 % of W);
* after 15 s (Froude-scaled; the dorsoventral yaw instability sets in after ~16 s from rest)
  it "still dives" when its depth rate, fitted over the last two whole strokes, is positive;
* a bisection on F gives the largest F for which it still dives: the authority [N].

The figures are cached like the turning-circle trial's
(:func:`~bauv_cli.guidance.characteristics.vehicle_characteristics`): by a hash of the vehicle
and the package version, in the same cache directory. :func:`depth_feasibility` then compares a
mission's net buoyancy with the authority.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.config.mission import Depth, Mission
from bauv_cli.config.nomenclature import DORSOVENTRAL, MIN_FREQUENCY
from bauv_cli.config.overrides import replaced
from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.hydrostatics import floating_depth, hull_slices
from bauv_cli.guidance.characteristics import (
    cache_directory,
    cache_key,
    read_cached,
    trial_frequencies,
    write_cached,
)
from bauv_cli.guidance.maneuver import PAPER_LENGTH
from bauv_cli.propulsion.flapping import flapping_parameters
from bauv_cli.simulation.cache import sources_fingerprint
from bauv_cli.simulation.integrator import SimulationSettings
from bauv_cli.simulation.swim import build_swim_model, run_swim

#: The trial's duration on the paper's hull [s] (Froude-scaled to others).
TRIAL_DURATION = 15.0
#: The trial's starting depth in hull lengths [-].
TRIAL_DEPTH_LENGTHS = 8.0
#: Whole strokes at the end of the trial over which the depth rate is fitted [-].
RATE_STROKES = 2
#: Bisection steps once the authority is bracketed (the bracket shrinks 2^-14) [-].
BISECTION_STEPS = 14
#: A mission is refused when its net buoyancy exceeds the authority by more than this
#: fraction of it; within it, it is flown (and an unreached one says the buoyancy) [-].
MARGIN = 0.25
#: The flapping frequencies the trial scans on the paper's hull [Hz] (Froude-scaled to others,
#: and no higher than the vehicle's turn frequency, the fastest its guidance flaps): 2.5 to
#: 3.5 Hz by 0.25 Hz. Faster strokes dive harder at first and then pitch back up within the
#: trial's window: no steady force (docs/model.md, "Vertical authority and refused depths").
PAPER_FREQUENCIES = tuple(2.5 + 0.25 * k for k in range(5))
#: The probe buoyancy that ranks the frequencies, as a fraction of W [-] (0.78 N on the paper's
#: vehicle: near the authority, where the ranking matters, rather than at F = 0).
PROBE_FRACTION = 0.02
#: The dorsoventral biases the trial tries (Table 3's names).
DIVE_CASES = ("bottom", "top")
#: Revision of the trial's design: bump it when the trial changes in a way its constants
#: above do not show (the key also holds those constants and the physics' source).
TRIAL_REVISION = "vertical-authority/2"
#: The package folders and modules whose source the trial's result depends on.
PHYSICS_SOURCES = (
    "bauv_cli.dynamics", "bauv_cli.propulsion", "bauv_cli.simulation", "bauv_cli.coefficients",
    "bauv_cli.hull", "bauv_cli.guidance.vertical",
)  # fmt: skip
#: In-process cache: vehicle key -> authority.
_MEMORY: dict[str, VerticalAuthority] = {}


@dataclass(frozen=True)
class VerticalAuthority:
    """What the vertical-authority trial measured on one vehicle (SI; angles in degrees).

    Attributes
    ----------
    authority
        The largest net buoyancy B - W against which the vehicle still dives [N].
    frequency
        The flapping frequency that dives best [Hz].
    duration
        The trial's duration [s].
    start_depth
        Its starting depth [m].
    dive_case
        Table 3's number of the dorsoventral bias that dives (2 bottom, 3 top).
    pitch_deg
        The nose-down pitch reached at the end of the trial at B - W = authority [deg] (> 0 down).
    speed
        The speed through the water then [m/s].
    runs
        How many swims the trial took.
    """

    authority: float
    frequency: float
    duration: float
    start_depth: float
    dive_case: float
    pitch_deg: float
    speed: float
    runs: float


def _swim(vehicle: Vehicle, net_buoyancy: float, case: str, frequency: float, duration: float) -> tuple:
    """Depth rate [m/s] over the last strokes, nose-down pitch [deg] and speed [m/s] at the end.

    A swim that stops (it diverges, pitches to the Euler singularity, leaves the water) does
    not dive: its rate is -inf.
    """
    copy = replaced(vehicle, {"mass.B": vehicle.mass.W + net_buoyancy})
    depth = TRIAL_DEPTH_LENGTHS * vehicle.hull.l
    model = build_swim_model(copy)
    eta0 = [0.0, 0.0, depth, 0.0, 0.0, 0.0]
    schedule = [(0.0, flapping_parameters(DORSOVENTRAL, case, frequency))]
    try:
        result = run_swim(model, eta0, [0.0] * 6, schedule, SimulationSettings(duration=duration))
    except SimulationError:
        return -math.inf, math.nan, math.nan
    time, states = result.time, result.states
    window = time >= duration - RATE_STROKES / frequency
    rate = float(np.polyfit(time[window], states[window, 2], 1)[0])
    final = result.final_state
    return rate, -math.degrees(float(final[4])), float(math.hypot(final[6], final[8]))


def trial_frequency_grid(vehicle: Vehicle) -> tuple[float, ...]:
    """The frequencies the trial scans [Hz]: :data:`PAPER_FREQUENCIES` scaled, up to the turn frequency."""
    scale = math.sqrt(PAPER_LENGTH / vehicle.hull.l)
    turn = trial_frequencies(vehicle)[1]
    scaled = {min(turn, max(MIN_FREQUENCY, round(f * scale, 6))) for f in PAPER_FREQUENCIES}
    return tuple(sorted(scaled))


def _dive_setting(vehicle: Vehicle, duration: float) -> tuple[str, float, int]:
    """The bias and frequency that dive best against a probe buoyancy, and the swims it took."""
    turn = trial_frequencies(vehicle)[1]
    rates = {name: _swim(vehicle, 0.0, name, turn, duration)[0] for name in DIVE_CASES}
    case = max(DIVE_CASES, key=rates.__getitem__)
    if rates[case] == -math.inf:
        raise SimulationError(
            f"vertical-authority trial of {vehicle.name}: every neutrally buoyant dorsoventral "
            f"swim at {turn:g} Hz stopped before {duration:g} s (see docs/model.md, 'Vertical "
            "authority and refused depths')"
        )
    probe = PROBE_FRACTION * vehicle.mass.W
    best, frequency, swims = -math.inf, turn, len(DIVE_CASES)
    for candidate in trial_frequency_grid(vehicle):
        swims += 1
        if _swim(vehicle, 0.0, case, candidate, duration)[0] <= 0.0:
            continue  # does not dive even when neutrally buoyant
        swims += 1
        rate = _swim(vehicle, probe, case, candidate, duration)[0]
        if rate > best:
            best, frequency = rate, candidate
    return case, frequency, swims


def measure_authority(vehicle: Vehicle) -> VerticalAuthority:
    """Fly the vertical-authority trial on ``vehicle`` (no cache; module docstring)."""
    duration = round(TRIAL_DURATION * math.sqrt(vehicle.hull.l / PAPER_LENGTH), 3)
    case, frequency, runs = _dive_setting(vehicle, duration)
    runs += 1
    found = _swim(vehicle, 0.0, case, frequency, duration)
    low, high = 0.0, PROBE_FRACTION * vehicle.mass.W
    if found[0] > 0.0:
        while True:  # bracket: double until it no longer dives, at most up to W
            runs += 1
            outcome = _swim(vehicle, high, case, frequency, duration)
            if outcome[0] <= 0.0:
                break
            low, found = high, outcome
            if high >= vehicle.mass.W:  # dives against a buoyancy of its own weight: W, at least
                return _authority(vehicle, low, frequency, duration, case, found, runs)
            high = min(2.0 * high, vehicle.mass.W)
        for _ in range(BISECTION_STEPS):
            middle = 0.5 * (low + high)
            outcome = _swim(vehicle, middle, case, frequency, duration)
            runs += 1
            if outcome[0] > 0.0:
                low, found = middle, outcome
            else:
                high = middle
    return _authority(vehicle, low, frequency, duration, case, found, runs)


def _authority(
    vehicle: Vehicle, authority: float, frequency: float, duration: float, case: str, found: tuple, runs: int
) -> VerticalAuthority:
    return VerticalAuthority(
        authority, frequency, duration, TRIAL_DEPTH_LENGTHS * vehicle.hull.l,
        float(2 + DIVE_CASES.index(case)), found[1], found[2], float(runs),
    )  # fmt: skip


@cache
def physics_fingerprint() -> str:
    """sha256 of the source of the modules the trial's result depends on (:data:`PHYSICS_SOURCES`)."""
    return sources_fingerprint(PHYSICS_SOURCES)


def trial_key(vehicle: Vehicle) -> str:
    """The cache key of the trial: the vehicle, the package version, the trial and the physics."""
    constants = (
        TRIAL_REVISION, TRIAL_DURATION, TRIAL_DEPTH_LENGTHS, RATE_STROKES, BISECTION_STEPS,
        PAPER_FREQUENCIES, PROBE_FRACTION, DIVE_CASES, physics_fingerprint(),
    )  # fmt: skip
    return hashlib.sha256(f"{cache_key(vehicle)}\n{constants!r}".encode()).hexdigest()


def _plausible(found: VerticalAuthority | None) -> VerticalAuthority | None:
    """A cached result whose figures make sense (else None: measure again)."""
    if found is None or found.authority < 0.0 or found.frequency <= 0.0 or found.duration <= 0.0:
        return None
    if found.dive_case not in (2.0, 3.0) or found.runs < 1.0:
        return None
    return found


def is_cached(vehicle: Vehicle) -> bool:
    """Whether :func:`vertical_authority` will answer without flying the trial."""
    key = trial_key(vehicle)
    path = cache_directory() / f"vertical-{key}.txt"
    return key in _MEMORY or _plausible(read_cached(path, VerticalAuthority, positive=False)) is not None


def vertical_authority(vehicle: Vehicle) -> VerticalAuthority:
    """The vehicle's vertical authority: from memory, else the cache directory, else the trial."""
    key = trial_key(vehicle)
    if key in _MEMORY:
        return _MEMORY[key]
    path = cache_directory() / f"vertical-{key}.txt"
    found = _plausible(read_cached(path, VerticalAuthority, positive=False))
    if found is None:
        found = measure_authority(vehicle)
        write_cached(path, found, "vertical-authority trial")
    _MEMORY[key] = found
    return found


@dataclass(frozen=True)
class DepthVerdict:
    """What :func:`depth_feasibility` found.

    ``status``: ``"surface"`` (no waypoint below the surface layer: nothing to check),
    ``"not_buoyant"`` (waypoints below it, but the vehicle is not positively buoyant: it sinks
    or hovers, nothing to check), ``"ok"`` (net buoyancy within the authority), ``"marginal"``
    (above it within the margin, or within it while the mission flies with less than the trial
    used: no depth control, a pitch limit below the trial's pitch; flown), ``"refused"``.
    ``caveat``: why an ``ok`` by the buoyancy alone became ``marginal`` (empty otherwise).
    """

    status: str
    net_buoyancy: float
    authority: float | None = None
    waypoint: int | None = None
    surface_layer: float = 0.0
    caveat: str = ""

    def note(self) -> str:
        """Why a waypoint below the surface layer may stay unreached (empty when it should not)."""
        if self.status not in ("marginal", "refused") or self.authority is None:
            return ""
        text = (
            f"net buoyancy {self.net_buoyancy:.3g} N against the largest steady downward force "
            f"{self.authority:.3g} N this vehicle makes (its vertical-authority trial)"
        )
        return f"{text}; {self.caveat}" if self.caveat else text


def surface_layer(vehicle: Vehicle, radius: float) -> float:
    """Depth [m] down to which a floating vehicle reaches a waypoint: its floating depth plus r."""
    weight, buoyancy = vehicle.mass.W, vehicle.mass.B
    if buoyancy <= weight:
        return math.inf
    return floating_depth(hull_slices(vehicle), weight / buoyancy) + radius


def depth_feasibility(vehicle: Vehicle, mission: Mission) -> DepthVerdict:
    """Whether ``vehicle`` can reach ``mission``'s depths (module docstring; :data:`MARGIN`)."""
    net = vehicle.mass.B - vehicle.mass.W
    radius = mission.guidance.radius
    layer = surface_layer(vehicle, radius)
    deep = [index for index, point in enumerate(mission.waypoints) if point[2] > min(layer, radius)]
    if net <= 0.0 and deep:  # it sinks or hovers: deep waypoints need no check
        return DepthVerdict("not_buoyant", net, waypoint=deep[0], surface_layer=layer)
    deep = [index for index in deep if mission.waypoints[index][2] > layer]
    if not deep:
        return DepthVerdict("surface", net, surface_layer=layer)
    trial = vertical_authority(vehicle)
    authority, status = trial.authority, "ok"
    if net > authority:
        status = "refused" if net > (1.0 + MARGIN) * authority else "marginal"
    caveat = _settings_caveat(mission, trial)
    if status == "ok" and caveat:
        status = "marginal"
    return DepthVerdict(status, net, authority, deep[0], layer, caveat)


def _settings_caveat(mission: Mission, trial: VerticalAuthority) -> str:
    """What of the trial's dive the mission's own depth settings forbid (empty: nothing)."""
    depth = mission.depth if mission.depth is not None else Depth()  # a 3-D mission's defaults
    if depth.law == "none":
        return "the mission flies without depth control (depth.law: none)"
    if math.isfinite(trial.pitch_deg) and depth.pitch_limit < trial.pitch_deg:
        return (
            f"the trial dived pitched {trial.pitch_deg:.3g} deg nose down, beyond the mission's "
            f"depth.pitch_limit {depth.pitch_limit:g} deg"
        )
    return ""


def refusal_problem(verdict: DepthVerdict, mission: Mission) -> str:
    """The one-line problem of a refused mission (the field is ``waypoints.<index>``)."""
    index = verdict.waypoint if verdict.waypoint is not None else 0
    depth = mission.waypoints[index][2]
    ratio = verdict.net_buoyancy / verdict.authority if verdict.authority else math.inf
    return (
        f"z = {depth:g} m cannot be reached: {verdict.note()}, {ratio:.3g} times it (refused above "
        f"{1.0 + MARGIN:g}); floating, it reaches waypoints down to {verdict.surface_layer:.3g} m "
        "only; trim it nearer neutral, e.g. --vehicle bauv-trimmed"
    )
