"""Design every controller for a vehicle and measure it against the true optimum, in one go.

For the vehicle (--vehicle NAME|FILE) at the surge speed U (--speed-m-s or --speed-kn; default
its cruising speed u0): Nomoto K and T from the yaw-only form (38) and from the sway-yaw
linearisation of (3); the controllers scaled to U by (29) (b~, T~, kp, kd) and (36) (r_max),
TOC by (6), self-tuning on the measured speed when U differs from u0; a --step (default 30) deg
step with each controller on the vehicle's model (3) (compiled path, no disturbance); the
certified minimum 2 % adjusting time of the same plant (CasADi/IPOPT, as 'sptoc optimum
--metric adjusting'); and the gap table. A controller is refused, with the reason, when the
simulation's checks reject it on this vehicle or its step never keeps the 2 % band.

JSON keys: vehicle, speed_m_s, u0_m_s, self_tuning, step_deg, nomoto (the keys of 'sptoc
nomoto'), scaling (per controller), optimum (metric, tf_s, switch_times_s, ipopt_status,
certificate_ok, failed_checks, solve_s), rows (each controller, adjusting_time_s, optimal_s,
ratio, overshoot_deg; or controller, refused), ratio_tolerance, failures, ok. --plot FILE.png:
heading error, yaw rate and rudder of each controller beside the optimum. Exit 1 if a
controller beats the optimum or the certificate fails; an optimum IPOPT cannot solve exits 2
with its status."""

from __future__ import annotations

import sys
from pathlib import Path

from sptoc.cli.common import add_json_arg, add_speed_args, add_vehicle_arg, speed_m_s, write_json
from sptoc.errors import InputError


def add_arguments(p):
    add_vehicle_arg(p)
    add_speed_args(p)
    p.add_argument(
        "--step", type=float, default=30.0, metavar="DEG", help="heading step (deg; default 30)"
    )
    p.add_argument(
        "--n",
        type=int,
        default=100,
        metavar="N",
        help="intervals of the optimum's direct method (default 100)",
    )
    add_json_arg(p)
    p.add_argument(
        "--plot", metavar="FILE.png", help="the controllers' responses beside the optimum"
    )
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def table(res) -> str:
    """The gap table, one line per controller."""
    lines = [
        f"sptoc design: {res.vehicle} at u = {res.speed_m_s:.4g} m/s (u0 = {res.u0_m_s:.4g} m/s), "
        f"{res.step_deg:g} deg step",
        f"  Nomoto (38): K = {res.nomoto['K_simplified']:.5g} 1/s, T = "
        f"{res.nomoto['T_simplified']:.5g} s;  sway-yaw: K = {res.nomoto['K_sway_yaw']:.5g} 1/s, "
        f"T = {res.nomoto['T_sway_yaw']:.5g} s",
        f"  {'controller':<10}{'adjusting (s)':>15}{'optimum (s)':>13}{'ratio':>9}"
        f"{'overshoot (deg)':>17}",
    ]
    for r in res.rows:
        if r.refused is not None:
            lines.append(f"  {r.controller:<10}refused: {r.refused}")
        else:
            lines.append(
                f"  {r.controller:<10}{r.adjusting_time_s:>15.4f}{r.optimal_s:>13.4f}"
                f"{r.ratio:>9.4f}{r.overshoot_deg:>17.4f}"
            )
    return "\n".join(lines) + "\n"


def _check_plot_path(path: str | None) -> None:
    if path is None:
        return
    p = Path(path)
    if p.suffix.lower() != ".png":
        raise InputError(f"--plot {path}: the figure is written as PNG; name a .png file")
    if p.is_dir() or not p.resolve().parent.is_dir():
        raise InputError(f"--plot {path}: not a file in an existing directory")


def run(args) -> int:
    from sptoc.nomoto import check_speed
    from sptoc.vehicle import load_vehicle
    from sptoc.verify.design import design
    from sptoc.verify.gap import stderr_progress

    if args.n < 10:
        raise InputError(f"--n must be at least 10 (got {args.n})")
    _check_plot_path(args.plot)
    vehicle = load_vehicle(args.vehicle)
    u = check_speed(speed_m_s(args, vehicle))
    progress = None if args.quiet else stderr_progress("sptoc design")
    res = design(args.vehicle, u, args.step, args.n, progress)
    write_json(res.as_json(), args.json)
    if args.json != "-":
        sys.stdout.write(table(res))
    if args.plot and res.optimum is None:
        print("sptoc design: no figure: every controller is refused", file=sys.stderr)
    elif args.plot:
        from sptoc.verify.plots import plot_optimum

        title = f"{res.vehicle} at {res.speed_m_s:.4g} m/s"
        scenario = res.case.scenario(res.accepted[0])
        plot_optimum(res.optimum, scenario, args.plot, res.accepted, title)
    for f in res.failures:
        print(f"sptoc design: FAILED: {f}", file=sys.stderr)
    return 0 if res.ok else 1
