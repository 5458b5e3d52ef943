"""SYTOC: near-time-optimal heading control on the sway-yaw model (3) (beyond the paper).

Why it is closer to the optimum than SPTOC. The minimum 2 % adjusting time of the WL-3 is a
bang-bang manoeuvre of model (3) itself: full rudder, one reversal, full braking that ends
inside the band. SPTOC approximates it on the yaw-only model (38) (K0, T0), softened by a slab
and a fuzzy blend normalised by the step and a fixed r_max. SYTOC takes every part from (3):

- its braking curve D(u, v, r) is the heading change of model (3) under full reverse rudder
  until r = 0 (the sway moving along), which on the first-order model is the paper's
  switching curve (15); the measured surge speed enters through the similarity of (3);
- it aims the braking at the band, as the optimum does: at an overshoot
  c = clip(D - b, 0, gamma min(AIM_FRACTION b, AIM_MAX)) inside the 2 % band b of the step (35),
  and it reverses before the band entry when the braking fits inside the band; gamma <= 1 shrinks
  the aim towards the target as far as the observer has seen a model error in the manoeuvre
  (a wrong b~ or T~ predicts the braking wrong, so the band's far edge is no longer a safe aim);
- it brakes with the fraction D/(e + c) of delta_max, recomputed every sample, so a braking
  stronger than the model's is eased off instead of stopping short;
- after the braking, the yaw channel of (3) is inverted: a critically damped heading loop with
  the observer's disturbance estimate compensated (on the first-order model: MC-ADRC's PD).

It uses what SPTOC uses: the heading, the yaw rate (its heading difference or the gyro, as
``Readings.rate_measurement`` says), the surge speed and the vehicle's coefficients; the sway is
estimated by the model. Every equation is a generated law of :mod:`sptoc.laws.sytoc` (derived in
``derivations/sytoc.py``); this module composes them and holds the phase of the manoeuvre.

Design numbers (not tuned per case; every rate is a constant times u/l by the similarity):
:data:`OBSERVER_RATE`, :data:`TERMINAL_RATE`, :data:`END_RATE`, :data:`AIM_FRACTION`,
:data:`AIM_MAX_DEG`, :data:`AIM_MISMATCH`, :data:`REVERSAL_EPS`, :data:`MISMATCH_WEIGHT`,
:data:`BRAKING_STEPS`.

The controller's model error of a perturbed design (b~ = b_scale b0, T~ = T_scale T0) is
applied to (3) as theta_b = b_scale on the rudder gains and theta_h = 1/T_scale on the rest
(exactly b~ and T~ on the first-order model); the scales are read off the design's K0, T0
against the vehicle's (38). It computes in SI whatever ``Readings.controller_units`` says (no
parameter is an angle without a unit), and schedules on the measured speed whether or not
``Design.self_tuning`` is set (the similarity of (3) is part of its model).

State: ``(psi_prev, v_hat, r_hat, d_hat, phase, c, d_peak, psi_d_prev)`` (d_peak: the largest
|d^| since the setpoint change); phase ACCEL (full rudder), BRAKE (braking fraction) or HOLD
(terminal law; also before the first step). A new setpoint (psi_d changes) starts ACCEL.
"""

from __future__ import annotations

from typing import NamedTuple

from sptoc.binding import bind
from sptoc.controllers.base import Controller, Design
from sptoc.errors import InputError
from sptoc.integrator import rk4
from sptoc.laws import scaling
from sptoc.laws import sytoc as laws
from sptoc.metrics import BAND
from sptoc.plants import nominal_nomoto
from sptoc.units import rad, wrap

