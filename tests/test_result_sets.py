"""Result directories are whole or absent (issue 8, item 2)."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from bauv_cli.config.errors import InputError
from bauv_cli.io import files
from bauv_cli.io.files import publish_result_set, read_json, signals_held


def _set(out: Path, tag: str) -> list[Path]:
    document = {"schema": "bauv.test/1", "tag": tag}
    return publish_result_set(out, "summary.json", document, {"trajectory.csv": f"t,x\n0,{tag}\n"})


def _only_the_set(out: Path) -> set[str]:
    return {p.name for p in out.iterdir()}


def test_the_summary_names_and_checksums_its_files(tmp_path):
    paths = _set(tmp_path / "o", "a")
    assert [p.name for p in paths] == ["summary.json", "trajectory.csv"]
    document = read_json(tmp_path / "o" / "summary.json")
    assert set(document["files"]) == {"trajectory.csv"}
    assert document["files"]["trajectory.csv"]["bytes"] == len("t,x\n0,a\n")
    assert _only_the_set(tmp_path / "o") == {"summary.json", "trajectory.csv"}  # no staging left


@pytest.mark.parametrize("failing", ["trajectory.csv", "summary.json"])
def test_a_full_disk_leaves_the_previous_set_whole_and_no_temporary_files(tmp_path, monkeypatch, failing):
    out = tmp_path / "o"
    _set(out, "old")
    real = files._write_staged

    def full_disk(path: Path, data: bytes) -> None:
        if path.name == failing:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        real(path, data)

    monkeypatch.setattr(files, "_write_staged", full_disk)
    with pytest.raises(InputError, match=r"cannot write \(No space left on device\)"):
        _set(out, "new")
    assert _only_the_set(out) == {"summary.json", "trajectory.csv"}
    assert read_json(out / "summary.json")["tag"] == "old"  # and its trajectory still matches


def test_a_first_run_on_a_full_disk_leaves_nothing(tmp_path, monkeypatch):
    def full_disk(path: Path, data: bytes) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(files, "_write_staged", full_disk)
    with pytest.raises(InputError):
        _set(tmp_path / "o", "new")
    assert _only_the_set(tmp_path / "o") == set()


def test_report_refuses_a_mixed_or_incomplete_set(tmp_path):
    out = tmp_path / "o"
    _set(out, "a")
    (out / "trajectory.csv").write_text("t,x\n0,another run\n")
    with pytest.raises(InputError, match=r"trajectory\.csv does not match this summary"):
        read_json(out / "summary.json")
    (out / "trajectory.csv").unlink()
    with pytest.raises(InputError, match=r"trajectory\.csv is missing"):
        read_json(out / "summary.json")


def test_signals_are_held_while_a_set_is_moved_into_place():
    received: list[float] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: received.append(time.monotonic()))
    try:
        with signals_held():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            assert received == []  # held back
        time.sleep(0.05)
        assert len(received) == 1  # delivered once the set is in place
    finally:
        signal.signal(signal.SIGTERM, previous)


SCENARIO = (
    "name: long\ninitial_state: {position: [0, 0, 0]}\n"
    "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\nsimulation: {duration: 4000.0}\n"
)


@pytest.mark.parametrize(("signum", "code", "word"), [(signal.SIGTERM, 143, "terminated"),
                                                      (signal.SIGINT, 130, "interrupted")])  # fmt: skip
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_signal_during_a_run_leaves_no_result_files(tmp_path, signum, code, word):
    (tmp_path / "s.yaml").write_text(SCENARIO)
    out = tmp_path / "o"
    child = subprocess.Popen(
        [sys.executable, "-m", "bauv_cli", "openloop", "s.yaml", "--out", str(out)],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    time.sleep(4.0)  # imports done, simulating (a 4000 s run takes far longer than this)
    child.send_signal(signum)
    _, stderr = child.communicate(timeout=60)
    assert child.returncode == code, stderr
    assert f"{word}: the run stopped" in stderr and "Traceback" not in stderr
    assert not out.exists() or list(out.iterdir()) == []


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_a_signal_keeps_the_previous_results(tmp_path):
    (tmp_path / "s.yaml").write_text(SCENARIO.replace("4000.0", "0.2"))
    out = tmp_path / "o"
    assert subprocess.run(
        [sys.executable, "-m", "bauv_cli", "openloop", "s.yaml", "--out", str(out)], cwd=tmp_path,
        capture_output=True, timeout=120,
    ).returncode == 0  # fmt: skip
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    (tmp_path / "s.yaml").write_text(SCENARIO)
    child = subprocess.Popen(
        [sys.executable, "-m", "bauv_cli", "openloop", "s.yaml", "--out", str(out)],
        cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    time.sleep(4.0)
    child.send_signal(signal.SIGTERM)
    child.communicate(timeout=60)
    assert child.returncode == 143
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert json.loads((out / "summary.json").read_text())["sim_time"] == pytest.approx(0.2)
