"""``sptoc verify --map``: the certified gap map (:mod:`sptoc.verify.gapmap`) as a folder.

DIR/map.json, and DIR/gapmap-CONTROLLER.png and .svg (the heat maps of
:mod:`sptoc.reproduction.mapfigure`, one colour scale for all). map.json: ``cells`` (one per
controller and cell: plant, controller, volt, step_deg, controller_s, optimal_s, ratio,
overshoot_deg, rudder_reversals_in_band, certified, reason where a value is missing), ``optima``
(one per cell: the optimum's time, switch times, IPOPT status and iterations, solve seconds, CPU
seconds, certificate verdict, ``method`` (direct or structured, ``--method direct|auto``) and
``fallback_reason``), the map's wall time and workers, failures, ok. The folder's files
appear together (:func:`sptoc.cli.outputs.staged_dir`); one map at a time writes DIR
(:mod:`sptoc.folderlock`: a second exits 2 naming the first's pid). On a real rudder and noisy
sensors (--rudder-rate-max, --servo-lag, --heading-noise-deg, --rate-noise-deg-s, --seeds):
:mod:`sptoc.cli.realmap`.
"""

from __future__ import annotations

import sys

from sptoc.cli import outputs, realmap
from sptoc.cli.common import dumps, ranged
from sptoc.errors import InputError


def add_map_arguments(p) -> None:
    g = p.add_argument_group("the gap map (--map)")
    g.add_argument("--map", action="store_true", help="the certified gap map (writes --out DIR)")
    g.add_argument("--plant", default="wl3", metavar="NAME", help="plant of the map (wl3)")
    g.add_argument("--controllers", metavar="A,B", help="controllers (default: every registered)")
    g.add_argument("--steps", metavar="DEG,...", help="steps (default 2,5,...,180 deg)")
    g.add_argument("--volts", metavar="V,...", help="propeller voltages (default 1,2,3,4,5 V)")
    g.add_argument("--jobs", type=ranged("jobs"), default=2, metavar="N", help="processes (2)")
    g.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (tcp://host:8786)")
    g.add_argument("--cold", action="store_true", help="no warm starts (to measure them)")
    add_method_argument(g)
    outputs.add_dir_argument(p, "--out", None, "folder of map.json and the heat maps")
    realmap.add_rudder_arguments(p)


def add_method_argument(p) -> None:
    """``--method direct|structured|auto`` (checked by :func:`sptoc.verify.structured.check_method`
    before any work: exit 2 with the reason)."""
    p.add_argument(
        "--method",
        default="direct",
        metavar="M",
        help="how each optimum is solved: direct (the default), structured (the switching-time "
        "solver from the arcs of a certified neighbour or the guess), auto (structured where a "
        "certified neighbour exists, else direct; direct on a fallback)",
    )


def _numbers(text: str | None, option: str, default) -> tuple[float, ...]:
    if text is None:
        return tuple(default)
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        raise InputError(f"{option} {text!r}: expected numbers separated by commas") from None
    if not values:
        raise InputError(f"{option} {text!r}: empty list; give V1,V2,...")
    return values


def map_inputs(args):
    """(plant, controllers, steps, volts) checked before any work: names in the registry, every
    voltage inside the plant's propeller table."""
    from sptoc import registry
    from sptoc.runsetup import build
    from sptoc.verify.gap import CONTROLLERS, Case
    from sptoc.verify.gapmap import STEPS_DEG, VOLTS, check_axes, check_method

    check_method(args.method)
    plant = registry.lookup(registry.PLANTS, "plant", args.plant).name
    names = CONTROLLERS if args.controllers is None else tuple(args.controllers.split(","))
    for name in names:
        registry.controller_entry(name)
    steps = _numbers(args.steps, "--steps", STEPS_DEG)
    volts = _numbers(args.volts, "--volts", VOLTS)
    try:
        check_axes(steps, volts)
        for v in volts:
            build(Case(plant, v, steps[0]).scenario(names[0]))
    except InputError as exc:
        raise InputError(f"--steps/--volts: {exc}") from None
    return plant, tuple(names), steps, volts


def run_map(args) -> int:
    from sptoc import folderlock
    from sptoc.executor import open_executor
    from sptoc.verify.gapmap import SETTINGS, gap_map

    if args.out is None:
        raise InputError("--map writes its files to a folder: give --out DIR")
    if args.json is not None or args.quick:
        raise InputError("--map writes DIR/map.json: give neither --json nor --quick with it")
    plant, names, steps, volts = map_inputs(args)
    if realmap.asked(args):
        if args.method != "direct":
            raise InputError(
                f"--method {args.method}: the real-rudder map solves its optima by the direct "
                "method only; leave --method out or give --method direct"
            )
        return realmap.run_rudder_map(args, plant, names, steps, volts)
    from sptoc.reproduction import mapfigure

    with (
        open_executor(args.jobs, args.scheduler) as ex,
        folderlock.held(args.out, "--out", "verify --map"),
    ):
        m = gap_map(
            plant,
            names,
            steps,
            volts,
            ex,
            args.n,
            SETTINGS,
            not args.cold,
            not args.quiet,
            args.method,
        )
        doc = m.as_json()
        with outputs.staged_dir(args.out) as tmp:
            (tmp / "map.json").write_text(dumps(doc), encoding="utf-8")
            figures = mapfigure.write(m, tmp)
    summary(m)
    print(
        f"wrote {args.out / 'map.json'} and {len(figures)} heat maps "
        f"({', '.join(mapfigure.stem(c) for c in m.controllers)}: .png, .svg)",
        file=sys.stderr,
    )
    return 0 if m.ok else 1


def summary(m) -> None:
    """Ratio ranges, the worst cells, the cells without a number and the wall time, on stderr."""
    say = lambda text: print(f"sptoc verify --map: {text}", file=sys.stderr)  # noqa: E731
    for f in m.failures:
        say(f"FAILED: {f}")
    for ctrl in m.controllers:
        span = m.ratio_range(ctrl)
        rows = [c for c in m.cells if c.controller == ctrl and c.ratio is not None]
        if span is None:
            say(f"{ctrl:8s} no cell with a ratio")
            continue
        worst = max(rows, key=lambda c: c.ratio)
        say(
            f"{ctrl:8s} time / optimum {span[0]:.4f} .. {span[1]:.4f} over {len(rows)} cells; "
            f"worst {worst.step_deg:g} deg {worst.volt:g} V"
        )
    for o in m.optima:
        if not o.certified:
            say(f"no optimum: {o.volt:g} V {o.step_deg:g} deg: {o.reason}")
    blank = [c for c in m.cells if c.controller_s is None]
    for c in blank:
        say(f"no number: {c.controller} {c.volt:g} V {c.step_deg:g} deg: {c.reason}")
    doc = m.as_json()
    say(
        f"{len(m.optima)} cells x {len(m.controllers)} controllers on {m.plant}: "
        f"{doc['certified']} optima certified, {len(m.optima) - doc['certified']} not; "
        f"optimum solves {doc['optimum_solve_s_total']:.1f} s "
        f"({doc['optimum_cpu_s_total']:.1f} s CPU), {doc['ipopt_iterations_total']} IPOPT "
        f"iterations ({'warm-started' if m.warm else 'cold'}), simulations "
        f"{doc['simulate_s_total']:.1f} s ({doc['simulate_cpu_s_total']:.1f} s CPU); "
        f"wall {m.wall_s:.1f} s on {m.workers} workers"
    )
