"""The compiled simulation path: the closed-loop sample as one CasADi function, rolled out.

The sample is the one the reference loop (:mod:`sptoc.reference`) runs
(:func:`sptoc.sampling.schedule` and :func:`sptoc.sampling.sample`), traced once on CasADi SX
symbols. Its state is

    z = (plant state x, controller state, psi_s0 (35), sample index k, the sensors' delay
         buffer)

and its parameters p are every number the plant and the controller hold (their float
attributes, lifted to symbols by :mod:`sptoc.lifting`: coefficients, thrust, K~, T~, gains, Ts,
a servo's rate limit and lag, ...) plus the run's schedule (k_step, k_dist, psi0, psi_target,
the disturbance) and the heading's resolution. The traced sample ``F(z, p[, w]) -> (z_next,
log)`` logs (psi, r, delta, u, psi_d, signals...) at t_k; with noisy sensors it takes the
sample's noise w (heading, yaw rate) as a third input, drawn up front
(:meth:`sptoc.runsetup.Setup.noise`) and fed to the rollout as an input sequence beside q.

Build (:func:`compiled`): the parts of F that depend on p alone (1/T~, the scheduled gains, ...)
are hoisted out (``casadi.extract_parametric``) into q = Q(p), evaluated once per run; the rest,
``G(z, q[, w])``, is the sample that is rolled out: by the JIT's C loop (below), or on the
CasADi VM by ``mapaccum`` over CHUNK samples, the chunk called until the run has n + 1 samples,
writing straight into NumPy arrays (``Function.buffer``). The sample count is not part of the
compiled code; with a progress callback it is reported per CHUNK samples.

Parameters as inputs, not baked constants: one build serves every run of the same structure (a
sweep of steps, voltages, perturbations, disturbance times). Measured on sptoc-3v on this
2-core machine (rollout steps/s, JIT / VM): all numbers baked in 3.0 M / 0.71 M; parameters as
inputs with the hoisting 2.9 M / 0.68 M; without the hoisting 1.9 M / 0.51 M (the parameters
carried in the state). The 5 % left is not worth a compilation per run (~0.4 s, 1 M steps'
worth). Many runs in one call (``map`` over runs with 2 threads) measured no faster than one
run after another (3.1 M vs 3.3 M steps/s), so there is no batched API.
The cache key is the generated C source of F itself, so two runs share a build exactly when
their sample is the same program: a number that is not lifted (a table constant, a reading's
choice) is part of the code and so of the key.

JIT: the sample G is generated as C (``casadi.CodeGenerator``), its min/max helpers written as
comparisons (:func:`inline_minmax`) and its tests for null pointers dropped
(:func:`without_null_tests`), and :data:`LOOP`, a plain C loop calling it once per sample, is
appended (:func:`loop_source`); compiled once with the system C compiler (:data:`CFLAGS`) and
called through ctypes (:class:`Loop`), once per run (CHUNK samples at a time with a progress
callback). Without a compiler, or if compiling fails, the CasADi virtual machine runs the same
sample (a warning says so). Every operation of the sample is the VM's, in its order: the logs
of the two are equal to the bit (tests/test_fastpath.py, NaN and infinities included).

Measured history of the JIT (sptoc-3v, 250 000 samples; "real": bench's REAL_RUDDER, a servo,
noise, quantisation, a 5-sample delay; instructions per sample by callgrind on the rollout;
rates in CPU seconds with the 2 cores shared, load average about 2: "rollout" the compiled
code alone, called from a C driver, "run_fast" end to end from Python):

- mapaccum compiled by ``cc -O2``: 2.0 M steps/s (ideal);
- ``-fno-semantic-interposition -fno-math-errno`` and :func:`inline_minmax`: ideal 2 150
  instructions/sample, rollout 3.3 M steps/s, run_fast 2.79 M; real 3 080, 2.23 M, 1.82 M
  (ratio 0.65);
- :data:`LOOP` instead of mapaccum (mapaccum nests 10 x 10 x 10 calls and copies the state out
  at each level, ~330 instructions/sample for the ideal program and ~580 for the real one, and
  reads q from an array repeated per sample: 568 KB per chunk for the real program, beyond the
  512 KB L2), the null tests dropped, the log written as (rows, n + 1) (no transposed copy
  in run_fast): ideal 1 820 instructions/sample, run_fast 3.77 M; real 2 560, 2.40 M;
- the sensors' unit normal draws kept per (seed, samples) (:func:`sptoc.sensors.unit_noise`,
  ~6 ms per 250 000-sample run): real run_fast 2.54 M;
- quiet comparisons in the min/max (:data:`EXACT_MINMAX`): rollout ideal 4.05 M steps/s, real
  2.76 M; run_fast 3.86 M and 2.72 M (ratio 0.70).

Measured and not kept: min/max, ``c ? a : 0`` and sign branch-free (SSE masks, or blendvpd
with -msse4.1) at every site or at the 53 sites whose outcome flips in more than 1 % of the
real run's samples: real rollout 2.72 -> 2.29-2.51 M (the compare-and-select chains cost more
than the mispredictions they save); quiet comparisons in the sample's own ``a < b``: 1-2 %
slower; -O3, -funroll-loops, -fno-plt, profile-guided (-fprofile-use): within +-3 %;
-mtune=native, -O1: 2-6 % slower; -fno-trapping-math: ideal +5 %, real +2 % on top of the
above, bit-identical on these runs, but not kept: a GCC 12 build of SLEEF was reported to
return +0 for tanf(-0) with it and -0 without (taken as a compiler bug, but one in exactly what
this path must not change; this machine's compiler is GCC 12).

Why the real rudder stays at ~0.7 of the ideal: heading noise alone costs it 0.76 with 2 more
SX instructions in the sample (servo alone 0.89, delay 0.99, quantisation 1.0, yaw-rate noise
1.0). The noisy heading's numerical derivative keeps the observer's |e| above sigma, so both
fal terms call pow every sample (the ideal run stays in the linear branch, where GCC's code
skips the pow), and the wraps' atan2 and sin take their longer paths on noisy arguments
(measured with the libm calls replaced: pow ~35 ns, atan2 ~55 ns, sin/cos ~30 ns of the real
sample's ~350 ns); the branches of the min/max and if_else flip 3.6 times a sample (0 in the
ideal run). Those are the C library's results, to be kept to the bit.

Disk cache (:func:`cache_dir`): the compiled library is kept under the sha256 of its C source,
the compiler and its flags, so a new process (every ``sptoc simulate``) loads the program an
earlier one compiled instead of compiling it again: measured on a 250 s sptoc-3v run from the
CLI, 1.33 s with two compilations of about 0.26 s each, 0.8 s from the cache. The library is
written to a temporary name and renamed into place, so processes sharing the cache never load
a half-written file; a cache that cannot be written is skipped (compiled in a temporary
directory, as without it).
"""

