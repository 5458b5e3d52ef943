"""The optimum of one heading change: direct method, switch-time refinement, certificate.

:func:`solve_optimum` runs, for one :class:`~sptoc.verify.model.HeadingModel` and one metric
(``rest``, ``adjusting`` or ``settle``, see :mod:`sptoc.verify.ocp`):

1. the direct method on N uniform intervals (:func:`sptoc.verify.ocp.solve_direct`);
2. the refinement with the arcs of the direct solution as phases of free duration
   (:func:`sptoc.verify.multiphase.refine`): the reported optimum; if IPOPT cannot solve it,
   once more with each of the rudder model's other readings of the arcs in turn
   (``other_readings``; the rate-limited rudders': the sweep between the bounds completed, then
   a ramp read too long ended at the bound, :mod:`sptoc.verify.rudders.rate`);
3. when the plant's right-hand side has |.| (the r|r|, v|v|, |v|r terms of (3)), the same
   refined problem on the twin with |x_i| smoothed at width :data:`SMOOTHING` times the largest
   |x_i| of the optimum (relative: a 5 deg step at 1 V has rates ten times below a 30 deg step
   at 3 V), warm-started from step 2 (:func:`certificate_twin`). The maximum principle needs a
   differentiable right-hand side, and at a kink RK4 and its discrete adjoint lose their order,
   so the certificate is computed on the twin; ``smoothing_shift`` bounds how far its optimum is
   from the reported one (relative tolerance :data:`SMOOTHING_TOL`);
4. the certificate (:mod:`sptoc.verify.certificate`) plus the checks that tie the steps together:
   ``direct_vs_refined``: the refinement is no worse than the direct solution (to 1e-6 t_f),
   and the direct solution's excess is within the rudder model's bound (``direct_bound``: the
   O(h^2) of each switch smeared over one interval, (1 + switches) h^2 / T with h = t_f / N and
   T the plant's Nomoto time constant, plus the rudder's own terms); ``closed_form_tf`` on the
   Nomoto plant where the rudder model has a closed form (``closed_form``: ``toc_times`` and
   :func:`sptoc.verify.adjusting.adjusting` for the ideal rudder, the closed-form-in-arcs
   shooting of :mod:`sptoc.verify.adjusting` for the others, ``rest`` only), relative tolerance
   1e-8 for ``rest`` (RK4 on bang arcs with the switch placed exactly) and, for ``adjusting``,
   the O(h^2) of phase 2's grid h_2^2 / T / t_a where it brakes to rest inside the band
   (relative, at least 1e-8).

Every IPOPT status is kept; a solve that did not converge raises SolverFailed(status). The
studies of the optimum in N, the rudder rate and the servo lag are in
:mod:`sptoc.verify.studies`.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from sptoc.errors import SolverFailed
from sptoc.units import deg
from sptoc.verify.certificate import Check, certify
from sptoc.verify.model import HeadingModel
from sptoc.verify.multiphase import (
    Arc,
    arcs,
    phase_arcs,
    refine,
)
from sptoc.verify.ocp import solve_direct
from sptoc.verify.phases import DEFAULT, Settings, Trajectory, resolve

#: relative width of the |x| smoothing of the certificate's twin, and the relative tolerance of
#: the twin's optimum against the reported one
SMOOTHING = 1e-2
SMOOTHING_TOL = 1e-4


@dataclass(frozen=True)
class Optimum:
    model: HeadingModel
    metric: str
    n: int
    #: the direct solution (None for a switching-time solve, sptoc.verify.structured)
    direct: Trajectory | None
    refined: Trajectory
    certified: Trajectory
    certificate: dict[str, Check]
    closed_form: tuple[list[float], float] | None
    elapsed_s: float

    @property
    def tf(self) -> float:
        """The optimal time of the metric (s): t_f (rest) or t_a (adjusting, settle)."""
        return float(self.refined.cost)

    @property
    def arcs(self) -> list[Arc]:
        return phase_arcs(self.refined)

    @property
    def switch_times(self) -> list[float]:
        """The rudder model's switch times of the refined arcs: the reversals of the control
        (:func:`sptoc.verify.multiphase.switches`), or with a rate limit every corner of the
        rudder (:func:`sptoc.verify.multiphase.corners`)."""
        return self.model.steering.switch_times(self.arcs)

    @property
    def failed_checks(self) -> tuple[str, ...]:
        """The names of the certificate's checks that do not hold (empty: certified)."""
        return tuple(k for k, c in self.certificate.items() if not c.ok)

    @property
    def ok(self) -> bool:
        return not self.failed_checks

    def method(self) -> str:
        signs = " ".join(arc_label(a) for a in self.arcs)
        bang = next((ph.intervals for ph in self.refined.phases if ph.control is not None), 0)
        arcs = self.model.steering.describe(signs)
        text = (
            f"direct multiple shooting, RK4, N={self.n} uniform intervals, free final time "
            f"(IPOPT); then switch-time refinement: {arcs} of free duration, {bang} RK4 "
            "intervals per bang arc"
        )
        if self.metric != "rest":
            text += "; phase 2 (in the band until rest) on its own grid, not counted"
        if self.certified is not self.refined:
            text += (
                f"; certificate on the plant with |x_i| smoothed (x tanh(x/eps_i), eps_i = "
                f"{SMOOTHING:g} max |x_i|)"
            )
        return text

    def arc_json(self, a: Arc) -> dict:
        """One arc: the rudder's keys (:meth:`~sptoc.verify.rudders.base.Rudder.arc_json`),
        then ``start_s`` and ``end_s``."""
        times = {"start_s": a.start, "end_s": a.end}
        return self.model.steering.arc_json(self.model, a) | times

    def as_json(self) -> dict:
        solves = {"direct": self.direct, "refined": self.refined}
        if self.direct is None:  # a switching-time solve (sptoc.verify.structured)
            del solves["direct"]
        if self.certified is not self.refined:
            solves["certified"] = self.certified
        out = {
            "plant": self.model.plant,
            "metric": self.metric,
            "step_deg": deg(self.model.step),
            "tf_s": self.tf,
            "switch_times_s": self.switch_times,
            "n_switches": len(self.switch_times),
            "arcs": [self.arc_json(a) for a in self.arcs],
            "method": self.method(),
            "converged": True,
            "ipopt_status": self.refined.status,
            "solves": {
                k: {
                    "ipopt_status": v.status,
                    "iterations": v.iterations,
                    "build_s": v.build_s,
                    "solve_s": v.solve_s,
                    "cost_s": v.cost,
                }
                for k, v in solves.items()
            },
            "direct_tf_s": None if self.direct is None else float(self.direct.cost),
            "solve_s": self.elapsed_s,
            **self.model.params,
            "certificate": {k: c.as_json() for k, c in self.certificate.items()},
            "certificate_ok": self.ok,
        }
        if self.closed_form is not None:
            out["closed_form"] = {
                "tf_s": self.closed_form[1],
                "switch_times_s": self.closed_form[0],
            }
        return out


