"""Bang-bang refinement: the switch times become decision variables.

A uniform grid cannot put the rudder reversal where it belongs, so the direct method's error
decays slowly in N. Here the arcs and their signs are read from a direct solution
(:func:`arcs`), and the problem is solved again with one phase per arc, each of free duration:
a bang arc has the fixed control +-u_max, an interior arc (a smooth reversal, where the
Hamiltonian is not linear in the control) a free control on its own grid, and a bound arc holds
+-delta_max as the rudder model says (:mod:`sptoc.verify.rudders`: the rate-limited rudder held
at its bound, a rate-limited lag's command held there; the ideal rudder and the lag without a
rate limit have none). Each is integrated by RK4 on its own uniform grid, its step at most the
rudder's ``interval_step``. The switch times are the partial sums of the arc durations, so they
are placed exactly; what is left is RK4's fourth-order error in the arc step. On the Nomoto plant
this reproduces the closed forms (``toc_times``; the rudder's ``closed_form``) to 1e-8
relative (tests).

For the adjusting-time (and settle) problem only phase 1 (the counted one) is split into arcs;
phase 2, which keeps the heading in the band, stays a free-control phase as in the direct
solution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from sptoc.verify.phases import DEFAULT, Guess, Phase, Settings, Trajectory, solve

if TYPE_CHECKING:
    from sptoc.verify.model import HeadingModel

#: An interval is on a bang arc when |control| >= SATURATED * u_max (IPOPT's tolerance); the
#: rudder models read their bound arcs with the same fraction of delta_max.
SATURATED = 0.999


@dataclass(frozen=True)
class Arc:
    """One arc: bang (``sign`` = +-1, control sign * u_max), interior (``sign`` = 0), or, with
    ``bound``, sign * delta_max held as the rudder model says (its ``hold_control``)."""

    sign: float
    start: float
    end: float
    bound: bool = False

    @property
    def duration(self) -> float:
        return self.end - self.start


def arcs(traj: Trajectory, model: HeadingModel, phase: int = 0) -> list[Arc]:
    """The arcs of one phase of a direct solution, with estimated switch times.

    Runs of saturated intervals of one sign are bang arcs; runs of intervals the rudder model
    reads as held at one bound (its ``held_signs``) are bound arcs. The grid smears a sharp
    switch over the interval that holds it (sometimes two); a longer run of unsaturated
    intervals is an interior arc, a smooth reversal (or a singular arc). When the dynamics are
    affine in the control the Hamiltonian is linear in it and switches are sharp, so a run of up
    to two intervals is a switch; otherwise (WL-3 with the even rudder drag of
    ``Readings.rudder_surge = "delta-squared"``: H is quadratic in the rudder and reverses it
    smoothly) only a single interval is. A switch from control level a to b (over u_max: +-1 on
    bang arcs, 0 on bound arcs) is placed by equal area: an interval with control u holds the
    fraction (u / u_max - b) / (a - b) of level a. At the end of the phase a smeared switch leads
    to the opposite sign (from a bang arc, and from a bound arc: the rudder leaves its bound).
    With a fast rudder a ramp may lie within one or two intervals: the first one (amidships to a
    bound, by equal area) and the sweep from one bound to the other (the rudder's
    ``sweep_time``) are read from the gap. Any other short gap is taken as an interior arc.
    """
    interior_min = 3 if model.affine_in_rudder else 2
    idx = np.flatnonzero(traj.phase_of == phase)
    u, t = traj.u[idx] / model.u_max, traj.t[idx[0] : idx[-1] + 2]
    h = np.diff(t)
    kinds = [(float(np.sign(v)), False) if abs(v) >= SATURATED else None for v in u]
    held = model.steering.held_signs(model, traj, idx, u)
    kinds = [
        k if k is not None or s is None else (s, True) for k, s in zip(kinds, held, strict=True)
    ]
    runs = []  # [(sign, bound), first interval, last interval] of saturated runs
    for k, kind in enumerate(kinds):
        if kind is None:
            continue
        if runs and runs[-1][0] == kind and runs[-1][2] == k - 1:
            runs[-1][2] = k
        else:
            runs.append([kind, k, k])
    if not runs:
        return [Arc(0.0, float(t[0]), float(t[-1]))]

    def level(kind) -> float:  # the control over u_max on a bang or bound arc
        return 0.0 if kind[1] else kind[0]

    def switch_time(before, after, k0: int, k1: int) -> float:
        """Where the smeared intervals k0 .. k1 - 1 switch from ``before`` to ``after``."""
        a, b = level(before), level(after)
        return t[k0] + sum(h[k] * (u[k] - b) / (a - b) for k in range(k0, k1))

    out = []
    lead = runs[0][1]
    if runs[0][0][1] and 0 < lead < interior_min:
        # the ramp from amidships to the first bound, within the first interval(s)
        s0 = runs[0][0][0]
        out.append(Arc(s0, float(t[0]), float(switch_time((s0, False), runs[0][0], 0, lead))))
    elif lead > 0:
        out.append(Arc(0.0, float(t[0]), float(t[lead])))
    for (kind, first, last), nxt in zip(runs, runs[1:] + [None], strict=True):
        s, bound = kind
        start = out[-1].end if out else float(t[first])
        gap = (nxt[1] if nxt else len(u)) - last - 1
        after = nxt[0] if nxt else (-s, False)  # at the end of the phase: the opposite sign
        g0, g1 = float(t[last + 1]), float(t[last + 1 + gap])
        if gap == 0:
            out.append(Arc(s, start, g0, bound))
        elif gap < interior_min and after in ((-s, False), (s, not bound)):
            # a sharp switch: bang to opposite bang, bang to its bound, bound to the way back
            end = float(switch_time(kind, after, last + 1, last + 1 + gap))
            out.append(Arc(s, start, end, bound))
            if nxt is None:
                out.append(Arc(-s, end, g1))
        elif gap < interior_min and bound and after == (-s, True):
            # the sweep from one bound to the other (2 delta_max / rate) within the gap,
            # centred on the gap's rudder-rate centroid
            k = np.arange(last + 1, last + 1 + gap)
            mid = float(np.dot(h[k] * u[k], (t[k] + t[k + 1]) / 2) / np.dot(h[k], u[k]))
            d = min(model.steering.sweep_time(model), g1 - g0)
            mid = min(max(mid, g0 + d / 2), g1 - d / 2)
            out += [Arc(s, start, mid - d / 2, True), Arc(-s, mid - d / 2, mid + d / 2)]
        else:  # a smooth reversal, a singular arc, or a run not read as a switch: interior
            out += [Arc(s, start, g0, bound), Arc(0.0, g0, g1)]
    return out


def switches(found: list[Arc]) -> list[float]:
    """Times of the rudder reversals: between bang arcs of opposite signs (an interior arc
    between them counts at its middle). The switch times of a model whose control is the
    rudder; for a rate-limited one see :func:`corners`."""
    out, last_sign, pending = [], 0.0, None
    for a in found:
        if a.sign == 0.0:
            pending = pending if pending is not None else a
            continue
        if last_sign and a.sign != last_sign:
            out.append((pending.start + pending.end) / 2.0 if pending is not None else a.start)
        last_sign, pending = a.sign, None
    return out


def corners(found: list[Arc]) -> list[float]:
    """Times at which the control of a rate-limited model changes: every junction of its arcs
    (a reversal of the rudder rate, the rudder reaching or leaving +-delta_max, the ends of an
    interior arc); the corners of the rudder's trapezoid."""
    return [a.end for a in found[:-1]]


