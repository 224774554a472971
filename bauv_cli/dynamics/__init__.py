"""Vehicle dynamics: kinematics (Eqs. 7-9), the 6-DOF plant (Eqs. 32-50) and the free surface.

The names below are imported from their modules when first asked for (PEP 562): importing one
module of the package does not build the others.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bauv_cli.lazy import lazy_exports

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


__getattr__, __dir__ = lazy_exports(globals(), _LAZY)
