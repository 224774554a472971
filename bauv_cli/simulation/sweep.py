"""Set 1 of the paper (Figures 11-13): captive or towed thrust and moment staircases.

The vehicle is held captive (nu = 0) or towed straight at ``speed`` (nu = (U, 0, 0, 0, 0, 0));
only the propulsion subsystem runs. The staircase, in the chosen swimming mode:

1. full range (Table 3 case 1) from 0.5 to 2 Hz (Figure 11),
2. half span to one side (case 2: starboard / bottom) from 0.5 to 3.5 Hz (Figure 12),
3. half span to the other side (case 3: port / top) from 0.5 to 3.5 Hz (Figure 13),

in 0.5 Hz steps held 4 s each (Section 3: "the frequency increased by steps of 0.5 Hz every
four seconds"). Every step lasts a whole number of flapping periods (4 s x f with f a multiple
of 0.5 Hz) and starts and ends at beta = 0, so each law of the staircase starts at its own
neutral position exactly as the flapping generator's switching rule would place it.
Segment statistics are taken over the settled second half of each step (its last 2 s, a whole
number of periods for every f that is a multiple of 0.5 Hz): a change of frequency makes the
limb controller lag for a few tenths of a second, and that transient side force would otherwise
be averaged into the step. ``mean_step`` keeps the whole-step mean for comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from bauv_cli.config.nomenclature import WRENCH_NAMES as WRENCH_NAMES
from bauv_cli.config.schema import Vehicle
from bauv_cli.config.settings import DEFAULT_DT, SimulationSettings
from bauv_cli.propulsion.actuator import ActuatorReport
from bauv_cli.propulsion.controller import PD, TrackingReport, build_propulsion_model
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, FlappingLaw, flapping_case
from bauv_cli.simulation.swim import (
    SWIM_OUTPUT_NAMES,
    captive_time_series,
    limb_columns,
    limb_reports,
)

#: Duration of each step of the staircase [s] (Section 3).
STEP_HOLD = 4.0
#: Frequencies of the full-range and half-span staircases [Hz] (Figures 11 and 12).
FULL_RANGE_FREQUENCIES = (0.5, 1.0, 1.5, 2.0)
HALF_SPAN_FREQUENCIES = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5)
#: Settled part of each step over which the segment statistics are taken [s].
SETTLED_WINDOW = 2.0
#: Output rate of a sweep [Hz]: 250 Hz keeps >= 70 samples per period at 3.5 Hz.
SWEEP_OUTPUT_RATE = 250.0


OUTPUT_NAMES = SWIM_OUTPUT_NAMES


@dataclass(frozen=True)
class SweepSegment:
    """One step of the staircase and its statistics (SI).

    ``mean``, ``peak``, ``peak_limb_*`` and ``beta_error_peak`` are taken over the settled
    last 2 s (steady flapping at this frequency); ``mean_step``, ``peak_step`` and the
    ``*_step`` limb peaks over the whole step, including the limb controller's transient
    after the switch from the previous law (the run's ``actuator`` block covers the whole run,
    transients included).
    """

    case: int
    frequency: float
    t_start: float
    t_end: float
    mean: dict[str, float]
    mean_step: dict[str, float]
    peak: dict[str, float]
    peak_step: dict[str, float]
    peak_limb_speed: float
    peak_limb_force: float
    beta_error_peak: float
    peak_step_limb_speed: float
    peak_step_limb_force: float
    beta_error_peak_step: float


@dataclass(frozen=True)
class SweepResult:
    """A complete sweep: the time series (``columns`` by ``names``) and the segment table."""

    mode: str
    speed: float
    controller: str
    names: tuple[str, ...]
    columns: np.ndarray
    segments: tuple[SweepSegment, ...]
    actuator: ActuatorReport
    tracking: TrackingReport

    def column(self, name: str) -> np.ndarray:
        """One named column of the time series (``t`` is the first)."""
        return self.columns[:, self.names.index(name)]


def sweep_plan() -> list[tuple[int, float, float, float]]:
    """The staircase as (case, frequency [Hz], t_start [s], t_end [s]) rows.

    The plan is the same in both swimming modes; only the cases' directions differ.
    """
    plan: list[tuple[int, float, float, float]] = []
    t = 0.0
    for case, frequencies in ((1, FULL_RANGE_FREQUENCIES), (2, HALF_SPAN_FREQUENCIES),
                              (3, HALF_SPAN_FREQUENCIES)):  # fmt: skip
        for frequency in frequencies:
            plan.append((case, frequency, t, t + STEP_HOLD))
            t += STEP_HOLD
    return plan


def sweep_generator(mode: str, plan: Sequence[tuple[int, float, float, float]]) -> FlappingGenerator:
    """Flapping generator running the staircase, each law starting at its step's start."""
    return FlappingGenerator(tuple(FlappingLaw(flapping_case(mode, case, f), t0) for case, f, t0, _ in plan))


