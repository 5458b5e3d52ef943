"""The optimum from a known arc sequence: switching-time optimisation on the refinement's grid.

:func:`sptoc.verify.optimum.solve_optimum` finds the arcs of the optimum from a direct solution
on a uniform grid and then solves the switch-time refinement (:mod:`sptoc.verify.multiphase`):
one phase per arc, each of free duration, every node state a decision variable (multiple
shooting). When the arc sequence is already known (a certified neighbour's :class:`Optimum`,
or the guess's one-switch manoeuvre) the same discrete problem is posed here by single
shooting (Stellato, Ober-Bloebaum, Goulart, IEEE TAC 2017: switching-time optimisation): the
decision variables are the arc durations (and the free controls of the band phases of the
adjusting metric and of interior arcs), the states are the RK4 roll-out of the model's own
``rk4`` (:meth:`sptoc.verify.model.HeadingModel.rk4`: the plant's right-hand side as the direct
method has it) on the same phases, intervals and substep rule as the refinement, and CasADi
gives the exact sensitivities of the roll-out. Where the structure is square (as many end
conditions and hold pins as arcs: the rest metric) the optimum is the root of the end conditions
in the durations, found by Newton's method with the exact Jacobian (:func:`_newton`, residual
:data:`NEWTON_TOL`; the multipliers from stationarity in the durations); otherwise IPOPT solves
the NLP to the refinement's tolerance :data:`sptoc.verify.phases.TOL_FIXED`. Where free
controls remain (the band phases of the adjusting and settle metrics, interior arcs) single
shooting is no small NLP (a dense Hessian through the whole roll-out; docs/performance.md,
"Structured solves"), so those structures are solved in the refinement's own multiple-shooting
transcription (:func:`sptoc.verify.phases.solve`, :data:`~sptoc.verify.phases.TOL_FREE`) from
the roll-out of the guess: what is saved there is the direct solve that finds the arcs.

Single and multiple shooting of one transcription have the same feasible set in (durations,
controls) and the same optimum; at a KKT point of the single-shooting NLP the costates of the
multiple-shooting one are its discrete adjoint, run backwards from the multipliers of the end
conditions and the node bounds: lambda_{k-1} = (dF_k/dx)^T lambda_k + nu_k, lambda_{N-1} = nu_N
(the relation :mod:`sptoc.verify.phases` derives). So the result is a
:class:`~sptoc.verify.phases.Trajectory` like the refinement's and the certificate is the very
one of the direct method (:func:`sptoc.verify.certificate.certify`, on the smoothed twin when the
plant has |.|, with ``smoothing_shift`` and, on the Nomoto plant, ``closed_form_tf``). The check
``direct_vs_refined`` has no direct solution to compare and is absent.

The structure is taken as given; when it does not hold (IPOPT fails, a duration collapses to
zero, a certificate check fails, the model is one this solver does not pose: a servo lag with a
rate limit, whose command arcs and mixed constraint it does not pose; a lag without one is posed,
its command the control, every arc on the lag's step; the rudder says which:
:attr:`sptoc.verify.rudders.base.Rudder.switching_time_refusal`) the solve raises
:class:`NotStructured` with the reason, and :func:`solve` falls back to the direct method and
says so (:class:`Solved`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, fields, replace

import casadi as ca
import numpy as np

from sptoc.errors import InputError, SolverFailed
from sptoc.verify.certificate import Check, certify
from sptoc.verify.model import HeadingModel
from sptoc.verify.ocp import METRICS, band_phases
from sptoc.verify.optimum import (
    SMOOTHING,
    SMOOTHING_TOL,
    Optimum,
    arc_label,
    closed_form,
    closed_form_check,
    solve_optimum,
)
from sptoc.verify.phases import (
    CONVERGED,
    DEFAULT,
    TOL_FIXED,
    Guess,
    Phase,
    Settings,
    Trajectory,
)
from sptoc.verify.phases import solve as solve_phases

#: the solve methods of :func:`solve` (``auto``: structured from a start, else direct)
METHODS = ("direct", "structured", "auto")

#: an arc whose duration falls below this fraction of the counted time has collapsed: the
#: structure has changed
COLLAPSED = 1e-6


#: the status of a square structure solved by Newton's method (:func:`_newton`), its residual
#: tolerance (the end conditions over the state scales) and iteration cap
NEWTON = "Newton_Converged"
NEWTON_TOL = 1e-12
NEWTON_ITER = 50

#: how many times a solve is repeated with the substeps of its solution (:func:`resubstepped`)
RESUBSTEP = 2


class NotStructured(Exception):
    """The arc sequence does not carry the optimum (the reason is the message)."""


@dataclass(frozen=True)
class Solved:
    """An optimum and how it was found: ``method`` ``structured`` or ``direct``, and
    ``reason`` why the direct method ran when ``structured`` was asked for or tried (None when
    it was not)."""

    optimum: Optimum
    method: str
    reason: str | None = None

    def as_json(self) -> dict:
        """``solve_method`` and ``fallback_reason`` (an optimum's JSON has ``method`` already:
        the text that describes its transcription)."""
        return {"solve_method": self.method, "fallback_reason": self.reason}


class StructuredOptimum(Optimum):
    """An :class:`Optimum` solved by :func:`solve_structured`: ``direct`` is None."""

    def method(self) -> str:
        labels = " ".join(arc_label(a) for a in self.arcs) or "-"
        return (
            f"switching-time optimisation on a known arc sequence ({labels}): the arc durations "
            "(and the band phase's free rudder) as the decision variables, single shooting with "
            "the refinement's RK4 grid, exact sensitivities (CasADi), IPOPT; costates by the "
            "discrete adjoint"
        )


@dataclass(frozen=True)
class Structure:
    """The phases of a switching-time problem and the guess: durations (s), the control on the
    free intervals, whether the end is the target (rest) or the band (adjusting, settle)."""

    phases: tuple[Phase, ...]
    durations: np.ndarray
    free_u: np.ndarray
    hit_target: bool


def _substeps(model: HeadingModel, duration: float, phase: Phase) -> int:
    """The refinement's substep rule (:func:`sptoc.verify.multiphase.refine`): steps of at most
    the rudder's :meth:`~sptoc.verify.rudders.base.Rudder.interval_step` (T/5, or the lag's step
    where the rudder follows a held command: a lag's command arcs, and every arc of a lag
    without a rate limit)."""
    h_max = model.steering.interval_step(model, phase.hold is not None)
    return max(1, math.ceil(duration / phase.intervals / h_max))


def _parameters(rudder) -> tuple[str, ...]:
    """The names of a rudder's parameters (a rudder is a frozen dataclass of them,
    :class:`sptoc.verify.rudders.base.Rudder`): the same names, the same rudder model."""
    return tuple(f.name for f in fields(rudder))


def from_optimum(model: HeadingModel, metric: str, start: Optimum) -> Structure:
    """The structure of ``start`` (a certified optimum of the same metric on a neighbouring
    model) on ``model``: its counted arcs with their intervals, durations stretched by the ratio
    of the Nomoto time constants (as the gap map's warm start), the band phases of ``model``
    (:func:`sptoc.verify.ocp.band_phases`) with ``start``'s rudder on them as the guess.
    InputError when ``start`` has another metric or another rudder model (other parameters)."""
    if start.metric != metric:
        raise InputError(f"a structured start needs an optimum of metric {metric!r}")
    if _parameters(start.model.steering) != _parameters(model.steering):
        raise InputError("a structured start needs an optimum with the same rudder model")
    ref = start.refined
    scale = model.nomoto_KT[1] / start.model.nomoto_KT[1]
    counted = [p for p, ph in enumerate(ref.phases) if ph.counted]
    durations = [scale * float(ref.durations[p]) for p in counted]
    phases = []
    for p, d in zip(counted, durations, strict=True):
        ph = ref.phases[p]
        control = ph.control
        if control is not None and ph.hold is None:  # a bang arc at this model's bound
            control = math.copysign(model.u_max, control)
        hold = None if ph.hold is None else math.copysign(model.delta_max, ph.hold)
        if hold is not None:
            control = model.steering.hold_control(model, math.copysign(1.0, hold))
        arc = Phase(ph.intervals, control=control, hold=hold)
        phases.append(
            Phase(ph.intervals, control=control, hold=hold, substeps=_substeps(model, d, arc))
        )
    free_u = [ref.u[ref.phase_of == p] for p in counted if ref.phases[p].control is None]
    if metric != "rest":
        band, lengths, _ = band_phases(model, start.n, metric, sum(durations))
        for ph, length, p in zip(
            band[1:], lengths[1:], range(len(counted), len(ref.phases)), strict=True
        ):
            phases.append(
                Phase(
                    ph.intervals,
                    band=ph.band,
                    rate_band=ph.rate_band,
                    counted=False,
                    duration=length,
                    substeps=_substeps(model, length, ph),
                )
            )
            free_u.append(np.clip(ref.u[ref.phase_of == p], -model.u_max, model.u_max))
            durations.append(length)
    return Structure(
        tuple(phases),
        np.array(durations),
        np.concatenate(free_u) if free_u else np.zeros(0),
        metric == "rest",
    )


def from_guess(model: HeadingModel, metric: str, intervals: int = 100) -> Structure:
    """The structure of the direct method's initial guess for ``rest``, ``intervals`` per arc:
    the rudder's :meth:`~sptoc.verify.rudders.base.Rudder.rest_arcs` (the one-switch bang-bang
    manoeuvre with one arc per end condition, or a rate-limited rudder's trapezoid as ramps and
    holds). InputError for the other metrics (their band phase has no arc sequence in the
    guess) and for a rudder whose guess the solver does not pose (a servo lag)."""
    if metric != "rest":
        raise InputError(
            f"--method structured needs an arc sequence to start from: the guess gives one for "
            f"the rest metric only, not {metric!r} (use --method direct or auto)"
        )
    spans = model.steering.rest_arcs(model)
    phases = tuple(
        Phase(intervals, control=c, hold=hold, substeps=_substeps(model, d, Phase(intervals)))
        for c, hold, d in spans
    )
    return Structure(phases, np.array([d for *_, d in spans]), np.zeros(0), True)


def solve_structured(
    model: HeadingModel,
    metric: str,
    structure: Structure,
    n: int = 100,
    settings: Settings = DEFAULT,
) -> StructuredOptimum:
    """The optimum of ``metric`` on ``model`` with the arc sequence of ``structure``, certified
    (module docstring); ``n`` is recorded as the optimum's N, ``settings`` builds the NLPs that
    keep free controls. Raises :class:`NotStructured` (the reason) when the structure does not
    carry a certified optimum or the model's rudder is not posed here (a rate-limited servo lag:
    its :attr:`~sptoc.verify.rudders.base.Rudder.switching_time_refusal`)."""
    refusal = model.steering.switching_time_refusal
    if refusal is not None:
        raise NotStructured(refusal)
    start = time.perf_counter()
    refined = shoot(model, structure, settings)
    for _ in range(RESUBSTEP):
        again = resubstepped(model, structure, refined)
        if again is None:
            break
        structure, refined = again, shoot(model, again, settings)
    checks, certified = _certificate(model, refined, settings)
    tf = float(refined.cost)
    cf = closed_form(model, metric)
    if cf is not None:
        checks["closed_form_tf"] = closed_form_check(refined, tf, cf, metric, model)
    opt = StructuredOptimum(
        model, metric, n, None, refined, certified, checks, cf, time.perf_counter() - start
    )
    if opt.failed_checks:
        raise NotStructured(f"certificate check(s) {', '.join(opt.failed_checks)} failed")
    return opt


def resubstepped(model: HeadingModel, structure: Structure, refined: Trajectory):
    """``structure`` with the substeps the refinement's rule gives the durations of ``refined``
    and ``refined`` as the guess, or None when they are the substeps it was solved with. The
    rule is applied to the guess's durations before the solve; where a duration moves across a
    step boundary (WL-3 3 V rest from 50 to 60 deg: the first arc 13.05 s guessed, 15.57 s
    solved, T/5 = 0.139 s per step, 1 then 2 substeps) the direct method, whose arcs are close to
    the solution's, integrates with the other count."""
    phases = tuple(
        replace(ph, substeps=_substeps(model, float(d), ph)) if ph.duration is None else ph
        for ph, d in zip(structure.phases, refined.durations, strict=True)
    )
    if phases == structure.phases:
        return None
    free = np.array([refined.phases[p].control is None for p in refined.phase_of])
    return Structure(phases, refined.durations, refined.u[free], structure.hit_target)


