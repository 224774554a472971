"""Shared fixtures."""

from __future__ import annotations

import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

from bauv_cli.config import Vehicle, load_vehicle
from bauv_cli.config.overrides import replaced


@pytest.fixture(scope="session")
def vehicle() -> Vehicle:
    """The paper's vehicle (built-in)."""
    return load_vehicle()


@pytest.fixture(scope="session")
def lighthill_vehicle(vehicle) -> Vehicle:
    """The paper's vehicle with a pure Lighthill fin from the pivot (F8 off, root 0).

    The closed-form cycle means (F10) are those of LAEBT alone for a plate that starts at the
    pivot; the shipped fin adds the plate's crossflow drag and starts at the hull's end, so the
    closed-form checks run on this vehicle (docs/model.md, "Known limits").
    """
    return replaced(vehicle, {"fin.crossflow_drag_coefficient": 0.0, "fin.root": 0.0})


@pytest.fixture(scope="session")
def campaign_row(tmp_path_factory):
    """One campaign run of Table 4 (radius 0.2 m): the prepared campaign and its stored row.

    The tests of campaign columns (leg metrics, depth errors, energy) read it; none mutates it.
    """
    from bauv_cli.campaigns.runner import run_case
    from bauv_cli.campaigns.setup import prepare_campaign

    folder = tmp_path_factory.mktemp("campaign")
    file = folder / "campaign.yaml"
    file.write_text("name: c\nbase: {mission: paper-table4}\naxes:\n"
                    "  - {path: mission.guidance.radius, values: [0.2]}\n")  # fmt: skip
    prepared = prepare_campaign(file)
    index, key, overrides = prepared.runs()[0]
    return prepared, run_case(prepared.base, index, key, overrides)


@dataclass(frozen=True)
class ColdCache:
    """One ``bauv warm`` into an empty ``NUMBA_CACHE_DIR``: what it printed, and the cache it filled."""

    returncode: int
    stdout: str
    stderr: str
    #: The filled cache (shared by every test of the session: copy it, never change it).
    folder: Path

    def copy(self, target: Path) -> Path:
        """A copy of the filled cache at ``target``, for a test to run in (and damage)."""
        shutil.copytree(self.folder, target)
        return target


@pytest.fixture(scope="session")
def cold_numba_cache(tmp_path_factory) -> ColdCache:
    """The simulation core compiled once, by ``bauv warm``, into an empty ``NUMBA_CACHE_DIR``.

    A cold compile takes some 25 s of CPU; the tests that need a filled cache of their own
    (the warm command, the compile notice, a damaged cache) copy this one. Under xdist the
    first worker to ask compiles, the others wait on a lock and read its output (the lock and
    the cache sit in the session's shared temporary folder).
    """
    import fcntl

    from tests.helpers import run_bauv

    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base  # one folder a session
    folder, done = root / "cold-numba-cache", root / "cold-numba-cache.json"
    with open(root / "cold-numba-cache.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not done.is_file():
            shutil.rmtree(folder, ignore_errors=True)  # a compile that died half-way
            folder.mkdir()
            cache = folder / "cache"
            numba = {"NUMBA_CACHE_DIR": str(cache), "BAUV_AOT": "0"}  # numba's cache, not a shipped core
            run = run_bauv(["warm"], folder, env=numba, timeout=600)
            printed = {"returncode": run.returncode, "stdout": run.stdout, "stderr": run.stderr}
            done.write_text(json.dumps(printed))
    return ColdCache(**json.loads(done.read_text()), folder=folder / "cache")
