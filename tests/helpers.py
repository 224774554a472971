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
    preexec_fn=None,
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
        preexec_fn=preexec_fn,
    )


def call_bauv(args: list[str]) -> int:
    """Run ``bauv ARGS`` in this process (for tests that patch something); its exit code.

    The in-process twin of :func:`run_bauv`: ``sys.argv`` and the SIGINT/SIGTERM handlers that
    ``main`` installs are restored afterwards.
    """
    import signal
    import sys

    from bauv_cli.cli.app import main

    saved_argv = sys.argv
    saved = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    sys.argv = ["bauv", *args]
    try:
        main()
    except SystemExit as stop:
        code = stop.code
        return code if isinstance(code, int) else (0 if code is None else 1)
    finally:
        sys.argv = saved_argv
        for sig, handler in saved.items():
            signal.signal(sig, handler)
    return 0


def stored_and_older(prepared, row: dict, folder, later):
    """The row stored by a new campaign store, and read back from a part written without ``later``.

    ``later``: the column names an older bauv did not write, or a function of the stored
    column names that picks them. Returns ``(stored, back)``: pyarrow tables of the row as
    stored today, and as a store reads it from a part (same fingerprint) written without them.
    """
    import pyarrow.parquet as pq

    from bauv_cli.io.campaign import CampaignStore, fingerprint

    store = CampaignStore(folder / "new", prepared, 1, batch_rows=1)
    store.add(row)
    store.flush()
    stored = store.stored()
    old = folder / "old"
    (old / "parts").mkdir(parents=True)
    names = later(stored.schema.names) if callable(later) else later
    table = stored.drop_columns(sorted(names))
    table = table.replace_schema_metadata({b"bauv.campaign.fingerprint": fingerprint(prepared).encode()})
    pq.write_table(table, old / "parts" / "part-000001.parquet")
    return stored, CampaignStore(old, prepared, 1, batch_rows=1).stored()
