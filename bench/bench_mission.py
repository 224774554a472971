"""Benchmark of a whole waypoint mission: the real-time factor of ``missions/paper-table5.yaml``.

Run as ``python bench/bench_mission.py``. Flies the shipped Table 5 mission (shipped guidance,
built-in vehicle, default step) three times and prints the best wall time and the real-time
factor (simulated time / wall time), for the pd limbs and for the ideal controller.
"""

from __future__ import annotations

import time

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.overrides import replaced
from bauv_cli.guidance.mission import run_mission


def main() -> None:
    vehicle = load_vehicle()
    mission = load_mission(builtin_missions()["paper-table5"])
    for controller in ("pd", "ideal"):
        plan = replaced(mission, {"simulation.limb_controller": controller})
        best, simulated = float("inf"), 0.0
        for _ in range(3):
            start = time.perf_counter()
            run = run_mission(vehicle, plan)
            best = min(best, time.perf_counter() - start)
            simulated = run.result.final_time
        print(f"{controller:5s} paper-table5: {simulated:6.1f} s simulated in {best:6.2f} s wall, "
              f"real-time factor {simulated / best:5.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
