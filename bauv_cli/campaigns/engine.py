"""The Dask driver of a campaign: an embedded LocalCluster, or an existing cluster by address.

:func:`run_on_dask` submits the runs in batches of a few per task
(:func:`~bauv_cli.campaigns.runner.run_cases`), at most a few tasks per worker thread at a
time, and hands each row to ``on_row`` as its batch finishes, so the caller can store it at
once. The base vehicle and plan travel to the cluster once, as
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
import socket
import struct
import time
import uuid
from collections.abc import Callable, Iterable, Iterator
from contextlib import AbstractContextManager, contextmanager, nullcontext
from typing import Any
from urllib.parse import urlsplit

import dask.config
from dask.utils import parse_timedelta
from distributed import Client, Future, LocalCluster, as_completed
from distributed.diagnostics.plugin import WorkerPlugin

from bauv_cli.campaigns.design import Overrides
from bauv_cli.campaigns.runner import BaseCase, failed_row, run_cases
from bauv_cli.config.errors import InputError
from bauv_cli.config.schema import Vehicle

#: Tasks in flight per worker thread (enough to keep every worker busy between two replies).
IN_FLIGHT_PER_THREAD = 2
#: Most runs in one task: a task's scheduling, transfer and reply cost about as much as a
#: short run, so runs go in batches (issue 23), small enough that every worker gets work and
#: a stop loses little.
MAX_RUNS_PER_TASK = 8
#: Seconds to wait for an existing scheduler to answer when Dask's configuration has no
#: ``distributed.comm.timeouts.connect`` (it has 30 s by default; the environment variable
#: ``DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT=10s`` sets it).
CONNECT_TIMEOUT = 30.0
#: Dask settings of the embedded cluster's workers: no statistical profiler. It samples every
#: thread's stack each 10 ms for the dashboard's profile (this cluster has none), taking the GIL
#: from the run each time (the ahead-of-time core holds it through a chunk of steps); off, one
#: worker flew the 1,000-run guidance design at 554 instead of 508 simulated s per wall s.
EMBEDDED_WORKER_CONFIG = {"distributed.worker.profile.enabled": False}
#: Most message frames a Dask scheduler's first message has (its handshake has one or two).
MAX_HANDSHAKE_FRAMES = 64
#: Seconds between two messages while waiting for workers to join.
WAIT_NOTICE_SECONDS = 30.0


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
def local_client(
    workers: int, starting: Callable[[], AbstractContextManager[Any]] = nullcontext
) -> Iterator[Client]:
    """An embedded LocalCluster of ``workers`` processes, one thread each, and its client.

    The cluster starts inside ``starting()`` (the CLI holds SIGINT and SIGTERM there, so that a
    stop while it starts closes a whole cluster instead of leaving a half-built one to Dask's
    exit handler). The scheduler's HTTP server (health and metrics routes; there is no
    dashboard) listens on a free port: Dask's 8787 may be another cluster's. The workers get
    :data:`EMBEDDED_WORKER_CONFIG` (the nannies hand their configuration to the workers they
    start, and start again).
    """
    cluster = client = None
    try:
        with starting(), dask.config.set(EMBEDDED_WORKER_CONFIG):
            cluster = LocalCluster(
                n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                scheduler_kwargs={"dashboard": False}, silence_logs=logging.CRITICAL,
            )  # fmt: skip
            client = Client(cluster)
        yield client
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()


def connect_timeout() -> float:
    """Seconds to wait for a scheduler: Dask's ``distributed.comm.timeouts.connect`` if set."""
    configured = dask.config.get("distributed.comm.timeouts.connect", None)
    if configured is None:
        return CONNECT_TIMEOUT
    seconds = parse_timedelta(configured, default="seconds")
    return float(seconds) if seconds and seconds > 0 else CONNECT_TIMEOUT


def _refused(address: str, problem: str) -> InputError:
    return InputError(None, "--scheduler", f"{address!r}: {problem}")


def probe_scheduler(address: str, timeout: float) -> None:
    """Check that a ``tcp://`` address answers as Dask does, within ``timeout`` seconds.

    A Dask server speaks first: its handshake, a message of a few frames (a little-endian
    frame count, then the frames' lengths). Something else on the port (a web server waits
    for a request; one that answers first says ``HTTP/1.1 ...``) is refused here, before Dask's
    client would wait for it without end or read its text as a frame length. Other protocols
    (``tls://``, ``inproc://``, ...) are left to Dask's own timeout.

    Raises
    ------
    InputError
        Naming the address and what answered there (or that nothing did).
    """
    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme != "tcp":
        return
    try:
        host, port = parts.hostname, parts.port
    except ValueError as exc:
        raise _refused(address, f"not an address ({exc})") from None
    if not host or port is None:
        raise _refused(address, "not an address: give tcp://HOST:PORT")
    head = b""
    try:
        with socket.create_connection((host, port), timeout=timeout) as connection:
            connection.settimeout(timeout)
            head = _read_head(connection, 8)
            frames = struct.unpack("<Q", head)[0] if len(head) == 8 else 0
            if 1 <= frames <= MAX_HANDSHAKE_FRAMES:
                return
            connection.settimeout(min(timeout, 1.0))  # the rest of its first line, to name it
            head += _read_head(connection, 72)
    except TimeoutError:
        if not head:
            raise _refused(address, f"nothing answered as a Dask scheduler within {timeout:g} s") from None
    except OSError as exc:
        raise _refused(address, f"cannot connect ({exc.strerror or exc})") from None
    said = head.decode("ascii", "replace").replace("\r", "\n").split("\n")[0]
    what = f"answered {said!r}" if head else "closed the connection"
    raise _refused(address, f"not a Dask scheduler (it {what})")


