"""RATETOC: SYTOC braking on the braking curve of the rudder it has (beyond the paper).

SYTOC (:mod:`sptoc.controllers.sytoc`) reverses the rudder at once; a rudder moving at most at R
takes (delta + delta_max)/R to reach the opposite bound, so SYTOC brakes late and overshoots. On
a design that knows the rudder (``Design.rudder_rate``, ``Design.servo_lag``) RATETOC:

- keeps an estimate delta^ of the rudder angle: the servo's rate law (generated
  ``servo_rate`` of :mod:`sptoc.laws.rudder_rate`) at the command, one Euler step per sample
  (exact without a lag, where the servo reaches the command within R Ts by the next sample);
  the observer (SYTOC's ESO on model (3)) is driven by delta^, not by the command;
- reverses on the braking curve of the rate-limited rudder on the Nomoto model (8) with K, T
  scheduled on the measured speed (6) (:meth:`RATETOC.braking_distance`, the generated laws of
  :mod:`sptoc.laws.ratetoc`, derived in ``derivations/ratetoc.py``): ramp down, hold at
  -delta_max, ramp back to amidships arriving with r = 0 (a triangle when the hold would be
  negative), aimed inside the band as SYTOC aims (``aim_offset``, ``reversal_margin``); where
  the curve is a trapezoid its distance is integrated on model (3) instead
  (:meth:`RATETOC.braking_distance_model`), the hold ending at the Nomoto ramp back's yaw rate;
- while braking, holds the rudder where it is (no further ramp) when the braking from now on
  would stop short of the aim (a braking stronger than the model's), so the rudder never moves
  back towards the target while braking;
- starts the ramp back to amidships when the ramp back from the present rudder, integrated on
  model (3) (:meth:`RATETOC.ramp_back_rate`), ends with r <= 0, and holds with SYTOC's terminal
  law once the rudder is amidships, its command kept in the servo's feasible interval
  (``servo_command_bounds``: the commands whose rate the servo reaches; without a lag
  delta^ +- R Ts).

On an instant rudder (``Design.rudder_rate`` None) it is SYTOC, sample for sample. The servo
lag is not in the curve (with a rate limit it costs O(T_s^2): ``lag_rate_order`` of
``derivations/rudder_rate.py``); it is in delta^.

State: SYTOC's, then ``delta_hat``; phase ACCEL, BRAKE, RETURN (the ramp back) or HOLD.
Design numbers: SYTOC's, :data:`NEWTON_STEPS`, :data:`RAMP_H`, :data:`RAMP_MIN`.
"""

from __future__ import annotations

import math

from sptoc.controllers.base import Design
from sptoc.controllers.sytoc import ACCEL, AIM_MISMATCH, BRAKE, BRAKING_STEPS, HOLD, SYTOC
from sptoc.integrator import rk4
from sptoc.laws import ratetoc as curve
from sptoc.laws import scaling
from sptoc.laws import sytoc as laws
from sptoc.laws.nomoto import nomoto_scaled
from sptoc.laws.rudder_rate import servo_command_bounds, servo_rate
from sptoc.units import wrap

#: Newton steps on the triangle's lowest rudder delta_1 (from -delta_max; clipped to the arc).
NEWTON_STEPS = 6
#: a ramp on model (3) is integrated by RK4 steps of at most RAMP_H seconds over the longest
#: ramp, 2 delta_max / R (at least RAMP_MIN steps): the WL-3's fastest pole at 5 V is -2.94 rad/s
#: (h lambda = 0.73, well inside RK4's stability interval 2.78); 4 steps of a 4.8 s ramp (10
#: deg/s) diverge there
RAMP_H = 0.25
RAMP_MIN = 4
#: the ramp back: the rudder moves back to amidships at R
RETURN = 3.0


