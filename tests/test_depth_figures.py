"""The depth figures (issue 19, item 5): written by ``bauv plot`` for missions that leave the surface.

Planar missions keep their figure set; a mission with a waypoint below the surface (or a
trajectory that dives) also gets depth against time, a side view and the 3-D view with the
arrival spheres.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from bauv_cli.figures import mission as mission_figures
from tests.helpers import run_bauv

PNG = b"\x89PNG\r\n\x1a\n"
DEPTH_NAMES = {"mission_depth", "mission_side_view", "mission_3d_spheres"}


def _flown(folder, waypoint: list[float]):
    """A 10 s flight of the paper's vehicle toward ``waypoint``, written as a result directory."""
    from bauv_cli.config.loading import load_vehicle
    from bauv_cli.config.mission import Mission
    from bauv_cli.guidance.mission import run_mission
    from bauv_cli.io.mission import mission_document, write_mission

    plan = Mission.model_validate(
        {
            "name": "fig",
            "initial_state": {"position": [0.0, 0.0, 0.0], "attitude_deg": [0.0, 0.0, 0.0]},
            "waypoints": [waypoint],
            "guidance": {"radius": 0.2},
            "simulation": {"max_time": 10.0},
        }
    )
    run = run_mission(load_vehicle(), plan)
    write_mission(folder, run, mission_document(run, 0.0, "paper"))
    return folder


@pytest.fixture(scope="module")
def deep_dir(tmp_path_factory):
    return _flown(tmp_path_factory.mktemp("deepfig") / "out", [6.0, 0.0, 3.0])


@pytest.fixture(scope="module")
def planar_dir(tmp_path_factory):
    return _flown(tmp_path_factory.mktemp("flatfig") / "out", [6.0, 0.0, 0.0])


def _written(directory) -> set[str]:
    done = run_bauv(["plot", str(directory)], cwd=directory.parent)
    assert done.returncode == 0, done.stderr
    files = sorted((directory / "figures").glob("*.png"))
    assert all(f.read_bytes().startswith(PNG) and f.stat().st_size > 10_000 for f in files)
    return {f.stem for f in files}


def test_a_mission_below_the_surface_gets_the_depth_figures(deep_dir):
    names = _written(deep_dir)
    assert names >= DEPTH_NAMES
    assert set(mission_figures.FIGURES) <= names  # and every planar figure


def test_a_planar_mission_keeps_its_figure_set(planar_dir):
    # issue 20 adds the power figure to every mission whose trajectory has the power columns
    assert _written(planar_dir) == {*mission_figures.FIGURES, "mission_power"}


def _fake(waypoints, z) -> SimpleNamespace:
    t = np.linspace(0.0, 10.0, len(z))
    series = {"t": t, "x": t, "y": 0.0 * t, "z": np.asarray(z, float), "waypoint": np.ones_like(t)}
    fields = SimpleNamespace(waypoints=tuple(waypoints), radius=0.2, legs=(), completed=False,
                             average_efficiency=None, average_accuracy=None)  # fmt: skip
    return SimpleNamespace(series=series, mission=fields, name="fake")


def test_leaving_the_surface_is_a_deep_waypoint_or_a_diving_trajectory():
    level = [0.03] * 50
    assert not mission_figures.leaves_surface(_fake([(5.0, 0.0, 0.0)], level))
    assert mission_figures.leaves_surface(_fake([(5.0, 0.0, 0.5)], level))
    dive = np.linspace(0.03, 0.6, 50)
    assert mission_figures.leaves_surface(_fake([(5.0, 0.0, 0.0)], dive))


def test_the_depth_figure_draws_the_active_waypoints_depth():
    from bauv_cli.figures.style import render

    fake = _fake([(5.0, 0.0, 1.0), (9.0, 0.0, 2.5)], np.linspace(0.0, 2.0, 50))
    fake.series["waypoint"] = np.where(fake.series["t"] < 5.0, 1.0, 2.0)
    figure = mission_figures.depth(fake)
    level = figure.axes[0].lines[1].get_ydata()
    assert set(np.unique(level)) == {1.0, 2.5}  # each waypoint's z while it is the active one
    assert figure.axes[0].yaxis_inverted()  # depth grows downwards
    assert render(lambda: mission_figures.side_view(fake), "png").startswith(PNG)
    assert render(lambda: mission_figures.view_3d_spheres(fake), "png").startswith(PNG)
