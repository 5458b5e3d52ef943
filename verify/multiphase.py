"""Bang-bang refinement: the switch times become decision variables.

A uniform grid cannot put the rudder reversal where it belongs, so the direct method's error
decays slowly in N. Here the arcs and their signs are read from a direct solution
(:func:`arcs`), and the problem is solved again with one phase per arc, each of free duration:
a bang arc has the fixed rudder +-delta_max, an interior arc (a smooth reversal, where the
Hamiltonian is not linear in the rudder) a free rudder on its own grid. Each is integrated by
RK4 on its own uniform grid. The switch times are the partial sums of the arc durations, so
they are placed exactly; what is left is RK4's fourth-order error in the arc step. On the
Nomoto plant this reproduces the closed form ``toc_times`` (tests: 1e-8 relative).

For the adjusting-time (and settle) problem only phase 1 (the counted one) is split into arcs;
phase 2, which keeps the heading in the band, stays a free-rudder phase as in the direct
solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from sptoc.verify.model import HeadingModel
from sptoc.verify.phases import Guess, Phase, Trajectory, solve

#: An interval is on a bang arc when |rudder| >= SATURATED * delta_max (IPOPT's tolerance).
SATURATED = 0.999


@dataclass(frozen=True)
class Arc:
    """One arc: bang (``sign`` = +-1, rudder sign * delta_max) or interior (``sign`` = 0)."""

    sign: float
    start: float
    end: float

    @property
    def duration(self) -> float:
        return self.end - self.start


def arcs(traj: Trajectory, delta_max: float, affine: bool, phase: int = 0) -> list[Arc]:
    """The arcs of one phase of a direct solution, with estimated switch times.

    Runs of saturated intervals of one sign are bang arcs. The grid smears a sharp reversal over
    the interval that holds it (sometimes two); a longer run of unsaturated intervals is an
    interior arc, a smooth reversal (or a singular arc). When the dynamics are affine in the
    rudder the Hamiltonian is linear in it and reversals are sharp, so a run of up to two
    intervals is a switch; otherwise (WL-3 with the even rudder drag of ``Readings.rudder_surge
    = "delta-squared"``: H is quadratic in the rudder and reverses it smoothly) only a single
    interval is. A switch is placed by equal area: an interval with rudder u holds the fraction
    (1 + s u / delta_max) / 2 of the preceding arc's sign s.
    """
    interior_min = 3 if affine else 2
    idx = np.flatnonzero(traj.phase_of == phase)
    u, t = traj.u[idx] / delta_max, traj.t[idx[0] : idx[-1] + 2]
    h = np.diff(t)
    sat = np.abs(u) >= SATURATED
    runs = []  # [sign, first interval, last interval] of saturated runs
    for k in np.flatnonzero(sat):
        if runs and runs[-1][0] == np.sign(u[k]) and runs[-1][2] == k - 1:
            runs[-1][2] = k
        else:
            runs.append([np.sign(u[k]), k, k])
    if not runs:
        return [Arc(0.0, float(t[0]), float(t[-1]))]
    out = []
    if runs[0][1] > 0:
        out.append(Arc(0.0, float(t[0]), float(t[runs[0][1]])))
    for (s, first, last), nxt in zip(runs, runs[1:] + [None], strict=True):
        start = out[-1].end if out else float(t[first])
        gap = (nxt[1] if nxt else len(u)) - last - 1
        if gap >= interior_min or (nxt is not None and nxt[0] == s):
            out += [
                Arc(float(s), start, float(t[last + 1])),
                Arc(0.0, float(t[last + 1]), float(t[last + 1 + gap])),
            ]
        elif gap == 0:
            out.append(Arc(float(s), start, float(t[last + 1])))
        else:  # a sharp switch: to the next arc, or at the end of the phase to the opposite sign
            smeared = range(last + 1, last + 1 + gap)
            end = t[last + 1] + sum(h[k] * (1.0 + s * u[k]) / 2.0 for k in smeared)
            out.append(Arc(float(s), start, float(end)))
            if nxt is None:
                out.append(Arc(-float(s), float(end), float(t[-1])))
    return out


def switches(found: list[Arc]) -> list[float]:
    """Times of the rudder reversals: between bang arcs of opposite signs (an interior arc
    between them counts at its middle)."""
    out, last_sign, pending = [], 0.0, None
    for a in found:
        if a.sign == 0.0:
            pending = pending if pending is not None else a
            continue
        if last_sign and a.sign != last_sign:
            out.append((pending.start + pending.end) / 2.0 if pending is not None else a.start)
        last_sign, pending = a.sign, None
    return out


def refine(
    model: HeadingModel, direct: Trajectory, bang_intervals: int = 100, interior_intervals: int = 40
) -> Trajectory:
    """Re-solve ``direct`` with its phase-1 arcs as arcs of free duration.

    Bang arcs get a fixed rudder and ``bang_intervals`` RK4 intervals, interior arcs a free
    rudder on ``interior_intervals``. A one-phase ``direct`` is the rest-to-rest problem; a
    two-phase one is the adjusting-time problem, whose band phase is kept as it is (free
    rudder, same number of intervals). Every interval takes enough RK4 substeps that the step
    is at most T/5 (T the plant's Nomoto time constant), so long arcs stay accurate.
    """
    found = arcs(direct, model.delta_max, model.affine_in_rudder, phase=0)
    h_max = model.nomoto_KT[1] / 5.0

    def sub(duration, intervals):
        return max(1, math.ceil(duration / intervals / h_max))

    phases = [
        Phase(
            bang_intervals,
            rudder=a.sign * model.delta_max,
            substeps=sub(a.duration, bang_intervals),
        )
        if a.sign
        else Phase(interior_intervals, substeps=sub(a.duration, interior_intervals))
        for a in found
    ]
    durations = [a.duration for a in found]
    times = [
        np.linspace(a.start, a.end, ph.intervals + 1) for a, ph in zip(found, phases, strict=True)
    ]
    band = direct.phases[1:]
    for p, ph in enumerate(band, start=1):
        phases.append(replace(ph, substeps=sub(direct.durations[p], ph.intervals)))
        t0 = direct.phase_start(p)
        durations.append(direct.durations[p])
        times.append(np.linspace(t0, t0 + direct.durations[p], ph.intervals + 1))
    nodes = np.concatenate([times[0]] + [tt[1:] for tt in times[1:]])
    rudder = np.concatenate(
        [
            direct.u_at((tt[:-1] + tt[1:]) / 2.0)
            if ph.rudder is None
            else np.full(ph.intervals, ph.rudder)
            for tt, ph in zip(times, phases, strict=True)
        ]
    )
    guess = Guess(np.array(durations), direct.x_at(nodes), rudder)
    return solve(model, tuple(phases), guess, hit_target=not band)


def phase_arcs(traj: Trajectory) -> list[Arc]:
    """The arcs of a refined trajectory's counted phases (one per phase)."""
    out, t0 = [], 0.0
    for ph, dur in zip(traj.phases, traj.durations, strict=True):
        if ph.counted:
            sign = float(np.sign(ph.rudder)) if ph.rudder is not None else 0.0
            out.append(Arc(sign, t0, t0 + float(dur)))
        t0 += float(dur)
    return out
