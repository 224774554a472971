"""The free-swimming vehicle: the 6-DOF plant driven by the flapping propulsion.

State vector: the vehicle's 12 states (x, y, z, phi, theta, psi, u, v, w, p, q, r) followed by
the propulsion's own (4 for the ``pd`` limb controller: alpha, beta_M and their rates; none for
``ideal``). The integrator's discrete parameter is the immutable
:class:`~bauv_cli.propulsion.flapping.FlappingGenerator`, which only events replace (open-loop
schedules here, guidance later). A run is a pure function of (vehicle, initial state,
schedule, settings).

The fin's added mass that depends on the vehicle's own acceleration is left out of the fin load
(docs/model.md, "Propulsion: caudal-fin load", "Vehicle acceleration"): with the calibrated fin
(m_v = 0.765 kg/m over the 0.059 m of fin behind the hull) it is of order 0.05 kg in sway
against the hull's 12 kg.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from bauv_cli.config.errors import InputError
from bauv_cli.config.nomenclature import ENERGY_STATES
from bauv_cli.config.nomenclature import PROPULSION_STATE_NAMES as PROPULSION_STATE_NAMES
from bauv_cli.config.scenario import Current
from bauv_cli.config.schema import Vehicle
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.hydrostatics import fully_submerged, slice_sums
from bauv_cli.dynamics.kernels import STILL_WATER, pack_current, slice_work_table
from bauv_cli.dynamics.plant import VEHICLE_STATE_NAMES, PlantModel, build_plant
from bauv_cli.dynamics.reference import reference_vehicle_derivatives
from bauv_cli.propulsion.actuator import ActuatorReport, actuator_check
from bauv_cli.propulsion.controller import (
    PD,
    PropulsionModel,
    PropulsionOutput,
    TrackingReport,
    build_propulsion_model,
    fin_axial_flow,
    initial_state,
    propulsion_rates,
    propulsion_step,
    reference_step,
    tracking_report,
)
from bauv_cli.propulsion.fin_load import CaudalFinLoad, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, FlappingParameters
from bauv_cli.simulation.compiled import CompiledSwim, captive_advance, captive_outputs, surfaced_error
from bauv_cli.simulation.events import EventOutcome, PeriodicEvent, StateEvent, TimedEvent
from bauv_cli.simulation.integrator import TIME_TOLERANCE, StateCheck, simulate
from bauv_cli.simulation.kernels import SWIM_OUTPUT_NAMES
from bauv_cli.simulation.results import SimulationResult


@dataclass(frozen=True)
class SwimModel:
    """Per-run constants of the swimming vehicle."""

    plant: PlantModel
    propulsion: PropulsionModel

    @property
    def n_states(self) -> int:
        """Length of the state vector."""
        return 12 + self.propulsion.n_states

    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of the states, vehicle first."""
        return VEHICLE_STATE_NAMES + PROPULSION_STATE_NAMES[: self.propulsion.n_states]


#: Largest omega dt of the limb controller accepted for a run (RK4 is stable below 2.78; beyond
#: about 1 its error grows quickly): omega_n = sqrt(kp) and the damping rate kv.
MAX_CONTROLLER_STEP = 1.0
#: Smallest fraction of the hull volume under water at which a swimming run goes on
#: (docs/model.md, "Leaving the water"). The paper's vehicle floats with its top out of the
#: water: half submerged when it starts at z = 0, W/B = 0.88 when cruising, never less than
#: 0.5 over Tables 4-5, the square and both open-loop scenarios. A step that ends with less
#: than a fifth of that under water (a fin that throws the vehicle out) fails the run.
MIN_SUBMERGED_FRACTION = 0.1


def submerged_check(plant: PlantModel, min_fraction: float = MIN_SUBMERGED_FRACTION) -> StateCheck:
    """The reference path's check that a step ends with ``min_fraction`` of the hull under water.

    The same test as the compiled kernels' (``CompiledSwim.min_fraction``): the cheap
    every-slice-submerged test first, then the slices' volume (it depends on z and theta only).
    """
    slices = plant.slices
    scale = plant.buoyancy_per_volume / plant.buoyancy

    def check(t: float, x: np.ndarray) -> None:
        z, theta = float(x[2]), float(x[4])
        st, ct = math.sin(theta), math.cos(theta)
        if fully_submerged(slices, z, st, ct):
            return
        fraction = scale * slice_sums(slices, z, st, ct)[0]
        if fraction < min_fraction:
            raise surfaced_error(t, fraction, min_fraction)

    return check


