"""Bounded reading of result files: regular files inside the result directory, of a stated size.

``bauv report`` and ``bauv plot`` read files that anyone may have replaced, so every read of a
result file goes through :func:`open_result_file`, which applies the input rules before a
byte is read:

* the file is a regular file (a FIFO, a device or a directory is refused; a FIFO is never
  opened, and the file is opened with ``O_NONBLOCK`` and checked again on its descriptor, so
  that a swap between the check and the open cannot block);
* a symbolic link is resolved, and its target must lie inside the result directory;
* its size is at most :data:`MAX_FILE_BYTES` for its kind (:func:`size_limit`), and equals the
  size the summary recorded when there is one, both checked on ``stat`` before reading;
* the names a summary lists under ``files`` are plain file names (:func:`member_path`): no
  folder, no ``..``, no absolute path, as bauv writes them.

:func:`load_json_document` then parses a summary with bounded nesting (:data:`MAX_NESTING`)
and finite, bounded numbers (:data:`MAX_MAGNITUDE`, :data:`MAX_INTEGER`): NaN, Infinity and a
literal such as ``1e400`` (which Python's parser would turn into ``inf``) are refused.

Every refusal is an :class:`~bauv_cli.config.errors.InputError` naming the file.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import stat
from pathlib import Path
from typing import IO, Any

from bauv_cli.config.errors import InputError

#: Bytes in a gibibyte.
GIB = 1 << 30
#: Largest result file read, by suffix (bytes). A time series: a run takes at most
#: 1 250 000 steps (config/settings.py ``MAX_STEPS``) and samples at most once per step, so a
#: trajectory.csv has at most 1 250 001 rows of 36 columns of at most 18 bytes (``%.10g`` and a
#: comma): 810 000 648 bytes with the header; 1 GiB covers it. A summary (JSON): a mission's
#: (1000 legs) is about 1 MB; a campaign.json of 10^7 runs on a two-axis grid holds at most
#: 10^7 map cells of about 100 bytes: 1 GiB. A campaign's Parquet table: 4 GiB.
MAX_FILE_BYTES = {".csv": GIB, ".json": GIB, ".md": GIB, ".parquet": 4 * GIB}
#: Deepest nesting of arrays and objects in a result document (bauv writes at most 6).
MAX_NESTING = 64
#: Largest magnitude of a number in a result document: far above any quantity bauv writes
#: (positions within 1e7 m, times within 1e5 s), far enough below the float range (1.8e308)
#: that sums, products and spans of such numbers stay finite.
MAX_MAGNITUDE = 1.0e100
#: Largest magnitude of an integer in a result document (a 64-bit column; seeds, counts, sizes).
MAX_INTEGER = 2**63 - 1
#: Bytes hashed at a time.
CHUNK_BYTES = 1 << 20


def size_limit(path: Path) -> int:
    """The largest size accepted for a result file named like ``path`` (:data:`MAX_FILE_BYTES`)."""
    return MAX_FILE_BYTES.get(Path(path).suffix.lower(), GIB)


def describe_file_type(mode: int) -> str:
    """What a file that is not a regular file is, in words (from its ``st_mode``)."""
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _inside(path: Path, directory: Path) -> Path:
    """``path`` with its links resolved; refused unless it lies inside ``directory``."""
    try:
        target = path.resolve(strict=True)
        root = directory.resolve(strict=True)
    except FileNotFoundError:
        raise InputError(path, "", "is a broken link") from None
    except (OSError, RuntimeError) as exc:  # a loop of links
        raise InputError(
            path, "", f"cannot be resolved ({exc.__class__.__name__}: a loop of links?)"
        ) from None
    if not target.is_relative_to(root):
        raise InputError(path, "", f"is a link to {target}, outside the result directory (refused)")
    return target


def _check_size(path: Path, size: int, expected: int | None) -> None:
    limit = size_limit(path)
    if expected is not None and size != expected:
        raise InputError(path, "", f"is {size} bytes, not the {expected} its summary recorded (altered?)")
    if size > limit:
        raise InputError(path, "", f"is {size} bytes, more than the {limit} a bauv result file may have")


def regular_status(path: Path, directory: Path) -> os.stat_result:
    """``stat`` of a result file that is a regular file inside ``directory`` (links resolved).

    Raises
    ------
    InputError
        The file is missing, not a regular file (a FIFO, a device, a directory), or a link
        that is broken, loops, or leads outside ``directory``.
    """
    path = Path(path)
    try:
        mode = path.lstat().st_mode
    except FileNotFoundError:
        raise InputError(path, "", "is missing") from None
    except OSError as exc:
        raise InputError(path, "", f"cannot be read ({exc.strerror or exc})") from None
    if stat.S_ISLNK(mode):
        _inside(path, directory)
    try:
        status = path.stat()
    except OSError as exc:
        raise InputError(path, "", f"cannot be read ({exc.strerror or exc})") from None
    if not stat.S_ISREG(status.st_mode):
        raise InputError(path, "", f"is {describe_file_type(status.st_mode)}, not a regular file (refused)")
    return status


def open_result_file(path: Path, directory: Path, expected: int | None = None) -> IO[bytes]:
    """Open a result file for reading after the checks of the module docstring.

    Parameters
    ----------
    path
        The file, inside ``directory``.
    directory
        The result directory; a link must resolve inside it.
    expected
        The size the summary recorded [bytes], or ``None`` (the summary itself).

    Raises
    ------
    InputError
        The file is missing, not a regular file, a link leading outside the directory, of the
        wrong size or too large.
    """
    path = Path(path)
    status = regular_status(path, directory)
    _check_size(path, status.st_size, expected)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputError(path, "", f"cannot be read ({exc.strerror or exc})") from None
    opened = os.fstat(descriptor)
    if not stat.S_ISREG(opened.st_mode) or (opened.st_dev, opened.st_ino) != (status.st_dev, status.st_ino):
        os.close(descriptor)
        raise InputError(path, "", "changed while it was being opened (refused)")
    return os.fdopen(descriptor, "rb")


def read_result_bytes(path: Path, directory: Path, expected: int | None = None) -> bytes:
    """The contents of a result file, read under :func:`open_result_file`'s checks."""
    with open_result_file(path, directory, expected) as handle:
        data = handle.read(size_limit(path) + 1)
    _check_size(path, len(data), expected)  # the file may have grown since its stat
    return data


