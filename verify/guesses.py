"""Initial guesses of the direct method (:func:`sptoc.verify.ocp.solve_direct`).

- :class:`BangBang`, :func:`bang_bang`: the one-switch bang-bang manoeuvre, for a model whose
  control is the rudder (or a lag's command);
- :class:`RampedBangBang`, :func:`ramped_bang_bang`: the bang-bang command followed by a
  rate-limited rudder (a trapezoid), for a rate-limited model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from sptoc.errors import SolverFailed
from sptoc.ops import FLOAT

if TYPE_CHECKING:
    from sptoc.verify.model import HeadingModel


@dataclass(frozen=True)
class BangBang:
    """A one-switch manoeuvre: rudder s delta_max until t_s, -s delta_max until t_f, then 0."""

    sign: float
    t_s: float
    t_f: float
    delta_max: float

    def rudder(self, t: np.ndarray) -> np.ndarray:
        """Rudder on each interval [t_i, t_i+1) of the nodes t, by equal area across t_s, t_f."""
        t = np.asarray(t, dtype=float)
        lo, hi = t[:-1], t[1:]
        first = np.clip(np.minimum(hi, self.t_s) - lo, 0.0, None)
        second = np.clip(np.minimum(hi, self.t_f) - np.maximum(lo, self.t_s), 0.0, None)
        return self.sign * self.delta_max * (first - second) / (hi - lo)

    def control(self, t: np.ndarray) -> np.ndarray:
        """The OCP's control on each interval of the nodes t: the rudder."""
        return self.rudder(t)


def bang_bang(model: HeadingModel) -> BangBang:
    """The initial guess of a model whose control is the rudder: the one-switch bang-bang
    manoeuvre of the model itself, by shooting.

    Full rudder towards the target until t_s, then full opposite rudder until the yaw rate
    vanishes at t_f; t_s is found by root finding so that the heading error is zero there. On
    the Nomoto plant this is the closed form ``toc_times``, which also brackets the search on
    any plant. Other rest states (sway) are left as they fall.
    """
    from scipy.optimize import brentq

    from sptoc.laws.toc import toc_times

    K, T = model.nomoto_KT
    s = math.copysign(1.0, model.step)
    t_s0, t_f0 = toc_times(FLOAT, abs(model.step), K, T, model.delta_max)
    steps = 2000
    dt = 4.0 * t_f0 / steps
    roll = model.rk4(math.ceil(dt / model.lag_step)).mapaccum(steps)
    grid = dt * np.arange(steps + 1)

    def stop(t_s):
        """(time, s * psi_e) where the yaw rate first returns to zero after the switch."""
        rudder = BangBang(s, t_s, grid[-1], model.delta_max).rudder(grid)
        x = np.hstack([model.x0[:, None], np.asarray(roll(model.x0, rudder, dt))])
        r = s * x[model.rate]
        k0 = int(np.searchsorted(grid, t_s))
        past = np.flatnonzero(r[k0 + 1 :] <= 0.0)
        if not past.size:
            return grid[-1], -abs(model.step)  # still turning at the horizon: too late a switch
        k = k0 + 1 + int(past[0])
        w = r[k - 1] / (r[k - 1] - r[k]) if r[k - 1] != r[k] else 1.0
        e = s * model.psi_e(x)
        return grid[k - 1] + w * dt, e[k - 1] + w * (e[k] - e[k - 1])

    hi = 1.5 * t_s0
    while stop(hi)[1] > 0.0:
        hi *= 1.5
        if hi > grid[-1]:
            raise SolverFailed(
                "Guess_Failed", "no bang-bang manoeuvre of the plant reaches the target"
            )
    t_s = brentq(lambda ts: stop(ts)[1], 0.0, hi, xtol=1e-9 * hi)
    return BangBang(s, float(t_s), float(stop(t_s)[0]), model.delta_max)