from __future__ import annotations

import hashlib
import os
import re
import shutil
import subprocess
import tempfile
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from string import Template

import numpy as np

from sptoc import ops as O
from sptoc.errors import InputError
from sptoc.lifting import LIFTED_TYPES, Params
from sptoc.results import ROWS, Result
from sptoc.runsetup import Setup, build
from sptoc.sampling import delay_buffer, measure, sample, schedule
from sptoc.scenarios import Scenario
from sptoc.vehicle import Vehicle

#: Samples per call of the compiled rollout (the last chunk of a run is cut to length). 1000
#: measured a little faster than 10 000 (the chunk's arrays stay in cache) and builds faster.
CHUNK = 1000
#: Flags of the JIT compilation. ``-fno-semantic-interposition`` lets the compiler inline the
#: generated helpers (casadi_fmin, casadi_sq, casadi_sign, ...) into the sample instead of
#: calling each through the library's PLT, ``-fno-math-errno`` lets it inline sqrt; neither
#: changes a bit of the result (IEEE operations stay as written; no -ffast-math, no FMA).
CFLAGS = ("-O2", "-fno-semantic-interposition", "-fno-math-errno", "-fPIC", "-shared")

#: CasADi's min/max helpers call the C library's fmin/fmax, which the compiler cannot inline
#: (their NaN rule is not that of one SSE instruction). The JIT replaces their bodies with the
#: same functions written as comparisons, bit for bit those of the C library (glibc, as its VM
#: calls them): the other argument when one is NaN, the second when the two compare equal
#: (fmin(+0, -0) = -0). A direct call compiled by GCC may swap the arguments (it treats fmin as
#: commutative), so the comparison is also the one form that does not depend on the compiler.
#: The comparisons are C99's quiet ones (``isless``, ``isgreater``: the value of ``<``, ``>``,
#: without the invalid-operation flag on a NaN), which GCC may merge with the NaN test, where
#: ``x < y`` must stay a signalling comparison of its own: 4-5 % faster rollouts, same bits.
EXACT_MINMAX = {
    "fmin": "return (isless(x, y) || isnan(y)) ? x : y;",
    "fmax": "return (isgreater(x, y) || isnan(y)) ? x : y;",
}
_HELPER = r"(casadi_real casadi_{name}\(casadi_real x, casadi_real y\) \{{)\n.*?\n\}}"


