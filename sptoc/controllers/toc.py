"""TOC (17) with the relaxed stop (39), on the true state (Section IV-A).

    delta = 0                                    if |psi_e| <= 5e-3 deg and |r| <= 5e-9 deg/s
    delta = delta_max sgn(psi_e + f_T(r))        otherwise

(generated ``toc.toc_rudder``). K and T are the controller's Nomoto model, scheduled on the
measured speed by (6) with self-tuning. TOC uses the measured heading and yaw rate directly (no
observer): Section IV-A runs it on the Nomoto model with its true state.
"""

from __future__ import annotations

from typing import NamedTuple

from sptoc.controllers.base import Controller, Design
from sptoc.laws import nomoto as nomoto_laws
from sptoc.laws import toc as toc_laws
from sptoc.paper import paper
from sptoc.units import rad, wrap

#: The relaxed stop of (39), as printed (sptoc/paper.toml; degrees, degrees per second).
PSI_TOL_DEG = paper().stop39.psi_tol_deg
R_TOL_DEG_S = paper().stop39.r_tol_deg_s


class NomotoKT(NamedTuple):
    """The controller's Nomoto model (K in 1/s, T in s) at one speed."""

    K: float
    T: float


class TOC(Controller):
    name = "toc"

    def __init__(
        self, design: Design, psi_tol_deg: float = PSI_TOL_DEG, r_tol_deg_s: float = R_TOL_DEG_S
    ):
        super().__init__(design)
        self.psi_tol = rad(psi_tol_deg) * self.scale
        self.r_tol = rad(r_tol_deg_s) * self.scale
        self._fixed = None if design.self_tuning else NomotoKT(design.K0, design.T0)

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        d, s = self.design, self.scale
        K, T = (
            self._fixed
            if self._fixed is not None
            else nomoto_laws.nomoto_scaled(ops, d.K0, d.T0, d.u0, u_meas)
        )
        psi_e = wrap(ops, psi_d - psi_meas) * s
        delta = toc_laws.toc_rudder(
            ops, psi_e, r_meas * s, K, T, self.delta_max_c, self.psi_tol, self.r_tol
        )
        return state, delta * (1.0 / s), ()