def _read_head(connection: socket.socket, size: int) -> bytes:
    """The next ``size`` bytes the server sends (fewer if it closes the connection or pauses)."""
    head = b""
    while len(head) < size:
        try:
            chunk = connection.recv(size - len(head))
        except TimeoutError:
            if head:
                break
            raise
        if not chunk:
            break
        head += chunk
    return head


@contextmanager
def remote_client(address: str) -> Iterator[Client]:
    """A client of the existing Dask scheduler at ``address`` (raises :class:`InputError`)."""
    timeout = connect_timeout()
    probe_scheduler(address, timeout)
    try:
        client = Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise _refused(address, f"cannot reach a Dask scheduler within {timeout:g} s ({exc})") from None
    except Exception as exc:  # what answered is not a Dask scheduler of this version
        raise _refused(address, f"did not answer as a Dask scheduler ({type(exc).__name__})") from None
    try:
        yield client
    finally:
        client.close()


def wait_for_workers(client: Client, seconds: float, notice: Callable[[str], None]) -> int:
    """Wait up to ``seconds`` for a worker to join; returns the worker threads (0: none came).

    ``notice`` gets a line when the wait starts and every :data:`WAIT_NOTICE_SECONDS`.
    """
    threads = sum(client.nthreads().values())
    if threads:
        return threads
    deadline = time.monotonic() + seconds
    notice(f"waiting up to {seconds:g} s for workers to join the scheduler (--wait-workers)")
    while (left := deadline - time.monotonic()) > 0:
        try:
            client.wait_for_workers(1, timeout=min(left, WAIT_NOTICE_SECONDS))
        except TimeoutError:
            if deadline - time.monotonic() > 0:
                notice(f"still no worker; waiting {deadline - time.monotonic():.0f} s more")
            continue
        return sum(client.nthreads().values())
    return 0


def _identity(value: Any) -> Any:
    return value


def worker_threads(client: Client) -> int:
    """Threads of every worker of the cluster (at least 1)."""
    return max(1, sum(client.nthreads().values()))


def worker_count(client: Client) -> int:
    """Workers (processes) of the cluster now."""
    return len(client.nthreads())


def runs_per_task(count: int, threads: int) -> int:
    """Runs per task for ``count`` runs on ``threads`` worker threads.

    At most :data:`MAX_RUNS_PER_TASK`, and at least four tasks per thread, so that the work
    stays balanced to the end.
    """
    return max(1, min(MAX_RUNS_PER_TASK, count // (4 * max(1, threads))))


def run_on_dask(
    client: Client,
    base: BaseCase,
    runs: Iterable[tuple[int, str, Overrides]],
    on_row: Callable[[dict[str, Any]], None],
    *,
    keep_trajectories: bool = False,
    max_in_flight: int | None = None,
    batch: int = 1,
) -> None:
    """Fly ``runs`` (index, key, overrides) on the cluster; ``on_row`` gets each row as it ends.

    ``batch`` runs go in one task (:func:`runs_per_task`); a batch whose worker died under it
    (every time) is sent again one run per task, so that a run that kills its workers fails
    alone, with the reason.
    """
    client.register_plugin(WarmPlugin(base.vehicle), name=WarmPlugin.name)
    token = uuid.uuid4().hex[:12]  # this submission's tasks, apart from any other client's
    shared = client.submit(_identity, base, key=f"bauv-base-{token}", pure=False)
    limit = max_in_flight or IN_FLIGHT_PER_THREAD * worker_threads(client)
    pending = iter(runs)
    retry: list[tuple[int, str, Overrides]] = []  # the runs of lost batches, one task each
    in_flight: dict[str, tuple[Future, list[tuple[int, str, Overrides]]]] = {}
    queue = as_completed()

    def submit(count: int) -> None:
        for _ in range(count):
            group = [retry.pop()] if retry else list(itertools.islice(pending, max(1, batch)))
            if not group:
                return
            name = group[0][1] if len(group) == 1 else f"{group[0][1]}+{len(group) - 1}"
            future = client.submit(
                run_cases, shared, group, keep_trajectories,
                key=f"bauv-run-{name}-{token}", pure=False, retries=0,
            )  # fmt: skip
            in_flight[future.key] = (future, group)
            queue.add(future)

    try:
        submit(limit)
        for future in queue:
            _, group = in_flight.pop(future.key)
            if future.status == "finished":
                rows = future.result()
            elif len(group) > 1:  # the worker died under the batch: its runs again, one a task
                retry.extend(reversed(group))
                rows = []
            else:  # the worker died under it (every time), or the cluster cancelled it
                index, key, overrides = group[0]
                rows = [failed_row(index, key, overrides, f"worker lost: {_reason(future)}")]
            future.release()
            for row in rows:
                on_row(row)
            submit(1 if rows else len(group))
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