def inline_minmax(source: str) -> str:
    """``source`` (CasADi's generated C) with the bodies of casadi_fmin and casadi_fmax
    replaced by :data:`EXACT_MINMAX`. A helper the generator wrote in another form is an
    error (a CasADi version this was not checked with), not a silent slowdown."""
    for name, body in EXACT_MINMAX.items():
        if f"casadi_real casadi_{name}(" not in source:
            continue
        source, n = re.subn(_HELPER.format(name=name), rf"\1 {body} }}", source, flags=re.S)
        if n != 1:
            raise RuntimeError(f"casadi_{name} in an unexpected form in CasADi's generated C")
    return source


@dataclass(frozen=True)
class Traced:
    """A run's sample on symbols: ``step(z, p[, w]) -> (z_next, log)``, the numbers to call it
    with (``noise``: the run's w of every sample, None when ``step`` takes none)."""

    step: object  # casadi.Function, SX
    p: np.ndarray
    z0: np.ndarray
    key: str  # sha256 of the C source of ``step``
    noise: np.ndarray | None = None


@dataclass(frozen=True)
class Compiled:
    """The rollout of one sample program, shared by every run with the same ``Traced.key``."""

    hoist: object  # casadi.Function p -> q, the parameter-only parts of the sample
    sample: object  # casadi.Function (z, q) -> (z_next, log), SX: the sample rolled out
    #: the JIT's :class:`Loop` (compiled C), or for the CasADi VM the sample's mapaccum,
    #: (z0, q over CHUNK samples) -> (Z, LOG)
    roll: object
    jit: bool  # compiled C (True) or the CasADi VM (False)
    build_s: float  # time to build it (hoisting, the C compilation or mapaccum)


_CACHE: dict[tuple[str, bool], Compiled] = {}
#: the JIT failures already warned about in this process
_WARNED: set[str] = set()


def trace(su: Setup) -> Traced:
    """The closed-loop sample of a :class:`~sptoc.runsetup.Setup` on SX symbols."""
    import casadi as ca

    if not su.controller.traceable:
        raise InputError(
            f"the {su.controller.name} controller cannot be traced into the compiled loop; "
            "run it on the reference path"
        )
    C = O.casadi_ops()
    par = Params(ca)
    plant, ctrl = par.lift(su.plant, "plant"), par.lift(su.controller, "controller")
    k_dist = su.n + 1 if su.k_dist is None else su.k_dist
    k_step, k_dist, psi0, psi_target, dist_on, ts = (
        par(v) for v in (su.k_step, k_dist, su.psi0, su.psi_target, su.dist_r, su.ts)
    )
    resolution = None if su.sensors.quantisation == 0.0 else par(su.sensors.quantisation)

    x0 = su.plant.initial_state(su.psi0, su.r0)
    c0 = su.controller.initial_state(su.psi0)
    nx, nc, nb = len(x0), len(c0), 3 * su.sensors.delay
    z = ca.SX.sym("z", nx + nc + 2 + nb)
    x, cs = tuple(z[i] for i in range(nx)), tuple(z[nx + i] for i in range(nc))
    psi_s0_prev, k = z[nx + nc], z[nx + nc + 1]
    buffer = tuple(z[nx + nc + 2 + i] for i in range(nb))
    w = ca.SX.sym("w", 2) if su.sensors.noisy else None

    meas, buffer1 = measure(C, plant, x, None if w is None else (w[0], w[1]), resolution, buffer)
    psi_d, psi_s0, dist = schedule(
        C, k, k_step, k_dist, psi0, psi_target, meas[0], psi_s0_prev, dist_on
    )
    x1, cs1, d, sig = sample(
        C, plant, ctrl, x, cs, meas, k * ts, psi_d, psi_s0, dist, ts / su.substeps, su.substeps
    )
    z1 = ca.vertcat(*x1, *cs1, psi_s0, k + 1, *buffer1)
    log = ca.vertcat(x[plant.HEADING], x[plant.RATE], d, plant.surge(x), psi_d, *sig)
    if log.numel() != len(ROWS) + len(ctrl.signal_names):
        raise RuntimeError(f"{ctrl.name}: {len(sig)} signals for names {ctrl.signal_names}")
    unseen = unobserved(z, z1, log)
    z1 = ca.vertcat(*(z[i] if i in unseen else z1[i] for i in range(z.numel())))
    p = ca.vertcat(*par.symbols)
    ins, names = ([z, p], ["z", "p"]) if w is None else ([z, p, w], ["z", "p", "w"])
    step = ca.Function("sptoc_sample", ins, [z1, log], names, ["z_next", "log"])
    cg = ca.CodeGenerator("sptoc_sample", {"with_header": False})
    cg.add(step)
    key = hashlib.sha256(cg.dump().encode()).hexdigest()
    return Traced(step, np.asarray(par.values, dtype=float), initial(su), key, su.noise())


