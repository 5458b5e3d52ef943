"""MC-RESO (22) and the estimate-and-compensate skeleton shared by RTOC, MC-ADRC and SPTOC.

MC-RESO (22) estimates the yaw rate r^ and the total disturbance f^ from the measured heading:

    r~ = d psi_s / dt,   e = r^ - r~ (Readings.reso_error_sign),
    r^' = f^ - beta1 fal(e, alpha1, sigma1) - r^/T~ + b~ delta,
    f^' = -beta2 fal(e, alpha2, sigma2)

(the rates are the generated law ``observer.mc_reso_rates``). Discretisation: forward Euler at the
controller's sample time Ts, ``z[k+1] = z[k] + Ts * rates(z[k], r~[k], delta[k])``, where
``delta[k]`` is the saturated rudder this sample commands (the ``delta = sat(u_s)`` of (22)).
``r~`` is the backward difference ``wrap(psi[k] - psi[k-1]) / Ts`` of the sampled heading
(Readings.rate_measurement = "difference"; at the first sample the previous heading is the
initial one, so r~ = 0), or the measured yaw rate ("gyro").

Every observer-based controller then computes its rudder from psi_e, r^ and f^: a virtual
control u_c compensated by (23), ``delta = sat(u_c - f^/b~)``: MC-ADRC (34) with the PD law (25)
(generated ``scaling.compensated_rudder``), RTOC (33) as one generated law
(``rtoc.robust_rtoc``), SPTOC the blend (37) of both virtual controls, compensated.
"""

from __future__ import annotations

from typing import NamedTuple

from sptoc import ops as O
from sptoc.controllers.base import Controller, Design
from sptoc.laws import observer as observer_laws
from sptoc.laws import scaling
from sptoc.paper import paper
from sptoc.units import wrap

#: Table 6 (sptoc/paper.toml): MC-ADRC's parameters; the observer's are SPTOC's too (Sec. IV-C).
T6 = paper().table6


class Gains(NamedTuple):
    """The gains of MC-RESO (22): its two fal terms (beta, alpha, sigma each)."""

    beta1: float
    alpha1: float
    sigma1: float
    beta2: float
    alpha2: float
    sigma2: float


class Schedule(NamedTuple):
    """(b~, T~, kp, kd) at one speed: the self-tuning (29) of the controller's model and gains."""

    b: float
    T: float
    kp: float
    kd: float


class MCRESO:
    """Model-compensation reduced-order ESO (22), forward Euler at Ts, in controller units."""

    def __init__(
        self,
        design: Design,
        beta1=T6.beta01,
        alpha1=T6.alpha1,
        sigma1=T6.sigma1,
        beta2=T6.beta02,
        alpha2=T6.alpha2,
        sigma2=T6.sigma2,
    ):
        r = design.readings
        self.ts = design.ts
        self.scale = design.scale
        self.gains = Gains(
            float(beta1),
            float(alpha1),
            float(sigma1),
            float(beta2),
            float(alpha2),
            float(sigma2),
        )
        self.sign_e = 1.0 if r.reso_error_sign == "stable" else -1.0
        self.gyro = r.rate_measurement == "gyro"

    def rate(self, ops, psi_meas, psi_prev, r_meas):
        """r~ in controller units: backward difference of the heading, or the measured rate."""
        if self.gyro:
            return r_meas * self.scale
        return wrap(ops, psi_meas - psi_prev) * (self.scale / self.ts)

    def advance(self, ops, r_hat, f_hat, r_tilde, delta, b, T):
        """(r^, f^) one sample later (forward Euler of (22))."""
        dr, df = observer_laws.mc_reso_rates(
            ops, r_hat, f_hat, r_tilde, delta, b, T, *self.gains, self.sign_e
        )
        return r_hat + self.ts * dr, f_hat + self.ts * df


class ObserverController(Controller):
    """Estimate (MC-RESO), then the subclass's compensated rudder ``delta = sat(u_c - f^/b~)``.

    State: ``(psi_prev, r_hat, f_hat)``: the previous measured heading (rad) and the estimates
    (controller units). Signals: ``r_hat`` (rad/s), ``f_hat`` (rad/s^2), then the subclass's.
    The gains (kp_bar, kd_bar) are scaled with b~, T~ by (29) (``scaling.self_tuning``).
    """

    kp_bar = 0.0
    kd_bar = 0.0
    extra_signals: tuple[str, ...] = ()
    state_names = ("psi_prev", "r_hat", "f_hat")

    def __init__(self, design: Design, **observer_gains):
        super().__init__(design)
        self.observer = MCRESO(design, **observer_gains)
        self.signal_names = ("r_hat", "f_hat") + self.extra_signals
        self._fixed = None if design.self_tuning else self.schedule(O.FLOAT, design.u0)

    def schedule(self, ops, u):
        """(b~, T~, kp, kd) at speed u (29)."""
        d = self.design
        return Schedule(*scaling.self_tuning(ops, d.b0, d.T0, d.u0, u, self.kp_bar, self.kd_bar))

    def initial_state(self, psi0) -> tuple:
        return (psi0, 0.0, 0.0)

    def rudder(self, ops, psi_e, r_hat, f_hat, b, T, kp, kd, u, psi_e0):
        """The compensated rudder delta = sat(u_c - f^/b~) (controller units) and extra signals.

        psi_e0 = |psi_d - psi_s0| (35), in controller units.
        """
        raise NotImplementedError  # pragma: no cover

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        psi_prev, r_hat, f_hat = state
        s = self.scale
        b, T, kp, kd = self._fixed if self._fixed is not None else self.schedule(ops, u_meas)
        psi_e = wrap(ops, psi_d - psi_meas) * s
        psi_e0 = ops.fabs(wrap(ops, psi_d - psi_s0)) * s
        delta, extra = self.rudder(
            ops, psi_e, r_hat, f_hat, b, T, kp, kd, self.speed(u_meas), psi_e0
        )
        r_tilde = self.observer.rate(ops, psi_meas, psi_prev, r_meas)
        r_hat1, f_hat1 = self.observer.advance(ops, r_hat, f_hat, r_tilde, delta, b, T)
        signals = (r_hat * (1.0 / s), f_hat * (1.0 / s)) + extra
        return (psi_meas, r_hat1, f_hat1), delta * (1.0 / s), signals
