"""Design every controller for a vehicle and measure it against the true optimum, in one go.

For the vehicle (--vehicle NAME|FILE) at the surge speed U (--speed-m-s or --speed-kn; default
its cruising speed u0): Nomoto K and T from the yaw-only form (38) and from the sway-yaw
linearisation of (3); the controllers scaled to U by (29) (b~, T~, kp, kd) and (36) (r_max),
TOC by (6), self-tuning on the measured speed when U differs from u0; a --step (default 30) deg
step with each controller on the vehicle's model (3) (compiled path, no disturbance); the
certified minimum 2 % adjusting time of the same plant (CasADi/IPOPT, as 'sptoc optimum
--metric adjusting'); and the gap table. A controller is refused, with the reason, when the
simulation's checks reject it on this vehicle or its step never keeps the 2 % band; when
every controller is refused, the command exits 2 with the reason (the JSON is still written).

JSON keys: vehicle, speed_m_s, u0_m_s, self_tuning, step_deg, nomoto (the keys of 'sptoc
nomoto'), scaling (per controller), optimum (metric, tf_s, switch_times_s, ipopt_status,
certificate_ok, failed_checks, solve_s), rows (each controller, adjusting_time_s, optimal_s,
ratio, overshoot_deg; or controller, refused), ratio_tolerance, failures, ok; when the vehicle
file gives its own rudder ([rudder] rate_max, servo_lag), also own_rudder (the rate limit, the
lag, the optimum of that rudder with its verdict, and per controller the real-rudder map's row:
controller_s, optimal_s, ratio, reversals_per_s, rudder_rate_rms_deg_s, reason). --plot FILE.png:
heading error, yaw rate and rudder of each controller beside the optimum. Exit 1 if a
controller beats the optimum or the certificate fails; an optimum IPOPT cannot solve exits 3
with its status."""

from __future__ import annotations

import sys

from sptoc.cli import outputs
from sptoc.cli.common import (
    add_json_arg,
    add_speed_args,
    add_vehicle_arg,
    ranged,
    speed_m_s,
    write_json,
)
from sptoc.errors import InputError


def add_arguments(p):
    add_vehicle_arg(p)
    add_speed_args(p)
    p.add_argument(
        "--step",
        type=ranged("step_deg"),
        default=30.0,
        metavar="DEG",
        help="heading step (deg; default 30)",
    )
    p.add_argument(
        "--n",
        type=ranged("intervals"),
        default=100,
        metavar="N",
        help="intervals of the optimum's direct method (default 100)",
    )
    p.add_argument(
        "--controllers",
        metavar="A,B",
        help="controllers: names or plug-ins, FILE.py:Class, module:Class (default: every "
        "registered)",
    )
    add_json_arg(p)
    outputs.add_argument(
        p, "--plot", "plot", "the controllers' responses beside the optimum", metavar="FILE.png"
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def table(res) -> str:
    """The gap table, one line per controller (as wide as the longest name, a plug-in's spec)."""
    w = max(10, *(len(r.controller) + 2 for r in res.rows))
    lines = [
        f"sptoc design: {res.vehicle} at u = {res.speed_m_s:.4g} m/s (u0 = {res.u0_m_s:.4g} m/s), "
        f"{res.step_deg:g} deg step",
        f"  Nomoto (38): K = {res.nomoto['K_simplified']:.5g} 1/s, T = "
        f"{res.nomoto['T_simplified']:.5g} s;  sway-yaw: K = {res.nomoto['K_sway_yaw']:.5g} 1/s, "
        f"T = {res.nomoto['T_sway_yaw']:.5g} s",
        f"  {'controller':<{w}}{'adjusting (s)':>15}{'optimum (s)':>13}{'ratio':>9}"
        f"{'overshoot (deg)':>17}",
    ]
    for r in res.rows:
        if r.refused is not None:
            lines.append(f"  {r.controller:<{w}}refused: {r.refused}")
        else:
            lines.append(
                f"  {r.controller:<{w}}{r.adjusting_time_s:>15.4f}{r.optimal_s:>13.4f}"
                f"{r.ratio:>9.4f}{r.overshoot_deg:>17.4f}"
            )
    own = res.own_rudder
    if own is not None:
        rate = own["rudder_rate_max_deg_s"]
        lines.append(
            f"  on its own rudder ({'no rate limit' if rate is None else f'{rate:g} deg/s'}, "
            f"lag {own['servo_lag_s']:g} s): optimum "
            + ("none: " + own["optimum"]["reason"] if own["optimum"]["optimal_s"] is None
               else f"{own['optimum']['optimal_s']:.4f} s")
        )  # fmt: skip
        for r in own["rows"]:
            said = "no number: " + r["reason"] if r["ratio"] is None else f"{r['ratio']:.4f}"
            lines.append(f"  {r['controller']:<10}{said}")
    return "\n".join(lines) + "\n"


def run(args) -> int:
    from sptoc.registry import controller_entry
    from sptoc.vehicle import load_vehicle
    from sptoc.verify.design import design
    from sptoc.verify.gap import CONTROLLERS, stderr_progress

    vehicle = load_vehicle(args.vehicle)
    u = speed_m_s(args, vehicle)
    names = CONTROLLERS if args.controllers is None else tuple(args.controllers.split(","))
    for name in names:  # a plug-in that does not load: exit 2 before any work
        controller_entry(name)
    progress = None if args.quiet else stderr_progress("sptoc design")
    res = design(args.vehicle, u, args.step, args.n, progress, names)
    write_json(res.as_json(), args.json)
    if args.json is None or not args.json.stdout:
        sys.stdout.write(table(res))
    if args.plot and res.optimum is None:
        print("sptoc design: no figure: every controller is refused", file=sys.stderr)
    elif args.plot:
        from sptoc.verify.plots import plot_optimum

        title = f"{res.vehicle} at {res.speed_m_s:.4g} m/s"
        scenario = res.case.scenario(res.accepted[0])
        outputs.write_with(
            args.plot,
            lambda path: plot_optimum(res.optimum, scenario, str(path), res.accepted, title),
        )
    for f in res.failures:
        print(f"sptoc design: FAILED: {f}", file=sys.stderr)
    if not res.accepted:
        raise InputError(f"no controller can be designed for {res.vehicle}: {res.rows[0].refused}")
    return 0 if res.ok else 1
