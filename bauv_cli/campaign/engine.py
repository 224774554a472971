"""The Dask driver of a campaign: an embedded LocalCluster, or an existing cluster by address.

:func:`run_on_dask` submits one task per run (:func:`~bauv_cli.campaign.runner.run_case`), at
most a few per worker thread at a time, and hands each row to ``on_row`` as its run finishes,
so the caller can store it at once. The base vehicle and plan travel to the cluster once, as
the result of a task (a worker that dies with them gets them recomputed), and each worker
builds the base plant once. A :class:`WarmPlugin` loads (or compiles) the numba cache on every
worker when it joins, so that the first runs are not slow.

Faults: a run that raises is already a ``failed`` row (the runner catches it); a worker that
dies has its runs moved to another worker by the scheduler, and a run that kills every worker
it is given (Dask's ``allowed-failures``) comes back as a ``failed`` row with the reason. A
KeyboardInterrupt (SIGINT, SIGTERM) cancels the runs in flight and propagates: the rows
handed over so far are whole.
"""

from __future__ import annotations

import itertools
import logging
import uuid
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from typing import Any

from distributed import Client, Future, LocalCluster, as_completed
from distributed.diagnostics.plugin import WorkerPlugin

from bauv_cli.campaign.design import Overrides
from bauv_cli.campaign.runner import BaseCase, failed_row, run_case
from bauv_cli.config.errors import InputError
from bauv_cli.config.schema import Vehicle

#: Runs in flight per worker thread (enough to keep every worker busy between two replies).
IN_FLIGHT_PER_THREAD = 2
#: Seconds to wait for an existing scheduler to answer.
CONNECT_TIMEOUT = 20.0


class WarmPlugin(WorkerPlugin):
    """Loads the compiled simulation core on a worker as it starts (``bauv warm`` there)."""

    name = "bauv-warm"

    def __init__(self, vehicle: Vehicle) -> None:
        self.vehicle = vehicle

    def setup(self, worker: Any) -> None:
        """Run every kernel once; a failure here only makes the first run slower."""
        from bauv_cli.simulation.warm import warm_kernels

        try:
            warm_kernels(self.vehicle)
        except Exception:  # pragma: no cover - the runs will report any real problem
            logging.getLogger(__name__).warning("bauv: warming the kernels failed", exc_info=True)


@contextmanager
def local_client(workers: int) -> Iterator[Client]:
    """An embedded LocalCluster of ``workers`` processes, one thread each, and its client."""
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
        silence_logs=logging.CRITICAL,
    )  # fmt: skip
    try:
        client = Client(cluster)
        try:
            yield client
        finally:
            client.close()
    finally:
        cluster.close()


@contextmanager
def remote_client(address: str) -> Iterator[Client]:
    """A client of the existing Dask scheduler at ``address`` (raises :class:`InputError`)."""
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise InputError(
            None, "--scheduler", f"cannot reach a Dask scheduler at {address!r} ({exc})"
        ) from None
    try:
        yield client
    finally:
        client.close()


def _identity(value: Any) -> Any:
    return value


def worker_threads(client: Client) -> int:
    """Threads of every worker of the cluster (at least 1)."""
    return max(1, sum(client.nthreads().values()))


def run_on_dask(
    client: Client,
    base: BaseCase,
    runs: Iterable[tuple[int, str, Overrides]],
    on_row: Callable[[dict[str, Any]], None],
    *,
    keep_trajectories: bool = False,
    max_in_flight: int | None = None,
) -> None:
    """Fly ``runs`` (index, key, overrides) on the cluster; ``on_row`` gets each row as it ends."""
    client.register_plugin(WarmPlugin(base.vehicle), name=WarmPlugin.name)
    token = uuid.uuid4().hex[:12]  # this submission's tasks, apart from any other client's
    shared = client.submit(_identity, base, key=f"bauv-base-{token}", pure=False)
    limit = max_in_flight or IN_FLIGHT_PER_THREAD * worker_threads(client)
    pending = iter(runs)
    in_flight: dict[str, tuple[Future, int, str, Overrides]] = {}
    queue = as_completed()

    def submit(count: int) -> None:
        for index, key, overrides in itertools.islice(pending, count):
            future = client.submit(
                run_case, shared, index, key, overrides, keep_trajectories,
                key=f"bauv-run-{key}-{token}", pure=False, retries=0,
            )  # fmt: skip
            in_flight[future.key] = (future, index, key, overrides)
            queue.add(future)

    try:
        submit(limit)
        for future in queue:
            _, index, key, overrides = in_flight.pop(future.key)
            if future.status == "finished":
                row = future.result()
            else:  # the worker died under it (every time), or the cluster cancelled it
                row = failed_row(index, key, overrides, f"worker lost: {_reason(future)}")
            future.release()
            on_row(row)
            submit(1)
    finally:
        if in_flight:
            queue.clear()
            client.cancel([entry[0] for entry in in_flight.values()], force=True)
        shared.release()


def _reason(future: Future) -> str:
    """Why a run's task did not finish (Dask's KilledWorker names the run and the worker)."""
    if future.status == "error":
        exc = future.exception()
        return f"{type(exc).__name__}: {exc}"
    return f"the task was {future.status}"
