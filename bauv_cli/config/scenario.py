"""Schema of an open-loop scenario file (the paper's Set 2: a flapping schedule, no guidance).

```yaml
name: paper-figure-14
vehicle: ../configs/bauv.yaml      # optional, relative to this file; --vehicle overrides
initial_state:
  position: [1.0, 0.0, 0.0]        # x, y, z [m], earth frame, z down
  attitude_deg: [0.0, 0.0, -90.0]  # phi, theta, psi [deg]
  velocity: [0, 0, 0, 0, 0, 0]     # optional: u, v, w [m/s], p, q, r [rad/s]
schedule:
  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}
  - {t: 30.0, mode: off}
simulation: {duration: 60.0}       # dt, output_rate, limb_controller, actuators optional
```

Names follow ``shared/notes/interface.md``; unknown keys are errors.
"""

from __future__ import annotations

import itertools
import math
from typing import Literal

from pydantic import Field, StrictInt, field_validator, model_validator

from bauv_cli.config.base import FileModel, Real
from bauv_cli.config.nomenclature import CASE_ALIASES, MAX_FREQUENCY, MIN_FREQUENCY
from bauv_cli.config.settings import DEFAULT_DT, MIN_DT, SimulationSettings

Vector3 = tuple[Real, Real, Real]


class InitialState(FileModel):
    """Pose and velocity at t = 0."""

    position: Vector3 = Field(description="x, y, z of the CB in the earth frame, z down [m].")
    attitude_deg: Vector3 = Field((0.0, 0.0, 0.0), description="Roll, pitch, yaw phi, theta, psi [deg].")
    velocity: tuple[Real, Real, Real, Real, Real, Real] = Field(
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        description="u, v, w [m/s] and p, q, r [rad/s] in the body frame.",
    )

    @field_validator("velocity")
    @classmethod
    def _sane_velocity(cls, value: tuple[float, ...]) -> tuple[float, ...]:
        if max(abs(v) for v in value[:3]) > 20.0 or max(abs(v) for v in value[3:]) > 50.0:
            raise ValueError("speeds must stay within 20 m/s and rates within 50 rad/s")
        return value

    @field_validator("attitude_deg")
    @classmethod
    def _pitch_regular(cls, value: Vector3) -> Vector3:
        if abs(value[1]) >= 89.0:
            raise ValueError("the pitch angle must stay within +-89 deg (Euler singularity, Eq. 9)")
        return value

    @property
    def eta(self) -> tuple[float, ...]:
        """(x, y, z [m], phi, theta, psi [rad])."""
        return (*self.position, *(math.radians(a) for a in self.attitude_deg))


class ScheduleEntry(FileModel):
    """From time ``t`` on, flap this way (or stop: ``mode: off``)."""

    t: Real = Field(ge=0.0, le=1e5, description="Time of the request [s].")
    mode: Literal["sideways", "dorsoventral", "off"] = Field(description="Swimming mode.")
    case: StrictInt | str | None = Field(
        None,
        description="Table 3 case 1, 2, 3 or full/starboard/port (sideways), full/bottom/top (dorsoventral).",
    )
    frequency: Real | None = Field(
        None, ge=MIN_FREQUENCY, le=MAX_FREQUENCY, description="Flapping frequency f [Hz]."
    )

    @field_validator("mode", mode="before")
    @classmethod
    def _yaml_off(cls, value: object) -> object:
        # YAML 1.1 reads a bare `off` as the boolean false: `mode: off` is what users write
        return "off" if value is False else value

    @model_validator(mode="after")
    def _complete(self) -> ScheduleEntry:
        if self.mode == "off":
            if self.case is not None or self.frequency is not None:
                raise ValueError("case: 'off' takes no case or frequency")
            return self
        if self.case is None:
            raise ValueError(f"case: {self.mode} flapping needs a case (1, 2, 3 or an alias)")
        if self.frequency is None:
            raise ValueError(f"frequency: {self.mode} flapping needs a frequency [Hz]")
        aliases = CASE_ALIASES[self.mode]
        if isinstance(self.case, str) and self.case not in aliases:
            raise ValueError(
                f"case: {self.case!r} is not a case of {self.mode} mode; use 1, 2, 3 or " + ", ".join(aliases)
            )
        if isinstance(self.case, int) and self.case not in (1, 2, 3):
            raise ValueError("case: Table 3 has the cases 1, 2 and 3")
        return self

    @property
    def case_number(self) -> int | None:
        """The Table 3 case as a number (None when off)."""
        if self.case is None:
            return None
        return CASE_ALIASES[self.mode][self.case] if isinstance(self.case, str) else self.case


#: Largest current speed at any depth a run can reach [m/s] (``speed``'s bound at the surface).
MAX_CURRENT_SPEED = 3.0
#: Depth below a run's deepest point over which its current is bounded as well [m]: one hull
#: length of a vehicle up to 1 m long (the paper's is 0.645 m; the file does not know its
#: vehicle), room for the vehicle to sink or reach below the point (docs/model.md, "Currents").
CURRENT_DEPTH_MARGIN = 1.0