def _certificate(
    model: HeadingModel, refined: Trajectory, settings: Settings
) -> tuple[dict[str, Check], Trajectory]:
    """The certificate (on the smoothed twin, re-shot from ``refined``, when the model has
    |.|) and the trajectory it was computed on."""
    if model.smoothed is None:
        return certify(model, refined), refined
    twin = model.smoothed(SMOOTHING * np.maximum(np.max(np.abs(refined.x), axis=1), 1e-9))
    free = np.array([refined.phases[p].control is None for p in refined.phase_of])
    again = Structure(refined.phases, refined.durations, refined.u[free], refined.hit_target)
    certified = shoot(twin, again, settings)
    checks = certify(twin, certified)
    shift = abs(float(certified.cost) - float(refined.cost)) / float(refined.cost)
    checks["smoothing_shift"] = Check(
        shift, SMOOTHING_TOL, shift <= SMOOTHING_TOL, "|t_f(smoothed twin) - t_f| / t_f"
    )
    return checks, certified


def _node_bounds(model: HeadingModel, phases, first, hit_target) -> list[tuple]:
    """The finite node bounds of the refinement's transcription (:func:`sptoc.verify.phases.solve`)
    as rows (node, state, lower, upper): the end conditions, the band phases' bands, and the
    rudder's own (:meth:`~sptoc.verify.rudders.base.Rudder.node_bounds`, unscaled: on a
    rate-limited rudder |delta| <= delta_max at every node but a hold's inner ones, its first
    node pinned to the hold)."""
    n_nodes = int(first[-1]) + 1
    lo = np.full((model.nx, n_nodes), -np.inf)
    hi = np.full((model.nx, n_nodes), np.inf)
    model.steering.node_bounds(model, phases, first, lo, hi, np.ones(model.nx))
    for i in model.rest:
        lo[i, -1] = hi[i, -1] = 0.0
    for p, ph in enumerate(phases):
        nodes = slice(first[p], first[p + 1] + 1)
        rows = []
        if ph.band is not None:
            rows.append((model.heading, *model.band_bounds(ph.band)))
        if ph.rate_band is not None:
            rows.append((model.rate, -ph.rate_band, ph.rate_band))
        for i, a, b in rows:
            lo[i, nodes] = np.maximum(lo[i, nodes], a)
            hi[i, nodes] = np.minimum(hi[i, nodes], b)
    if hit_target:
        lo[model.heading, -1] = hi[model.heading, -1] = model.heading_bounds(0.0, 0.0)[0]
    lo[:, 0], hi[:, 0] = -np.inf, np.inf  # the initial state is given, not a row
    i, k = np.nonzero(np.isfinite(lo) | np.isfinite(hi))
    order = np.lexsort((i, k))  # node by node, the states of a node in order
    return [(int(k[j]), int(i[j]), lo[i[j], k[j]], hi[i[j], k[j]]) for j in order]


