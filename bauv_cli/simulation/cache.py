"""Finding and removing damaged entries of numba's on-disk cache of the kernels.

numba keeps each cached kernel as an index file ``<module>.<function>-<line>.pyXY.nbi`` (two
pickles: numba's version, then the source stamp and the overloads) and one data file
``<module>.<function>-<line>.pyXY.N.nbc`` (one pickle) per compiled signature. A truncated or
overwritten file makes numba's first dispatch of that kernel fail with an ``UnpicklingError``
on every run. :func:`repair_kernel_cache` looks, before the first kernel call, at every file of
bauv's kernels in each folder numba may use (``NUMBA_CACHE_DIR``, the ``__pycache__`` next to
the kernel module, the user-wide cache), and removes each damaged kernel's files, so that numba
compiles that kernel again. The check only walks the pickles' opcodes
(:func:`pickletools.genops`): nothing is unpickled, nothing is executed.

numba checks a cached kernel against its own module's source stamp only, so a kernel that
inlines a kernel of another module (the swim step calls the propulsion and plant kernels) is
served stale after that other module changes. :func:`repair_kernel_cache` therefore also keeps
a stamp of every kernel module's source (:data:`SOURCE_MODULES`) beside each module's cache
files, and removes the module's cached kernels when the stamp differs.

The folders are computed as numba's cache locators compute them (plain paths, no numba
internals): ``NUMBA_CACHE_DIR/<folder>_<sha1 of the module's folder>``,
``<module's folder>/__pycache__`` and ``<user cache>/numba/<folder>_<sha1>``.
"""

from __future__ import annotations

import hashlib
import io
import os
import pickletools
import re
import sys
from collections.abc import Iterable
from dataclasses import dataclass, field
from importlib.util import find_spec
from pathlib import Path

from bauv_cli.config.errors import InputError
from bauv_cli.dynamics.jit import KERNEL_MODULES as KERNEL_MODULES
from bauv_cli.dynamics.jit import SOURCE_MODULES as SOURCE_MODULES
from bauv_cli.dynamics.jit import sources_fingerprint as sources_fingerprint

# the kernel modules, their sources' modules and fingerprint: one definition (dynamics.jit)
#: Suffix of the stamp file kept beside a module's cache files: ``<module>.bauv-sources``.
STAMP_SUFFIX = ".bauv-sources"

#: A numba cache file: the kernel's stem (``kernels.advance_kernel-145.py311``), then
#: ``.nbi`` (the index) or ``.N.nbc`` (a data file).
CACHE_FILE = re.compile(r"^(?P<stem>.+-\d+\.py\d+)(?:\.nbi|\.\d+\.nbc)$")


@dataclass(frozen=True)
class CacheRepair:
    """What :func:`repair_kernel_cache` removed: the damaged kernels' files, by folder."""

    removed: dict[Path, list[Path]] = field(default_factory=dict)
    #: The files of kernels built from older sources (removed silently: numba recompiles).
    stale: dict[Path, list[Path]] = field(default_factory=dict)

    def notice(self) -> str | None:
        """One line for the terminal, or ``None`` when nothing was damaged."""
        if not self.removed:
            return None
        count = sum(len(files) for files in self.removed.values())
        folders = ", ".join(str(folder) for folder in self.removed)
        return (
            f"numba's cache of the simulation core was damaged: removed {count} "
            f"file{'s' if count != 1 else ''} in {folders}; recompiling"
        )


def _mirrored(root: Path, module_folder: Path) -> Path:
    """Numba's folder for a module's caches under a cache root (``<name>_<sha1>``)."""
    digest = hashlib.sha1(str(module_folder).encode()).hexdigest()
    return root / f"{module_folder.name}_{digest}"


def _user_cache_root() -> Path:
    """Numba's user-wide cache folder (appdirs' ``user_cache_dir`` for ``numba``)."""
    home = Path.home()
    if sys.platform == "darwin":
        return home / "Library" / "Caches" / "numba"
    if sys.platform == "win32":  # pragma: no cover - not a platform bauv is tested on
        return Path(os.environ.get("LOCALAPPDATA", home)) / "numba" / "Cache"
    return Path(os.environ.get("XDG_CACHE_HOME") or home / ".cache") / "numba"


def kernel_module_files() -> list[Path]:
    """The source files of the kernel modules (found without importing them, nor numba)."""
    files = []
    for name in KERNEL_MODULES:
        spec = find_spec(name)
        if spec is not None and spec.origin:
            files.append(Path(os.path.abspath(spec.origin)))
    return files


