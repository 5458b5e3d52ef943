"""The compiled path (sptoc.fastpath; its trace, C source and cache: sptoc.tracing,
sptoc.jitsource, sptoc.jitcache) against the reference loop, and ``sptoc bench``.

Both paths run the same per-sample functions (sptoc.sampling) in IEEE double precision; they
differ only in the order CasADi evaluates a few operations and in its exact algebraic
simplifications, so they agree to rounding. The tolerance, 1e-9 of each signal's magnitude,
leaves room for rounding differences to accumulate over thousands of samples; a real
difference (a missed term, a shifted sample, a wrong parameter) is orders of magnitude larger.
Most tests run the CasADi VM (no compilation); one runs the JIT when a C compiler exists.
"""

import json
import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sptoc import ccompiler, fastpath, jitcache, jitsource, tracing
from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.scenarios import SCENARIOS
from sptoc.simulation import build, run_reference, simulate

RTOL = 1e-9
ROWS = ("psi", "r", "delta", "u", "psi_d")


def short(name, after=3.0, t_step=1.0, **kw):
    """A paper scenario's first run with the step at ``t_step`` and ``after`` seconds after it."""
    return SCENARIOS[name].with_(sweep=(), t_step=t_step, duration=t_step + after, **kw)


def assert_agree(fast, ref):
    assert fast.path == "fast" and ref.path == "reference"
    np.testing.assert_array_equal(fast.t, ref.t)
    for name in ROWS:
        a, b = getattr(fast, name), getattr(ref, name)
        assert a.shape == b.shape, name
        assert np.max(np.abs(a - b)) <= RTOL * max(np.max(np.abs(b)), 1e-12), name
    assert fast.signals.keys() == ref.signals.keys()
    for name, b in ref.signals.items():
        assert np.max(np.abs(fast.signals[name] - b)) <= RTOL * max(np.max(np.abs(b)), 1e-12), name
    assert_metrics_equal(fast.metrics(), ref.metrics())


def assert_metrics_equal(mf, mr):
    assert mf.keys() == mr.keys()
    for key, vr in mr.items():
        vf = mf[key]
        if isinstance(vr, float):
            assert vf == pytest.approx(vr, rel=RTOL, abs=1e-12), key
        else:
            assert vf == vr, key


def both(sc, jit=False):
    su = build(sc)
    return fastpath.run_fast(su, jit=jit), run_reference(su)


@pytest.mark.parametrize(
    "sc",
    [
        short("toc-nomoto", after=5.0),  # TOC on Nomoto (Sec. IV-A)
        short("sptoc-3v", controller="rtoc"),  # RTOC on WL-3
        short("mcadrc-3v"),  # MC-ADRC on WL-3
        short("sptoc-3v"),  # SPTOC on WL-3
        short("sptoc-5v", after=2.0),  # self-tuning (29), (36)
        short(
            "sptoc-3v",
            after=2.0,
            substeps=2,
            rudder_rate_max_deg_s=60.0,
            psi0_deg=170.0,
            readings=SCENARIOS["sptoc-3v"].readings.with_(
                controller_units="deg", disturbance="rudder-offset"
            ),
        ),
    ],
    ids=["toc-nomoto", "rtoc-wl3", "mcadrc-wl3", "sptoc-wl3", "sptoc-selftuning", "sptoc-options"],
)
def test_paths_agree_on_every_controller(sc):
    assert_agree(*both(sc))


@pytest.mark.slow
def test_paths_agree_on_the_paper_toc_run_and_a_disturbance():
    # The whole toc-nomoto run (60 s, 60 001 samples: bang-bang, the relaxed stop (39)) and an
    # SPTOC run through the disturbance onset: trajectories and every metric, the disturbance
    # peak included.
    assert_agree(*both(SCENARIOS["toc-nomoto"]))
    sc = short("sptoc-3v", after=14.0, t_step=2.0, dist_t=10.0)
    fast, ref = both(sc)
    assert_agree(fast, ref)
    assert ref.k_dist == 10_000 and ref.metrics()["disturbance_peak_deg"] is not None


