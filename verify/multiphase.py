"""Bang-bang refinement: the switch times become decision variables.

A uniform grid cannot put the rudder reversal where it belongs, so the direct method's error
decays slowly in N. Here the number of arcs and their signs are read from a direct solution
(:func:`arcs`), and the problem is solved again with one bang arc per sign, each of free
duration and fixed rudder +-delta_max, integrated by RK4 on its own fine uniform grid
(``intervals`` nodes per arc). The switch times are the partial sums of the arc durations, so
they are placed exactly; what is left is RK4's fourth-order error in the arc step. On the
Nomoto plant this reproduces the closed form ``toc_times`` (tests: 1e-8 relative).

For the adjusting-time problem only phase 1 (the counted one) is made bang-bang; phase 2, which
keeps the heading in the band, stays a free-rudder phase as in the direct solution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sptoc.errors import SolverFailed
from verify.model import HeadingModel
from verify.phases import Guess, Phase, Trajectory, solve

#: An interval whose |rudder| is below this fraction of delta_max is not on a bang arc.
SATURATED = 0.5


@dataclass(frozen=True)
class Arc:
    sign: float
    start: float
    end: float

    @property
    def duration(self) -> float:
        return self.end - self.start


def arcs(traj: Trajectory, delta_max: float, phase: int = 0) -> list[Arc]:
    """The bang arcs of one phase of a direct solution, with estimated switch times.

    Runs of saturated intervals of one sign are arcs; the intervals between two runs (where the
    grid smears the reversal) are shared by equal area: an interval with rudder u holds the
    fraction (1 + s u / delta_max) / 2 of the preceding arc's sign s.
    """
    idx = np.flatnonzero(traj.phase_of == phase)
    u, t = traj.u[idx] / delta_max, traj.t[idx[0]:idx[-1] + 2]
    h = np.diff(t)
    sat = np.abs(u) >= SATURATED
    if not sat.any():
        raise SolverFailed("No_Bang_Arc", "the direct solution has no saturated rudder interval")
    signs = np.sign(u)
    runs = []  # (sign, first interval, last interval)
    for k in np.flatnonzero(sat):
        if runs and runs[-1][0] == signs[k]:
            runs[-1][2] = k
        else:
            runs.append([signs[k], k, k])
    out, start = [], t[0]
    for (s, _, last), nxt in zip(runs, runs[1:] + [None]):
        if nxt is None:
            end = t[-1]
        else:
            mid = range(last + 1, nxt[1])
            end = t[last + 1] + sum(h[k] * (1.0 + s * u[k]) / 2.0 for k in mid)
        out.append(Arc(float(s), float(start), float(end)))
        start = end
    return out


def refine(model: HeadingModel, direct: Trajectory, intervals: int = 400,
           tol: float = 1e-12) -> Trajectory:
    """Re-solve ``direct`` with its phase-1 arcs as bang arcs of free duration.

    A one-phase ``direct`` is the rest-to-rest problem; a two-phase one is the adjusting-time
    problem, whose band phase is kept as it is (free rudder, same number of intervals).
    """
    found = arcs(direct, model.delta_max, phase=0)
    phases = [Phase(intervals, rudder=a.sign * model.delta_max) for a in found]
    durations = [a.duration for a in found]
    times = [np.linspace(a.start, a.end, intervals + 1) for a in found]
    rudder = [np.full(intervals, a.sign * model.delta_max) for a in found]
    band = direct.phases[1:] if len(direct.phases) > 1 else ()
    for p, ph in enumerate(band, start=1):
        phases.append(ph)
        t0 = direct.phase_start(p)
        durations.append(direct.durations[p])
        times.append(np.linspace(t0, t0 + direct.durations[p], ph.intervals + 1))
        rudder.append(direct.u[direct.phase_of == p])
    nodes = np.concatenate([times[0]] + [tt[1:] for tt in times[1:]])
    guess = Guess(np.array(durations), direct.x_at(nodes), np.concatenate(rudder))
    return solve(model, tuple(phases), guess, hit_target=not band, tol=tol)