def shoot(model: HeadingModel, structure: Structure, settings: Settings = DEFAULT) -> Trajectory:
    """Solve the switching-time NLP of ``structure`` on ``model`` by single shooting (module
    docstring). Raises :class:`NotStructured` when IPOPT does not converge, the guess does not
    integrate, or an arc's duration collapses."""
    t_build = time.perf_counter()
    phases, nx = structure.phases, model.nx
    n_ph = len(phases)
    sizes = np.array([p.intervals for p in phases])
    first = np.concatenate([[0], np.cumsum(sizes)])
    n_int = int(first[-1])
    phase_of = np.repeat(np.arange(n_ph), sizes)
    free = np.array([phases[p].control is None for p in phase_of])
    n_free = int(free.sum())
    commanded = model.commanded(phases, phase_of)
    if n_free:
        nodes_of = _free_rollout(model, phases, commanded, first)
        x_guess = _finite(nodes_of(structure.durations, structure.free_u))
        return _multiple_shooting(model, structure, x_guess, settings)
    roll = _Rollout(model, phases, commanded, first)
    x_guess = _finite(roll.nodes(structure.durations))
    scale = np.maximum(np.max(np.abs(x_guess), axis=1), 1e-3)
    t_ref = np.maximum(structure.durations, 1e-3 * float(np.sum(structure.durations)))
    rows = _node_bounds(model, phases, first, structure.hit_target)
    lbg = np.array([a / scale[i] for _, i, a, _ in rows])
    ubg = np.array([b / scale[i] for _, i, _, b in rows])
    weights = np.array([t_ref[p] if phases[p].counted else 0.0 for p in range(n_ph)])
    s0 = structure.durations / t_ref
    equal = lbg == ubg
    u = np.array([phases[p].control for p in phase_of], dtype=float)
    if int(equal.sum()) == n_ph:
        build_s = time.perf_counter() - t_build
        t_solve = time.perf_counter()
        s_opt, lam_g, iterations = _newton(
            lambda s: roll.rows(s, rows, scale, t_ref), s0, lbg, ubg, equal, weights
        )
        status = NEWTON
    else:
        s = ca.MX.sym("s", n_ph)
        Xs = roll.roll(s * ca.DM(t_ref))[:nx, :]
        g = ca.vertcat(*[Xs[i, k] / scale[i] for k, i, _, _ in rows])
        opts = {
            "print_time": False,
            "ipopt": {"print_level": 0, "sb": "yes", "tol": TOL_FIXED, "max_iter": 200},
        }
        cost = ca.dot(ca.DM(weights), s)
        solver = ca.nlpsol("switching", "ipopt", {"x": s, "f": cost, "g": g}, opts)
        build_s = time.perf_counter() - t_build
        t_solve = time.perf_counter()
        try:
            sol = solver(x0=s0, lbx=np.zeros(n_ph), ubx=np.inf, lbg=lbg, ubg=ubg)
        except RuntimeError as exc:
            raise NotStructured(f"IPOPT stopped with an error: {exc}") from None
        stats = solver.stats()
        status = str(stats.get("return_status", "unknown"))
        if status not in CONVERGED:
            raise NotStructured(f"IPOPT status {status}")
        s_opt, lam_g = np.asarray(sol["x"]).ravel(), np.asarray(sol["lam_g"]).ravel()
        iterations = int(stats.get("iter_count", -1))
    solve_s = time.perf_counter() - t_solve
    durations = s_opt * t_ref
    _check_durations(phases, durations)
    xn = roll.nodes(durations)
    h = durations[phase_of] / sizes[phase_of]
    nu = np.zeros((nx, n_int + 1))
    for (k, i, _, _), mult in zip(rows, lam_g, strict=True):
        nu[i, k] = mult / scale[i]
    jac = _StepJacobians(model, phases, phase_of, commanded, u)(xn, h)
    lam = _adjoint(jac, nu)
    return Trajectory(
        phases=tuple(phases),
        durations=durations,
        t=np.concatenate([[0.0], np.cumsum(h)]),
        x=xn,
        u=u,
        lam=lam,
        nu=nu,
        phase_of=phase_of,
        hit_target=structure.hit_target,
        cost=float(np.dot(weights, s_opt)),
        status=status,
        iterations=iterations,
        build_s=build_s,
        solve_s=solve_s,
    )