class RATETOC(SYTOC):
    name = "ratetoc"
    signal_names = (*SYTOC.signal_names, "delta_hat")
    state_names = (*SYTOC.state_names, "delta_hat")

    def __init__(self, design: Design):
        super().__init__(design)
        self.instant = design.rudder_rate is None
        self.rate = 0.0 if self.instant else float(design.rudder_rate)
        self.servo_t = self.ts if design.servo_lag is None else float(design.servo_lag)
        self.nomoto = (float(design.K0), float(design.T0), float(design.u0))
        longest = 0.0 if self.instant else 2.0 * self.dm / self.rate
        self.ramp_steps = max(RAMP_MIN, math.ceil(longest / RAMP_H))

    def initial_state(self, psi0: float) -> tuple[float, ...]:
        return (*super().initial_state(psi0), 0.0)

    def braking_distance_rate(self, ops, rho, d, K, T):
        """D(rho, d): the heading the rate-limited braking from yaw rate rho >= 0 and rudder d
        (both in the step's direction) turns before it rests with the rudder amidships:
        the trapezoid when its hold X = e^(-h/T) <= 1, else the triangle whose lowest rudder
        delta_1 is Newton's root of its final yaw rate (``triangle_end``); and whether it is
        the trapezoid, and the triangle's delta_1."""
        R, dm = self.rate, self.dm
        X = curve.trapezoid_hold(ops, rho, d, K, T, R, dm)
        h = -T * ops.log(ops.fmax(X, 1e-300))
        trap = curve.trapezoid_distance(ops, rho, d, ops.fmax(h, 0.0), K, T, R, dm)
        top = ops.fmin(d, 0.0)
        d1 = -dm
        for _ in range(NEWTON_STEPS):
            r_end, slope, _ = curve.triangle_end(ops, rho, d, d1, K, T, R)
            d1 = ops.fmin(top, ops.fmax(-dm, d1 - r_end / ops.fmax(slope, 1e-12)))
        tri = curve.triangle_end(ops, rho, d, d1, K, T, R)[2]
        return ops.if_else(X <= 1.0, trap, tri), X <= 1.0, d1

    def ramp(self, ops, u, x, rate, duration):
        """(psi turned, v, r, delta) of model (3) (SYTOC's model,
        :func:`sptoc.laws.sytoc.model_parts`) after ``duration`` of the rudder rate ``rate``
        from x = (psi, v, r, delta): ``self.ramp_steps`` RK4 steps in time."""
        th, tb = self.theta

        def f(ops, y, held):
            a_v, a_r, g_v, g_r = self.model(ops, u, y[1], y[2], th, tb)
            return (y[2], a_v + g_v * y[3], a_r + g_r * y[3], rate)

        h = duration * (1.0 / self.ramp_steps)
        for _ in range(self.ramp_steps):
            x = rk4(ops, f, x, None, h)
        return x

    def ramp_back_rate(self, ops, u, v, r, delta, s):
        """The yaw rate of model (3) when the rudder, from delta (opposing the step of sign s),
        has ramped back to amidships at R (:meth:`ramp` over |delta|/R)."""
        return self.ramp(ops, u, (0.0, v, r, delta), s * self.rate, ops.fabs(delta) / self.rate)[2]

    def braking_distance_model(self, ops, u, v, r, d, K, T, trapezoid):
        """D on model (3), in the step's direction (v, r, d already times s): :meth:`ramp` down
        to -delta_max, the hold at -delta_max integrated in r (SYTOC's braking integral from r to
        the ramp back's yaw rate, which the Nomoto ramp back ``triangle_end`` gives: affine in
        the yaw rate; no hold unless ``trapezoid``), :meth:`ramp` back. Used where the Nomoto
        braking is a trapezoid."""
        R, dm = self.rate, self.dm
        th, tb = self.theta
        x = self.ramp(ops, u, (0.0, v, r, d), -R, (d + dm) / R)
        r0 = curve.triangle_end(ops, 0.0, -dm, -dm, K, T, R)[0]
        r1 = curve.triangle_end(ops, 1.0, -dm, -dm, K, T, R)[0]
        r_back = -r0 / (r1 - r0)

        def f(ops, y, held):
            dpsi, dv = self.brake(ops, u, y[1], y[2], dm, th, tb, 0.0)
            return (dpsi, dv, 1.0)

        y = (x[0], x[1], x[2])
        # no hold where the curve is a triangle (or the ramp down ends below the ramp back's
        # rate): the integral in r is then not evaluated across rdot = 0 (float overflow)
        hr = ops.if_else(trapezoid, ops.fmin(r_back - x[2], 0.0), 0.0) * (1.0 / BRAKING_STEPS)
        for _ in range(BRAKING_STEPS):
            y = rk4(ops, f, y, None, hr)
        return self.ramp(ops, u, (*y, -dm), R, dm / R)[0]

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        if self.instant:
            nxt, delta, sig = super().step(
                ops, state[:-1], t, psi_meas, u_meas, psi_d, psi_s0, r_meas
            )
            return (*nxt, delta), delta, (*sig, delta)
        psi_prev, v_h, r_h, d_h, phase, c_held, d_peak, psi_d_prev, dl_h = state
        u, dm, R = u_meas, self.dm, self.rate
        band, kappa, c_max, eps = self.aim
        model = self.model(ops, u, v_h, r_h, *self.theta)
        K, T = nomoto_scaled(ops, *self.nomoto, u)

        new = ops.fabs(psi_d - psi_d_prev) > 0.0
        phase = ops.if_else(new, ACCEL, phase)
        d_peak = ops.fmax(ops.if_else(new, 0.0, d_peak), ops.fabs(d_h))
        psi_e = wrap(ops, psi_d - psi_meas)
        step = wrap(ops, psi_d - psi_s0)
        s = ops.sign(step)
        e, rho, d = s * psi_e, s * r_h, s * dl_h
        _, trapezoid, d1 = self.braking_distance_rate(ops, ops.fmax(rho, 0.0), d, K, T)
        x = (0.0, s * v_h, ops.fmax(rho, 0.0), d)
        D_trap = self.braking_distance_model(ops, u, *x[1:], K, T, trapezoid)
        down = self.ramp(ops, u, x, -R, (d - d1) / R)
        D_tri = self.ramp(ops, u, down, R, -d1 / R)[0]
        D = ops.if_else(trapezoid, D_trap, D_tri)
        kept = laws.aim_confidence(ops, d_peak, model[3], dm, AIM_MISMATCH)
        b, c_new = laws.aim_offset(ops, D, ops.fabs(step), band, kappa, c_max * kept)
        c = ops.if_else(phase == ACCEL, c_new, c_held)
        due = laws.reversal_margin(ops, e, D, b, c, eps) <= 0.0
        phase = ops.if_else(ops.logic_and(phase == ACCEL, due), BRAKE, phase)
        back = s * self.ramp_back_rate(ops, u, v_h, r_h, dl_h, s) <= 0.0
        phase = ops.if_else(ops.logic_and(phase == BRAKE, back), RETURN, phase)
        home = ops.fabs(dl_h) <= R * self.servo_t
        phase = ops.if_else(ops.logic_and(phase == RETURN, home), HOLD, phase)

        ease = ops.logic_and(e > D - c, d <= 0.0)
        brake = ops.if_else(ease, d, -dm)
        far = s * ops.if_else(phase == ACCEL, dm, ops.if_else(phase == BRAKE, brake, 0.0))
        omega_r = self.schedule(ops, u).omega_r
        hold = laws.terminal_rudder(ops, psi_e, r_h, d_h, model[1], model[3], omega_r)
        lo, hi = servo_command_bounds(ops, dl_h, self.servo_t, dm, R)
        hold = ops.fmin(hi, ops.fmax(lo, hold))
        delta = scaling.sat(ops, ops.if_else(phase == HOLD, hold, far), dm)
        nxt = self.observe(ops, state, model, dl_h, psi_meas, u, r_meas)
        dl_next = dl_h + self.ts * servo_rate(ops, delta, dl_h, self.servo_t, R)
        return (*nxt, phase, c, d_peak, psi_d, dl_next), delta, (r_h, v_h, d_h, phase, s * D, dl_h)


__all__ = ["RATETOC"]
