"""Benchmark of what a user waits for around the kernels: start-up, a warm mission, a sweep.

Run as ``python bench/bench_startup.py`` (``--help`` for the options). Each command runs in a
fresh process, best wall time of ``--runs`` (after one warm-up run that fills numba's cache and
Python's bytecode caches):

- ``bauv --help`` and ``bauv coeffs --help`` (issue 14: within 0.4 s);
- the import of the mission stack (``import bauv_cli.guidance.mission``, in-process time and the
  whole process);
- a warm ``bauv mission paper-table5``, whole process, and its real-time factor (the summary's
  simulated time over that wall time; issue 23 asks for >= 150x);
- ``bauv sweep`` (the captive sideways staircase), whole process (issue 23: no longer than the
  warm Table 5 mission).

``--baseline DIR`` runs every command also with another checkout's ``bauv_cli`` first on the
path (e.g. ``git worktree add --detach ../base main``), interleaved with this one's runs, and
prints the ratios of one run on the same machine. The children run with Python's bytecode
cache enabled (``PYTHONDONTWRITEBYTECODE`` removed), as an installed package runs. Each
command's best CPU time (user + system of the child) is printed too: on a machine shared with
other work it moves less than the wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

RUNS = 5
IMPORT_CODE = (
    "import time; start = time.perf_counter(); import bauv_cli.guidance.mission, bauv_cli.io.mission; "
    "print(time.perf_counter() - start)"
)


def _env(checkout: Path | None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    if checkout is not None:
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(checkout), env.get("PYTHONPATH", "")) if p)
    return env


def _run(args: list[str], env: dict[str, str], cwd: Path) -> tuple[float, float, str]:
    """Wall time [s], CPU time (user + system) [s] of the child, and its standard output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(args, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({done.returncode}):\n{done.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def _commands(work: Path, interpreter: str) -> dict[str, list[str]]:
    python, mission = [interpreter], str(work / "m")
    return {
        "bauv --help": [*python, "-m", "bauv_cli", "--help"],
        "bauv coeffs --help": [*python, "-m", "bauv_cli", "coeffs", "--help"],
        "import mission stack": [*python, "-c", IMPORT_CODE],
        "mission paper-table5": [*python, "-m", "bauv_cli", "mission", "paper-table5", "--out", mission],
        "sweep": [*python, "-m", "bauv_cli", "sweep", "--out", str(work / "s")],
    }


def measure(
    checkouts: dict[str, Path | None], runs: int, interpreters: dict[str, str] | None = None
) -> dict[str, dict[str, float]]:
    """Best wall time [s] of each command per checkout (runs interleaved), plus derived numbers.

    ``interpreters``: the Python of each name (default: this one), e.g. a fresh venv's.
    """
    results: dict[str, dict[str, float]] = {name: {} for name in checkouts}
    pythons = {name: (interpreters or {}).get(name, sys.executable) for name in checkouts}
    with tempfile.TemporaryDirectory() as folder:
        work = Path(folder)
        for name, checkout in checkouts.items():  # warm-up: numba's cache, the .pyc files
            for args in _commands(work, pythons[name]).values():
                _run(args, _env(checkout), work)
        for _ in range(runs):
            for label in _commands(work, sys.executable):
                for name, checkout in checkouts.items():
                    args = _commands(work, pythons[name])[label]
                    wall, cpu, out = _run(args, _env(checkout), work)
                    best = results[name]
                    best[label] = min(best.get(label, float("inf")), wall)
                    best[f"{label} (CPU)"] = min(best.get(f"{label} (CPU)", float("inf")), cpu)
                    if label == "import mission stack":
                        key = "import (in-process)"
                        best[key] = min(best.get(key, float("inf")), float(out.strip()))
                    if label == "mission paper-table5":
                        summary = json.loads((work / "m" / "summary.json").read_text())
                        best["mission sim_time"] = float(summary["sim_time"])
                        key = "mission summary wall"
                        best[key] = min(best.get(key, float("inf")), float(summary["wall_time"]))
    for best in results.values():
        best["real time (whole process)"] = best["mission sim_time"] / best["mission paper-table5"]
        best["real time (summary)"] = best["mission sim_time"] / best["mission summary wall"]
        best["sweep / mission"] = best["sweep"] / best["mission paper-table5"]
        best["sweep / mission (CPU)"] = best["sweep (CPU)"] / best["mission paper-table5 (CPU)"]
    return results


def _print(results: dict[str, dict[str, float]], runs: int) -> None:
    names = list(results)
    load = ", ".join(f"{v:.1f}" for v in os.getloadavg())
    print(
        f"best of {runs} runs, wall and CPU time [s] (real-time factors in x); "
        f"{os.cpu_count()} cores, load {load}"
    )
    ratio = "   this/base" if len(names) == 2 else ""
    print(f"{'':28s}" + "".join(f"{name:>12s}" for name in names) + ratio)
    for label in results[names[0]]:
        values = [results[name][label] for name in names]
        line = f"{label:28s}" + "".join(f"{v:12.3f}" for v in values)
        if len(names) == 2:
            line += f"{values[0] / values[1]:12.2f}"
        print(line)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=RUNS, help="timed runs of each command")
    parser.add_argument("--baseline", type=Path, help="another checkout (its bauv_cli) to compare with")
    parser.add_argument(
        "--python", help="the Python of 'this' (e.g. a fresh venv's after `pip install .`: the shipped core)"
    )
    parser.add_argument("--base-python", help="the Python of 'base' (its installed bauv)")
    options = parser.parse_args()
    checkouts: dict[str, Path | None] = {"this": None}
    interpreters = {"this": options.python or sys.executable}
    if options.base_python:
        interpreters["base"] = options.base_python
        checkouts["base"] = None
    if options.baseline is not None:
        if not (options.baseline / "bauv_cli" / "__init__.py").exists():
            raise SystemExit(f"{options.baseline} is not a bauv checkout (no bauv_cli/__init__.py)")
        checkouts["base"] = options.baseline.resolve()
    _print(measure(checkouts, options.runs, interpreters), options.runs)


if __name__ == "__main__":
    main()