def check_step(propulsion: PropulsionModel, dt: float) -> None:
    """Refuse a step that the limb controller's gains make inaccurate or unstable.

    Raises
    ------
    InputError
        Naming ``mechanism.kp`` or ``mechanism.kv`` (the caller adds the file).
    """
    if propulsion.n_states == 0:
        return
    for field, rate in (("mechanism.kp", math.sqrt(propulsion.kp)), ("mechanism.kv", propulsion.kv)):
        if rate * dt > MAX_CONTROLLER_STEP:
            raise InputError(
                None, field,
                f"the limb controller's rate {rate:.4g} 1/s times the step dt = {dt:g} s is "
                f"{rate * dt:.3g} > {MAX_CONTROLLER_STEP:g}: use dt <= "
                f"{MAX_CONTROLLER_STEP / rate:.3g} s (simulation.dt) or smaller gains",
            )  # fmt: skip


def build_swim_model(
    vehicle: Vehicle, *, controller: str = PD, plant: PlantModel | None = None, actuators: str = "report"
) -> SwimModel:
    """Precompute plant and propulsion of a vehicle (once per run).

    ``plant`` is the vehicle's :func:`~bauv_cli.dynamics.plant.build_plant`, when the caller
    has it already (e.g. from :func:`~bauv_cli.simulation.checks.check_runnable`); the plant
    does not depend on the caudal fin (``vehicle.fin``), so fin variants may share it.
    ``actuators``: ``"report"`` or ``"enforce"`` (the limbs saturate at Table A1).
    """
    return SwimModel(
        plant=build_plant(vehicle) if plant is None else plant,
        propulsion=build_propulsion_model(
            vehicle, CaudalFinLoad(fin_load_model(vehicle)), controller=controller, actuators=actuators
        ),
    )


def _identity(params: Any) -> Any:
    return params


def current_array(current: Current | None) -> np.ndarray:
    """The kernels' current array of a file's ``environment.current`` (``None``: still water)."""
    if current is None or current.is_still:
        return STILL_WATER
    heading = math.radians(current.direction_deg)
    cos, sin = math.cos(heading), math.sin(heading)
    return pack_current(
        (current.speed * cos, current.speed * sin), (current.shear * cos, current.shear * sin)
    )


def compiled_swim(
    model: SwimModel,
    *,
    path_length: bool = False,
    generator_of: Callable[[Any], FlappingGenerator] = _identity,
    current: np.ndarray = STILL_WATER,
    energy: bool = False,
) -> CompiledSwim | None:
    """The swimming vehicle packed for the compiled kernels, or ``None`` if they cannot run it.

    ``generator_of`` maps the integrator's ``params`` to the flapping generator (default: the
    params are the generator); ``path_length`` appends the path length s (Eq. 54), ``energy``
    then the positive and the net limb work (:data:`ENERGY_STATES`). Hand-made
    fin loads and the spherical joint run on the reference path
    (:func:`~bauv_cli.propulsion.packing.compilable`).
    """
    propulsion = model.propulsion
    if propulsion.packed is None:  # not compilable: the reference path
        return None
    plant, slices = model.plant.packed
    return CompiledSwim(  # every model packed itself once, when it was built
        plant=plant, slices=slice_work_table(slices), mech=propulsion.packed,
        fin=propulsion.fin_load.model.packed, n_propulsion=propulsion.n_states,
        path_length=path_length, generator_of=generator_of, current=current,
        min_fraction=MIN_SUBMERGED_FRACTION, energy=energy,
    )  # fmt: skip


