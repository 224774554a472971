"""Build hook: ship the compiled simulation core (numba's cache) inside the package.

``pyproject.toml`` holds the metadata; this file only extends setuptools' ``build_py``: after
the package is copied into ``build_lib``, a subprocess runs :func:`bauv_cli.simulation.warm.warm_kernels`
on that built tree, so numba writes its cache files into the built package's ``__pycache__``
folders, and writes the manifest of what was built
(:func:`bauv_cli.simulation.cache.write_shipped_manifest`). The wheel carries both; a user's
first run loads the kernels instead of compiling them (docs/model.md, "Shipped compiled core").

The step is skipped for editable installs (the source tree's own cache is used, as before) and
when ``BAUV_SHIP_KERNELS=0``. A failure is reported and the package is built without the
compiled core: the first run then compiles it, with its notice, as an install without it would.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

#: What the subprocess runs inside the built tree (its working folder, first on ``sys.path``).
_COMPILE = """
from bauv_cli.config.loading import load_vehicle
from bauv_cli.simulation.shipped import write_shipped_manifest
from bauv_cli.simulation.warm import warm_kernels

wall = warm_kernels(load_vehicle(None))
manifest = write_shipped_manifest()
print(f"bauv: compiled the simulation core in {wall:.1f} s; manifest {manifest}")
try:
    from pathlib import Path

    from bauv_cli.simulation.aot import build_compiled_core

    core = build_compiled_core(Path("bauv_cli"))
    print(f"bauv: built the ahead-of-time core; manifest {core}")
except Exception as exc:  # the shipped numba cache stands alone
    print(f"bauv: no ahead-of-time core ({type(exc).__name__}: {exc}); numba's cache is shipped")
"""


def _compile_environment(build_lib: str) -> dict[str, str]:
    """The environment of the compiling subprocess: numba's in-tree cache, no bytecode files."""
    env = {key: value for key, value in os.environ.items() if not key.startswith("NUMBA_")}
    # pip's isolated build environment is on PYTHONPATH: keep it, the built tree first
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [os.path.abspath(build_lib), env.get("PYTHONPATH")]))
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # no .pyc in the wheel (pip compiles them on install)
    env["BAUV_AOT"] = "0"  # compile with numba even where an earlier build left a core
    return env


class BuildPyWithKernels(build_py):
    """``build_py``, then numba's cache of the kernels compiled into the built package."""

    def run(self) -> None:
        """Copy the package, then compile its kernels in place (unless editable or disabled)."""
        super().run()
        package = os.path.join(self.build_lib, "bauv_cli")
        for name in os.listdir(package) if os.path.isdir(package) else ():
            if name == "compiled-core.txt" or name.startswith("_compiled_core."):
                os.remove(os.path.join(package, name))  # an earlier build's: this one makes its own or none
        if getattr(self, "editable_mode", False) or os.environ.get("BAUV_SHIP_KERNELS") == "0":
            return
        start = time.perf_counter()
        result = subprocess.run(
            [sys.executable, "-c", _COMPILE],
            cwd=self.build_lib,
            env=_compile_environment(self.build_lib),
            capture_output=True,
            text=True,
            check=False,
        )
        if result.returncode != 0:
            tail = (result.stderr or result.stdout).strip().splitlines()[-5:]
            self.warn(
                "bauv: building without the compiled core (it compiles on first run): " + " | ".join(tail)
            )
            return
        print(result.stdout.strip() + f" (the step: {time.perf_counter() - start:.1f} s)", file=sys.stderr)


class CompiledCoreDistribution(Distribution):
    """A distribution whose wheel carries compiled code: tagged for this Python and platform.

    The shipped core (numba's cache for this Python, the ahead-of-time extension module) is
    not pure Python, so the wheel is ``cp3XY-cp3XY-<platform>``, not ``py3-none-any``.
    """

    def has_ext_modules(self) -> bool:  # noqa: D102 - setuptools' question
        return os.environ.get("BAUV_SHIP_KERNELS") != "0"


setup(cmdclass={"build_py": BuildPyWithKernels}, distclass=CompiledCoreDistribution)
