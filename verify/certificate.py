"""The Pontryagin certificate of a solved minimum-time problem.

With H = c + lambda . f(x, u) (c = 1 on the counted phases: min t_f is min integral of 1)
the maximum principle for the free-final-time, autonomous problem says: the costate obeys
lambda' = -dH/dx, the control minimises H over [-u_max, u_max] at every instant, and H
is constant and equal to zero. The costates are the NLP multipliers (see
:mod:`sptoc.verify.phases`). The control u is the rudder delta, or on a rate-limited model
(:func:`sptoc.verify.model.rate_limited`: the state augmented by delta) the rudder rate
delta_dot, whose switching function sigma = dH/d delta_dot is the costate of delta.
Each check is a number with a tolerance and a verdict:

- ``hamiltonian_zero``: |mean H| on the counted phases. Stationarity of the NLP in each arc
  duration makes the mean of 1 + lambda . dF/dh vanish, and dF/dh = f(x_{i+1}) + O(h^4) for RK4;
  what is left is IPOPT's tolerance. Tolerance 1e-6.
- ``hamiltonian_constant``: max |H - mean H| over the counted phases, away from the switches.
  The discrete adjoint of RK4 is fourth order in the step on an arc of constant rudder; on an
  interior arc the rudder is piecewise constant, which leaves O(h^2). Tolerance
  100 (h/t_f)^2 max(1, |lambda.f|) with h the largest step, i.e. well above the O(h^2) bound.
- ``switching_sign`` (12): fraction of bang intervals away from the switches on which
  sign(u) = -sign(sigma), sigma = lambda . df/du (= lambda2 K/T on Nomoto; the costate of delta
  with a rate-limited rudder). It must be 1 (tolerance 0 on the shortfall).
- ``switching_function_at_switches``: |sigma| at each sharp switch over max |sigma| (away from
  bound arcs; a lag's command arcs count, sigma does not vanish there): sigma vanishes where
  the control switches (the rudder reverses; with a rate-limited rudder also where it reaches
  or leaves +-delta_max, H being continuous there).
  Tolerance :data:`SWITCH_TOL` (fourth-order costates, IPOPT 1e-10).
- ``minimum_principle`` (interior arcs only): max |u - argmin H| / u_max at the
  interval midpoints, argmin over a fine grid refined by a parabola. O(h^2); tolerance 1e-2.
- ``n_switches``: the number of control reversals against Feldbaum's bound n - 1 for an n-th
  order linear plant with real poles (n: heading, yaw rate and sway when present, and the
  rudder when it is a state; the bound arcs of the state constraint do not count as reversals).
- ``costates_11`` (Nomoto only): max |lambda - lambda_(11)| / max |lambda| with (C1, C2) fitted
  by least squares to the multipliers of (psi_e, r), (11) evaluated by the generated
  ``toc.costates`` (the rudder state and its constraint do not enter (10)). Fourth-order
  costates; tolerance 1e-5.

On a rate-limited model with arcs on which the rudder is held at a bound (the state constraint
S = s delta - delta_max <= 0 active, s = +-1; first order: dS/dt = s delta_dot holds the
control), the maximum principle with the constraint adjoined directly (H + eta S, eta >= 0)
has, on the arc, delta_dot = 0 minimising H, so the costate of delta vanishes there, and
0 = d lambda_delta/dt = -lambda . df/d delta - s eta: the multiplier density is
eta = -s lambda . df/d delta (the switching function of the ideal rudder, (12), must call for
more rudder than the bound allows). The NLP (see :mod:`sptoc.verify.phases`) pins delta at the
arc's first node and lets the costate of delta run free along the arc; its multiplier of the pin,
nu, is the constraint's multiplier lumped over the arc, s nu = integral of eta dt:

- ``state_constraint_sign``: fraction of the inner nodes of the bound arcs with eta > 0. Must
  be 1. (At the arc's ends eta may vanish: where the counted phase of the adjusting time ends
  on a bound arc the band takes over, lambda_r = 0 there.)
- ``state_constraint_multiplier``: max over the bound arcs of |s nu - integral of eta dt| over
  max |sigma| (Simpson's rule on the arc's nodes); fails also when s nu <= 0 on any arc. With
  lambda_delta' = -lambda.df/ddelta along the arc and the pin's jump nu at its start,
  s nu - integral of eta dt = s (lambda_delta(entry-) - lambda_delta(exit)): the switching
  function at the arc's two junctions, each within :data:`SWITCH_TOL` max |sigma| by
  ``switching_function_at_switches``; tolerance 2 :data:`SWITCH_TOL`. The check ties the NLP's
  multiplier of the state constraint to the density computed from the costates. An arc that
  ends the counted phase of the adjusting time has no exit junction (the band takes over, the
  costate of delta need not vanish there): only its sign is checked.
On a lagged model (:func:`sptoc.verify.model.lagged`: the control the command delta_c, the
rudder following it, T_s delta_dot = delta_c - delta) sigma = lambda . df/du is the switching
function lambda_delta / T_s (the control's offset from the rudder, on a rate-limited lag, has
the same derivative). The minimum of H over the feasible interval [max(-delta_max, delta -
R T_s), min(delta_max, delta + R T_s)] is its end of side -sign(sigma); where the command sits
at an end, the multiplier of the active bound (the command bound on a command arc, the mixed
constraint |delta_c - delta| <= R T_s on a ramp) is -side sigma, which must be positive; sigma
vanishes where the command changes sides (``switching_function_at_switches``), not at a ramp's
junction with the command arc of its side. The state-constraint checks above do not apply (the
rudder reaches delta_max only asymptotically):

- ``command_side``: fraction of the arcs' intervals away from the switches with -side sigma > 0.
  Must be 1.
- ``command_at_bound``: max over the arcs' nodes of |delta_c - the end of the feasible interval
  of its side| / delta_max (generated ``servo_command_bounds``): the command is where the arc
  says (a ramp's command delta +- R T_s never beyond +-delta_max, a command arc within R T_s of
  the rudder). Tolerance 1e-7 (IPOPT relaxes bounds by 1e-8 relative).
- ``mixed_constraint_sign`` (with a rate limit): the same sign on the ramps, where the mixed
  constraint is the active one. Must be 1.
- ``mixed_constraint_multiplier`` (with a rate limit and free intervals: the band phases, interior
  arcs): complementarity of the NLP's multipliers of the mixed constraint on the free
  intervals (:func:`mixed_constraint_multipliers`). Tolerance :data:`MIXED_TOL`.

- ``integration``: max over states of |x(RK4 at 10x the substeps) - x| / scale at the end of
  the counted phases: the transcription's integration error on the solution's own rudder over
  the time that is the cost (:func:`integration_error`). Tolerance 1e-6.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from sptoc.ops import NUMPY
from sptoc.verify.model import HeadingModel
from sptoc.verify.phases import Trajectory

#: Tolerance of ``switching_function_at_switches`` (|sigma| at a switch over max |sigma|).
SWITCH_TOL = 1e-4


@dataclass(frozen=True)
class Check:
    value: float
    tolerance: float
    ok: bool
    note: str = ""

    def as_json(self) -> dict:
        return {
            "value": float(self.value),
            "tolerance": float(self.tolerance),
            "ok": bool(self.ok),
            "note": self.note,
        }


def _at_most(value: float, tolerance: float, note: str) -> Check:
    return Check(float(value), float(tolerance), bool(value <= tolerance), note)


class Evaluated:
    """Hamiltonian, switching function and friends of a trajectory, per interval."""

    def __init__(self, model: HeadingModel, traj: Trajectory):
        self.model, self.traj = model, traj
        x, d, lam = ca.SX.sym("x", model.nx), ca.SX.sym("d"), ca.SX.sym("lam", model.nx)
        f = model.f(x, d)
        n = len(traj.u)
        self.H_of = ca.Function("H", [x, d, lam], [ca.dot(lam, f)])
        df_dd = ca.substitute(ca.jacobian(f, d), d, 0)
        sigma = ca.Function("sigma", [x, lam], [ca.dot(lam, df_dd)])
        if model.rudder_rate is not None and model.servo_lag is None:
            df_dr = ca.jacobian(f, x)[:, model.rudder]
            s = ca.sign(x[model.rudder])
            self.eta_of = ca.Function("eta", [x, d, lam], [-s * ca.dot(lam, df_dr)])
        counted = np.array([traj.phases[p].counted for p in traj.phase_of], dtype=float)
        right = traj.x[:, 1:]
        self.lam_f = np.asarray(self.H_of.map(n)(right, traj.u, traj.lam)).ravel()
        self.commanded = model.commanded(traj.phases, traj.phase_of)
        if self.commanded.any():  # the command arcs of a lagged, rate-limited model
            k = np.flatnonzero(self.commanded)
            H_cmd = ca.Function("H", [x, d, lam], [ca.dot(lam, model.f_command(x, d))])
            self.lam_f[k] = np.asarray(
                H_cmd.map(k.size)(right[:, k], traj.u[k], traj.lam[:, k])
            ).ravel()
        self.H = counted + self.lam_f
        self.sigma = np.asarray(sigma.map(n)(right, traj.lam)).ravel()
        self.counted = counted.astype(bool)
        dm = model.u_max
        self.fixed = np.array([traj.phases[p].control is not None for p in traj.phase_of])
        self.hold = np.array([traj.phases[p].hold is not None for p in traj.phase_of])
        self.bang = self.fixed & ~self.hold
        self.saturated = np.abs(traj.u) >= (1 - 1e-6) * dm
        # an interval next to a change of rudder (a switch, an arc junction) is "near a switch"
        change = np.flatnonzero(np.abs(np.diff(traj.u)) > 1e-3 * dm)
        near = np.zeros(n, dtype=bool)
        for k in change:
            near[max(k - 1, 0) : k + 3] = True
        self.away = ~near

    def switch_nodes(self) -> list[int]:
        """Right-node indices (interval index) of the sharp switches: between intervals of
        different fixed controls (bang to opposite bang; bang to bound arc and back)."""
        u = self.traj.u
        if self.model.servo_lag is not None:  # a lag: where the command changes sides
            u = np.sign(u)
        return [
            i for i in range(len(u) - 1) if self.fixed[i] and self.fixed[i + 1] and u[i] != u[i + 1]
        ]

    def argmin_H(self, mids_x: np.ndarray, mids_lam: np.ndarray, grid: int = 801) -> np.ndarray:
        """argmin over [-u_max, u_max] of lambda . f at each column (grid + parabola)."""
        dm = self.model.u_max
        ds = np.linspace(-dm, dm, grid)
        out = []
        for xk, lk in zip(mids_x.T, mids_lam.T, strict=True):
            vals = np.asarray(
                self.H_of.map(grid)(
                    np.repeat(xk[:, None], grid, 1), ds, np.repeat(lk[:, None], grid, 1)
                )
            ).ravel()
            j = int(np.argmin(vals))
            if 0 < j < grid - 1:
                a, b, c = vals[j - 1], vals[j], vals[j + 1]
                den = a - 2 * b + c
                shift = 0.5 * (a - c) / den if den > 0 else 0.0
                out.append(ds[j] + shift * (ds[1] - ds[0]))
            else:
                out.append(ds[j])
        return np.array(out)


def certify(model: HeadingModel, traj: Trajectory) -> dict[str, Check]:
    """The checks of the module docstring for one solved (refined) trajectory."""
    ev = Evaluated(model, traj)
    checks: dict[str, Check] = {}
    c = ev.counted
    w = traj.h * c
    mean_H = float(np.sum(ev.H * w) / np.sum(w))
    checks["hamiltonian_zero"] = _at_most(
        abs(mean_H), 1e-6, "|mean H| on the counted phases (H = 1 + lambda.f)"
    )
    sel = c & ev.away
    tf = float(np.sum(traj.durations))
    h = float(np.max(traj.h[c]))
    scale = max(1.0, float(np.max(np.abs(ev.lam_f[c]))))
    checks["hamiltonian_constant"] = _at_most(
        float(np.max(np.abs(ev.H[sel] - mean_H))),
        100.0 * (h / tf) ** 2 * scale,
        "max |H - mean H| away from the switches; tolerance 100 (h/t_f)^2 max(1, |lambda.f|)",
    )
    bang = sel & ev.bang & ev.saturated
    agree = np.sign(traj.u[bang]) == -np.sign(ev.sigma[bang])
    frac = float(np.mean(agree)) if agree.size else 1.0
    checks["switching_sign"] = Check(
        frac,
        0.0,
        frac >= 1.0,
        "fraction of bang intervals with sign(delta) = -sign(lambda.df/ddelta) (12)",
    )
    sw = ev.switch_nodes()
    if sw:
        # sigma vanishes on a rate-limited rudder's holds, not on a lag's command arcs
        on = c if model.servo_lag is not None else c & ~ev.hold
        smax = float(np.max(np.abs(ev.sigma[on])))
        checks["switching_function_at_switches"] = _at_most(
            float(np.max(np.abs(ev.sigma[sw]))) / smax,
            SWITCH_TOL,
            "|sigma| at the sharp switches / max |sigma|",
        )
    interior = np.flatnonzero(~ev.fixed & c)[1:]
    if interior.size:
        x_mid = np.array(
            [
                np.asarray(model.rk4(4)(traj.x[:, i], traj.u[i], traj.h[i] / 2)).ravel()
                for i in interior
            ]
        ).T
        lam_mid = (traj.lam[:, interior - 1] + traj.lam[:, interior]) / 2
        best = ev.argmin_H(x_mid, lam_mid)
        checks["minimum_principle"] = _at_most(
            float(np.max(np.abs(traj.u[interior] - best))) / model.u_max,
            1e-2,
            "max |u - argmin H| / u_max on the interior arcs (interval midpoints)",
        )
    if ev.hold.any() and model.servo_lag is None:
        checks.update(state_constraint(ev))
    if model.servo_lag is not None:
        checks.update(command_side(ev))
    order = len(model.rest) + 1
    n_sw = n_switches(traj, model.u_max)
    checks["n_switches"] = Check(
        float(n_sw),
        float(order - 1),
        n_sw <= order - 1,
        f"rudder reversals; Feldbaum's bound n - 1 for n = {order} (real poles)",
    )
    if model.plant == "nomoto":
        checks["costates_11"] = _at_most(
            costate_fit(model, traj)[2], 1e-5, "max |lambda - (11) fitted| / max |lambda|"
        )
    checks["integration"] = _at_most(
        integration_error(model, traj),
        1e-6,
        "state at the end of the counted phases, RK4 at 10x the substeps vs the transcription, "
        "/ state scale",
    )
    return checks


def integration_error(model: HeadingModel, traj: Trajectory) -> float:
    """The ``integration`` check: the solution's own rudder over the counted phases (those whose
    durations are the cost t_f), replayed from x0 by RK4 at 10x the substeps, against the
    transcription's node where they end; max over the states of the error over the state scale.

    The band phases of the adjusting problem (fixed length, kept inside the band, after t_f) are
    left out: their integration does not enter t_f, and an open-loop replay through them grows
    the NLP's 1e-9 defects like e^(t/|T|) on a course-unstable vehicle (the REMUS 100's sway-yaw
    pole at +1.0 1/s over a 50 s hold), which measures the vehicle, not the transcription.
    """
    counted = np.array([traj.phases[p].counted for p in traj.phase_of])
    end = int(np.flatnonzero(counted)[-1]) + 1  # replayed: every interval up to the last counted
    sub = 10 * max(traj.phases[p].substeps for p in set(traj.phase_of[:end]))
    command = model.commanded(traj.phases, traj.phase_of)[:end]
    fine = model.simulate(traj.u[:end], traj.h[:end], substeps=sub, command=command)[:, -1]
    xs = np.maximum(np.max(np.abs(traj.x), axis=1), 1e-3)
    return float(np.max(np.abs(fine - traj.x[:, end]) / xs))


def hold_entry_densities(model: HeadingModel, traj: Trajectory) -> list[float]:
    """The multiplier density eta = -s lambda . df/ddelta of the state constraint at the first
    node of each bound arc of a rate-limited (unlagged) model's counted phases, in order: the
    cost of the rudder area lost at the arc's entry, per unit area (the maximum principle's
    sensitivity; ``sptoc.verify.optimum.lag_convergence`` prices the lag's lost area with it)."""
    ev = Evaluated(model, traj)
    n = len(traj.u)
    lam_nodes = np.hstack([traj.lam[:, :1], traj.lam])
    eta = np.asarray(ev.eta_of.map(n + 1)(traj.x, np.append(traj.u, 0.0), lam_nodes)).ravel()
    first = np.concatenate([[0], np.cumsum([ph.intervals for ph in traj.phases])])
    return [
        float(eta[first[p]])
        for p, ph in enumerate(traj.phases)
        if ph.hold is not None and ph.counted
    ]