def cache_folders(module_file: Path) -> list[Path]:
    """Every folder numba may keep ``module_file``'s kernels in, in numba's order of choice."""
    folder = module_file.parent
    folders = []
    user_dir = os.environ.get("NUMBA_CACHE_DIR")
    if user_dir:
        folders.append(_mirrored(Path(os.path.abspath(user_dir)), folder))
    folders.append(folder / "__pycache__")
    folders.append(_mirrored(_user_cache_root(), folder))
    return folders


def _whole_pickles(data: bytes, count: int) -> bool:
    """Whether ``data`` is exactly ``count`` complete pickles (opcodes walked, not executed)."""
    stream = io.BytesIO(data)
    try:
        for _ in range(count):
            for _opcode in pickletools.genops(stream):
                pass
    except Exception:
        return False
    return stream.tell() == len(data)


def is_damaged(path: Path) -> bool:
    """Whether a numba cache file cannot be what numba wrote (an index: 2 pickles; data: 1)."""
    try:
        data = path.read_bytes()
    except OSError:
        return True  # a directory, a dangling link, unreadable: numba's read would fail too
    return not _whole_pickles(data, 2 if path.suffix == ".nbi" else 1)


def _kernel_files(folder: Path, module: str) -> dict[str, list[Path]]:
    """The cache files of one module's kernels in ``folder``, by kernel stem."""
    by_stem: dict[str, list[Path]] = {}
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return by_stem
    for name in names:
        match = CACHE_FILE.match(name)
        if match and name.startswith(f"{module}."):
            by_stem.setdefault(match["stem"], []).append(folder / name)
    return by_stem


def damaged_kernels(folder: Path, module: str) -> list[list[Path]]:
    """The files of each kernel of ``module`` in ``folder`` that has a damaged file."""
    return [files for files in _kernel_files(folder, module).values() if any(is_damaged(f) for f in files)]


def _remove(folder: Path, files: Iterable[Path]) -> list[Path]:
    removed = []
    for path in files:
        try:
            path.unlink(missing_ok=True)
        except OSError as exc:
            reason = exc.strerror or exc.__class__.__name__
            raise InputError(
                folder,
                "",
                f"numba's cache of the simulation core is damaged and {path.name} cannot be "
                f"removed ({reason}): delete this folder, then run `bauv warm`",
            ) from None
        removed.append(path)
    return removed


def stale_kernels(folder: Path, module: str, fingerprint: str) -> list[Path]:
    """Every cache file of ``module`` in ``folder`` when its stamp is not ``fingerprint``."""
    stamp = folder / f"{module}{STAMP_SUFFIX}"
    try:
        if stamp.read_text(encoding="ascii").strip() == fingerprint:
            return []
    except (OSError, UnicodeDecodeError):
        pass
    return [path for files in _kernel_files(folder, module).values() for path in files]


def _write_stamp(folder: Path, module: str, fingerprint: str) -> None:
    """Record the sources the module's cache files in ``folder`` are (to be) built from."""
    try:
        (folder / f"{module}{STAMP_SUFFIX}").write_text(fingerprint + "\n", encoding="ascii")
    except OSError:
        return  # unwritable: the next run checks again


def repair_kernel_cache(module_files: Iterable[Path] | None = None) -> CacheRepair:
    """Remove every damaged kernel's cache files, so that numba compiles those kernels again.

    All the files of a kernel with one damaged file go (the index and every data file): a
    valid index that names a removed data file would be trusted otherwise. Call it before the
    first kernel call of a process; a cache that is whole costs one read of its files.

    Parameters
    ----------
    module_files
        The kernel modules' source files (default: :func:`kernel_module_files`).

    A folder numba cannot write (a read-only install) is left alone: numba does not use it
    (its locators fall back to the next folder).

    Raises
    ------
    InputError
        A damaged file in a folder numba uses cannot be removed (a shared cache folder with
        the sticky bit, a folder in place of a file): the message names the folder to delete.
    """
    removed: dict[Path, list[Path]] = {}
    stale: dict[Path, list[Path]] = {}
    fingerprint = sources_fingerprint()
    for module_file in kernel_module_files() if module_files is None else module_files:
        module = module_file.stem
        for folder in cache_folders(module_file):
            if not os.access(folder, os.W_OK | os.X_OK):
                continue  # missing or read-only: numba neither reads nor writes it
            for files in damaged_kernels(folder, module):
                removed.setdefault(folder, []).extend(_remove(folder, files))
            old = stale_kernels(folder, module, fingerprint)
            if old:
                stale.setdefault(folder, []).extend(_remove(folder, old))
            _write_stamp(folder, module, fingerprint)
    return CacheRepair(removed, stale)