def refine(
    model: HeadingModel,
    direct: Trajectory,
    bang_intervals: int = 100,
    interior_intervals: int = 40,
    found: list[Arc] | None = None,
    settings: Settings = DEFAULT,
) -> Trajectory:
    """Re-solve ``direct`` with its phase-1 arcs (``found``, default :func:`arcs` of ``direct``)
    as arcs of free duration.

    Bang and bound arcs get a fixed control and ``bang_intervals`` RK4 intervals, interior arcs a
    free control on ``interior_intervals``. A one-phase ``direct`` is the rest-to-rest problem; a
    two-phase one is the adjusting-time problem, whose band phase is kept as it is (free
    control, same number of intervals). Every interval takes enough RK4 substeps that the step
    is at most the rudder's ``interval_step`` (T/5, T the plant's Nomoto time constant; where a
    lagged rudder follows a held command, its lag step), so long arcs stay accurate. Raises
    SolverFailed unless IPOPT converges.
    """
    found = arcs(direct, model, phase=0) if found is None else found
    rudder = model.steering

    def sub(duration, intervals, held=False):
        h_max = rudder.interval_step(model, held)
        return max(1, math.ceil(duration / intervals / h_max))

    def arc_phase(a: Arc) -> Phase:
        if a.bound:
            return Phase(
                bang_intervals,
                control=rudder.hold_control(model, a.sign),
                hold=a.sign * model.delta_max,
                substeps=sub(a.duration, bang_intervals, held=True),
            )
        if a.sign:
            return Phase(
                bang_intervals,
                control=a.sign * model.u_max,
                substeps=sub(a.duration, bang_intervals),
            )
        return Phase(interior_intervals, substeps=sub(a.duration, interior_intervals))

    phases = [arc_phase(a) for a in found]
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
            if ph.control is None
            else np.full(ph.intervals, ph.control)
            for tt, ph in zip(times, phases, strict=True)
        ]
    )
    guess = Guess(np.array(durations), direct.x_at(nodes), rudder)
    return solve(model, tuple(phases), guess, hit_target=not band, settings=settings)


def phase_arcs(traj: Trajectory) -> list[Arc]:
    """The arcs of a refined trajectory's counted phases (one per phase)."""
    out, t0 = [], 0.0
    for ph, dur in zip(traj.phases, traj.durations, strict=True):
        if ph.counted:
            fixed = ph.hold if ph.hold is not None else ph.control
            sign = float(np.sign(fixed)) if fixed is not None else 0.0
            out.append(Arc(sign, t0, t0 + float(dur), ph.hold is not None))
        t0 += float(dur)
    return out
