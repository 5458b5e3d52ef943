"""Closed forms on the Nomoto plant, the cross-checks of the OCPs.

Rest-to-rest: ``toc_times`` of :mod:`sptoc.laws.toc` (derived in ``derivations/toc.py``).

Minimum 2 % adjusting time (derived here from the same laws). Let b be the band. After t_a the
heading error must stay in [-b, b] for ever, so the state (b, r_a) at t_a must be able to stop
inside the band: full opposite rudder from (b, r) stops after a heading change equal to the
switching curve l_T (15) at r, so r_a <= r*, with l_T(r*) = 2b. The set of states reachable
from rest at time t is convex (linear plant, box control), so the first time it meets the
half-line {psi_e = b, r <= r*} it meets it

- (A) where it is tangent to psi_e = b, i.e. after full rudder all along, if the rate there,
  r_A, is <= r*: t_a = t_A, the time full rudder takes from rest to psi_e = b. No reversal
  happens before t_a. This is the case of a 2 % band on the WL-3 Nomoto model: full-speed
  yaw K delta_max stops within about T K delta_max (1 - ln 2) < 2b;
- (B) otherwise at the end (b, r*), reached time-optimally: the rest-to-rest manoeuvre to
  psi_e = -b (a step of |step| + b), whose braking arc passes through (b, r*):
  t_a = t_f(|step| + b) - t_brake, t_brake the time from (2b, r*) relative to -b.

Every time comes from the generated ``toc_times``, ``toc_times_from_state`` and
``toc_switch_state``; t_A is the switch time of the rest-to-rest manoeuvre to the shifted
target c that reverses exactly at psi_e = b. The roots r* and c are the only numerical steps.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import brentq

from sptoc.errors import InputError, SolverFailed
from sptoc.ops import FLOAT

if TYPE_CHECKING:
    from sptoc.verify.model import HeadingModel


def rest_to_rest(model: HeadingModel) -> tuple[float, float]:
    """(t_switch, t_f) of (8) from rest by the closed form (Nomoto plant only)."""
    from sptoc.laws.toc import toc_times

    K, T = _nomoto(model)
    return tuple(float(v) for v in toc_times(FLOAT, abs(model.step), K, T, model.delta_max))


def adjusting(model: HeadingModel) -> tuple[list[float], float]:
    """(switch times before t_a, t_a): the minimum 2 % adjusting time (Nomoto only)."""
    from sptoc.laws.toc import switching_curve, toc_switch_state, toc_times, toc_times_from_state

    K, T = _nomoto(model)
    dm, b, s = model.delta_max, model.band, abs(model.step)
    kd = K * dm
    r_star = brentq(
        lambda r: switching_curve(FLOAT, r, K, T, dm) - 2 * b,
        0.0,
        2 * b / T + 10 * kd,
        xtol=1e-15,
        rtol=1e-15,
    )
    # (A): the rest-to-rest manoeuvre to target c reverses at psi_e = c + psi_s(s - c) = b
    c_lo = b - switching_curve(FLOAT, kd, K, T, dm)  # there the reversal is below b: r_s < K dm

    def miss(c):
        return c + toc_switch_state(FLOAT, s - c, 0.0, K, T, dm)[0] - b

    # on a large step the yaw rate reaches K dm to rounding before the reversal (150 deg at 2 V):
    # then miss(c_lo) is zero up to rounding, and c_lo is the root
    c = c_lo if miss(c_lo) >= 0.0 else brentq(miss, c_lo, b, xtol=1e-15, rtol=1e-15)
    if toc_switch_state(FLOAT, s - c, 0.0, K, T, dm)[1] <= r_star:
        return [], float(toc_times(FLOAT, s - c, K, T, dm)[0])
    # (B)
    t_switch, t_f = toc_times(FLOAT, s + b, K, T, dm)
    t_brake = toc_times_from_state(FLOAT, 2 * b, r_star, K, T, dm)[1]
    return [float(t_switch)], float(t_f - t_brake)


def _nomoto(model: HeadingModel) -> tuple[float, float]:
    if model.plant != "nomoto":
        raise InputError(f"the closed forms hold for the Nomoto plant only, not {model.plant!r}")
    return model.nomoto_KT


#: The rudder-rate sequences of the rate-limited rest-to-rest manoeuvre on the Nomoto plant, in
#: units of the rate limit R (0: the rudder held at the bound the ramp before it reached), with
#: the starting durations of their ramps in units of min(tau, t_q): tau = delta_max / R, and t_q
#: the quarter time of the rest-to-rest turn of the triple integrator d3 psi / dt3 = K R (ramps
#: t_q, 2 t_q, t_q, psi_e0 = 2 K R t_q^3), the slow-rudder limit. The trapezoid, the one-sided
#: ones, and the triangle of a rudder too slow to reach delta_max.
TRAPEZOIDS = (
    ((1, 0, -1, 0, 1), (1.0, 2.0, 1.0)),
    ((1, 0, -1, 1), (1.0, 1.5, 0.5)),
    ((1, -1, 0, 1), (0.5, 1.5, 1.0)),
    ((1, -1, 1), (1.0, 2.0, 1.0)),
)


def rate_limited_rest(model: HeadingModel) -> tuple[list[float], float, tuple[int, ...]]:
    """(arc junction times, t_f, rate sequence) of the rate-limited rest-to-rest optimum on the
    Nomoto plant, by closed-form shooting in the arc durations: the state after each arc is the
    generated ``nomoto_rate_arc``; the unknowns are the durations of the arcs of one of
    :data:`TRAPEZOIDS`, the equations psi_e = r = delta = 0 at the end and delta = +-delta_max
    where each hold starts, solved by least squares with the durations >= 0 (scipy). Its holds
    start from the ideal bang-bang's arcs (``toc_times``) less 1.5 tau (the ramps centred half a
    ramp after the jumps). The answer is the fastest sequence that solves its equations with the
    rudder within +-delta_max. Independent of the OCP (no transcription, no IPOPT).

    With a servo lag (a lagged, rate-limited model) each hold is a command arc: the command held
    at the bound, the rudder approaching it (the generated ``nomoto_lag_arc``), starting where
    the ramp meets the command bound, |delta| = delta_max - R T_s."""
    from scipy.optimize import least_squares

    from sptoc.laws.rudder_rate import nomoto_rate_arc
    from sptoc.laws.toc import toc_times

    K, T = _nomoto(model)
    steering = model.steering
    dm, R, step = model.delta_max, steering.rate, abs(model.step)
    entry = steering.hold_entry(model)  # |delta| where a hold begins
    tau = dm / R
    unit = min(tau, (step / (2.0 * K * R)) ** (1.0 / 3.0))
    t_s, t_f = (float(v) for v in toc_times(FLOAT, step, K, T, dm))
    holds = {1: max(t_s - 1.5 * tau, 0.1 * t_s), -1: max(t_f - t_s - 1.5 * tau, 0.1 * (t_f - t_s))}
    best = None
    for seq, ramps in TRAPEZOIDS:
        held = [seq[k - 1] if rate == 0 else 0 for k, rate in enumerate(seq)]  # bound of a hold

        def arcs_from(d, seq=seq, held=held):
            """The states at the arc junctions and the rudder at each hold's start."""
            x, at_bound, xs = (step, 0.0, 0.0), [], []
            for rate, bound, dur in zip(seq, held, d, strict=True):
                if bound:  # a hold: the rudder (with a lag, the command) held at the bound
                    at_bound.append(x[2] - bound * entry)
                    x = steering.nomoto_hold(model, x, bound, dur, K, T)
                else:
                    x = nomoto_rate_arc(FLOAT, *x, rate * R, dur, K, T)
                xs.append(x)
            return xs, at_bound

        def miss(d):
            xs, at_bound = arcs_from(d)
            x = xs[-1]
            return np.array([x[0] / step, x[1] * T / step, x[2] / dm, *np.array(at_bound) / dm])

        shares = iter(ramps)
        start = [holds[b] if b else next(shares) * unit for b in held]
        sol = least_squares(miss, start, bounds=(0.0, np.inf), xtol=1e-15, ftol=1e-15, gtol=1e-15)
        corners = np.cumsum(sol.x)
        rudder = np.array([x[2] for x in arcs_from(sol.x)[0]])
        if np.max(np.abs(sol.fun)) > 1e-10 or np.max(np.abs(rudder)) > dm * (1 + 1e-9):
            continue
        if best is None or corners[-1] < best[1]:
            best = ([float(c) for c in corners[:-1]], float(corners[-1]), seq)
    if best is None:
        raise SolverFailed("Shooting_Failed", "no trapezoid solves the rest-to-rest conditions")
    return best


