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

from scipy.optimize import brentq
from sptoc.verify.model import HeadingModel

from sptoc.errors import InputError
from sptoc.ops import FLOAT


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
    c = brentq(
        lambda c: c + toc_switch_state(FLOAT, s - c, 0.0, K, T, dm)[0] - b,
        c_lo,
        b,
        xtol=1e-15,
        rtol=1e-15,
    )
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
