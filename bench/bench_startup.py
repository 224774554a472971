"""Benchmark of the command line's start-up: the wall time of ``bauv --help``.

Run as ``python bench/bench_startup.py``. Starts ``bauv --help`` and ``bauv coeffs --help``
in a fresh process five times each and prints the best wall time (the issue's acceptance:
``bauv --help`` within 0.4 s). The ``bauv`` found next to this Python is used, else the one
on the PATH.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
from pathlib import Path

RUNS = 5


def _bauv() -> str:
    beside = Path(sys.executable).with_name("bauv")
    if beside.exists():
        return str(beside)
    found = shutil.which("bauv")
    if found is None:
        raise SystemExit("bauv is not installed (pip install -e .)")
    return found


def best_wall(argv: list[str], runs: int = RUNS) -> float:
    """The best of ``runs`` wall times [s] of running ``argv`` to completion."""
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    bauv = _bauv()
    for args in (["--help"], ["coeffs", "--help"]):
        line = " ".join(["bauv", *args])
        print(f"{line:20s} best of {RUNS}: {best_wall([bauv, *args]):6.3f} s wall")


if __name__ == "__main__":
    main()
