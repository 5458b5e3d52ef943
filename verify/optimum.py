"""The optimum of one heading change: direct method, switch-time refinement, certificate.

:func:`solve_optimum` runs, for one :class:`~sptoc.verify.model.HeadingModel` and one metric
(``rest``, ``adjusting`` or ``settle``, see :mod:`sptoc.verify.ocp`):

1. the direct method on N uniform intervals (:func:`sptoc.verify.ocp.solve_direct`);
2. the refinement with the arcs of the direct solution as phases of free duration
   (:func:`sptoc.verify.multiphase.refine`): the reported optimum; with a rate-limited rudder,
   if IPOPT cannot solve it and the arcs end on a sweep between the bounds, once more with the
   sweep completed and the rudder held at the far bound
   (:func:`sptoc.verify.multiphase.completed_sweep`: the grid cannot tell the two apart when the
   counted phase ends within an interval of the rudder reaching the bound), and then, if a ramp
   was read too long for the rudder to stay within its bound, with that ramp ended at the bound
   and a hold after it (:func:`sptoc.verify.multiphase.bounded_ramps`: a hold shorter than an
   interval, smeared into the ramp; small steps, the rudder just touching delta_max);
3. when the plant's right-hand side has |.| (the r|r|, v|v|, |v|r terms of (3)), the same
   refined problem on the twin with |x_i| smoothed at width :data:`SMOOTHING` times the largest
   |x_i| of the optimum (relative: a 5 deg step at 1 V has rates ten times below a 30 deg step
   at 3 V), warm-started from step 2. The maximum principle needs a differentiable right-hand
   side, and at a kink RK4 and its discrete adjoint lose their order, so the certificate is
   computed on the twin; ``smoothing_shift`` bounds how far its optimum is from the reported one;
4. the certificate (:mod:`sptoc.verify.certificate`) plus the checks that tie the steps together:
   ``direct_vs_refined`` (the refinement is no worse than the direct solution, and the direct
   solution's excess is within the O(h^2) of a switch smeared over one interval:
   (1 + switches) h^2 / T with h = t_f / N and T the plant's Nomoto time constant; with a
   rate-limited rudder, switches count every corner, plus max(0, h - delta_max / rate): a ramp
   from or to rest shorter than h is spread over one interval, which costs up to
   (h - delta_max / rate) / 2 at each end, |sigma| delta_max = 1 at rest by H = 0),
   ``closed_form_tf`` on the Nomoto plant (``rest``: ``toc_times``, with a rate-limited rudder
   the closed-form-in-arcs shooting :func:`sptoc.verify.adjusting.rate_limited_rest`;
   ``adjusting``: :func:`sptoc.verify.adjusting.adjusting`, ideal rudder), relative tolerance
   1e-8 for ``rest`` (RK4 on bang arcs with the switch placed exactly) and, for ``adjusting``,
   the O(h^2) of phase 2's grid h_2^2 / T / t_a where it brakes to rest inside the band
   (relative, at least 1e-8).

With a rate-limited rudder (:func:`sptoc.verify.model.rate_limited`, from a scenario's
``rudder_rate_max_deg_s``) the same steps run on the augmented state; :func:`rate_convergence`
shows the optimum approaching the ideal rudder's as the rate grows.

With the servo lag (:func:`sptoc.verify.model.lagged`, from a scenario's ``servo_lag_s``, with
or without its rate limit: the simulator's ServoPlant, the same rudder) the control is the
command delta_c, bang-bang in the switching function lambda_delta / T_s at the end of its
feasible interval [max(-delta_max, delta - R T_s), min(delta_max, delta + R T_s)]: arcs on the
command bound (the command held at +-delta_max, the rudder approaching it) and, with a rate
limit, arcs on the rate bound (ramps at +-R), refined as the rate-limited rudder's arcs are (a
command arc in place of a hold; the junction pinned at |delta| = delta_max - R T_s). The
certificate adds the command's side and the mixed constraint's multiplier; ``closed_form_tf``
on the Nomoto plant (``rest``) is the closed-form-in-arcs shooting
(:func:`sptoc.verify.adjusting.lagged_rest` without a rate limit,
:func:`sptoc.verify.adjusting.rate_limited_rest` with one); ``direct_vs_refined`` adds
max(0, h - T_s ln 2) without a rate limit (the last arc, T_s ln 2 from -delta_max to rest,
spread over one interval) and, with one, R T_s h / (2 delta_max) per command arc (the direct
method's approach to the command bound is the implicit Euler step of the lag, short of the
exponential by a rudder area up to R T_s h / 2, |sigma| delta_max <= 1). :func:`lag_convergence`
shows the optimum approaching the lagless one as T_s -> 0 (first order without a rate limit,
second with one); :func:`simulator_replay` drives the simulator's plant open loop with the
optimum's command.

Every IPOPT status is kept; a solve that did not converge raises SolverFailed(status).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from sptoc.errors import InputError, SolverFailed
from sptoc.units import deg, rad
from sptoc.verify import adjusting as closed
from sptoc.verify.certificate import Check, certify, hold_entry_densities
from sptoc.verify.model import HeadingModel, lagged, nomoto_model, plant_model, rate_limited
from sptoc.verify.multiphase import (
    Arc,
    arcs,
    bounded_ramps,
    completed_sweep,
    corners,
    phase_arcs,
    refine,
    switches,
)
from sptoc.verify.ocp import solve_direct
from sptoc.verify.phases import DEFAULT, Settings, Trajectory, resolve

#: relative width of the |x| smoothing of the certificate's twin, and the relative tolerance of
#: the twin's optimum against the reported one
SMOOTHING = 1e-2
SMOOTHING_TOL = 1e-4


@dataclass(frozen=True)
class Optimum:
    model: HeadingModel
    metric: str
    n: int
    #: the direct solution (None for a switching-time solve, sptoc.verify.structured)
    direct: Trajectory | None
    refined: Trajectory
    certified: Trajectory
    certificate: dict[str, Check]
    closed_form: tuple[list[float], float] | None
    elapsed_s: float

    @property
    def tf(self) -> float:
        """The optimal time of the metric (s): t_f (rest) or t_a (adjusting, settle)."""
        return float(self.refined.cost)

    @property
    def arcs(self) -> list[Arc]:
        return phase_arcs(self.refined)

    @property
    def switch_times(self) -> list[float]:
        """The rudder reversals (with a lag: the command's); with a rate-limited rudder every
        corner of its trapezoid (:func:`sptoc.verify.multiphase.corners`; with a lag too: every
        junction of a ramp and a command arc)."""
        return switches(self.arcs) if self.model.rudder_rate is None else corners(self.arcs)

    @property
    def failed_checks(self) -> tuple[str, ...]:
        """The names of the certificate's checks that do not hold (empty: certified)."""
        return tuple(k for k, c in self.certificate.items() if not c.ok)

    @property
    def ok(self) -> bool:
        return not self.failed_checks

    def method(self) -> str:
        signs = " ".join(arc_label(a) for a in self.arcs)
        bang = next((ph.intervals for ph in self.refined.phases if ph.control is not None), 0)
        if self.model.servo_lag is not None:
            lag = (
                f"servo lag T_s = {self.model.servo_lag:g} s, the rudder a state, control the "
                "command"
            )
            if self.model.rudder_rate is None:
                compact = signs.replace(" ", "") or "-"
                arcs = f"{lag}; arcs {compact} (+/- full command, i interior)"
            else:
                arcs = (
                    f"{lag} within +-R T_s of the rudder; arcs {signs or '-'} (+R/-R ramps, the "
                    "command delta +- R T_s; =+/=- the command held at +/-delta_max, the rudder "
                    "approaching it; i interior)"
                )
        elif self.model.rudder_rate is None:
            signs = signs.replace(" ", "")
            arcs = f"arcs {signs or '-'} (+/- full rudder, i interior)"
        else:
            arcs = (
                f"rudder as a state, control its rate; arcs {signs or '-'} (+R/-R the rudder "
                "rate at its limit, =+/=- the rudder held at +/-delta_max, i interior)"
            )
        text = (
            f"direct multiple shooting, RK4, N={self.n} uniform intervals, free final time "
            f"(IPOPT); then switch-time refinement: {arcs} of free duration, {bang} RK4 "
            "intervals per bang arc"
        )
        if self.metric != "rest":
            text += "; phase 2 (in the band until rest) on its own grid, not counted"
        if self.certified is not self.refined:
            text += (
                f"; certificate on the plant with |x_i| smoothed (x tanh(x/eps_i), eps_i = "
                f"{SMOOTHING:g} max |x_i|)"
            )
        return text

    def arc_json(self, a: Arc) -> dict:
        """One arc: its rudder (deg, None on an interior arc); with a rate-limited rudder its
        type (``delta_dot=+rate``, ``delta_dot=-rate``, ``delta=+delta_max``,
        ``delta=-delta_max`` or ``interior``) and its rudder rate (deg/s) instead."""
        times = {"start_s": a.start, "end_s": a.end}
        if self.model.servo_lag is not None:
            return self._lag_arc_json(a) | times
        if self.model.rudder_rate is None:
            return {
                "rudder_deg": None if a.sign == 0 else deg(a.sign * self.model.delta_max)
            } | times
        sign = "+" if a.sign > 0 else "-"
        if a.bound:
            kind, rate, rudder = f"delta={sign}delta_max", 0.0, deg(a.sign * self.model.delta_max)
        elif a.sign:
            kind, rate, rudder = f"delta_dot={sign}rate", deg(a.sign * self.model.u_max), None
        else:
            kind, rate, rudder = "interior", None, None
        return {"type": kind, "delta_dot_deg_s": rate, "rudder_deg": rudder} | times

    def _lag_arc_json(self, a: Arc) -> dict:
        """A lagged model's arc: ``delta_c=+delta_max`` / ``delta_c=-delta_max`` (the command
        held at its bound), ``delta_dot=+rate`` / ``delta_dot=-rate`` (a ramp, the command
        delta +- R T_s) or ``interior``; its command (deg, None where it moves with the rudder)
        and its rudder rate (deg/s, None where the rudder approaches the command)."""
        sign = "+" if a.sign > 0 else "-"
        if not a.sign:
            return {"type": "interior", "command_deg": None, "delta_dot_deg_s": None}
        if a.bound or self.model.rudder_rate is None:
            command = deg(a.sign * self.model.delta_max)
            return {
                "type": f"delta_c={sign}delta_max",
                "command_deg": command,
                "delta_dot_deg_s": None,
            }
        rate = deg(a.sign * self.model.rudder_rate)
        return {"type": f"delta_dot={sign}rate", "command_deg": None, "delta_dot_deg_s": rate}

    def as_json(self) -> dict:
        solves = {"direct": self.direct, "refined": self.refined}
        if self.direct is None:  # a switching-time solve (sptoc.verify.structured)
            del solves["direct"]
        if self.certified is not self.refined:
            solves["certified"] = self.certified
        out = {
            "plant": self.model.plant,
            "metric": self.metric,
            "step_deg": deg(self.model.step),
            "tf_s": self.tf,
            "switch_times_s": self.switch_times,
            "n_switches": len(self.switch_times),
            "arcs": [self.arc_json(a) for a in self.arcs],
            "method": self.method(),
            "converged": True,
            "ipopt_status": self.refined.status,
            "solves": {
                k: {
                    "ipopt_status": v.status,
                    "iterations": v.iterations,
                    "build_s": v.build_s,
                    "solve_s": v.solve_s,
                    "cost_s": v.cost,
                }
                for k, v in solves.items()
            },
            "direct_tf_s": None if self.direct is None else float(self.direct.cost),
            "solve_s": self.elapsed_s,
            **self.model.params,
            "certificate": {k: c.as_json() for k, c in self.certificate.items()},
            "certificate_ok": self.ok,
        }
        if self.closed_form is not None:
            out["closed_form"] = {
                "tf_s": self.closed_form[1],
                "switch_times_s": self.closed_form[0],
            }
        return out


def arc_label(a: Arc) -> str:
    """+, -, i (full rudder, interior); with a rate-limited rudder +R, -R, =+, =-, i."""
    sign = {1.0: "+", -1.0: "-", 0.0: "i"}[a.sign]
    return ("=" + sign) if a.bound else sign


def closed_form(model: HeadingModel, metric: str) -> tuple[list[float], float] | None:
    """(switch times, optimal time) by the closed forms where they exist (Nomoto: rest,
    adjusting; with a rate-limited rudder rest, its corners by closed-form shooting)."""
    if model.plant != "nomoto" or metric == "settle":
        return None
    if model.servo_lag is not None:
        if metric != "rest":
            return None
        try:
            if model.rudder_rate is None:
                return closed.lagged_rest(model)[:2]
            return closed.rate_limited_rest(model)[:2]
        except SolverFailed:  # a shooting that finds no solution is no check, not a failure
            return None
    if model.rudder_rate is not None:
        if metric != "rest":
            return None
        try:
            return closed.rate_limited_rest(model)[:2]
        except SolverFailed:  # a shooting that finds no trapezoid is no check, not a failure
            return None
    if metric == "rest":
        t_switch, t_f = closed.rest_to_rest(model)
        return [t_switch], t_f
    return closed.adjusting(model)


def solve_optimum(
    model: HeadingModel,
    metric: str = "rest",
    n: int = 100,
    bang_intervals: int = 100,
    settings: Settings = DEFAULT,
    warm: tuple[Trajectory, float] | None = None,
) -> Optimum:
    """Direct method, refinement, certificate (see the module docstring). ``settings``: how the
    NLPs are built and solved; ``warm``: the direct solve's guess from a neighbour's direct
    solution and a time scale (:func:`sptoc.verify.ocp.solve_direct`)."""
    start = time.perf_counter()
    direct = solve_direct(model, n, metric, settings, warm)
    try:
        refined = refine(model, direct, bang_intervals=bang_intervals, settings=settings)
    except SolverFailed as failed:
        refined = _other_readings(model, direct, bang_intervals, settings, failed)
    if model.smoothed is None:
        twin, certified = model, refined
    else:
        twin = _twin(model, refined)
        certified = resolve(twin, refined, settings)
    checks = certify(twin, certified)
    tf = float(refined.cost)
    found = phase_arcs(refined)
    T = model.nomoto_KT[1]
    excess = float(direct.cost) - tf
    h = float(np.sum(direct.durations[:1])) / n
    if model.rudder_rate is None:
        bound = (1 + len(switches(found))) * h * h / T
        extra = ""
        if model.servo_lag is not None:
            bound += max(0.0, h - model.servo_lag * math.log(2.0))
            extra = " + max(0, h - T_s ln 2)"
    else:
        bound = (1 + len(corners(found))) * h * h / T + max(0.0, h - model.ramp_time)
        extra = " + max(0, h - delta_max / rate)"
        if model.servo_lag is not None:
            held = sum(1 for a in found if a.bound)
            bound += held * model.rudder_rate * model.servo_lag * h / (2.0 * model.delta_max)
            extra += " + (command arcs) R T_s h / (2 delta_max)"
    checks["direct_vs_refined"] = Check(
        excess,
        bound,
        bool(-1e-6 * tf <= excess <= bound),
        "t_f(direct) - t_f(refined), s: >= 0 and <= (1 + switches) h^2 / T" + extra,
    )
    if certified is not refined:
        shift = abs(float(certified.cost) - tf) / tf
        checks["smoothing_shift"] = Check(
            shift, SMOOTHING_TOL, shift <= SMOOTHING_TOL, "|t_f(smoothed twin) - t_f| / t_f"
        )
    cf = closed_form(model, metric)
    if cf is not None:
        err = abs(tf - cf[1]) / cf[1]
        if metric == "rest":
            tol = 1e-8
        else:
            p = next(i for i, ph in enumerate(refined.phases) if not ph.counted)
            h2 = float(refined.durations[p]) / refined.phases[p].intervals
            tol = max(1e-8, h2 * h2 / T / cf[1])
        checks["closed_form_tf"] = Check(err, tol, err <= tol, "|t_f - closed form| / closed form")
    return Optimum(
        model, metric, n, direct, refined, certified, checks, cf, time.perf_counter() - start
    )


def _other_readings(
    model: HeadingModel,
    direct: Trajectory,
    bang_intervals: int,
    settings: Settings,
    failed: SolverFailed,
) -> Trajectory:
    """The refinement with the other readings of the direct solution's arcs, in turn, when the
    first one has no solution (rate-limited rudder): the sweep completed
    (:func:`sptoc.verify.multiphase.completed_sweep`), then the ramps ended at the bound
    (:func:`sptoc.verify.multiphase.bounded_ramps`); ``failed`` is raised when neither applies
    or solves."""
    found = arcs(direct, model)
    for reading in (completed_sweep, bounded_ramps):
        other = reading(model, found)
        if other is None:
            continue
        try:
            return refine(
                model, direct, bang_intervals=bang_intervals, found=other, settings=settings
            )
        except SolverFailed as e:
            failed = e
    raise failed


def _twin(model: HeadingModel, refined: Trajectory) -> HeadingModel:
    """The certificate's twin of a model with |.|: |x_i| smoothed at :data:`SMOOTHING` times the
    largest |x_i| of the refined optimum."""
    return model.smoothed(SMOOTHING * np.maximum(np.max(np.abs(refined.x), axis=1), 1e-9))


def convergence(
    model: HeadingModel,
    ns=(25, 50, 100, 200, 400),
    metric: str = "rest",
    reference: float | None = None,
) -> list[dict]:
    """t_f of the direct method against N, and its error against ``reference`` (default: the
    closed form on the Nomoto plant, else the refined optimum at the largest N)."""
    rows = []
    for n in ns:
        t0 = time.perf_counter()
        d = solve_direct(model, n, metric)
        rows.append(
            {
                "n": n,
                "tf_s": float(d.cost),
                "ipopt_status": d.status,
                "solve_s": time.perf_counter() - t0,
            }
        )
    if reference is None:
        cf = closed_form(model, metric)
        reference = cf[1] if cf is not None else solve_optimum(model, metric, max(ns)).tf
    for row in rows:
        row["error_rel"] = (row["tf_s"] - reference) / reference
    return rows


#: The rudder rates (deg/s) of the convergence study, slow ship steering gear to fast servos.
RATES = (2.5, 10.0, 30.0, 60.0, 200.0, 1000.0)


def rate_convergence(model: HeadingModel, rates=RATES, metric: str = "rest", n: int = 100) -> dict:
    """The optimum of ``metric`` with the rudder rate-limited at each of ``rates`` (deg/s)
    against the ideal rudder's: t_f, its excess over the ideal one, that excess in units of
    tau = delta_max / R (the time from amidships to full rudder), and the first-order excess
    derived on the Nomoto plant (generated ``rate_limit_cost``: tau rest-to-rest, tau / 2 for
    the adjusting time entered under full rudder; for other metrics and plants only a
    comparison)."""
    from sptoc.laws.rudder_rate import rate_limit_cost
    from sptoc.ops import FLOAT

    ideal = solve_optimum(model, metric, n)
    rows = []
    for rate in rates:
        opt = solve_optimum(rate_limited(model, rad(rate)), metric, n)
        tau = model.delta_max / rad(rate)
        first_order = rate_limit_cost(FLOAT, model.delta_max, rad(rate))
        excess = opt.tf - ideal.tf
        rows.append(
            {
                "rate_deg_s": float(rate),
                "tf_s": opt.tf,
                "excess_s": excess,
                "excess_over_tau": excess / tau,
                "first_order_s": float(first_order[0 if metric == "rest" else 1]),
                "arcs": " ".join(arc_label(a) for a in opt.arcs),
                "certificate_ok": opt.ok,
                "solve_s": opt.elapsed_s,
            }
        )
    return {"metric": metric, "ideal_tf_s": ideal.tf, "rows": rows}


#: The servo lags (s) of the lag's convergence study (:func:`lag_convergence`).
LAGS = (0.1, 0.05, 0.025, 0.0125)


def lag_convergence(
    model: HeadingModel,
    lags=LAGS,
    rate: float | None = None,
    metric: str = "rest",
    n: int = 100,
) -> dict:
    """The optimum of ``metric`` with the servo lag T_s at each of ``lags`` (s) against the
    lagless one's (``model``, the ideal rudder, or with ``rate`` (deg/s) rate-limited): t_f,
    the excess over the lagless t_f, that excess over T_s and over T_s^2. Without a rate limit
    the excess is first order, c T_s with the constant derived on the Nomoto plant (generated
    ``lag_cost``: 2 ln 2 rest-to-rest, 1 for the adjusting time entered under full command;
    ``first_order_s``); with a rate limit the lag only changes how the rudder meets the bound
    and the excess is O(T_s^2) (``derivations/rudder_rate.py``, ``lag_rate_order``): to
    leading order the rudder area lost at each hold's entry (generated ``lag_rate_area``, R
    T_s^2 / 2) times the lagless optimum's multiplier density there
    (:func:`sptoc.verify.certificate.hold_entry_densities`; ``second_order_s``)."""
    from sptoc.laws.rudder_rate import lag_cost, lag_rate_area
    from sptoc.ops import FLOAT

    R = None if rate is None else rad(rate)
    base = model if R is None else rate_limited(model, R)
    lagless = solve_optimum(base, metric, n)
    if R is not None:
        twin = base if lagless.certified is lagless.refined else _twin(base, lagless.refined)
        density = sum(hold_entry_densities(twin, lagless.certified))
    rows = []
    for lag in lags:
        opt = solve_optimum(lagged(model, lag, R), metric, n)
        excess = opt.tf - lagless.tf
        row = {
            "lag_s": float(lag),
            "tf_s": opt.tf,
            "excess_s": excess,
            "excess_over_lag": excess / lag,
            "excess_over_lag2": excess / lag**2,
            "arcs": " ".join(arc_label(a) for a in opt.arcs),
            "certificate_ok": opt.ok,
            "solve_s": opt.elapsed_s,
        }
        if R is None:
            row["first_order_s"] = float(lag_cost(FLOAT, lag)[0 if metric == "rest" else 1])
        else:
            row["second_order_s"] = density * float(lag_rate_area(FLOAT, R, lag))
        rows.append(row)
    return {
        "metric": metric,
        "rudder_rate_max_deg_s": rate,
        "lagless_tf_s": lagless.tf,
        "order": 1 if R is None else 2,
        "rows": rows,
    }


def simulator_replay(opt: Optimum, scenario) -> float:
    """The largest deviation of the simulator's plant (``sptoc.runsetup.build``'s ServoPlant,
    its generated ``servo_rate``/``servo_lag`` and its RK4, ``sptoc.sampling.rk4``) driven open
    loop with the optimum's command from the optimum's states at its nodes, over the counted
    phases, each state over its largest magnitude (the heading as psi_e).

    The command is held over each interval of the optimum's grid, as the simulator holds it
    over a sample: the command itself where the optimum holds it (a lag without a rate limit;
    a command arc), and on a ramp the bound +-delta_max of its side: the simulator saturates
    the servo's rate inside RK4, so a command farther than R T_s is approached at exactly R,
    which is the ramp (it ends where the command arc begins, |delta| = delta_max - R T_s, at a
    node). Each interval takes enough RK4 steps to resolve the lag
    (:attr:`HeadingModel.lag_step`)."""
    from sptoc.ops import FLOAT
    from sptoc.runsetup import build
    from sptoc.sampling import rk4

    model, traj = opt.model, opt.refined
    if model.servo_lag is None:
        raise InputError("the simulator replay is for an optimum with a servo lag")
    su = build(scenario.with_(sweep=()))
    plant = su.plant
    counted = np.array([traj.phases[p].counted for p in traj.phase_of])
    end = int(np.flatnonzero(counted)[-1]) + 1
    commanded = model.commanded(traj.phases, traj.phase_of)
    x = list(plant.initial_state(su.psi0, su.r0))
    names = plant.state_names
    worst = 0.0
    scale = np.maximum(np.max(np.abs(traj.x), axis=1), 1e-9)
    for k in range(end):
        u = float(traj.u[k])
        if model.rudder_rate is None or commanded[k]:
            command = u
        else:
            command = math.copysign(model.delta_max, u)
        held = plant.hold_at(FLOAT, x, command, 0.0)
        steps = max(1, math.ceil(traj.h[k] / model.lag_step))
        for _ in range(steps):
            x = list(rk4(FLOAT, plant.f, x, held, traj.h[k] / steps))
        for i, name in enumerate(model.state_names):
            if i == model.heading:
                got = model.psi_e(traj.x[:, k + 1])
                sim = (su.psi0 + su.step) - x[plant.HEADING]
            else:
                got, sim = traj.x[i, k + 1], x[names.index(name)]
            worst = max(worst, abs(sim - got) / scale[i])
    return worst


def model_from_scenario(scenario) -> HeadingModel:
    """The OCP of a scenario's heading change, on the very plant its simulation builds; with
    the scenario's rudder rate limit (``rudder_rate_max_deg_s``) the rudder is a state
    (:func:`sptoc.verify.model.rate_limited`), with its servo lag (``servo_lag_s``) the rudder
    follows the command (:func:`sptoc.verify.model.lagged`, rate-limited or not). The servo is
    checked as the simulator checks it (``sptoc.actuator.check_servo``: InputError on a lag
    beyond 10 T or shorter than the integration step)."""
    sc = scenario.check()
    rate = sc.rudder_rate_max_deg_s
    lag = sc.servo_lag_s
    model = _ideal_rudder_model(scenario)
    if lag > 0.0:
        return lagged(model, lag, None if rate is None else rad(rate))
    return model if rate is None else rate_limited(model, rad(rate))


def _ideal_rudder_model(scenario) -> HeadingModel:
    from sptoc.actuator import check_servo
    from sptoc.runsetup import build

    su = build(scenario.with_(sweep=(), rudder_rate_max_deg_s=None, servo_lag_s=0.0))
    sc = scenario.check()
    rate = sc.rudder_rate_max_deg_s
    # the servo the simulator would accept (InputError otherwise: a lag beyond 10 T, or
    # shorter than the integration step)
    check_servo(su.plant, None if rate is None else rad(rate), sc.servo_lag_s, sc.ts / sc.substeps)
    plant = su.plant
    common = {
        "volt": float(scenario.volt),
        "speed_m_s": float(plant.speed),
        "delta_max_deg": deg(plant.delta_max),
        "readings": scenario.to_dict()["readings"],
    }
    if scenario.plant == "nomoto":
        return nomoto_model(
            plant.K,
            plant.T,
            plant.delta_max,
            su.step,
            r0=su.r0,
            params={"K": plant.K, "T": plant.T, **common},
        )
    x0 = np.asarray(plant.initial_state(su.psi0, su.r0), dtype=float)
    params = {
        "u0_m_s": float(plant.speed),
        "tau_u_N": float(plant.tau_u),
        "K_guess": plant.K,
        "T_guess": plant.T,
        **common,
    }
    return plant_model(plant, su.step, (plant.K, plant.T), params, x0=x0)