@dataclass(frozen=True)
class RampedBangBang:
    """The bang-bang command s delta_max until t_s, -s delta_max until t_c, then 0, followed by
    a rudder that moves towards the command at its rate limit (a trapezoid, or a triangle when
    it has no time to reach delta_max). ``t_f``: when the rudder is back at zero."""

    sign: float
    t_s: float
    t_c: float
    delta_max: float
    rate: float
    #: the model's control per unit rudder rate: 1 (the control is the rate), T_s on a lagged
    #: model (the command's offset from the rudder)
    per_rate: float = 1.0

    @property
    def corners(self) -> tuple[np.ndarray, np.ndarray]:
        """(times, rudder) of the corners of the piecewise-linear rudder, from 0 to t_f."""
        s, dm, R = self.sign, self.delta_max, self.rate
        t_up = min(dm / R, self.t_s)
        a1 = s * R * t_up
        t_down = self.t_s + min((abs(a1) + dm) / R, self.t_c - self.t_s)
        a2 = a1 - s * R * (t_down - self.t_s)
        t_f = self.t_c + abs(a2) / R
        return (
            np.array([0.0, t_up, self.t_s, t_down, self.t_c, t_f]),
            np.array([0.0, a1, a1, a2, a2, 0.0]),
        )

    @property
    def t_f(self) -> float:
        return float(self.corners[0][-1])

    def rudder_at(self, t: np.ndarray) -> np.ndarray:
        tc, dc = self.corners
        return np.interp(t, tc, dc)

    def control(self, t: np.ndarray) -> np.ndarray:
        """The OCP's control on each interval of the nodes t: the mean rudder rate (so that the
        rudder is exact at the nodes), times :attr:`per_rate`."""
        t = np.asarray(t, dtype=float)
        return self.per_rate * np.diff(self.rudder_at(t)) / np.diff(t)


def ramped_bang_bang(model: HeadingModel, crossing: bool = False) -> RampedBangBang:
    """The initial guess of a rate-limited model (``model.steering.rate``, the rate limit R):
    the :class:`RampedBangBang` whose command times (t_s, t_c) bring psi_e and the yaw rate to
    zero when the rudder is back at zero, by bounded least squares on the model itself (on the
    Nomoto plant this is the trapezoid of the optimum). Starts from the ideal rudder's closed
    form ``toc_times``, the reversal delayed by half the time the rudder takes to reach
    delta_max (the first-order effect of the first ramp). It is only a guess: the best fit is
    taken as it is. Other rest states (sway) are left as they fall. The control is the rudder's
    ``control_per_rate`` times the rate (1; T_s, the command's offset, on a rate-limited lag,
    where the trapezoid may leave the command bound near +-delta_max: the NLP corrects that).

    The unknowns (t_s, t_c - t_s) have a plateau: while the reversal ends before the rudder
    crosses amidships (t_c - t_s < |a1| / R, a1 the rudder at t_s), the command 0 after t_c
    carries the rudder on to zero at the same rate, so the end state does not depend on t_c and
    the fit stalls there without ever reversing the rudder (a manoeuvre that never brakes; on a
    small step with a slow rudder the start lies in it: 5 deg at 30 deg/s on WL-3). With
    ``crossing`` the second unknown is the time the rudder spends past amidships instead,
    q = t_c - t_s - |a1| / R >= 0, so every reversal crosses to the other side and the plateau
    is gone; the start is the Nomoto plant's trapezoid or triangle of the closed-form shooting
    (:func:`sptoc.verify.adjusting.rate_limited_rest`'s starting ramps: the triple integrator's
    quarter time t_q where the rudder is too slow to reach delta_max within it)."""
    from scipy.optimize import least_squares

    from sptoc.laws.toc import toc_times

    K, T = model.nomoto_KT
    s, dm, R = math.copysign(1.0, model.step), model.delta_max, model.steering.rate
    t_s0, t_f0 = (float(v) for v in toc_times(FLOAT, abs(model.step), K, T, dm))
    steps = 2000
    roll = model.rk4(1).mapaccum(steps)
    scale = np.array([abs(model.step), abs(model.step) / T])

    per_rate = model.steering.control_per_rate
    tau = dm / R

    def guess(p):  # p = (t_s, t_c - t_s), or with crossing (t_s, q)
        t_s = float(p[0])
        reversal = float(p[1]) + (min(t_s, tau) if crossing else 0.0)
        return RampedBangBang(s, t_s, t_s + reversal, dm, R, per_rate)

    def miss(p):
        g = guess(p)
        t = np.linspace(0.0, g.t_f, steps + 1)
        x_end = np.asarray(roll(model.x0, g.control(t), g.t_f / steps))[:, -1]
        return np.array([model.psi_e(x_end), x_end[model.rate]]) / scale

    if crossing:
        # the rudder's arcs of the trapezoid (tau up, hold, 2 tau across, hold, tau back) or
        # the triangle (t_q, 2 t_q, t_q), the holds of the ideal rudder's arcs less 1.5 tau
        unit = min(tau, (abs(model.step) / (2.0 * K * R)) ** (1.0 / 3.0))
        start = np.array(
            [unit + max(t_s0 - 1.5 * tau, 0.0), unit + max(t_f0 - t_s0 - 1.5 * tau, 0.0)]
        )
    else:
        start = np.array([t_s0 + dm / (2 * R), t_f0 - t_s0])
    return guess(least_squares(miss, start, bounds=(0.0, np.inf), x_scale=t_f0).x)
