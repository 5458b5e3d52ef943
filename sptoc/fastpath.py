"""The compiled simulation path: the closed-loop sample built once and rolled out.

:func:`run_fast` gives the reference path's :class:`~sptoc.results.Result` (path "fast") for a
run: its sample traced on symbols (:func:`sptoc.tracing.traced`, ``F(z, p[, w]) -> (z_next,
log)``), built (:func:`compiled`) and rolled out over the run's n + 1 samples
(:func:`rollout`).

Build (:func:`compiled`): the parts of F that depend on p alone (1/T~, the scheduled gains, ...)
are hoisted out (``casadi.extract_parametric``) into q = Q(p), evaluated once per run; the rest,
``G(z, q[, w])``, is the sample that is rolled out. With the JIT, G is the C program of
:func:`sptoc.jitsource.loop_source` (CasADi's generated C, patched, and a C loop calling it once
per sample), compiled with the system C compiler (:mod:`sptoc.ccompiler`; the library kept in
the disk cache of :mod:`sptoc.jitcache`) and called through ctypes once per run, or
:data:`CHUNK` samples at a time with a progress callback. Without a compiler, or if compiling
fails, the CasADi virtual machine runs the same sample (one warning per process says so): its
``mapaccum`` over CHUNK samples, called until the run has n + 1 samples, writing straight into
NumPy arrays (``Function.buffer``). The sample count is not part of the compiled code.

One build serves every run with the same program (:attr:`sptoc.tracing.Traced.key`, the sha256
of the generated C of F), kept per process. Every operation of the compiled sample is the VM's,
in its order: the logs of the two are equal to the bit (tests/test_fastpath.py, NaN and
infinities included). The measurements behind these choices are in docs/performance.md, "The
compiled closed loop".
"""

from __future__ import annotations

import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sptoc.jitcache import library
from sptoc.jitsource import Loop, loop_source
from sptoc.results import ROWS, Result
from sptoc.runsetup import Setup, build
from sptoc.scenarios import Scenario
from sptoc.tracing import Traced, traced

#: Samples per call of the VM's rollout, and of the JIT's with a progress callback (the last
#: chunk of a run is cut to length).
CHUNK = 1000


@dataclass(frozen=True)
class Compiled:
    """The rollout of one sample program, shared by every run with the same ``Traced.key``."""

    hoist: object  # casadi.Function p -> q, the parameter-only parts of the sample
    sample: object  # casadi.Function (z, q) -> (z_next, log), SX: the sample rolled out
    #: the JIT's :class:`sptoc.jitsource.Loop` (compiled C), or for the CasADi VM the
    #: sample's mapaccum, (z0, q over CHUNK samples) -> (Z, LOG)
    roll: object
    jit: bool  # compiled C (True) or the CasADi VM (False)
    build_s: float  # time to build it (hoisting, the C compilation or mapaccum)


#: (program key, jit) -> its build, in this process
_CACHE: dict[tuple[str, bool], Compiled] = {}
#: the JIT failures already warned about in this process
_WARNED: set[str] = set()


def compiled(tr: Traced, jit: bool = True, fresh: bool = False) -> Compiled:
    """The rollout of a traced sample: from this process's builds, or built (and compiled) now.

    Parameters
    ----------
    tr : Traced
        The run's traced sample; its ``key`` names the build.
    jit : bool
        Compile the rollout with the system C compiler; when that fails (no compiler, an
        error), warn once per process and run the CasADi VM. False: the VM, no compilation.
    fresh : bool
        Build it again even if it is kept, in this process or on disk (``sptoc bench`` times
        the build).

    Returns
    -------
    Compiled
        The hoisting Q, the sample G and its rollout; ``jit`` says which one was built.
    """
    import casadi as ca

    hit = None if fresh else _CACHE.get((tr.key, jit))
    if hit is not None:
        return hit
    start = time.perf_counter()
    z, p = ca.SX.sym("z", tr.z0.size), ca.SX.sym("p", tr.p.size)
    w = [ca.SX.sym("w", tr.step.size1_in(2))] if tr.step.n_in() == 3 else []
    (z1, log), qs, q_of_p = ca.extract_parametric(
        ca.cse(list(tr.step(z, p, *w))), p, {"extract_trivial": True}
    )
    q = ca.vertcat(*qs)
    hoist = ca.Function("sptoc_hoist", [p], [ca.vertcat(*q_of_p)])
    sample_q = ca.Function("sptoc_sample_q", [z, q, *w], [z1, log])
    roll = None
    if jit:
        try:
            with tempfile.TemporaryDirectory(prefix="sptoc-jit-") as tmp:
                lib = library(loop_source(sample_q), Path(tmp), disk=not fresh)
                roll = Loop.load(lib, sample_q)
        except (OSError, RuntimeError) as exc:
            message = f"sptoc fast path: JIT compilation failed ({exc}); running the CasADi VM"
            if message not in _WARNED:  # one warning per process, not one per program
                _WARNED.add(message)
                warnings.warn(message, RuntimeWarning, stacklevel=2)
    used_jit = roll is not None
    if roll is None:
        roll = sample_q.mapaccum("sptoc_roll", CHUNK, [0], [0])
    out = Compiled(hoist, sample_q, roll, used_jit, time.perf_counter() - start)
    _CACHE[(tr.key, jit)] = out
    return out


