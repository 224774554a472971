"""Issue 15, area A2: hostile input files, numba caches and output directories."""

from __future__ import annotations

import os
import pickle
import shutil
from pathlib import Path

import pytest

from bauv_cli.config.errors import InputError
from tests.helpers import run_bauv

ROOT = Path(__file__).resolve().parent.parent


# -- a damaged numba cache (Wrong item 6) ----------------------------------------------------


def _fake_module(tmp_path: Path) -> Path:
    """A kernel module's source file, with numba-like cache files in NUMBA_CACHE_DIR."""
    module = tmp_path / "pkg" / "dynamics" / "kernels.py"
    module.parent.mkdir(parents=True)
    module.write_text("# kernels\n")
    return module


def _write_kernel_cache(folder: Path, stem: str) -> tuple[Path, Path]:
    """An index (two pickles) and one data file (one pickle), as numba writes them."""
    folder.mkdir(parents=True, exist_ok=True)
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
def test_a_damaged_numba_cache_is_repaired_by_the_next_command(tmp_path):
    """Compile into a fresh cache, damage it, then a run and `bauv warm` recompile: exit 0."""
    cache = tmp_path / "numba-cache"
    env = {"NUMBA_CACHE_DIR": str(cache)}
    first = run_bauv(["warm"], cwd=tmp_path, env=env, timeout=600)
    assert first.returncode == 0, first.stderr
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
    swim = next(p for p in sorted(cache.glob("*/*.nbi")) if ".advance_kernel-" in p.name)
    swim.write_bytes(b"")  # damaged again, then `bauv warm`
    warm = run_bauv(["warm"], cwd=tmp_path, env=env, timeout=600)
    assert warm.returncode == 0, warm.stderr
    assert "Traceback" not in warm.stderr
    assert "cache of the simulation core was damaged" in warm.stderr and "recompiling" in warm.stderr
