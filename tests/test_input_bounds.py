"""Unbounded input is refused before parsing, in one line (issue 8, item 4)."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from bauv_cli.config.loading import MAX_FILE_BYTES, MAX_NESTING


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "bauv_cli", *args], cwd=cwd, capture_output=True, text=True,
        env={**os.environ, "COLUMNS": "200"}, timeout=60,
    )  # fmt: skip


def _refused(result: subprocess.CompletedProcess, line: str) -> None:
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip() == line
    assert "Traceback" not in result.stderr and result.stdout == ""


def test_deep_nesting_is_refused(tmp_path):
    (tmp_path / "deep.yaml").write_text("[" * 1000 + "\n")
    _refused(_run(["validate", "deep.yaml"], tmp_path), f"deep.yaml: nested deeper than {MAX_NESTING} levels")
    (tmp_path / "d40.yaml").write_text("a: " + "[" * 40 + "]" * 40 + "\n")
    result = _run(["validate", "d40.yaml"], tmp_path)
    assert result.returncode == 2 and result.stderr.strip().endswith(
        f"nested deeper than {MAX_NESTING} levels"
    )


def test_a_huge_file_is_refused_before_it_is_parsed(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("x: [" + "1," * 1_000_000 + "1]\n")
    start = time.perf_counter()
    result = _run(["coeffs", "--vehicle", "big.yaml", "--out", "o"], tmp_path)
    assert time.perf_counter() - start < 30.0  # a refusal, not a 70 s parse
    size = big.stat().st_size
    _refused(result, f"big.yaml: {size} bytes is more than the {MAX_FILE_BYTES} bytes an input file may have")
    assert not (tmp_path / "o").exists()


def test_devices_and_pipes_are_refused(tmp_path):
    _refused(
        _run(["coeffs", "--vehicle", "/dev/zero", "--out", "o"], tmp_path),
        "/dev/zero: is a character device, not a regular file",
    )
    os.mkfifo(tmp_path / "pipe.yaml")
    _refused(
        _run(["validate", "pipe.yaml"], tmp_path),
        "pipe.yaml: is a FIFO, not a regular file",
    )
    assert not (tmp_path / "o").exists()