class _StepJacobians:
    """dF/dx of each interval's RK4 step (the model's own ``rk4``, per substep count
    and kind of control) at given nodes: one mapped evaluation per kind."""

    def __init__(self, model, phases, phase_of, commanded, u):
        kinds = [(phases[p].substeps, bool(c)) for p, c in zip(phase_of, commanded, strict=True)]
        xs, d, hs = ca.SX.sym("x", model.nx), ca.SX.sym("d"), ca.SX.sym("h")
        self.u, self.nx, self.groups = u, model.nx, []
        for key in sorted(set(kinds)):
            idx = np.flatnonzero([k == key for k in kinds])
            y = model.rk4(*key)(xs, d, hs)
            J = ca.Function("J", [xs, d, hs], [ca.jacobian(y, xs)])
            self.groups.append((idx, J.map(len(idx))))

    def __call__(self, x: np.ndarray, h: np.ndarray) -> np.ndarray:
        """dF/dx of every interval, shape (n, nx, nx), at the nodes x (nx, n + 1) with the
        steps h (n,)."""
        n, nx = len(h), self.nx
        jx = np.zeros((n, nx, nx))
        for idx, J in self.groups:
            jx[idx] = (
                np.asarray(J(x[:, idx], self.u[idx], h[idx]))
                .reshape(nx, len(idx), nx)
                .transpose(1, 0, 2)
            )
        return jx


