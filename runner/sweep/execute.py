"""Running a sweep's points on Dask: a LocalCluster of worker processes, or a running cluster.

The client keeps at most one point per worker thread in flight, so a point's time on the clock
starts when a thread takes it: ``distributed.wait`` returns when the first of them finishes or
when the oldest reaches the sweep's timeout. A point past its timeout is recorded as such, its
future cancelled and, where the cluster has nannies (a LocalCluster, ``dask worker``), the
worker running it restarted, since a running task cannot be stopped from outside its process.
Each point's scenario is built on the client just before it is sent (runner.sweep.points), so a
value it refuses costs no worker time and the building overlaps the workers' runs.
"""
from __future__ import annotations

import contextlib
import importlib
import logging
import time
from dataclasses import dataclass
from typing import Any, Callable, Iterator

from distributed import Client, Future, LocalCluster, get_worker, wait

from components.documents.errors import ScenarioError
from runner.run import simulate
from runner.sweep.points import Point
from runner.sweep.shipping import Shipment, packed, unpacked

Row = dict[str, Any]
RESTART_TIMEOUT_S = 60.0


@contextlib.contextmanager
def dask_client(scheduler: str | None, workers: int) -> Iterator[Client]:
    """A client of the cluster at ``scheduler``, or of a LocalCluster of ``workers`` single-
    threaded worker processes (closed on the way out)."""
    if scheduler is not None:
        with Client(scheduler) as client:
            yield client
        return
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      dashboard_address=":0", silence_logs=logging.ERROR) as cluster, \
            Client(cluster) as client:
        yield client


def run_point(shipment: Shipment, metrics: tuple[str, ...]) -> Row:
    """Run one point's scenario (on a worker): its metrics, status, error, wall time, worker."""
    started = time.perf_counter()
    result = simulate(unpacked(shipment), progress=False)
    passed = result.ok and result.checks_ok
    failed = [check.name for check in result.checks if check.failed]
    error = result.error if not result.ok else (
        f"bounds broken or not measured: {', '.join(failed)}" if failed else "")
    return {**{name: result.metrics.get(name) for name in metrics},
            "status": "ok" if passed else "failed", "error": error,
            "wall_time_s": time.perf_counter() - started, "worker": _worker_name()}


def _worker_name() -> str:
    try:
        return get_worker().address
    except ValueError:  # not inside a Dask worker
        return "client"


@dataclass
class _InFlight:
    point: Point
    sent: float


def run_points(client: Client, points: list[Point], build: Callable[[Point], Any],
               metrics: tuple[str, ...], timeout: float,
               record: Callable[[Point, Row], None]) -> None:
    """Run every point, handing each its row (``record``) as it finishes, times out or is
    refused by its scenario (``build`` raising ScenarioError)."""
    _warm(client)
    slots = max(1, sum(client.nthreads().values()))
    waiting = iter(points)
    flying: dict[Future, _InFlight] = {}
    try:
        while _refill(client, waiting, flying, slots, build, metrics, record) or flying:
            for future in _first_done(flying, timeout):
                record(flying.pop(future).point, _outcome(future))
            _expire(client, flying, timeout, record)
    finally:
        client.cancel(list(flying))


def _refill(client: Client, waiting: Iterator[Point], flying: dict[Future, _InFlight],
            slots: int, build: Callable[[Point], Any], metrics: tuple[str, ...],
            record: Callable[[Point, Row], None]) -> bool:
    """Send points until every slot has one; False when none is left to send or run."""
    while len(flying) < slots:
        point = next(waiting, None)
        if point is None:
            return bool(flying)
        try:
            shipment = packed(build(point))
        except ScenarioError as refused:
            record(point, {"status": "invalid", "error": str(refused), "worker": "client"})
            continue
        future = client.submit(run_point, shipment, metrics, pure=False,
                               key=f"triflap-point-{point.index}-{point.key}")
        flying[future] = _InFlight(point, time.monotonic())
    return True


def _first_done(flying: dict[Future, _InFlight], timeout: float) -> set[Future]:
    """The futures done when the first finishes, or none when the oldest reaches its timeout."""
    oldest = min(entry.sent for entry in flying.values())
    try:
        done, _ = wait(list(flying), timeout=max(0.0, oldest + timeout - time.monotonic()),
                       return_when="FIRST_COMPLETED")
    except TimeoutError:
        return set()
    return done


def _outcome(future: Future) -> Row:
    """The row of a finished future; a task that raised is a failed point with its error."""
    if future.status == "finished":
        return future.result()
    error = future.exception()
    return {"status": "failed", "error": f"{type(error).__name__}: {error}", "worker": ""}


def _expire(client: Client, flying: dict[Future, _InFlight], timeout: float,
            record: Callable[[Point, Row], None]) -> None:
    """Record the points past their timeout, cancel them and restart their workers."""
    now = time.monotonic()
    late = [future for future, entry in flying.items() if now - entry.sent >= timeout]
    if not late:
        return
    running = {key: worker for worker, keys in client.processing().items() for key in keys}
    for future in late:
        worker = running.get(future.key, "")
        record(flying.pop(future).point,
               {"status": "timeout", "error": f"no result within the timeout of {timeout:g} s",
                "wall_time_s": timeout, "worker": worker})
    client.cancel(late)
    hung = sorted({running[f.key] for f in late if f.key in running})
    if hung:
        with contextlib.suppress(Exception):  # a worker without a nanny keeps its task
            client.restart_workers(hung, timeout=RESTART_TIMEOUT_S)
            _warm(client)


def _warm(client: Client) -> None:
    """Import the run machinery on every worker, so no point's clock counts the imports."""
    client.run(importlib.import_module, __name__)
