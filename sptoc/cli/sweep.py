"""Run many closed-loop runs: a base run (--scenario NAME and any 'sptoc simulate' option; a
multi-run scenario gives its first run) over a grid (--grid FIELD=V1,V2,...; repeatable; the
product is run) and/or random draws (--random FIELD=uniform:LO:HI, or FIELD=integers:LO:HI for
whole numbers LO..HI; repeatable; --n draws from --seed; every grid point runs the same draws),
or a TOML spec (--spec FILE, or --spec NAME of a spec shipped in sptoc/specs/: montecarlo; --n
and --seed, when given, replace the spec's).

FIELD is a field of a scenario (step_deg, volt, speed_m_s, b_scale, T_scale, disturbance,
dist_t, dist_deg, rudder_rate_max_deg_s, servo_lag_s, heading_noise_deg, rate_noise_deg_s,
quantisation_deg, delay_samples, sensor_seed, controller, plant, duration, ...) or readings.NAME.
--seed seeds the draws and is the base's sensor_seed: every run meets the same sensor noise
(common random numbers) unless sensor_seed is swept.
--out DIR writes DIR/runs.json ({"spec": ..., "runs": [...]}: one row per run, its varied inputs
and its metrics, "undefined" naming why a metric is null) and DIR/runs.csv (the same rows),
atomically after each batch; run again with the same spec and --out, a killed sweep goes on
where it stopped; one sweep at a time writes DIR (a second exits 2 naming the first's pid).
Runs on --jobs local processes, or on the Dask cluster at --scheduler ADDRESS (pip install
'sptoc[cluster]'). Progress and ETA on stderr; at the end, the peak resident
memory of this process and of its largest worker."""

from __future__ import annotations

import argparse
import sys
import time

from sptoc.cli import outputs
from sptoc.cli.common import dumps, ranged
from sptoc.cli.simulate import add_run_arguments, scenario_from_args
from sptoc.errors import InputError


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer seed") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: the seed must be >= 0")
    return value


