"""The direct method: minimum-time heading change on a uniform grid, free final time.

Two metrics, each with its own optimum (each controller is compared with the optimum of the
metric it is measured by):

- ``rest``: rest-to-rest minimum time. One phase of N intervals, free rudder, from the initial
  state to psi_e = 0 at rest (yaw rate and sway zero, surge free): min t_f.
- ``adjusting``: the minimum achievable 2 % adjusting time, the earliest t_a from which
  |psi_e(t)| <= 2 % of the step for all t >= t_a. Phase 1 on [0, t_a] (N intervals, counted),
  phase 2 (not counted) with |psi_e| <= band at its nodes, ending at rest; min t_a.
  At rest with the rudder amidships the plant stays at rest (an equilibrium), so "for all t"
  holds beyond phase 2. Phase 2 only has to be feasible, and any length beyond the shortest
  one is, so its length is fixed (20 Nomoto time constants, :data:`SETTLE`: ample to come to
  rest inside the band) rather than left to drift.

- ``settle``: the minimum time to come to rest in the sense a closed loop can measure: the
  earliest t from which the state stays in the rest box |psi_e| <= 2 % of the step and
  |r| <= 2 % of K delta_max (the full-rudder yaw rate). As ``adjusting`` with the rate band added
  to phase 2. It is the optimum the controllers' time to rest is compared with (exact rest is
  never reached by an asymptotic controller; the exact rest-to-rest time ``rest`` is no lower
  bound for entering a box).

Initial guess: the one-switch bang-bang manoeuvre of the plant
(:func:`sptoc.verify.model.bang_bang`), then the rudder amidships for phase 2.

IPOPT runs to tol 1e-6 here: a uniform grid on a bang-bang optimum has a control-degenerate
KKT system near the switch (the rudder at its bound with a vanishing multiplier) on which
IPOPT stalls below about 1e-8; 1e-6 is far below the grid's own O(1/N^2) error in t_f. The
switch-time refinement (:mod:`sptoc.verify.multiphase`) is then solved to 1e-10, or 1e-8 where free
rudder intervals remain (:data:`verify.phases.TOL_FIXED`, :data:`verify.phases.TOL_FREE`).
"""

from __future__ import annotations

import numpy as np
from sptoc.verify.model import HeadingModel, bang_bang
from sptoc.verify.phases import Guess, Phase, Trajectory, solve

from sptoc.errors import InputError

METRICS = ("rest", "adjusting", "settle")
DIRECT_TOL = 1e-6


def solve_direct(model: HeadingModel, n: int = 100, metric: str = "rest") -> Trajectory:
    """The direct solution with N intervals (and 1.5 N in phase 2 of ``adjusting``/``settle``)."""
    if metric not in METRICS:
        raise InputError(f"unknown metric {metric!r}; choose one of: {', '.join(METRICS)}")
    if isinstance(n, bool) or not isinstance(n, int) or n < 10:
        raise InputError(f"the number of intervals N must be an integer >= 10 (got {n!r})")
    bb = bang_bang(model)
    if metric == "rest":
        nodes = np.linspace(0.0, bb.t_f, n + 1)
        phases = (Phase(n),)
        durations = [bb.t_f]
    else:
        t_a = _band_entry(model, bb)
        rate_band = model.rate_band if metric == "settle" else None
        T = model.nomoto_KT[1]
        phases, durations, nodes = [Phase(n)], [t_a], [np.linspace(0.0, t_a, n + 1)]
        for length_T, share in SETTLE:
            m = max(int(share * n), 10)
            phases.append(
                Phase(m, band=model.band, rate_band=rate_band, counted=False, duration=length_T * T)
            )
            durations.append(length_T * T)
            t0 = nodes[-1][-1]
            nodes.append(np.linspace(t0, t0 + length_T * T, m + 1)[1:])
        phases, nodes = tuple(phases), np.concatenate(nodes)
    rudder = bb.rudder(nodes)
    guess = Guess(np.array(durations), model.simulate(rudder, np.diff(nodes)), rudder)
    return solve(model, phases, guess, hit_target=metric == "rest", tol=DIRECT_TOL)


#: Phase 2 (the settling in the band, until rest) as (length in Nomoto time constants T, share
#: of N intervals): a fine part where the heading enters the band and a coarse one where the
#: plant comes to rest. Its length only has to be long enough not to constrain phase 1: the sway
#: mode of WL-3 is about 4 T slow (time constant 2.9 s at 3 V, T = 0.7 s), and a short phase 2
#: (the 2 s of a 5 deg manoeuvre) forces a worse phase 1, an overshoot that kills the sway
#: before t_a (measured: 3.60 s instead of 1.80 s at 3 V). The band holds at the nodes only, so
#: the entry needs the fine grid (T/50 at N = 100).
SETTLE = ((2.0, 1.0), (18.0, 0.5))


def _band_entry(model: HeadingModel, bb) -> float:
    """t_a of the guess: the first entry of the bang-bang manoeuvre into the band (fine grid).
    (After the manoeuvre, with the rudder amidships, the sway left over may drift the heading out
    of the band again: IPOPT corrects that.)"""
    t = np.linspace(0.0, bb.t_f, 4001)
    inside = np.abs(model.psi_e(model.simulate(bb.rudder(t), np.diff(t), substeps=1))) <= model.band
    return float(t[np.argmax(inside)])
