"""Small things a user trips on (issue 8, item 6)."""

from __future__ import annotations

import json
import subprocess
from importlib.metadata import version
from pathlib import Path

import pytest

from tests.helpers import run_bauv

DOCS = Path(__file__).resolve().parent.parent / "docs"


def test_version():
    result = run_bauv(["--version"], Path.cwd())
    assert result.returncode == 0
    assert result.stdout.strip() == f"bauv {version('bauv')}"


def test_debug_works_after_the_subcommand_too(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("")
    for args in (["--debug", "validate", str(bad)], ["validate", str(bad), "--debug"]):
        result = run_bauv(args, tmp_path)
        assert result.returncode == 2 and "Traceback" in result.stderr, args
    assert "anywhere on the line" in " ".join(run_bauv(["--help"], tmp_path).stdout.split())


@pytest.mark.parametrize("args", [["--out", ""], ["--out="]])
def test_an_empty_output_directory_is_refused(tmp_path, args):
    result = run_bauv(["coeffs", *args], tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == "bauv: --out: an empty path is not an output directory"
    assert list(tmp_path.iterdir()) == []


def test_one_schedule_entry_is_singular(tmp_path):
    result = run_bauv(["validate", "sideways"], tmp_path)
    assert result.returncode == 0
    assert "1 schedule entry," in result.stdout


def test_report_shows_a_calibration_and_names_every_result_file(tmp_path):
    (tmp_path / "cal").mkdir()
    for name in ("calibration.json", "calibration.md", "vehicle.yaml"):  # the whole set of `--out docs`
        (tmp_path / "cal" / name).write_bytes((DOCS / name).read_bytes())
    result = run_bauv(["report", "cal"], tmp_path)
    assert result.returncode == 0, result.stderr
    assert "span s = 0.0593 m" in " ".join(result.stdout.split())
    empty = run_bauv(["report", "."], tmp_path)
    assert empty.returncode == 2
    for name in ("summary.json", "sweep.json", "coeffs.json", "calibration.json"):
        assert name in empty.stderr


def test_report_says_a_hand_edited_nan_is_damage(tmp_path):
    ok = run_bauv(["coeffs", "--out", "c"], tmp_path)
    assert ok.returncode == 0
    path = tmp_path / "c" / "coeffs.json"
    document = json.loads(path.read_text())
    text = json.dumps(document).replace(str(document["coefficients"]["X_uu"]), "NaN", 1)
    path.write_text(text)
    result = run_bauv(["report", "c"], tmp_path)
    assert result.returncode == 2
    assert (
        result.stderr.strip()
        == f"{Path('c') / 'coeffs.json'}: damaged: NaN is not a finite number (bauv never writes it)"
    )


@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_warm_fills_an_empty_cache_and_says_so(tmp_path, cold_numba_cache):
    """`bauv warm` compiles into an empty numba cache; a run afterwards says nothing about it.

    The cold `bauv warm` is the session's one (the ``cold_numba_cache`` fixture, shared with
    the other tests that need a filled cache); the runs afterwards are this test's own, in a
    copy of the cache it filled.
    """
    first = cold_numba_cache
    assert first.returncode == 0, first.stderr
    assert "compiling the simulation core" in first.stderr
    assert "compiled and cached" in first.stdout
    assert any(first.folder.rglob("*.nbi"))
    env = {"NUMBA_CACHE_DIR": str(first.copy(tmp_path / "cache")), "BAUV_AOT": "0"}  # numba's cache

    def bauv(*args: str) -> subprocess.CompletedProcess:  # run_bauv in the copy of the cache
        return run_bauv(list(args), tmp_path, env=env, timeout=600)

    again = bauv("warm")
    assert again.returncode == 0 and "loaded from the cache" in again.stdout
    assert "compiling" not in again.stderr
    (tmp_path / "s.yaml").write_text(
        "name: short\ninitial_state: {position: [0, 0, 0]}\n"
        "schedule: [{t: 0.0, mode: sideways, case: full, frequency: 2.0}]\nsimulation: {duration: 0.2}\n"
    )
    run = bauv("openloop", "s.yaml", "--out", "o")
    assert run.returncode == 0 and "compiling" not in run.stderr
