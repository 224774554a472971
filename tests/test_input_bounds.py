"""Unbounded input is refused before parsing, in one line (issue 8, item 4)."""

from __future__ import annotations

import os
import subprocess
import time

from bauv_cli.config.loading import MAX_FILE_BYTES, MAX_NESTING
from tests.helpers import run_bauv


def _refused(result: subprocess.CompletedProcess, line: str) -> None:
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip() == line
    assert "Traceback" not in result.stderr and result.stdout == ""


def test_deep_nesting_is_refused(tmp_path):
    (tmp_path / "deep.yaml").write_text("[" * 1000 + "\n")
    _refused(
        run_bauv(["validate", "deep.yaml"], tmp_path), f"deep.yaml: nested deeper than {MAX_NESTING} levels"
    )
    (tmp_path / "d40.yaml").write_text("a: " + "[" * 40 + "]" * 40 + "\n")
    result = run_bauv(["validate", "d40.yaml"], tmp_path)
    assert result.returncode == 2 and result.stderr.strip().endswith(
        f"nested deeper than {MAX_NESTING} levels"
    )


def test_a_huge_file_is_refused_before_it_is_parsed(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_text("x: [" + "1," * 1_000_000 + "1]\n")
    start = time.perf_counter()
    result = run_bauv(["coeffs", "--vehicle", "big.yaml", "--out", "o"], tmp_path)
    assert time.perf_counter() - start < 30.0  # a refusal, not a 70 s parse
    size = big.stat().st_size
    _refused(result, f"big.yaml: {size} bytes is more than the {MAX_FILE_BYTES} bytes an input file may have")
    assert not (tmp_path / "o").exists()


def test_devices_and_pipes_are_refused(tmp_path):
    _refused(
        run_bauv(["coeffs", "--vehicle", "/dev/zero", "--out", "o"], tmp_path),
        "/dev/zero: is a character device, not a regular file",
    )
    os.mkfifo(tmp_path / "pipe.yaml")
    _refused(
        run_bauv(["validate", "pipe.yaml"], tmp_path),
        "pipe.yaml: is a FIFO, not a regular file",
    )
    assert not (tmp_path / "o").exists()