def arc_label(a: Arc) -> str:
    """The arc's label: + or - (a bang arc of that sign), i (interior), =+ or =- (a bound arc:
    +-delta_max held)."""
    sign = {1.0: "+", -1.0: "-", 0.0: "i"}[a.sign]
    return ("=" + sign) if a.bound else sign


def closed_form(model: HeadingModel, metric: str) -> tuple[list[float], float] | None:
    """(switch times, optimal time) of the rudder model's closed form of ``metric`` on the
    Nomoto plant (its ``closed_form``); None on another plant, for ``settle``, or where the
    rudder has none."""
    if model.plant != "nomoto" or metric == "settle":
        return None
    return model.steering.closed_form(model, metric)


def closed_form_check(
    refined: Trajectory, tf: float, cf: tuple[list[float], float], metric: str, model
) -> Check:
    """The check ``closed_form_tf`` of an optimum of ``tf`` against the closed form ``cf``
    (switch times, t_f): relative 1e-8 for ``rest``, for ``adjusting`` the O(h_2^2) of phase 2's
    grid, h_2^2 / T / t_a (T the plant's Nomoto time constant). Used by
    :func:`solve_optimum` and the structured solves alike."""
    err = abs(tf - cf[1]) / cf[1]
    if metric == "rest":
        tol = 1e-8
    else:
        p = next(i for i, ph in enumerate(refined.phases) if not ph.counted)
        h2 = float(refined.durations[p]) / refined.phases[p].intervals
        tol = max(1e-8, h2 * h2 / model.nomoto_KT[1] / cf[1])
    return Check(err, tol, err <= tol, "|t_f - closed form| / closed form")