#: ESO bandwidth omega_o = OBSERVER_RATE u/l (8.2 rad/s at 2 kn on the WL-3), at most
#: SAMPLED_RATE/Ts (a coarse sample time: omega_o Ts <= 0.5, inside Euler's limit of 2).
OBSERVER_RATE = 20.0
SAMPLED_RATE = 0.5
#: terminal loop omega_r = TERMINAL_RATE u/l (double pole at -omega_r/2: 1.6 rad/s at 2 kn),
#: at most TERMINAL_RATE/OBSERVER_RATE of the (capped) omega_o.
TERMINAL_RATE = 8.0
#: the braking ends (HOLD) when the yaw rate towards the target is <= END_RATE u/l.
END_RATE = 2e-3
#: the aim inside the band: at most AIM_FRACTION of the band and AIM_MAX_DEG.
AIM_FRACTION = 0.8
AIM_MAX_DEG = 0.25
#: the aim shrinks with the largest |d^| of the manoeuvre, to the target itself when it reaches
#: AIM_MISMATCH of the rudder's yaw acceleration g_r delta_max (a model error the observer sees).
AIM_MISMATCH = 0.05
#: the reversal comes before the band entry, at (1 + REVERSAL_EPS) b, when the braking fits.
REVERSAL_EPS = 0.01
#: a_pen = MISMATCH_WEIGHT |d^|: the braking predicted as if the observed mismatch opposed it.
MISMATCH_WEIGHT = 0.5
#: RK4 steps of the braking integral (accuracy table in docs/derivations.md).
BRAKING_STEPS = 2

ACCEL, BRAKE, HOLD = 0.0, 1.0, 2.0


class Schedule(NamedTuple):
    """SYTOC's rates at a surge speed (rad/s): ESO bandwidth, terminal loop, end of braking."""

    omega_o: object
    omega_r: object
    r_end: object