def initial(su: Setup) -> np.ndarray:
    """z at t_0: the plant's and the controller's initial states, psi_s0 = psi0, k = 0, the
    sensors' buffer."""
    x0 = su.plant.initial_state(su.psi0, su.r0)
    buffer = delay_buffer(su, x0)
    return np.array([*x0, *su.controller.initial_state(su.psi0), su.psi0, 0.0, *buffer])


def unobserved(z, z1, log) -> frozenset[int]:
    """The entries of the state ``z`` that the log does not depend on, through any number of
    samples (structurally: ``z1 = F(z)``, ``log = L(z)``). On WL-3 these are the positions x, y,
    whose kinematics (the sin/cos of psi) feed nothing logged: the compiled sample holds them
    constant instead of rolling them out, and every logged value stays the same to the bit."""
    import casadi as ca

    step = np.array(ca.DM(ca.jacobian_sparsity(z1, z), 1)) != 0  # step[i, j]: z1_i needs z_j
    seen = np.array(ca.DM(ca.jacobian_sparsity(log, z), 1)).any(axis=0)
    while True:
        more = seen | step[seen].any(axis=0)
        if (more == seen).all():
            break
        seen = more
    return frozenset(int(i) for i in np.flatnonzero(~seen))


#: id -> (vehicle, its token): a vehicle is frozen and every run of a sweep holds the same one
#: (sptoc.vehicle.load_vehicle's cache), so its ~1000-node token is made once per process
_VEHICLE_TOKENS: dict[int, tuple[Vehicle, object]] = {}


def _token(value):
    """What of ``value`` the traced program depends on, as a hashable value: every number that
    is not lifted (it is a constant of the code), every type, name and length. Floats of the
    lifted objects are left out (they are parameters): :func:`structure` walks them."""
    if isinstance(value, (bool, int, str, bytes, type(None))):
        return value
    if isinstance(value, Vehicle):
        hit = _VEHICLE_TOKENS.get(id(value))
        if hit is None or hit[0] is not value:
            hit = _VEHICLE_TOKENS[id(value)] = (
                value,
                (type(value).__qualname__, _token(vars(value))),
            )
        return hit[1]
    if isinstance(value, float):
        return ("float", value.hex())
    if isinstance(value, (tuple, list)):
        return (type(value).__name__, tuple(_token(v) for v in value))
    if isinstance(value, dict):
        return ("dict", tuple((_token(k), _token(v)) for k, v in value.items()))
    if isinstance(value, np.ndarray):
        return ("array", value.shape, value.dtype.str, hashlib.sha256(value.tobytes()).hexdigest())
    if callable(value) and hasattr(value, "__qualname__"):
        cells = tuple(_token(c.cell_contents) for c in getattr(value, "__closure__", None) or ())
        return ("fn", value.__module__, value.__qualname__, cells)
    if hasattr(value, "__dict__"):
        return (type(value).__qualname__, _token(vars(value)))
    return ("id", id(value))  # unknown: never shared (a miss, never a wrong hit)


def _walk(value, values: list) -> object:
    """The skeleton of ``value`` as :meth:`_Params.lift` sees it, its lifted floats appended
    to ``values`` in the order the trace lifts them."""
    if isinstance(value, float):
        values.append(value)
        return "p"
    if isinstance(value, tuple) and value and all(isinstance(v, float) for v in value):
        values.extend(value)
        return ("p", len(value))
    if isinstance(value, LIFTED_TYPES):
        return (
            type(value).__qualname__,
            tuple((n, _walk(a, values)) for n, a in vars(value).items()),
        )
    return _token(value)


