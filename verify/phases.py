"""Transcription of a minimum-time heading change into one NLP, and its IPOPT solve.

The horizon is a chain of phases (:class:`Phase`). Phase p has a free (or fixed) duration
tau_p, split into M_p equal intervals; on each interval the control (the rudder model's, see
:mod:`sptoc.verify.rudders`) is constant: a decision variable in [-u_max, u_max] (a *free*
phase: the direct method) or fixed (an arc of the refinement, whose durations are the switch
times): +-u_max on a *bang* arc, and the rudder's ``hold_control`` on a *bound* arc
(``Phase.hold`` = +-delta_max: the rudder or the command held at the bound, as the rudder model
says). The state at every node is a decision variable (multiple shooting) and each interval is
integrated with classical RK4 (with the rudder's ``f_command`` on the intervals it marks
``commanded``). A phase may carry the band path constraints |psi_e| <= band and |r| <=
rate_band at its nodes; only the durations of the *counted* phases enter the cost. The rudder
model adds its node bounds (``node_bounds``) and its mixed state-control rows (``n_mixed``,
``mixed_rows``, each within [-1, 1]; their multipliers are :attr:`Trajectory.mu`).

Build: the NLP is an MX graph around the map of one RK4 interval (an SX function), its constant
matrices sparse. When the rudder is the control (no rudder state) it is expanded to SX (IPOPT's
callbacks are fastest there, and the paper's optima keep their numbers); with the rudder a state
(rate-limited or lagged: three to seven arcs, several hundred intervals) it stays MX, whose
derivatives are those of the one interval, generated once (the optimum the same to 1e-15;
build times in docs/performance.md).

Scaling: each duration is tau_p = tau_ref_p * s_p with s_p of order one, the states are divided
by their largest magnitude on the initial guess, the control by u_max; the cost stays in
seconds, so the NLP multipliers divided by the state scales are the costates lambda(t) of the
Pontryagin Hamiltonian H = 1 + lambda . f (see :mod:`sptoc.verify.certificate`).

Costates: with the dynamics written g_i = F(x_i, u_i, h_i) - x_{i+1} = 0 and CasADi's
Lagrangian f + lam_g . g + lam_x . w, stationarity in x_{i+1} gives lam_g_i = (dF_{i+1}/dx)^T
lam_g_{i+1} + lam_x_{i+1}, the discrete adjoint equation with the jump of a bound active at node
i+1, and stationarity in tau_p gives mean over the phase of (1 + lam_g_i . f) = 0. So lam_g_i
(unscaled) is lambda at the right node t_{i+1} of interval i, from the left; lam_x (unscaled,
:attr:`Trajectory.nu`) holds the multipliers of the node-state bounds (> 0 on an active upper
bound, < 0 on an active lower one).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from sptoc.errors import SolverFailed

if TYPE_CHECKING:
    from sptoc.verify.model import HeadingModel

#: IPOPT tolerances: with every control fixed (bang arcs only) the NLP is regular and IPOPT
#: converges quadratically to 1e-10; with free control intervals whose optimum sits on the bound
#: with a vanishing multiplier (degenerate complementarity) IPOPT stalls below about 1e-8 once
#: the barrier parameter drops to 1e-11, so those solves stop at 1e-8 (the direct method on a
#: uniform grid uses 1e-6, see :mod:`sptoc.verify.ocp`).
TOL_FIXED = 1e-10
TOL_FREE = 1e-8

#: IPOPT statuses accepted as converged. Solved_To_Acceptable_Level is NOT accepted: an
#: optimum that only met IPOPT's loose "acceptable" tolerances is reported as a failure.
CONVERGED = ("Solve_Succeeded",)

#: Upper bound of each scaled duration s_p = tau_p / tau_ref_p (a solution at it is rejected).
DURATION_BOUND = 50.0


@dataclass(frozen=True)
class Settings:
    """How an NLP is built and solved. ``expand``: the MX graph expanded to SX (None: the rule
    of the module docstring, SX without a rudder state, MX with one; False: MX always, with
    optima equal to about 1e-15, what a study of many cells uses, as its build is far faster).
    ``max_iter``: IPOPT's cap."""

    expand: bool | None = None
    max_iter: int = 1000


DEFAULT = Settings()