class SYTOC(Controller):
    name = "sytoc"
    signal_names = ("r_hat", "v_hat", "d_hat", "phase", "braking_distance")
    state_names = ("psi_prev", "v_hat", "r_hat", "d_hat", "phase", "aim", "d_peak", "psi_d_prev")

    def __init__(self, design: Design):
        super().__init__(design)
        vehicle = design.vehicle
        if vehicle is None:
            raise InputError(
                "the sytoc controller needs the vehicle's coefficients (Design.vehicle)"
            )
        K0, T0 = nominal_nomoto(vehicle)
        T_scale = design.T0 / T0
        b_scale = (design.K0 / design.T0) / (K0 / T0)
        self.theta = (1.0 / T_scale, b_scale)
        self.model = bind(laws.model_parts, vehicle, "u", "v", "r", "theta_h", "theta_b")
        self.brake = bind(
            laws.braking_rates, vehicle, "u", "v", "r", "delta_max", "theta_h", "theta_b", "a_pen"
        )
        self.length = float(vehicle.coeffs["L"])
        self.dm = float(design.delta_max)
        self.ts = float(design.ts)
        self.aim = (BAND, AIM_FRACTION, rad(AIM_MAX_DEG), REVERSAL_EPS)
        self.rates = (OBSERVER_RATE, TERMINAL_RATE, END_RATE, MISMATCH_WEIGHT)
        self.gyro = design.readings.rate_measurement == "gyro"

    def initial_state(self, psi0: float) -> tuple[float, ...]:
        return (psi0, 0.0, 0.0, 0.0, HOLD, 0.0, 0.0, psi0)

    def braking_distance(self, ops, u, v, r, a_pen):
        """D: the braking integral of :func:`sptoc.laws.sytoc.braking_rates` from r (>= 0) to 0,
        by BRAKING_STEPS RK4 steps in r (state (psi, v, r), dr/dr = 1)."""
        th, tb = self.theta

        def f(ops, x, held):
            dpsi, dv = self.brake(ops, u, x[1], x[2], self.dm, th, tb, a_pen)
            return (dpsi, dv, 1.0)

        x = (0.0, v, r)
        h = -r * (1.0 / BRAKING_STEPS)
        for _ in range(BRAKING_STEPS):
            x = rk4(ops, f, x, None, h)
        return x[0]

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        psi_prev, v_h, r_h, d_h, phase, c_held, d_peak, psi_d_prev = state
        u, dm = u_meas, self.dm
        band, kappa, c_max, eps = self.aim
        k_d = self.rates[3]
        model = self.model(ops, u, v_h, r_h, *self.theta)

        new = ops.fabs(psi_d - psi_d_prev) > 0.0
        phase = ops.if_else(new, ACCEL, phase)
        d_peak = ops.fmax(ops.if_else(new, 0.0, d_peak), ops.fabs(d_h))  # since the setpoint
        psi_e = wrap(ops, psi_d - psi_meas)
        step = wrap(ops, psi_d - psi_s0)
        s = ops.sign(step)
        e, rho = s * psi_e, s * r_h
        D = self.braking_distance(ops, u, s * v_h, ops.fmax(rho, 0.0), k_d * ops.fabs(d_h))
        kept = laws.aim_confidence(ops, d_peak, model[3], dm, AIM_MISMATCH)
        b, c_new = laws.aim_offset(ops, D, ops.fabs(step), band, kappa, c_max * kept)
        c = ops.if_else(phase == BRAKE, c_held, c_new)
        due = laws.reversal_margin(ops, e, D, b, c, eps) <= 0.0
        phase = ops.if_else(ops.logic_and(phase == ACCEL, due), BRAKE, phase)
        phase = self.braking_ended(ops, phase, rho, u)

        alpha = laws.braking_fraction(ops, e, D, c)
        far = s * dm * ops.if_else(phase == ACCEL, 1.0, -alpha)
        delta = self.rudder(ops, phase, far, psi_e, r_h, d_h, model, u)
        nxt = self.observe(ops, state, model, delta, psi_meas, u, r_meas)
        return (*nxt, phase, c, d_peak, psi_d), delta, (r_h, v_h, d_h, phase, s * D)

    def braking_ended(self, ops, phase, rho, u):
        """HOLD once the yaw rate towards the target rho falls to END_RATE u/l while braking."""
        ended = rho <= self.schedule(ops, u).r_end
        return ops.if_else(ops.logic_and(phase == BRAKE, ended), HOLD, phase)

    def rudder(self, ops, phase, far, psi_e, r_h, d_h, model, u):
        """The far rudder, or the terminal law in HOLD, saturated."""
        omega_r = self.schedule(ops, u).omega_r
        hold = laws.terminal_rudder(ops, psi_e, r_h, d_h, model[1], model[3], omega_r)
        return scaling.sat(ops, ops.if_else(phase == HOLD, hold, far), self.dm)

    def schedule(self, ops, u) -> Schedule:
        """The rates at speed u: omega_o = OBSERVER_RATE u/l within SAMPLED_RATE/Ts, omega_r
        at TERMINAL_RATE/OBSERVER_RATE of that, and the end rate END_RATE u/l."""
        k_o, k_r, k_end = self.rates[:3]
        omega_o = laws.sampled_rate(
            ops, laws.speed_rate(ops, k_o, u, self.length), SAMPLED_RATE, self.ts
        )
        omega_r = laws.sampled_rate(
            ops, laws.speed_rate(ops, k_r, u, self.length), SAMPLED_RATE * k_r / k_o, self.ts
        )
        return Schedule(omega_o, omega_r, laws.speed_rate(ops, k_end, u, self.length))

    def observe(self, ops, state, model, delta, psi_meas, u, r_meas):
        """(psi_prev, v^, r^, d^) one sample later: the ESO (forward Euler at Ts) driven by
        the rudder commanded and the measured rate r~."""
        psi_prev, v_h, r_h, d_h = state[:4]
        r_tilde = r_meas if self.gyro else wrap(ops, psi_meas - psi_prev) * (1.0 / self.ts)
        omega_o = self.schedule(ops, u).omega_o
        dv, dr, dd = laws.eso_rates(ops, v_h, r_h, d_h, r_tilde, delta, *model, omega_o)
        ts = self.ts
        return (psi_meas, v_h + ts * dv, r_h + ts * dr, d_h + ts * dd)


__all__ = ["SYTOC"]
