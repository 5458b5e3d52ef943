"""Run many independent tasks: a pure function over small specs, on a local pool or on Dask.

The contract (the sweeps of :mod:`sptoc.sweep` use it; any study of many cells can):

- a **task** is a small picklable value (a frozen dataclass: a scenario and what to vary), and
  the work is a **pure function** ``fn(task) -> row`` defined at module level (so that it pickles
  by name), whose row is small (numbers and short strings: no trajectories unless asked for).
  The same task gives the same row on any worker: no global state, no clock, no random numbers
  drawn inside (draw them when the tasks are made);
- an **executor** maps ``fn`` over a list of tasks and returns the rows in the tasks' order::

      from sptoc.executor import open_executor

      with open_executor(jobs=2) as ex:              # local process pool (jobs=1: this process)
          rows = ex.map(fn, tasks)
      with open_executor(scheduler="tcp://host:8786") as ex:   # an existing Dask cluster
          rows = ex.map(fn, tasks)

  ``map`` may be called many times on one executor: the workers and what they have cached
  stay. ``imap`` is ``map`` as an iterator: its tasks are handed out at once and the rows come
  back in order as they are done, so a caller can hand out the next tasks before it reads (a
  sweep hands out its next batch, then writes the current one's rows while the workers go
  on). A worker keeps the compiled
  closed loop of each program structure it met (:func:`sptoc.fastpath.compiled`'s process
  cache), so a sweep builds once per structure per worker, not once per run.

Local: :class:`concurrent.futures.ProcessPoolExecutor` with ``jobs`` processes (the chunks are
sized so that each worker gets a few per call). Dask: ``distributed.Client(address)`` of the
optional extra ``sptoc[cluster]``, ``client.map`` then ``client.gather``: Dask schedules, retries
and balances; nothing scheduler-like is written here. An address that does not answer within
:data:`CONNECT_TIMEOUT_S` is an :class:`~sptoc.errors.InputError`.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import resource
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor

from sptoc.errors import InputError

#: Seconds to wait for a Dask scheduler to answer before the address is refused.
CONNECT_TIMEOUT_S = 5
#: Chunks per worker and call of a local pool (fewer: less pickling; more: better balance).
CHUNKS_PER_WORKER = 4
#: The most tasks in one chunk of a local pool: the workers stay balanced to a call's end and
#: its rows come back steadily (a 30 s sweep run is ~10 ms: 10 runs are ~0.1 s of a worker).
MAX_CHUNK = 10


class LocalExecutor:
    """``jobs`` local processes (``jobs == 1``: the calling process, no pool).

    ``inherits``: the pool's workers start (forked) at the first :meth:`map`, with a copy of
    what this process has built by then (the compiled loops, the parsed vehicles)."""

    def __init__(self, jobs: int = 1):
        self.workers = jobs
        self.inherits = jobs > 1 and multiprocessing.get_start_method() == "fork"
        self._pool = ProcessPoolExecutor(jobs) if jobs > 1 else None

    def map(self, fn: Callable, tasks: Sequence) -> list:
        return list(self.imap(fn, tasks))

    def imap(self, fn: Callable, tasks: Sequence) -> Iterator:
        if self._pool is None:
            return (fn(t) for t in tasks)
        chunk = max(1, min(MAX_CHUNK, len(tasks) // (self.workers * CHUNKS_PER_WORKER)))
        return self._pool.map(fn, tasks, chunksize=chunk)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)


class DaskExecutor:
    """The tasks on an existing Dask cluster (``distributed.Client(address)``)."""

    def __init__(self, address):
        try:
            from distributed import Client
        except ImportError:
            raise InputError(
                "--scheduler needs dask.distributed: pip install 'sptoc[cluster]'"
            ) from None
        try:
            self._client = Client(address, timeout=f"{CONNECT_TIMEOUT_S}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                f"--scheduler {address}: no Dask scheduler answers there ({exc}); start one "
                "('dask scheduler' and 'dask worker ADDRESS') or fix the address"
            ) from None
        self.workers = max(1, sum(self._client.nthreads().values()))
        self.inherits = False  # the cluster's workers build their own

    def map(self, fn: Callable, tasks: Sequence) -> list:
        return self._client.gather(self._submit(fn, tasks))

    def imap(self, fn: Callable, tasks: Sequence) -> Iterator:
        return (future.result() for future in self._submit(fn, tasks))

    def _submit(self, fn: Callable, tasks: Sequence) -> list:
        # pure=False: a task given twice is run twice (its rows are equal anyway, and the keys
        # stay unique without hashing every task)
        return self._client.map(fn, list(tasks), pure=False)

    def close(self) -> None:
        self._client.close()


def peak_rss_mb(workers: int | None = None) -> dict:
    """Peak resident memory (MB) of this process (``parent``) and of its largest reaped child
    process (``worker``: a local pool's workers, once it has closed), and ``total_bound`` =
    parent + ``workers`` x worker (default: the CPU count), an upper bound of the sum."""
    kib = 1024.0  # ru_maxrss is in KiB on Linux
    parent = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / kib
    worker = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / kib
    n = workers if workers is not None else os.cpu_count() or 1
    return {"parent": parent, "worker": worker, "total_bound": parent + n * worker}


@contextlib.contextmanager
def open_executor(jobs: int = 1, scheduler=None) -> Iterator[LocalExecutor | DaskExecutor]:
    """A local pool of ``jobs`` processes, or the Dask cluster at ``scheduler`` (an address or
    a ``distributed`` cluster object such as ``LocalCluster``); closed on exit.

    Parameters
    ----------
    jobs : int
        Worker processes of the local pool (1: this process).
    scheduler : str or object, optional
        A Dask scheduler's address or cluster; the local pool when None.

    Returns
    -------
    contextmanager of LocalExecutor or DaskExecutor
        Its ``map(fn, items)`` runs picklable tasks (:func:`sptoc.sweep.run_sweep`,
        :func:`sptoc.verify.gapmap.gap_map`).
    """
    ex = LocalExecutor(jobs) if scheduler is None else DaskExecutor(scheduler)
    try:
        yield ex
    finally:
        ex.close()


__all__ = [
    "CONNECT_TIMEOUT_S",
    "DaskExecutor",
    "LocalExecutor",
    "open_executor",
    "peak_rss_mb",
]
