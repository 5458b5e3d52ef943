"""A rate-limited rudder: the rudder angle delta a state, its rate delta_dot the control.

dx/dt = f(x, delta), d delta/dt = delta_dot, |delta_dot| <= R (rad/s), |delta| <= delta_max;
delta = 0 at the start (the vehicle at rest with the rudder amidships) and at the end (a rest
state: with the rudder still deflected the vehicle would turn on). The arcs are ramps (bang
arcs, delta_dot = +-R), holds at +-delta_max (bound arcs: the state constraint S = s delta -
delta_max <= 0 active, delta_dot = 0) and interior arcs; the reported switch times are every
corner of the rudder's trapezoid.

A plant clips the rudder to +-delta_max (``Plant.rhs``); the OCP bounds the rudder state itself,
so the clip is the identity on every admissible state, but its kink sits exactly on the holds
(CasADi differentiates it as 1/2 there, or 0 a rounding error beyond), so the plant is
evaluated without it (:func:`sptoc.verify.ops.unclipped_ops`).

Certificate (the maximum principle with the state constraint adjoined directly, H + eta S,
eta >= 0): on a hold delta_dot = 0 minimises H, so the costate of delta vanishes there, and
0 = d lambda_delta/dt = -lambda . df/d delta - s eta: the multiplier density is eta = -s lambda .
df/d delta (the ideal rudder's switching function (12) must call for more rudder than the bound
allows). The NLP pins delta at the hold's first node and lets the costate of delta run free
along it; the pin's multiplier nu is the constraint's multiplier lumped over the arc, s nu =
integral of eta dt:

- ``state_constraint_sign``: fraction of the inner nodes of the holds with eta > 0; must be 1
  (at the arc's ends eta may vanish: where the counted phase of the adjusting time ends on a
  hold the band takes over, lambda_r = 0 there).
- ``state_constraint_multiplier``: max over the holds of |s nu - integral of eta dt| over
  max |sigma| (Simpson's rule on the arc's nodes); fails also when s nu <= 0 on any hold. With
  lambda_delta' = -lambda . df/d delta along the arc and the pin's jump nu at its start,
  s nu - integral eta dt = s (lambda_delta(entry-) - lambda_delta(exit)), the switching function
  at the two junctions, each within ``SWITCH_TOL`` max |sigma|: tolerance 2 ``SWITCH_TOL``. A
  hold that ends the counted phase of the adjusting time has no exit junction (the band takes
  over): only its sign is checked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from sptoc.errors import SolverFailed
from sptoc.ops import FLOAT
from sptoc.units import deg
from sptoc.verify import adjusting as closed
from sptoc.verify.certificate import SWITCH_TOL, Check
from sptoc.verify.guesses import ramped_bang_bang
from sptoc.verify.multiphase import SATURATED, Arc, corners
from sptoc.verify.ops import unclipped_ops
from sptoc.verify.rudders.base import Rudder, check, with_rudder_state

#: The slowest rudder the OCP accepts: from amidships to delta_max in this many Nomoto time
#: constants T (beyond, the manoeuvre's horizon is so long in T that the guess's fixed-step
#: integration, T / 5 at most, would need far more steps than it takes).
SLOWEST_RUDDER = 1000.0


def rate_limited(model, rate: float):
    """``model`` (the ideal rudder) with the rudder rate-limited: state (x, delta), control
    delta_dot (the module docstring). The smoothed twin, when ``model`` has one, is the
    rate-limited twin of its twin.

    Parameters
    ----------
    model
        A :class:`~sptoc.verify.model.HeadingModel` with the ideal rudder.
    rate
        The rudder rate limit R (rad/s).

    Returns
    -------
    HeadingModel
        The model with the rudder its last state, ``steering`` a :class:`RateLimited`.

    Raises
    ------
    InputError
        ``rate`` not positive and finite, slower than :data:`SLOWEST_RUDDER`, or ``model``
        with a rudder state already.
    """
    check_rate(model, rate)
    return RateLimited(float(rate)).attach(model)


def check_rate(model, rate) -> None:
    """InputError unless ``rate`` (rad/s) is a rudder rate limit the OCP can solve with on
    ``model``."""
    check(
        isinstance(rate, (int, float)) and math.isfinite(rate) and rate > 0,
        f"the rudder rate limit must be a positive, finite number (got {rate!r} rad/s)",
    )
    T = model.nomoto_KT[1]
    check(
        model.delta_max / rate <= SLOWEST_RUDDER * T,
        f"the rudder rate limit {math.degrees(rate):g} deg/s is too slow for the OCP: the rudder "
        f"must reach delta_max within {SLOWEST_RUDDER:g} Nomoto time constants "
        f"(at least {math.degrees(model.delta_max / (SLOWEST_RUDDER * T)):.3g} deg/s)",
    )


@dataclass(frozen=True)
class RateLimited(Rudder):
    """The rate-limited rudder, its rate limit ``rate`` (rad/s)."""

    rate: float

    def attach(self, model):
        check(model.rudder is None, "the model's rudder is rate-limited or lagged already")
        n = model.nx
        x, u = ca.SX.sym("x", n + 1), ca.SX.sym("delta_dot")
        plant_f = model.f if model.f_of is None else model.f_of(unclipped_ops(model.delta_max))
        f = ca.Function("f", [x, u], [ca.vertcat(plant_f(x[:n], x[n]), u)])
        return with_rudder_state(model, f, self, {"rudder_rate_max_deg_s": math.degrees(self.rate)})

    def u_max(self, model) -> float:
        return self.rate

    def ramp_time(self, model) -> float:
        """The time from amidships to delta_max, delta_max / R (s)."""
        return model.delta_max / self.rate

    #: the model's control per unit rudder rate (the guess's trapezoid is written in rates)
    control_per_rate = 1.0

    def hold_entry(self, model) -> float:
        """|delta| where a hold begins: delta_max."""
        return model.delta_max

    def hold_gap(self, model, duration: float) -> float:
        """delta_max - |delta| at the end of a hold of ``duration``: 0, the rudder is held at
        the bound."""
        return 0.0

    def nomoto_hold(self, model, x, sign: float, duration: float, K: float, T: float):
        """The Nomoto state (psi_e, r, delta) after a hold of ``duration`` at sign *
        delta_max from ``x`` (generated ``nomoto_rate_arc`` at rate 0)."""
        from sptoc.laws.rudder_rate import nomoto_rate_arc

        return nomoto_rate_arc(FLOAT, *x, 0.0, duration, K, T)

    def starts(self, model) -> tuple:
        """The trapezoid's fit, then the fit that always reverses (its plateau, see
        :func:`sptoc.verify.guesses.ramped_bang_bang`)."""
        return (lambda: ramped_bang_bang(model), lambda: ramped_bang_bang(model, crossing=True))

    def rest_arcs(self, model) -> list[tuple[float, float | None, float]]:
        """The trapezoid that always reverses (``ramped_bang_bang(model, crossing=True)``) as
        ramps (+-R) and holds (delta_dot = 0 at +-delta_max); a ramp through amidships is one
        arc, corners of zero duration are dropped."""
        times, rudder = ramped_bang_bang(model, crossing=True).corners
        spans = []
        for k, dur in enumerate(np.diff(times)):
            slope = rudder[k + 1] - rudder[k]
            if slope == 0.0:
                arc = (0.0, math.copysign(model.delta_max, rudder[k]))
            else:
                arc = (math.copysign(self.u_max(model), slope), None)
            if dur <= 0.0:
                continue
            if spans and spans[-1][:2] == arc:  # a ramp through amidships: one arc
                spans[-1] = (*arc, spans[-1][2] + float(dur))
            else:
                spans.append((*arc, float(dur)))
        return spans

    def sweep_time(self, model) -> float:
        return 2.0 * model.delta_max / self.rate

    def node_bounds(self, model, phases, first, lbz, ubz, scale) -> None:
        """|delta| <= delta_max at every node, except on a hold past its first node, where the
        rudder is pinned to the bound (a second active bound on the same value would make the
        multipliers non-unique; with delta_dot = 0 the pin implies it)."""
        i = model.rudder
        lbz[i], ubz[i] = -model.delta_max / scale[i], model.delta_max / scale[i]
        for p, ph in enumerate(phases):
            if ph.hold is not None:
                lbz[i, first[p] + 1 : first[p + 1] + 1] = -np.inf
                ubz[i, first[p] + 1 : first[p + 1] + 1] = np.inf
                lbz[i, first[p]] = ubz[i, first[p]] = ph.hold / scale[i]

    def held_signs(self, model, traj, idx, u):
        """A hold: the rudder at |delta| >= SATURATED delta_max at both nodes of the interval."""
        d = traj.x[model.rudder, idx[0] : idx[-1] + 2] / model.delta_max
        return [
            float(np.sign(d[k]))
            if min(d[k] * d[k + 1], abs(d[k]), abs(d[k + 1])) >= SATURATED
            else None
            for k in range(len(u))
        ]

    def hold_control(self, model, sign: float) -> float:
        """delta_dot = 0 (``Phase.hold`` is the rudder, pinned at the arc's first node)."""
        return 0.0

    def other_readings(self) -> tuple:
        return (completed_sweep, bounded_ramps)

    def checks(self, ev) -> dict:
        return state_constraint(ev) if ev.hold.any() else {}

    def switch_times(self, found) -> list[float]:
        return corners(found)

    def describe(self, signs: str) -> str:
        return (
            f"rudder as a state, control its rate; arcs {signs or '-'} (+R/-R the rudder "
            "rate at its limit, =+/=- the rudder held at +/-delta_max, i interior)"
        )

    def arc_json(self, model, a) -> dict:
        """``type`` (``delta_dot=+rate``, ``delta_dot=-rate``, ``delta=+delta_max``,
        ``delta=-delta_max`` or ``interior``), ``delta_dot_deg_s`` and ``rudder_deg`` (None
        where it moves)."""
        sign = "+" if a.sign > 0 else "-"
        if a.bound:
            kind, rate, rudder = f"delta={sign}delta_max", 0.0, deg(a.sign * model.delta_max)
        elif a.sign:
            kind, rate, rudder = f"delta_dot={sign}rate", deg(a.sign * self.u_max(model)), None
        else:
            kind, rate, rudder = "interior", None, None
        return {"type": kind, "delta_dot_deg_s": rate, "rudder_deg": rudder}

    def closed_form(self, model, metric: str):
        """``rest``: the closed-form-in-arcs shooting
        :func:`sptoc.verify.adjusting.rate_limited_rest` (None when it finds no trapezoid: no
        check, not a failure); ``adjusting``: none."""
        if metric != "rest":
            return None
        try:
            return closed.rate_limited_rest(model)[:2]
        except SolverFailed:
            return None

    def direct_bound(self, model, found, h: float, T: float) -> tuple[float, str]:
        """(1 + corners) h^2 / T + max(0, h - delta_max / R): a ramp from or to rest shorter
        than h is spread over one interval, which costs up to (h - delta_max / R) / 2 at each
        end (|sigma| delta_max = 1 at rest by H = 0)."""
        bound = (1 + len(corners(found))) * h * h / T + max(0.0, h - self.ramp_time(model))
        return bound, " + max(0, h - delta_max / rate)"


def completed_sweep(model, found: list[Arc]) -> list[Arc] | None:
    """The other reading of arcs that end on a sweep from one bound towards the other: the
    sweep completes (:meth:`Rudder.sweep_time`, 2 delta_max / R) and the rudder is held at the
    far bound until the end. When the end of the counted phase falls within a grid interval of
    the rudder reaching that bound, the direct solution cannot tell the two apart. None when the
    arcs do not end so."""
    if len(found) < 2:
        return None
    held, last = found[-2], found[-1]
    if not (held.bound and not last.bound and last.sign == -held.sign):
        return None
    sweep = model.steering.sweep_time(model)
    end = last.start + sweep
    return [
        *found[:-1],
        Arc(last.sign, last.start, end),
        Arc(last.sign, end, max(last.end, end + 0.25 * sweep), True),
    ]


def bounded_ramps(model, found: list[Arc]) -> list[Arc] | None:
    """The other reading of arcs with a ramp that would carry the rudder past where a hold
    begins (``hold_entry``: delta_max; with a lag delta_max - R T_s): the ramp ends there and
    the rest of it is a hold (merged into a hold of the same sign that follows). A hold shorter
    than a grid interval is smeared by the direct solution into the ramps beside it and read as
    one ramp too long to be admissible; its refinement then has no feasible point nearby. The
    rudder is followed from amidships along the arcs: a ramp moves it by R times its duration, a
    hold puts it at the bound less ``hold_gap``, an interior arc leaves it unknown until the next
    hold. None when no ramp goes past the bound."""
    rudder = model.steering
    dm, R = model.delta_max, rudder.rate
    limit = rudder.hold_entry(model)
    out: list[Arc] = []
    delta: float | None = 0.0
    changed = False
    for a in found:
        if a.bound:
            if out and out[-1].bound and out[-1].sign == a.sign:  # the hold split off before
                out[-1] = Arc(a.sign, out[-1].start, a.end, True)
            else:
                out.append(a)
            delta = a.sign * (dm - rudder.hold_gap(model, a.duration))
        elif a.sign and delta is not None:
            reach = a.sign * delta + R * a.duration  # the rudder on the ramp's side at its end
            if reach > limit * (1.0 + 1e-12):
                hit = a.start + (limit - a.sign * delta) / R
                out += [Arc(a.sign, a.start, hit), Arc(a.sign, hit, a.end, True)]
                delta, changed = a.sign * limit, True
            else:
                out.append(a)
                delta = delta + a.sign * R * a.duration
        else:
            out.append(a)
            delta = None
    return out if changed else None


def _eta_function(model) -> ca.Function:
    """eta(x, u, lambda) = -sign(delta) lambda . df/d delta, the state constraint's multiplier
    density on a hold."""
    x, d, lam = ca.SX.sym("x", model.nx), ca.SX.sym("d"), ca.SX.sym("lam", model.nx)
    f = model.f(x, d)
    df_dr = ca.jacobian(f, x)[:, model.rudder]
    s = ca.sign(x[model.rudder])
    return ca.Function("eta", [x, d, lam], [-s * ca.dot(lam, df_dr)])


def _eta_at_nodes(model, traj) -> np.ndarray:
    """eta at every node (lambda at a node: the costate at the right node of the interval
    before it; the first node takes the first interval's)."""
    n = len(traj.u)
    lam_nodes = np.hstack([traj.lam[:, :1], traj.lam])
    return np.asarray(
        _eta_function(model).map(n + 1)(traj.x, np.append(traj.u, 0.0), lam_nodes)
    ).ravel()


def hold_entry_densities(model, traj) -> list[float]:
    """The multiplier density eta of the state constraint at the first node of each hold of a
    rate-limited model's counted phases, in order: the cost of the rudder area lost at the
    hold's entry, per unit area (the maximum principle's sensitivity;
    :func:`sptoc.verify.studies.lag_convergence` prices the lag's lost area with it)."""
    eta = _eta_at_nodes(model, traj)
    first = np.concatenate([[0], np.cumsum([ph.intervals for ph in traj.phases])])
    return [
        float(eta[first[p]])
        for p, ph in enumerate(traj.phases)
        if ph.hold is not None and ph.counted
    ]


def state_constraint(ev) -> dict[str, Check]:
    """``state_constraint_sign`` and ``state_constraint_multiplier`` (the module docstring)."""
    from scipy.integrate import simpson

    traj, model = ev.traj, ev.model
    eta = _eta_at_nodes(model, traj)
    smax = float(np.max(np.abs(ev.sigma[ev.counted & ~ev.hold])))
    right, mismatch, signs = [], [], []
    first = np.concatenate([[0], np.cumsum([ph.intervals for ph in traj.phases])])
    for p, ph in enumerate(traj.phases):
        if ph.hold is None:
            continue
        nodes = np.arange(first[p], first[p + 1] + 1)
        right.append(eta[nodes[1:-1]] > 0.0)
        integral = float(simpson(eta[nodes], dx=traj.durations[p] / ph.intervals))
        lumped = float(np.sign(ph.hold) * traj.nu[model.rudder, first[p]])
        signs.append(lumped > 0.0)
        after = traj.phases[p + 1] if p + 1 < len(traj.phases) else None
        if after is not None and after.counted and after.control is not None:
            mismatch.append(abs(lumped - integral) / smax)  # an exit junction to a ramp
    frac = float(np.mean(np.concatenate(right)))
    worst = float(max(mismatch, default=0.0))
    return {
        "state_constraint_sign": Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the inner nodes of the delta = +-delta_max arcs with the multiplier "
            "density eta = -sign(delta) lambda.df/ddelta > 0",
        ),
        "state_constraint_multiplier": Check(
            worst,
            2 * SWITCH_TOL,
            bool(all(signs) and worst <= 2 * SWITCH_TOL),
            "max over the bound arcs of |s nu - integral eta dt| / max |sigma| (nu: the NLP "
            "multiplier of the pin delta = s delta_max, s nu > 0 required)",
        ),
    }
