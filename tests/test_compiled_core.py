"""The ahead-of-time core (bauv_cli.dynamics.jit, bauv_cli.simulation.aot).

A core is built once into a temporary folder (numba's pycc, about 30 s) and loaded there by
subprocesses: its runs must be numba's bit for bit and never import numba. The checks of the
manifest and of the arguments run on small files and arrays of their own.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bauv_cli.dynamics import jit
from bauv_cli.dynamics.borrow import borrowed  # the refused kernels below read it as a global
from tests.helpers import call_bauv

ROOT = Path(__file__).resolve().parent.parent

BUILD = """
from pathlib import Path
from bauv_cli.config.loading import load_vehicle
from bauv_cli.simulation.warm import warm_kernels
from bauv_cli.simulation.aot import build_compiled_core
warm_kernels(load_vehicle(None))
build_compiled_core(Path({root!r}))
"""

#: A Table 4 mission, a sideways open-loop run and a sweep; with ``core``: through the core.
RUNS = """
import sys
from pathlib import Path
import numpy as np
import bauv_cli.dynamics.jit as jit
if {core!r}:
    choice = jit.load_core(Path({core!r}))
    assert choice.module is not None, choice.reason
    jit._CHOICE.append(choice)
import bauv_cli
mission = bauv_cli.fly("paper-table4")
swim = bauv_cli.swim("sideways")
from bauv_cli.cli import main
sys.argv = ["bauv", "sweep", "--quiet", "--out", {out!r} + "/sweep"]
try:
    main()
except SystemExit as exit:
    assert not exit.code, exit.code
numba = "numba" in sys.modules
np.save({out!r} + "/mission.npy", mission.to_pandas().to_numpy())
np.save({out!r} + "/swim.npy", swim.to_pandas().to_numpy())
print(jit.compiled_core().kind, numba)
"""


def _python(script: str, cwd: Path, **env: str) -> subprocess.CompletedProcess[str]:
    """``python -c script`` on the checkout's package (the working folder first on sys.path)."""
    full = {key: value for key, value in os.environ.items() if key != jit.CORE_SWITCH}
    return subprocess.run(
        [sys.executable, "-c", script], cwd=cwd, env={**full, **env}, capture_output=True, text=True,
        timeout=900,
    )  # fmt: skip


@pytest.fixture(scope="module")
def core(tmp_path_factory) -> Path:
    """A core built from the checkout's kernels (numba compiles them first, BAUV_AOT=0)."""
    root = tmp_path_factory.mktemp("core")
    built = _python(BUILD.format(root=str(root)), ROOT, BAUV_AOT="0")
    assert built.returncode == 0, built.stderr[-2000:]
    return root


@pytest.mark.slow
def test_the_core_flies_sweeps_and_swims_as_numba_bit_for_bit_without_importing_it(core, tmp_path):
    outputs = {}
    for name, folder in (("core", str(core)), ("numba", "")):
        out = tmp_path / name
        out.mkdir()
        switch = {} if folder else {jit.CORE_SWITCH: "0"}
        done = _python(RUNS.format(core=folder, out=str(out)), ROOT, **switch)
        assert done.returncode == 0, done.stderr[-2000:]
        outputs[name] = (out, done.stdout.splitlines()[-1].split())  # the last line: what it said
    (core_out, core_said), (numba_out, numba_said) = outputs["core"], outputs["numba"]
    assert core_said == ["ahead-of-time", "False"]  # numba never imported
    assert numba_said == ["numba", "True"]
    for series in ("mission.npy", "swim.npy"):
        a, b = np.load(core_out / series), np.load(numba_out / series)
        assert a.shape == b.shape and a.shape[0] > 100
        assert np.array_equal(a, b, equal_nan=True), series
    for csv in sorted((numba_out / "sweep").glob("*.csv")):
        assert (core_out / "sweep" / csv.name).read_bytes() == csv.read_bytes(), csv.name