class _Rollout:
    """The rows of a square structure (node, state) as a function of the scaled durations s,
    and their Jacobian by the forward sensitivity of the roll-out, Z_{k+1} = (dF_k/dx) Z_k +
    (dF_k/dh) e_p^T / M_p (Z_k = dx_k / d tau, interval k in phase p of M_p intervals),
    integrated with the states in one compiled roll-out per phase (CasADi ``mapaccum``)."""

    def __init__(self, model, phases, commanded, first):
        nx, n_ph = model.nx, len(phases)
        xz, d, h = ca.SX.sym("xz", nx * (1 + n_ph)), ca.SX.sym("d"), ca.SX.sym("h")
        x, z = xz[:nx], ca.reshape(xz[nx:], nx, n_ph)
        tau = ca.MX.sym("tau", n_ph)
        state = ca.DM(np.concatenate([model.x0, np.zeros(nx * n_ph)]))
        cols = [state]
        for p, ph in enumerate(phases):
            y = model.rk4(ph.substeps, bool(commanded[first[p]]))(x, d, h)
            dh = ca.jacobian(y, h) / ph.intervals
            moved = [dh if q == p else ca.DM.zeros(nx, 1) for q in range(n_ph)]
            step_z = ca.mtimes(ca.jacobian(y, x), z) + ca.horzcat(*moved)
            step = ca.Function("step", [xz, d, h], [ca.vertcat(y, ca.vec(step_z))])
            m = ph.intervals
            out = step.mapaccum(m)(
                state, ca.DM.ones(1, m) * ph.control, ca.repmat(tau[p] / m, 1, m)
            )
            cols.append(out)
            state = out[:, -1]
        #: tau -> the states and their sensitivities Z at every node, (nx (1 + n_ph), n + 1)
        self.roll = ca.Function("roll", [tau], [ca.horzcat(*cols)])
        self.nx, self.n_ph = nx, n_ph

    def nodes(self, tau: np.ndarray) -> np.ndarray:
        """The states at the nodes, (nx, n + 1), for the durations ``tau`` (s)."""
        with np.errstate(all="ignore"):
            return np.asarray(self.roll(tau))[: self.nx]

    def rows(self, s, rows, scale, t_ref) -> tuple[np.ndarray, np.ndarray]:
        """(the values of ``rows`` (node, state, lower, upper) over ``scale``, their Jacobian
        in the scaled durations s = tau / t_ref) at ``s``."""
        out = np.asarray(self.roll(s * t_ref))
        k = np.array([r[0] for r in rows], dtype=int)
        i = np.array([r[1] for r in rows], dtype=int)
        g = out[i, k] / scale[i]
        z = out[self.nx :, k].reshape(self.n_ph, self.nx, len(k))  # (phase, state, row)
        jac = z[:, i, np.arange(len(k))].T * t_ref / scale[i, None]
        return g, jac


