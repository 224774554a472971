"""Schema of a waypoint mission file (the paper's Set 3, Section 2.6.1, Tables 4-5).

```yaml
name: paper-table4
vehicle: ../configs/bauv.yaml      # optional, relative to this file; --vehicle overrides
initial_state:
  position: [1.0, 0.0, 0.0]        # x, y, z [m], earth frame, z down
  attitude_deg: [0.0, 0.0, -90.0]  # phi, theta, psi [deg]
waypoints:                         # x, y, z [m], earth frame; z >= 0 (at or below the surface)
  - [-5.0, 15.0, 0.0]
guidance: {law: paper, radius: 0.2, update_period: 2.0}   # every key optional
simulation: {max_time: 300.0, coast_time: 5.0}             # dt, output_rate, limb_controller
```

Names follow ``shared/notes/interface.md``; unknown keys are errors. Angles are in degrees in
the file; :class:`~bauv_cli.guidance.rules.GuidanceSettings` holds them in SI for the run.
The defaults of the ``guidance`` block are the shipped guidance (docs/model.md, "Guidance").
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from bauv_cli.config.base import FileModel, Real
from bauv_cli.config.nomenclature import (
    GUIDANCE_LAWS,  # noqa: F401 - re-exported: the laws a mission may name
    MAX_FREQUENCY,
    MIN_FREQUENCY,
)
from bauv_cli.config.scenario import InitialState, RunEnvironment, RunSettings
from bauv_cli.config.settings import MAX_DURATION, MAX_STEPS

Vector3 = tuple[Real, Real, Real]

#: Most waypoints in one mission (a bound on the work a file can ask for).
MAX_WAYPOINTS = 1000
#: Largest |coordinate| of a waypoint or start [m] (inside the integrator's sane bound).
MAX_COORDINATE = 5000.0


class Guidance(FileModel):
    """Guidance settings (Section 2.6.1, Eqs. 51-53, Figure 10); every key has a default.

    The vehicle-dependent keys (``turn_radius``, ``lead_time``, ``approach_distance``,
    ``cruise_frequency``, ``turn_frequency``) default to None: "from the vehicle", the values
    its turning-circle trial gives (:mod:`bauv_cli.guidance.characteristics`; docs/model.md,
    "Guidance defaults from the vehicle"). A value written in the file is used as is.
    """

    law: Literal["los", "paper", "proportional"] = Field(
        "los",
        description="los: line-of-sight path following along each leg with integral action and "
        "a crab into the current (the default); paper: if-then rules on the heading error "
        "(Figure 10); proportional: bias proportional to the heading error with yaw-rate damping.",
    )
    radius: Real = Field(0.2, gt=0.0, le=100.0, description="Waypoint acceptance radius r [m].")
    update_period: Real = Field(
        0.5, gt=0.0, le=60.0,
        description="Time between two flapping decisions [s] (the paper: 2 s).",
    )  # fmt: skip
    arrival_check_period: Real = Field(
        0.0,
        ge=0.0,
        le=10.0,
        description="0: arrival detected at every integration step (interpolated crossing); "
        "> 0: E_d <= r checked only every this many seconds (sampled check).",
    )
    deadband_deg: Real = Field(
        10.0,
        gt=0.0,
        le=90.0,
        description="Heading-error band inside which the fin flaps full range, straight [deg].",
    )
    lead_time: Real | None = Field(
        None,
        ge=0.0,
        le=60.0,
        description="paper law: the rules act on the heading error predicted this far ahead "
        "from the yaw rate averaged over the last period [s] (0: the error alone).",
    )
    sharp_turn_deg: Real = Field(
        30.0,
        ge=0.0,
        le=180.0,
        description="paper law: a predicted error beyond it turns at turn_frequency; between "
        "the dead-band and it, half span at cruise_frequency, a gentler turn [deg].",
    )
    approach_distance: Real | None = Field(
        None,
        ge=0.0,
        le=1000.0,
        description="paper law: within this distance of the waypoint the dead-band shrinks to "
        "the angle that keeps the predicted miss within half the radius [m] (0: never).",
    )
    cruise_frequency: Real | None = Field(
        None, ge=MIN_FREQUENCY, le=MAX_FREQUENCY,
        description="Full-range flapping frequency on course [Hz] (the paper: 2 Hz).",
    )  # fmt: skip
    turn_frequency: Real | None = Field(
        None, ge=MIN_FREQUENCY, le=MAX_FREQUENCY,
        description="Half-span biased flapping frequency in turns [Hz] (the paper: 3.5 Hz).",
    )  # fmt: skip
    turn_radius: Real | None = Field(
        None,
        ge=0.0,
        le=100.0,
        description="Turning radius the rules assume [m]: a target inside the turning circle "
        "is first opened by swimming straight (0: never).",
    )
    gain: Real | None = Field(
        None, gt=0.0, le=20.0,
        description="proportional and los laws: bias per heading error [deg/deg] (default: "
        "1.0 for proportional, 1.2 for los).",
    )  # fmt: skip
    yaw_rate_gain: Real = Field(
        0.5, ge=0.0, le=20.0,
        description="proportional law: bias per yaw rate averaged over the last period [deg per deg/s].",
    )  # fmt: skip
    max_bias_deg: Real = Field(
        15.0,
        gt=0.0,
        le=15.0,
        description="proportional and los laws: largest bias |b| [deg]; the amplitude is 30 deg - |b|.",
    )
    lookahead: Real | None = Field(
        None, gt=0.0, le=1000.0,
        description="los law: lookahead distance Delta along the leg [m] (default: from the "
        "vehicle, 6 steady turning radii).",
    )  # fmt: skip
    integral_gain: Real = Field(
        0.2, ge=0.0, le=10.0,
        description="los law: kappa, the weight of the integrated cross-track error (ILOS) [-] "
        "(0: plain LOS).",
    )  # fmt: skip
    current_known: bool = Field(
        False,
        description="los law: true: the crab angle uses the current's true value; false: the "
        "current estimated from the velocity over ground (as a DVL or GNSS gives it).",
    )


class MissionSimulation(RunSettings):
    """Run settings of a mission."""

    max_time: Real = Field(300.0, gt=0.0, le=1e5, description="Longest time to reach every waypoint [s].")
    coast_time: Real = Field(
        5.0, ge=0.0, le=1e4,
        description="Time the vehicle coasts with the fin off after the last waypoint [s].",
    )  # fmt: skip

    @property
    def run_duration(self) -> float:
        """The longest run: max_time + coast_time [s]."""
        return self.max_time + self.coast_time

    @model_validator(mode="after")
    def _valid_settings(self) -> MissionSimulation:
        """The run's bounds, named by the mission's own field (a mission has no duration)."""
        total = self.run_duration
        spent = f"max_time + coast_time = {total:g} s" if self.coast_time else f"{total:g} s"
        if total > MAX_DURATION:
            raise ValueError(f"max_time: {spent} is more than the {MAX_DURATION:g} s a run may last")
        steps = total / self.dt
        if steps > MAX_STEPS:
            raise ValueError(
                f"max_time: {spent} at dt = {self.dt:g} s is {steps:.3g} steps, more than the "
                f"{MAX_STEPS:,} a run may take; use a larger dt or a shorter max_time"
            )
        self.settings()  # whole number of steps per output interval
        return self


class Mission(FileModel):
    """A waypoint mission file."""

    name: str = Field(min_length=1, max_length=200, description="Mission name.")
    vehicle: str | None = Field(
        None, description="Vehicle file, relative to the mission file (default: built-in)."
    )
    initial_state: InitialState
    waypoints: tuple[Vector3, ...] = Field(
        min_length=1, max_length=MAX_WAYPOINTS, description="Targets x, y, z [m], earth frame."
    )
    guidance: Guidance = Field(default_factory=Guidance)
    simulation: MissionSimulation = Field(default_factory=MissionSimulation)
    environment: RunEnvironment = Field(default_factory=RunEnvironment, description="Currents.")

    @model_validator(mode="after")
    def _reachable(self) -> Mission:
        radius = self.guidance.radius
        start = self.initial_state.position
        if max(abs(v) for v in start) > MAX_COORDINATE:
            raise ValueError(f"initial_state.position: every coordinate must lie within {MAX_COORDINATE:g} m")
        previous = start
        for index, point in enumerate(self.waypoints):
            if max(abs(v) for v in point) > MAX_COORDINATE:
                raise ValueError(f"waypoints.{index}: every coordinate must lie within {MAX_COORDINATE:g} m")
            if point[2] < 0.0:
                raise ValueError(
                    f"waypoints.{index}: z = {point[2]:g} m lies above the surface (z is down, z >= 0)"
                )
            gap = math.dist(point, previous)  # 3-D, as arrival is
            if index == 0 and gap <= radius:
                raise ValueError(
                    f"waypoints.0: the first waypoint lies {gap:.3g} m from the start, inside "
                    f"the acceptance radius guidance.radius = {radius:g} m"
                )
            if index > 0 and gap <= 2.0 * radius:
                raise ValueError(
                    f"waypoints.{index}: lies {gap:.3g} m from waypoint {index - 1}, within twice "
                    f"the acceptance radius guidance.radius = {radius:g} m (a repeated waypoint?): "
                    "the vehicle could already be inside its circle on arriving at the previous one"
                )
            previous = point
        deepest = max(start[2], *(point[2] for point in self.waypoints))
        problem = self.environment.current.reach_problem(deepest)
        if problem is not None:
            raise ValueError(problem)
        return self
