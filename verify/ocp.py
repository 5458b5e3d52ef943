"""The direct method: minimum-time heading change on a uniform grid, free final time.

Three metrics, each with its own optimum (each controller is compared with the optimum of the
metric it is measured by):

- ``rest``: rest-to-rest minimum time. One phase of N intervals, free control, from the initial
  state to psi_e = 0 at rest (the model's rest states zero: yaw rate, sway, and the rudder when
  it is a state; surge free): min t_f.
- ``adjusting``: the minimum achievable 2 % adjusting time, the earliest t_a from which
  |psi_e(t)| <= 2 % of the step for all t >= t_a. Phase 1 on [0, t_a] (N intervals, counted),
  phase 2 (not counted) with |psi_e| <= band at its nodes, ending at rest; min t_a. At rest (the
  rudder amidships) the plant stays at rest, so "for all t" holds beyond phase 2; phase 2 only
  has to be feasible, so its length is fixed (:data:`SETTLE`, :func:`settle_lengths`).
- ``settle``: the earliest t from which the state stays in the rest box |psi_e| <= 2 % of the
  step and |r| <= 2 % of K delta_max (the full-rudder yaw rate): as ``adjusting`` with the rate
  band added to phase 2. The optimum a controller's time to rest is compared with (the exact
  rest-to-rest time is no lower bound for entering a box).

The rudder model (``HeadingModel.steering``, :mod:`sptoc.verify.rudders`) decides the control
and its bound, the initial guesses (``starts``: tried in turn, the next on SolverFailed), the
substeps of a free phase (``free_substeps``) and the time to sweep from one bound to the other
(``sweep_time``), by which the first part of phase 2 is longer.

Initial guess: the rudder's guess on the counted phase, then the rudder amidships (the command
zero) for phase 2, integrated with at least :data:`GUESS_SUBSTEPS` RK4 steps per interval; if
that is not finite, again with steps of at most T/5 (T the Nomoto time constant). A guess still
not finite raises SolverFailed("Invalid_Guess") with the hint to raise N, and one that never
enters the band raises SolverFailed("Invalid_Guess") rather than a zero-length phase.

IPOPT runs to :data:`DIRECT_TOL` = 1e-6 here (a uniform grid on a bang-bang optimum is control-
degenerate near a switch, where IPOPT stalls below about 1e-8; 1e-6 is far below the grid's
O(1/N^2) error in t_f); the refinement (:mod:`sptoc.verify.multiphase`) is solved to
:data:`sptoc.verify.phases.TOL_FIXED` or :data:`~sptoc.verify.phases.TOL_FREE`.
"""

from __future__ import annotations

import math

import numpy as np

from sptoc.errors import InputError, SolverFailed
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
    if warm is not None:
        return _solve_guessed(model, n, metric, settings, warm)
    *first, last = model.steering.starts(model)
    for start in first:
        try:
            return _solve_guessed(model, n, metric, settings, start())
        except SolverFailed:  # e.g. a fit stalled on its plateau: the rudder's next guess
            pass
    return _solve_guessed(model, n, metric, settings, last())


def _solve_guessed(model, n, metric, settings, start) -> Trajectory:
    """The direct solution from ``start``: a warm start (see :func:`solve_direct`) or a
    guess of :mod:`sptoc.verify.guesses` (the rudder's ``starts``)."""
    warm = start if isinstance(start, tuple) else None
    if warm is None:
        bb = start
        t_1 = bb.t_f if metric == "rest" else _band_entry(model, bb)
    else:
        prev, scale = warm
        t_1 = scale * float(prev.durations[0])
    if metric == "rest":
        nodes = np.linspace(0.0, t_1, n + 1)
        phases = (Phase(n, substeps=model.steering.free_substeps(model, t_1, n)),)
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
    sub = max(GUESS_SUBSTEPS, model.steering.free_substeps(model, t_1, n))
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
    phases = [Phase(n, substeps=model.steering.free_substeps(model, t_a, n))]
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
                substeps=model.steering.free_substeps(model, length, m),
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
    first (where the heading enters the band and the vehicle brakes) plus the rudder's
    ``sweep_time`` from one bound to the other."""
    T = model.nomoto_KT[1]
    sweep = model.steering.sweep_time(model)
    return [length_T * T + (sweep if k == 0 else 0.0) for k, (length_T, _) in enumerate(SETTLE)]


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
