"""The lock of a campaign's output directory: one campaign at a time writes into one ``--out``.

``bauv campaign`` takes the lock after checking its input and before starting any cluster, and
gives it back on every way out (the end, an error, SIGINT, SIGTERM). The lock is a file,
``campaign.lock`` in the output directory, created with ``O_CREAT | O_EXCL`` (atomic on local
file systems and on NFS v3 and later, where HPC users keep their outputs), holding the process
id, the host name, the start time and a random token as JSON. A second campaign into the same
directory, of the same campaign or another, finds the file and is refused with one line naming
the holder.

A lock whose holder is gone is *stale*. On the same host, a holder whose process id no longer
exists is known to be gone: its lock is removed (saying so) and taken. A lock of another host
cannot be checked from here (its process ids are not ours): it is refused, with the host, the
process id, the start time and the command that removes it if that campaign is no longer
running. A lock file that cannot be read as a lock (empty, damaged, not a regular file) is
refused the same way.
"""

from __future__ import annotations

import json
import os
import secrets
import socket
import stat
import time
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any

from bauv_cli.config.errors import InputError

#: Name of the lock file in the output directory.
LOCK_NAME = "campaign.lock"
#: Most bytes read of a lock file (a lock is about 150 bytes).
MAX_LOCK_BYTES = 4096


def _read_lock(path: Path) -> dict[str, Any] | None:
    """The holder recorded in a lock file, or None when it is not a readable lock."""
    try:
        handle = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_NONBLOCK", 0))
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(handle).st_mode):
            return None
        data = os.read(handle, MAX_LOCK_BYTES)
    finally:
        os.close(handle)
    try:
        holder = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(holder, dict) or not isinstance(holder.get("pid"), int):
        return None
    return holder


def _process_exists(pid: int) -> bool:
    """Whether a process of this id runs on this host (one we may not signal counts)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _refusal(path: Path, holder: dict[str, Any] | None, same_host: bool) -> InputError:
    if holder is None:
        what = "a lock file that is not readable (empty or damaged)"
    else:
        started = holder.get("started", "?")
        host = holder.get("host", "?")
        what = f"locked by bauv campaign pid {holder['pid']} on host {host} since {started}"
        if same_host:
            return InputError(path.parent, "", f"{what}, still running: wait for it, or use another --out")
    return InputError(
        path.parent, "", f"{what}; if no campaign is running there, remove the lock (rm {path}) and run again"
    )


def _create(path: Path, holder: dict[str, Any]) -> bool:
    """Create the lock file exclusively with ``holder`` in it; False when it exists already."""
    try:
        handle = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o644)
    except FileExistsError:
        return False
    except OSError as exc:
        raise InputError(path, "", f"cannot create the campaign lock ({exc.strerror or exc})") from None
    try:
        os.write(handle, (json.dumps(holder) + "\n").encode("utf-8"))
        os.fsync(handle)
    finally:
        os.close(handle)
    return True


def acquire(out_dir: Path) -> tuple[Path, dict[str, Any], list[str]]:
    """Take the lock of ``out_dir`` (created if needed): (lock path, holder, notices).

    Raises
    ------
    InputError
        Another campaign holds the lock (named), or it cannot be created.
    """
    path = Path(out_dir) / LOCK_NAME
    host = socket.gethostname()
    holder = {
        "pid": os.getpid(), "host": host, "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "token": secrets.token_hex(8),
    }  # fmt: skip
    notices: list[str] = []
    for _ in range(2):  # the second time after removing a stale lock
        if _create(path, holder):
            return path, holder, notices
        found = _read_lock(path)
        same_host = found is not None and found.get("host") == host
        if not same_host or found is None or _process_exists(int(found["pid"])):
            raise _refusal(path, found, same_host)
        path.unlink(missing_ok=True)
        notices.append(
            f"removed the stale lock of bauv campaign pid {found['pid']} "
            f"(started {found.get('started', '?')}), which no longer runs"
        )
    raise _refusal(path, _read_lock(path), True)


def release(path: Path, holder: dict[str, Any]) -> None:
    """Remove the lock file if it is still this process's (by its token)."""
    found = _read_lock(path)
    if found is not None and found.get("token") == holder["token"]:
        path.unlink(missing_ok=True)


@contextmanager
def campaign_lock(out_dir: Path) -> Iterator[list[str]]:
    """Hold the lock of ``out_dir`` for the block (module docstring); yields the notices.

    The directory is created for the lock; if it was created here and is empty at the end
    (a campaign refused before writing anything), it is removed again.
    """
    out_dir = Path(out_dir)
    created = not out_dir.exists()
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(out_dir, "", f"cannot create the output directory ({exc.strerror or exc})") from None
    try:
        path, holder, notices = acquire(out_dir)
    except BaseException:
        if created:
            _remove_if_empty(out_dir)
        raise
    try:
        yield notices
    finally:
        release(path, holder)
        if created:
            _remove_if_empty(out_dir)


def _remove_if_empty(folder: Path) -> None:
    with suppress(OSError):
        folder.rmdir()
