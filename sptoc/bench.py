"""Steps per second of the two simulation paths, side by side in one process (``sptoc bench``).

The closed loop is a scenario's first run (default ``sptoc-3v``: SPTOC on WL-3 at 3 V). The
reference path runs a shorter run (default 20 000 samples) and the compiled path the full one
(default 250 000 samples, a 250 s run at Ts = 1 ms); a run shorter than the
scenario's step time has its step moved to the middle of the run, so that both runs contain a
step response. The per-sample work of both paths does not depend on the state (neither branches
in Python on a signal value), so the two rates compare the same work.

Each rate is the best of ``repeats`` runs, timed end to end as a user calls them
(:func:`sptoc.simulation.run_reference`, :func:`sptoc.fastpath.run_fast`: tracing the sample,
the rollout and the Result; the build is cached). ``build_s`` is the build of the compiled path
(hoisting and the C compilation, or the VM's mapaccum) from scratch, timed apart. With the JIT
the CasADi VM is measured too (``vm_steps_per_s``), and both paths are checked to agree on the
short run.

The controller's step alone, per sample, in Python and as exported C (:mod:`sptoc.export`),
side by side: the inputs the controller received in the short reference run are recorded, then
replayed, from its initial state, through the Python step (a Python loop) and through the C step
(a C loop calling ``<prefix>_step``, compiled beside the exported files with the suite's one
flag set, :data:`sptoc.ccompiler.CFLAGS`, called once through ctypes per pass). Each time is
the best of ``repeats``; the C loop replays the inputs :data:`C_PASSES` times per call,
re-initialising the state at each pass, and its last pass's rudder commands are compared with
Python's (``c_step_max_rudder_diff_rad``). Without a C compiler the C step is not measured
(``c_step_us`` null).

The real rudder and sensors (:data:`REAL_RUDDER`: a rate-limited, lagging servo as a plant
state, heading and yaw-rate noise, the heading quantised, a measurement delay) on the same run of
the compiled path, timed in the same way right after the ideal one: ``real_rudder_steps_per_s``
and its ratio to ``fast_steps_per_s`` (the target: at least :data:`REAL_RUDDER_TARGET`). Its
first run, outside the timing, builds its program and draws its noise, which the timed runs
find kept (:func:`sptoc.sensors.unit_noise`, as a sweep's runs with one seed do). Each part of
it on its own (:data:`REAL_RUDDER_PARTS`) is timed the same way, ``real_rudder_parts``: where
the cost is (measured: docs/performance.md, "The compiled closed loop").
"""

from __future__ import annotations

import ctypes
import os
import platform
import resource
import tempfile
import time
from dataclasses import replace
from pathlib import Path
from string import Template

import numpy as np

from sptoc import ccompiler, fastpath, limits, tracing
from sptoc import ops as O
from sptoc.export import export_c
from sptoc.export.c import prefix_of
from sptoc.export.native import build as build_c
from sptoc.export.step import INPUTS
from sptoc.scenarios import get_scenario
from sptoc.simulation import build, run_reference

#: The targets: the compiled path's rate and its ratio to the reference path's; the C step's
#: time per sample.
TARGET = {"fast_steps_per_s": 500_000.0, "ratio": 20.0, "c_step_us": 1.0}
#: Replays of the recorded inputs per call of the C timing loop.
C_PASSES = 20

#: The C timing loop: ``passes`` replays of ``n`` recorded inputs (rows of ``m``) from the
#: initial state at ``psi0``; the rudder commands of the last pass in ``out``.
C_LOOP = Template("""\
#include "${pre}.h"

void ${pre}_replay(const double *m, long n, long passes, double psi0, double *out);

void ${pre}_replay(const double *m, long n, long passes, double psi0, double *out)
{
    ${pre}_params p;
    ${pre}_state s;
    long i, k;
    ${pre}_params_default(&p);
    for (k = 0; k < passes; ++k) {
        ${pre}_init(&s, &p, psi0);
        for (i = 0; i < n; ++i) {
            const double *x = m + ${nm} * i;
            out[i] = ${pre}_step(&s, &p, ${args}, 0);
        }
    }
}
""")


