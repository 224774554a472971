"""Fixed-step integration of the vehicle (and whatever states are appended), with events.

The names below are imported from their modules when first asked for (PEP 562): importing one
module of the package does not build the others.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bauv_cli.lazy import lazy_exports

if TYPE_CHECKING:
    from bauv_cli.simulation.events import (
        UNCHANGED,
        EventOutcome,
        EventRecord,
        PeriodicEvent,
        StateEvent,
    )
    from bauv_cli.simulation.integrator import rk4_step, simulate, vehicle_state_bounds
    from bauv_cli.simulation.results import SimulationResult
    from bauv_cli.simulation.vehicle import open_loop_rhs

#: The lazily imported names and the module of each.
_LAZY = {
    "UNCHANGED": "bauv_cli.simulation.events",
    "EventOutcome": "bauv_cli.simulation.events",
    "EventRecord": "bauv_cli.simulation.events",
    "PeriodicEvent": "bauv_cli.simulation.events",
    "StateEvent": "bauv_cli.simulation.events",
    "rk4_step": "bauv_cli.simulation.integrator",
    "simulate": "bauv_cli.simulation.integrator",
    "vehicle_state_bounds": "bauv_cli.simulation.integrator",
    "SimulationResult": "bauv_cli.simulation.results",
    "open_loop_rhs": "bauv_cli.simulation.vehicle",
}

__all__ = [
    "UNCHANGED",
    "EventOutcome",
    "EventRecord",
    "PeriodicEvent",
    "SimulationResult",
    "StateEvent",
    "open_loop_rhs",
    "rk4_step",
    "simulate",
    "vehicle_state_bounds",
]


__getattr__, __dir__ = lazy_exports(globals(), _LAZY)
