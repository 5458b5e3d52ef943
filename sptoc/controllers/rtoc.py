"""RTOC (30), (31), (33): time-optimal control with an unsaturated slab, on MC-RESO estimates.

    u_RT = delta_max sat[gamma (f_s(r^) + psi_e)],   delta = sat(u_RT - f^/b~)   (33)

one generated law (``rtoc.robust_rtoc``: (30) at r^ composed with the compensation (23)).

f_s (31) uses the controller's b~ and T~ (scheduled by (29) with self-tuning). gamma = 20
(Table 7), in 1/(controller angle unit): Readings.controller_units decides what it means.
"""

from __future__ import annotations

from sptoc.controllers.base import Design
from sptoc.controllers.observer import ObserverController
from sptoc.laws import rtoc as rtoc_laws
from sptoc.paper import paper

#: Table 7 (sptoc/paper.toml): the slab parameter of RTOC (SPTOC's RTOC part).
GAMMA = paper().table7.gamma


class RTOC(ObserverController):
    name = "rtoc"

    def __init__(self, design: Design, gamma: float = GAMMA, **observer_gains):
        super().__init__(design, **observer_gains)
        self.gamma = float(gamma)

    def rudder(self, ops, psi_e, r_hat, f_hat, b, T, kp, kd, u, psi_e0):
        _, delta = rtoc_laws.robust_rtoc(
            ops, psi_e, r_hat, f_hat, b, T, self.delta_max_c, self.gamma
        )
        return delta, ()
