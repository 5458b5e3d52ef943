"""The optimality gap of every controller against the true optimum, with pass/fail checks.

For the paper's cases (30 deg at 1, 3, 5 V, as in Table 8) and a sweep through them (steps of 5 to
150 deg at 3 V, 2 and 4 V at 30 deg), on the Nomoto and the WL-3 plant: the optima of the adjusting
and the rest metric (CasADi/IPOPT, certified), each controller (toc, rtoc, mc-adrc, sptoc, and sytoc
beyond the paper) simulated on the same plant, and the ratio of its time to the optimum of the same
metric (adjusting: the paper's 2 % adjusting time; rest: the time from which the state stays in the
rest box |psi_e| <= 2 % of the step, |r| <= 2 % of K delta_max). Also the closed-form check of the
Nomoto rest-to-rest optimum and the convergence of the direct method in N.

JSON: rows (plant, controller, volt, step_deg, metric, controller_s, optimal_s, ratio, ok,
overshoot_deg, rudder_effort (deg s), optimal_rudder_effort, note), optima (each with its
certificate verdict), checks, convergence, failures, ok. Exit 1 if any check fails (a controller
faster than the optimum, a certificate that does not hold). A row without a number (a controller
that never keeps the band within the run: data, not a failure) is named on stderr with its note.
--quick: 3 V, 30 deg only (the tests' set, well under a minute); the full run takes a few
minutes. Progress on stderr.

--map: the certified gap map instead, every controller over steps 2 ... 180 deg x 1 ... 5 V on one
plant (--plant), each cell's optimum (minimum 2 % adjusting time) solved, certified and
warm-started from the previous voltage's, on --jobs processes or a Dask cluster (--scheduler);
writes --out DIR/map.json (see sptoc.cli.gapmap). Exit 1 if a controller beats a certified
optimum; a cell without a number says why (reason)."""

from __future__ import annotations

import sys
import time

from sptoc.cli.common import add_json_arg, ranged, write_json
from sptoc.cli.gapmap import add_map_arguments, run_map
from sptoc.errors import InputError


def add_arguments(p):
    p.add_argument("--quick", action="store_true", help="the reduced set: 3 V, 30 deg, both plants")
    p.add_argument(
        "--n",
        type=ranged("intervals"),
        default=100,
        metavar="N",
        help="intervals of the direct method (default 100)",
    )
    add_json_arg(p)
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    add_map_arguments(p)


def run(args) -> int:
    if args.map:
        return run_map(args)
    if args.method != "direct":
        raise InputError("--method is for the gap map's optima: give it with --map")
    from sptoc.verify.gap import PAPER_CASES, QUICK_CASES, SWEEP_CASES, stderr_progress
    from sptoc.verify.suite import verify

    start = time.perf_counter()
    progress = None if args.quiet else stderr_progress("sptoc verify")
    cases = QUICK_CASES if args.quick else PAPER_CASES + SWEEP_CASES
    out = verify(cases, n=args.n, quick=args.quick, progress=progress)
    out["elapsed_s"] = time.perf_counter() - start
    write_json(out, args.json)
    for f in out["failures"]:
        print(f"sptoc verify: FAILED: {f}", file=sys.stderr)
    spans: dict = {}
    for r in out["rows"]:
        if r["ratio"] is not None:
            lo, hi = spans.get((r["controller"], r["metric"]), (float("inf"), 0.0))
            spans[(r["controller"], r["metric"])] = (min(lo, r["ratio"]), max(hi, r["ratio"]))
    for (ctrl, metric), (lo, hi) in sorted(spans.items()):
        print(
            f"sptoc verify: {ctrl:8s} {metric:9s} time / optimum {lo:.4f} .. {hi:.4f}",
            file=sys.stderr,
        )
    blank = [r for r in out["rows"] if r["ratio"] is None]
    for r in blank:
        print(
            f"sptoc verify: no number: {r['plant']} {r['volt']:g} V {r['step_deg']:g} deg "
            f"{r['controller']} {r['metric']}: {r['note']}",
            file=sys.stderr,
        )
    print(
        f"sptoc verify: {len(out['rows'])} rows"
        + (f" ({len(blank)} without a number, listed above)" if blank else "")
        + ", "
        f"{len(out['optima'])} optima, checks {'ok' if out['ok'] else 'FAILED'} "
        f"({out['elapsed_s']:.0f} s)",
        file=sys.stderr,
    )
    return 0 if out["ok"] else 1