@settings(max_examples=5, deadline=None)
@given(
    step=st.floats(-150.0, 150.0).filter(lambda s: abs(s) >= 1.0),
    controller=st.sampled_from(["sptoc", "mc-adrc"]),
)
def test_paths_agree_from_random_steps(step, controller):
    assert_agree(
        *both(short("sptoc-3v", after=2.0, t_step=0.5, step_deg=step, controller=controller))
    )


def test_one_build_serves_a_sweep():
    # Parameters are inputs of the compiled sample: runs that differ in numbers only (voltage,
    # step, perturbation, disturbance time) are the same program; a different reading or
    # controller is another program.
    base = short("sptoc-3v", after=1.0)
    keys = {
        tracing.trace(build(base.with_(**o))).key
        for o in (
            {},
            {"volt": 5.0},
            {"step_deg": -70.0},
            {"b_scale": 0.7, "T_scale": 1.3},
            {"disturbance": False},
        )
    }
    assert len(keys) == 1
    other = {
        tracing.trace(build(base.with_(**o))).key
        for o in ({"controller": "mc-adrc"}, {"readings": base.readings.with_(fuzzy_and="product")})
    }
    assert len(other) == 2 and not other & keys
    # ... and the shared build runs the other numbers correctly
    assert_agree(*both(base.with_(volt=5.0, step_deg=-70.0)))


def test_progress_and_result_shape():
    seen = []
    fast = fastpath.simulate_fast(short("mcadrc-3v", after=1.5), progress=seen.append, jit=False)
    assert fast.t.size == 2501 and len(fast.psi) == 2501
    assert seen == sorted(seen) and seen[-1] == 1.0
    assert all(np.isfinite(a).all() for a in (fast.psi, fast.r, fast.delta, *fast.signals.values()))


def test_bad_input_is_an_input_error_on_the_fast_path():
    with pytest.raises(InputError, match="step"):
        simulate(short("sptoc-3v", step_deg=0.0), path="fast")


