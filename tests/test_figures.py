"""``bauv plot`` and ``--plot``: every figure of short real runs, and damaged directories refused."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from bauv_cli.figures import FIGURES, PIXELS
from bauv_cli.figures.style import MAX_POINTS, envelope, stride
from bauv_cli.io.files import json_text
from tests.helpers import call_bauv

# The run's name is user text: mathtext and rich markup in it must be drawn as typed (an
# unknown TeX command would stop matplotlib if the title were read as mathtext).
SCENARIO = """name: "short $\\\\nocommand$ [b]run[/b]"
initial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, -90.0]}
schedule:
  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}
  - {t: 1.0, mode: sideways, case: port, frequency: 3.5}
simulation: {duration: 2.0}
"""

MISSION = """name: "two close $waypoints$"
initial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}
waypoints:
  - [2.0, 0.0, 0.0]
  - [3.0, 1.5, 0.0]
guidance: {}
simulation: {max_time: 15.0, coast_time: 1.0}
"""

#: A figure is not blank when the variance of its grey levels (0..1) is above this.
MIN_VARIANCE = 1e-3


def _run_dir(tmp_path_factory, kind: str) -> Path:
    base = tmp_path_factory.mktemp(kind)
    out = base / "result"
    if kind == "sweep":
        assert call_bauv(["sweep", "--out", str(out), "--plot"]) == 0
    else:
        plan = base / "plan.yaml"
        plan.write_text(MISSION if kind == "mission" else SCENARIO)
        assert call_bauv([kind, str(plan), "--out", str(out), "--plot"]) in (0, 1)
    return out


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    """Result directories, run once per worker on demand, each with the figures of --plot."""
    made: dict[str, Path] = {}

    def get(kind: str) -> Path:
        if kind not in made:
            made[kind] = _run_dir(tmp_path_factory, kind)
        return made[kind]

    return get


def _copy_without_figures(source: Path, tmp_path: Path) -> Path:
    target = tmp_path / source.name
    shutil.copytree(source, target, ignore=shutil.ignore_patterns("figures"))
    return target


def _check_png(path: Path) -> None:
    assert path.is_file(), path
    image = imread(path)
    assert image.shape[:2] == (PIXELS[1], PIXELS[0]), (path.name, image.shape)
    grey = image[..., :3].mean(axis=2)
    assert grey.var() > MIN_VARIANCE, f"{path.name} looks blank"


@pytest.mark.parametrize("kind", ["mission", "openloop", "sweep"])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_plot_flag_draws_every_figure_after_the_run(kind, results):
    figures = results(kind) / "figures"
    names = _expected(kind)
    assert sorted(p.name for p in figures.iterdir()) == sorted(f"{n}.png" for n in names)
    for name in names:
        _check_png(figures / f"{name}.png")


def _expected(kind: str) -> list[str]:
    """The figures of a new run: the kind's set, and its power figure (issue 20) if it swims."""
    return [*FIGURES[kind], *([f"{kind}_power"] if kind in ("mission", "openloop") else [])]


@pytest.mark.parametrize("kind", ["mission", "openloop", "sweep"])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_bauv_plot_draws_every_figure_and_changes_no_data(kind, results, tmp_path, capsys):
    directory = _copy_without_figures(results(kind), tmp_path)
    data = {p.name: p.read_bytes() for p in directory.iterdir()}
    assert call_bauv(["plot", str(directory)]) == 0
    assert f"wrote {len(_expected(kind))} figures" in capsys.readouterr().out
    for name in _expected(kind):
        _check_png(directory / "figures" / f"{name}.png")
    assert {p.name: p.read_bytes() for p in directory.iterdir() if p.is_file()} == data
    assert not [p for p in (directory / "figures").iterdir() if p.name.startswith(".")]  # no temporaries
    assert call_bauv(["report", str(directory)]) in (0, 1)  # the set still verifies


@pytest.mark.parametrize(("fmt", "magic"), [("svg", b"<?xml"), ("pdf", b"%PDF-")])
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_other_formats_have_their_magic_bytes(fmt, magic, results, tmp_path):
    directory = _copy_without_figures(results("openloop"), tmp_path)
    assert call_bauv(["plot", str(directory), "--format", fmt]) == 0
    for name in FIGURES["openloop"]:
        data = (directory / "figures" / f"{name}.{fmt}").read_bytes()
        assert data.startswith(magic) and len(data) > 1000, name


def _altered(document: dict, change: str) -> dict:
    if change == "no_legs":
        del document["legs"]
    elif change == "bad_radius":
        document["guidance"]["radius"] = "wide"
    elif change == "name_not_text":
        document["name"] = 42
    elif change == "bad_point":
        document["waypoints"][0] = [1.0, 2.0]
    elif change == "other_schema":
        document["schema"] = "bauv.campaign/1"
    return document


