"""``sptoc verify --map`` on a real rudder (:mod:`sptoc.verify.realmap`): the options, the folder.

With --rudder-rate-max R1,R2,... (deg/s), --servo-lag S (s), --heading-noise-deg, --rate-noise-deg-s
(standard deviations) and --seeds N (default 5, used with noise), the map's cells run on that
rudder and sensors and each cell's optimum is the certified optimum of its own rudder. DIR/map.json:
``rates_deg_s``, ``rudder`` (lag, noise, seeds), ``cells`` (the ideal map's keys, medians over the
seeds with noise, plus the rudder and noise, ``reversals_per_s`` and ``rudder_rate_rms_deg_s`` after
band entry and, with noise, ``noise``: the worst over the seeds and each seed), ``optima`` (with
their rate and lag), ``summary`` (per rate and controller: the worst ratio and the cells that
settle); the heat maps of each rate in DIR/rate-R/ (``ideal`` for no rate limit). Every option is
checked before any run (exit 2 with the reason). None of them given: the ideal map, unchanged.
"""

from __future__ import annotations

import sys

from sptoc.cli import outputs
from sptoc.cli.common import dumps, ranged
from sptoc.errors import InputError

#: the options of the real-rudder map (their argparse destinations)
OPTIONS = ("rudder_rates", "servo_lag", "heading_noise_deg", "rate_noise_deg_s", "seeds")


def add_rudder_arguments(p) -> None:
    g = p.add_argument_group("the gap map on a real rudder (--map with any of these)")
    g.add_argument(
        "--rudder-rate-max",
        dest="rudder_rates",
        metavar="DEG_S,...",
        help="rudder rate limits (deg/s): one layer of cells per rate (default: none)",
    )
    g.add_argument(
        "--servo-lag", type=ranged("servo_lag_s"), metavar="S", help="servo lag T_s (s; 0)"
    )
    g.add_argument(
        "--heading-noise-deg",
        type=ranged("noise_deg"),
        metavar="DEG",
        help="heading sensor noise, standard deviation (deg; 0)",
    )
    g.add_argument(
        "--rate-noise-deg-s",
        type=ranged("noise_deg_s"),
        metavar="DEG_S",
        help="yaw-rate sensor noise, standard deviation (deg/s; 0)",
    )
    g.add_argument(
        "--seeds",
        type=ranged("noise_seeds"),
        metavar="N",
        help="noise seeds per controller and cell (default 5; with noise)",
    )


def asked(args) -> bool:
    """Whether any real-rudder option is given (else the ideal map runs, unchanged)."""
    return any(getattr(args, o, None) is not None for o in OPTIONS)


def rudder_inputs(args, plant: str, names, steps, volts):
    """(rates, Rudder) checked before any work: the rates a comma list in their range, the lag,
    noise and seeds in theirs, and the servo one the simulator accepts at every voltage."""
    from sptoc import limits
    from sptoc.runsetup import build
    from sptoc.verify.gap import Case
    from sptoc.verify.realmap import SEEDS, Rudder, RudderCase, check_rudder

    rates: tuple[float | None, ...] = (None,)
    if args.rudder_rates is not None:
        try:
            rates = tuple(float(v) for v in args.rudder_rates.split(",") if v.strip())
        except ValueError:
            raise InputError(
                f"--rudder-rate-max {args.rudder_rates!r}: expected numbers (deg/s) separated "
                "by commas"
            ) from None
        if not rates:
            raise InputError(f"--rudder-rate-max {args.rudder_rates!r}: empty list; give R1,R2")
        for r in rates:
            limits.check("rudder_rate_deg_s", r, "--rudder-rate-max")
    rudder = Rudder(
        rates[0],
        args.servo_lag or 0.0,
        args.heading_noise_deg or 0.0,
        args.rate_noise_deg_s or 0.0,
        SEEDS if args.seeds is None else args.seeds,
    )
    check_rudder(
        rates, rudder.lag_s, rudder.heading_noise_deg, rudder.rate_noise_deg_s, rudder.seeds
    )
    for r in rates:
        for v in volts:
            at = Rudder(r, rudder.lag_s, rudder.heading_noise_deg, rudder.rate_noise_deg_s)
            build(RudderCase(Case(plant, v, steps[0]), at).scenario(names[0]))
    return rates, rudder


def folder(rate: float | None) -> str:
    """The heat maps' sub-folder of one rate: ``rate-30`` (deg/s), ``ideal``."""
    return "ideal" if rate is None else f"rate-{rate:g}"


def run_rudder_map(args, plant: str, names, steps, volts) -> int:
    from sptoc import folderlock
    from sptoc.executor import open_executor
    from sptoc.reproduction import mapfigure
    from sptoc.verify.gapmap import SETTINGS
    from sptoc.verify.realmap import rudder_map

    rates, rudder = rudder_inputs(args, plant, names, steps, volts)
    with (
        open_executor(args.jobs, args.scheduler) as ex,
        folderlock.held(args.out, "--out", "verify --map"),
    ):
        m = rudder_map(
            plant, names, steps, volts, rates, rudder, ex, args.n, SETTINGS, not args.cold,
            not args.quiet,
        )  # fmt: skip
        doc = m.as_json()
        with outputs.staged_dir(args.out) as tmp:
            (tmp / "map.json").write_text(dumps(doc), encoding="utf-8")
            for r in rates:
                (tmp / folder(r)).mkdir()
                mapfigure.write(m.layer(r), tmp / folder(r))
    say = lambda text: print(f"sptoc verify --map: {text}", file=sys.stderr)  # noqa: E731
    for f in m.failures:
        say(f"FAILED: {f}")
    for r in rates:
        for ctrl, s in m.summary(r).items():
            worst = "none" if s["worst_ratio"] is None else f"{s['worst_ratio']:.4f}"
            say(
                f"{folder(r):10s} {ctrl:8s} worst ratio {worst}, "
                f"{s['settled']} of {s['cells']} cells settle"
            )
    say(
        f"{doc['certified']} of {len(m.optima)} optima certified; wall {m.wall_s:.1f} s on "
        f"{m.workers} workers; wrote {args.out / 'map.json'} and the heat maps of "
        + ", ".join(folder(r) for r in rates)
    )
    return 0 if m.ok else 1
