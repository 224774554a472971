"""The x86-64 micro-architecture level of this machine's CPU, for the ahead-of-time core.

The core is compiled once, at install time, by numba's ``pycc``; by default ``pycc`` targets
the architecture's baseline (x86-64: SSE2), where numba's JIT tunes for the very CPU it runs on.
With the reference counting gone from the run loop (:mod:`bauv_cli.dynamics.borrow`), the
baseline core ran the Table 4 mission's kernels 1.24x slower than an ``x86-64-v4`` build
(62.4 against 50.5 ms, the waterline's vector pass on 2 doubles instead of 8). So the build
targets the highest level of the x86-64 psABI that the building machine's CPU has
(:func:`cpu_level`), the manifest records it, and the loader refuses the core on a CPU that
lacks one of the level's features (:func:`missing_features`; numba then runs the kernels, as
it would for a core built elsewhere). ``BAUV_CORE_CPU=baseline`` (or a level's name) at build
time chooses the target, for a package meant for other machines.

The features are read from ``/proc/cpuinfo`` (Linux's names of the CPUID bits); where it cannot
be read, the level is the baseline: the core is built for any machine of the architecture.
"""

from __future__ import annotations

import platform
from pathlib import Path

#: The baseline target (``pycc``'s default: the architecture's generic CPU).
BASELINE = "baseline"
_V2 = ("cx16", "lahf_lm", "pni", "popcnt", "sse4_1", "sse4_2", "ssse3")  # pni: SSE3
_V3 = (*_V2, "abm", "avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "movbe", "xsave")
_V4 = (*_V3, "avx512bw", "avx512cd", "avx512dq", "avx512f", "avx512vl")
#: The levels a core is built for, highest first, and the ``/proc/cpuinfo`` flags each needs
#: (the x86-64 psABI's levels; ``abm`` is LZCNT, ``xsave`` stands for OSXSAVE).
LEVELS = {"x86-64-v4": frozenset(_V4), "x86-64-v3": frozenset(_V3)}
CPUINFO = Path("/proc/cpuinfo")


def cpu_flags(path: Path = CPUINFO) -> frozenset[str] | None:
    """The first processor's ``flags`` in ``path``, or ``None`` (not x86-64, no such file)."""
    if platform.machine().lower() not in ("x86_64", "amd64"):
        return None
    try:
        with path.open(encoding="ascii", errors="replace") as lines:
            for line in lines:
                key, _, value = line.partition(":")
                if key.strip() == "flags":
                    return frozenset(value.split())
    except OSError:
        return None
    return None


def cpu_level(flags: frozenset[str] | None) -> str:
    """The highest of :data:`LEVELS` whose features ``flags`` has, else :data:`BASELINE`."""
    if flags is None:
        return BASELINE
    for level, needed in LEVELS.items():
        if needed <= flags:
            return level
    return BASELINE


def missing_features(level: str, flags: frozenset[str] | None) -> list[str]:
    """The features of ``level`` that ``flags`` lacks (all unknown when ``flags`` is ``None``).

    Raises
    ------
    KeyError
        For a level that is neither :data:`BASELINE` nor one of :data:`LEVELS`.
    """
    if level == BASELINE:
        return []
    needed = LEVELS[level]
    if flags is None:
        return ["(the CPU's features cannot be read)"]
    return sorted(needed - flags)
