"""Solve the true minimum-time heading change with CasADi/IPOPT on the plant the controllers are
simulated on, and certify it by the maximum principle.

The heading change is the scenario's step from its initial state (--scenario NAME with the
same overrides as 'sptoc simulate', or --plant/--step/--volt ...; the controller and the
disturbance of a scenario play no part, and a scenario's sweep is ignored). Metrics:
rest (rest-to-rest minimum time: psi_e = 0, r = 0 and, on WL-3, v = 0; surge free), adjusting
(the minimum achievable 2 % adjusting time, the paper's metric) and settle (the minimum time to
enter and keep the rest box |psi_e| <= 2 % of the step, |r| <= 2 % of K delta_max).

Method: direct multiple shooting (RK4, N uniform intervals, free final time), then the switch
times as decision variables (multi-phase bang-bang, arcs from the direct solution). JSON keys:
tf_s, switch_times_s, n_switches, arcs, method, converged, ipopt_status, solves (per solve:
ipopt_status, iterations, build_s, solve_s), solve_s, the plant parameters (Nomoto: K in 1/s,
T in s, delta_max_deg; WL-3: volt, u0_m_s, tau_u_N, delta_max_deg), closed_form (Nomoto),
certificate (named checks, each {value, tolerance, ok, note}) and certificate_ok; with
--convergence also convergence (tf_s and error_rel against N). With --rudder-rate-max the rudder
is a state moving at most at that rate (rest and the end of the adjusting time's phase 2 then
include the rudder amidships): also rudder_rate_max_deg_s, each arc's type (delta_dot=+rate,
delta_dot=-rate, delta=+delta_max, delta=-delta_max, interior) and rudder rate, the switch times
are the rudder's corners, and the certificate adds the state constraint's checks. With
--servo-lag S (or a scenario's servo_lag_s) the rudder follows the command delta_c (T_s
delta_dot = delta_c - delta, the simulator's servo; with a rate limit also |delta_c - delta| <=
R T_s): the control is the command, bang-bang at the end of its feasible interval; also
servo_lag_s, each arc's type (delta_c=+delta_max, delta_c=-delta_max: the command held at its
bound, the rudder approaching it; delta_dot=+rate, delta_dot=-rate: a ramp), command_deg and
delta_dot_deg_s, and the certificate adds command_side, command_at_bound and, with a rate limit,
mixed_constraint_sign. A lag the simulator refuses (beyond 10 T, or shorter than the integration
step) exits 2. A vehicle file's own rudder ([rudder] rate_max, servo_lag) is the default of
--rudder-rate-max and --servo-lag (--ideal-rudder: none); the JSON's ``rudder`` says which rudder
ran and where each number came from. A solve that does not converge, or an optimum whose
certificate fails, exits 3 (IPOPT's status, the failed checks named).

--method: direct (the default; the above), structured (the switching-time solver of
sptoc.verify.structured: the arc durations of the guess's manoeuvre as the unknowns, rest metric
only; exit 2 for the others, which have no arc sequence to start from) or auto (here, with no
certified neighbour, the direct method). JSON: also solve_method (direct or structured) and
fallback_reason (why the direct method ran where a structured solve was tried, else null); a
structured optimum has no direct solution (direct_tf_s null, no solves.direct, no check
direct_vs_refined)."""

from __future__ import annotations

import sys

from sptoc.cli import outputs
from sptoc.cli.common import add_json_arg, add_vehicle_arg, ranged, write_json
from sptoc.cli.gapmap import add_method_argument
from sptoc.cli.simulate import add_heading_args, say_turn


def add_arguments(p):
    p.add_argument(
        "--scenario", metavar="NAME", help="a named paper scenario (sptoc simulate --list)"
    )
    p.add_argument(
        "--plant", metavar="NAME", help="plant model (default wl3; sptoc simulate --list)"
    )
    add_heading_args(p)
    p.add_argument(
        "--reading",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override a reading of sptoc/readings.py, e.g. rudder_surge=delta-squared",
    )
    add_vehicle_arg(p)
    p.add_argument(
        "--metric",
        default="rest",
        choices=("rest", "adjusting", "settle"),
        help="what is minimised (default rest)",
    )
    p.add_argument(
        "--rudder-rate-max",
        type=ranged("rudder_rate_deg_s"),
        metavar="DEG_S",
        help="rudder rate limit (deg/s; default the vehicle file's [rudder] rate_max, else "
        "none: the paper's ideal rudder)",
    )
    p.add_argument(
        "--servo-lag",
        type=ranged("servo_lag_s"),
        metavar="S",
        help="first-order rudder servo lag T_s (s; default the vehicle file's [rudder] "
        "servo_lag, else 0: none): the rudder follows the command, as in 'sptoc simulate "
        "--servo-lag'",
    )
    p.add_argument(
        "--ideal-rudder",
        action="store_true",
        help="the ideal rudder where no rudder option is given, even if the vehicle file has one",
    )
    p.add_argument(
        "--n",
        type=ranged("intervals"),
        default=100,
        metavar="N",
        help="intervals of the direct method (default 100)",
    )
    p.add_argument(
        "--convergence",
        action="store_true",
        help="also solve the direct method at N = 25, 50, 100, 200, 400",
    )
    add_method_argument(p)
    add_json_arg(p)
    outputs.add_argument(
        p,
        "--plot",
        "plot",
        "plot the optimum beside the controllers' trajectories",
        metavar="FILE.png",
    )


def run(args) -> int:
    from sptoc.cli.simulate import scenario_and_rudder
    from sptoc.errors import SOLVE_FAILED
    from sptoc.units import deg
    from sptoc.verify import structured
    from sptoc.verify.scenario import model_from_scenario
    from sptoc.verify.studies import convergence

    structured.check_method(args.method)
    scenario, rudder = scenario_and_rudder(args)
    model = model_from_scenario(scenario)
    say_turn(
        "sptoc optimum", scenario.name, scenario.step_deg, deg(model.step), "step_deg in the JSON"
    )
    solved = structured.solve(model, args.metric, args.method, None, args.n)
    opt = solved.optimum
    out = {"scenario": scenario.name, **opt.as_json(), **solved.as_json(), "rudder": rudder}
    if args.convergence:
        out["convergence"] = convergence(model, metric=args.metric)
    if args.plot:
        from sptoc.verify.plots import plot_optimum

        outputs.write_with(args.plot, lambda path: plot_optimum(opt, scenario, path))
    write_json(out, args.json)
    failed = opt.failed_checks
    print(
        f"sptoc optimum: {model.plant} {args.metric} {out['step_deg']:g} deg: "
        f"t = {opt.tf:.6f} s, {len(opt.switch_times)} switch(es), {opt.refined.status}, "
        f"{opt.elapsed_s:.2f} s; certificate "
        + ("ok" if not failed else "FAILED: " + ", ".join(failed)),
        file=sys.stderr,
    )
    return SOLVE_FAILED if failed else 0
