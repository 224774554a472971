"""Issue 15, area A2: hostile input files, numba caches and output directories."""

from __future__ import annotations

import os
import pickle
import signal
import subprocess
import warnings
from pathlib import Path

import pytest

from bauv_cli.config.errors import InputError
from tests.helpers import call_bauv, run_bauv

ROOT = Path(__file__).resolve().parent.parent


# -- a damaged numba cache (Wrong item 6) ----------------------------------------------------


def _fake_module(tmp_path: Path) -> Path:
    """A kernel module's source file, with numba-like cache files in NUMBA_CACHE_DIR."""
    module = tmp_path / "pkg" / "dynamics" / "kernels.py"
    module.parent.mkdir(parents=True)
    module.write_text("# kernels\n")
    return module


def _write_kernel_cache(folder: Path, stem: str) -> tuple[Path, Path]:
    """An index (two pickles) and one data file (one pickle), as numba writes them.

    The module's stamp says they were built from today's sources (else they are stale).
    """
    from bauv_cli.simulation.cache import STAMP_SUFFIX, sources_fingerprint

    folder.mkdir(parents=True, exist_ok=True)
    module = stem.split(".", 1)[0]
    (folder / f"{module}{STAMP_SUFFIX}").write_text(sources_fingerprint() + "\n", encoding="ascii")
    index, data = folder / f"{stem}.nbi", folder / f"{stem}.1.nbc"
    index.write_bytes(pickle.dumps("0.68.1") + pickle.dumps((b"stamp", {"key": data.name})))
    data.write_bytes(pickle.dumps((b"object code" * 100, {"name": stem})))
    return index, data


def _mirrored_folder(cache_dir: Path, module: Path) -> Path:
    """numba's folder for ``module`` under NUMBA_CACHE_DIR, as numba's locator names it."""
    import hashlib

    folder = str(module.parent)
    return cache_dir / f"{module.parent.name}_{hashlib.sha1(folder.encode()).hexdigest()}"


def test_whole_cache_files_are_kept(tmp_path, monkeypatch):
    from bauv_cli.simulation.cache import repair_kernel_cache

    module = _fake_module(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    folder = _mirrored_folder(tmp_path / "cache", module)
    files = _write_kernel_cache(folder, "kernels.rates_kernel-12.py311")
    repair = repair_kernel_cache([module])
    assert repair.notice() is None
    assert all(path.exists() for path in files)


@pytest.mark.parametrize("damage", ["truncated index", "random data", "empty data", "index a folder"])
def test_damaged_kernel_files_are_removed_and_said(tmp_path, monkeypatch, damage):
    from bauv_cli.simulation.cache import repair_kernel_cache

    module = _fake_module(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    folder = _mirrored_folder(tmp_path / "cache", module)
    index, data = _write_kernel_cache(folder, "kernels.rates_kernel-12.py311")
    kept = _write_kernel_cache(folder, "kernels.forces_kernel-40.py311")
    other = _write_kernel_cache(folder, "step_kernels.rates_kernel-12.py311")  # another module's
    if damage == "truncated index":
        index.write_bytes(index.read_bytes()[:10])
    elif damage == "random data":
        data.write_bytes(bytes(range(256)) * 2)
    elif damage == "empty data":
        data.write_bytes(b"")
    else:
        index.unlink()
        index.mkdir()
    if damage != "index a folder":
        repair = repair_kernel_cache([module])
        assert not index.exists() and not data.exists()  # the whole kernel goes
        assert all(path.exists() for path in (*kept, *other))
        notice = repair.notice()
        assert notice is not None and "removed 2 files" in notice and str(folder) in notice
        assert "recompiling" in notice and "\n" not in notice
    else:  # cannot be removed with unlink: the folder to delete is named
        with pytest.raises(InputError) as caught:
            repair_kernel_cache([module])
        assert caught.value.file == str(folder)
        assert "delete this folder" in caught.value.message


def test_damaged_files_in_pycache_next_to_the_module_are_removed(tmp_path, monkeypatch):
    from bauv_cli.simulation.cache import repair_kernel_cache

    module = _fake_module(tmp_path)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "user-cache"))
    index, data = _write_kernel_cache(module.parent / "__pycache__", "kernels.rates_kernel-12.py311")
    pyc = module.parent / "__pycache__" / "kernels.cpython-311.pyc"
    pyc.write_bytes(b"not a pickle")  # Python's own cache is not numba's
    data.write_bytes(data.read_bytes()[:-3])
    assert repair_kernel_cache([module]).notice() is not None
    assert not index.exists() and not data.exists() and pyc.exists()


