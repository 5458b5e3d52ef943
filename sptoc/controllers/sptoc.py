"""SPTOC: the soft-switching PTOC (34)-(37) on MC-RESO estimates.

    u_PD = kp psi_e - kd r^                     (34), Table 7 gains scaled by (29)
    u_RT = delta_max sat[gamma (f_s(r^) + psi_e)] (33), gamma = 20 (rtoc.robust_rtoc)
    (omega_PD, omega_RT) = T-S switch of (psi_e/psi_e0, r^/r_max), Tables 4-5 (sptoc.fuzzy)
    u_sp = (omega_PD u_PD + omega_RT u_RT) / (omega_PD + omega_RT)   (37)
    delta = sat(u_sp - f^/b~)

psi_e0 = |psi_d - psi_s0| (35), wrapped, and r_max = (u/u0) r_max0 (36) with r_max0 = 5 deg/s.
Before any setpoint change psi_e0 = 0 and the heading input is taken as 0 (Z): holding a
heading is the PD's region.
"""

from __future__ import annotations

from sptoc import ops as O
from sptoc.controllers.base import Design
from sptoc.controllers.observer import ObserverController
from sptoc.fuzzy import SoftSwitch, normalised
from sptoc.laws import fuzzy as fuzzy_laws
from sptoc.laws import rtoc as rtoc_laws
from sptoc.laws import scaling
from sptoc.paper import paper
from sptoc.units import rad

#: Table 7 (sptoc/paper.toml): SPTOC's parameters (the observer's are Table 6's).
T7 = paper().table7


class SPTOC(ObserverController):
    name = "sptoc"
    kp_bar = T7.kp_bar
    kd_bar = T7.kd_bar
    extra_signals = ("w_pd", "w_rt")

    def __init__(
        self,
        design: Design,
        gamma: float = T7.gamma,
        r_max0_deg_s: float = T7.r_max0_deg_s,
        **observer_gains,
    ):
        super().__init__(design, **observer_gains)
        self.gamma = float(gamma)
        self.r_max0 = rad(r_max0_deg_s) * self.scale
        self.switch = SoftSwitch(design.readings)
        # r_max (36) at u0, computed once unless it is scheduled on the measured speed
        self._r_max_fixed = (
            None
            if design.self_tuning
            else fuzzy_laws.rmax_scaled(O.FLOAT, self.r_max0, design.u0, design.u0)
        )

    def rudder(self, ops, psi_e, r_hat, f_hat, b, T, kp, kd, u, psi_e0):
        r_max = (
            self._r_max_fixed
            if self._r_max_fixed is not None
            else fuzzy_laws.rmax_scaled(ops, self.r_max0, self.design.u0, u)
        )
        w_pd, w_rt = self.switch.weights(
            ops, normalised(ops, psi_e, psi_e0), normalised(ops, r_hat, r_max)
        )
        u_pd = scaling.pd_u(ops, psi_e, r_hat, kp, kd)
        u_rt, _ = rtoc_laws.robust_rtoc(
            ops, psi_e, r_hat, f_hat, b, T, self.delta_max_c, self.gamma
        )  # the u_RT of (33); the blend (37) is compensated as a whole
        u_sp = fuzzy_laws.sptoc_blend(ops, w_pd, w_rt, u_pd, u_rt)
        return scaling.compensated_rudder(ops, u_sp, f_hat, b, self.delta_max_c), (w_pd, w_rt)