def _free_rollout(model, phases, commanded, first) -> ca.Function:
    """(tau, the free controls) -> the states at the nodes: the roll-out of a structure with
    free controls (its guess for :func:`_multiple_shooting`)."""
    n_ph = len(phases)
    tau = ca.MX.sym("tau", n_ph)
    v = ca.MX.sym("u", sum(ph.intervals for ph in phases if ph.control is None))
    cols, k_free, x = [], 0, ca.DM(model.x0)
    for p, ph in enumerate(phases):
        m = ph.intervals
        if ph.control is None:
            u = v[k_free : k_free + m].T
            k_free += m
        else:
            u = ca.DM.ones(1, m) * ph.control
        xs = model.rk4(ph.substeps, bool(commanded[first[p]])).mapaccum(m)(
            x, u, ca.repmat(tau[p] / m, 1, m)
        )
        cols.append(xs)
        x = xs[:, -1]
    return ca.Function("nodes", [tau, v], [ca.horzcat(ca.DM(model.x0), *cols)])


def _finite(x) -> np.ndarray:
    """``x`` as an array; NotStructured unless it is finite (a guess that does not integrate)."""
    with np.errstate(all="ignore"):
        x = np.asarray(x)
    if not np.all(np.isfinite(x)):
        raise NotStructured("the arc sequence's guess does not integrate (not finite)")
    return x


