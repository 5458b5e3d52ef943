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

With a rate-limited rudder (:func:`sptoc.verify.model.rate_limited`: state (x, delta), control
delta_dot, |delta_dot| <= rate, |delta| <= delta_max) the metrics read the same with the rudder
in the state: ``rest`` ends with psi_e = 0, the yaw rate, the sway and delta = 0; ``adjusting``
is the earliest t_a from which |psi_e(t)| <= 2 % of the step for all t >= t_a along some
admissible continuation of the rate-limited rudder that brings the plant to rest (yaw rate,
sway and delta zero, psi_e in the band) at the end of phase 2 (so the rudder is continuous at
t_a, and the band holds for ever after, as above); ``settle`` adds the rate band. The first
part of phase 2 is longer by the time the rudder takes to sweep from one bound to the other,
2 delta_max / rate (:func:`settle_lengths`): a slow rudder needs it to brake inside the band.

With the servo lag (:func:`sptoc.verify.model.lagged`: the rudder a state following the command
delta_c, the control) the metrics read as with a rate-limited rudder: rest includes delta = 0
(the command then holds it). Without a rate limit the control is the command, and each interval
takes enough RK4 substeps to resolve the lag (:attr:`HeadingModel.lag_step`); with a rate limit
it is the command's offset from the rudder, |w| <= R T_s, the rudder ramping at w / T_s within
the interval, and |delta + w| <= delta_max at its right node (the mixed constraint; exact: the
rudder moves towards w's side). A ramp is exact on the grid then; the exponential approach to
the command bound is the implicit Euler step of the lag.

Initial guess: the one-switch bang-bang manoeuvre of the plant
(:func:`sptoc.verify.guesses.bang_bang`; with a rate-limited rudder its trapezoid,
:func:`sptoc.verify.guesses.ramped_bang_bang`), then the rudder amidships for phase 2 (with a lag
the same command, the lag without a rate limit, or the trapezoid's rudder rates as offsets),
integrated on the grid with :data:`GUESS_SUBSTEPS` RK4 steps per interval (at least, with a lag:
enough to resolve it); if that diverges, again with steps of at most T/5 (T the plant's Nomoto
time constant; the refinement's rule, :func:`sptoc.verify.multiphase.refine`). A straight-line
unstable vehicle drifts into a turn over phase 2 with the rudder amidships, and RK4 steps too
long for that turn's dynamics diverge: the REMUS 100 at N = 30 (phase 2's coarse part of 18 T =
50 s on 15 intervals, 3.3 s each, so 0.83 s steps; its sway-yaw poles are +1.0 and -2.3 1/s)
gave a NaN guess, so NaN state scales and bounds, and IPOPT stopped on them. A guess that is
still not finite raises SolverFailed("Invalid_Guess") with the hint to raise N. (A guess that is
finite with 4 steps is the same as before: the fallback changes no solve that worked.)

The trapezoid's fit can stall on a plateau where its rudder never reverses past amidships
(:func:`sptoc.verify.guesses.ramped_bang_bang`): a manoeuvre that never brakes, so on a small step
with a slow rudder (5 deg at 30 deg/s on WL-3) it never entered the band, the band entry read
t_a = 0, a phase of zero duration and a NaN guess. When the direct solve from it fails (any
SolverFailed: such a guess, or IPOPT's status), it is solved again from the fit that always
reverses (``crossing=True``: the triangle or trapezoid through amidships), which solves its
rest conditions to 7e-8 of the step or better on every case measured ({2, 5, 10} deg x {2.5,
10, 30, 60} deg/s and 30 deg at 10 and 30 deg/s, WL-3 and Nomoto at 3 V, with and without the
servo lag 0.05 s; the first fit misses by up to 0.7 on half of them). The first fit is kept
where its solve works: no solve that worked changes. A guess that never enters the band raises
SolverFailed("Invalid_Guess") rather than a zero-length phase.

IPOPT runs to tol 1e-6 here: a uniform grid on a bang-bang optimum has a control-degenerate
KKT system near the switch (the rudder at its bound with a vanishing multiplier) on which
IPOPT stalls below about 1e-8; 1e-6 is far below the grid's own O(1/N^2) error in t_f. The
switch-time refinement (:mod:`sptoc.verify.multiphase`) is then solved to 1e-10, or 1e-8 where free
rudder intervals remain (:data:`verify.phases.TOL_FIXED`, :data:`verify.phases.TOL_FREE`).
"""

from __future__ import annotations

import math

import numpy as np

from sptoc.errors import InputError, SolverFailed
from sptoc.verify.guesses import bang_bang, ramped_bang_bang
from sptoc.verify.model import HeadingModel
from sptoc.verify.phases import DEFAULT, Guess, Phase, Settings, Trajectory, solve

METRICS = ("rest", "adjusting", "settle")
DIRECT_TOL = 1e-6
#: the fewest RK4 steps per interval of the guess's integration
GUESS_SUBSTEPS = 4


def solve_direct(
    model: HeadingModel,
    n: int = 100,
    metric: str = "rest",
    settings: Settings = DEFAULT,
    warm: tuple[Trajectory, float] | None = None,
) -> Trajectory:
    """The direct solution with N intervals (and 1.5 N in phase 2 of ``adjusting``/``settle``).

    ``warm`` = (a direct solution of the same metric and N on a neighbouring model, time scale):
    the guess is its control, interval by interval, on its counted phase stretched by the time
    scale (the band phase keeps this model's lengths), and the states this model reaches under
    it, instead of the bang-bang manoeuvre."""
    if metric not in METRICS:
        raise InputError(f"unknown metric {metric!r}; choose one of: {', '.join(METRICS)}")
    if isinstance(n, bool) or not isinstance(n, int) or n < 10:
        raise InputError(f"the number of intervals N must be an integer >= 10 (got {n!r})")
    if warm is None and model.rudder_rate is not None:
        try:
            return _solve_guessed(model, n, metric, settings, ramped_bang_bang(model))
        except SolverFailed:  # the fit stalled on its plateau: the guess that always reverses
            crossing = ramped_bang_bang(model, crossing=True)
            return _solve_guessed(model, n, metric, settings, crossing)
    return _solve_guessed(model, n, metric, settings, warm)


def _solve_guessed(model, n, metric, settings, start) -> Trajectory:
    """The direct solution from ``start``: a warm start (see :func:`solve_direct`), a
    :class:`~sptoc.verify.model.RampedBangBang`, or None for the bang-bang manoeuvre."""
    warm = start if isinstance(start, tuple) else None
    if warm is None:
        bb = bang_bang(model) if start is None else start
        t_1 = bb.t_f if metric == "rest" else _band_entry(model, bb)
    else:
        prev, scale = warm
        t_1 = scale * float(prev.durations[0])
    if metric == "rest":
        nodes = np.linspace(0.0, t_1, n + 1)
        phases = (Phase(n, substeps=lag_substeps(model, t_1, n)),)
        durations = [t_1]
    else:
        phases, durations, nodes = band_phases(model, n, metric, t_1)
    if warm is None:
        control = bb.control(nodes)
    else:
        if tuple(p.intervals for p in prev.phases) != tuple(p.intervals for p in phases):
            raise InputError("a warm start needs a direct solution of the same metric and N")
        control = prev.u
    h = np.diff(nodes)
    sub = max(GUESS_SUBSTEPS, lag_substeps(model, t_1, n))
    with np.errstate(over="ignore", invalid="ignore"):
        x = model.simulate(control, h, substeps=sub)
        fine = math.ceil(float(np.max(h)) / (model.nomoto_KT[1] / 5.0))
        if not np.all(np.isfinite(x)) and fine > sub:
            sub = fine
            x = model.simulate(control, h, substeps=sub)
    if not np.all(np.isfinite(x)):
        raise SolverFailed(
            "Invalid_Guess",
            f"the initial guess is not finite (status: Invalid_Guess): the bang-bang manoeuvre "
            f"integrated on the grid of N = {n} intervals ({sub} RK4 steps per interval, the "
            f"longest {np.max(h):.3g} s) diverged; give a larger N",
        )
    guess = Guess(np.array(durations), x, control)
    return solve(
        model, phases, guess, hit_target=metric == "rest", tol=DIRECT_TOL, settings=settings
    )


def band_phases(
    model: HeadingModel, n: int, metric: str, t_a: float
) -> tuple[tuple[Phase, ...], list[float], np.ndarray]:
    """(phases, durations, nodes) of the ``adjusting`` or ``settle`` problem with phase 1 of
    duration ``t_a`` (N intervals) and the band phase of :data:`SETTLE`."""
    rate_band = model.rate_band if metric == "settle" else None
    phases = [Phase(n, substeps=lag_substeps(model, t_a, n))]
    durations, nodes = [t_a], [np.linspace(0.0, t_a, n + 1)]
    for length, (_, share) in zip(settle_lengths(model), SETTLE, strict=True):
        m = max(int(share * n), 10)
        phases.append(
            Phase(
                m,
                band=model.band,
                rate_band=rate_band,
                counted=False,
                duration=length,
                substeps=lag_substeps(model, length, m),
            )
        )
        durations.append(length)
        t0 = nodes[-1][-1]
        nodes.append(np.linspace(t0, t0 + length, m + 1)[1:])
    return tuple(phases), durations, np.concatenate(nodes)


#: Phase 2 (the settling in the band, until rest) as (length in Nomoto time constants T, share
#: of N intervals): a fine part where the heading enters the band and a coarse one where the
#: plant comes to rest. Its length only has to be long enough not to constrain phase 1: the sway
#: mode of WL-3 is about 4 T slow (time constant 2.9 s at 3 V, T = 0.7 s), and a short phase 2
#: (the 2 s of a 5 deg manoeuvre) forces a worse phase 1, an overshoot that kills the sway
#: before t_a (measured: 3.60 s instead of 1.80 s at 3 V). The band holds at the nodes only, so
#: the entry needs the fine grid (T/50 at N = 100).
SETTLE = ((2.0, 1.0), (18.0, 0.5))


def settle_lengths(model: HeadingModel) -> list[float]:
    """The durations (s) of the parts of phase 2: :data:`SETTLE` in Nomoto time constants, the
    first (where the heading enters the band and the vehicle brakes) plus 2 delta_max / rate
    with a rate-limited rudder."""
    T = model.nomoto_KT[1]
    sweep = 0.0 if model.rudder_rate is None else 2.0 * model.delta_max / model.rudder_rate
    return [length_T * T + (sweep if k == 0 else 0.0) for k, (length_T, _) in enumerate(SETTLE)]


def lag_substeps(model: HeadingModel, duration: float, intervals: int) -> int:
    """RK4 substeps of a free phase of the direct method: 1, or on a lagged model whose control
    is the command (no rate limit) enough to resolve the lag (:attr:`HeadingModel.lag_step`)."""
    if model.servo_lag is None or model.rudder_rate is not None:
        return 1
    return max(1, math.ceil(duration / intervals / model.lag_step))


def _band_entry(model: HeadingModel, bb) -> float:
    """t_a of the guess: the first entry of the bang-bang manoeuvre into the band (fine grid).
    (After the manoeuvre, with the rudder amidships, the sway left over may drift the heading out
    of the band again: IPOPT corrects that.)"""
    t = np.linspace(0.0, bb.t_f, 4001)
    x = model.simulate(bb.control(t), np.diff(t), substeps=1)
    inside = np.abs(model.psi_e(x)) <= model.band
    if not np.any(inside):
        raise SolverFailed(
            "Invalid_Guess",
            "the initial guess never enters the 2 % band (status: Invalid_Guess): its "
            f"manoeuvre ends {math.degrees(abs(model.psi_e(x[:, -1]))):.3g} deg from the target",
        )
    return float(t[np.argmax(inside)])