class _Recorder:
    """A controller that passes every call to ``inner`` and records the step's inputs."""

    def __init__(self, inner):
        self.inner, self.inputs = inner, []
        self.name, self.signal_names = inner.name, inner.signal_names

    def initial_state(self, psi0):
        return self.inner.initial_state(psi0)

    def step(self, ops, state, *inputs):
        self.inputs.append(inputs)
        return self.inner.step(ops, state, *inputs)


#: The servo and sensors of the real-rudder row: every part of them on.
REAL_RUDDER = {
    "rudder_rate_max_deg_s": 30.0,
    "servo_lag_s": 0.05,
    "heading_noise_deg": 0.1,
    "rate_noise_deg_s": 0.1,
    "quantisation_deg": 0.01,
    "delay_samples": 5,
}
#: The parts of :data:`REAL_RUDDER`, each timed on its own beside the ideal rudder.
REAL_RUDDER_PARTS = {
    "servo": ("rudder_rate_max_deg_s", "servo_lag_s"),
    "heading noise": ("heading_noise_deg",),
    "yaw-rate noise": ("rate_noise_deg_s",),
    "quantisation": ("quantisation_deg",),
    "delay": ("delay_samples",),
}
#: The real rudder's compiled rate at least this fraction of the ideal rudder's.
REAL_RUDDER_TARGET = 0.8

#: A controller beyond the paper costs at most this many times SPTOC's compiled step.
COST_TARGET = 2.0


def _run(scenario, steps: int):
    """The scenario's first run lasting ``steps`` samples, its step inside the run."""
    base = get_scenario(scenario).with_(sweep=())
    duration = steps * base.ts
    return base.with_(duration=duration, t_step=min(base.t_step, 0.5 * duration))


def _best_rate(fn, samples: int, repeats: int) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return samples / best


def step_times(su, repeats: int) -> dict:
    """The controller's step per sample in Python and in exported C, on the same inputs.

    Parameters
    ----------
    su : Setup
        The run whose controller is timed; its reference run records the step's inputs.
    repeats : int
        Timed replays per path; the best is reported.

    Returns
    -------
    dict
        ``python_step_us``, ``c_step_us`` (None without a C compiler), ``c_step_samples`` and,
        with a compiler, ``c_step_ratio`` and ``c_step_max_rudder_diff_rad`` (the largest
        |C - Python| rudder command of the last pass).
    """
    rec = _Recorder(su.controller)
    run_reference(replace(su, controller=rec))
    inputs = np.ascontiguousarray(rec.inputs, dtype=float)
    ctrl, n = su.controller, len(inputs)

    def python_replay():
        state, out = ctrl.initial_state(su.psi0), []
        for m in rec.inputs:
            state, delta, _ = ctrl.step(O.FLOAT, state, *m)
            out.append(delta)
        return out

    py_delta = np.asarray(python_replay())
    out = {
        "python_step_us": 1e6 / _best_rate(python_replay, n, repeats),
        "c_step_us": None,
        "c_step_samples": n * C_PASSES,
    }
    if ccompiler.compiler() is None:
        return out
    ex = export_c(ctrl, su.vehicle)
    pre = prefix_of(ctrl.name)
    loop = C_LOOP.substitute(
        pre=pre, nm=len(INPUTS), args=", ".join(f"x[{i}]" for i in range(len(INPUTS)))
    )
    c_delta = np.empty(n)
    with tempfile.TemporaryDirectory(prefix="sptoc-bench-") as tmp:
        lib_path, _ = build_c({**ex.files, f"{pre}_replay.c": loop}, Path(tmp))
        replay = ctypes.CDLL(str(lib_path))[f"{pre}_replay"]
        dp = ctypes.POINTER(ctypes.c_double)
        replay.argtypes = [dp, ctypes.c_long, ctypes.c_long, ctypes.c_double, dp]
        replay.restype = None
        args = (inputs.ctypes.data_as(dp), n, C_PASSES, su.psi0, c_delta.ctypes.data_as(dp))
        c_rate = _best_rate(lambda: replay(*args), n * C_PASSES, repeats)
    out["c_step_us"] = 1e6 / c_rate
    out["c_step_ratio"] = out["python_step_us"] / out["c_step_us"]
    out["c_step_max_rudder_diff_rad"] = float(np.max(np.abs(c_delta - py_delta)))
    return out