def _newton(roll, s0, lbg, ubg, equal, weights):
    """The square case (as many equality rows as durations: the rest metric's arcs, one per end
    condition and pin): Newton's method on the equality rows g(s) = lbg with the exact Jacobian
    (``roll``: s -> (rows, Jacobian), :meth:`_Rollout.rows`) from ``s0`` to :data:`NEWTON_TOL`;
    the multipliers from stationarity, weights + J^T mu = 0, zero on the inequality rows, which
    must hold (within :data:`NEWTON_TOL`). Returns (s, multipliers, iterations); NotStructured
    when it does not converge or a row is violated."""
    x = np.array(s0, dtype=float)
    it = 0
    for it in range(NEWTON_ITER):  # noqa: B007  (the count is returned)
        gk, jk = roll(x)
        r = gk[equal] - lbg[equal]
        if np.max(np.abs(r)) <= NEWTON_TOL:
            break
        try:
            step = np.linalg.solve(jk[equal], -r)
        except np.linalg.LinAlgError:
            raise NotStructured("the arc durations' Jacobian is singular") from None
        while np.any(x + step <= 0.0) and np.max(np.abs(step)) > NEWTON_TOL:
            step = step / 2.0  # durations stay positive
        x = x + step
    else:
        raise NotStructured(f"Newton's method on the arc durations: no convergence in {it + 1}")
    off = ~equal
    if np.any(gk[off] < lbg[off] - NEWTON_TOL) or np.any(gk[off] > ubg[off] + NEWTON_TOL):
        raise NotStructured("a node bound is violated between the arcs: the structure changed")
    mult = np.zeros(len(gk))
    mult[equal] = -np.linalg.solve(jk[equal].T, weights)
    return x, mult, it


def _check_durations(phases, durations) -> None:
    """NotStructured when an arc's duration has collapsed (:data:`COLLAPSED`)."""
    counted_t = sum(d for ph, d in zip(phases, durations, strict=True) if ph.counted)
    short = [p for p, d in enumerate(durations) if d <= COLLAPSED * counted_t]
    if short:
        raise NotStructured(f"arc {short[0] + 1} of {len(phases)} collapsed to zero duration")


