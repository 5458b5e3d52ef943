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

Local: :func:`process_pool`, a :class:`concurrent.futures.ProcessPoolExecutor` of ``jobs``
processes that die with this one (the chunks are sized so that each worker gets a few per call).
Every local pool of the suite (sweeps, the gap map, the Monte-Carlo study, the reproduction's
runs and optima) is made by :func:`process_pool`, so that a killed command leaves no worker
behind: on Linux each worker asks the kernel for SIGKILL when its parent dies
(``prctl(PR_SET_PDEATHSIG)``); elsewhere a watchdog thread in each worker ends it within
:data:`WATCHDOG_S` of its parent's death (the parent process id changes when it is
re-parented). A worker lost mid-call (killed, out of memory) makes the call raise
``BrokenProcessPool``, which the CLI reports with exit code 4 (:mod:`sptoc.errors`).

Dask: ``distributed.Client(address)`` of the optional extra ``sptoc[cluster]``, ``client.map``
then ``client.gather``: Dask schedules, retries and balances; nothing scheduler-like is written
here. An address that does not answer within :data:`CONNECT_TIMEOUT_S` is an
:class:`~sptoc.errors.InputError`; a task whose Dask workers die each time it runs
(``KilledWorker``) is a :class:`~sptoc.errors.RunAborted`.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import resource
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool, _ExecutorManagerThread

from sptoc.errors import InputError, RunAborted

#: Seconds to wait for a Dask scheduler to answer before the address is refused.
CONNECT_TIMEOUT_S = 5
#: Chunks per worker and call of a local pool (fewer: less pickling; more: better balance).
CHUNKS_PER_WORKER = 4
#: The most tasks in one chunk of a local pool: the workers stay balanced to a call's end and
#: its rows come back steadily (a 30 s sweep run is ~10 ms: 10 runs are ~0.1 s of a worker).
MAX_CHUNK = 10
#: Seconds between a watchdog's looks at its parent (platforms without PR_SET_PDEATHSIG).
WATCHDOG_S = 0.5
#: Seconds an abandoned pool waits for each killed worker and for its manager thread.
ABANDON_S = 5.0
#: prctl(2)'s option "send me this signal when my parent dies" (linux/prctl.h).
PR_SET_PDEATHSIG = 1


def _watch_parent(parent: int) -> None:
    """End this process (exit 1) within :data:`WATCHDOG_S` once its parent ``parent`` is gone
    (the parent process id changes: an orphan is re-parented)."""
    while os.getppid() == parent:
        time.sleep(WATCHDOG_S)
    os._exit(1)


def die_with_parent(parent: int, start_method: str) -> None:
    """Make this worker process end when its parent does; the initializer of every pool of
    :func:`process_pool`.

    Linux: SIGKILL from the kernel when the parent dies (``prctl(PR_SET_PDEATHSIG, SIGKILL)``
    through ctypes; the kernel sends it when the thread that started the worker ends, so a pool
    is used from the thread that made it, as every pool here is); elsewhere a daemon watchdog
    thread (:func:`_watch_parent`). A parent that died before the call ends the worker at once.
    A worker not forked ignores SIGINT (Ctrl-C reaches the whole process group; the parent
    stops its workers, :mod:`sptoc.cli.interrupt`).

    Parameters
    ----------
    parent : int
        The process id of the process that made the pool.
    start_method : str
        Its multiprocessing start method: under ``forkserver`` a worker is the server's child
        (the server ends with the process that made the pool), so the worker watches the server.
    """
    expected = os.getppid() if start_method == "forkserver" else parent
    if start_method != "fork":  # a forked worker inherits sptoc.cli.interrupt's quiet handler
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C: the parent stops the workers
    if sys.platform.startswith("linux"):
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) != 0:
            raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG) failed")
    else:
        threading.Thread(target=_watch_parent, args=(expected,), daemon=True).start()
    if os.getppid() != expected:  # the parent died before the worker got here
        os._exit(1)


class _Manager(_ExecutorManagerThread):
    """The pool's manager thread, failing a broken pool's futures without touching a cancelled
    one: Python 3.11's ``terminate_broken`` calls ``set_exception`` on every pending future, and
    on one that ``Executor.map`` cancelled meanwhile (Ctrl-C unwinding through it) that raises
    InvalidStateError, printed as a traceback of the thread. Each future is decided under its
    own lock, so a cancel cannot come between the look and the exception."""

    def terminate_broken(self, cause):
        lost = BrokenProcessPool("a worker process was terminated abruptly")
        for item in list(self.pending_work_items.values()):
            with item.future._condition:
                if not item.future.done():
                    item.future.set_exception(lost)
        self.pending_work_items.clear()
        super().terminate_broken(cause)