def rollout(tr: Traced, fn: Compiled, n1: int, progress=None) -> np.ndarray:
    """Roll a traced sample out over a run.

    Parameters
    ----------
    tr : Traced
        The run's sample, parameters, initial state and noise.
    fn : Compiled
        The build of ``tr``'s program (:func:`compiled`).
    n1 : int
        The samples to roll out (the run's n + 1).
    progress : callable, optional
        Called with the fraction done (0, 1] after every :data:`CHUNK` samples. The JIT
        without it rolls the run out in one call; the VM always goes CHUNK samples at a time.

    Returns
    -------
    numpy.ndarray
        The log of samples 0 ... n1 - 1, shape (n1, rows): (psi, r, delta, u, psi_d) and the
        controller's signals (:data:`sptoc.results.ROWS`).

    Raises
    ------
    RuntimeError
        When the run's sizes (z, q, w) are not those the loop was compiled for, or the
        compiled sample fails (neither happens but by a bug).
    """
    q = np.asarray(fn.hoist(tr.p), dtype=float).ravel()
    if fn.jit:
        return _roll_jit(tr, fn.roll, q, n1, progress)
    qb = np.ascontiguousarray(np.broadcast_to(q, (CHUNK, q.size)))
    zin = tr.z0.copy()
    Z = np.empty((CHUNK, zin.size))
    chunks = -(-n1 // CHUNK)
    logs = np.empty((chunks * CHUNK, fn.roll.size1_out(1)))
    # casadi is column-major: a (CHUNK, rows) C-order array is the (rows x CHUNK) output.
    buf, call = fn.roll.buffer()
    buf.set_arg(0, memoryview(zin))
    buf.set_arg(1, memoryview(qb))
    buf.set_res(0, memoryview(Z))
    if tr.noise is not None:  # the noise of each chunk's samples, zero past the run's end
        W = np.zeros((chunks * CHUNK, tr.noise.shape[1]))
        W[:n1] = tr.noise[:n1]
    for c in range(chunks):
        if tr.noise is not None:
            buf.set_arg(2, memoryview(W[c * CHUNK : (c + 1) * CHUNK]))
        buf.set_res(1, memoryview(logs[c * CHUNK : (c + 1) * CHUNK]))
        call()
        zin[:] = Z[-1]
        if progress is not None:
            progress(min(1.0, (c + 1) * CHUNK / n1))
    return logs[:n1]


def _roll_jit(tr: Traced, loop: Loop, q: np.ndarray, n1: int, progress) -> np.ndarray:
    """:func:`rollout` on the compiled :data:`sptoc.jitsource.LOOP`: the log written as
    (rows, n1), returned as its transposed view."""
    z = np.array(tr.z0, dtype=float)
    q = np.ascontiguousarray(q, dtype=float)
    noise = None if tr.noise is None else np.ascontiguousarray(tr.noise[:n1], dtype=float)
    # the C reads and writes these arrays by the program's sizes: a mismatch is a bug, and is
    # stopped here, not read past an array's end
    sizes = (z.size, q.size, 0 if noise is None else noise.shape[1])
    if sizes != (loop.states, loop.params, loop.noise) or (noise is not None and len(noise) < n1):
        want = (loop.states, loop.params, loop.noise)
        raise RuntimeError(f"a run of {n1} samples: (z, q, w) sizes {sizes}, compiled {want}")
    logs = np.empty((loop.rows, n1))
    step = n1 if progress is None else CHUNK
    for k in range(0, n1, step):
        m = min(step, n1 - k)
        w = 0 if noise is None else noise.ctypes.data + noise.strides[0] * k
        done = loop.fn(q.ctypes.data, w, z.ctypes.data, logs.ctypes.data + 8 * k, n1, m)
        if done != m:
            raise RuntimeError(f"the compiled sample failed at sample {k + done}")
        if progress is not None:
            progress((k + m) / n1)
    return logs.T


def run_fast(su: Setup, progress=None, jit: bool = True) -> Result:
    """Run a Setup on the compiled path.

    Parameters
    ----------
    su : Setup
        The run (:func:`sptoc.runsetup.build`).
    progress : callable, optional
        Called with the fraction of the run done (see :func:`rollout`).
    jit : bool
        Compile the rollout (see :func:`compiled`); False runs the CasADi VM.

    Returns
    -------
    Result
        The reference path's Result of the same run, ``path="fast"``.

    Raises
    ------
    InputError
        When the run's controller cannot be traced (:func:`sptoc.tracing.trace`).
    """
    start = time.perf_counter()
    tr = traced(su)
    log = np.ascontiguousarray(rollout(tr, compiled(tr, jit), su.n + 1, progress).T)
    rows = dict(zip(ROWS, log, strict=False))
    signals = {name: log[len(ROWS) + i] for i, name in enumerate(su.controller.signal_names)}
    return Result.from_setup(su, rows, signals, "fast", time.perf_counter() - start)


def simulate_fast(scenario: Scenario, progress=None, jit: bool = True) -> Result:
    """Run one scenario on the compiled path (see :func:`sptoc.simulation.simulate`).

    Parameters
    ----------
    scenario : Scenario
        The run; checked by :func:`sptoc.runsetup.build`.
    progress : callable, optional
        Called with the fraction of the run done (see :func:`rollout`).
    jit : bool
        Compile the rollout with the system C compiler (the CasADi VM, with a warning, when
        that fails); False runs the VM directly (no compilation).

    Returns
    -------
    Result
        As :func:`run_fast`.

    Raises
    ------
    InputError
        When the scenario is not valid or its controller cannot be traced.
    """
    return run_fast(build(scenario), progress, jit)