def lagged_rest(model: HeadingModel) -> tuple[list[float], float, tuple[int, ...]]:
    """(switch times, t_f, command signs) of the rest-to-rest optimum of the Nomoto plant with a
    servo lag and no rate limit, by closed-form shooting: the command is bang-bang, +delta_max,
    -delta_max, +delta_max (the rudder a state: Feldbaum's two switches), each arc the generated
    ``nomoto_lag_arc``; the unknowns are the three durations, the equations psi_e = r = delta =
    0 at the end, solved by least squares with the durations >= 0 (scipy), from the ideal
    rudder's ``toc_times`` with the first-order shifts (the third arc T_s ln 2, see
    ``derivations/rudder_rate.py``). Independent of the OCP (no transcription, no IPOPT)."""
    from scipy.optimize import least_squares

    from sptoc.laws.rudder_rate import nomoto_lag_arc
    from sptoc.laws.toc import toc_times

    K, T = _nomoto(model)
    dm, lag, step = model.delta_max, model.steering.lag, abs(model.step)
    t_s, t_f = (float(v) for v in toc_times(FLOAT, step, K, T, dm))
    seq = (1, -1, 1)

    def miss(d):
        x = (step, 0.0, 0.0)
        for sign, dur in zip(seq, d, strict=True):
            x = nomoto_lag_arc(FLOAT, *x, sign * dm, dur, K, T, lag)
        return np.array([x[0] / step, x[1] * T / step, x[2] / dm])

    start = [t_s, t_f - t_s + lag * np.log(2.0), lag * np.log(2.0)]
    sol = least_squares(miss, start, bounds=(0.0, np.inf), xtol=1e-15, ftol=1e-15, gtol=1e-15)
    if np.max(np.abs(sol.fun)) > 1e-10:
        raise SolverFailed("Shooting_Failed", "no bang-bang command solves the rest conditions")
    corners = np.cumsum(sol.x)
    return [float(c) for c in corners[:-1]], float(corners[-1]), seq