@pytest.mark.slow
def test_the_built_manifest_holds_what_loading_checks(core):
    manifest = jit.read_core_manifest(core / jit.CORE_MANIFEST)
    assert manifest is not None
    module = core / manifest["file"]
    assert hashlib.sha256(module.read_bytes()).hexdigest() == manifest["sha256"]
    assert manifest["sources"] == jit.sources_fingerprint()
    assert set(manifest["exports"].split(",")) == {
        "advance_kernel", "swim_outputs_kernel", "propulsion_kernel", "vehicle_rates_kernel",
        "vehicle_forces_kernel", "fin_terms_kernel", "captive_advance_kernel", "captive_outputs_kernel",
    }  # fmt: skip
    assert jit.core_mismatch(manifest, core) is None
    from bauv_cli.dynamics.cpu_level import cpu_flags, cpu_level

    assert manifest["cpu"] == cpu_level(cpu_flags())  # built for this machine's level
    # the plant constants are read-only, the slice table (its scratch rows) written: both said
    assert manifest["arguments.advance_kernel"].startswith("a:float64:1:r;a:float64:2:w;")
    assert "t3:a:float64:1:w" in manifest["arguments.swim_outputs_kernel"]  # the scratch tuple


# -- the manifest's checks, on small files ---------------------------------------------------


def _fake_core(root: Path, payload: bytes = b"not an extension module", **changes: str) -> Path:
    root.mkdir(parents=True, exist_ok=True)
    module = root / "_compiled_core.cpython-311-x86_64-linux-gnu.so"
    module.write_bytes(payload)
    entries = {**jit.core_built_with(), "file": module.name, "sha256": hashlib.sha256(payload).hexdigest()}
    entries.update(changes)
    (root / jit.CORE_MANIFEST).write_text("".join(f"{k} {v}\n" for k, v in entries.items()))
    return module


def test_no_manifest_is_no_core(tmp_path):
    choice = jit.load_core(tmp_path)
    assert choice.module is None and not choice.shipped and choice.kind == "numba"
    assert "no ahead-of-time core" in choice.reason


@pytest.mark.parametrize(
    ("changes", "said"),
    [
        ({"numpy": "1.0.0"}, "built for numpy 1.0.0"),
        ({"python": "py27"}, "built for python py27"),
        ({"sources": "0" * 64}, "its sources differ"),
        ({"sha256": "0" * 64}, "damaged"),
        ({"file": "../elsewhere.so"}, "malformed"),
    ],
)
def test_a_core_that_does_not_match_is_refused_with_its_reason(tmp_path, changes, said):
    _fake_core(tmp_path, **changes)
    choice = jit.load_core(tmp_path)
    assert choice.module is None and choice.shipped
    assert said in choice.reason


V3_FLAGS = frozenset(
    {"cx16", "lahf_lm", "pni", "popcnt", "sse4_1", "sse4_2", "ssse3", "abm", "avx", "avx2", "bmi1"}
    | {"bmi2", "f16c", "fma", "movbe", "xsave"}
)
V4_FLAGS = V3_FLAGS | {"avx512bw", "avx512cd", "avx512dq", "avx512f", "avx512vl"}


def test_the_cpu_level_is_the_highest_whose_features_the_cpu_has(tmp_path):
    from bauv_cli.dynamics import cpu_level as levels

    assert levels.cpu_level(V4_FLAGS | {"sse2"}) == "x86-64-v4"
    assert levels.cpu_level(V3_FLAGS) == "x86-64-v3"
    assert levels.cpu_level(V4_FLAGS - {"avx512vl"}) == "x86-64-v3"
    assert levels.cpu_level(V3_FLAGS - {"fma"}) == levels.BASELINE
    assert levels.cpu_level(None) == levels.BASELINE
    assert levels.missing_features("x86-64-v4", V3_FLAGS) == [
        "avx512bw", "avx512cd", "avx512dq", "avx512f", "avx512vl"
    ]  # fmt: skip
    assert levels.missing_features(levels.BASELINE, None) == []
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: Some CPU\nflags\t\t: fpu sse2 avx2\n\nprocessor\t: 1\n")
    if levels.cpu_flags() is not None:  # an x86-64 machine with /proc/cpuinfo
        assert levels.cpu_flags(info) == {"fpu", "sse2", "avx2"}
    assert levels.cpu_flags(tmp_path / "absent") is None


