"""Helpers shared by the tests."""

from __future__ import annotations

from bauv_cli.config import Vehicle
from bauv_cli.config.overrides import replaced


def vehicle_with(base: Vehicle, **sections: dict) -> Vehicle:
    """A copy of ``base`` with fields of some sections replaced, re-validated (config.overrides.replaced).

    Example: ``vehicle_with(v, mass={"B": 39.24}, hydrodynamics={"hf": 0.15})``; a section given
    as something other than a mapping replaces the whole section.
    """
    changes = {}
    for section, fields in sections.items():
        if isinstance(fields, dict):
            changes.update({f"{section}.{name}": value for name, value in fields.items()})
        else:
            changes[section] = fields
    return replaced(base, changes)


def run_bauv(
    args: list[str],
    cwd=None,
    *,
    timeout: float = 300,
    columns: int = 200,
    env: dict | None = None,
    input: str | None = None,
):
    """Run ``python -m bauv_cli ARGS`` in a subprocess; returns the CompletedProcess (text mode).

    The one CLI runner of the suite: ``COLUMNS`` is fixed so that tables do not wrap by the
    terminal of whoever runs the tests, and ``env`` adds to (never replaces) the environment.
    """
    import os
    import subprocess
    import sys

    full_env = {**os.environ, "COLUMNS": str(columns), **(env or {})}
    return subprocess.run(
        [sys.executable, "-m", "bauv_cli", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        env=full_env,
        timeout=timeout,
        input=input,
    )