def rate_limited_entry(model: HeadingModel) -> float:
    """The time the rate-limited rudder, ramped from amidships to full (delta_max / R) and held,
    takes to bring psi_e from the step to the band (Nomoto plant, generated ``nomoto_rate_arc``,
    root by brentq): the minimum 2 % adjusting time when the vehicle can still keep the band
    after it (case (A) of :func:`adjusting` with a rudder fast enough to brake in time)."""
    from sptoc.laws.rudder_rate import nomoto_rate_arc

    K, T = _nomoto(model)
    dm, R, b, s = model.delta_max, model.steering.rate, model.band, abs(model.step)
    tau = dm / R

    def excess(t):
        x = nomoto_rate_arc(FLOAT, s, 0.0, 0.0, R, min(t, tau), K, T)
        return nomoto_rate_arc(FLOAT, *x, 0.0, max(t - tau, 0.0), K, T)[0] - b

    hi = tau + s / (K * dm) + 10 * T  # full rudder turns at K delta_max after a few T
    return float(brentq(excess, 0.0, hi, xtol=1e-15, rtol=1e-15))


def rate_limited_band_cut(model: HeadingModel) -> float:
    """An upper bound on the rate-limited minimum 2 % adjusting time (Nomoto plant): the time at
    which the rate-limited rest-to-rest optimum to the far edge of the band (a step of |step| +
    b, :func:`rate_limited_rest`, its arcs the generated ``nomoto_rate_arc``) enters the band,
    psi_e = b (root by brentq). From there it comes to rest at psi_e = -b with the yaw rate of
    one sign (checked on 200 points per arc, else SolverFailed), so it keeps the band: an
    admissible manoeuvre of the adjusting problem, whose minimum is at most this (unlike the ideal
    rudder's case (B) not equal to it: the optimum's rudder brakes inside the band). Independent
    of the OCP."""
    from dataclasses import replace

    from sptoc.laws.rudder_rate import nomoto_rate_arc

    K, T = _nomoto(model)
    # asked of the rudder's parameters, not its class: verify.rudders.rate builds on this module
    if getattr(model.steering, "rate", None) is None or hasattr(model.steering, "lag"):
        raise InputError("the band cut is the rate-limited rudder's (no servo lag)")
    b, s, R = model.band, abs(model.step), model.steering.rate
    far = replace(model, x0=np.array([s + b, 0.0, 0.0]), band_of=None)
    corners, t_f, seq = rate_limited_rest(far)
    durations = np.diff([0.0, *corners, t_f])

    def state(t):
        x, t0 = (s + b, 0.0, 0.0), 0.0
        for rate, dur in zip(seq, durations, strict=True):
            x = nomoto_rate_arc(FLOAT, *x, rate * R, min(dur, max(t - t0, 0.0)), K, T)
            t0 += dur
        return x

    ts = np.linspace(0.0, t_f, 200 * len(seq) + 1)
    if min(state(t)[1] for t in ts) < -1e-12 * s / T:
        raise SolverFailed("Shooting_Failed", "the far-edge manoeuvre turns back: no band cut")
    k = int(np.argmax([state(t)[0] <= 2.0 * b for t in ts]))
    return float(brentq(lambda t: state(t)[0] - 2.0 * b, ts[k - 1], ts[k], xtol=1e-15, rtol=1e-15))
