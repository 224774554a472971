"""``bauv campaign``: many runs of a mission or scenario over parameter axes, on Dask.

Exit codes: 0 every run stored and none failed (runs that did not reach every waypoint are a
result, counted in campaign.json); 1 the campaign finished but some runs failed (their rows
say why); 2 bad input, before any run; 130 / 143 stopped by SIGINT / SIGTERM, with every
finished run stored: the same command resumes it.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from bauv_cli.cli.app import (
    INTERRUPTED,
    TERMINATED,
    Terminated,
    VehicleOption,
    _compile_notice,
    _guarded,
    _say,
    app,
    console,
    error_console,
)
from bauv_cli.config.errors import InputError

if TYPE_CHECKING:
    from bauv_cli.io.campaign import CampaignStore


def describe_campaign(path: Path) -> str:
    """What ``bauv validate`` says of a valid campaign file (every check of a run's start done)."""
    from bauv_cli.campaign.setup import prepare_campaign

    prepared = prepare_campaign(path)
    definition = prepared.campaign
    runs = len(prepared.runs())
    repeated = len(prepared.design) - runs
    axes = len(definition.axes)
    return (
        f"{definition.name}, {definition.design} design, {runs} runs"
        + (f" ({repeated} repeated draws merged)" if repeated else "")
        + f" over {axes} ax{'is' if axes == 1 else 'es'}, base {prepared.base.kind} "
        f"{prepared.base.plan.name}, vehicle {prepared.base.vehicle.name}"
    )


def print_campaign(document: dict[str, Any], examples: list[str] | None = None) -> None:
    """The summary table, one table per axis, and the first failures."""
    from bauv_cli.io.campaign import campaign_tables

    for table in campaign_tables(document):
        console.print(table)
    for example in examples or ():
        _say(f"failed: {example}")


@contextmanager
def _run_progress(total: int, label: str) -> Iterator[Callable[[bool], None]]:
    """A progress bar over runs (completed and failed counts, ETA); yields ``advance(failed)``."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(
        TextColumn("[progress.description]{task.description}"), BarColumn(), MofNCompleteColumn(),
        TextColumn("runs, {task.fields[failed]} failed"), TimeRemainingColumn(),
        console=error_console, transient=True, disable=not error_console.is_terminal,
    ) as bar:  # fmt: skip
        from bauv_cli.io.text import literal

        task = bar.add_task(literal(label), total=total, failed=0)
        failed = [0]

        def advance(was_failed: bool) -> None:
            failed[0] += was_failed
            bar.update(task, advance=1, failed=failed[0])

        yield advance


@contextmanager
def _client(scheduler: str | None, workers: int) -> Iterator[Any]:
    from bauv_cli.campaign.engine import local_client, remote_client

    logging.getLogger("distributed").setLevel(logging.ERROR)  # its shutdown chatter is not ours
    with remote_client(scheduler) if scheduler else local_client(workers) as client:
        yield client


def _fly(store: CampaignStore, todo: list, scheduler: str | None, workers: int, keep: bool) -> dict[str, Any]:
    """Run ``todo`` on the cluster, storing each row as it comes; returns the throughput."""
    from bauv_cli.campaign.engine import run_on_dask, worker_threads
    from bauv_cli.io.files import signals_held

    prepared = store.prepared
    started = time.perf_counter()
    done, simulated = [0], [0.0]
    with _client(scheduler, workers) as client:
        threads = worker_threads(client)
        where = scheduler or "a local cluster"
        _say(f"{len(todo)} runs to fly on {where} ({threads} worker thread{'s' if threads != 1 else ''})")
        ready = time.perf_counter()
        with _run_progress(len(todo), prepared.campaign.name) as advance:

            def on_row(row: dict[str, Any]) -> None:
                store.add(row)
                done[0] += 1
                simulated[0] += row.get("sim_time") or 0.0
                advance(row["status"] == "failed")

            try:
                run_on_dask(client, prepared.base, todo, on_row, keep_trajectories=keep)
            finally:
                with signals_held():
                    store.flush()
    wall = time.perf_counter() - ready
    return {
        "runs": done[0], "workers": threads, "scheduler": scheduler or "local",
        "cluster_start": ready - started, "wall_time": wall,
        "runs_per_second": done[0] / wall if wall > 0 else None,
        "sim_seconds_per_wall_second": simulated[0] / wall if wall > 0 else None,
    }  # fmt: skip


@app.command()
def campaign(
    ctx: typer.Context,
    campaign_file: Annotated[Path, typer.Argument(help="Campaign file (YAML).", metavar="CAMPAIGN.yaml")],
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            metavar="ADDRESS",
            help="Address of an existing Dask scheduler (tcp://host:8786). Default: a local cluster.",
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option("--out", help="Output directory (default: outputs/campaign/STEM).", file_okay=False),
    ] = None,
    vehicle: VehicleOption = None,
    workers: Annotated[
        int | None,
        typer.Option(
            "--workers", min=1, max=1024, help="Local cluster: worker processes (default: one per core)."
        ),
    ] = None,
    keep_trajectories: Annotated[
        bool,
        typer.Option(
            "--keep-trajectories", help="Also write every run's samples (trajectories/KEY.parquet)."
        ),
    ] = False,
    retry_failed: Annotated[
        bool, typer.Option("--retry-failed", help="Fly again the stored runs that failed.")
    ] = False,
) -> None:
    """Fly a mission or scenario over parameter axes, on Dask; resumable.

    Checks every axis path and value against the schemas before any run, then flies each run
    not yet stored in --out (one task per run; each finished run is stored at once, in
    batches under parts/), and publishes campaign.parquet (one row per run) and campaign.json
    (bauv.campaign/1: definition, counts, per-axis success rate and mean E_rel with 95 %
    intervals). Rerun the same command after a stop to resume. Exits 1 when runs failed.

    Example: bauv campaign missions/campaign-guidance.yaml

    Example: bauv campaign my.yaml --scheduler tcp://10.0.0.5:8786 --out results/c1
    """

    def action() -> None:
        from bauv_cli.campaign.setup import prepare_campaign
        from bauv_cli.io.campaign import CampaignStore, campaign_document, failed_examples
        from bauv_cli.io.files import check_output_dir

        target = check_output_dir(
            out or Path("outputs/campaign") / campaign_file.stem, inputs=(campaign_file, vehicle)
        )
        if not campaign_file.exists():
            raise InputError(campaign_file, "", "file does not exist")
        prepared = prepare_campaign(campaign_file, vehicle)
        runs = prepared.runs()
        store = CampaignStore(target, prepared, len(runs), batch_rows=min(256, max(1, len(runs) // 50)))
        stored = store.stored()
        skip = {
            key for key, status in zip(stored.column("key").to_pylist(), stored.column("status").to_pylist(),
                                       strict=True) if not (retry_failed and status == "failed")
        }  # fmt: skip
        todo = [run for run in runs if run[1] not in skip]
        _say(
            f"{prepared.campaign.name}: {len(runs)} runs, {len(runs) - len(todo)} already stored in {target}"
        )
        throughput: dict[str, Any] = (store.previous or {}).get("throughput", {"runs": 0})
        if todo:
            store.clean()
            _compile_notice()
            try:
                throughput = _fly(store, todo, scheduler, workers or os.cpu_count() or 1, keep_trajectories)
            except KeyboardInterrupt as exc:
                code = TERMINATED if isinstance(exc, Terminated) else INTERRUPTED
                word = "terminated" if code == TERMINATED else "interrupted"
                error_console.print(
                    f"{word}: the finished runs are stored in {target}; the same command resumes",
                    markup=False,
                )
                raise typer.Exit(code=code) from None
        table = store.stored()
        columns = store.decoded(table)
        document = campaign_document(store, columns, throughput)
        paths = store.publish(table, document)
        print_campaign(document, failed_examples(columns))
        _say("wrote " + ", ".join(str(p) for p in paths))
        if document["counts"]["failed"]:
            raise typer.Exit(code=1)

    _guarded(ctx, action)