@pytest.mark.slow
def test_a_damaged_numba_cache_is_repaired_by_the_next_command(tmp_path, cold_numba_cache):
    """Compile into a fresh cache, damage it, then a run and `bauv warm` recompile: exit 0.

    The fresh cache is a copy of the session's one cold `bauv warm` (``cold_numba_cache``).
    """
    assert cold_numba_cache.returncode == 0, cold_numba_cache.stderr
    cache = cold_numba_cache.copy(tmp_path / "numba-cache")
    env = {"NUMBA_CACHE_DIR": str(cache), "BAUV_AOT": "0"}  # numba's cache, not a shipped core
    indexes = sorted(cache.glob("*/*.nbi"))
    data_files = sorted(cache.glob("*/*.nbc"))
    assert indexes and data_files
    advance = next(p for p in indexes if ".advance_kernel-" in p.name)
    advance.write_bytes(advance.read_bytes()[:10])  # truncated
    rates = next(p for p in data_files if ".vehicle_rates_kernel-" in p.name)
    rates.write_bytes(os.urandom(rates.stat().st_size))  # random bytes
    run = run_bauv(["openloop", "sideways", "--out", str(tmp_path / "o")], cwd=tmp_path, env=env, timeout=600)
    assert run.returncode == 0, run.stderr
    assert "Traceback" not in run.stderr
    assert "cache of the simulation core was damaged" in run.stderr and "recompiling" in run.stderr
    assert (tmp_path / "o" / "summary.json").is_file()
    # repaired once: the next run compiles nothing and says nothing (the plant's kernel is only
    # called inside the cached driver, numba does not write it again: not asked for)
    again = run_bauv(["openloop", "sideways", "--out", "o2"], cwd=tmp_path, env=env, timeout=600)
    assert again.returncode == 0, again.stderr
    assert "compiling" not in again.stderr and "damaged" not in again.stderr
    swim = next(p for p in sorted(cache.glob("*/*.nbi")) if ".advance_kernel-" in p.name)
    swim.write_bytes(b"")  # damaged again, then `bauv warm`
    warm = run_bauv(["warm"], cwd=tmp_path, env=env, timeout=600)
    assert warm.returncode == 0, warm.stderr
    assert "Traceback" not in warm.stderr
    assert "cache of the simulation core was damaged" in warm.stderr and "recompiling" in warm.stderr


# -- a YAML alias bomb (Wrong item 7) --------------------------------------------------------