def _fast_rate(su, settings: dict, jit: bool, repeats: int) -> float:
    """The compiled rate of ``su``'s run with the real-rudder ``settings``; its first run (the
    build, the noise's draw) outside the timing."""
    real = build(su.scenario.with_(**settings))
    fastpath.run_fast(real, jit=jit)
    return _best_rate(lambda: fastpath.run_fast(real, jit=jit), real.n + 1, repeats)


def bench(
    scenario: str = "sptoc-3v",
    steps: int = 250_000,
    reference_steps: int = 20_000,
    repeats: int = 3,
    jit: bool = True,
) -> dict:
    """Measure both paths, and the controller's step alone.

    Parameters
    ----------
    scenario : str
        The named scenario whose first run is timed.
    steps : int
        Samples of the compiled path's run.
    reference_steps : int
        Samples of the reference path's run.
    repeats : int
        Runs per path; the best is reported.
    jit : bool
        Time the compiled C (True) or the CasADi VM.

    Returns
    -------
    dict
        The keys of ``sptoc bench --json`` (see the module doc).

    Raises
    ------
    InputError
        When ``steps``, ``reference_steps`` or ``repeats`` is outside its range
        (:mod:`sptoc.limits`) or the scenario is unknown.
    """
    limits.check("bench_samples", steps, "steps")
    limits.check("bench_samples", reference_steps, "reference_steps")
    limits.check("repeats", repeats, "repeats")
    su_ref, su_fast = build(_run(scenario, reference_steps)), build(_run(scenario, steps))
    n_ref, n_fast = su_ref.n + 1, su_fast.n + 1

    ref = run_reference(su_ref)
    reference_rate = _best_rate(lambda: run_reference(su_ref), n_ref, repeats)

    start = time.perf_counter()
    tr = tracing.trace(su_fast)
    trace_s = time.perf_counter() - start
    built = fastpath.compiled(tr, jit, fresh=True)
    fast_rate = _best_rate(lambda: fastpath.run_fast(su_fast, jit=jit), n_fast, repeats)
    real_rate = _fast_rate(su_fast, REAL_RUDDER, jit, repeats)
    parts = {
        part: _fast_rate(su_fast, {k: REAL_RUDDER[k] for k in keys}, jit, repeats)
        for part, keys in REAL_RUDDER_PARTS.items()
    }
    out = {
        "scenario": scenario,
        "reference_steps_per_s": reference_rate,
        "fast_steps_per_s": fast_rate,
        "ratio": fast_rate / reference_rate,
        "real_rudder": dict(REAL_RUDDER),
        "real_rudder_steps_per_s": real_rate,
        "real_rudder_ratio": real_rate / fast_rate,
        "real_rudder_target": REAL_RUDDER_TARGET,
        "real_rudder_target_met": bool(real_rate / fast_rate >= REAL_RUDDER_TARGET),
        "real_rudder_parts": {
            part: {"steps_per_s": rate, "ratio": rate / fast_rate} for part, rate in parts.items()
        },
        "load_average_1min": os.getloadavg()[0],
        "build_s": built.build_s,
        "jit": built.jit,
        "steps": su_fast.n,
        "reference_steps": su_ref.n,
        "repeats": repeats,
        "trace_s": trace_s,
        "n_instructions": int(built.sample.n_instructions()),
        "n_parameters": int(tr.p.size),
        "nproc": os.cpu_count(),
        "machine": {
            "nproc": os.cpu_count(),
            "arch": platform.machine(),
            "python": platform.python_version(),
            "compiler": ccompiler.compiler(),
        },
    }
    if built.jit:
        vm = fastpath.compiled(tr, False, fresh=True)
        out["vm_build_s"] = vm.build_s
        out["vm_steps_per_s"] = _best_rate(
            lambda: fastpath.run_fast(su_fast, jit=False), n_fast, repeats
        )
    fast_short = fastpath.run_fast(su_ref, jit=jit)
    out["paths_max_heading_diff_rad"] = float(np.max(np.abs(fast_short.psi - ref.psi)))
    out.update(step_times(su_ref, repeats))
    out["target"] = dict(TARGET)
    out["target_met"] = bool(
        fast_rate >= TARGET["fast_steps_per_s"] and out["ratio"] >= TARGET["ratio"]
    )
    out["c_step_target_met"] = (
        None if out["c_step_us"] is None else bool(out["c_step_us"] <= TARGET["c_step_us"])
    )
    return out