@dataclass(frozen=True)
class Phase:
    intervals: int
    #: the fixed control of the arc (in the unit of the model's control), or None for a free
    #: control in [-u_max, u_max]
    control: float | None = None
    #: on a bound arc: +-delta_max, what the rudder model holds there (its ``hold_control`` is
    #: the arc's control; the rate-limited rudder holds the rudder, a lag the command); else None
    hold: float | None = None
    #: |psi_e| <= band at every node of the phase (rad), or None
    band: float | None = None
    #: |r| <= rate_band at every node of the phase (rad/s), or None
    rate_band: float | None = None
    #: whether the phase's duration is part of the cost
    counted: bool = True
    #: a fixed duration (s), or None for a free one
    duration: float | None = None
    #: RK4 steps per interval
    substeps: int = 1


@dataclass(frozen=True)
class Guess:
    durations: np.ndarray  # (n_phases,)
    x: np.ndarray  # (nx, n_nodes)
    u: np.ndarray  # control (n_intervals,), read only on free intervals


@dataclass(frozen=True)
class Trajectory:
    """A solved transcription: nodes, control per interval, costates, solver report."""

    phases: tuple[Phase, ...]
    durations: np.ndarray
    t: np.ndarray  # node times (n_nodes,)
    x: np.ndarray  # states at the nodes (nx, n_nodes)
    u: np.ndarray  # control on each interval (n_intervals,)
    lam: np.ndarray  # costate at the right node of each interval (nx, n_intervals)
    nu: np.ndarray  # multipliers of the node-state bounds (nx, n_nodes), unscaled
    phase_of: np.ndarray  # phase index of each interval (n_intervals,)
    hit_target: bool  # psi_e = 0 at the end (rest-to-rest) or only the band (adjusting)
    cost: float
    status: str
    iterations: int
    build_s: float
    solve_s: float
    #: multipliers of the rudder model's mixed rows over delta_max (the rate-limited lag's
    #: |delta + w| <= delta_max, one per free interval, > 0 at +delta_max), else empty
    mu: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def h(self) -> np.ndarray:
        return np.diff(self.t)

    def phase_start(self, p: int) -> float:
        return float(np.sum(self.durations[:p]))

    def x_at(self, t: np.ndarray) -> np.ndarray:
        """States at times t, linear between nodes (for initial guesses)."""
        return np.array([np.interp(t, self.t, row) for row in self.x])

    def u_at(self, t: np.ndarray) -> np.ndarray:
        """Control in force at times t (piecewise constant, right-continuous)."""
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.u) - 1)
        return self.u[k]


