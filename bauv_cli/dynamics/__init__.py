"""Vehicle dynamics: kinematics (Eqs. 7-9), the 6-DOF plant (Eqs. 32-50) and the free surface.

The names below are imported from their modules when first asked for (PEP 562): importing one
module of the package does not build the others.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from bauv_cli.dynamics.kinematics import J1, J2, eta_dot
    from bauv_cli.dynamics.plant import PlantModel, build_plant, vehicle_derivatives

#: The lazily imported names and the module of each.
_LAZY = {
    "J1": "bauv_cli.dynamics.kinematics",
    "J2": "bauv_cli.dynamics.kinematics",
    "eta_dot": "bauv_cli.dynamics.kinematics",
    "PlantModel": "bauv_cli.dynamics.plant",
    "build_plant": "bauv_cli.dynamics.plant",
    "vehicle_derivatives": "bauv_cli.dynamics.plant",
}

__all__ = ["J1", "J2", "PlantModel", "build_plant", "eta_dot", "vehicle_derivatives"]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
