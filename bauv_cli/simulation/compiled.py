"""The typed boundary of the compiled core: packed constants in, chunks of steps out.

:class:`CompiledSwim` is what :func:`bauv_cli.simulation.integrator.simulate` drives instead
of a Python right-hand side. It holds the constants packed once per run from the validated
model objects (:func:`compiled_swim`), reads the flapping generator in force (each generator
packs itself once, ``FlappingGenerator.packed``, so a new one is packed only when an event
replaces it), calls :func:`~bauv_cli.simulation.kernels.advance_kernel` for each chunk of steps
and turns a kernel's status into the same :class:`~bauv_cli.config.errors.SimulationError`
as the reference path (:func:`kernel_error`). Nothing here is global: a run is still a pure
function of its inputs; the scratch buffers belong to the run's own object.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from bauv_cli.config.errors import SimulationError
from bauv_cli.dynamics.kernels import PITCH_SINGULARITY, STILL_WATER
from bauv_cli.dynamics.kinematics import PitchSingularityError
from bauv_cli.propulsion.flapping import FlappingGenerator
from bauv_cli.propulsion.kernels import RESULT_SIZE
from bauv_cli.propulsion.packing import propulsion_kernel_error
from bauv_cli.propulsion.step_kernels import WORK_SIZE
from bauv_cli.simulation.kernels import (
    N_OUTPUTS,
    NOT_FINITE,
    OUT_OF_BOUNDS,
    SURFACED,
    WATCH_CLOSEST,
    WATCH_WITHIN,
    advance_kernel,
    captive_advance_kernel,
    captive_outputs_kernel,
    swim_outputs_kernel,
)

#: Fields of the chunk clock passed to the kernel.
CLOCK_SIZE = 9
#: Most events the kernel watches at once (an arrival and a closest approach).
WATCH_ROWS = 2
#: Fields of a watched waypoint: kind, x_d, y_d, z_d, radius, g before the chunk.
WATCH_SIZE = 6
#: The kernel's watch kind of a state event (``at_minimum``: the closest approach).
WATCH_KINDS = {False: WATCH_WITHIN, True: WATCH_CLOSEST}


def kernel_error(
    status: np.ndarray, info: np.ndarray, t: float, t_end: float, names: Sequence[str], bounds: np.ndarray
) -> SimulationError:
    """The error of a failed kernel call, worded as the reference path words it.

    ``t``: start of the failed step [s] (right-hand-side failures); ``t_end``: its end (a
    state that left its bounds).
    """
    code = int(status[0])
    if code == PITCH_SINGULARITY:
        return PitchSingularityError(float(info[0]), t)
    if code in (NOT_FINITE, OUT_OF_BOUNDS):
        index = int(status[1])
        return state_error(t_end, names[index], float(info[0]), float(bounds[index]))
    if code == SURFACED:
        return surfaced_error(t_end, float(info[0]), float(info[1]))
    cause = propulsion_kernel_error(status, info)
    if cause is None:  # pragma: no cover - every code is mapped
        cause = SimulationError(f"compiled kernel failed with status {code}")
    return SimulationError(f"t = {t:.4f} s: {cause}")


def state_error(t: float, name: str, value: float, bound: float) -> SimulationError:
    """A state that is not finite or left its sane bound at time ``t`` [s] (both paths)."""
    if not math.isfinite(value):
        return SimulationError(f"t = {t:.4f} s: state {name!r} = {value} is not finite")
    return SimulationError(
        f"t = {t:.4f} s: state {name!r} = {value:.6g} leaves its sane bound |{name}| <= {bound:g}"
    )


def surfaced_error(t: float, fraction: float, min_fraction: float) -> SimulationError:
    """The hull is out of the water at time ``t`` [s] (both paths)."""
    return SimulationError(
        f"t = {t:.4f} s: only {100.0 * fraction:.3g} % of the hull volume is under water, below "
        f"the {100.0 * min_fraction:g} % a swimming run accepts: the vehicle left the water"
    )


@dataclass(frozen=True)
class CompiledSwim:
    """A swimming vehicle ready for the compiled kernels (constants packed once per run).

    Attributes
    ----------
    plant, slices
        :func:`~bauv_cli.dynamics.kernels.pack_plant` of the plant, ``slices`` as this run's
        own writable copy (:func:`~bauv_cli.dynamics.kernels.slice_work_table`).
    mech, fin
        :mod:`bauv_cli.propulsion.packing` of the propulsion model.
    n_propulsion
        Propulsion states after the vehicle's 12 (4 pd, 0 ideal).
    path_length
        A path-length state (Eq. 54) follows the propulsion states.
    energy
        The positive and the net limb work follow them (issue 20, ``ENERGY_STATES``).
    generator_of
        The flapping generator in force for the integrator's ``params``.
    current
        The water's motion (:func:`~bauv_cli.dynamics.kernels.pack_current`).
    min_fraction
        Smallest submerged fraction of the hull volume a step may end with (0: unchecked).
    """

    plant: np.ndarray
    slices: np.ndarray
    mech: np.ndarray
    fin: np.ndarray
    n_propulsion: int
    path_length: bool
    generator_of: Callable[[Any], FlappingGenerator]
    current: np.ndarray = field(default_factory=lambda: STILL_WATER)
    min_fraction: float = 0.0
    energy: bool = False
    _packed: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def n_states(self) -> int:
        """Length of the state vector."""
        return 12 + self.n_propulsion + (1 if self.path_length else 0) + (2 if self.energy else 0)

    def generator_table(self, params: Any) -> np.ndarray:
        """The packed generator of ``params`` (each generator packs itself once, ``.packed``)."""
        return self.generator_of(params).packed

    def buffers(self) -> tuple[Any, ...]:
        """Work arrays of :meth:`outputs` and :meth:`advance` (one set per run).

        (scratch, status, info, stages): the propulsion's result, work and six-zero buffers, the
        status and info of a kernel call, the RK4 stages (5, n_states).
        """
        scratch = self._packed.get("scratch")
        if scratch is None:
            scratch = (
                (np.empty(RESULT_SIZE), np.zeros(WORK_SIZE), np.zeros(6)),
                np.zeros(2, np.int64),
                np.zeros(8),
                np.empty((5, self.n_states)),
            )
            self._packed["scratch"] = scratch
        return scratch

    def outputs(self, t: float, x: np.ndarray, params: Any) -> np.ndarray:
        """The swimming outputs (SWIM_OUTPUT_NAMES) at (t, x)."""
        scratch, status, info, _ = self.buffers()
        status[:] = 0
        row = np.empty(N_OUTPUTS)
        gen = self.generator_table(params)
        swim_outputs_kernel(self.mech, self.fin, gen, self.n_propulsion, t, x, row, scratch, status, info)
        if status[0] != 0:
            raise kernel_error(status, info, t, t, (), np.zeros(0))
        return row

    def advance(
        self, x: np.ndarray, x_prev: np.ndarray, params: Any, clock: np.ndarray, watch: np.ndarray,
        bounds: np.ndarray, names: Sequence[str], sampled: tuple[np.ndarray, np.ndarray, np.ndarray],
        count: int,
    ) -> tuple[int, int]:  # fmt: skip
        """Advance ``x`` in place by up to ``clock[3]`` steps; returns (steps taken, samples).

        Raises
        ------
        SimulationError
            As the reference path would, with the time of the failing step.
        """
        scratch, status, info, stages = self.buffers()
        if x.shape != (stages.shape[1],) or x_prev.shape != x.shape:  # the kernel checks no bounds
            raise ValueError(f"a state of shape {x.shape} for a vehicle of {stages.shape[1]} states")
        status[:] = 0
        times, samples, outputs = sampled
        done, count = advance_kernel(
            self.plant, self.slices, self.mech, self.fin, self.generator_table(params), self.current,
            self.n_propulsion, self.path_length, self.energy, x, x_prev, clock, watch, bounds,
            self.min_fraction, times, samples, outputs, count, stages, scratch, status, info,
        )  # fmt: skip
        if status[0] == SURFACED:
            info[1] = self.min_fraction
        if status[0] != 0:
            t_start, dt, first = clock[0], clock[1], int(clock[2])
            step = first + done - (1 if status[0] in (NOT_FINITE, OUT_OF_BOUNDS, SURFACED) else 0)
            t_end = step_end(t_start, step, dt, int(clock[4]), clock[6])
            raise kernel_error(status, info, t_start + step * dt, t_end, names, bounds)
        return int(done), int(count)


def finite_bounds(bounds: np.ndarray) -> np.ndarray:
    """Bounds with inf replaced by the largest float (the kernel's comparison)."""
    return np.where(np.isfinite(bounds), bounds, np.finfo(float).max)


def step_end(t_start: float, step: int, dt: float, n_full: int, duration: float) -> float:
    """End time of step ``step`` (0-based) exactly as the integrator computes it [s]."""
    return t_start + (step + 1) * dt if step < n_full else t_start + duration


def first_step_at(
    due: float, step: int, n_steps: int, t_start: float, dt: float, n_full: int, duration: float
) -> int:
    """The first step index >= ``step`` whose end time is >= ``due`` (n_steps - 1 if none)."""
    last = n_steps - 1
    if not due <= step_end(t_start, last, dt, n_full, duration):
        return last  # not before the run's end (or inf, NaN)
    if step_end(t_start, step, dt, n_full, duration) >= due:
        return step
    guess = min(max(math.ceil((due - t_start) / dt) - 1, step), last)
    while guess > step and step_end(t_start, guess - 1, dt, n_full, duration) >= due:
        guess -= 1
    while guess < last and step_end(t_start, guess, dt, n_full, duration) < due:
        guess += 1
    return guess


# -- the captive or towed vehicle (bauv sweep, the stability criterion's cycle means) ---------


def captive_outputs(
    mech: np.ndarray, fin: np.ndarray, gen: np.ndarray, x: np.ndarray, times: np.ndarray,
    *, wrenches_only: bool = False,
) -> np.ndarray:  # fmt: skip
    """The outputs (SWIM_OUTPUT_NAMES, or the wrench alone) at each of ``times`` [s] at state ``x``.

    ``x``: the 12 vehicle states (nu = x[6:12] relative to the water) and the propulsion's.

    Raises
    ------
    SimulationError
        As the propulsion step would (singular pose, workspace, fin load not finite).
    """
    times = np.ascontiguousarray(times, dtype=float)
    rows = np.empty((times.size, 6 if wrenches_only else N_OUTPUTS))
    status, info = np.zeros(2, np.int64), np.zeros(8)
    captive_outputs_kernel(mech, fin, gen, x, times, rows, wrenches_only, status, info)
    if status[0] != 0:
        raise _propulsion_error(status, info)
    return rows


def _propulsion_error(status: np.ndarray, info: np.ndarray) -> SimulationError:
    cause = propulsion_kernel_error(status, info)
    return cause if cause is not None else SimulationError(f"propulsion kernel status {int(status[0])}")


def captive_advance(
    mech: np.ndarray, fin: np.ndarray, gen: np.ndarray, x: np.ndarray, clock: np.ndarray,
    sampled: tuple[np.ndarray, np.ndarray], count: int, names: Sequence[str],
) -> tuple[int, int]:  # fmt: skip
    """Advance the captive propulsion state x[12:] by up to ``clock[3]`` steps (in place).

    Returns (steps taken, samples written). ``names``: the propulsion states' names.

    Raises
    ------
    SimulationError
        As the reference path (:func:`~bauv_cli.simulation.integrator.simulate`) would.
    """
    status, info = np.zeros(2, np.int64), np.zeros(8)
    times, outputs = sampled
    done, count = captive_advance_kernel(mech, fin, gen, x, clock, times, outputs, count, status, info)
    code = int(status[0])
    if code == 0:
        return int(done), int(count)
    t_start, dt, first = clock[0], clock[1], int(clock[2])
    step = first + done - (1 if code == NOT_FINITE or status[1] == 1 else 0)
    t_end = step_end(t_start, step, dt, int(clock[4]), clock[6])
    if code == NOT_FINITE:
        raise state_error(t_end, names[int(status[1])], float(info[0]), math.inf)
    if status[1] == 1:  # a sample: the reference path's output function raises it as it is
        raise _propulsion_error(status, info)
    raise kernel_error(status, info, t_start + step * dt, t_end, names, np.zeros(0))