def solve(
    model: HeadingModel,
    phases: tuple[Phase, ...],
    guess: Guess,
    hit_target: bool,
    tol: float | None = None,
    settings: Settings = DEFAULT,
    scaling: tuple[np.ndarray, np.ndarray] | None = None,
) -> Trajectory:
    """Solve the transcription; raises :class:`SolverFailed` unless IPOPT reports success.

    At the end the model's rest states are zero, and psi_e = 0 if ``hit_target`` (the
    rest-to-rest problem); otherwise the last phase's band bounds psi_e. ``tol`` defaults to
    :data:`TOL_FIXED` or :data:`TOL_FREE` by whether any control interval is free.

    ``scaling`` = (state scales, duration references) fixes the scaling (default: from the
    guess). The NLP then depends only on the model, the phases and the scaling, not on the
    initial state or the guess (those are bounds and the start point), so it is built once and
    kept (:data:`KEEP` of them): a receding-horizon controller re-solves it from each new state.
    """
    t_build = time.perf_counter()
    nx, dm = model.nx, model.u_max
    n_ph = len(phases)
    sizes = np.array([p.intervals for p in phases])
    n_int = int(sizes.sum())
    first = np.concatenate([[0], np.cumsum(sizes)])  # first node of each phase
    phase_of = np.repeat(np.arange(n_ph), sizes)
    free = np.array([phases[p].control is None for p in phase_of])
    n_free = int(free.sum())
    if tol is None:
        tol = TOL_FREE if n_free else TOL_FIXED

    if scaling is None:
        scale = np.maximum(np.max(np.abs(guess.x), axis=1), 1e-3)
        durations0 = np.asarray(guess.durations, dtype=float)
        t_ref = np.maximum(durations0, 1e-3 * float(np.sum(durations0)))
        solver = _nlp(model, phases, scale, t_ref, tol, settings)
    else:
        scale, t_ref = (np.asarray(a, dtype=float) for a in scaling)
        key = (model.f, phases, tuple(scale), tuple(t_ref), tol, settings, dm)
        solver = _KEPT.pop(key, None) or _nlp(model, phases, scale, t_ref, tol, settings)
        _KEPT[key] = solver
        while len(_KEPT) > KEEP:
            _KEPT.pop(next(iter(_KEPT)))
    fixed = np.array([0.0 if phases[p].control is None else phases[p].control for p in phase_of])

    lbz = np.full((nx, n_int + 1), -np.inf)
    ubz = np.full((nx, n_int + 1), np.inf)
    model.steering.node_bounds(model, phases, first, lbz, ubz, scale)
    lbz[:, 0] = ubz[:, 0] = model.x0 / scale
    for i in model.rest:
        lbz[i, -1] = ubz[i, -1] = 0.0
    hi_ = model.heading
    for p, ph in enumerate(phases):
        nodes = slice(first[p], first[p + 1] + 1)
        bounds = []
        if ph.band is not None:
            bounds.append((hi_, *model.band_bounds(ph.band)))
        if ph.rate_band is not None:
            bounds.append((model.rate, -ph.rate_band, ph.rate_band))
        for i, lo, hi in bounds:
            lbz[i, nodes] = np.maximum(lbz[i, nodes], lo / scale[i])
            ubz[i, nodes] = np.minimum(ubz[i, nodes], hi / scale[i])
    if hit_target:
        lbz[hi_, -1] = ubz[hi_, -1] = model.heading_bounds(0.0, 0.0)[0] / scale[hi_]

    lbs, ubs = np.zeros(n_ph), np.full(n_ph, DURATION_BOUND)
    for p, ph in enumerate(phases):
        if ph.duration is not None:
            lbs[p] = ubs[p] = ph.duration / t_ref[p]
    n_mixed = model.steering.n_mixed(phases)
    lbg = np.concatenate([np.zeros(nx * n_int), -np.ones(n_mixed)])
    ubg = np.concatenate([np.zeros(nx * n_int), np.ones(n_mixed)])
    lbx = np.concatenate([lbs, lbz.ravel(order="F"), -np.ones(n_free)])
    ubx = np.concatenate([ubs, ubz.ravel(order="F"), np.ones(n_free)])
    w0 = np.concatenate(
        [
            guess.durations / t_ref,
            (guess.x / scale[:, None]).ravel(order="F"),
            np.clip(guess.u[free] / dm, -1.0, 1.0),
        ]
    )
    w0 = np.clip(w0, lbx, ubx)
    build_s = time.perf_counter() - t_build

    t_solve = time.perf_counter()
    try:
        sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    except RuntimeError as exc:  # CasADi raises on evaluation errors inside IPOPT callbacks
        raise SolverFailed("Error_In_Evaluation", f"IPOPT stopped with an error: {exc}") from None
    solve_s = time.perf_counter() - t_solve
    stats = solver.stats()
    status = str(stats.get("return_status", "unknown"))
    if status not in CONVERGED:
        raise SolverFailed(status)

    wopt = np.asarray(sol["x"]).ravel()
    s = wopt[:n_ph]
    if np.any((s >= 0.999 * DURATION_BOUND) & (lbs < ubs)):
        raise SolverFailed(
            "Duration_At_Bound", "a phase duration reached its upper bound: the guess is too short"
        )
    durations = s * t_ref
    x = wopt[n_ph : n_ph + nx * (n_int + 1)].reshape(n_int + 1, nx).T * scale[:, None]
    u = fixed.copy()
    u[free] = wopt[n_ph + nx * (n_int + 1) :] * dm
    h = durations[phase_of] / sizes[phase_of]
    lam_g = np.asarray(sol["lam_g"]).ravel()
    lam = lam_g[: nx * n_int].reshape(n_int, nx).T / scale[:, None]
    lam_x = np.asarray(sol["lam_x"]).ravel()[n_ph : n_ph + nx * (n_int + 1)]
    nu = lam_x.reshape(n_int + 1, nx).T / scale[:, None]
    return Trajectory(
        phases=tuple(phases),
        durations=durations,
        t=np.concatenate([[0.0], np.cumsum(h)]),
        x=x,
        u=u,
        lam=lam,
        nu=nu,
        phase_of=phase_of,
        hit_target=hit_target,
        cost=float(sol["f"]),
        status=status,
        iterations=int(stats.get("iter_count", -1)),
        build_s=build_s,
        solve_s=solve_s,
        mu=lam_g[nx * n_int :] / model.delta_max,
    )