class Pool(ProcessPoolExecutor):
    """A :class:`~concurrent.futures.ProcessPoolExecutor` whose workers die with this process
    (:func:`die_with_parent`), whose manager thread is :class:`_Manager`, and that a with-block
    left by an exception (Ctrl-C, an error) abandons (:meth:`abandon`) instead of waiting for."""

    def _start_executor_manager_thread(self):
        super()._start_executor_manager_thread()
        self._executor_manager_thread.__class__ = _Manager  # same layout, one method changed

    def __exit__(self, exc_type, exc, tb):
        if exc_type is None:
            return super().__exit__(exc_type, exc, tb)
        self.abandon()
        return False

    def abandon(self) -> None:
        """Kill the workers and end the pool's threads now, whatever they were doing.

        A worker killed while it sent a result (Ctrl-C stops the workers at once,
        :mod:`sptoc.cli.interrupt`) leaves half a message in the result pipe; the pool's
        manager thread then waits for the rest forever, and ``shutdown(wait=True)`` (and the
        interpreter's exit, which joins that thread) with it. So: SIGKILL and reap every
        worker, then close this process's end of the result pipe's writer, so that a waiting
        read ends (EOF) and the manager thread fails what is pending and ends. Uses the
        executor's private ``_processes``, ``_result_queue`` and ``_executor_manager_thread``
        (CPython 3.9 to 3.13)."""
        workers = list((self._processes or {}).values())
        for p in workers:
            with contextlib.suppress(OSError):
                os.kill(p.pid, signal.SIGKILL)
        for p in workers:
            p.join(ABANDON_S)
        self._result_queue._writer.close()
        self.shutdown(wait=False)
        thread = self._executor_manager_thread
        if thread is not None:
            thread.join(ABANDON_S)


def process_pool(jobs: int) -> Pool:
    """A local pool of ``jobs`` worker processes that die with this process
    (:func:`die_with_parent` in each); the one constructor of every local pool of the suite.

    Parameters
    ----------
    jobs : int
        Worker processes (>= 1).

    Returns
    -------
    Pool
        Its workers start at the first task, forked where the start method is ``fork``; a
        with-block left by an exception abandons it (:meth:`Pool.abandon`).
    """
    return Pool(
        jobs,
        initializer=die_with_parent,
        initargs=(os.getpid(), multiprocessing.get_start_method()),
    )


class LocalExecutor:
    """``jobs`` local processes (``jobs == 1``: the calling process, no pool).

    ``inherits``: the pool's workers start (forked) at the first :meth:`map`, with a copy of
    what this process has built by then (the compiled loops, the parsed vehicles)."""

    def __init__(self, jobs: int = 1):
        self.workers = jobs
        self.inherits = jobs > 1 and multiprocessing.get_start_method() == "fork"
        self._pool = process_pool(jobs) if jobs > 1 else None

    def map(self, fn: Callable, tasks: Sequence) -> list:
        return list(self.imap(fn, tasks))

    def imap(self, fn: Callable, tasks: Sequence) -> Iterator:
        if self._pool is None:
            return (fn(t) for t in tasks)
        chunk = max(1, min(MAX_CHUNK, len(tasks) // (self.workers * CHUNKS_PER_WORKER)))
        return self._pool.map(fn, tasks, chunksize=chunk)

    def close(self, failed: bool = False) -> None:
        """Shut the pool down (``failed``: the caller is leaving on an exception, so the pool
        is abandoned: :meth:`Pool.abandon`)."""
        if self._pool is not None:
            if failed:
                self._pool.abandon()
            else:
                self._pool.shutdown(cancel_futures=True)


@contextlib.contextmanager
def _workers_kept() -> Iterator[None]:
    """Dask's ``KilledWorker`` (a task whose workers died each time it ran) as RunAborted."""
    from distributed import KilledWorker

    try:
        yield
    except KilledWorker as exc:
        raise RunAborted(
            f"the Dask cluster lost the workers of a task each time it ran it ({exc}); check "
            "the workers' memory and logs, then run again"
        ) from None


def _results(futures: list) -> Iterator:
    with _workers_kept():
        for future in futures:
            yield future.result()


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
        with _workers_kept():
            return self._client.gather(self._submit(fn, tasks))

    def imap(self, fn: Callable, tasks: Sequence) -> Iterator:
        return _results(self._submit(fn, tasks))  # submitted now, read as they are done

    def _submit(self, fn: Callable, tasks: Sequence) -> list:
        # pure=False: a task given twice is run twice (its rows are equal anyway, and the keys
        # stay unique without hashing every task)
        return self._client.map(fn, list(tasks), pure=False)

    def close(self, failed: bool = False) -> None:
        """Close the client (the cluster's workers are the cluster's to stop)."""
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
    except BaseException:
        ex.close(failed=True)
        raise
    ex.close()


__all__ = [
    "CONNECT_TIMEOUT_S",
    "DaskExecutor",
    "LocalExecutor",
    "Pool",
    "die_with_parent",
    "open_executor",
    "peak_rss_mb",
    "process_pool",
]
