"""Atomic writing of result files and the result-directory layout."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bauv_cli.config.errors import InputError


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def check_output_dir(out_dir: Path) -> Path:
    """Check, before a run, that its results can be written to ``out_dir``; create nothing.

    The directory may not exist yet: then its nearest existing ancestor must be a writable
    directory. A long run is not started only to fail at the end.

    Raises
    ------
    InputError
        ``out_dir`` (or a parent) is a file, or the directory is not writable.
    """
    out_dir = Path(out_dir)
    probe = out_dir
    while not probe.exists():
        if probe.is_symlink():
            raise InputError(out_dir, "", f"{probe} is a broken link")
        if probe.parent == probe:
            break
        probe = probe.parent
    if not probe.is_dir():
        which = "" if probe == out_dir else f" ({probe} is a file)"
        raise InputError(out_dir, "", f"output directory is not a directory{which}")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(out_dir, "", f"output directory is not writable ({probe})")
    return out_dir


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically: a temporary file in the same folder, then rename.

    A crash leaves either the old file or the new one, never half a file. The file gets the
    usual permissions (0666 less the umask), not the private 0600 of a temporary file.

    Raises
    ------
    InputError
        The file or its folder cannot be written (named, with the operating system's reason).
    """
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    except OSError as exc:
        raise InputError(path, "", f"cannot write ({exc.strerror or exc})") from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_current_umask())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(path, "", f"cannot write ({exc.strerror or exc})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _json_safe(value: Any) -> Any:
    """Convert numpy scalars/arrays and tuples to plain JSON; refuse NaN and inf."""
    if isinstance(value, Mapping):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if hasattr(value, "tolist"):
        return _json_safe(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError("refusing to write a non-finite number to a result file")
    return value


def json_text(data: Mapping[str, Any]) -> str:
    """Serialise a result document (indented, UTF-8); refuses NaN and inf with ValueError.

    Writers call it before writing any file of a result, so a bad value leaves no files.
    """
    return json.dumps(_json_safe(data), indent=2, ensure_ascii=False) + "\n"


def write_json(path: Path, data: Mapping[str, Any] | str) -> None:
    """Write a JSON document (or text from :func:`json_text`) atomically."""
    atomic_write_text(path, data if isinstance(data, str) else json_text(data))


def write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> None:
    """Write a CSV file atomically; floats with 10 significant digits."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([f"{v:.10g}" if isinstance(v, float) else v for v in row])
    atomic_write_text(path, buffer.getvalue())


def write_series_and_summary(
    csv_path: Path,
    header: Sequence[str],
    rows: np.ndarray,
    json_path: Path,
    document: Mapping[str, Any],
) -> list[Path]:
    """Write a time series (CSV, floats) and its summary document (JSON) of one result.

    The JSON is serialised first, so a non-finite value in it leaves no file at all; each file
    is then written atomically. Returns the paths, summary first.
    """
    text = json_text(document)
    write_csv(csv_path, header, (tuple(float(v) for v in row) for row in rows))
    write_json(json_path, text)
    return [json_path, csv_path]


class _NonFiniteError(ValueError):
    """A JSON constant NaN, Infinity or -Infinity (not JSON, though Python's parser takes it)."""


def _refuse_constant(name: str) -> float:
    raise _NonFiniteError(name)


def read_json(path: Path, schema_prefix: str = "bauv.") -> dict[str, Any]:
    """Read a bauv JSON result file.

    Raises
    ------
    InputError
        The file is unreadable, not JSON, or not a bauv result (its ``schema`` field).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"), parse_constant=_refuse_constant)
    except _NonFiniteError as exc:
        raise InputError(path, "", f"damaged: {exc} is not a finite number (bauv never writes it)") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(path, "", f"cannot be read ({exc.__class__.__name__})") from None
    except json.JSONDecodeError as exc:
        raise InputError(path, "", f"not JSON (line {exc.lineno}, column {exc.colno})") from None
    if not isinstance(data, dict) or not str(data.get("schema", "")).startswith(schema_prefix):
        raise InputError(path, "schema", "not a bauv result file")
    return data