def solve_optimum(
    model: HeadingModel,
    metric: str = "rest",
    n: int = 100,
    bang_intervals: int = 100,
    settings: Settings = DEFAULT,
    warm: tuple[Trajectory, float] | None = None,
) -> Optimum:
    """Direct method, refinement, certificate (the module docstring).

    Parameters
    ----------
    model
        The heading change and its rudder model.
    metric
        ``rest``, ``adjusting`` or ``settle`` (:mod:`sptoc.verify.ocp`).
    n
        Intervals of the direct method (an integer >= 10).
    bang_intervals
        RK4 intervals per bang or bound arc of the refinement.
    settings
        How the NLPs are built and solved (:class:`sptoc.verify.phases.Settings`).
    warm
        The direct solve's guess from a neighbour's direct solution and a time scale
        (:func:`sptoc.verify.ocp.solve_direct`), or None for the rudder's own guesses.

    Returns
    -------
    Optimum
        The three solves, the certificate (every check, failed or not) and the closed form.

    Raises
    ------
    InputError
        An unknown metric or a bad N.
    SolverFailed
        A solve IPOPT did not converge (its status), or a guess that is not finite.
    """
    start = time.perf_counter()
    direct = solve_direct(model, n, metric, settings, warm)
    try:
        refined = refine(model, direct, bang_intervals=bang_intervals, settings=settings)
    except SolverFailed as failed:
        refined = _other_readings(model, direct, bang_intervals, settings, failed)
    if model.smoothed is None:
        twin, certified = model, refined
    else:
        twin = certificate_twin(model, refined)
        certified = resolve(twin, refined, settings)
    checks = certify(twin, certified)
    tf = float(refined.cost)
    found = phase_arcs(refined)
    T = model.nomoto_KT[1]
    excess = float(direct.cost) - tf
    h = float(np.sum(direct.durations[:1])) / n
    bound, extra = model.steering.direct_bound(model, found, h, T)
    checks["direct_vs_refined"] = Check(
        excess,
        bound,
        bool(-1e-6 * tf <= excess <= bound),
        "t_f(direct) - t_f(refined), s: >= 0 and <= (1 + switches) h^2 / T" + extra,
    )
    if certified is not refined:
        shift = abs(float(certified.cost) - tf) / tf
        checks["smoothing_shift"] = Check(
            shift, SMOOTHING_TOL, shift <= SMOOTHING_TOL, "|t_f(smoothed twin) - t_f| / t_f"
        )
    cf = closed_form(model, metric)
    if cf is not None:
        checks["closed_form_tf"] = closed_form_check(refined, tf, cf, metric, model)
    return Optimum(
        model, metric, n, direct, refined, certified, checks, cf, time.perf_counter() - start
    )


def _other_readings(
    model: HeadingModel,
    direct: Trajectory,
    bang_intervals: int,
    settings: Settings,
    failed: SolverFailed,
) -> Trajectory:
    """The refinement with the rudder model's other readings of the direct solution's arcs
    (``other_readings``), in turn, when the first reading has no solution; ``failed`` (or the
    last reading's failure) is raised when none applies or solves."""
    found = arcs(direct, model)
    for reading in model.steering.other_readings():
        other = reading(model, found)
        if other is None:
            continue
        try:
            return refine(
                model, direct, bang_intervals=bang_intervals, found=other, settings=settings
            )
        except SolverFailed as e:
            failed = e
    raise failed


def certificate_twin(model: HeadingModel, refined: Trajectory) -> HeadingModel:
    """The certificate's twin of a model with |.|: |x_i| smoothed at :data:`SMOOTHING` times the
    largest |x_i| of the refined optimum."""
    return model.smoothed(SMOOTHING * np.maximum(np.max(np.abs(refined.x), axis=1), 1e-9))