def table(res: dict) -> str:
    """The measurement as a small human-readable table.

    Parameters
    ----------
    res : dict
        The result of :func:`bench`.

    Returns
    -------
    str
        The table's lines (no trailing newline).
    """
    rows = [
        ("reference (Python floats)", f"{res['reference_steps']:,}", res["reference_steps_per_s"]),
        (
            f"fast ({'JIT, C' if res['jit'] else 'CasADi VM'})",
            f"{res['steps']:,}",
            res["fast_steps_per_s"],
        ),
    ]
    if "vm_steps_per_s" in res:
        rows.append(("fast (CasADi VM)", f"{res['steps']:,}", res["vm_steps_per_s"]))
    rows.append(("fast, servo and sensors", f"{res['steps']:,}", res["real_rudder_steps_per_s"]))
    rows += [
        (f"  {part} alone", f"{res['steps']:,}", m["steps_per_s"])
        for part, m in res.get("real_rudder_parts", {}).items()
    ]
    lines = [
        f"sptoc bench: {res['scenario']}, best of {res['repeats']}, {res['nproc']} CPUs, "
        f"load average {res['load_average_1min']:.1f}",
        f"  {'path':<28}{'samples':>10}{'steps/s':>14}",
    ]
    lines += [f"  {name:<28}{n:>10}{rate:>14,.0f}" for name, n, rate in rows]
    lines.append(
        f"  ratio fast/reference {res['ratio']:.1f}x   build {res['build_s']:.2f} s   "
        f"trace {res['trace_s'] * 1e3:.0f} ms   "
        f"{res['n_instructions']} instructions/sample"
    )
    t = res["target"]
    lines.append(
        f"  target >= {t['fast_steps_per_s']:,.0f} steps/s and >= {t['ratio']:g}x: "
        f"{'met' if res['target_met'] else 'NOT met'}"
    )
    lines.append(
        f"  servo and sensors / ideal rudder {res['real_rudder_ratio']:.2f} "
        f"(target >= {res['real_rudder_target']:g}: "
        f"{'met' if res['real_rudder_target_met'] else 'NOT met'})"
    )
    parts = res.get("real_rudder_parts", {})
    if parts:
        lines.append(
            "  each part alone / ideal rudder "
            + ", ".join(f"{part} {m['ratio']:.2f}" for part, m in parts.items())
        )
    lines.append(f"  controller step alone   {'us/sample':>14}")
    lines.append(f"  {'Python (floats)':<28}{res['python_step_us']:>14.3f}")
    if res["c_step_us"] is None:
        lines.append("  C (exported)              not measured: no C compiler")
    else:
        lines.append(
            f"  {'C (exported, -O2)':<28}{res['c_step_us']:>14.3f}   "
            f"{res['c_step_ratio']:.0f}x faster, max rudder difference "
            f"{res['c_step_max_rudder_diff_rad']:.1e} rad"
        )
        lines.append(
            f"  target <= {t['c_step_us']:g} us/sample: "
            f"{'met' if res['c_step_target_met'] else 'NOT met'}"
        )
    return "\n".join(lines)