def state_constraint(ev: Evaluated) -> dict[str, Check]:
    """The two checks of the bound arcs (module docstring)."""
    from scipy.integrate import simpson

    traj, model = ev.traj, ev.model
    n = len(traj.u)
    lam_nodes = np.hstack([traj.lam[:, :1], traj.lam])  # lambda at every node (x part continuous)
    eta = np.asarray(ev.eta_of.map(n + 1)(traj.x, np.append(traj.u, 0.0), lam_nodes)).ravel()
    smax = float(np.max(np.abs(ev.sigma[ev.counted & ~ev.hold])))
    right, mismatch, signs = [], [], []
    first = np.concatenate([[0], np.cumsum([ph.intervals for ph in traj.phases])])
    for p, ph in enumerate(traj.phases):
        if ph.hold is None:
            continue
        nodes = np.arange(first[p], first[p + 1] + 1)
        right.append(eta[nodes[1:-1]] > 0.0)
        integral = float(simpson(eta[nodes], dx=traj.durations[p] / ph.intervals))
        lumped = float(np.sign(ph.hold) * traj.nu[model.rudder, first[p]])
        signs.append(lumped > 0.0)
        after = traj.phases[p + 1] if p + 1 < len(traj.phases) else None
        if after is not None and after.counted and after.control is not None:
            mismatch.append(abs(lumped - integral) / smax)  # an exit junction to a ramp
    frac = float(np.mean(np.concatenate(right)))
    worst = float(max(mismatch, default=0.0))
    return {
        "state_constraint_sign": Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the inner nodes of the delta = +-delta_max arcs with the multiplier "
            "density eta = -sign(delta) lambda.df/ddelta > 0",
        ),
        "state_constraint_multiplier": Check(
            worst,
            2 * SWITCH_TOL,
            bool(all(signs) and worst <= 2 * SWITCH_TOL),
            "max over the bound arcs of |s nu - integral eta dt| / max |sigma| (nu: the NLP "
            "multiplier of the pin delta = s delta_max, s nu > 0 required)",
        ),
    }