def test_a_core_for_a_cpu_level_this_cpu_lacks_is_refused(tmp_path, monkeypatch):
    _fake_core(tmp_path, cpu="x86-64-v4")
    monkeypatch.setattr(jit, "cpu_flags", lambda: V3_FLAGS)
    choice = jit.load_core(tmp_path)
    assert choice.module is None and choice.shipped
    assert choice.reason == (
        "it was built for x86-64-v4 and this CPU lacks avx512bw, avx512cd, avx512dq, avx512f, avx512vl"
    )
    monkeypatch.setattr(jit, "cpu_flags", lambda: V4_FLAGS)
    assert "does not load" in jit.load_core(tmp_path).reason  # the level holds: the module is tried
    _fake_core(tmp_path, cpu="x86-64-v9")
    assert "unknown CPU level 'x86-64-v9'" in jit.load_core(tmp_path).reason


def test_the_build_level_follows_the_machine_unless_chosen(monkeypatch):
    from bauv_cli.dynamics.cpu_level import cpu_flags, cpu_level
    from bauv_cli.simulation import aot

    monkeypatch.delenv(aot.CORE_CPU_VARIABLE, raising=False)
    assert aot.core_cpu_level() == cpu_level(cpu_flags())
    monkeypatch.setenv(aot.CORE_CPU_VARIABLE, "baseline")
    assert aot.core_cpu_level() == "baseline"
    monkeypatch.setenv(aot.CORE_CPU_VARIABLE, "x86-64-v3")
    assert aot.core_cpu_level() == "x86-64-v3"
    monkeypatch.setenv(aot.CORE_CPU_VARIABLE, "pentium")
    said = "BAUV_CORE_CPU='pentium': not one of baseline, x86-64-v4, x86-64-v3"
    with pytest.raises(ValueError, match=said):
        aot.core_cpu_level()


def test_a_missing_or_unloadable_module_is_refused_not_raised(tmp_path):
    module = _fake_core(tmp_path)
    choice = jit.load_core(tmp_path)  # the sha256 agrees, the bytes are no extension module
    assert choice.module is None and choice.shipped and "does not load" in choice.reason
    module.unlink()
    assert "missing" in jit.load_core(tmp_path).reason


# -- the arguments a core takes ---------------------------------------------------------------


def test_the_argument_check_takes_exactly_the_built_types():
    accepts = jit.argument_check("a:float64:1:r;a:float64:2:w;s;t2:a:int64:1:w")
    plant = np.zeros(4)
    plant.flags.writeable = False  # read-only where the core only reads
    good = (plant, np.zeros((2, 3)), 1.5, (np.zeros(2, np.int64), np.zeros(3, np.int64)))
    assert accepts(good)
    read_only = np.zeros((2, 3))
    read_only.flags.writeable = False
    for index, bad in [
        (0, np.zeros(4, np.float32)),  # another dtype
        (0, np.zeros((4, 1))),  # another number of dimensions
        (0, np.zeros(8)[::2]),  # a strided view
        (1, read_only),  # read-only where the kernel writes
        (1, [[0.0] * 3] * 2),  # not an array
        (3, (np.zeros(2, np.int64),)),  # a tuple of another length
        (3, (np.zeros(2, np.int64), np.zeros(3))),  # a tuple member of another dtype
    ]:
        call = list(good)
        call[index] = bad
        assert not accepts(tuple(call)), (index, bad)
    assert not accepts(good[:3])  # another number of arguments


