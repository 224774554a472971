"""Generated input files against the CLI (issue 8): exit 0, 1 or 2, never a traceback.

Each example mutates a valid vehicle, scenario or mission file (a leaf replaced by a random
value: numbers, NaN, huge, strings with markup or unicode, nested lists, nulls; keys deleted
or added), writes it as YAML and runs ``bauv validate`` and the matching run command in
process. Properties: the exit code is 0 or 2 (1 only for a run that started), no exception
escapes, exit 2 writes no result file, and no result file contains a NaN.
"""

from __future__ import annotations

import copy
import json
import math
import shutil
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bauv_cli.config.loading import builtin_missions, builtin_scenarios, builtin_vehicle_path
from tests.helpers import call_bauv

BASES = {
    "vehicle": yaml.safe_load(builtin_vehicle_path().read_text()),
    "scenario": {
        **yaml.safe_load(builtin_scenarios()["sideways"].read_text()),
        "simulation": {"duration": 0.2},
    },
    "mission": {
        **yaml.safe_load(builtin_missions()["square"].read_text()),
        "simulation": {"max_time": 0.4, "coast_time": 0.1},
    },
}

leaves = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["[/bold]", "[red]x[/red]", "\x1b[31m", "off", "full", "sideways", "NaN", "1e9", "é∂☃"]),
    st.lists(st.floats(-1e3, 1e3), max_size=4),
    st.recursive(st.integers(0, 3), lambda inner: st.lists(inner, max_size=3), max_leaves=6),
)  # fmt: skip


def _paths(node, prefix=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield (*prefix, key)
            yield from _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for index, value in enumerate(node):
            yield (*prefix, index)
            yield from _paths(value, (*prefix, index))


@st.composite
def mutated(draw):
    kind = draw(st.sampled_from(sorted(BASES)))
    data = copy.deepcopy(BASES[kind])
    for _ in range(draw(st.integers(1, 3))):
        paths = list(_paths(data))
        path = draw(st.sampled_from(paths))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["replace", "replace", "delete", "add"]))
        if action == "delete" and isinstance(parent, dict):
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(st.text(min_size=1, max_size=8))] = draw(leaves)
        else:
            parent[path[-1]] = draw(leaves)
    return kind, data


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutated())
@pytest.mark.slow  # quick loop (-m 'not slow') under 2 min: a subprocess-heavy test
def test_generated_files_never_crash_the_cli(tmp_path, monkeypatch, capsys, example):
    kind, data = example
    monkeypatch.chdir(tmp_path)
    path = Path("case.yaml")
    try:
        path.write_text(yaml.safe_dump(data, allow_unicode=True))
    except yaml.YAMLError:
        return
    code = call_bauv(["validate", str(path)])
    checked = capsys.readouterr()
    assert code in (0, 2) and "Traceback" not in checked.err
    out = Path(f"out-{kind}")
    shutil.rmtree(out, ignore_errors=True)  # hypothesis reuses tmp_path between examples
    run = {
        "vehicle": ["coeffs", "--vehicle", str(path), "--out", str(out)],
        "scenario": ["openloop", str(path), "--out", str(out)],
        "mission": ["mission", str(path), "--out", str(out)],
    }[kind]
    code = call_bauv(run)
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    assert code in (0, 1, 2), captured.err
    if code == 2:
        assert not out.exists() or not any(out.iterdir()), captured.err
        assert len(captured.err.strip().splitlines()) == 1, captured.err
    for result in out.glob("*") if out.exists() else ():
        text = result.read_text(encoding="utf-8")
        if result.suffix == ".json":
            json.loads(text, parse_constant=lambda name: math.nan / 0)  # refuses NaN/inf
        else:  # numbers only: no field may be a non-finite value (user text may say "NaN")
            fields = {field.strip().lower() for line in text.splitlines() for field in line.split(",")}
            assert not fields & {"nan", "inf", "-inf", "infinity", "-infinity"}, result
    if out.exists():
        for item in out.iterdir():
            item.unlink()
        out.rmdir()
