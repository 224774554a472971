"""The input rules for the files bauv reads: regular files of at most :data:`MAX_FILE_BYTES`.

A FIFO would block a read, a device (``/dev/zero``) never ends, a symbolic-link loop never
resolves, and a huge file costs memory and minutes before its first error: each is refused in
one :class:`~bauv_cli.config.errors.InputError` that says what the path is. Only ``stat`` is
used to tell, and the read itself never blocks.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

from bauv_cli.config.errors import InputError

#: Largest input file read [bytes]: every bauv file is a few kB; a 1000-waypoint mission is
#: about 40 kB.
MAX_FILE_BYTES = 1 << 20

#: What a path that is not a regular file is, by the kind of its ``st_mode``.
_FILE_KINDS = (
    (stat.S_ISDIR, "is a directory, not a file"),
    (stat.S_ISFIFO, "is a FIFO, not a regular file"),
    (stat.S_ISCHR, "is a character device, not a regular file"),
    (stat.S_ISBLK, "is a block device, not a regular file"),
    (stat.S_ISSOCK, "is a socket, not a regular file"),
)


def _kind_problem(mode: int) -> str | None:
    for is_kind, problem in _FILE_KINDS:
        if is_kind(mode):
            return problem
    return None if stat.S_ISREG(mode) else "is not a regular file"


def input_file_problem(path: str | Path) -> str | None:
    """What keeps ``path`` from being read as an input file, in words; ``None`` when fine.

    The input rules: a regular file (through any symbolic links) of at most
    :data:`MAX_FILE_BYTES`. Only ``stat`` is called: a FIFO is never opened here.
    """
    try:
        info = os.stat(path)
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "is a symbolic-link loop"
        if exc.errno == errno.ENOTDIR:
            return "file does not exist (a parent is a file)"
        if isinstance(exc, FileNotFoundError):
            if os.path.islink(path):
                return f"is a broken symbolic link (to {os.readlink(path)})"
            return "file does not exist"
        return f"cannot be read ({exc.strerror or exc.__class__.__name__})"
    problem = _kind_problem(info.st_mode)
    if problem is None and info.st_size > MAX_FILE_BYTES:
        problem = f"{info.st_size} bytes is more than the {MAX_FILE_BYTES} bytes an input file may have"
    return problem


def check_input_file(path: str | Path) -> None:
    """Refuse (:class:`InputError`) what :func:`input_file_problem` finds wrong with ``path``."""
    problem = input_file_problem(path)
    if problem is not None:
        raise InputError(path, "", problem)


def read_input_text(path: str | Path) -> str:
    """The text of an input file, checked by the input rules before and after opening it.

    The file is opened without blocking (``O_NONBLOCK``: a FIFO put in its place after the
    check does not hang the read) and checked again on the open descriptor; at most
    :data:`MAX_FILE_BYTES` are read.

    Raises
    ------
    InputError
        The file breaks the input rules, cannot be read, or is not UTF-8.
    """
    check_input_file(path)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOCTTY", 0)
    try:
        descriptor = os.open(path, flags)
        with os.fdopen(descriptor, "rb") as handle:
            info = os.fstat(handle.fileno())
            problem = _kind_problem(info.st_mode)
            if problem is not None:
                raise InputError(path, "", problem)
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise InputError(path, "", f"cannot be read ({exc.strerror or exc.__class__.__name__})") from None
    if len(data) > MAX_FILE_BYTES:
        raise InputError(path, "", f"is more than the {MAX_FILE_BYTES} bytes an input file may have")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise InputError(path, "", "cannot be read (not UTF-8 text)") from None
