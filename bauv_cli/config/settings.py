"""Simulation settings: step, output rate, duration and the sane bounds of the state.

``dt = 0.004 s`` by default. The fastest dynamics a run contains are the limb controller of
Eqs. 28-31 (omega_n = sqrt(kp) = 50 rad/s, critically damped) and the fin's flapping of up to
5 Hz with its load harmonics: omega_n dt = 0.2 and 50 steps per 5 Hz flapping period, far
inside RK4's stability limit (|lambda dt| < 2.78), local RK4 error ~ (omega dt)^5 / 120 ~ 3e-6
per step. Measured on the free-swimming vehicle (pd limbs, starboard bias at 3.5 Hz, 10 s):
the end position differs from a dt = 0.001 s run by 1.1 um at dt = 0.004 s and 0.07 um at
0.002 s, while 0.004 s runs twice as fast. The hull's own fastest mode (roll about the
metacentric height, period 0.66 s) has ~160 steps per period. The default 50 Hz output is
every 5th step. See docs/model.md, "Integrator and events".
"""

from __future__ import annotations

import math

from pydantic import Field, model_validator

from bauv_cli.config.base import FileModel, Real

#: Default fixed step of every run [s] (see the module docstring for its justification).
DEFAULT_DT = 0.004
#: Smallest step accepted [s]: omega dt = 5e-4 for the fastest dynamics (the 50 rad/s limb
#: loop), far below any accuracy need; smaller steps only add round-off and hours of work.
MIN_DT = 1.0e-5
#: Most RK4 steps one run may take: 1.4 simulated hours at the default step, about 10 to 20
#: minutes of wall time on this project's reference machine.
MAX_STEPS = 1_250_000
#: Longest simulated time of a run [s] (a mission's max_time + coast_time included).
MAX_DURATION = 1.0e5
#: Relative tolerance for "the output interval is a whole number of steps".
STEP_MULTIPLE_TOLERANCE = 1e-6


class SimulationSettings(FileModel):
    """Settings of one run of the fixed-step integrator."""

    dt: Real = Field(
        DEFAULT_DT,
        ge=MIN_DT,
        le=0.1,
        description="Fixed RK4 step [s]; 0.004 resolves the 50 rad/s limb controller.",
    )
    output_rate: Real = Field(
        50.0,
        ge=1.0,
        le=10000.0,
        description="Output sampling rate [Hz]; 1/output_rate must be a whole number of steps.",
    )
    duration: Real = Field(60.0, gt=0.0, le=MAX_DURATION, description="Simulated time [s].")
    max_distance: Real = Field(
        1.0e4,
        gt=0.0,
        le=1.0e7,
        description="Sane bound of |x|, |y|, |z| [m]; beyond it the run stops with an error.",
    )
    max_speed: Real = Field(
        20.0,
        gt=0.0,
        le=1.0e4,
        description="Sane bound of |u|, |v|, |w| [m/s] (about 40 times the cruise speed).",
    )
    max_rate: Real = Field(
        50.0,
        gt=0.0,
        le=1.0e4,
        description="Sane bound of |p|, |q|, |r| [rad/s].",
    )

    @model_validator(mode="after")
    def _bounded_work(self) -> SimulationSettings:
        steps = self.duration / self.dt
        if steps > MAX_STEPS:
            raise ValueError(
                f"dt: {self.duration:g} s at dt = {self.dt:g} s is {steps:.3g} steps, more than "
                f"the {MAX_STEPS:,} a run may take; use a larger dt or a shorter run"
            )
        return self

    @model_validator(mode="after")
    def _whole_output_interval(self) -> SimulationSettings:
        steps = 1.0 / (self.output_rate * self.dt)
        whole = round(steps)
        if whole < 1:
            raise ValueError(
                f"output_rate: {self.output_rate} Hz is faster than one sample per step (dt = {self.dt} s)"
            )
        if not math.isclose(steps, whole, rel_tol=STEP_MULTIPLE_TOLERANCE):
            raise ValueError(
                f"output_rate: the output interval 1/{self.output_rate} s is not a whole number "
                f"of steps dt = {self.dt} s ({steps:.6g} steps)"
            )
        return self

    @property
    def output_every(self) -> int:
        """Steps between two output samples [-]."""
        return round(1.0 / (self.output_rate * self.dt))
