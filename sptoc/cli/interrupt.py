"""Ctrl-C and temporary files of one command: exit 130 with one line, nothing left behind.

:func:`guarded` wraps a command's run:

- every temporary file or folder of the command, in this process and in its worker processes,
  goes into one folder of its own (``tempfile.tempdir`` and ``TMPDIR`` point there), removed when
  the command ends, however it ends; so a worker killed mid-way leaves no folder behind;
- the first SIGINT raises KeyboardInterrupt in this process (the command unwinds: its outputs
  are written atomically, :mod:`sptoc.cli.outputs`), and stops the worker processes: they end at
  once and quietly (no traceback from each of them); further SIGINTs during the unwinding are
  ignored. The CLI turns the KeyboardInterrupt into one line and exit code 130.

Worker processes started with ``fork`` (Linux's default) inherit the handler; the workers of a
pool started otherwise ignore SIGINT (:func:`sptoc.executor.process_pool`'s initializer), the
main process stops them. A pool the interrupt unwinds through is abandoned, not waited for
(:meth:`sptoc.executor.Pool.abandon`: a worker stopped while it sent a result would hang it).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import sys
import tempfile
import threading
from collections.abc import Iterator


def _stop_workers() -> None:
    mp = sys.modules.get("multiprocessing")
    if mp is not None:
        for child in mp.active_children():
            child.terminate()


@contextlib.contextmanager
def guarded() -> Iterator[None]:
    main_pid = os.getpid()
    state = {"interrupted": False}

    def on_sigint(signum, frame):
        if os.getpid() != main_pid:  # a forked worker: end now, quietly; the main process reports
            os._exit(130)
        if state["interrupted"]:
            return
        state["interrupted"] = True
        _stop_workers()
        raise KeyboardInterrupt

    root = tempfile.mkdtemp(prefix="sptoc-run-")
    saved = (tempfile.tempdir, os.environ.get("TMPDIR"), signal.getsignal(signal.SIGINT))
    tempfile.tempdir, os.environ["TMPDIR"] = root, root
    in_main_thread = threading.current_thread() is threading.main_thread()
    try:
        if in_main_thread:
            signal.signal(signal.SIGINT, on_sigint)
        yield
    finally:
        tempfile.tempdir = saved[0]
        if saved[1] is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved[1]
        shutil.rmtree(root, ignore_errors=True)
        if in_main_thread:
            signal.signal(signal.SIGINT, saved[2])


__all__ = ["guarded"]