#: The targets of the sweep bench: a 250 s CLI run against the plain-Python RK4 loop, the
#: sweep's closed-loop steps per second per core, and its peak resident memory (all processes).
SWEEP_TARGET = {
    "cli_vs_python_loop": 4.0,
    "sweep_steps_per_s_per_core": 2_000_000.0,
    "peak_rss_mb": 1024.0,
}


def python_rk4_loop(samples: int, ts: float = 0.001) -> float:
    """Time RK4 steps of the WL-3 model (3) in plain Python on floats.

    The generated law :func:`sptoc.laws.wl3_model.wl3_rhs` bound to WL-3's coefficients (no
    re-typed equation), a held rudder of 5 deg, the straight-line thrust at u0.

    Parameters
    ----------
    samples : int
        RK4 steps.
    ts : float
        Step size (s).

    Returns
    -------
    float
        Wall seconds of the loop.
    """
    from sptoc import ops as O
    from sptoc.binding import bind
    from sptoc.laws import wl3_model
    from sptoc.plants import WL3_INPUTS
    from sptoc.vehicle import load_vehicle

    veh = load_vehicle("wl3")
    rhs = bind(wl3_model.wl3_rhs, veh, *WL3_INPUTS)
    tau_u = bind(wl3_model.straight_thrust, veh, "u")(O.FLOAT, veh.u0)
    F, d = O.FLOAT, 0.0872664626
    start = time.perf_counter()
    x = (0.0, 0.0, 0.0, veh.u0, 0.0, 0.0)

    def f(s):
        return rhs(F, s[2], s[3], s[4], s[5], d, d, tau_u, 0.0)

    for _ in range(samples):
        k1 = f(x)
        k2 = f(tuple(a + 0.5 * ts * b for a, b in zip(x, k1, strict=True)))
        k3 = f(tuple(a + 0.5 * ts * b for a, b in zip(x, k2, strict=True)))
        k4 = f(tuple(a + ts * b for a, b in zip(x, k3, strict=True)))
        x = tuple(
            a + ts / 6.0 * (b + 2.0 * c + 2.0 * e + g)
            for a, b, c, e, g in zip(x, k1, k2, k3, k4, strict=True)
        )
    return time.perf_counter() - start


def cli_run_s(duration: float = 250.0) -> float:
    """Time ``sptoc simulate --scenario sptoc-3v --duration D`` as a user starts it.

    Parameters
    ----------
    duration : float
        The run's duration D (s).

    Returns
    -------
    float
        Wall seconds of the new process: imports, build, run, JSON.

    Raises
    ------
    subprocess.CalledProcessError
        When the command fails.
    """
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    exe = Path(sys.executable).parent / "sptoc"
    with tempfile.TemporaryDirectory(prefix="sptoc-bench-") as tmp:
        cmd = [str(exe), "simulate", "--scenario", "sptoc-3v", "--quiet"]
        cmd += ["--duration", f"{duration:g}", "--json", str(Path(tmp) / "r.json")]
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        return time.perf_counter() - start


