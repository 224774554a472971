"""Benchmark of the 6-DOF plant: one evaluation, and a 60 s open-loop run at the default step.

Run as ``python bench/bench_plant.py``. Prints the cost of one ``vehicle_derivatives`` call
deep under water (the Fossen g(eta) fast path) and at the surface (the hull slices of the free
surface), and the real-time factor (simulated time / wall time) of a 60 s run at the default
step under a constant body wrench (no propulsion yet), started at the surface and deep.
"""

from __future__ import annotations

import time
import timeit

import numpy as np

from bauv_cli.config import Vehicle, load_vehicle
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics.plant import build_plant, vehicle_derivatives
from bauv_cli.simulation import open_loop_rhs, simulate

WRENCH = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 0.02])  # N and N m: surge thrust, a yaw moment


def per_call_us(function, repeat: int = 7, number: int = 20000) -> float:
    """Best-of-``repeat`` mean cost of one call [us]."""
    return min(timeit.repeat(function, repeat=repeat, number=number)) / number * 1e6


def main() -> None:
    vehicle = load_vehicle()
    start = time.perf_counter()
    model = build_plant(vehicle)
    build_ms = (time.perf_counter() - start) * 1e3
    nu = np.array([0.5, 0.05, -0.02, 0.1, 0.05, 0.2])
    deep = np.array([0.0, 0.0, 2.0, 0.05, 0.03, 0.3])
    surface = np.array([0.0, 0.0, 0.036, 0.05, 0.03, 0.3])
    print(f"build_plant (once per run):        {build_ms:8.1f} ms")
    deep_us = per_call_us(lambda: vehicle_derivatives(model, deep, nu, WRENCH))
    surface_us = per_call_us(lambda: vehicle_derivatives(model, surface, nu, WRENCH))
    print(f"plant evaluation, deep:            {deep_us:8.2f} us")
    print(f"plant evaluation, at the surface:  {surface_us:8.2f} us")
    settings = SimulationSettings()
    data = vehicle.model_dump()
    data["mass"]["B"] = data["mass"]["W"]  # neutral: stays deep on the g(eta) fast path
    neutral = build_plant(Vehicle.model_validate(data))
    runs = (("from the surface (z0 = 0)", model, 0.0), ("deep (z0 = 5 m, W = B)", neutral, 5.0))
    for label, run_model, depth in runs:
        x0 = np.zeros(12)
        x0[2] = depth
        start = time.perf_counter()
        result = simulate(open_loop_rhs(run_model, WRENCH), x0, settings)
        wall = time.perf_counter() - start
        end = result.final_state
        print(
            f"60 s open loop {label:26s}: wall {wall:5.2f} s, real-time factor "
            f"{settings.duration / wall:5.1f}, {result.steps} steps of {settings.dt} s, "
            f"{wall / result.steps * 1e6:5.1f} us/step, end at "
            f"({end[0]:.2f}, {end[1]:.2f}, {end[2]:.3f}) m"
        )


if __name__ == "__main__":
    main()
