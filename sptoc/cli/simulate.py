"""Simulate one closed-loop run: a named paper scenario (--scenario NAME, see --list) or a run
built from options. A scenario's values can be overridden by the same options. A scenario that
compares several runs (its sweep: perturbations, voltages, MC-ADRC beside SPTOC) runs them all.

Angles in degrees, times in seconds. JSON keys of one run: adjusting_time_s (2 %, from the
setpoint change), overshoot_deg, first_reversal_s, settle_to_rest_s, rudder_effort (deg s),
rudder_reversals, disturbance_peak_deg, the run's inputs under "inputs" and the plant's parameters
under "plant_parameters", the rudder that ran under "rudder" (rudder_rate_max_deg_s, servo_lag_s
and, under "from", where each came from: "command line", "scenario", "vehicle file" (the vehicle's
[rudder] rate_max, servo_lag: its default) or "ideal"); a metric that is undefined in the run is
null with its reason under "undefined". A multi-run scenario gives {"scenario": NAME, "runs":
[...]}."""

from __future__ import annotations

import argparse
import math
import sys

from sptoc.cli import outputs
from sptoc.cli.common import add_json_arg, add_speed_args, add_vehicle_arg, ranged, write_json
from sptoc.errors import InputError

#: Option -> Scenario field, for the plain overrides.
_OVERRIDES = {
    "plant": "plant",
    "controller": "controller",
    "step": "step_deg",
    "volt": "volt",
    "ts": "ts",
    "duration": "duration",
    "t_step": "t_step",
    "psi0": "psi0_deg",
    "substeps": "substeps",
    "disturbance": "disturbance",
    "dist_t": "dist_t",
    "dist_deg": "dist_deg",
    "b_scale": "b_scale",
    "t_scale": "T_scale",
    "self_tuning": "self_tuning",
    "rudder_rate_max": "rudder_rate_max_deg_s",
    "servo_lag": "servo_lag_s",
    "heading_noise_deg": "heading_noise_deg",
    "rate_noise_deg_s": "rate_noise_deg_s",
    "quantisation_deg": "quantisation_deg",
    "delay_samples": "delay_samples",
    "seed": "sensor_seed",
}
#: Runs with more samples than this report progress on stderr.
PROGRESS_SAMPLES = 50_000


