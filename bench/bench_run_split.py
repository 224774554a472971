"""Where one mission's time goes: the compiled run loop against the Python around it (issue 23).

Run as ``python bench/bench_run_split.py [MISSION] [--runs N]`` (default: the paper's Table 4
mission, 20 runs; about 5 s). It flies the built-in mission ``N`` times in this process with a
prebuilt plant (as a campaign worker does) and prints, per run, the CPU time of the whole
``run_mission`` and of the calls of ``advance_kernel`` inside it (the compiled RK4 steps), the
rest being Python (events, guidance decisions, leg metrics), as the minimum and the median of
the runs, and the real-time factor of the best run. Which compiled core runs is said first
(the ahead-of-time core of an installed package, or numba; ``BAUV_AOT=0`` forces numba).

To compare two trees, run it with each tree's Python (an installed package: from a folder
outside the checkout) one after the other, twice: the machine is shared and its speed moves
by tens of percent from one minute to the next.
"""

from __future__ import annotations

import argparse
import statistics
import time

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.dynamics.jit import compiled_core
from bauv_cli.dynamics.plant import build_plant
from bauv_cli.guidance.mission import run_mission
from bauv_cli.simulation import compiled


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mission", nargs="?", default="paper-table4", help="a built-in mission")
    parser.add_argument("--runs", type=int, default=20, help="runs to time")
    arguments = parser.parse_args()
    vehicle = load_vehicle()
    mission = load_mission(builtin_missions()[arguments.mission])
    plant = build_plant(vehicle)
    run_mission(vehicle, mission, plant=plant)  # loads the core, builds what is cached
    print(f"core: {compiled_core().kind}")
    kernel, inside = compiled.advance_kernel, [0.0]

    def timed(*args):
        start = time.thread_time()
        try:
            return kernel(*args)
        finally:
            inside[0] += time.thread_time() - start

    compiled.advance_kernel = timed
    totals, kernels, simulated = [], [], 0.0
    try:
        for _ in range(arguments.runs):
            inside[0] = 0.0
            start = time.thread_time()
            simulated = run_mission(vehicle, mission, plant=plant).result.final_time
            totals.append(time.thread_time() - start)
            kernels.append(inside[0])
    finally:
        compiled.advance_kernel = kernel
    python = [total - inner for total, inner in zip(totals, kernels, strict=True)]

    def said(values: list[float]) -> str:
        return f"{min(values) * 1e3:6.1f} / {statistics.median(values) * 1e3:6.1f} ms"

    print(f"{arguments.mission}: {simulated:.1f} s simulated, {arguments.runs} runs (min / median CPU)")
    print(f"  whole run      {said(totals)}   ({simulated / min(totals):.0f}x real time, best run)")
    print(f"  advance_kernel {said(kernels)}")
    print(f"  Python around  {said(python)}")


if __name__ == "__main__":
    main()
