"""Building the ahead-of-time core: the entry kernels compiled into one extension module.

The wheel's build (``setup.py``) first compiles every kernel with numba
(:func:`~bauv_cli.simulation.warm.warm_kernels`: numba's cache, shipped too), then
:func:`build_compiled_core` hands each entry
kernel that Python calls (:func:`~bauv_cli.simulation.warm.entry_kernels`) to numba's ``pycc``
with the one signature the warm-up compiled, and writes the module
``bauv_cli/_compiled_core.<tag>.so`` and its manifest ``compiled-core.txt`` (the Python tag,
numpy's version, the kernel sources' fingerprint, the module's sha256:
:mod:`bauv_cli.dynamics.jit` loads the module only when all of them hold).

Each exported function is a two-line wrapper that calls the kernel's own numba dispatcher, so
the code inside is the dispatcher's, compiled with the kernels' options (numpy's error model):
the same kernels, the same results (tests/test_compiled_core.py compares them bit for bit).
The module is compiled for the building machine's x86-64 level (``x86-64-v4``, ``-v3``, or
the baseline; ``BAUV_CORE_CPU`` chooses another), recorded in the manifest as ``cpu``; the
loader refuses it on a CPU without that level's features (:mod:`bauv_cli.dynamics.cpu_level`).
numba marks ``pycc`` as pending deprecation; when a numba without it is
installed, the build ships numba's cache alone (docs/model.md, "Shipped compiled core").
"""

from __future__ import annotations

import hashlib
import inspect
import os
import warnings
from pathlib import Path
from typing import Any

from bauv_cli.dynamics.cpu_level import BASELINE, LEVELS, cpu_flags, cpu_level
from bauv_cli.dynamics.jit import ARRAY_DTYPES, CORE_MANIFEST, CORE_MODULE, core_built_with, dispatcher
from bauv_cli.simulation.warm import entry_kernels

#: The build-time environment variable that chooses the core's CPU level (cpu_level.py).
CORE_CPU_VARIABLE = "BAUV_CORE_CPU"


def entry_wrapper(kernel: Any) -> Any:
    """A Python function of the kernel's parameters that returns the dispatcher's call.

    ``pycc`` compiles it with its own flags; the kernel it calls keeps its own (numba compiles
    a called dispatcher with that dispatcher's options).
    """
    target = dispatcher(kernel)
    names = list(inspect.signature(target.py_func).parameters)
    arguments = ", ".join(names)
    source = f"def {target.py_func.__name__}({arguments}):\n    return kernel({arguments})\n"
    namespace: dict[str, Any] = {"kernel": target}
    exec(compile(source, f"<entry {target.py_func.__name__}>", "exec"), namespace)
    return namespace[target.py_func.__name__]


def _array_spec(kind: Any) -> str:
    """``a:DTYPE:NDIM:RW`` of a C-contiguous numba array type (``jit.argument_check``)."""
    if kind.layout != "C":
        raise ValueError(f"an entry kernel takes a non-contiguous array ({kind})")
    if str(kind.dtype) not in ARRAY_DTYPES:
        raise ValueError(f"an entry kernel takes an array the core cannot check ({kind})")
    return f"a:{kind.dtype}:{kind.ndim}:{'w' if kind.mutable else 'r'}"


def argument_spec(types: tuple) -> str:
    """The manifest's argument types of one exported kernel (numba types in, text out)."""
    items = []
    for kind in types:
        if hasattr(kind, "ndim") and hasattr(kind, "layout"):
            items.append(_array_spec(kind))
        elif hasattr(kind, "count") and hasattr(kind, "dtype") and hasattr(kind.dtype, "ndim"):
            items.append(f"t{kind.count}:{_array_spec(kind.dtype)}")
        elif hasattr(kind, "types"):
            raise ValueError(f"an entry kernel takes a container the core cannot check ({kind})")
        else:
            items.append("s")
    return ";".join(items)


def remove_compiled_core(root: Path) -> list[Path]:
    """Remove an earlier build's core and manifest from the package folder ``root``; returns them.

    setuptools keeps its build folder between builds: a build that makes no core (no pycc, a
    failure, ``BAUV_SHIP_KERNELS=0``) must not ship the last one's.
    """
    stem = CORE_MODULE.rpartition(".")[2]
    removed = [*root.glob(f"{stem}.*"), root / CORE_MANIFEST]
    removed = [path for path in removed if path.exists()]
    for path in removed:
        path.unlink()
    return removed


def core_cpu_level() -> str:
    """The CPU level to build the core for: ``BAUV_CORE_CPU``, else this machine's (cpu_level).

    Raises
    ------
    ValueError
        For a ``BAUV_CORE_CPU`` that is neither ``baseline`` nor one of ``cpu_level.LEVELS``.
    """
    chosen = os.environ.get(CORE_CPU_VARIABLE)
    if chosen is None:
        return cpu_level(cpu_flags())
    if chosen != BASELINE and chosen not in LEVELS:
        raise ValueError(f"{CORE_CPU_VARIABLE}={chosen!r}: not one of {', '.join([BASELINE, *LEVELS])}")
    return chosen


def build_compiled_core(root: Path) -> Path:
    """Compile the entry kernels into ``root/_compiled_core.*`` and write its manifest; returns it.

    The kernels must have been called once (their signatures are the warm-up's). An entry
    kernel compiled for more than one signature is left to numba (said in the manifest).

    Raises
    ------
    RuntimeError
        When no module was written (``pycc`` failed, e.g. without a C compiler).
    """
    stem = CORE_MODULE.rpartition(".")[2]
    remove_compiled_core(root)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pycc's pending deprecation
        from numba.pycc import CC

    level = core_cpu_level()
    compiler = CC(stem)
    compiler.output_dir = str(root)
    compiler.verbose = False
    compiler.target_cpu = "" if level == BASELINE else level  # "": pycc's generic CPU
    exported, skipped, arguments = [], [], {}
    for kernel in entry_kernels():
        target = dispatcher(kernel)
        signatures = target.nopython_signatures
        name = target.py_func.__name__
        if len(signatures) != 1:
            skipped.append(name)
            continue
        compiler.export(name, signatures[0])(entry_wrapper(target))
        exported.append(name)
        arguments[f"arguments.{name}"] = argument_spec(signatures[0].args)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        compiler.compile()
    built = sorted(root.glob(f"{stem}.*"))
    if not built:
        raise RuntimeError("numba's pycc wrote no module")
    module = built[0]
    entries = {
        **core_built_with(),
        "cpu": level,
        "file": module.name,
        "sha256": hashlib.sha256(module.read_bytes()).hexdigest(),
        "exports": ",".join(exported),
        "left-to-numba": ",".join(skipped) or "-",
        **arguments,
    }
    manifest = root / CORE_MANIFEST
    lines = ["# bauv's ahead-of-time core (numba pycc), built with the package: bauv_cli.dynamics.jit"]
    manifest.write_text("\n".join(lines + [f"{key} {value}" for key, value in entries.items()]) + "\n")
    return manifest