def command_side(ev: Evaluated) -> dict[str, Check]:
    """The checks of a lagged model's arcs (module docstring): ``command_side``,
    ``command_at_bound`` and, with a rate limit, ``mixed_constraint_sign``."""
    from sptoc.laws.rudder_rate import servo_command_bounds

    traj, model = ev.traj, ev.model
    rate = np.inf if model.rudder_rate is None else model.rudder_rate
    fixed = ev.counted & ev.fixed
    side = np.sign(traj.u)  # the end of the feasible interval the arc's command sits at
    mu = -side * ev.sigma  # the multiplier (density) of the bound the command sits at
    sel = fixed & ev.away
    frac = float(np.mean(mu[sel] > 0.0)) if sel.any() else 1.0
    out = {
        "command_side": Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the arcs' intervals (away from the switches) on which the command sits "
            "at the end of its feasible interval that minimises H: side = -sign(lambda_delta / "
            "T_s), the multiplier of the active bound -side lambda_delta / T_s > 0",
        )
    }
    worst = 0.0
    k = np.flatnonzero(fixed)
    for nodes in (k, k + 1):  # both ends of each interval
        d = traj.x[model.rudder, nodes]
        lo, hi = servo_command_bounds(NUMPY, d, model.servo_lag, model.delta_max, rate)
        if model.rudder_rate is None:
            command = traj.u[k]
        else:
            command = np.where(ev.commanded[k], traj.u[k], d + traj.u[k])
        end = np.where(side[k] > 0, hi, lo)
        worst = max(worst, float(np.max(np.abs(command - end), initial=0.0)) / model.delta_max)
    out["command_at_bound"] = _at_most(
        worst,
        1e-7,
        "max |delta_c - end of [max(-delta_max, delta - R T_s), min(delta_max, delta + R T_s)]| "
        "/ delta_max at the nodes of the arcs (IPOPT's bound relaxation 1e-8 relative)",
    )
    if model.rudder_rate is not None:
        ramp = sel & ~ev.hold
        frac = float(np.mean(mu[ramp] > 0.0)) if ramp.any() else 1.0
        out["mixed_constraint_sign"] = Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the ramps' intervals (the rate bound |delta_c - delta| <= R T_s "
            "active) with its multiplier -side lambda_delta / T_s > 0",
        )
        out.update(mixed_constraint_multipliers(ev))
    return out