def limb_power_rates(forces: np.ndarray, speeds: np.ndarray) -> tuple[float, float]:
    """(sum_i max(F_i d_dot_i, 0), sum_i F_i d_dot_i) [W]: the rates of :data:`ENERGY_STATES`.

    The reference path's twin of :func:`~bauv_cli.simulation.kernels.limb_powers` (the same
    products summed in the same order).
    """
    positive, net = 0.0, 0.0
    for force, speed in zip(forces.tolist(), speeds.tolist(), strict=True):
        power = force * speed
        net += power
        if power > 0.0:
            positive += power
    return positive, net


def swim_rhs(
    model: SwimModel, current: np.ndarray = STILL_WATER, *, energy: bool = False
) -> Callable[[float, np.ndarray, FlappingGenerator], np.ndarray]:
    """dx/dt of the swimming vehicle by the matrix-form reference (the reference path).

    :func:`~bauv_cli.propulsion.controller.reference_step` gives the propulsion's rates and
    wrench, :func:`~bauv_cli.dynamics.reference.reference_vehicle_derivatives` the plant
    (Eqs. 7-9, 50). Slow and readable: runs take their steps in the compiled kernels
    (:func:`compiled_swim`), which the tests hold to this. ``energy`` appends the rates of the
    positive and the net limb work (:func:`limb_power_rates`) after the propulsion's.
    """
    plant, propulsion = model.plant, model.propulsion
    n_p = propulsion.n_states

    def rhs(t: float, x: np.ndarray, generator: FlappingGenerator) -> np.ndarray:
        step = reference_step(propulsion, t, x[12 : 12 + n_p], x[6:12], generator)
        x_dot = np.empty(12 + n_p + (2 if energy else 0))
        x_dot[:12] = reference_vehicle_derivatives(
            plant, x[:6], x[6:12], step["wrench"], current, plane_angle=step["gamma"]
        )
        x_dot[12 : 12 + n_p] = step["state_derivative"]
        if energy:
            x_dot[12 + n_p :] = limb_power_rates(step["limb_forces"], step["limb_speeds"])
        return x_dot

    return rhs


def output_row(propulsion: PropulsionModel, output: PropulsionOutput, nu: Sequence[float]) -> list[float]:
    """The values of :data:`SWIM_OUTPUT_NAMES` from one propulsion evaluation at ``nu``."""
    return [
        output.beta, output.beta_desired, *output.wrench.tolist(), *output.limb_lengths.tolist(),
        *output.limb_speeds.tolist(), *output.limb_forces.tolist(),
        *output.limb_lengths_desired.tolist(), fin_axial_flow(propulsion, output, nu), output.gamma,
    ]  # fmt: skip


def swim_outputs(model: SwimModel) -> Callable[[float, np.ndarray, FlappingGenerator], list[float]]:
    """Sampled outputs by the reference: fin angle, wrench and limb lengths, speeds and forces."""

    def outputs(t: float, x: np.ndarray, generator: FlappingGenerator) -> list[float]:
        n_p = model.propulsion.n_states
        step = reference_step(model.propulsion, t, x[12 : 12 + n_p], x[6:12], generator)
        return output_row(model.propulsion, PropulsionOutput(**step), x[6:12])

    return outputs


def schedule_events(schedule: Sequence[tuple[float, FlappingParameters]]) -> list[TimedEvent]:
    """One timed event per later schedule entry: at its time, request the new flapping parameters.

    The request takes effect at the next neutral position of the running law (the generator's
    switching rule, docs/model.md), never as a jump of beta.
    """

    def make(t_k: float, params: FlappingParameters) -> TimedEvent:
        def action(t: float, x: np.ndarray, generator: FlappingGenerator) -> EventOutcome:
            return EventOutcome(params=generator.request(params, t), info={"requested_at": t_k})

        return TimedEvent(name=f"schedule@{t_k:g}", time=t_k, action=action)

    return [make(t_k, params) for t_k, params in schedule[1:]]


def initial_swim_state(
    model: SwimModel, generator: FlappingGenerator, eta0: Sequence[float], nu0: Sequence[float]
) -> np.ndarray:
    """Vehicle pose and velocity followed by the propulsion's initial state."""
    return np.concatenate(
        (np.asarray(eta0, float), np.asarray(nu0, float), initial_state(model.propulsion, generator))
    )