def structure(su: Setup) -> tuple[tuple, list[float]]:
    """A Setup's program structure (equal structures trace to the same sample) and its
    parameter values p, without tracing: what :func:`trace` lifts, in its order."""
    values: list[float] = []
    key = (
        _walk(su.plant, values),
        _walk(su.controller, values),
        su.substeps,
        (su.sensors.noisy, su.sensors.quantisation == 0.0, su.sensors.delay),
        len(su.plant.initial_state(su.psi0, su.r0)),
        len(su.controller.initial_state(su.psi0)),
    )
    k_dist = su.n + 1 if su.k_dist is None else su.k_dist
    values += [float(v) for v in (su.k_step, k_dist, su.psi0, su.psi_target, su.dist_r, su.ts)]
    if su.sensors.quantisation != 0.0:
        values.append(float(su.sensors.quantisation))
    return key, values


#: structure -> the traced sample of the first Setup that had it (a sweep traces once)
_TRACES: dict[tuple, Traced] = {}


def traced(su: Setup) -> Traced:
    """:func:`trace` of ``su``, from the cache of traces by :func:`structure`: the cached
    sample with this Setup's parameters and initial state."""
    key, values = structure(su)
    hit = _TRACES.get(key)
    if hit is None:
        hit = _TRACES[key] = trace(su)
    p = np.asarray(values, dtype=float)
    if p.size != hit.p.size:  # the structure would have been wrong: a bug, not an input
        raise RuntimeError(f"structure of {su.scenario.name}: {p.size} != {hit.p.size} parameters")
    return Traced(hit.step, p, initial(su), hit.key, su.noise())


def compiler() -> str | None:
    """The system C compiler used for the JIT (``cc`` or ``gcc`` on PATH), or None."""
    return shutil.which("cc") or shutil.which("gcc")


def cache_dir() -> Path | None:
    """The compiled programs' disk cache: ``$SPTOC_CACHE_DIR`` (empty: no disk cache), else
    ``$XDG_CACHE_HOME/sptoc``, else ``~/.cache/sptoc``."""
    given = os.environ.get("SPTOC_CACHE_DIR")
    if given is not None:
        return Path(given) if given else None
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "sptoc"


def _library(source: str, workdir: Path, disk: bool = True) -> Path:
    """``source`` (C) compiled with the system compiler into a shared library; with ``disk``,
    taken from the disk cache when an earlier process compiled the same source."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler (cc or gcc) on PATH")
    src, lib = workdir / "sptoc_roll.c", workdir / "sptoc_roll.so"
    src.write_text(source)
    key = hashlib.sha256("\0".join([source, cc, *CFLAGS]).encode()).hexdigest()
    cache = cache_dir() if disk else None
    kept = None if cache is None else cache / f"sptoc_roll_{key[:32]}.so"
    if kept is not None and kept.is_file():
        return kept
    proc = subprocess.run([cc, *CFLAGS, str(src), "-o", str(lib)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{cc} failed: {proc.stderr.strip()[:400]}")
    if kept is not None:
        try:
            cache.mkdir(parents=True, exist_ok=True)
            part = cache / f".{kept.name}.{os.getpid()}"
            shutil.copyfile(lib, part)
            os.replace(part, kept)
            lib = kept
        except OSError:  # a cache that cannot be written: the temporary build serves this run
            pass
    return lib


def _source(fn) -> str:
    """CasADi's generated C of ``fn``, its min/max helpers inlined (:func:`inline_minmax`)."""
    import casadi as ca

    cg = ca.CodeGenerator("sptoc_roll.c", {"with_header": False})
    cg.add(fn)
    return inline_minmax(cg.dump())


#: The JIT's rollout: ``n`` samples of the generated sample function, called from C (no
#: mapaccum). Its state alternates between two buffers, its parameters q are passed once (not
#: repeated per sample), the noise and the log are read and written in place: the log row by
#: row, ``stride`` apart (the (rows, n + 1) array of the run). ``z`` is the state at the first
#: sample on entry and after the last on return; the samples done are returned (fewer than
#: ``n`` only when the sample function failed, which an SX function does not).
LOOP = Template("""
CASADI_SYMBOL_EXPORT long long sptoc_rollout(const casadi_real* q, const casadi_real* w,
    casadi_real* z, casadi_real* logs, long long stride, long long n) {
  casadi_real buf[2][${nz}], out[${nlog}];
  const casadi_real* arg[${sz_arg}];
  casadi_real* res[${sz_res}];
  casadi_int iw[${sz_iw} + 1];
  casadi_real work[${sz_w} + 1];
  long long k;
  casadi_int i;
  for (i = 0; i < ${nz}; ++i) buf[0][i] = z[i];
  arg[1] = q;
  res[1] = out;
  for (k = 0; k < n; ++k) {
    arg[0] = buf[k & 1];
    ${noise}
    res[0] = buf[(k + 1) & 1];
    if (${name}(arg, res, iw, work, 0)) break;
    for (i = 0; i < ${nlog}; ++i) logs[i * stride + k] = out[i];
  }
  for (i = 0; i < ${nz}; ++i) z[i] = buf[k & 1][i];
  return k;
}
""")
#: CasADi's sample reads each input through ``arg[i] ? arg[i][j] : 0`` and writes each output
#: through ``if (res[i]!=0)``: tests for a null argument, which :data:`LOOP` never passes.
_NULL_READ = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")
_NULL_WRITE = re.compile(r"if \(res\[(\d+)\]!=0\) res\[\1\]\[")


