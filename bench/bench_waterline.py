"""The waterline sums alone and the kernel's right-hand side in surface cruise (issue 23, item 4).

Run as ``python bench/bench_waterline.py`` (about 1 minute on the 2-core machine). It prints:

* nanoseconds per call of this tree's
  :func:`~bauv_cli.dynamics.kernels.slice_sums_kernel` (48 slices) and of the candidate
  :func:`candidate_sums` (a branch-free asin polynomial in a vectorised first pass, the six
  sums in slice order in a second; docs/model.md, "Waterline sums"), each called from
  compiled code, best of ``--repeat``, in two sets of poses: ``cruise`` (the poses of the
  ``paper-table5`` surface cruise: z = 0.036 m, theta = -0.011 rad, 40 of 48 slices pierce the
  surface) and ``pierce45`` (level poses with 45 of 48 slices piercing, as issue 23 counts);
* nanoseconds per :func:`~bauv_cli.dynamics.kernels.vehicle_rates_kernel` call (the plant's
  Eqs. 7-9 and 50 without the propulsion) in the cruise poses, moving at 0.5 m/s;
* microseconds per swimming right-hand side (plant and propulsion) inside the compiled
  core, measured as ``bench/bench_core.py`` does (a 200 s sideways run at the surface divided
  by its 4 evaluations per step, sampling included), best of ``--repeat``;
* with ``--mission``, the in-process real-time factor of ``missions/paper-table5.yaml``
  (simulated time / CPU time of ``run_mission``, best of 3);
* with ``--fit``, only the fit of :data:`ASIN_COEFFICIENTS` (the least-squares polynomial of
  degree 11 on 600 Chebyshev nodes of [0, 1/4] through the Taylor series of asin, summed in
  50-digit decimals) and the largest error of :func:`candidate_asin` against 120-bit mpmath
  when mpmath is installed.

Times are this thread's CPU time (``time.thread_time``), not wall time: the machine is shared,
and a run that waits for a core does not count its wait.

The last two lines time whatever tree is imported: point ``PYTHONPATH`` at another checkout
(the commit that put the candidate into the kernel, named in docs/model.md) to compare. The
kernel's slice table is taken as that tree's runs take it
(``kernels.slice_work_table`` when the tree has it).
"""

from __future__ import annotations

import argparse
import math
import time
from decimal import Decimal, localcontext

import numpy as np
from numba import njit

from bauv_cli.config import load_vehicle
from bauv_cli.config.loading import builtin_missions, load_mission
from bauv_cli.config.settings import SimulationSettings
from bauv_cli.dynamics import kernels
from bauv_cli.guidance.mission import run_mission
from bauv_cli.propulsion.flapping import flapping_case
from bauv_cli.simulation.swim import build_swim_model, run_swim
from bauv_cli.simulation.warm import warm_kernels

SIDEWAYS = flapping_case("sideways", "full", 2.0)
START = ([1.0, 0.0, 0.0, 0.0, 0.0, -math.pi / 2], np.zeros(6))
CRUISE = (0.0362, -0.0108)  # paper-table5's surface cruise: median z [m], theta [rad]
#: The candidate's asin(s) = s + s z P(z), z = s^2 on [0, 1/4]: P's coefficients, z^0 first
#: (``--fit`` refits them). A copy of ``bauv_cli.dynamics.kernels``' (the kernel adopted), kept
#: here so that the script times it against an older tree's kernel, which has none.
ASIN_COEFFICIENTS = (
    0.16666666666666657, 0.07500000000021159, 0.04464285710232609, 0.03038194745001728,
    0.022372044698945225, 0.01735531833382674, 0.013928941550512499, 0.011881001721001596,
    0.007775749283688381, 0.016118527714692542, -0.010891716567486125, 0.028274811243650555,
)  # fmt: skip
_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9, _A10, _A11 = ASIN_COEFFICIENTS
HALF_PI = 0.5 * math.pi
#: Rows of the candidate's table: the 8 constant rows of the kernel's, then 3 scratch rows.
CANDIDATE_ROWS = 11


@njit(error_model="numpy")
def candidate_asin(x):  # pragma: no cover - compiled
    """asin(x) on [-1, 1] without a branch or a call (Cephes' reduction above |x| = 1/2)."""
    t = abs(x)
    big = t > 0.5
    z = (1.0 - t) * 0.5 if big else t * t
    s = math.sqrt(z) if big else t
    p = _A11
    for c in (_A10, _A9, _A8, _A7, _A6, _A5, _A4, _A3, _A2, _A1, _A0):
        p = p * z + c
    r = s + s * z * p
    r = HALF_PI - 2.0 * r if big else r
    return math.copysign(r, x)