def run_swim(
    model: SwimModel,
    eta0: Sequence[float],
    nu0: Sequence[float],
    schedule: Sequence[tuple[float, FlappingParameters]],
    settings: SimulationSettings,
    *,
    periodic_events: Sequence[PeriodicEvent] = (),
    state_events: Sequence[StateEvent] = (),
    progress: Callable[[float], None] | None = None,
    use_compiled: bool = True,
    current: np.ndarray = STILL_WATER,
    energy: bool = False,
) -> SimulationResult:
    """Integrate the swimming vehicle from (eta0, nu0) under a flapping schedule.

    Parameters
    ----------
    model
        From :func:`build_swim_model`.
    eta0, nu0
        Initial pose (x, y, z [m], phi, theta, psi [rad]) and velocity (u, v, w [m/s],
        p, q, r [rad/s]).
    schedule
        (time [s], flapping parameters) pairs in increasing time; the first one's time is the
        start of the run.
    settings
        Step, output rate and duration.
    periodic_events, state_events
        Further event hooks (guidance, waypoint arrival).
    progress
        Called with the simulated time after output samples.
    use_compiled
        Take the steps in the compiled kernels (when they can run the model); ``False``
        integrates the reference right-hand side in Python (tests, benchmarks).
    current
        The water's motion (:func:`current_array`); ``nu0`` and the state's nu are then
        relative to the water (docs/model.md, "Currents").
    energy
        Append the positive and the net limb work (:data:`ENERGY_STATES`, from 0 J) to the
        states; the other states are unchanged by them, bit for bit.
    """
    if not schedule:
        raise ValueError("a swimming run needs at least one schedule entry")
    check_step(model.propulsion, settings.dt)
    t0, first = schedule[0]
    generator = FlappingGenerator.start(first, t0)
    compiled = compiled_swim(model, current=current, energy=energy) if use_compiled else None
    x0 = initial_swim_state(model, generator, eta0, nu0)
    return simulate(
        swim_rhs(model, current, energy=energy) if compiled is None else None,
        np.append(x0, np.zeros(len(ENERGY_STATES))) if energy else x0,
        settings,
        params=generator,
        t_start=t0,
        state_names=(*model.state_names, *ENERGY_STATES) if energy else model.state_names,
        periodic_events=periodic_events,
        state_events=state_events,
        timed_events=schedule_events(schedule),
        outputs=swim_outputs(model),
        output_names=SWIM_OUTPUT_NAMES,
        progress=progress,
        compiled=compiled,
        state_check=submerged_check(model.plant) if compiled is None else None,
    )


def limb_columns(column: Callable[[str], np.ndarray], prefix: str) -> np.ndarray:
    """The three limbs' samples of an output (``d_``, ``d_dot_``, ``F_``, ``d_D_``) as (n, 3)."""
    return np.column_stack([column(f"{prefix}{i}") for i in (1, 2, 3)])


def limb_reports(
    vehicle: Vehicle,
    column: Callable[[str], np.ndarray],
    *,
    sample_period: float | None = None,
    actuators: str = "report",
) -> tuple[ActuatorReport, TrackingReport]:
    """What the limbs needed against Table A1, and the limb controller's tracking error.

    ``column(name)`` returns the samples of a :data:`SWIM_OUTPUT_NAMES` output, e.g.
    ``result.output`` of a swimming run; ``sample_period`` [s] and ``actuators`` as
    :func:`~bauv_cli.propulsion.actuator.actuator_check`.
    """
    limbs = partial(limb_columns, column)
    actuator = actuator_check(
        vehicle.actuator, limbs("d_dot_"), limbs("F_"), limbs("d_"),
        sample_period=sample_period, actuators=actuators,
    )  # fmt: skip
    tracking = tracking_report(column("beta"), column("beta_desired"), limbs("d_"), limbs("d_D_"))
    return actuator, tracking