def _cpu_s() -> float:
    """CPU seconds (user + system) of this process and of its reaped children."""
    me, kids = (
        resource.getrusage(resource.RUSAGE_SELF),
        resource.getrusage(resource.RUSAGE_CHILDREN),
    )
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def bench_sweep(runs: int = 400, jobs: int | None = None, duration: float = 30.0) -> dict:
    """The sweep's end-to-end rate (set-up, rollout, metrics; the pool's start and each
    worker's build included) beside the single-run rate in this process, and the 250 s CLI run
    against the plain-Python RK4 loop of the same length.

    The rate per core is the closed-loop steps over the wall time over ``jobs``, and over the
    CPU seconds the sweep used (this process and its workers: what it would be on idle cores
    when the machine is shared). The peak resident memory of this process and of its largest
    worker is :func:`sptoc.executor.peak_rss_mb` after the pool has closed.

    Parameters
    ----------
    runs : int
        Runs of the sweep (steps drawn uniformly from 5 to 90 deg, sptoc-3v otherwise).
    jobs : int, optional
        Worker processes (default: every core).
    duration : float
        Each run's duration (s).

    Returns
    -------
    dict
        The keys of ``sptoc bench --sweep --json``: runs, jobs, the rates, peak_rss_mb, the CLI
        and RK4 loop times, the loads, target and target_met.
    """
    from sptoc.executor import open_executor, peak_rss_mb
    from sptoc.sweep import SweepSpec, Uniform, run_sweep

    jobs = jobs or os.cpu_count() or 1
    base = get_scenario("sptoc-3v").with_(
        sweep=(), t_step=0.0, duration=duration, disturbance=False
    )
    spec = SweepSpec(base, (), (Uniform("step_deg", 5.0, 90.0),), runs, 1)
    su = build(base)
    fastpath.run_fast(su)  # built once; the single run's rate is its rollout and set-up
    single = _best_rate(lambda: fastpath.run_fast(build(base)), su.n + 1, 3)
    load = os.getloadavg()[0]
    cpu, start = _cpu_s(), time.perf_counter()
    with open_executor(jobs) as ex:
        rows = run_sweep(spec, ex)
    sweep_s, cpu_s = time.perf_counter() - start, _cpu_s() - cpu
    rss = peak_rss_mb(jobs)
    steps = len(rows) * (su.n + 1)
    cli_s = cli_run_s(250.0)
    loop_s = python_rk4_loop(250_001)
    out = {
        "runs": len(rows),
        "jobs": jobs,
        "run_duration_s": duration,
        "single_run_steps_per_s": single,
        "sweep_s": sweep_s,
        "sweep_cpu_s": cpu_s,
        "sweep_steps_per_s": steps / sweep_s,
        "sweep_steps_per_s_per_core": steps / sweep_s / jobs,
        "sweep_steps_per_cpu_s": steps / cpu_s,
        "runs_per_min": len(rows) / sweep_s * 60.0,
        "peak_rss_mb": rss,
        "cli_250s_run_s": cli_s,
        "python_rk4_loop_250s_s": loop_s,
        "cli_vs_python_loop": loop_s / cli_s,
        "load_average_1min": load,
        "load_average_1min_after": os.getloadavg()[0],
        "target": dict(SWEEP_TARGET),
    }
    out["target_met"] = bool(
        out["cli_vs_python_loop"] >= SWEEP_TARGET["cli_vs_python_loop"]
        and out["sweep_steps_per_s_per_core"] >= SWEEP_TARGET["sweep_steps_per_s_per_core"]
        and rss["total_bound"] <= SWEEP_TARGET["peak_rss_mb"]
    )
    return out


def sweep_table(res: dict) -> str:
    """The sweep bench as a small human-readable table.

    Parameters
    ----------
    res : dict
        The result of :func:`bench_sweep`.

    Returns
    -------
    str
        The table's lines (no trailing newline).
    """
    t, rss = res["target"], res["peak_rss_mb"]
    return "\n".join(
        [
            f"sptoc bench --sweep: {res['runs']} runs of {res['run_duration_s']:g} s on "
            f"{res['jobs']} processes (load average {res['load_average_1min']:.1f} before, "
            f"{res['load_average_1min_after']:.1f} after)",
            f"  single run (this process)  {res['single_run_steps_per_s']:>14,.0f} steps/s",
            f"  sweep, end to end          {res['sweep_steps_per_s']:>14,.0f} steps/s "
            f"({res['sweep_steps_per_s_per_core']:,.0f} per core, "
            f"{res['runs_per_min']:,.0f} runs/min, {res['sweep_s']:.1f} s)",
            f"  sweep, per CPU second      {res['sweep_steps_per_cpu_s']:>14,.0f} steps/s "
            f"({res['sweep_cpu_s']:.1f} CPU s)",
            f"  peak resident memory       {rss['parent']:>10,.0f} MB here, "
            f"{rss['worker']:,.0f} MB the largest worker, at most {rss['total_bound']:,.0f} MB",
            f"  250 s run from the CLI     {res['cli_250s_run_s']:>10.2f} s, plain-Python RK4 "
            f"loop {res['python_rk4_loop_250s_s']:.2f} s: {res['cli_vs_python_loop']:.1f}x",
            f"  targets >= {t['cli_vs_python_loop']:g}x, >= "
            f"{t['sweep_steps_per_s_per_core']:,.0f} steps/s per core and <= "
            f"{t['peak_rss_mb']:,.0f} MB: {'met' if res['target_met'] else 'NOT met'}",
        ]
    )


