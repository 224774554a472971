"""The reference path and the compiled core side by side (issue 9's benchmark).

Run as ``python bench/bench_core.py`` (about 3 minutes on the 2-core machine; ``--quick``
shortens the reference runs to 5 s of simulated time). It prints, for the pd limbs:

* microseconds per right-hand side: the matrix-form reference (``swim_rhs``, Python) and the
  kernel inside compiled code (a long chunk of ``advance_kernel`` divided by its 4 evaluations
  per step);
* the real-time factor (simulated / wall time) of the 60 s open-loop sideways run (full range,
  2 Hz) and of ``missions/paper-table5.yaml``, both paths, inside this process with a warm cache;
* start-up: ``bauv openloop sideways`` end to end in a fresh process with an empty numba cache
  (cold: it compiles) and again with that cache (warm), with their real-time factors;
* ``bauv --help`` (best of 5).

The reference runs are the same runs through :func:`~bauv_cli.simulation.integrator.simulate`
with ``use_compiled=False``; their real-time factor does not depend on the run's length.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
import timeit

import numpy as np

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.overrides import replaced
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.guidance.mission import run_mission
from bauv_cli.propulsion.flapping import FlappingGenerator, flapping_case
from bauv_cli.simulation.swim import build_swim_model, initial_swim_state, run_swim, swim_rhs
from bauv_cli.simulation.warm import warm_kernels

SIDEWAYS = flapping_case("sideways", "full", 2.0)
START = ([1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2], np.zeros(6))


def best_wall(function, repeat: int) -> float:
    """Best wall time of ``repeat`` calls [s]."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def rhs_costs(vehicle) -> tuple[float, float]:
    """(reference, compiled) cost of one right-hand side [us]."""
    model = build_swim_model(vehicle)
    generator = FlappingGenerator.start(SIDEWAYS)
    x = initial_swim_state(model, generator, [0, 0, 0.035, 0, 0, 0], [0.5, 0, 0, 0, 0, 0.1])
    rhs = swim_rhs(model)
    reference = min(timeit.repeat(lambda: rhs(0.13, x, generator), repeat=3, number=300)) / 300 * 1e6
    settings = SimulationSettings(duration=200.0)
    wall = best_wall(lambda: run_swim(model, *START, [(0.0, SIDEWAYS)], settings), 3)
    compiled = wall / (4 * round(settings.duration / settings.dt)) * 1e6  # includes sampling
    return reference, compiled


def openloop_factors(vehicle, reference_duration: float) -> tuple[float, float]:
    """(reference, compiled) real-time factor of the 60 s open-loop sideways run."""
    model = build_swim_model(vehicle)
    full = SimulationSettings(duration=60.0)
    compiled = 60.0 / best_wall(lambda: run_swim(model, *START, [(0.0, SIDEWAYS)], full), 5)
    short = SimulationSettings(duration=reference_duration)
    wall = best_wall(lambda: run_swim(model, *START, [(0.0, SIDEWAYS)], short, use_compiled=False), 1)
    return reference_duration / wall, compiled


def mission_factors(vehicle, reference_time: float | None) -> tuple[float, float, float]:
    """(reference, compiled) real-time factor of paper-table5 and its simulated time [s]."""
    mission = load_mission(builtin_missions()["paper-table5"])
    runs = []
    compiled = best_wall(lambda: runs.append(run_mission(vehicle, mission)), 5)
    simulated = runs[-1].result.final_time
    if reference_time is not None:
        mission = replaced(mission, {"simulation.max_time": reference_time})
    reference_runs = []
    wall = best_wall(lambda: reference_runs.append(run_mission(vehicle, mission, use_compiled=False)), 1)
    return reference_runs[-1].result.final_time / wall, simulated / compiled, simulated


def command_wall(arguments: list[str], env: dict[str, str], cwd: str) -> float:
    """Wall time of one ``bauv`` command in a fresh process [s]."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "bauv_cli", *arguments], cwd=cwd, env=env, check=True,
                   capture_output=True)  # fmt: skip
    return time.perf_counter() - start


def startup() -> tuple[float, float, float]:
    """(cold, warm) wall time of ``bauv openloop sideways`` and the best ``bauv --help`` [s]."""
    with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as work:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        arguments = ["openloop", "sideways", "--out", "out"]
        cold = command_wall(arguments, env, work)
        warm = min(command_wall(arguments, env, work) for _ in range(3))
        help_wall = min(command_wall(["--help"], env, work) for _ in range(5))
    return cold, warm, help_wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="reference runs of 5 s only")
    quick = parser.parse_args().quick
    vehicle = load_vehicle()
    print(f"warming the compiled core: {warm_kernels(vehicle):.2f} s")
    reference_rhs, compiled_rhs = rhs_costs(vehicle)
    print(f"right-hand side [us]          reference {reference_rhs:9.1f}   compiled {compiled_rhs:7.2f}")
    reference, compiled = openloop_factors(vehicle, 5.0 if quick else 20.0)
    print(f"60 s open loop, real time x   reference {reference:9.2f}   compiled {compiled:7.0f}")
    reference, compiled, simulated = mission_factors(vehicle, 5.0 if quick else None)
    print(f"paper-table5 ({simulated:.1f} s), real time x "
          f"reference {reference:6.2f}   compiled {compiled:7.0f}")  # fmt: skip
    cold, warm, help_wall = startup()
    print(f"bauv openloop sideways [s]    cold {cold:6.2f} (x{60 / cold:5.1f})   "
          f"warm {warm:6.2f} (x{60 / warm:5.1f})")  # fmt: skip
    print(f"bauv --help [s]               {help_wall:6.3f}")


if __name__ == "__main__":
    main()