def captive_time_series(
    propulsion: PropulsionModel,
    generator: FlappingGenerator,
    nu: Sequence[float] | np.ndarray,
    settings: SimulationSettings,
    progress: Callable[[float], None] | None = None,
    *,
    use_compiled: bool = True,
) -> np.ndarray:
    """The propulsion alone at a fixed vehicle velocity (captive or towed hull).

    Returns rows (t, SWIM_OUTPUT_NAMES...) at the output rate over ``settings.duration``; the
    final sample (which starts no step) is left out so that windows of whole periods stay
    whole. The ``ideal`` limb controller has no state: it is evaluated on the output grid.
    ``use_compiled``: take the steps in the compiled kernels (when they can run the model,
    :func:`captive_compiled`); ``False`` integrates the propulsion's rates in Python with
    :func:`~bauv_cli.simulation.integrator.simulate` (the reference the tests hold it to).
    """
    nu = np.asarray(nu, dtype=float)
    check_step(propulsion, settings.dt)
    if use_compiled and propulsion.packed is not None:
        return captive_compiled(propulsion, generator, nu, settings, progress)
    if propulsion.n_states == 0:
        n = round(settings.duration * settings.output_rate)
        times = np.arange(n) / settings.output_rate
        return np.array(
            [[t, *output_row(propulsion, propulsion_step(propulsion, t, np.zeros(0), nu, generator),
                             nu)]
             for t in times]
        )  # fmt: skip

    def rhs(t: float, x: np.ndarray, params: FlappingGenerator) -> np.ndarray:
        return np.array(propulsion_rates(propulsion, t, x, nu, params)[0])

    def outputs(t: float, x: np.ndarray, params: FlappingGenerator) -> list[float]:
        return output_row(propulsion, propulsion_step(propulsion, t, x, nu, params), nu)

    result = simulate(
        rhs,
        initial_state(propulsion, generator),
        settings,
        params=generator,
        state_names=PROPULSION_STATE_NAMES,
        outputs=outputs,
        output_names=SWIM_OUTPUT_NAMES,
        progress=progress,
    )
    keep = result.time < settings.duration - 1e-9
    return np.column_stack([result.time[keep], result.outputs[keep]])


def captive_compiled(
    propulsion: PropulsionModel,
    generator: FlappingGenerator,
    nu: np.ndarray,
    settings: SimulationSettings,
    progress: Callable[[float], None] | None = None,
) -> np.ndarray:
    """:func:`captive_time_series` in the compiled kernels (the same steps, samples and rows).

    The time grid is :func:`~bauv_cli.simulation.integrator.simulate`'s (t_start = 0, the last
    step shortened when the duration is not a whole number of steps); ``progress`` is called
    after every chunk of about a second of steps.
    """
    mech, fin, gen = propulsion.packed, propulsion.fin_load.model.packed, generator.packed
    n_p = propulsion.n_states
    x = np.zeros(12 + n_p)
    x[6:12] = nu
    x[12:] = initial_state(propulsion, generator)
    if n_p == 0:
        times = np.arange(round(settings.duration * settings.output_rate)) / settings.output_rate
        return np.column_stack([times, captive_outputs(mech, fin, gen, x, times)])
    dt, duration, every = settings.dt, settings.duration, settings.output_every
    n_full = math.floor(duration / dt + TIME_TOLERANCE)
    remainder = duration - n_full * dt
    n_steps = n_full + (1 if remainder > TIME_TOLERANCE * dt else 0)
    times = np.zeros(n_steps // every + 2)
    outputs = np.empty((times.size, len(SWIM_OUTPUT_NAMES)))
    outputs[0] = captive_outputs(mech, fin, gen, x, times[:1])[0]  # t = 0, before the first step
    clock = np.array([0.0, dt, 0, 0, n_full, remainder, duration, n_steps, every], dtype=float)
    names = PROPULSION_STATE_NAMES[:n_p]
    step, count, chunk = 0, 1, max(every, round(1.0 / dt))
    while step < n_steps:
        clock[2], clock[3] = step, min(chunk, n_steps - step)
        done, count = captive_advance(mech, fin, gen, x, clock, (times, outputs), count, names)
        step += done
        if progress is not None:
            progress(float(times[count - 1]))
    keep = times[:count] < duration - 1e-9
    return np.column_stack([times[:count][keep], outputs[:count][keep]])