def _alias_levels() -> str:
    """Ten levels of ten aliases: 10^10 values once expanded, in under 600 bytes."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 10)]
    return "\n".join(lines) + "\n"


def _run_bounded(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """``bauv ARGS`` with its address space bounded to 1 GiB (the bomb took 3 GB)."""
    import resource

    def bound() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))

    return run_bauv(args, cwd, timeout=120, preexec_fn=bound)


BOMBS = {
    "value": ("vehicle.yaml", "hull: *a9\n"),
    "mapping key": ("vehicle.yaml", "? *a9\n: 1\n"),
    "key of a nested mapping": ("mission.yaml", "waypoints:\n  - {? *a9 : 1}\n"),
    "campaign axis": (
        "campaign.yaml",
        "name: c\nbase: {mission: square}\ndesign: grid\n"
        "axes:\n  - {path: mission.guidance.deadband_deg, values: *a9}\n",
    ),
}


@pytest.mark.parametrize("where", sorted(BOMBS))
def test_an_alias_bomb_is_refused_in_one_line(tmp_path, where):
    name, tail = BOMBS[where]
    bomb = tmp_path / name
    bomb.write_text(_alias_levels() + tail)
    assert bomb.stat().st_size < 800
    result = _run_bounded(["validate", str(bomb)], tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1, result.stderr
    assert result.stderr.startswith(f"{bomb}: ")
    assert "too many YAML aliases" in result.stderr


def test_an_alias_bomb_in_a_campaign_file_is_refused_by_campaign(tmp_path):
    name, tail = BOMBS["campaign axis"]
    bomb = tmp_path / name
    bomb.write_text(_alias_levels() + tail)
    result = _run_bounded(["campaign", str(bomb), "--out", str(tmp_path / "out")], tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr.startswith(f"{bomb}: ") and "too many YAML aliases" in result.stderr
    assert not (tmp_path / "out").exists()


def test_a_few_anchors_and_aliases_still_load(tmp_path):
    from bauv_cli.config.loading import load_mission

    mission = tmp_path / "m.yaml"
    mission.write_text(
        "name: aliased\n"
        "initial_state: {position: &origin [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}\n"
        "waypoints:\n  - [10.0, 0.0, 0.0]\n  - &corner [10.0, 10.0, 0.0]\n  - [0.0, 10.0, 0.0]\n"
        "  - *origin\n"
        "guidance: {}\n"
        "simulation: &sim {max_time: 400.0, coast_time: 5.0}\n"
    )
    loaded = load_mission(mission)
    assert [tuple(w) for w in loaded.waypoints] == [(10, 0, 0), (10, 10, 0), (0, 10, 0), (0, 0, 0)]


def test_an_alias_inside_its_own_anchor_is_refused(tmp_path):
    from bauv_cli.config.loading import read_yaml_mapping

    looped = tmp_path / "loop.yaml"
    looped.write_text("name: &x [1, *x]\n")
    with pytest.raises(InputError) as caught:
        read_yaml_mapping(looped)
    assert caught.value.field == "name.1" and "own anchor" in caught.value.message


def test_an_anchor_nested_again_through_an_alias_counts_its_full_depth(tmp_path):
    from bauv_cli.config.loading import MAX_NESTING, read_yaml_mapping

    deep = "[" * 20 + "1" + "]" * 20
    aliased = tmp_path / "deep.yaml"
    aliased.write_text(f"a: &d {deep}\nb: " + "[" * 20 + "*d" + "]" * 20 + "\n")
    with pytest.raises(InputError) as caught:
        read_yaml_mapping(aliased)
    assert f"nested deeper than {MAX_NESTING} levels" in caught.value.message
    assert caught.value.field.startswith("b.")


# -- YAML 1.1's surprising scalars (questionable: sexagesimal numbers) -------------------------

SURPRISES = {
    "base-60 integer": ("15:00", "15:00 looks like a base-60 number; write 900 or quote it"),
    "base-60 float": ("1:30.5", "1:30.5 looks like a base-60 number; write 90.5 or quote it"),
    "octal": (
        "0600",
        "0600 looks like an octal number (384 in YAML 1.1); write 384, or 600 without the leading zero",
    ),
}


@pytest.mark.parametrize("case", sorted(SURPRISES))
def test_yaml_11_numbers_are_refused_naming_file_and_field(tmp_path, case):
    value, message = SURPRISES[case]
    text = (ROOT / "bauv_cli" / "data" / "missions" / "square.yaml").read_text()
    mission = tmp_path / "m.yaml"
    mission.write_text(
        text.replace("simulation: {max_time: 400.0, coast_time: 5.0}", f"simulation:\n  max_time: {value}\n")
    )
    result = run_bauv(["validate", str(mission)], cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert result.stderr == f"{mission}: simulation.max_time: {message}\n"


def test_quoted_base60_text_and_plain_numbers_are_kept(tmp_path):
    from bauv_cli.config.loading import read_yaml_mapping

    plain = tmp_path / "p.yaml"
    plain.write_text('a: "15:00"\nb: 900\nc: 0\nd: 1e6\ne: 0.5\nf: 0x10\ng: 1_000\n')
    assert read_yaml_mapping(plain) == {
        "a": "15:00",
        "b": 900,
        "c": 0,
        "d": 1e6,
        "e": 0.5,
        "f": 16,
        "g": 1000,
    }


def test_yaml_11_word_booleans_and_dates_are_words(tmp_path):
    """``yes/no/on/off`` and dates are strings (YAML 1.2); only true/false are booleans."""
    from bauv_cli.config.loading import read_yaml_mapping

    words = tmp_path / "w.yaml"
    words.write_text("a: off\nb: On\nc: yes\nd: NO\ne: true\nf: False\ng: 2024-01-02\nh: [on, off]\n")
    assert read_yaml_mapping(words) == {
        "a": "off", "b": "On", "c": "yes", "d": "NO", "e": True, "f": False, "g": "2024-01-02",
        "h": ["on", "off"],
    }  # fmt: skip


def test_a_schedule_with_mode_off_still_loads(tmp_path):
    from bauv_cli.config.loading import load_scenario

    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: stop\ninitial_state: {position: [0.0, 0.0, 0.0], attitude_deg: [0.0, 0.0, 0.0]}\n"
        "schedule:\n  - {t: 0.0, mode: sideways, case: full, frequency: 2.0}\n"
        "  - {t: 1.0, mode: off}\nsimulation: {duration: 2.0}\n"
    )
    assert [entry.mode for entry in load_scenario(scenario).schedule] == ["sideways", "off"]


def test_a_name_that_yaml_11_reads_as_a_boolean_is_the_word(tmp_path):
    from bauv_cli.config.loading import load_mission

    text = (ROOT / "bauv_cli" / "data" / "missions" / "square.yaml").read_text()
    mission = tmp_path / "m.yaml"
    mission.write_text(text.replace("name: square", "name: no"))
    assert load_mission(mission).name == "no"


# -- what a path is: link loops, FIFOs, devices (questionable: "does not exist") ---------------

SQUARE = ROOT / "bauv_cli" / "data" / "missions" / "square.yaml"


def _kinds(tmp_path: Path) -> dict[str, tuple[Path, str]]:
    loop = tmp_path / "loop.yaml"
    loop.symlink_to("loop.yaml")
    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.yaml"
    zero.symlink_to("/dev/zero")
    broken = tmp_path / "broken.yaml"
    broken.symlink_to("nowhere.yaml")
    return {
        "loop": (loop, "is a symbolic-link loop"),
        "fifo": (fifo, "is a FIFO, not a regular file"),
        "device": (zero, "is a character device, not a regular file"),
        "broken link": (broken, "is a broken symbolic link (to nowhere.yaml)"),
    }


COMMANDS = {
    "validate": lambda f, out: ["validate", str(f)],
    "coeffs --vehicle": lambda f, out: ["coeffs", "--vehicle", str(f), "--out", str(out)],
    "openloop": lambda f, out: ["openloop", str(f), "--out", str(out)],
    "mission": lambda f, out: ["mission", str(f), "--out", str(out)],
    "mission --vehicle": lambda f, out: ["mission", "square", "--vehicle", str(f), "--out", str(out)],
    "campaign": lambda f, out: ["campaign", str(f), "--out", str(out)],
    "sweep --vehicle": lambda f, out: ["sweep", "--vehicle", str(f), "--out", str(out)],
}


class BlockedError(Exception):
    """A command that blocked (not an OSError: bauv names those as unreadable inputs)."""


def _bauv_within(capsys, args: list[str], seconds: int = 60) -> tuple[int, str]:
    """``bauv ARGS`` in this process (:func:`call_bauv`): its exit code and its stderr.

    The same command line as a subprocess without its start-up (28 commands here). The
    warnings a subprocess would print on its stderr (Python's default filters) are added to
    the stderr returned, as they would be there. A read that blocks (a FIFO opened before its
    check) is stopped after ``seconds`` by SIGALRM, as ``run_bauv``'s timeout stopped it: the
    command then fails instead of hanging the suite.
    """

    def expired(signum, frame):
        raise BlockedError(f"bauv {' '.join(args)}: blocked for {seconds} s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.alarm(seconds)
    try:
        capsys.readouterr()
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("default")
            for hidden in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
                warnings.simplefilter("ignore", hidden)
            code = call_bauv(args)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    shown = "".join(warnings.formatwarning(w.message, w.category, w.filename, w.lineno) for w in caught)
    return code, capsys.readouterr().err + shown


@pytest.mark.parametrize("command", sorted(COMMANDS))
@pytest.mark.slow
def test_an_input_that_is_not_a_regular_file_is_named_for_what_it_is(tmp_path, capsys, command):
    for kind, (path, words) in _kinds(tmp_path).items():
        out = tmp_path / f"out-{kind}"
        code, err = _bauv_within(capsys, COMMANDS[command](path, out))
        assert code == 2, (kind, err)
        assert err == f"{path}: {words}\n", kind
        assert not out.exists()


def test_a_scenario_whose_vehicle_is_a_fifo_says_so(tmp_path):
    os.mkfifo(tmp_path / "fifo.yaml")
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        (ROOT / "bauv_cli" / "data" / "scenarios" / "sideways.yaml").read_text() + "vehicle: fifo.yaml\n"
    )
    result = run_bauv(["validate", str(scenario)], cwd=tmp_path, timeout=60)
    assert result.returncode == 2
    assert result.stderr == f"{scenario}: vehicle: {tmp_path / 'fifo.yaml'} is a FIFO, not a regular file\n"


def test_a_fifo_put_in_place_after_the_check_does_not_block_the_read(tmp_path, monkeypatch):
    from bauv_cli.config import files

    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    monkeypatch.setattr(files, "check_input_file", lambda path: None)  # the race: checked, then swapped
    with pytest.raises(InputError) as caught:
        files.read_input_text(fifo)
    assert caught.value.message == "is a FIFO, not a regular file"


# -- output directories (questionable: --out over an input, --out /) ---------------------------


def test_an_out_whose_results_would_replace_the_mission_is_refused(tmp_path):
    folder = tmp_path / "m"
    folder.mkdir()
    mission = folder / "trajectory.csv"
    mission.write_text(SQUARE.read_text())
    for out in (folder, tmp_path / "m" / "."):
        result = run_bauv(["mission", str(mission), "--out", str(out)], cwd=tmp_path, timeout=60)
        assert result.returncode == 2, result.stderr
        assert result.stderr.count("\n") == 1
        assert f"the results would replace the input file {mission}" in result.stderr
    assert mission.read_text() == SQUARE.read_text()
    assert sorted(p.name for p in folder.iterdir()) == ["trajectory.csv"]


def test_an_input_reached_through_a_link_in_the_out_folder_is_refused(tmp_path):
    folder = tmp_path / "m"
    folder.mkdir()
    (folder / "summary.json").write_text(SQUARE.read_text())
    link = tmp_path / "square.yaml"
    link.symlink_to(folder / "summary.json")
    result = run_bauv(["mission", str(link), "--out", str(folder)], cwd=tmp_path, timeout=60)
    assert result.returncode == 2
    assert f"the results would replace the input file {link}" in result.stderr


@pytest.mark.parametrize("command", ["coeffs", "campaign"])
def test_a_vehicle_or_campaign_in_the_out_folder_under_a_result_name_is_refused(tmp_path, command):
    from bauv_cli.config.loading import builtin_vehicle_path

    folder = tmp_path / "o"
    folder.mkdir()
    if command == "coeffs":
        vehicle = folder / "coeffs.json"
        vehicle.write_text(builtin_vehicle_path().read_text())
        args = ["coeffs", "--vehicle", str(vehicle), "--out", str(folder)]
    else:
        vehicle = folder / "campaign.json"
        vehicle.write_text((ROOT / "missions" / "campaign-guidance.yaml").read_text())
        args = ["campaign", str(vehicle), "--out", str(folder)]
    result = run_bauv(args, cwd=tmp_path, timeout=60)
    assert result.returncode == 2, result.stderr
    assert f"the results would replace the input file {vehicle}" in result.stderr
    assert sorted(p.name for p in folder.iterdir()) == [vehicle.name]


def test_an_input_beside_the_results_under_its_own_name_is_fine(tmp_path):
    from bauv_cli.io.files import check_output_dir

    mission = tmp_path / "mission.yaml"
    mission.write_text(SQUARE.read_text())
    assert check_output_dir(tmp_path, inputs=(mission, None, "square")) == tmp_path


@pytest.mark.parametrize("out", ["/", "/usr", "/etc", "/bin", "/lib", "/var", "/proc/bauv", "HOME"])
def test_system_and_home_directories_are_refused_as_out(tmp_path, out):
    home = tmp_path / "home"
    home.mkdir()
    target = str(home) if out == "HOME" else out
    # a vehicle that does not exist: a bauv that took the folder would stop there, writing nothing
    args = ["coeffs", "--vehicle", str(tmp_path / "none.yaml"), "--out", target]
    result = run_bauv(args, cwd=tmp_path, env={"HOME": str(home)}, timeout=60)
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and result.stderr.startswith(f"{target}: output directory is ")
    assert not Path(target, "coeffs.json").exists()


def test_a_folder_of_its_own_below_home_is_fine(tmp_path, monkeypatch):
    from bauv_cli.io.files import check_output_dir

    monkeypatch.setenv("HOME", str(tmp_path))
    assert check_output_dir(tmp_path / "results" / "coeffs") == tmp_path / "results" / "coeffs"


# -- a mission's run bound names its own field (questionable: "simulation.duration") ----------


@pytest.mark.parametrize(
    ("simulation", "message"),
    [
        ("{max_time: 100000}", "max_time + coast_time = 100005 s is more than the 100000 s a run may last"),
        ("{max_time: 99999, coast_time: 50}", "max_time + coast_time = 100049 s is more than the 100000 s"),
        (
            "{max_time: 10000, coast_time: 0}",
            "10000 s at dt = 0.004 s is 2.5e+06 steps, more than the 1,250,000",
        ),
    ],
)
def test_a_mission_too_long_is_refused_at_max_time(tmp_path, simulation, message):
    mission = tmp_path / "m.yaml"
    mission.write_text(SQUARE.read_text().replace("{max_time: 400.0, coast_time: 5.0}", simulation))
    result = run_bauv(["validate", str(mission)], cwd=tmp_path, timeout=60)
    assert result.returncode == 2
    assert result.stderr.startswith(f"{mission}: simulation.max_time: {message}")


def test_a_read_only_cache_folder_is_left_alone(tmp_path, monkeypatch):
    """numba does not use a folder it cannot write: its damaged files cannot fail a run."""
    from bauv_cli.simulation import cache

    module = _fake_module(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    folder = _mirrored_folder(tmp_path / "cache", module)
    index, _ = _write_kernel_cache(folder, "kernels.rates_kernel-12.py311")
    index.write_bytes(b"")
    writable = os.access
    monkeypatch.setattr(cache.os, "access", lambda p, mode: False if Path(p) == folder else writable(p, mode))
    assert cache.repair_kernel_cache([module]).notice() is None
    assert index.exists()


def test_kernels_built_from_other_sources_are_removed_silently(tmp_path, monkeypatch):
    """numba checks only a kernel's own module: a change elsewhere must still recompile it."""
    from bauv_cli.simulation.cache import STAMP_SUFFIX, repair_kernel_cache, sources_fingerprint

    module = _fake_module(tmp_path)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    folder = _mirrored_folder(tmp_path / "cache", module)
    files = _write_kernel_cache(folder, "kernels.rates_kernel-12.py311")
    stamp = folder / f"kernels{STAMP_SUFFIX}"
    stamp.write_text("the sources of an older bauv\n", encoding="ascii")
    repair = repair_kernel_cache([module])
    assert not any(path.exists() for path in files)
    assert repair.notice() is None  # not damage: no notice
    assert set(repair.stale) == {folder} and set(repair.stale[folder]) == set(files)
    assert stamp.read_text(encoding="ascii").strip() == sources_fingerprint()  # today's, now
    again = _write_kernel_cache(folder, "kernels.rates_kernel-12.py311")
    assert repair_kernel_cache([module]).stale == {} and all(path.exists() for path in again)
    stamp.unlink()  # a cache from before the stamps existed is stale too
    stale = repair_kernel_cache([module]).stale
    assert set(stale) == {folder} and set(stale[folder]) == set(again)


def test_the_fingerprint_follows_every_kernel_source():
    from bauv_cli.simulation.cache import KERNEL_MODULES, SOURCE_MODULES, sources_fingerprint

    assert set(KERNEL_MODULES) <= set(SOURCE_MODULES)
    assert sources_fingerprint() == sources_fingerprint()
    assert sources_fingerprint(SOURCE_MODULES[:-1]) != sources_fingerprint()