def test_a_deferred_kernel_sends_other_arguments_to_numba():
    def doubled(values, out):
        for i in range(values.shape[0]):
            out[i] = 2.0 * values[i]

    kernel = jit.DeferredKernel(doubled, dict(jit.KERNEL_OPTIONS, cache=False))
    calls = []

    def core_function(values, out):  # stands for the core's function
        calls.append(values)
        out[:] = -1.0

    kernel.target = core_function
    kernel.accepts = jit.argument_check("a:float64:1:r;a:float64:1:w")
    out = np.zeros(3)
    kernel(np.arange(3.0), out)
    assert len(calls) == 1 and out.tolist() == [-1.0, -1.0, -1.0]
    kernel(np.arange(6.0)[::2], out)  # strided: numba compiles for it
    assert len(calls) == 1 and out.tolist() == [0.0, 4.0, 8.0]


def test_a_kernel_modules_global_is_its_dispatcher_once_numba_made_them():
    from bauv_cli.dynamics import kernels

    made = jit.dispatcher(kernels.slice_sums_kernel)  # numba's, for this process (no core here)
    assert jit.dispatcher(made) is made
    # the kernel module's own global, which numba reads when it compiles a caller, is it too
    assert kernels.__dict__["slice_sums_kernel"] is made


def test_a_shipped_core_that_cannot_be_used_is_said_once_and_numba_runs(monkeypatch, capsys):
    from bauv_cli.cli import common

    refused = jit.CoreChoice(None, "it was built for numpy 1.0.0, this is 2.x", shipped=True)
    monkeypatch.setattr(jit, "_CHOICE", [refused])
    monkeypatch.setattr(common.notice_console, "quiet", False)
    common.repair_kernel_cache()
    said = capsys.readouterr().err
    assert "ahead-of-time core shipped with bauv cannot be used here (it was built for numpy 1.0.0" in said
    assert "numba runs them" in said
    # `bauv warm` repairs once and says it once (it asked twice before)
    from bauv_cli.simulation import warm

    repairs = []
    repair = common.repair_kernel_cache
    monkeypatch.setattr(common, "repair_kernel_cache", lambda: (repairs.append(1), repair())[1])
    monkeypatch.setattr(warm, "warm_kernels", lambda model: 0.0)  # the runs themselves: not here
    assert call_bauv(["warm"]) == 0
    assert len(repairs) == 1
    assert capsys.readouterr().err.count("ahead-of-time core shipped with bauv cannot be used") == 1
    monkeypatch.setattr(jit, "_CHOICE", [jit.CoreChoice(None, "the package has no ahead-of-time core")])
    common.repair_kernel_cache()
    assert "ahead-of-time" not in capsys.readouterr().err  # no core shipped: nothing to say


def test_with_a_core_no_run_says_it_compiles(monkeypatch, capsys):
    from bauv_cli.cli import common

    monkeypatch.setattr(jit, "_CHOICE", [jit.CoreChoice(object(), None, shipped=True)])
    monkeypatch.setattr(common.notice_console, "quiet", False)
    monkeypatch.setenv("NUMBA_CACHE_DIR", "/nonexistent/empty-cache")  # numba's cache would be empty
    for run in ("swim", "captive", "all"):
        common.compile_notice(run)
    assert capsys.readouterr().err == ""


def test_looking_at_a_deferred_kernel_makes_no_dispatcher():
    import inspect

    def noop(values):
        return values.shape[0]

    kernel = jit.DeferredKernel(noop, dict(jit.KERNEL_OPTIONS))
    assert not hasattr(kernel, "__wrapped__")
    assert inspect.unwrap(kernel) is kernel
    assert kernel.made is None  # nothing was made for it
    assert kernel.py_func is noop and kernel.__name__ == "noop"


