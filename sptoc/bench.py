"""Steps per second of the two simulation paths, side by side in one process (``sptoc bench``).

The closed loop is a scenario's first run (default ``sptoc-3v``: SPTOC on WL-3 at 3 V). The
reference path runs a shorter run (default 20 000 samples) and the compiled path the full one
(default 250 000 samples, the 250 s run at Ts = 1 ms of the issue); a run shorter than the
scenario's step time has its step moved to the middle of the run, so that both runs contain a
step response. The per-sample work of both paths does not depend on the state (neither branches
in Python on a signal value), so the two rates compare the same work.

Each rate is the best of ``repeats`` runs, timed end to end as a user calls them
(:func:`sptoc.simulation.run_reference`, :func:`sptoc.fastpath.run_fast`: tracing the sample,
the rollout and the Result; the build is cached). ``build_s`` is the build of the compiled path
(hoisting, mapaccum, C compilation) from scratch, timed apart. With the JIT the CasADi VM is
measured too (``vm_steps_per_s``), and both paths are checked to agree on the short run.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

from sptoc import fastpath, limits
from sptoc.scenarios import get_scenario
from sptoc.simulation import build, run_reference

#: The issue's target: the compiled path's rate and its ratio to the reference path's.
TARGET = {"fast_steps_per_s": 500_000.0, "ratio": 20.0}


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


def bench(
    scenario: str = "sptoc-3v",
    steps: int = 250_000,
    reference_steps: int = 20_000,
    repeats: int = 3,
    jit: bool = True,
) -> dict:
    """Measure both paths; the keys are those of ``sptoc bench --json`` (see the module doc)."""
    limits.check("bench_samples", steps, "steps")
    limits.check("bench_samples", reference_steps, "reference_steps")
    limits.check("repeats", repeats, "repeats")
    su_ref, su_fast = build(_run(scenario, reference_steps)), build(_run(scenario, steps))
    n_ref, n_fast = su_ref.n + 1, su_fast.n + 1

    ref = run_reference(su_ref)
    reference_rate = _best_rate(lambda: run_reference(su_ref), n_ref, repeats)

    start = time.perf_counter()
    tr = fastpath.trace(su_fast)
    trace_s = time.perf_counter() - start
    built = fastpath.compiled(tr, jit, fresh=True)
    fast_rate = _best_rate(lambda: fastpath.run_fast(su_fast, jit=jit), n_fast, repeats)
    out = {
        "scenario": scenario,
        "reference_steps_per_s": reference_rate,
        "fast_steps_per_s": fast_rate,
        "ratio": fast_rate / reference_rate,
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
            "compiler": fastpath.compiler(),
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
    out["target"] = dict(TARGET)
    out["target_met"] = bool(
        fast_rate >= TARGET["fast_steps_per_s"] and out["ratio"] >= TARGET["ratio"]
    )
    return out


def table(res: dict) -> str:
    """The measurement as a small human-readable table."""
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
    lines = [
        f"sptoc bench: {res['scenario']}, best of {res['repeats']}, {res['nproc']} CPUs",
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
    return "\n".join(lines)