@njit(error_model="numpy")
def candidate_sums(table, z, st, ct):  # pragma: no cover - compiled
    """The two-pass slice sums on a rows x slices table (docs/model.md, "Waterline sums").

    First pass (no call, no sum: vectorised): A/r^2 = pi/2 + asin(d/r) + (d/r) sqrt(1 - (d/r)^2),
    the chord and its root into rows 8-10; second pass: the six sums in slice order.
    """
    inverse_ct = 1.0 / ct
    n = table.shape[1]
    for i in range(n):
        ratio = (z * table[0, i] - st * table[1, i]) * inverse_ct
        ratio = min(max(ratio, -1.0), 1.0)
        chord = 1.0 - ratio * ratio
        root = math.sqrt(chord)
        table[8, i] = HALF_PI + candidate_asin(ratio) + ratio * root
        table[9, i] = chord
        table[10, i] = root
    volume = first_x = first_n = beam0 = beam1 = beam2 = 0.0
    for i in range(n):
        shape, chord = table[8, i], table[9, i]
        volume += table[2, i] * shape
        first_x += table[3, i] * shape
        first_n += table[4, i] * chord * table[10, i]
        beam0 += table[5, i] * chord
        beam1 += table[6, i] * chord
        beam2 += table[7, i] * chord
    return volume, first_x, first_n, beam0, beam1, beam2


def candidate_table(hull) -> np.ndarray:
    """The candidate's table of the hull slices (the kernel's 8 rows, then 3 scratch rows)."""
    table = np.zeros((CANDIDATE_ROWS, hull.x.size))
    table[:8] = (
        hull.inverse_radius, hull.x_over_radius, hull.area_weights[0], hull.area_weights[1],
        hull.moment_weights, hull.beam_weights[0], hull.beam_weights[1], hull.beam_weights[2],
    )  # fmt: skip
    return table


@njit(error_model="numpy")
def _sums_loop(sums, slices, poses, n):  # pragma: no cover - compiled
    """Call ``sums`` (a slice-sums kernel) n times over the poses (z, sin, cos theta) in turn."""
    acc = 0.0
    for k in range(n):
        j = k % poses.shape[0]
        out = sums(slices, poses[j, 0], poses[j, 1], poses[j, 2])
        acc += out[0] + out[1] + out[2] + out[3] + out[4] + out[5]
    return acc


@njit(error_model="numpy")
def _rates_loop(plant, slices, states, tau, current, out, status, info, n):  # pragma: no cover
    """Call vehicle_rates_kernel n times over the states in turn."""
    acc = 0.0
    for k in range(n):
        kernels.vehicle_rates_kernel(
            plant, slices, states[k % states.shape[0]], tau, current, 0.0, out, status, info
        )
        acc += out[2] + out[8] + out[10]
    return acc


def piercing(hull, z: float, theta: float) -> int:
    """How many slices cross the waterline at (z, theta)."""
    ratio = (z - hull.x * math.sin(theta)) / (math.cos(theta) * hull.radius)
    return int(np.sum(np.abs(ratio) < 1.0))


def pose_sets(hull) -> dict[str, np.ndarray]:
    """Rows (z, sin theta, cos theta): the cruise poses and level poses with 45 slices piercing."""
    rng = np.random.default_rng(23)
    z0, theta0 = CRUISE
    cruise = [(z0 + rng.normal(0, 2e-4), theta0 + rng.normal(0, 1e-3)) for _ in range(64)]
    level = [z for z in np.linspace(-0.07, 0.07, 14001) if piercing(hull, z, 0.0) == 45]
    chosen = np.array(level)[np.linspace(0, len(level) - 1, 64).astype(int)]
    pierce45 = [(z, 0.0) for z in chosen]
    return {
        name: np.array([(z, math.sin(t), math.cos(t)) for z, t in poses])
        for name, poses in (("cruise", cruise), ("pierce45", pierce45))
    }


def slice_sums_ns(sums, table: np.ndarray, poses: np.ndarray, repeat: int, n: int = 200_000) -> float:
    """Best time of one ``sums`` call over ``poses`` [ns]."""
    _sums_loop(sums, table, poses, 10)
    best = math.inf
    for _ in range(repeat):
        start = time.thread_time()
        _sums_loop(sums, table, poses, n)
        best = min(best, time.thread_time() - start)
    return best / n * 1e9


def rates_ns(plant: np.ndarray, table: np.ndarray, poses: np.ndarray, repeat: int, n: int = 200_000) -> float:
    """Best time of one vehicle_rates_kernel call in the poses, u = 0.5 m/s [ns]."""
    states = np.zeros((poses.shape[0], 12))
    states[:, 2], states[:, 4] = poses[:, 0], np.arctan2(poses[:, 1], poses[:, 2])
    states[:, 6], states[:, 8], states[:, 10] = 0.5, 0.01, 0.02
    buffers = (np.full(6, 0.1), kernels.STILL_WATER, np.empty(12), np.zeros(2, np.int64), np.zeros(1))
    _rates_loop(plant, table, states, *buffers, 10)
    best = math.inf
    for _ in range(repeat):
        start = time.thread_time()
        _rates_loop(plant, table, states, *buffers, n)
        best = min(best, time.thread_time() - start)
    return best / n * 1e9