def without_null_tests(source: str) -> tuple[str, int]:
    """``source`` with the sample's tests for null inputs and outputs dropped (it is called by
    :data:`LOOP` only, with every pointer set), and how many were dropped."""
    source, reads = _NULL_READ.subn(r"arg[\1][\2]", source)
    source, writes = _NULL_WRITE.subn(r"res[\1][", source)
    return source, reads + writes


def loop_source(sample) -> str:
    """The C of the JIT: ``sample`` ((z, q[, w]) -> (z_next, log), SX) as CasADi generates
    it, min/max inlined, null tests dropped, and :data:`LOOP` calling it."""
    source, _ = without_null_tests(_source(sample))
    noisy = sample.n_in() == 3
    return source + LOOP.substitute(
        name=sample.name(),
        nz=sample.nnz_in(0),
        nlog=sample.nnz_out(1),
        sz_arg=sample.sz_arg(),
        sz_res=sample.sz_res(),
        sz_iw=sample.sz_iw(),
        sz_w=sample.sz_w(),
        noise=f"arg[2] = w + {sample.nnz_in(2)} * k;" if noisy else "",
    )


@dataclass(frozen=True)
class Loop:
    """The compiled :data:`LOOP` of one sample program, loaded with ctypes."""

    lib: object  # ctypes.CDLL (kept: the library stays loaded while the function is used)
    fn: object  # its sptoc_rollout
    states: int  # z's size
    params: int  # q's size
    noise: int  # the noise's numbers per sample (0: the sample takes none)
    rows: int  # the log's rows

    @classmethod
    def load(cls, path: Path, sample) -> Loop:
        """The library at ``path``, compiled from :func:`loop_source` of ``sample``."""
        import ctypes

        lib = ctypes.CDLL(str(path))
        fn = lib.sptoc_rollout
        fn.restype = ctypes.c_longlong
        fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_longlong] * 2
        noise = sample.nnz_in(2) if sample.n_in() == 3 else 0
        return cls(lib, fn, sample.nnz_in(0), sample.nnz_in(1), noise, sample.nnz_out(1))


def compiled(tr: Traced, jit: bool = True, fresh: bool = False) -> Compiled:
    """The rollout of a traced sample: from the process cache, or built (and compiled) now.

    ``fresh``: build it again even if it is cached, in this process or on disk (``sptoc bench``
    times the build).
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
                lib = _library(loop_source(sample_q), Path(tmp), disk=not fresh)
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
    """The log of samples 0..n1-1, shape (n1, rows): the compiled loop or the VM's chunk
    called CHUNK samples at a time (with ``progress``; the JIT without it: in one call)."""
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
    """:func:`rollout` on the compiled :data:`LOOP`: the log written as (rows, n1), returned
    as its transposed view."""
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
    """A Setup run on the compiled path: the reference path's Result, with path="fast"."""
    start = time.perf_counter()
    tr = traced(su)
    log = np.ascontiguousarray(rollout(tr, compiled(tr, jit), su.n + 1, progress).T)
    rows = dict(zip(ROWS, log, strict=False))
    signals = {name: log[len(ROWS) + i] for i, name in enumerate(su.controller.signal_names)}
    return Result.from_setup(su, rows, signals, "fast", time.perf_counter() - start)


def simulate_fast(scenario: Scenario, progress=None, jit: bool = True) -> Result:
    """Run one scenario on the compiled path (see :func:`sptoc.simulation.simulate`).

    ``jit``: compile the rollout with the system C compiler (falls back to the CasADi VM with a
    warning when that fails); False runs the VM directly (no compilation).
    """
    return run_fast(build(scenario), progress, jit)