def add_arguments(p):
    add_run_arguments(p)
    p.add_argument(
        "--grid", action="append", default=[], metavar="FIELD=V1,V2,...", help="a grid axis"
    )
    p.add_argument(
        "--random",
        action="append",
        default=[],
        metavar="FIELD=uniform:LO:HI",
        help="a field drawn at random (--n draws); integers:LO:HI draws whole numbers",
    )
    p.add_argument(
        "--n", type=ranged("runs"), metavar="N", help="random draws (default 1, or the spec's)"
    )
    p.add_argument(
        "--seed",
        type=_seed,
        metavar="S",
        help="seed of the draws and of every run's sensor noise (grid sensor_seed for others; "
        "default 0, or the spec's)",
    )
    p.add_argument(
        "--spec",
        metavar="FILE|NAME",
        help="the sweep as a TOML file, or a bundled spec by name (montecarlo)",
    )
    p.add_argument("--out", required=True, metavar="DIR", help="folder of runs.json, runs.csv")
    p.add_argument("--jobs", type=ranged("jobs"), default=1, metavar="N", help="processes")
    p.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (tcp://host:8786)")
    p.add_argument("--keep-trajectories", action="store_true", help="rows carry their signals")
    p.add_argument("--yes", action="store_true", help=f"allow more than {1_000_000:,} runs")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.add_argument(
        "--report",
        action="store_true",
        help="also each run's adjusting time over the certified optimum of its heading change, "
        "per controller (DIR/montecarlo.json and figures; the step on a lattice)",
    )


def _pairs(items: list[str], option: str) -> list[tuple[str, str]]:
    out = []
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise InputError(f"{option} {item!r}: expected FIELD=VALUE")
        out.append((key.strip(), value))
    return out


def spec_from_args(args):
    from sptoc.sweep import SweepSpec, Uniform, parse_value, spec_from_toml

    if args.spec:
        if args.grid or args.random:
            raise InputError("--spec FILE holds the grid and the draws: give no --grid/--random")
        given = {k: v for k, v in (("n", args.n), ("seed", args.seed)) if v is not None}
        return spec_from_toml(
            args.spec, path=args.path, keep_trajectories=args.keep_trajectories, **given
        )
    grid = []
    for name, text in _pairs(args.grid, "--grid"):
        values = [v for v in text.split(",") if v.strip()]
        if not values:
            raise InputError(f"--grid {name}=: empty list of values; give V1,V2,...")
        grid.append((name, tuple(parse_value(name, v) for v in values)))
    rand = tuple(Uniform.parse(k, v) for k, v in _pairs(args.random, "--random"))
    base = scenario_from_args(args).with_(sweep=())
    n, seed = 1 if args.n is None else args.n, 0 if args.seed is None else args.seed
    return SweepSpec(base, tuple(grid), rand, n, seed, args.path, args.keep_trajectories)


def _progress(quiet: bool, start: float, skipped: int):
    def report(rows, n_done, n_total):
        if quiet:
            return
        ran = n_done - skipped
        rate = ran / max(time.perf_counter() - start, 1e-9)
        eta = (n_total - n_done) / rate if rate > 0 else float("inf")
        print(
            f"sptoc sweep: {n_done}/{n_total} runs, {rate * 60:,.0f} runs/min, ETA {eta:.0f} s",
            file=sys.stderr,
        )

    return report


def run(args) -> int:
    from sptoc import folderlock
    from sptoc.executor import open_executor, peak_rss_mb
    from sptoc.simulation import PATHS, build
    from sptoc.sweep import load_rows, run_sweep, tasks, to_csv

    if args.path not in PATHS:
        raise InputError(f"unknown --path {args.path!r}; choose one of: {', '.join(PATHS)}")
    out = outputs.output_dir(args.out, "--out")
    spec = spec_from_args(args).check(yes=args.yes)
    todo = tasks(spec)  # every run's scenario checked before any work
    build(todo[0].scenario)  # and the plant-dependent checks of the first
    if args.report:
        from sptoc.verify.montecarlo import check

        check(spec)  # at most MAX_OPTIMA heading changes to solve

    def write(rows, n_done, n_total):
        doc = {"spec": spec.to_dict(), "runs": rows}
        with outputs.atomic(out / "runs.json") as tmp:
            tmp.write_text(dumps(doc), encoding="utf-8")
        with outputs.atomic(out / "runs.csv") as tmp:
            tmp.write_text(to_csv(rows), encoding="utf-8")
        say(rows, n_done, n_total)

    # the executor first: an unreachable scheduler is refused before the folder is made; then
    # the folder's lock (one writer), then what an earlier run of the spec left there
    with open_executor(args.jobs, args.scheduler) as ex, folderlock.held(out, "--out", "sweep"):
        done = load_rows(out / "runs.json", spec)
        say = _progress(args.quiet, time.perf_counter(), len(done))
        if done and not args.quiet:
            print(f"sptoc sweep: resuming, {len(done)} of {len(todo)} runs done", file=sys.stderr)
        start = time.perf_counter()
        rows = run_sweep(spec, ex, done, write)
        sweep_s = time.perf_counter() - start
        if len(done) == len(todo):
            write(rows, len(rows), len(rows))
        code = report(spec, ex, rows, out, args.quiet, sweep_s) if args.report else 0
    undefined = sum(1 for r in rows if r["adjusting_time_s"] is None)
    if undefined:
        print(
            f"sptoc sweep: {undefined} of {len(rows)} runs have no adjusting time (null in "
            "runs.json, the reason under 'undefined'): they never settle in their run; "
            "lengthen --duration",
            file=sys.stderr,
        )
    rss = peak_rss_mb(args.jobs)
    print(
        f"wrote {out / 'runs.json'} and {out / 'runs.csv'} ({len(rows)} runs); peak resident "
        f"memory {rss['parent']:,.0f} MB here, {rss['worker']:,.0f} MB the largest worker",
        file=sys.stderr,
    )
    return code


def report(spec, ex, rows, out, quiet: bool, sweep_s: float) -> int:
    """The --report of a finished sweep: the optima (those of an earlier report of the same
    spec in DIR/montecarlo.json are kept), montecarlo.json, the figures, a table."""
    from sptoc.reproduction.montecarlo import draw
    from sptoc.verify.montecarlo import known_optima, montecarlo

    def say(what: str) -> None:
        if not quiet:
            print(f"sptoc sweep: {what}", file=sys.stderr, flush=True)

    known = known_optima(out / "montecarlo.json", spec)
    mc = montecarlo(spec, ex, rows, say, known, sweep_s)
    with outputs.atomic(out / "montecarlo.json") as tmp:
        tmp.write_text(dumps(mc.as_json()), encoding="utf-8")
    figures = draw(mc, out)
    print(table(mc), file=sys.stderr)
    for f in mc.failures:
        print(f"sptoc sweep: FAILED: {f}", file=sys.stderr)
    print(
        f"wrote {out / 'montecarlo.json'} and {len(figures)} figure files; sweep "
        f"{sweep_s:.0f} s, optima {mc.optima_s:.0f} s on {mc.workers} workers",
        file=sys.stderr,
    )
    return 0 if mc.ok else 1


def _num(x, fmt: str) -> str:
    return "-" if x is None else format(x, fmt)


def table(mc) -> str:
    """Per controller: failure rate, the ratio to the optimum and the overshoot (median, p95,
    worst)."""
    lines = [
        f"  {'controller':<10}{'runs':>6}{'fail %':>8}{'never':>7}{'over':>6}"
        f"{'ratio med':>11}{'p95':>8}{'worst':>8}{'overshoot med':>15}{'p95':>8}{'worst':>8}"
    ]
    for s in mc.stats:
        r, o = s.ratio, s.overshoot_deg
        lines.append(
            f"  {s.controller:<10}{s.runs:>6}{100 * s.failure_rate:>8.1f}{s.never_settles:>7}"
            f"{s.overshoots:>6}{_num(r.median, '.3f'):>11}{_num(r.p95, '.3f'):>8}"
            f"{_num(r.worst, '.3f'):>8}{_num(o.median, '.3f'):>15}{_num(o.p95, '.3f'):>8}"
            f"{_num(o.worst, '.3f'):>8}"
        )
    lines.append(
        "  ratio: 2 % adjusting time / certified optimum of the same step (runs that settle); "
        "overshoot in deg; fail: never settles or overshoot beyond the 2 % band"
    )
    return "\n".join(lines)