def add_arguments(p):
    add_run_arguments(p)
    p.add_argument(
        "--list",
        action="store_true",
        help="list the plants, the controllers and the named scenarios, and exit",
    )
    p.add_argument(
        "--seed",
        type=ranged("seed"),
        metavar="S",
        help="seed of the sensor noise (default 0; the same seed, the same noise)",
    )
    add_json_arg(p)
    outputs.add_argument(
        p,
        "--csv",
        "csv",
        "write the sampled signals as CSV (degrees); "
        "a multi-run scenario writes FILE-1.csv, FILE-2.csv, ...",
    )
    outputs.add_argument(p, "--npz", "npz", "write the sampled signals as NPZ (SI units)")
    outputs.add_argument(
        p, "--plot", "plot", "plot heading, yaw rate, rudder and estimates", metavar="FILE.png"
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def add_run_arguments(p, path: str = "fast"):
    """The options that describe a run (``--scenario`` and its overrides, ``--path``): also
    the base of a sweep ('sptoc sweep')."""
    p.add_argument("--scenario", metavar="NAME", help="a named paper scenario (see --list)")
    p.add_argument("--plant", metavar="NAME", help="plant model (default wl3; see --list)")
    p.add_argument("--controller", metavar="NAME", help="controller (default sptoc; see --list)")
    add_heading_args(p)
    p.add_argument(
        "--ts", type=ranged("ts"), metavar="S", help="controller sample time (default 0.001 s)"
    )
    p.add_argument("--duration", type=ranged("duration"), metavar="S", help="end of the run (s)")
    p.add_argument(
        "--t-step", type=ranged("time_s"), metavar="S", help="time of the setpoint change (s)"
    )
    p.add_argument(
        "--substeps", type=ranged("substeps"), metavar="N", help="RK4 steps of the plant per sample"
    )
    p.add_argument(
        "--disturbance",
        action=argparse.BooleanOptionalAction,
        help="sea disturbance tau_rd = b (dist-deg) from --dist-t on",
    )
    p.add_argument(
        "--dist-t",
        type=ranged("time_s"),
        metavar="S",
        help="onset of the disturbance (default 150 s)",
    )
    p.add_argument(
        "--dist-deg",
        type=ranged("dist_deg"),
        metavar="DEG",
        help="disturbance as a rudder angle (default -5)",
    )
    p.add_argument(
        "--b-scale",
        type=ranged("model_scale"),
        metavar="X",
        help="controller's b~ = X b0 (perturbation)",
    )
    p.add_argument(
        "--T-scale",
        dest="t_scale",
        type=ranged("model_scale"),
        metavar="X",
        help="controller's T~ = X T0 (perturbation)",
    )
    p.add_argument(
        "--self-tuning",
        action=argparse.BooleanOptionalAction,
        help="schedule the controller on the measured speed (29), (36)",
    )
    p.add_argument(
        "--rudder-rate-max",
        type=ranged("rudder_rate_deg_s"),
        metavar="DEG_S",
        help="rudder rate limit (deg/s; default the vehicle file's [rudder] rate_max, else "
        "none, as in the paper): the rudder becomes a state of the plant",
    )
    p.add_argument(
        "--servo-lag",
        type=ranged("servo_lag_s"),
        metavar="S",
        help="first-order rudder servo lag T_s (s; default the vehicle file's [rudder] "
        "servo_lag, else 0: none): the rudder becomes a state",
    )
    p.add_argument(
        "--ideal-rudder",
        action="store_true",
        help="the paper's ideal rudder where no rudder option is given, even if the vehicle "
        "file has its own (rate_max, servo_lag)",
    )
    p.add_argument(
        "--heading-noise-deg",
        type=ranged("noise_deg"),
        metavar="DEG",
        help="heading sensor noise, standard deviation (deg; default 0)",
    )
    p.add_argument(
        "--rate-noise-deg-s",
        type=ranged("noise_deg_s"),
        metavar="DEG_S",
        help="yaw-rate sensor noise, standard deviation (deg/s; default 0)",
    )
    p.add_argument(
        "--quantisation-deg",
        type=ranged("noise_deg"),
        metavar="DEG",
        help="heading sensor resolution (deg; default 0: exact)",
    )
    p.add_argument(
        "--delay-samples",
        type=ranged("delay_samples"),
        metavar="K",
        help="measurement delay (samples; default 0)",
    )
    p.add_argument(
        "--reading",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override a reading of sptoc/readings.py, e.g. controller_units=deg (repeatable)",
    )
    add_vehicle_arg(p)
    p.add_argument(
        "--path",
        default=path,
        metavar="{reference,fast}",
        help=f"simulation path (default {path})",
    )


def add_heading_args(p):
    """--step, --volt, the speed and --psi0: the heading change of a run (also 'sptoc optimum')."""
    p.add_argument(
        "--step",
        type=ranged("step_deg"),
        metavar="DEG",
        help="heading step psi_d - psi0 (deg; default 30); the turn made is the step wrapped "
        "to (-180, 180] deg",
    )
    p.add_argument(
        "--volt", type=ranged("volt"), metavar="V", help="propeller input voltage (default 3)"
    )
    add_speed_args(p)
    p.add_argument(
        "--psi0", type=ranged("heading_deg"), metavar="DEG", help="initial heading (deg)"
    )


def _readings(base, items):
    from dataclasses import fields

    from sptoc.readings import CHOICES

    kw = {}
    names = [f.name for f in fields(base)]
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or key not in names:
            raise InputError(
                f"--reading {item!r}: expected FIELD=VALUE with FIELD one of {', '.join(names)}"
            )
        if value not in CHOICES[key]:
            raise InputError(f"--reading {key}={value!r}: choose one of {', '.join(CHOICES[key])}")
        kw[key] = value
    return base.with_(**kw)


def scenario_from_args(args):
    """The Scenario the options describe (a named one with overrides, or a custom run), with
    the vehicle's own rudder (:func:`scenario_and_rudder`)."""
    return scenario_and_rudder(args)[0]


def scenario_and_rudder(args):
    """The Scenario the options describe and the record of its rudder: the vehicle file's
    servo unless --rudder-rate-max / --servo-lag / --ideal-rudder say otherwise
    (:func:`sptoc.scenarios.with_vehicle_rudder`)."""
    from sptoc.scenarios import Scenario, get_scenario, with_vehicle_rudder

    sc = get_scenario(args.scenario) if args.scenario else Scenario()
    over = {
        field: getattr(args, opt)
        for opt, field in _OVERRIDES.items()
        if getattr(args, opt, None) is not None
    }
    if args.vehicle != sc.vehicle:
        over["vehicle"] = args.vehicle
    if args.speed_kn is not None or args.speed_m_s is not None:
        from sptoc.cli.common import speed_m_s
        from sptoc.vehicle import load_vehicle

        over["speed_m_s"] = speed_m_s(args, load_vehicle(over.get("vehicle", sc.vehicle)))
    if args.reading:
        over["readings"] = _readings(sc.readings, args.reading)
    if over and sc.sweep:
        over["sweep"] = _sweep_without(sc.sweep, over)
    given = frozenset(
        field
        for opt, field in _OVERRIDES.items()
        if opt in ("rudder_rate_max", "servo_lag") and getattr(args, opt, None) is not None
    )
    return with_vehicle_rudder(sc.with_(**over), given, getattr(args, "ideal_rudder", False))


def _sweep_without(sweep, over) -> tuple[dict, ...]:
    """The sweep with the overridden fields removed from each run (an option wins over the
    sweep), runs that became equal merged; a single remaining run is no sweep."""
    runs: list[dict] = []
    for o in sweep:
        kept = {k: v for k, v in o.items() if k not in over}
        if kept not in runs:
            runs.append(kept)
    return tuple(runs) if len(runs) > 1 else ()


def _progress(label: str, quiet: bool):
    if quiet:
        return None
    state = {"next": 0.1}

    def report(frac):
        if frac >= state["next"]:
            print(f"sptoc simulate: {label}: {int(round(frac * 100))} %", file=sys.stderr)
            state["next"] += 0.1

    return report


def list_names(scenarios) -> None:
    """The registered plants and controllers and the named scenarios, one per line."""
    from sptoc.registry import ALL_CONTROLLERS, PLANTS, plugin_rows

    for title, rows in (
        ("plants (--plant)", {n: e.description for n, e in PLANTS.items()}),
        (
            "controllers (--controller)",
            {n: e.description for n, e in ALL_CONTROLLERS.items()},
        ),
        ("plug-ins (--controller NAME, FILE.py:Class or module:Class)", plugin_rows()),
        ("scenarios (--scenario)", {n: sc.description for n, sc in scenarios.items()}),
    ):
        if not rows:  # no plug-in installed
            continue
        print(f"{title}:")
        for name, text in rows.items():
            print(f"  {name:20s} {text}")


def run(args) -> int:
    from sptoc.scenarios import SCENARIOS

    if args.list:  # before the simulation (and CasADi) is imported
        list_names(SCENARIOS)
        return 0
    from sptoc.simulation import PATHS, build, simulate

    if args.path not in PATHS:
        raise InputError(f"unknown --path {args.path!r}; choose one of: {', '.join(PATHS)}")
    outputs.one_stdout(args.json, args.csv)
    sc, rudder = scenario_and_rudder(args)
    runs = sc.runs()
    for r in runs:  # every run's input (and its plant: propeller range, Ts < T) before any work
        build(r)
    changed = args.step is not None or args.volt is not None
    if args.duration is None and (changed or "speed_m_s" in _given(args)):
        runs = [_long_enough(r) for r in runs]
    if args.csv is not None and args.csv.stdout and len(runs) > 1:
        raise InputError(
            f"--csv -: scenario {sc.name} has {len(runs)} runs, one CSV each; give a FILE "
            "(FILE-1.csv, FILE-2.csv, ... are written)"
        )
    results = []
    for i, r in enumerate(runs, 1):
        label = f"{r.name} run {i}/{len(runs)} ({r.label})" if len(runs) > 1 else r.name
        long = r.duration / r.ts > PROGRESS_SAMPLES
        results.append(simulate(r, args.path, _progress(label, args.quiet or not long)))
    docs = [{**_doc(res), "rudder": rudder} for res in results]
    for res, d in zip(results, docs, strict=True):
        _say_aloud(res, d)
    write_json(docs[0] if len(docs) == 1 else {"scenario": sc.name, "runs": docs}, args.json)
    for i, res in enumerate(results, 1):
        outputs.write_with(args.csv and args.csv.numbered(i, len(results)), res.to_csv)
        outputs.write_with(args.npz and args.npz.numbered(i, len(results)), res.to_npz)
    outputs.write_with(args.plot, lambda path: plot(results, path))
    if args.json is None:
        for d in docs:
            adj = d["adjusting_time_s"]
            adj = "undefined" if adj is None else f"{adj:.3f} s"
            print(
                f"{d['scenario']} {d['label']}: adjusting time {adj}, "
                f"overshoot {d['overshoot_deg']:.3f} deg",
                file=sys.stderr,
            )
    return 0


def _given(args) -> set[str]:
    """The speed options given (their values are checked by scenario_from_args)."""
    return {"speed_m_s"} if args.speed_kn is not None or args.speed_m_s is not None else set()


def _long_enough(sc):
    """``sc`` lasting long enough after its step to settle (the rule of
    :func:`sptoc.runsetup.settle_window_s`), said on stderr when it is extended. A run whose
    step window ends at its disturbance is left as it is (its null metric says what to do)."""
    from sptoc.runsetup import SETTLE_FACTOR, build, settle_window_s

    need = sc.t_step + settle_window_s(build(sc))
    if need <= sc.duration or (sc.disturbance and sc.dist_t < need):
        return sc
    longer = sc.with_(duration=float(math.ceil(need)))
    build(longer)
    print(
        f"sptoc simulate: {sc.name} {sc.label}".rstrip()
        + f": the run is extended from {sc.duration:g} s to {longer.duration:g} s so that the "
        f"{sc.step_deg:g} deg step can settle (rule: {SETTLE_FACTOR:g} (|step| / (K delta_max) "
        "+ 2 T) after the step, K and T of the plant at its speed); give --duration to choose",
        file=sys.stderr,
    )
    return longer


def _doc(res) -> dict:
    """The run's JSON: its metrics and inputs, and the turn actually made (turn_deg: the step
    wrapped to (-180, 180] deg; a 350 deg step is the -10 deg turn)."""
    from sptoc.units import deg

    return {**res.to_json_dict(), "turn_deg": deg(res.step)}


def say_turn(command: str, name: str, step_deg: float, turn_deg: float, where: str) -> None:
    """On stderr, when the step wraps: the turn actually made (350 deg is the -10 deg turn)."""
    if not math.isclose(turn_deg, step_deg, abs_tol=1e-9):
        print(
            f"{command}: {name}: the step of {step_deg:g} deg is the turn of {turn_deg:g} deg "
            f"(headings wrap to (-180, 180] deg); {where}",
            file=sys.stderr,
        )


#: the metrics whose absence is said aloud (the others are often undefined by design: a
#: controller that never reverses its rudder, a run without a disturbance)
_ALOUD = ("adjusting_time_s", "settle_to_rest_s")


def _say_aloud(res, doc: dict) -> None:
    """On stderr: a step that wraps to another turn, and each main metric that is undefined,
    why, and what to change."""
    sc = res.scenario
    name = f"{sc.name} {sc.label}".strip()
    say_turn("sptoc simulate", name, sc.step_deg, doc["turn_deg"], "turn_deg in the JSON")
    missing = [k for k in _ALOUD if doc[k] is None]
    if not missing:
        return
    if res.k_dist is not None and res.k_end == res.k_dist:
        fix = (
            f"the step window ends at the disturbance onset {sc.dist_t:g} s: "
            "move --dist-t later or give --no-disturbance"
        )
    else:
        fix = f"lengthen the run (--duration, now {sc.duration:g} s)"
    for k in missing:
        print(
            f"sptoc simulate: {name}: {k} is undefined (null): {doc['undefined'][k]}; {fix}",
            file=sys.stderr,
        )


def plot(results, path: str) -> None:
    """Heading, yaw rate (with r^), rudder, and f^ / fuzzy weights where present (Agg, PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sptoc.units import deg

    has_w = any("w_pd" in r.signals for r in results)
    has_f = any("f_hat" in r.signals for r in results)
    panels = ["heading", "rate", "rudder"] + ["f_hat"] * has_f + ["weights"] * has_w
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(8, 2.2 * len(panels)), sharex=True, squeeze=False
    )
    ax = dict(zip(panels, axes[:, 0], strict=True))
    for res in results:
        name = f"{res.scenario.controller} {res.scenario.label}".strip()
        ax["heading"].plot(res.t, deg(res.psi), label=name)
        ax["rate"].plot(res.t, deg(res.r), label=f"r {name}")
        if "r_hat" in res.signals:
            ax["rate"].plot(res.t, deg(res.signals["r_hat"]), "--", label=f"r^ {name}")
        ax["rudder"].plot(res.t, deg(res.delta), label=name)
        if "f_hat" in res.signals:
            ax["f_hat"].plot(res.t, deg(res.signals["f_hat"]), label=name)
        if "w_pd" in res.signals:
            ax["weights"].plot(res.t, res.signals["w_pd"], label=f"w_PD {name}")
            ax["weights"].plot(res.t, res.signals["w_rt"], label=f"w_RT {name}")
    ax["heading"].plot(results[0].t, deg(results[0].psi_d), "k:", label="psi_d")
    labels = {
        "heading": "heading psi (deg)",
        "rate": "yaw rate (deg/s)",
        "rudder": "rudder delta (deg)",
        "f_hat": "f^ (deg/s^2)",
        "weights": "strength coefficient",
    }
    for key, a in ax.items():
        a.set_ylabel(labels[key])
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("time (s)")
    fig.suptitle(results[0].scenario.name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
