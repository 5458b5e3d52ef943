"""Steps per second of the two simulation paths, measured side by side in this process.

The closed loop is SPTOC on WL-3 at 3 V (scenario sptoc-3v; --scenario picks another). The
reference path (the readable Python loop) runs --reference-steps samples, the compiled path
(CasADi, JIT-compiled with the system C compiler unless --no-jit) runs --steps samples; each rate
is the best of --repeats runs. The build of the compiled path is timed apart (build_s).

A table goes to stderr. JSON keys: reference_steps_per_s, fast_steps_per_s, ratio, build_s,
jit, steps, reference_steps, nproc, machine, vm_steps_per_s (with the JIT), trace_s,
n_instructions (per sample), paths_max_heading_diff_rad (the paths' agreement on the short
run), target and target_met (>= 500 000 steps/s and >= 20x); the real rudder and sensors
(a rate-limited, lagging servo, heading and yaw-rate noise, quantisation, a delay) on the same
run: real_rudder (its settings), real_rudder_steps_per_s, real_rudder_ratio (to
fast_steps_per_s), real_rudder_target(_met) (>= 0.8), real_rudder_parts (each part alone:
steps_per_s, ratio); the controller's step alone: python_step_us, c_step_us, c_step_ratio,
c_step_max_rudder_diff_rad.

--controllers NAME,...: instead, the compiled rate of the scenario's closed loop with each named
controller beside SPTOC's, in the same process (JSON: scenario, steps, jit, cost_target, rows:
name -> fast_steps_per_s, ns_per_step, cost_vs_sptoc, within_target)."""

from __future__ import annotations

import argparse
import sys

from sptoc.cli.common import add_json_arg, ranged, write_json


def add_arguments(p):
    p.add_argument(
        "--scenario",
        default="sptoc-3v",
        metavar="NAME",
        help="the closed loop to time: a named scenario's first run (default sptoc-3v)",
    )
    p.add_argument(
        "--steps",
        type=ranged("bench_samples"),
        default=250_000,
        metavar="N",
        help="samples of the compiled path's run (default 250000)",
    )
    p.add_argument(
        "--reference-steps",
        type=ranged("bench_samples"),
        default=20_000,
        metavar="N",
        help="samples of the reference path's run (default 20000)",
    )
    p.add_argument(
        "--repeats",
        type=ranged("repeats"),
        default=3,
        metavar="N",
        help="runs per path; the best is reported (default 3)",
    )
    p.add_argument(
        "--no-jit",
        dest="jit",
        action="store_false",
        help="time the CasADi VM instead of the compiled C",
    )
    p.add_argument(
        "--sweep",
        type=ranged("runs"),
        metavar="RUNS",
        help="time a sweep of RUNS 30 s runs on every core instead, beside the single-run rate, "
        "and a 250 s CLI run against a plain-Python RK4 loop",
    )
    p.add_argument(
        "--controllers",
        type=_names,
        default=(),
        metavar="NAME,...",
        help="time the compiled loop with these controllers beside SPTOC (e.g. sytoc)",
    )
    add_json_arg(p)


def _names(text: str) -> tuple[str, ...]:
    from sptoc.errors import InputError
    from sptoc.registry import controller_entry

    names = tuple(n.strip() for n in text.split(",") if n.strip())
    try:
        for n in names:
            controller_entry(n)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return names


def run(args) -> int:
    from sptoc.bench import bench, controller_costs, costs_table, table
    from sptoc.scenarios import get_scenario

    get_scenario(args.scenario)  # an unknown name is refused before the timing starts
    if args.sweep is not None:
        from sptoc.bench import bench_sweep, sweep_table

        res = bench_sweep(args.sweep)
        print(sweep_table(res), file=sys.stderr)
        write_json(res, args.json)
        return 0

    if args.controllers:
        res = controller_costs(args.controllers, args.scenario, args.steps, args.repeats, args.jit)
        print(costs_table(res), file=sys.stderr)
        write_json(res, args.json)
        return 0
    res = bench(
        args.scenario,
        steps=args.steps,
        reference_steps=args.reference_steps,
        repeats=args.repeats,
        jit=args.jit,
    )
    print(table(res), file=sys.stderr)
    write_json(res, args.json)
    return 0