def file_digest(path: Path, directory: Path, expected: int) -> str:
    """SHA-256 (hex) of a member file, read in chunks, after the size is checked on ``stat``."""
    digest, total = hashlib.sha256(), 0
    with open_result_file(path, directory, expected) as handle:
        while chunk := handle.read(min(CHUNK_BYTES, expected + 1 - total)):
            digest.update(chunk)
            total += len(chunk)
            if total > expected:
                break
    _check_size(path, total, expected)
    return digest.hexdigest()


def member_path(summary_path: Path, name: Any) -> Path:
    """The path of a member a summary lists under ``files``: a plain name inside its folder.

    Raises
    ------
    InputError
        ``name`` is empty, ``.`` or ``..``, absolute, or holds a folder separator or a NUL.
    """
    text = str(name)
    plain = text not in ("", ".", "..") and not any(mark in text for mark in ("/", "\\", "\x00"))
    if not isinstance(name, str) or not plain or Path(text).is_absolute():
        raise InputError(
            summary_path, "files", f"{text!r} is not a plain file name inside the result directory (refused)"
        )
    return Path(summary_path).parent / text


class _DamagedNumberError(ValueError):
    """A number of a result document that is not finite or out of the stated bounds."""


def _parse_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value) or abs(value) > MAX_MAGNITUDE:
        shown = text if len(text) <= 24 else text[:21] + "..."
        raise _DamagedNumberError(f"the number {shown} is not finite or beyond ±{MAX_MAGNITUDE:g}")
    return value


def _parse_int(text: str) -> int:
    if len(text.lstrip("-")) > 19:
        raise _DamagedNumberError(f"an integer of {len(text)} digits is beyond ±{MAX_INTEGER}")
    value = int(text)
    if abs(value) > MAX_INTEGER:
        raise _DamagedNumberError(f"the integer {text} is beyond ±{MAX_INTEGER}")
    return value


def _parse_constant(name: str) -> float:
    raise _DamagedNumberError(f"{name} is not a finite number (bauv never writes it)")


def _deeper_than(document: Any, limit: int) -> bool:
    """Whether arrays and objects nest deeper than ``limit`` levels (iterative: no recursion)."""
    level: list[Any] = [document]
    for _ in range(limit):
        level = [
            child
            for node in level
            for child in (node.values() if isinstance(node, dict) else node)
            if isinstance(child, dict | list)
        ]
        if not level:
            return False
    return True


def load_json_document(path: Path, data: bytes) -> Any:
    """Parse a result document (JSON) with bounded nesting and finite, bounded numbers.

    Raises
    ------
    InputError
        Not UTF-8, not JSON, nested deeper than :data:`MAX_NESTING`, or holding a number
        that is not finite or beyond the bounds of the module docstring.
    """
    try:
        document = json.loads(
            data.decode("utf-8"),
            parse_float=_parse_float,
            parse_int=_parse_int,
            parse_constant=_parse_constant,
        )
    except UnicodeDecodeError:
        raise InputError(path, "", "cannot be read (not UTF-8 text)") from None
    except _DamagedNumberError as exc:
        raise InputError(path, "", f"damaged: {exc}") from None
    except RecursionError:
        raise InputError(path, "", f"damaged: nested deeper than {MAX_NESTING} levels") from None
    except json.JSONDecodeError as exc:
        raise InputError(path, "", f"not JSON (line {exc.lineno}, column {exc.colno})") from None
    if isinstance(document, dict | list) and _deeper_than(document, MAX_NESTING):
        raise InputError(path, "", f"damaged: nested deeper than {MAX_NESTING} levels")
    return document