REJECTED = """
import sys
from pathlib import Path
import numpy as np
import bauv_cli.dynamics.jit as jit
choice = jit.load_core(Path({core!r}))
jit._CHOICE.append(choice)
from bauv_cli.config.loading import load_vehicle
from bauv_cli.dynamics import plant as plant_module
from bauv_cli.dynamics.plant import build_plant, vehicle_derivatives
model = build_plant(load_vehicle(None))
eta, nu = np.array([0, 0, 0.03, 0, 0.01, 0.2]), np.array([0.4, 0.01, 0, 0, 0, 0.05])
tau = np.arange(12.0)[::2] * 0.01  # strided: the core was not built for it
strided = vehicle_derivatives(model, eta, nu, tau)
whole = vehicle_derivatives(model, eta, nu, np.ascontiguousarray(tau))  # the core
from bauv_cli.simulation import compiled, kernels  # imported after numba compiled for the call
from bauv_cli.dynamics.borrow import borrowed
print(np.array_equal(strided, whole), isinstance(compiled.advance_kernel, jit.DeferredKernel),
      isinstance(kernels.vehicle_rates_inlined, jit.DeferredKernel),
      isinstance(plant_module.vehicle_rates_kernel, jit.DeferredKernel), kernels.borrowed is borrowed)
"""


@pytest.mark.slow
def test_a_call_the_core_was_not_built_for_goes_to_numba_and_leaves_the_core_in_place(core):
    done = _python(REJECTED.format(core=str(core)), ROOT)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["True", "True", "True", "True", "True"]


def test_a_manifest_whose_argument_types_cannot_be_read_refuses_the_core(tmp_path):
    _fake_core(tmp_path, **{"arguments.advance_kernel": "a:float32:1:r;s"})
    choice = jit.load_core(tmp_path)
    assert choice.module is None and "argument types are malformed" in choice.reason
    _fake_core(tmp_path, **{"arguments.advance_kernel": "a:float64:1:x"})
    assert "malformed" in jit.load_core(tmp_path).reason
    _fake_core(tmp_path, **{"arguments.advance_kernel": "q"})
    assert "malformed" in jit.load_core(tmp_path).reason


def test_an_earlier_builds_core_is_removed_before_a_build(tmp_path):
    from bauv_cli.simulation.aot import remove_compiled_core

    module = _fake_core(tmp_path)
    kept = tmp_path / "kernels.py"
    kept.write_text("")
    removed = remove_compiled_core(tmp_path)
    assert sorted(path.name for path in removed) == sorted([module.name, jit.CORE_MANIFEST])
    assert not module.exists() and not (tmp_path / jit.CORE_MANIFEST).exists() and kept.exists()


def test_a_deferred_kernel_pickles_by_name():
    import pickle

    kernel = next(k for k in jit._REGISTRY if k.__module__ == "bauv_cli.dynamics.kernels")
    again = pickle.loads(pickle.dumps(kernel))
    assert again.py_func is kernel.py_func  # the same kernel (deferred, or numba's by now)


def test_every_call_the_core_refuses_compiles_with_the_kernel_globals_pointed(monkeypatch):
    """A second refused call compiles as the first did (borrowed views need the intrinsic)."""
    pytest.importorskip("numba")
    monkeypatch.setattr(jit, "_CHOICE", [jit.CoreChoice(object(), None, shipped=True)])
    monkeypatch.setattr(jit, "_REGISTRY", list(jit._REGISTRY))
    options = {**jit.KERNEL_OPTIONS, "cache": False}  # compiled here, never from a cache
    first = jit.njit(**options)(_first_refused)
    second = jit.njit(**options)(_second_refused)
    assert jit._numba_call(first, (np.arange(3.0),)) == 3.0
    assert jit._numba_call(second, (np.arange(4.0),)) == 6.0  # compiled after the globals went back
    assert globals()["borrowed"] is borrowed  # given back to Python's identity after each call


def _first_refused(values):
    return borrowed(values)[1] + 2.0


def _second_refused(values):
    return borrowed(values).sum()