class Current(FileModel):
    """A horizontal ocean current, uniform or varying linearly with depth (earth frame).

    At depth z [m, down] the water moves toward ``direction_deg`` (from north, the earth x axis,
    clockwise toward east, y) at ``speed + shear * z`` [m/s] (docs/model.md, "Currents").
    """

    speed: Real = Field(
        0.0, ge=0.0, le=MAX_CURRENT_SPEED, description="Current speed at the surface z = 0 [m/s]."
    )
    direction_deg: Real = Field(
        0.0, ge=-360.0, le=360.0,
        description="Direction the water flows toward, from north (x) clockwise toward east (y) [deg].",
    )  # fmt: skip
    shear: Real = Field(
        0.0, ge=-1.0, le=1.0,
        description="Change of the current speed with depth [(m/s) per m]; 0: uniform.",
    )  # fmt: skip

    @property
    def is_still(self) -> bool:
        """Whether the water does not move anywhere."""
        return self.speed == 0.0 and self.shear == 0.0

    def reach_problem(self, deepest: float) -> str | None:
        """What is wrong with this current over the depths a run can reach, or None.

        The speed speed + shear z is linear in z, so its largest magnitude over the depths
        from the surface to ``deepest`` [m] plus :data:`CURRENT_DEPTH_MARGIN` is at the bottom.
        """
        depth = max(deepest, 0.0) + CURRENT_DEPTH_MARGIN
        speed = abs(self.speed + self.shear * depth)
        if speed <= MAX_CURRENT_SPEED:
            return None
        return (
            f"environment.current.shear: the current at z = {depth:g} m (the deepest point of "
            f"the run plus {CURRENT_DEPTH_MARGIN:g} m) would be {speed:.3g} m/s, more than the "
            f"{MAX_CURRENT_SPEED:g} m/s a current may have"
        )


class RunEnvironment(FileModel):
    """The water a scenario or mission runs in (its vehicle's ``environment`` holds rho, g)."""

    current: Current = Field(default_factory=Current, description="Ocean current (default: still water).")


class RunSettings(FileModel):
    """Step, output rate and limb controller of a run (scenarios and missions)."""

    dt: Real = Field(DEFAULT_DT, ge=MIN_DT, le=0.1, description="Fixed RK4 step [s].")
    output_rate: Real = Field(
        50.0, ge=50.0, le=10000.0, description="Output sampling rate [Hz] (at least 50)."
    )
    limb_controller: Literal["pd", "ideal"] = Field(
        "pd", description="pd: computed-torque limbs (Eqs. 28-31); ideal: exact beta."
    )
    actuators: Literal["report", "enforce"] = Field(
        "report",
        description="report: limbs unlimited, their demand reported against Table A1; "
        "enforce: each limb's speed and force saturate at the vehicle's actuator ratings (pd only).",
    )

    @property
    def run_duration(self) -> float:
        """The longest simulated time of the run [s]."""
        raise NotImplementedError

    def settings(self) -> SimulationSettings:
        """The integrator settings over :attr:`run_duration`."""
        return SimulationSettings(dt=self.dt, output_rate=self.output_rate, duration=self.run_duration)

    @model_validator(mode="after")
    def _valid_settings(self) -> RunSettings:
        self.settings()  # whole number of steps per output interval
        if self.actuators == "enforce" and self.limb_controller != "pd":
            raise ValueError(
                "actuators: enforce needs limb_controller: pd (the ideal controller makes the "
                "fin angle exact and has no limb dynamics to saturate)"
            )
        return self


class ScenarioSimulation(RunSettings):
    """Run settings of a scenario."""

    duration: Real = Field(gt=0.0, le=1e5, description="Simulated time [s].")

    @property
    def run_duration(self) -> float:
        """The scenario's duration [s]."""
        return self.duration


class Scenario(FileModel):
    """An open-loop scenario file."""

    name: str = Field(min_length=1, max_length=200, description="Scenario name.")
    vehicle: str | None = Field(
        None, description="Vehicle file, relative to the scenario file (default: built-in)."
    )
    initial_state: InitialState
    schedule: tuple[ScheduleEntry, ...] = Field(min_length=1, description="Flapping requests.")
    simulation: ScenarioSimulation
    environment: RunEnvironment = Field(default_factory=RunEnvironment, description="Currents.")

    @model_validator(mode="after")
    def _ordered(self) -> Scenario:
        times = [entry.t for entry in self.schedule]
        if times[0] != 0.0:
            raise ValueError("schedule.0.t: the first entry must be at t = 0")
        for index, (before, after) in enumerate(itertools.pairwise(times), start=1):
            if after <= before:
                raise ValueError(
                    f"schedule.{index}.t: entry times must increase strictly "
                    f"({after:g} s comes after {before:g} s)"
                )
        if times[-1] >= self.simulation.duration:
            raise ValueError(
                f"schedule.{len(times) - 1}.t: the entry at {times[-1]:g} s lies at or after "
                f"the end of the run (simulation.duration = {self.simulation.duration:g} s)"
            )
        bound = self.simulation.settings().max_distance
        if max(abs(v) for v in self.initial_state.position) >= bound:
            raise ValueError(
                f"initial_state.position: every coordinate must lie within {bound:g} m of the "
                "origin (the run's sane bound)"
            )
        return self

    @model_validator(mode="after")
    def _current_bounded(self) -> Scenario:
        problem = self.environment.current.reach_problem(self.initial_state.position[2])
        if problem is not None:
            raise ValueError(problem)
        return self
