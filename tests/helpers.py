"""Helpers shared by the tests."""

from __future__ import annotations

from bauv_cli.config import Vehicle


def vehicle_with(base: Vehicle, **sections: dict) -> Vehicle:
    """A copy of ``base`` with fields of some sections replaced, re-validated.

    Example: ``vehicle_with(v, mass={"B": 39.24}, hydrodynamics={"hf": 0.15})``.
    """
    data = base.model_dump()
    for section, changes in sections.items():
        if isinstance(changes, dict):
            data[section] = {**data[section], **changes}
        else:
            data[section] = changes
    return Vehicle.model_validate(data)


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
