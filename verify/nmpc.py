"""NMPC: the minimum-time OCP solved online, the peer of SYTOC (reference path only).

What an online optimiser buys and what it costs. At a setpoint change, and then every
:data:`RESOLVE` l/u seconds, the minimum 2 % adjusting-time problem of :mod:`sptoc.verify.ocp`
(phase 1 counted, then the band phase to rest; :func:`sptoc.verify.ocp.band_phases`, solved by
:func:`sptoc.verify.phases.solve`, N = :data:`INTERVALS`) is solved from the current state:

- the model is (3) itself (:func:`sptoc.verify.model.plant_model` on a
  :class:`sptoc.plants.WL3Plant`), with the thrust that holds the surge speed measured at the
  setpoint change (straight running), the band of the step (``HeadingModel.band_of``) and
  SYTOC's aim as the limit of the overshoot in the band (``HeadingModel.overshoot``: at most
  half the band and 0.05 deg past the target, where the open-loop plan would otherwise ride the
  far band edge and a sample's error would leave the band);
- the state is the measured heading and surge speed and SYTOC's estimates of the yaw rate and
  the sway (its ESO, driven by the rudder the NMPC applies);
- shrinking horizon: the counted phase is what is left of the manoeuvre; each solve is
  warm-started from the previous plan shifted by the time elapsed (the first from the bang-bang
  guess of :func:`sptoc.verify.ocp.solve_direct`), with the scaling of the first solve, so the
  re-solves reuse one NLP (``scaling`` of :func:`sptoc.verify.phases.solve`). A solve IPOPT does
  not finish keeps the previous plan (counted in ``failed_solves``).

Between solves the plan is held: the rudder is the plan's at the time since its solve. The
re-planning stops when less than one re-solve interval of the counted phase is left; the last
plan is followed through the band entry and its braking until the yaw rate towards the target
falls to SYTOC's end rate, and then SYTOC's terminal law holds the heading (dual mode). The
solves call IPOPT from Python, so the controller cannot be traced into the compiled loop
(``traceable = False``: :func:`sptoc.simulation.simulate` runs it on the reference path).

Signals: SYTOC's ``r_hat``, ``v_hat``, ``d_hat``, ``phase``, then ``t_a_plan`` (the counted
time left in the plan in force, s) and ``solve_s`` (the wall time of the solve made at that
sample, 0 without one): the computing time per solve and per step come from them.

The controller is registered by name as ``nmpc`` in :data:`sptoc.registry.PEERS` (loaded from
there on first use).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from sptoc.controllers.sytoc import ACCEL, AIM_FRACTION, AIM_MAX_DEG, BRAKE, HOLD, SYTOC
from sptoc.errors import InputError, SolverFailed
from sptoc.metrics import BAND
from sptoc.plants import WL3Plant, nominal_nomoto
from sptoc.units import rad, wrap
from sptoc.verify.model import HeadingModel, plant_model
from sptoc.verify.ocp import DIRECT_TOL, band_phases, solve_direct
from sptoc.verify.phases import Guess, Trajectory, solve

#: intervals of the counted phase (the band phase has its share, see sptoc.verify.ocp.SETTLE)
INTERVALS = 40
#: re-solve every RESOLVE l/u seconds (0.25 s at 2 kn on the WL-3): the similarity of (3)
RESOLVE = 0.1


@dataclass(frozen=True)
class Plan:
    """A solved plan: the OCP model it was solved on, its trajectory, the time of its solve."""

    model: HeadingModel
    traj: Trajectory
    t0: float
    #: the NLP's scaling (state scales, duration references), fixed from the first plan on so
    #: that every re-solve of the manoeuvre reuses one NLP
    scaling: tuple[np.ndarray, np.ndarray]

    @property
    def t_a(self) -> float:
        """The end of its counted phase (the planned band entry), s from its solve."""
        return float(self.traj.durations[0])

    def rudder(self, t: float) -> float:
        return float(self.traj.u_at(np.array([t - self.t0]))[0])


class NMPC(SYTOC):
    name = "nmpc"
    traceable = False
    signal_names = ("r_hat", "v_hat", "d_hat", "phase", "t_a_plan", "solve_s")
    state_names = (*SYTOC.state_names, "plan")

    def __init__(self, design):
        super().__init__(design)
        if self.theta != (1.0, 1.0):
            raise InputError(
                "the nmpc controller optimises on the vehicle's model (3) as it is: "
                "a perturbed b~ or T~ is not supported (use b_scale = T_scale = 1)"
            )
        self.vehicle = design.vehicle
        self.failed_solves = 0

    def initial_state(self, psi0: float) -> tuple:
        return (*super().initial_state(psi0), None)

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        if getattr(ops, "name", "") != "float":
            raise InputError("the nmpc controller runs on floats only (the reference path)")
        *sy, phase, _, _, psi_d_prev, plan = state
        v_h, r_h, d_h = sy[1:4]
        u = u_meas
        model = self.model(ops, u, v_h, r_h, *self.theta)
        step = wrap(ops, psi_d - psi_s0)
        psi_e = wrap(ops, psi_d - psi_meas)
        x_now = np.array([psi_meas, u, v_h, r_h])
        solve_s = 0.0
        if psi_d != psi_d_prev:
            plan, solve_s = self.first_plan(psi_meas, u, v_h, r_h, step, t)
            phase = ACCEL if plan is not None else HOLD
        elif phase == ACCEL:
            left = plan.t_a - (t - plan.t0)
            if left > self.resolve_s(u) and t - plan.t0 >= self.resolve_s(u):
                plan, solve_s = self.replan(plan, x_now, t)
        if phase == ACCEL and t - plan.t0 >= plan.t_a:
            ended = self.braking_ended(ops, BRAKE, ops.sign(step) * r_h, u) == HOLD
            phase = HOLD if ended else ACCEL
        far = plan.rudder(t) if phase == ACCEL else 0.0
        delta = self.rudder(ops, phase, far, psi_e, r_h, d_h, model, u)
        nxt = self.observe(ops, sy, model, delta, psi_meas, u, r_meas)
        t_left = 0.0 if plan is None else max(0.0, plan.t_a - (t - plan.t0))
        return (*nxt, phase, 0.0, 0.0, psi_d, plan), delta, (r_h, v_h, d_h, phase, t_left, solve_s)

    def resolve_s(self, u: float) -> float:
        return RESOLVE * self.length / u

    def first_plan(self, psi, u, v, r, step, t) -> tuple[Plan | None, float]:
        """The plan at a setpoint change: the OCP on (3) at the measured speed, solved from
        the bang-bang guess."""
        start = time.perf_counter()
        plant = WL3Plant.from_vehicle(self.vehicle, 0.0, self.design.readings, u)
        x0 = np.array(plant.initial_state(psi), dtype=float)
        x0[3:] = (u, v, r)
        model = plant_model(plant, float(step), nominal_nomoto(self.vehicle, u), x0=x0)
        band = BAND * abs(float(step))
        model = replace(
            model, band_of=float(step), overshoot=min(AIM_FRACTION * band, rad(AIM_MAX_DEG))
        )
        try:
            traj = solve_direct(model, INTERVALS, "adjusting")
        except SolverFailed:
            self.failed_solves += 1
            return None, time.perf_counter() - start
        scale = np.maximum(np.max(np.abs(traj.x), axis=1), 1e-3)
        t_ref = np.maximum(traj.durations, 1e-3 * float(np.sum(traj.durations)))
        return Plan(model, traj, t, (scale, t_ref)), time.perf_counter() - start

    def replan(self, plan: Plan, x_now: np.ndarray, t: float) -> tuple[Plan, float]:
        """The shrinking-horizon re-solve from ``x_now`` (psi, u, v, r), warm-started from
        ``plan`` shifted by the time since its solve; the old plan if IPOPT fails."""
        start = time.perf_counter()
        dt, prev = t - plan.t0, plan.traj
        model = replace(plan.model, x0=x_now)
        phases, durations, nodes = band_phases(
            model, INTERVALS, "adjusting", prev.durations[0] - dt
        )
        ahead = np.clip(nodes + dt, 0.0, prev.t[-1])
        x = prev.x_at(ahead)
        x[:, 0] = x_now
        mid = np.clip((nodes[:-1] + nodes[1:]) / 2 + dt, 0.0, prev.t[-1])
        guess = Guess(np.array(durations), x, prev.u_at(mid))
        try:
            traj = solve(
                model, phases, guess, hit_target=False, tol=DIRECT_TOL, scaling=plan.scaling
            )
        except SolverFailed:
            self.failed_solves += 1
            return plan, time.perf_counter() - start
        return Plan(model, traj, t, plan.scaling), time.perf_counter() - start


__all__ = ["INTERVALS", "NMPC", "Plan", "RESOLVE"]