def test_jit_falls_back_to_the_vm_without_a_compiler(monkeypatch):
    monkeypatch.setattr(fastpath, "_CACHE", {})
    monkeypatch.setattr(fastpath, "_WARNED", set())
    monkeypatch.setattr(ccompiler, "compiler", lambda: None)
    tr = tracing.trace(build(short("mcadrc-3v", after=1.0)))
    with pytest.warns(RuntimeWarning, match="CasADi VM"):
        built = fastpath.compiled(tr, jit=True)
    assert built.jit is False
    # another program in the same process: the VM again, without a second warning
    other = tracing.trace(build(short("sptoc-3v", after=1.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fastpath.compiled(other, jit=True).jit is False


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_jit_agrees_with_the_reference():
    sc = short("sptoc-3v")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a failed compilation would warn and run the VM
        fast, ref = both(sc, jit=True)
    assert fastpath.compiled(tracing.trace(build(sc)), jit=True).jit is True
    assert_agree(fast, ref)


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_the_inlined_min_and_max_are_the_c_librarys_bit_for_bit(tmp_path):
    """The JIT's casadi_fmin/fmax (:data:`jitsource.EXACT_MINMAX`) against the C library's
    fmin/fmax called through ctypes (the functions CasADi's helpers call, and its VM): equal
    bits on every pair of signed zeros, infinities, NaN and ordinary numbers."""
    import ctypes
    import ctypes.util

    import casadi as ca

    libm = ctypes.CDLL(ctypes.util.find_library("m"))
    for name in ("fmin", "fmax"):
        getattr(libm, name).restype = ctypes.c_double
        getattr(libm, name).argtypes = [ctypes.c_double, ctypes.c_double]
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    fn = ca.Function("minmax", [x, y], [ca.fmin(x, y), ca.fmax(x, y)])
    cg = ca.CodeGenerator("m.c", {"with_header": False})
    cg.add(fn)
    source = jitsource.inline_minmax(cg.dump())
    assert all(body in source for body in jitsource.EXACT_MINMAX.values())
    jit = ca.external(fn.name(), str(jitcache.library(source, tmp_path, disk=False)))
    values = [0.0, -0.0, 1.5, -2.0, math.inf, -math.inf, math.nan, 5e-324]
    for a in values:
        for b in values:
            got = [float(v) for v in jit(a, b)]
            want = [libm.fmin(a, b), libm.fmax(a, b)]
            assert [v.hex() for v in got] == [v.hex() for v in want], (a, b)


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_the_jit_calls_the_c_librarys_math_as_the_vm_does(tmp_path):
    """The JIT's calls of the C library's math (compiled with :data:`ccompiler.CFLAGS`, loaded
    into this process) against CasADi's VM, which calls the same functions: equal bits on
    signed zeros, infinities, NaN, negative and huge arguments. The logarithm of a negative
    number tells the C library's symbol versions apart (GLIBC_2.29's log gives -NaN, the
    VM's +NaN): the library must bind the ones the VM binds."""
    import casadi as ca

    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    outs = [ca.log(x), ca.exp(x), ca.power(x, y), ca.sqrt(x), ca.atan2(x, y), ca.sin(x)]
    fn = ca.Function("libm", [x, y], outs)
    lib = jitcache.library(jitsource.generated_c(fn), tmp_path, disk=False)
    jit = ca.external(fn.name(), str(lib))
    values = [0.0, -0.0, 1.5, -2.0, 1e308, -1e308, math.inf, -math.inf, math.nan, 5e-324]

    def bits(outputs):  # the IEEE bits, the sign of a NaN included (float.hex drops it)
        return np.array([float(v) for v in outputs]).view(np.uint64).tolist()

    for a in values:
        for b in values:
            assert bits(jit(a, b)) == bits(fn(a, b)), (a, b)


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_the_jit_runs_the_vms_bits_with_servo_and_sensors():
    """The compiled C and the CasADi VM run the same program: bit-equal logs, on a run whose
    noise flips the controller's and the servo's branches and min/max every few samples."""
    sc = short("sptoc-3v").with_(
        rudder_rate_max_deg_s=30.0,
        servo_lag_s=0.05,
        heading_noise_deg=0.1,
        rate_noise_deg_s=0.1,
        quantisation_deg=0.01,
        delay_samples=3,
    )
    su = build(sc)
    tr = tracing.trace(su)
    jit, vm = fastpath.compiled(tr, jit=True), fastpath.compiled(tr, jit=False)
    assert jit.jit
    assert (
        fastpath.rollout(tr, jit, su.n + 1).tobytes()
        == fastpath.rollout(tr, vm, su.n + 1).tobytes()
    )


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_the_compiled_loop_runs_the_vms_bits_in_chunks_and_through_nan():
    """The JIT's C loop (:data:`jitsource.LOOP`) called once and CHUNK samples at a time (with a
    progress callback) gives the VM's bits; so it does when NaN or infinity enters the run: a
    NaN initial heading (the run diverged from its start), noise that turns NaN or infinite
    at sample 1500 (the observer's estimates NaN from the sample that measures it, 1500 + the
    delay + 1, on; the clipped rudder and so the plant stay finite, fmin/fmax's NaN rule)."""
    import dataclasses

    sc = short("sptoc-3v").with_(
        rudder_rate_max_deg_s=30.0, heading_noise_deg=0.1, quantisation_deg=0.01, delay_samples=2
    )
    su = build(sc)
    tr = tracing.trace(su)
    jit, vm = fastpath.compiled(tr, jit=True), fastpath.compiled(tr, jit=False)
    assert jit.jit and isinstance(jit.roll, jitsource.Loop)
    heading = su.plant.HEADING
    late = np.arange(tr.noise.shape[0])[:, None] >= 1500
    runs = [
        tr,
        dataclasses.replace(tr, z0=np.where(np.arange(tr.z0.size) == heading, np.nan, tr.z0)),
        dataclasses.replace(tr, noise=np.where(late, np.nan, tr.noise)),
        dataclasses.replace(tr, noise=np.where(late, np.inf, tr.noise)),
    ]
    n1 = su.n + 1
    assert n1 > 2 * fastpath.CHUNK  # several chunks, the last one cut
    for run in runs:
        want = np.ascontiguousarray(fastpath.rollout(run, vm, n1)).tobytes()
        seen = []
        assert np.ascontiguousarray(fastpath.rollout(run, jit, n1)).tobytes() == want
        chunked = fastpath.rollout(run, jit, n1, progress=seen.append)
        assert np.ascontiguousarray(chunked).tobytes() == want
        assert seen[-1] == 1.0 and len(seen) == -(-n1 // fastpath.CHUNK)
    assert np.isnan(fastpath.rollout(runs[1], jit, n1)[:, 0]).all()
    # arrays the compiled program would read past the end of are refused before it runs
    for bad in (
        dataclasses.replace(tr, noise=None),
        dataclasses.replace(tr, noise=tr.noise[:-1]),
        dataclasses.replace(tr, z0=tr.z0[:-1]),
        dataclasses.replace(tr, p=tr.p[:-1]),
    ):
        with pytest.raises((RuntimeError, ValueError)):
            fastpath.rollout(bad, jit, n1)
    r_hat = len(ROWS) + su.controller.signal_names.index("r_hat")
    for run in runs[2:]:
        log = fastpath.rollout(run, jit, n1)
        assert np.isnan(log[1503:, r_hat]).all() and not np.isnan(log[:1503]).any()
        assert np.isfinite(log[:, : len(ROWS)]).all()


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_the_loop_calls_the_sample_without_its_null_tests(tmp_path):
    """:func:`jitsource.without_null_tests` drops every ``arg[i] ?`` and ``res[i]!=0`` test of
    CasADi's generated sample, and the loop built on it rolls out a sample whose log is known
    in closed form: z_k+1 = z_k q0 + w_k (z0 = 1, q0 = 2, w_k = k), logged as (z_k, w_k - z_k)."""
    import casadi as ca

    z, q, w = ca.SX.sym("z"), ca.SX.sym("q"), ca.SX.sym("w")
    fn = ca.Function("tiny", [z, q, w], [z * q + w, ca.vertcat(z, w - z)])
    cg = ca.CodeGenerator("tiny.c", {"with_header": False})
    cg.add(fn)
    source, dropped = jitsource.without_null_tests(cg.dump())
    assert dropped == 3 + 3  # three inputs read, three outputs written
    assert "]? arg[" not in source and "!=0) res[" not in source
    loop = jitsource.Loop.load(jitcache.library(jitsource.loop_source(fn), tmp_path, False), fn)
    n = 20
    zs = [1.0]
    for k in range(n - 1):
        zs.append(zs[-1] * 2.0 + k)
    noise = np.arange(n, dtype=float).reshape(n, 1)
    tr = tracing.Traced(fn, np.array([2.0]), np.array([1.0]), "tiny", noise)
    compiled = fastpath.Compiled(ca.Function("h", [q], [q]), fn, loop, True, 0.0)
    log = fastpath.rollout(tr, compiled, n)
    assert log.shape == (n, 2)
    assert log[:, 0].tolist() == zs and log[:, 1].tolist() == [k - zk for k, zk in enumerate(zs)]


@pytest.mark.skipif(ccompiler.compiler() is None, reason="no C compiler on PATH")
def test_a_new_process_loads_the_compiled_program_from_the_disk_cache(tmp_path, monkeypatch):
    """The first build compiles and keeps the library; a process without it in memory (the
    process cache emptied) loads it without running the compiler, and runs the same bits;
    ``fresh`` compiles again; an empty SPTOC_CACHE_DIR keeps nothing."""
    import subprocess

    monkeypatch.setenv("SPTOC_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(fastpath, "_CACHE", {})
    su = build(short("sptoc-3v"))
    tr = tracing.trace(su)
    first = fastpath.rollout(tr, fastpath.compiled(tr), su.n + 1)
    (kept,) = tmp_path.glob("sptoc_roll_*.so")
    calls = []
    real_run = subprocess.run
    monkeypatch.setattr(subprocess, "run", lambda *a, **k: calls.append(a) or real_run(*a, **k))
    monkeypatch.setattr(fastpath, "_CACHE", {})
    again = fastpath.compiled(tr)
    assert again.jit and calls == []
    assert np.array_equal(fastpath.rollout(tr, again, su.n + 1), first)
    assert fastpath.compiled(tr, fresh=True).jit and len(calls) == 1
    monkeypatch.setenv("SPTOC_CACHE_DIR", "")
    monkeypatch.setattr(fastpath, "_CACHE", {})
    kept.unlink()
    assert fastpath.compiled(tr).jit and list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_bench_cli_reports_both_paths(capsys):
    assert (
        main(
            [
                "bench",
                "--steps",
                "3000",
                "--reference-steps",
                "2000",
                "--repeats",
                "1",
                "--no-jit",
                "--json",
                "-",
            ]
        )
        == 0
    )
    out = capsys.readouterr()
    res = json.loads(out.out)
    for key in (
        "reference_steps_per_s",
        "fast_steps_per_s",
        "ratio",
        "build_s",
        "jit",
        "steps",
        "nproc",
    ):
        assert key in res
    assert res["jit"] is False and res["steps"] == 3000 and res["reference_steps"] == 2000
    assert res["ratio"] == pytest.approx(res["fast_steps_per_s"] / res["reference_steps_per_s"])
    real = res["real_rudder_steps_per_s"] / res["fast_steps_per_s"]
    assert res["real_rudder_ratio"] == pytest.approx(real)
    assert res["real_rudder"]["delay_samples"] > 0 and "servo and sensors" in out.err
    # every part of the real rudder timed alone, the parts together being the whole of it
    from sptoc.bench import REAL_RUDDER, REAL_RUDDER_PARTS

    assert sorted(k for keys in REAL_RUDDER_PARTS.values() for k in keys) == sorted(REAL_RUDDER)
    assert list(res["real_rudder_parts"]) == list(REAL_RUDDER_PARTS)
    for part in res["real_rudder_parts"].values():
        assert part["ratio"] == pytest.approx(part["steps_per_s"] / res["fast_steps_per_s"])
    assert "heading noise alone" in out.err
    assert res["paths_max_heading_diff_rad"] <= RTOL * math.radians(30.0)
    assert "steps/s" in out.err


def test_bench_rejects_bad_counts(capsys):
    assert main(["bench", "--steps", "10", "--json", "-"]) == 2
    assert "--steps: 10 samples is outside [1000, " in capsys.readouterr().err


@pytest.mark.parametrize(
    "over",
    [
        {},
        {"controller": "mc-adrc", "self_tuning": True, "volt": 5.0},
        {"controller": "toc", "plant": "nomoto"},
        {"controller": "rtoc", "rudder_rate_max_deg_s": 40.0},
    ],
)
def test_structure_lists_the_traced_parameters(over):
    # the cheap walk finds the very numbers the trace lifts, in its order
    su = build(short("sptoc-3v", after=1.0).with_(**over))
    assert tracing.structure(su)[1] == list(tracing.trace(su).p)


def test_a_cached_trace_runs_other_numbers_as_a_fresh_trace(monkeypatch):
    # a sweep traces once per structure: the second run reuses the first run's sample with
    # its own parameters, and gets exactly what its own trace gives
    monkeypatch.setattr(tracing, "_TRACES", {})
    base = short("sptoc-3v", after=1.0)
    first, second = build(base), build(base.with_(volt=5.0, step_deg=-70.0, b_scale=0.8))
    fastpath.run_fast(first)
    assert tracing.structure(first)[0] == tracing.structure(second)[0]
    assert len(tracing._TRACES) == 1
    fresh = tracing.trace(second)
    log = fastpath.rollout(fresh, fastpath.compiled(fresh), second.n + 1)
    assert np.array_equal(fastpath.run_fast(second).psi, log[:, 0])
    other = build(base.with_(readings=base.readings.with_(fuzzy_and="product")))
    assert tracing.structure(other)[0] != tracing.structure(first)[0]