def _multiple_shooting(model, structure: Structure, x_guess, settings: Settings) -> Trajectory:
    """The structure's NLP in the refinement's own multiple-shooting transcription
    (:func:`sptoc.verify.phases.solve`), from the roll-out ``x_guess`` of its guess (free
    controls remain: see the module docstring)."""
    phases = structure.phases
    sizes = np.array([p.intervals for p in phases])
    phase_of = np.repeat(np.arange(len(phases)), sizes)
    u = np.array([0.0 if phases[p].control is None else phases[p].control for p in phase_of])
    u[[phases[p].control is None for p in phase_of]] = structure.free_u
    guess = Guess(structure.durations, x_guess, u)
    try:
        traj = solve_phases(model, phases, guess, structure.hit_target, settings=settings)
    except SolverFailed as exc:
        raise NotStructured(f"IPOPT status {exc.status}") from None
    _check_durations(phases, traj.durations)
    return traj


def _adjoint(jac: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """The costates at the right node of each interval by the discrete adjoint of the RK4
    roll-out (``jac``: dF/dx of every interval): lambda_{N-1} = nu_N, lambda_{k-1} = (dF_k/dx)^T
    lambda_k + nu_k; and nu at node 0 set to -(dF_0/dx)^T lambda_0 (the initial state's
    multiplier)."""
    n = jac.shape[0]
    lam = np.zeros((nu.shape[0], n))
    lam[:, n - 1] = nu[:, n]
    for k in range(n - 1, 0, -1):
        lam[:, k - 1] = jac[k].T @ lam[:, k] + nu[:, k]
    nu[:, 0] = -(jac[0].T @ lam[:, 0])
    return lam


def solve(
    model: HeadingModel,
    metric: str = "rest",
    method: str = "auto",
    start: Optimum | None = None,
    n: int = 100,
    settings: Settings = DEFAULT,
    direct=None,
) -> Solved:
    """The optimum of ``metric`` on ``model`` by ``method``.

    Parameters
    ----------
    model, metric, n, settings
        As :func:`sptoc.verify.optimum.solve_optimum` takes them.
    method
        One of :data:`METHODS`: ``direct`` the direct method; ``structured`` the switching-time
        solve from ``start``'s arcs or, without a start, the guess's (:func:`from_guess`);
        ``auto`` structured from ``start``, the direct method without one.
    start
        A certified optimum of the same metric on a neighbouring model, or None.
    direct
        The direct solve, called without arguments (default: ``solve_optimum(model, metric, n,
        settings=settings)``); a caller with a warm start passes its own.

    Returns
    -------
    Solved
        The optimum and the method that found it; a structured solve that fails (IPOPT, a
        collapsed arc, a certificate check) is never returned: the direct method runs and
        :attr:`Solved.reason` says why.

    Raises
    ------
    InputError
        An unknown method or metric, or ``structured`` with no arc sequence to start from.
    """
    check_method(method)
    if metric not in METRICS:
        raise InputError(f"unknown metric {metric!r}; choose one of: {', '.join(METRICS)}")
    if direct is None:

        def direct():
            return solve_optimum(model, metric, n, settings=settings)

    if method == "direct" or (method == "auto" and start is None):
        return Solved(direct(), "direct")
    structure = from_guess(model, metric) if start is None else None
    try:
        if structure is None:
            structure = from_optimum(model, metric, start)
        return Solved(solve_structured(model, metric, structure, n, settings), "structured")
    except (NotStructured, SolverFailed) as exc:
        return Solved(direct(), "direct", f"structured solve fell back: {exc}")


def check_method(method: str) -> None:
    """InputError unless ``method`` is one of :data:`METHODS`."""
    if method not in METHODS:
        raise InputError(f"unknown --method {method!r}; choose one of: {', '.join(METHODS)}")
