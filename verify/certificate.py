"""The Pontryagin certificate of a solved minimum-time problem.

With H = c + lambda . f(x, u) (c = 1 on the counted phases: min t_f is min integral of 1)
the maximum principle for the free-final-time, autonomous problem says: the costate obeys
lambda' = -dH/dx, the control minimises H over [-u_max, u_max] at every instant, and H
is constant and equal to zero. The costates are the NLP multipliers (see
:mod:`sptoc.verify.phases`). The control u is the rudder model's (the rudder, its rate, or a
lag's command); the switching function is sigma = lambda . df/du (with the rudder a state, the
costate of delta, over T_s on a lag).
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
- ``switching_function_at_switches``: |sigma| at each sharp switch (where the rudder's
  ``switch_signal`` changes between fixed arcs) over max |sigma| on the rudder's
  ``switching_scope`` (away from the holds of a rate-limited rudder, where sigma vanishes):
  sigma vanishes where the control switches (the rudder reverses; with a rate-limited rudder
  also where it reaches or leaves +-delta_max, H being continuous there).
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

- the rudder model's own checks (its ``checks``, :mod:`sptoc.verify.rudders`): the state
  constraint's multiplier on the holds of a rate-limited rudder (``state_constraint_sign``,
  ``state_constraint_multiplier``), the command's side on a lag's arcs (``command_side``,
  ``command_at_bound``, ``mixed_constraint_sign`` and ``mixed_constraint_multiplier`` with a
  rate limit).
- ``integration``: max over states of |x(RK4 at 10x the substeps) - x| / scale at the end of
  the counted phases: the transcription's integration error on the solution's own rudder over
  the time that is the cost (:func:`integration_error`). Tolerance 1e-6.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from sptoc.ops import NUMPY

if TYPE_CHECKING:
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


def at_most(value: float, tolerance: float, note: str) -> Check:
    """The check value <= tolerance."""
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
        counted = np.array([traj.phases[p].counted for p in traj.phase_of], dtype=float)
        right = traj.x[:, 1:]
        self.lam_f = np.asarray(self.H_of.map(n)(right, traj.u, traj.lam)).ravel()
        self.commanded = model.commanded(traj.phases, traj.phase_of)
        if self.commanded.any():  # the command arcs of a lagged, rate-limited model
            k = np.flatnonzero(self.commanded)
            H_cmd = ca.Function("H", [x, d, lam], [ca.dot(lam, model.steering.f_command(x, d))])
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
        u = self.model.steering.switch_signal(self.traj.u)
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
    checks["hamiltonian_zero"] = at_most(
        abs(mean_H), 1e-6, "|mean H| on the counted phases (H = 1 + lambda.f)"
    )
    sel = c & ev.away
    tf = float(np.sum(traj.durations))
    h = float(np.max(traj.h[c]))
    scale = max(1.0, float(np.max(np.abs(ev.lam_f[c]))))
    checks["hamiltonian_constant"] = at_most(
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
        on = model.steering.switching_scope(ev)
        smax = float(np.max(np.abs(ev.sigma[on])))
        checks["switching_function_at_switches"] = at_most(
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
        checks["minimum_principle"] = at_most(
            float(np.max(np.abs(traj.u[interior] - best))) / model.u_max,
            1e-2,
            "max |u - argmin H| / u_max on the interior arcs (interval midpoints)",
        )
    checks.update(model.steering.checks(ev))
    order = len(model.rest) + 1
    n_sw = n_switches(traj, model.u_max)
    checks["n_switches"] = Check(
        float(n_sw),
        float(order - 1),
        n_sw <= order - 1,
        f"rudder reversals; Feldbaum's bound n - 1 for n = {order} (real poles)",
    )
    if model.plant == "nomoto":
        checks["costates_11"] = at_most(
            costate_fit(model, traj)[2], 1e-5, "max |lambda - (11) fitted| / max |lambda|"
        )
    checks["integration"] = at_most(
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
