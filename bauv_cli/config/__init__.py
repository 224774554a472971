"""Schemas and loading of vehicle, scenario and mission files (the lowest layer).

The error types are imported with the package; the schemas and the loader (pydantic, numpy,
YAML) only when first asked for (PEP 562), so that ``bauv --help`` and the light modules
(:mod:`~bauv_cli.config.errors`, :mod:`~bauv_cli.config.nomenclature`) start fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from bauv_cli.config.errors import InputError, SimulationError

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


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
