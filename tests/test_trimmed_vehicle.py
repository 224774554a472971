"""The trimmed variant of the paper's vehicle (issue 19, item 2): ballast at the CG only."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from bauv_cli.config.loading import builtin_vehicles, load_vehicle, resolve_vehicle_file
from bauv_cli.hull import estimated_inertia_about_cg, mass_properties

ROOT = Path(__file__).resolve().parents[1]


def test_trimmed_vehicle_is_built_in_by_name_and_by_checkout_path(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no such file here: the names resolve to the package's copy
    assert set(builtin_vehicles()) >= {"bauv", "bauv-trimmed"}
    by_name = resolve_vehicle_file("bauv-trimmed")
    assert by_name == resolve_vehicle_file("configs/bauv-trimmed.yaml") == builtin_vehicles()["bauv-trimmed"]
    assert load_vehicle("bauv-trimmed").name == "paper-bauv-trimmed"
    assert (ROOT / "configs" / "bauv-trimmed.yaml").resolve() == by_name.resolve()


def test_trimmed_vehicle_is_the_paper_vehicle_with_ballast_at_its_cg():
    paper, trimmed = load_vehicle(), load_vehicle("bauv-trimmed")
    net = trimmed.mass.B - trimmed.mass.W
    assert net == pytest.approx(0.22, abs=1e-9)  # N, the figure the file states
    assert 0.0 < net / trimmed.mass.B < 0.01  # slightly positive: floats up if the fin stops
    assert trimmed.mass.B == paper.mass.B
    assert tuple(trimmed.mass.cg) == tuple(paper.mass.cg)  # metacentric height kept
    assert tuple(trimmed.mass.cb) == tuple(paper.mass.cb)
    ballast = (trimmed.mass.W - paper.mass.W) / paper.environment.g
    assert ballast == pytest.approx(0.518, abs=5e-4)  # kg
    # inertia about the CB: the paper's estimate about the CG plus the parallel-axis terms
    i_cg = estimated_inertia_about_cg(paper.hull, paper.mass.W / paper.environment.g)
    m, z_g = trimmed.mass.W / trimmed.environment.g, paper.mass.cg[2] - paper.mass.cb[2]
    expected = (i_cg[0] + m * z_g**2, i_cg[1] + m * z_g**2, i_cg[2])
    assert mass_properties(trimmed).inertia == pytest.approx(expected, rel=1e-6)
    # nothing else differs
    assert trimmed.model_dump(exclude={"name", "mass"}) == paper.model_dump(exclude={"name", "mass"})
    assert math.isclose(mass_properties(trimmed).r_g[2], 0.05)


def test_validate_names_the_trimmed_vehicle_from_any_directory(tmp_path):
    from tests.helpers import run_bauv

    done = run_bauv(["validate", "bauv-trimmed"], cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "valid vehicle file (paper-bauv-trimmed)" in done.stdout
