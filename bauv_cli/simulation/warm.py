"""Compiling the simulation core ahead of a run (numba's on-disk cache).

The kernels are compiled on their first call and cached next to their modules (or in numba's
user cache when the package is read-only), so only the first run on a machine pays for the
compilation. :func:`warm_kernels` makes that first call on a tiny run of every kind (pd and
ideal limbs, a mission's path length, the Python entry points), and :func:`kernels_cached`
tells whether the cache is already there for the kernels a run calls (:func:`run_kernels`), so
that the command line can say it is compiling exactly when it is.
"""

from __future__ import annotations

import inspect
import os
import pickletools
import sys
import time
from pathlib import Path

import numpy as np

from bauv_cli.config.schema import Vehicle
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics import kernels as dynamics_kernels
from bauv_cli.dynamics.jit import compiled_core
from bauv_cli.dynamics.plant import vehicle_derivatives, vehicle_forces
from bauv_cli.propulsion import kernels as propulsion_kernels
from bauv_cli.propulsion import step_kernels
from bauv_cli.propulsion.controller import IDEAL, PD, propulsion_step
from bauv_cli.propulsion.fin_load import caudal_fin_load, fin_load_model
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case
from bauv_cli.simulation import kernels
from bauv_cli.simulation.cache import repair_kernel_cache
from bauv_cli.simulation.shipped import numba_folder, use_shipped_cache
from bauv_cli.simulation.swim import build_swim_model, captive_time_series, initial_swim_state, run_swim


def entry_kernels() -> tuple:
    """The kernels that Python calls (each compiled and cached on its own)."""
    return (
        kernels.advance_kernel, kernels.swim_outputs_kernel, step_kernels.propulsion_kernel,
        dynamics_kernels.vehicle_rates_kernel, dynamics_kernels.vehicle_forces_kernel,
        propulsion_kernels.fin_terms_kernel, kernels.captive_advance_kernel,
        kernels.captive_outputs_kernel,
    )  # fmt: skip


#: The entry kernels each kind of run calls from Python (and compiles, with the kernels they
#: call inside): a free-swimming run (openloop, mission, campaign, maneuver) steps the whole
#: vehicle in two kernels, a captive one (sweep) only the propulsion, in its own two (issue
#: 23); calibrate runs both (its stability criterion is captive). A kernel that only other
#: kernels call is compiled into them and is not asked for: numba does not write it again
#: once its callers are cached, so asking for it would announce a compilation forever.
RUN_KINDS = ("swim", "captive", "calibrate", "all")


def run_kernels(run: str = "all") -> tuple:
    """The entry kernels that a run of kind ``run`` (one of :data:`RUN_KINDS`) compiles."""
    swim = (kernels.advance_kernel, kernels.swim_outputs_kernel)
    captive = (kernels.captive_advance_kernel, kernels.captive_outputs_kernel)
    if run == "swim":
        return swim
    if run == "captive":
        return captive
    if run == "calibrate":
        return swim + captive
    if run == "all":
        return entry_kernels()
    raise ValueError(f"run kind {run!r} is not one of {RUN_KINDS}")


def index_path(kernel) -> Path | None:
    """The path of numba's cache index of ``kernel`` (a dispatcher), named as numba names it.

    ``<module>.<qualified name>-<first line>.py<major><minor><abiflags>.nbi`` in the folder
    numba caches the module in (:func:`~bauv_cli.simulation.shipped.numba_folder`); ``None``
    when there is none. Plain paths from the dispatcher's public ``py_func``.
    """
    function = kernel.py_func
    module_file = Path(os.path.abspath(inspect.getfile(function)))
    folder = numba_folder(module_file)
    if folder is None:
        return None
    name = f"{module_file.stem}.{function.__qualname__}".replace("<", "").replace(">", "")
    major, minor = sys.version_info[:2]
    return folder / f"{name}-{function.__code__.co_firstlineno}.py{major}{minor}{sys.abiflags}.nbi"


def index_version(path: Path) -> str | None:
    """The numba version an index was written by (its first pickle, a string), or ``None``.

    Read from the pickle's opcodes (:func:`pickletools.genops`): nothing is unpickled.
    """
    try:
        with open(path, "rb") as stream:
            for opcode, argument, _position in pickletools.genops(stream):
                if isinstance(argument, str) and "UNICODE" in opcode.name:
                    return argument
                if opcode.name == "STOP":
                    return None
    except (OSError, ValueError):
        return None
    return None


def kernels_cached(entry: tuple | None = None) -> bool:
    """Whether every kernel of ``entry`` (default: every entry kernel) is in numba's on-disk cache.

    Its index is where numba will look and was written by this numba (an index of another
    numba, e.g. a shipped core, is ignored by numba). False when it cannot tell. A run that
    would compile nothing finds its kernels cached, so the command line says "compiling" only
    when it will.
    """
    try:
        indexes = [index_path(kernel) for kernel in entry or entry_kernels()]
    except (AttributeError, TypeError, OSError):  # pragma: no cover - not a dispatcher
        return False
    from importlib.metadata import version

    numba_version = version("numba")  # without importing numba
    return all(index is not None and index_version(index) == numba_version for index in indexes)


def warm_kernels(vehicle: Vehicle) -> float:
    """Compile (or load) every kernel by a short run of each kind; returns the wall time [s].

    Damaged cache files are removed first (:func:`~bauv_cli.simulation.cache.repair_kernel_cache`),
    so that a worker with a damaged cache compiles instead of failing, and the compiled core
    shipped with the package is made usable or retired
    (:func:`~bauv_cli.simulation.shipped.use_shipped_cache`). With the ahead-of-time core
    (:func:`~bauv_cli.dynamics.jit.compiled_core`) the same runs only load it: numba is not
    imported.
    """
    start = time.perf_counter()
    if compiled_core().module is None:  # numba's cache serves the kernels (not the core)
        repair_kernel_cache()
        use_shipped_cache()
    law = flapping_case("sideways", "full", 2.0)
    settings = SimulationSettings(duration=0.02)
    for controller in (PD, IDEAL):
        model = build_swim_model(vehicle, controller=controller)
        run_swim(model, [0, 0, 0.1, 0, 0, 0], [0.5, 0, 0, 0, 0, 0], [(0.0, law)], settings)
        generator = FlappingGenerator.start(law)
        state = initial_swim_state(model, generator, np.zeros(6), np.zeros(6))
        propulsion_step(model.propulsion, 0.01, state[12:], np.zeros(6), generator)
        captive_time_series(model.propulsion, generator, np.zeros(6), settings)
    model = build_swim_model(vehicle)
    vehicle_derivatives(model.plant, np.zeros(6), np.zeros(6), np.zeros(6))
    vehicle_forces(model.plant, np.zeros(6), np.zeros(6))
    e, n = np.array([-1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    caudal_fin_load(fin_load_model(vehicle), e, n, np.zeros(3), np.zeros(3), np.zeros(6))
    return time.perf_counter() - start