def _damage(directory: Path, how: str, tmp_path: Path) -> Path:
    """Damage a copy of a mission result directory in one way; the path to give bauv plot."""
    summary = directory / "summary.json"
    if how == "missing_trajectory":
        (directory / "trajectory.csv").unlink()
    elif how == "truncated_summary":
        summary.write_text(summary.read_text()[:200])
    elif how == "altered_trajectory":
        with open(directory / "trajectory.csv", "a") as handle:
            handle.write("1,2,3\n")
    elif how == "empty_dir":
        shutil.rmtree(directory)
        directory.mkdir()
    elif how == "a_file":
        return summary
    elif how == "missing_dir":
        return tmp_path / "no-such-dir"
    elif how == "figures_is_a_file":
        (directory / "figures").write_text("not a folder")
    else:
        summary.write_text(json_text(_altered(json.loads(summary.read_text()), how)))
    return directory


DAMAGES = ["missing_trajectory", "truncated_summary", "altered_trajectory", "empty_dir", "a_file",
           "missing_dir", "figures_is_a_file", "no_legs", "bad_radius", "name_not_text", "bad_point",
           "other_schema"]  # fmt: skip


@pytest.mark.parametrize("how", DAMAGES)
def test_a_damaged_directory_is_refused_with_one_line_and_no_figures(how, results, tmp_path, capsys):
    directory = _copy_without_figures(results("mission"), tmp_path)
    target = _damage(directory, how, tmp_path)
    capsys.readouterr()
    assert call_bauv(["plot", str(target)]) == 2
    captured = capsys.readouterr()
    assert len(captured.err.strip().splitlines()) == 1, captured.err
    assert "Traceback" not in captured.err and captured.out == ""
    figures = directory / "figures"
    assert not figures.is_dir() or not any(figures.iterdir())


def test_a_result_without_figures_is_refused(tmp_path, capsys):
    assert call_bauv(["coeffs", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert call_bauv(["plot", str(tmp_path)]) == 2
    assert "no figures" in capsys.readouterr().err
    assert not (tmp_path / "figures").exists()


def test_plot_flag_refuses_an_unwritable_figures_folder_before_the_run(tmp_path, capsys):
    plan = tmp_path / "plan.yaml"
    plan.write_text(SCENARIO)
    out = tmp_path / "out"
    out.mkdir()
    (out / "figures").write_text("a file")
    assert call_bauv(["openloop", str(plan), "--out", str(out), "--plot"]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not (out / "summary.json").exists()


def test_help_lists_every_figure(capsys):
    assert call_bauv(["plot", "--help"]) == 0
    text = capsys.readouterr().out
    for names in FIGURES.values():
        for name in names:
            assert name in text, name


def test_decimation_keeps_the_envelope_and_leaves_short_series_alone():
    t = np.linspace(0.0, 400.0, 100_001)
    y = np.sin(2 * np.pi * 2.0 * t) * (1.0 + t / 400.0)
    td, yd = envelope(t, y)
    assert len(td) <= MAX_POINTS + 2 and np.all(np.diff(td) > 0)
    assert yd.max() == y.max() and yd.min() == y.min()
    assert td[0] == t[0] and td[-1] == t[-1]
    short = np.arange(10.0)
    assert envelope(short, short)[1] is short
    index = stride(100_001)
    assert len(index) <= MAX_POINTS + 1 and index[-1] == 100_000


CAMPAIGN = """name: "tiny $campaign$"
base: {mission: plan.yaml}
design: grid
axes:
  - path: mission.guidance.deadband_deg
    values: [5.0, 20.0]
  - path: mission.guidance.law
    values: [paper, proportional]
"""


@pytest.mark.slow
def test_a_campaign_gets_its_axis_figure_and_its_map(tmp_path, capsys):
    """A real 4-run campaign on a local cluster, then ``bauv plot`` on its directory."""
    (tmp_path / "plan.yaml").write_text(MISSION)
    (tmp_path / "c.yaml").write_text(CAMPAIGN)
    out = tmp_path / "out"
    assert call_bauv(["campaign", str(tmp_path / "c.yaml"), "--out", str(out), "--workers", "1"]) == 0
    data = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    capsys.readouterr()
    assert call_bauv(["plot", str(out)]) == 0
    assert "wrote 2 figures" in capsys.readouterr().out
    for name in ("campaign_axes", "campaign_map"):
        _check_png(out / "figures" / f"{name}.png")
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == data
    altered = json.loads((out / "campaign.json").read_text())
    altered["axes"]["mission.guidance.law"]["points"][0].pop("runs")
    (out / "campaign.json").write_text(json.dumps(altered))
    assert call_bauv(["plot", str(out)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
