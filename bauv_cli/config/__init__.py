"""Schemas and loading of vehicle, scenario and mission files (the lowest layer).

The error types are imported with the package; the schemas and the loader (pydantic, numpy,
YAML) only when first asked for (PEP 562), so that ``bauv --help`` and the light modules
(:mod:`~bauv_cli.config.errors`, :mod:`~bauv_cli.config.nomenclature`) start fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from bauv_cli.config.errors import InputError, SimulationError
from bauv_cli.lazy import lazy_exports

if TYPE_CHECKING:
    from bauv_cli.config.loading import builtin_vehicle_path, load_vehicle
    from bauv_cli.config.schema import Vehicle

#: The lazily imported names and the module of each.
_LAZY = {
    "Vehicle": "bauv_cli.config.schema",
    "builtin_vehicle_path": "bauv_cli.config.loading",
    "load_vehicle": "bauv_cli.config.loading",
}

__all__ = ["InputError", "SimulationError", "Vehicle", "builtin_vehicle_path", "load_vehicle"]


__getattr__, __dir__ = lazy_exports(globals(), _LAZY)