def rhs_us(model, repeat: int) -> float:
    """Compiled cost of one right-hand side in a 200 s sideways run at the surface [us]."""
    settings = SimulationSettings(duration=200.0)
    best = math.inf
    for _ in range(repeat):
        start = time.thread_time()
        run_swim(model, *START, [(0.0, SIDEWAYS)], settings)
        best = min(best, time.thread_time() - start)
    return best / (4 * round(settings.duration / settings.dt)) * 1e6


def mission_factor(vehicle) -> float:
    """Real-time factor of paper-table5 inside this process (CPU time, best of 3)."""
    mission = load_mission(builtin_missions()["paper-table5"])
    best, simulated = math.inf, 0.0
    for _ in range(3):
        start = time.thread_time()
        simulated = run_mission(vehicle, mission).result.final_time
        best = min(best, time.thread_time() - start)
    return simulated / best


def asin_series(z: float) -> Decimal:
    """(asin(s) / s - 1) / z at z = s^2 from the Taylor series, in 50-digit decimals."""
    with localcontext() as context:
        context.prec = 50
        total, term, power = Decimal(0), Decimal(1), Decimal(1)
        for n in range(1, 400):  # a_n = (2n)! / (4^n n!^2 (2n + 1)), times z^(n-1)
            term = term * (2 * n - 1) / (2 * n)
            piece = term / (2 * n + 1) * power
            total += piece
            power *= Decimal(z)
            if abs(piece) < Decimal(10) ** -45:
                break
        return total


def fit_asin() -> None:
    """Print the fitted coefficients, then the measured error of asin_kernel."""
    nodes = 0.125 * (1.0 - np.cos(np.pi * (np.arange(600) + 0.5) / 600))
    values = np.array([float(asin_series(float(z))) for z in nodes])
    fit = np.polynomial.Polynomial.fit(nodes, values, 11, domain=[0, 0.25], window=[0, 0.25])
    coefficients = tuple(float(c) for c in fit.convert().coef)
    print("coefficients", coefficients)
    print("equal to ASIN_COEFFICIENTS:", coefficients == ASIN_COEFFICIENTS)
    try:
        import mpmath
    except ImportError:
        print("(no mpmath here: its error is not measured)")
        return
    mpmath.mp.prec = 120
    ends = 1.0 - np.logspace(-17, 0, 4001)
    points = np.concatenate((np.linspace(-1.0, 1.0, 60_001), ends, -ends))
    error = max(abs(candidate_asin(x) - float(mpmath.asin(mpmath.mpf(float(x))))) for x in points)
    print(f"max |candidate_asin - asin| on {points.size} points: {error:.3g}")


TREE_KIND = {False: "the acos loop", True: "the two-pass polynomial"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="best of this many timings")
    parser.add_argument("--mission", action="store_true", help="also time paper-table5")
    parser.add_argument("--fit", action="store_true", help="only fit asin's polynomial")
    arguments = parser.parse_args()
    if arguments.fit:
        fit_asin()
        return
    repeat = arguments.repeat
    vehicle = load_vehicle()
    warm_kernels(vehicle)
    model = build_swim_model(vehicle)
    hull = model.plant.slices
    table = model.plant.packed[1]
    if hasattr(kernels, "slice_work_table"):
        table = kernels.slice_work_table(table)
    sets = pose_sets(hull)
    candidate = candidate_table(hull)
    print(f"this tree: {kernels.__file__} ({TREE_KIND[hasattr(kernels, 'slice_work_table')]})")
    for name, poses in sets.items():
        counts = sorted({piercing(hull, z, math.atan2(s, c)) for z, s, c in poses})
        ours = slice_sums_ns(kernels.slice_sums_kernel, table, poses, repeat)
        other = slice_sums_ns(candidate_sums, candidate, poses, repeat)
        print(f"slice sums {name:9s} this tree {ours:7.1f} ns, candidate {other:7.1f} ns per call"
              f"  (slices piercing: {counts})")  # fmt: skip
    ns = rates_ns(model.plant.packed[0], table, sets["cruise"], repeat)
    print(f"vehicle_rates_kernel cruise {ns:7.1f} ns per call")
    print(f"right-hand side (compiled)  {rhs_us(model, repeat):7.3f} us")
    if arguments.mission:
        print(f"paper-table5 in process     {mission_factor(vehicle):7.0f} x real time")


if __name__ == "__main__":
    main()
