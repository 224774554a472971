"""Open-loop trials (the paper's Set 2, Figures 14-17): a flapping schedule, no guidance.

``run_open_loop(vehicle, scenario)`` is a pure function of its inputs: it builds the swimming
model once, turns the schedule into flapping requests (each taking effect at the next neutral
position of the running law) and integrates from the scenario's initial state. The state
carries the positive and the net limb work after the vehicle's and the propulsion's
(``ENERGY_STATES``, issue 20).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from bauv_cli.config.scenario import Current, Scenario, ScheduleEntry
from bauv_cli.config.schema import Vehicle
from bauv_cli.dynamics.plant import PlantModel
from bauv_cli.propulsion.actuator import ActuatorReport
from bauv_cli.propulsion.controller import TrackingReport
from bauv_cli.propulsion.fin_load import FinFlowReport, fin_flow_report
from bauv_cli.propulsion.flapping import FlappingParameters, flapping_parameters
from bauv_cli.simulation.results import SimulationResult
from bauv_cli.simulation.swim import (
    build_swim_model,
    current_array,
    limb_reports,
    run_swim,
)


@dataclass(frozen=True)
class OpenLoopResult:
    """A finished open-loop run: the sampled trajectory and what the limbs needed."""

    name: str
    result: SimulationResult
    actuator: ActuatorReport
    tracking: TrackingReport
    fin_flow: FinFlowReport
    current: Current = field(default_factory=Current)
    #: The vehicle's weight W [N] and surge drag X_u|u| [kg/m] (the energy block's constants).
    weight: float = math.nan
    surge_drag: float = math.nan


def schedule_parameters(entry: ScheduleEntry) -> FlappingParameters:
    """Flapping parameters of one (already validated) schedule entry."""
    if entry.mode == "off":
        return flapping_parameters("off")
    return flapping_parameters(entry.mode, entry.case_number, entry.frequency)


def run_open_loop(
    vehicle: Vehicle,
    scenario: Scenario,
    progress: Callable[[float], None] | None = None,
    *,
    plant: PlantModel | None = None,
) -> OpenLoopResult:
    """Fly ``scenario`` with ``vehicle``: the schedule's flapping, no guidance.

    ``plant``: the vehicle's plant if the caller has built it already (:func:`build_swim_model`).
    """
    sim = scenario.simulation
    model = build_swim_model(vehicle, controller=sim.limb_controller, plant=plant, actuators=sim.actuators)
    schedule = [(entry.t, schedule_parameters(entry)) for entry in scenario.schedule]
    current = current_array(scenario.environment.current)
    eta0, nu0 = scenario.initial_state.eta, scenario.initial_state.velocity  # nu: through the water
    result = run_swim(
        model, eta0, nu0, schedule, sim.settings(), progress=progress, current=current, energy=True
    )  # fmt: skip
    actuator, tracking = limb_reports(
        vehicle, result.output, sample_period=1.0 / sim.output_rate, actuators=sim.actuators
    )
    return OpenLoopResult(
        name=scenario.name, result=result, actuator=actuator, tracking=tracking,
        fin_flow=fin_flow_report(result.output("fin_axial_flow")),
        current=scenario.environment.current, weight=model.plant.weight,
        surge_drag=float(model.plant.coefficients["X_uu"]),
    )  # fmt: skip