#: tolerance of ``mixed_constraint_multiplier``: IPOPT stops with each complementarity product
#: below its tol (1e-8, :data:`sptoc.verify.phases.TOL_FREE`, times max(1, mean |multiplier| /
#: 100); a product is the same in the rows' scaling and in the model's), here with 100x margin
MIXED_TOL = 1e-6


def mixed_constraint_multipliers(ev: Evaluated) -> dict[str, Check]:
    """``mixed_constraint_multiplier`` of a lagged, rate-limited model with free intervals: the
    NLP's multipliers mu of the mixed constraint -1 <= (delta + w) / delta_max <= 1 at each free
    interval's right node (:attr:`sptoc.verify.phases.Trajectory.mu`, > 0 on the upper bound)
    obey complementarity: the multiplier times the slack to the bound its sign names, |mu|
    delta_max (1 - sign(mu) (delta + w) / delta_max), vanishes (a multiplier on the wrong side,
    or away from the bound, is a violation). The value is the largest product; tolerance
    :data:`MIXED_TOL`. Empty when the model has no free intervals. (A threshold on the command
    alone does not tell active from inactive: where the command approaches -delta_max within a
    few 1e-6 relative the multiplier is already ~1e-3: WL-3 30 deg, 3 V, 30 deg/s, T_s 0.05 s,
    adjusting.)"""
    traj, model = ev.traj, ev.model
    k = np.flatnonzero(~ev.fixed)
    if not k.size:
        return {}
    command = (traj.x[model.rudder, k + 1] + traj.u[k]) / model.delta_max
    product = np.abs(traj.mu) * model.delta_max * (1.0 - np.sign(traj.mu) * command)
    return {
        "mixed_constraint_multiplier": _at_most(
            float(np.max(product)),
            MIXED_TOL,
            "free intervals: complementarity of the mixed constraint |delta_c| <= delta_max, "
            "max |mu| delta_max (1 - sign(mu) delta_c / delta_max)",
        )
    }