def controller_costs(
    names: tuple[str, ...],
    scenario: str = "sptoc-3v",
    steps: int = 250_000,
    repeats: int = 3,
    jit: bool = True,
) -> dict:
    """The compiled closed loop of a scenario with each named controller in turn.

    Same plant, same run, measured in the same process; SPTOC is added when not named.

    Parameters
    ----------
    names : tuple of str
        Controller names: registered ones or plug-in specs (:mod:`sptoc.plugins`).
    scenario : str
        The named scenario whose first run is timed.
    steps : int
        Samples of each run.
    repeats : int
        Runs per controller; the best is reported.
    jit : bool
        Time the compiled C (True) or the CasADi VM.

    Returns
    -------
    dict
        scenario, steps, jit, cost_target and rows: name -> fast_steps_per_s, ns_per_step,
        cost_vs_sptoc (its cost per step over SPTOC's), within_target.

    Raises
    ------
    InputError
        For an unknown controller, or ``steps`` or ``repeats`` outside its range.
    """
    from sptoc.registry import controller_entry

    for name in names:
        controller_entry(name)
    limits.check("bench_samples", steps, "steps")
    limits.check("repeats", repeats, "repeats")
    order = ("sptoc", *(n for n in names if n != "sptoc"))
    rates = {}
    for name in order:
        su = build(_run(scenario, steps).with_(controller=name))
        fastpath.run_fast(su, jit=jit)  # build (cached) outside the timing
        rates[name] = _best_rate(lambda su=su: fastpath.run_fast(su, jit=jit), su.n + 1, repeats)
    base = rates["sptoc"]
    rows = {
        name: {
            "fast_steps_per_s": rate,
            "ns_per_step": 1e9 / rate,
            "cost_vs_sptoc": base / rate,
            "within_target": base / rate <= COST_TARGET,
        }
        for name, rate in rates.items()
    }
    return {
        "scenario": scenario,
        "steps": steps,
        "jit": jit,
        "cost_target": COST_TARGET,
        "rows": rows,
    }


def costs_table(res: dict) -> str:
    """The controllers' costs as a small human-readable table.

    Parameters
    ----------
    res : dict
        The result of :func:`controller_costs`.

    Returns
    -------
    str
        The table's lines (no trailing newline).
    """
    w = max(12, *(len(name) + 2 for name in res["rows"]))  # a plug-in's spec may be long
    lines = [
        f"sptoc bench --controllers: {res['scenario']}, compiled "
        f"({'JIT, C' if res['jit'] else 'CasADi VM'}), {res['steps']:,} samples",
        f"  {'controller':<{w}}{'steps/s':>14}{'ns/step':>10}{'cost / SPTOC':>14}",
    ]
    for name, row in res["rows"].items():
        lines.append(
            f"  {name:<{w}}{row['fast_steps_per_s']:>14,.0f}{row['ns_per_step']:>10.0f}"
            f"{row['cost_vs_sptoc']:>13.2f}x"
        )
    lines.append(f"  target: at most {res['cost_target']:g}x SPTOC's cost per step")
    return "\n".join(lines)