def _segment(case: int, frequency: float, t0: float, t1: float, t: np.ndarray,
             data: dict[str, np.ndarray]) -> SweepSegment:  # fmt: skip
    inside = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
    settled = (t >= t1 - SETTLED_WINDOW - 1e-9) & (t < t1 - 1e-9)
    mean = {name: float(np.mean(data[name][settled])) for name in WRENCH_NAMES}
    mean_step = {name: float(np.mean(data[name][inside])) for name in WRENCH_NAMES}
    peak = {name: float(np.max(np.abs(data[name][settled]))) for name in WRENCH_NAMES}
    peak_step = {name: float(np.max(np.abs(data[name][inside]))) for name in WRENCH_NAMES}
    speeds = np.abs(limb_columns(data.__getitem__, "d_dot_"))
    forces = np.abs(limb_columns(data.__getitem__, "F_"))
    error = np.abs(data["beta"] - data["beta_desired"])
    return SweepSegment(
        case=case, frequency=frequency, t_start=t0, t_end=t1, mean=mean, mean_step=mean_step,
        peak=peak, peak_step=peak_step,
        peak_limb_speed=float(speeds[settled].max()), peak_limb_force=float(forces[settled].max()),
        beta_error_peak=float(error[settled].max()),
        peak_step_limb_speed=float(speeds[inside].max()),
        peak_step_limb_force=float(forces[inside].max()),
        beta_error_peak_step=float(error[inside].max()),
    )  # fmt: skip


def run_sweep(
    vehicle: Vehicle,
    mode: str = "sideways",
    speed: float = 0.0,
    *,
    controller: str = PD,
    dt: float = DEFAULT_DT,
    progress: Callable[[float], None] | None = None,
) -> SweepResult:
    """Run the Set 1 staircase on a captive (``speed`` = 0) or towed vehicle.

    Parameters
    ----------
    vehicle
        The vehicle.
    mode
        ``"sideways"`` or ``"dorsoventral"``.
    speed
        Towing speed U [m/s] along the body x axis (0: captive at rest).
    controller
        ``"pd"`` (limb computed-torque controller, Eqs. 28-31) or ``"ideal"`` (beta exact).
    dt
        Integration step [s].
    progress
        Called with the simulated time [s] as the run advances (progress bars).
    """
    if not (np.isfinite(speed) and 0.0 <= speed <= 5.0):
        raise ValueError(f"towing speed {speed!r} m/s must lie in [0, 5]")
    plan = sweep_plan()
    generator = sweep_generator(mode, plan)
    propulsion = build_propulsion_model(
        vehicle, CaudalFinLoad(fin_load_model(vehicle)), controller=controller
    )
    nu = np.array([speed, 0.0, 0.0, 0.0, 0.0, 0.0])
    settings = SimulationSettings(dt=dt, output_rate=SWEEP_OUTPUT_RATE, duration=plan[-1][3])
    rows = captive_time_series(propulsion, generator, nu, settings, progress)
    t = rows[:, 0]
    data = {name: rows[:, 1 + k] for k, name in enumerate(OUTPUT_NAMES)}
    segments = tuple(_segment(case, f, t0, t1, t, data) for case, f, t0, t1 in plan)
    report, tracking = limb_reports(vehicle, data.__getitem__)
    return SweepResult(
        mode=mode, speed=speed, controller=controller, names=("t", *OUTPUT_NAMES),
        columns=rows, segments=segments, actuator=report, tracking=tracking,
    )  # fmt: skip
