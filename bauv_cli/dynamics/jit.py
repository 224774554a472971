"""The kernels' decorator: the ahead-of-time core shipped with the package, else numba's JIT.

Every kernel is written once, in Python, under ``@njit(**KERNEL_OPTIONS)`` from here. The
decorator defers numba: it returns a :class:`DeferredKernel` that holds the Python function
and its options and imports nothing. On a kernel's first call from Python:

* when the package was built with its **ahead-of-time core** (``bauv_cli/_compiled_core``, an
  extension module that numba's ``pycc`` compiled from these same kernels when the wheel was
  built, with the manifest ``compiled-core.txt``) and that core is valid here (the manifest's
  Python tag, numpy version and sources' fingerprint equal this process's, the file's sha256
  equals the manifest's), the call goes to the core's function of the same name: numba is never
  imported (docs/model.md, "Shipped compiled core");
* otherwise every deferred kernel becomes a numba dispatcher at once (``numba.njit`` with its
  options), the kernel modules' globals are pointed at the dispatchers (numba resolves a
  kernel's callees there when it compiles it), and the call goes to the dispatcher: numba's
  on-disk cache, or a compilation, as before. The same step points the globals named
  ``borrowed`` (:mod:`bauv_cli.dynamics.borrow`, the identity in Python) at numba's intrinsic.

``BAUV_AOT=0`` in the environment turns the ahead-of-time core off (numba's JIT alone).
Nothing here reads more than the package's own files; the state is one resolved core per
process.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from importlib.util import find_spec
from pathlib import Path
from typing import Any

import numpy as np

from bauv_cli.dynamics.borrow import borrowed, borrowed_intrinsic
from bauv_cli.dynamics.cpu_level import BASELINE, cpu_flags, missing_features

#: numba's options of every kernel: the on-disk cache, numpy's error model (a division by
#: zero gives inf or NaN, which the state checks catch), the GIL released.
KERNEL_OPTIONS = {"cache": True, "error_model": "numpy", "nogil": True}

#: The kernel modules (numba compiles and caches their kernels).
KERNEL_MODULES = (
    "bauv_cli.dynamics.kernels",
    "bauv_cli.propulsion.kernels",
    "bauv_cli.propulsion.step_kernels",
    "bauv_cli.simulation.kernels",
)
#: The modules whose source the compiled kernels are built from: the kernel modules and the
#: constants they read at compile time.
SOURCE_MODULES = (
    *KERNEL_MODULES,
    "bauv_cli.dynamics.kernel_status",
    "bauv_cli.dynamics.kinematics",
    "bauv_cli.dynamics.borrow",
)
#: The ahead-of-time core's module and its manifest (in the package's root folder).
CORE_MODULE = "bauv_cli._compiled_core"
CORE_MANIFEST = "compiled-core.txt"
#: The environment variable that turns the ahead-of-time core off (``0``).
CORE_SWITCH = "BAUV_AOT"


class DeferredKernel:
    """A kernel whose compiled form is chosen on its first call (the ahead-of-time core or numba).

    Attributes
    ----------
    py_func
        The kernel's Python function (numba's dispatchers call it ``py_func`` too).
    options
        Its ``numba.njit`` options.
    made
        Its numba dispatcher once one is made (:func:`dispatcher`), else ``None``.
    """

    def __init__(self, py_func: Callable[..., Any], options: dict[str, Any]) -> None:
        self.py_func = py_func
        self.options = options
        self.target: Callable[..., Any] | None = None
        self.accepts: Callable[[tuple], bool] | None = None
        self.made: Any = None
        self.__name__ = py_func.__name__
        self.__qualname__ = py_func.__qualname__
        self.__doc__ = py_func.__doc__
        self.__module__ = py_func.__module__

    def __call__(self, *args: Any) -> Any:
        """Call the compiled kernel (resolved once).

        The ahead-of-time function takes only the argument types it was built for (its
        manifest's ``arguments.<name>``); a call with other arrays (another dtype, number of
        dimensions, a strided view, a read-only array it writes) goes to numba, which compiles
        for them as it always did.
        """
        target = self.target
        if target is None:
            target = _resolve(self)
        accepts = self.accepts
        if accepts is not None and not accepts(args):
            return _numba_call(self, args)
        return target(*args)

    def __reduce__(self) -> tuple[Any, tuple[str, str]]:
        """Pickled by name: the kernel of the same module and name where it is unpickled."""
        return (_kernel_named, (self.__module__, self.__qualname__))

    def __getattr__(self, name: str) -> Any:
        """Numba's dispatcher attributes (``nopython_signatures``, ``inspect_asm`` ...).

        Dunder names (``__wrapped__``, ``__getstate__`` ...) are not forwarded: asking for one
        must not import numba.
        """
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(dispatcher(self), name)

    def __repr__(self) -> str:
        return f"<deferred kernel {self.__module__}.{self.__qualname__}>"


def njit(**options: Any) -> Callable[[Callable[..., Any]], DeferredKernel]:
    """``numba.njit(**options)``, deferred: the decorator of every kernel (see the module's text)."""

    def decorate(function: Callable[..., Any]) -> DeferredKernel:
        kernel = DeferredKernel(function, dict(options))
        with _LOCK:
            _REGISTRY.append(kernel)
        return kernel

    return decorate


_LOCK = threading.RLock()
_REGISTRY: list[DeferredKernel] = []


@dataclass(frozen=True)
class CoreChoice:
    """The compiled core of this process: the ahead-of-time module, or ``None`` and why not."""

    module: Any
    reason: str | None
    #: The package has a core (its manifest), used or not.
    shipped: bool = False
    #: Each exported kernel's argument types (:func:`argument_check`).
    arguments: dict[str, str] = field(default_factory=dict)

    @property
    def kind(self) -> str:
        """``"ahead-of-time"`` or ``"numba"`` (numba's JIT and its on-disk cache)."""
        return "ahead-of-time" if self.module is not None else "numba"


_CHOICE: list[CoreChoice] = []


def dispatcher(kernel: Any) -> Any:
    """The numba dispatcher of ``kernel`` (every deferred kernel made one on the first need).

    A kernel module's own globals name the dispatchers once they are made: ``kernel`` may be
    one already, returned as it is.
    """
    if not isinstance(kernel, DeferredKernel):
        return kernel
    with _LOCK:
        if kernel.made is None and all(known is not kernel for known in _REGISTRY):
            _REGISTRY.append(kernel)  # made by hand, not by the decorator
        if any(known.made is None for known in _REGISTRY):
            _make_dispatchers()
    return kernel.made


def _make_dispatchers() -> None:
    """Numba dispatchers for the deferred kernels that have none; kernel globals pointed at them."""
    import numba

    for kernel in _REGISTRY:
        if kernel.made is None:
            kernel.made = numba.njit(**kernel.options)(kernel.py_func)
    _point_globals()


def _point_globals() -> None:
    """Point the kernel modules' globals at the dispatchers made and ``borrowed`` at its intrinsic."""
    view = borrowed_intrinsic()
    for kernel in _REGISTRY:
        namespace = kernel.py_func.__globals__
        for name, value in list(namespace.items()):
            if isinstance(value, DeferredKernel) and value.made is not None:
                namespace[name] = value.made
            elif value is borrowed:
                namespace[name] = view


def _kernel_named(module: str, name: str) -> Any:
    """The kernel ``name`` of ``module`` (unpickling a :class:`DeferredKernel`)."""
    return getattr(importlib.import_module(module), name)


def _numba_call(kernel: DeferredKernel, args: tuple) -> Any:
    """A call the ahead-of-time core was not built for, on numba's dispatcher.

    numba compiles a kernel's callees from its module's globals, so they name the dispatchers
    (and ``borrowed`` its intrinsic) during the call, every call; with a core loaded they are
    given back to the deferred kernels after it, so that modules imported later still call the
    core.
    """
    with _LOCK:
        try:
            target = dispatcher(kernel)
            _point_globals()  # a second such call: the globals were given back after the first
            return target(*args)
        finally:
            if compiled_core().module is not None:
                _restore_globals()


def _restore_globals() -> None:
    """Point the kernel modules' globals back at the deferred kernels (undoes the dispatchers)."""
    kernels = {id(kernel.made): kernel for kernel in _REGISTRY if kernel.made is not None}
    kernels[id(borrowed_intrinsic())] = borrowed
    for kernel in _REGISTRY:
        namespace = kernel.py_func.__globals__
        for name, value in list(namespace.items()):
            if id(value) in kernels:
                namespace[name] = kernels[id(value)]


def _resolve(kernel: DeferredKernel) -> Callable[..., Any]:
    """The compiled form of ``kernel``: its ahead-of-time function, else its dispatcher."""
    core = compiled_core()
    target = getattr(core.module, kernel.__name__, None) if core.module is not None else None
    spec = core.arguments.get(kernel.__name__)
    if target is None or spec is None:
        target = dispatcher(kernel)
    else:
        kernel.accepts = argument_check(spec)
    kernel.target = target
    return target


#: numpy's dtypes of the array arguments a core can take, by numba's names for them.
ARRAY_DTYPES = {"float64": np.dtype(np.float64), "int64": np.dtype(np.int64), "bool": np.dtype(np.bool_)}


def argument_check(spec: str) -> Callable[[tuple], bool]:
    """Whether a call's arguments are those of the manifest's ``spec``.

    ``spec``: one item per argument, ``;``-separated: ``s`` a scalar, ``a:DTYPE:NDIM:RW`` a
    C-contiguous array (``RW`` ``w`` when the kernel may write it, ``r`` read-only), ``tN:``
    and an array item: a tuple of N such arrays.
    """
    items = spec.split(";") if spec else []
    checks: list[tuple[int, int, np.dtype, int, bool]] = []  # index, tuple size (0: none), ...
    for index, item in enumerate(items):
        count = 0
        if item.startswith("t"):
            head, _, item = item.partition(":")
            count = int(head[1:])
        if item.startswith("a:"):
            _, dtype, ndim, mode = item.split(":")
            if mode not in ("r", "w"):
                raise ValueError(f"array item {item!r}: mode {mode!r}")
            checks.append((index, count, ARRAY_DTYPES[dtype], int(ndim), mode == "w"))
        elif item != "s" or count:
            raise ValueError(f"unknown argument type {item!r}")

    size, ndarray = len(items), np.ndarray
    arrays = tuple((index, dtype, ndim, writes) for index, count, dtype, ndim, writes in checks if not count)
    tuples = tuple(check for check in checks if check[1])

    def array_ok(value: Any, dtype: np.dtype, ndim: int, writes: bool) -> bool:
        if not isinstance(value, ndarray) or value.ndim != ndim or value.dtype != dtype:
            return False
        flags = value.flags
        return flags.c_contiguous and (flags.writeable or not writes)

    def accepts(args: tuple) -> bool:
        if len(args) != size:
            return False
        for index, dtype, ndim, writes in arrays:
            if not array_ok(args[index], dtype, ndim, writes):
                return False
        for index, count, dtype, ndim, writes in tuples:
            value = args[index]
            if not (isinstance(value, tuple) and len(value) == count):
                return False
            if not all(array_ok(part, dtype, ndim, writes) for part in value):
                return False
        return True

    return accepts


def compiled_core() -> CoreChoice:
    """The ahead-of-time core of this process, checked and imported once (or why there is none)."""
    with _LOCK:
        if not _CHOICE:
            _CHOICE.append(_choose_core())
        return _CHOICE[0]


def _choose_core() -> CoreChoice:
    if os.environ.get(CORE_SWITCH) == "0":
        return CoreChoice(None, f"{CORE_SWITCH}=0")
    return load_core(Path(__file__).resolve().parent.parent)


def load_core(root: Path) -> CoreChoice:
    """The ahead-of-time core of the package folder ``root`` when it is valid here, else why not."""
    manifest = read_core_manifest(root / CORE_MANIFEST)
    if manifest is None:
        return CoreChoice(None, "the package has no ahead-of-time core")
    reason = core_mismatch(manifest, root)
    if reason is not None:
        return CoreChoice(None, reason, shipped=True)
    prefix = "arguments."
    arguments = {key.removeprefix(prefix): value for key, value in manifest.items() if key.startswith(prefix)}
    try:
        for text in arguments.values():
            argument_check(text)  # read before the module is loaded
    except (KeyError, ValueError) as exc:
        return CoreChoice(None, f"its manifest's argument types are malformed ({exc})", shipped=True)
    try:
        spec = importlib.util.spec_from_file_location(CORE_MODULE, root / manifest["file"])
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    except Exception as exc:  # any failure to load it means: numba instead
        return CoreChoice(None, f"its module does not load ({type(exc).__name__}: {exc})", shipped=True)
    return CoreChoice(module, None, shipped=True, arguments=arguments)


def core_built_with() -> dict[str, str]:
    """What an ahead-of-time core must have been built with to load here."""
    try:
        numpy_version = version("numpy")
    except PackageNotFoundError:  # pragma: no cover - numpy is a dependency
        numpy_version = "absent"
    return {
        "python": f"py{sys.version_info[0]}{sys.version_info[1]}{getattr(sys, 'abiflags', '')}",
        "numpy": numpy_version,
        "sources": sources_fingerprint(),
    }


def read_core_manifest(path: Path) -> dict[str, str] | None:
    """The ``key value`` lines of the core's manifest, or ``None`` (none, unreadable, incomplete)."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return None
    entries = {}
    for line in text.splitlines():
        if line and not line.startswith("#"):
            key, _, value = line.partition(" ")
            entries[key] = value
    required = {"python", "numpy", "sources", "file", "sha256"}
    return entries if required <= set(entries) else None


def core_mismatch(manifest: dict[str, str], root: Path) -> str | None:
    """Why the ahead-of-time core under ``root`` cannot be used here (a phrase), or ``None``."""
    now = core_built_with()
    for key in ("python", "numpy", "sources"):
        if manifest[key] != now[key]:
            said = "its sources differ from the installed ones" if key == "sources" else (
                f"it was built for {key} {manifest[key]}, this is {now[key]}"
            )  # fmt: skip
            return said
    name = manifest["file"]
    if "/" in name or "\\" in name or name.startswith("."):
        return "its manifest is malformed"
    level = manifest.get("cpu", BASELINE)  # a manifest from before the levels: the baseline
    try:
        missing = missing_features(level, cpu_flags())
    except KeyError:
        return f"it was built for an unknown CPU level {level!r}"
    if missing:
        return f"it was built for {level} and this CPU lacks {', '.join(missing)}"
    try:
        digest = hashlib.sha256((root / name).read_bytes()).hexdigest()
    except OSError:
        return "its module is missing"
    if digest != manifest["sha256"]:
        return "its module is damaged (sha256 differs from the manifest)"
    return None


def _source_files(name: str) -> list[Path]:
    """The source file of module ``name``, or every ``.py`` file of package ``name`` (sorted)."""
    spec = find_spec(name)
    if spec is None:
        return []
    if spec.submodule_search_locations:  # a package: its modules, not its subpackages
        folders = [Path(location) for location in spec.submodule_search_locations]
        return sorted((path for folder in folders for path in folder.glob("*.py")), key=lambda p: p.name)
    return [Path(spec.origin)] if spec.origin else []


def sources_fingerprint(names: Iterable[str] = SOURCE_MODULES) -> str:
    """sha256 of the source files of the modules or packages ``names`` (found without importing them)."""
    digest = hashlib.sha256()
    for name in names:
        for path in _source_files(name):
            digest.update(f"{name}:{path.name}".encode())
            try:
                digest.update(path.read_bytes())
            except OSError:
                digest.update(b"unreadable")
    return digest.hexdigest()