#: NLPs with a fixed scaling kept for re-solves (most recent last)
KEEP = 4
_KEPT: dict = {}


def _nlp(model, phases, scale, t_ref, tol, settings: Settings):
    """The IPOPT solver of the transcription (decision variables: scaled durations, scaled
    states at the nodes, free controls over their bound)."""
    nx, dm = model.nx, model.u_max
    n_ph = len(phases)
    sizes = np.array([p.intervals for p in phases])
    n_int = int(sizes.sum())
    phase_of = np.repeat(np.arange(n_ph), sizes)
    free = np.array([phases[p].control is None for p in phase_of])
    n_free = int(free.sum())

    S = ca.MX.sym("s", n_ph)
    Z = ca.MX.sym("z", nx, n_int + 1)
    V = ca.MX.sym("v", n_free)
    X = ca.mtimes(_sparse(np.diag(scale)), Z)
    fixed = np.array([0.0 if phases[p].control is None else phases[p].control for p in phase_of])
    pick = np.zeros((n_int, max(n_free, 1)))
    pick[np.flatnonzero(free), np.arange(n_free)] = dm
    U = (ca.DM(fixed) + (ca.mtimes(_sparse(pick[:, :n_free]), V) if n_free else 0)).T
    per_interval = np.zeros((n_int, n_ph))
    per_interval[np.arange(n_int), phase_of] = t_ref[phase_of] / sizes[phase_of]
    H = ca.mtimes(_sparse(per_interval), S).T

    # one integrator per distinct substep count (and, on a lagged, rate-limited model, per kind
    # of control: the command's offset or the command itself), mapped over its intervals
    commanded = model.commanded(phases, phase_of)
    kinds = [(phases[p].substeps, bool(c)) for p, c in zip(phase_of, commanded, strict=True)]
    groups = [np.flatnonzero([k == kind for k in kinds]) for kind in sorted(set(kinds))]
    nxt = ca.horzcat(
        *[
            model.rk4(*kinds[idx[0]]).map(len(idx))(
                X[:, idx.tolist()], U[:, idx.tolist()], H[:, idx.tolist()]
            )
            for idx in groups
        ]
    )
    order = np.argsort(np.concatenate(groups)).tolist()
    G = nxt[:, order] - X[:, 1:]
    g = ca.vec(ca.mtimes(_sparse(np.diag(1.0 / scale)), G))
    if model.steering.n_mixed(phases):
        g = ca.vertcat(g, model.steering.mixed_rows(model, X, U, free))
    cost = sum(t_ref[p] * S[p] for p in range(n_ph) if phases[p].counted)

    w = ca.vertcat(S, ca.vec(Z), V)
    opts = {
        "expand": not model.steering.has_state if settings.expand is None else settings.expand,
        "print_time": False,
        "ipopt": {"print_level": 0, "sb": "yes", "tol": tol, "max_iter": settings.max_iter},
    }
    return ca.nlpsol("ocp", "ipopt", {"x": w, "f": cost, "g": g}, opts)


def _sparse(a: np.ndarray) -> ca.DM:
    """A constant matrix with its zeros structural (so that MX derivatives stay sparse)."""
    r, c = np.nonzero(a)
    return ca.DM.triplet(r.tolist(), c.tolist(), a[r, c].tolist(), *a.shape)


def resolve(model: HeadingModel, traj: Trajectory, settings: Settings = DEFAULT) -> Trajectory:
    """The same transcription on another model (the smoothed twin), warm-started from ``traj``."""
    guess = Guess(traj.durations, traj.x, traj.u)
    return solve(model, traj.phases, guess, traj.hit_target, settings=settings)
