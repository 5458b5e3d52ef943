"""MC-ADRC (23)-(25) with the self-tuning (29): PD on the MC-RESO estimates, compensated.

    u_0 = kp psi_e - kd r^  (25),   delta = sat(u_0 - f^/b~)  (23)

with kp = kp_bar / (b0 T0^2), kd = kd_bar / (b0 T0) (u0/u) and b~, T~ scheduled on the measured
speed by (29) when self-tuning is on (Table 6: kp_bar 2.97, kd_bar 4.17).
"""

from __future__ import annotations

from sptoc.controllers.observer import T6, ObserverController
from sptoc.laws import scaling


class MCADRC(ObserverController):
    name = "mc-adrc"
    kp_bar = T6.kp_bar
    kd_bar = T6.kd_bar

    def rudder(self, ops, psi_e, r_hat, f_hat, b, T, kp, kd, u, psi_e0):
        u_pd = scaling.pd_u(ops, psi_e, r_hat, kp, kd)
        return scaling.compensated_rudder(ops, u_pd, f_hat, b, self.delta_max_c), ()