def n_switches(traj: Trajectory, u_max: float) -> int:
    """Control reversals on the counted phases: sign changes between saturated intervals."""
    counted = np.array([traj.phases[p].counted for p in traj.phase_of])
    u = traj.u[counted]
    s = np.sign(u[np.abs(u) >= 0.5 * u_max])
    return int(np.sum(s[1:] != s[:-1]))


def costate_fit(model: HeadingModel, traj: Trajectory) -> tuple[float, float, float]:
    """(C1, C2, relative residual) of (11) fitted to the multipliers (Nomoto, x = (psi_e, r)),
    on the counted phases (on the band phase of the adjusting problem the path constraint acts).

    (11) is linear in (C1, C2), so its basis is the generated ``costates`` at (1, 0) and (0, 1).
    """
    from sptoc.laws.toc import costates

    _, T = model.nomoto_KT
    counted = np.array([traj.phases[p].counted for p in traj.phase_of])
    t, lam = traj.t[1:][counted], traj.lam[:2, counted]
    b1 = np.array([np.broadcast_to(c, t.shape) for c in costates(NUMPY, t, 1.0, 0.0, T)])
    b2 = np.array([np.broadcast_to(c, t.shape) for c in costates(NUMPY, t, 0.0, 1.0, T)])
    A = np.column_stack([b1.ravel(), b2.ravel()])
    norms = np.linalg.norm(A, axis=0)  # e^(t/T) spans many decades on a long manoeuvre
    coef, *_ = np.linalg.lstsq(A / norms, lam.ravel(), rcond=None)
    C1, C2 = coef / norms
    fit = (A @ np.array([C1, C2])).reshape(2, -1)
    resid = float(np.max(np.abs(fit - lam)) / np.max(np.abs(lam)))
    return float(C1), float(C2), resid
