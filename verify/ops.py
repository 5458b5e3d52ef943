"""CasADi ops for posing a plant in the OCP: the generated laws and ``Plant.rhs`` evaluated on
CasADi symbols (:func:`sptoc.ops.casadi_ops`) with one operation changed.

- :func:`unclipped_ops`: without the rudder clip of ``scaling.sat`` (a rudder that is a state
  of the OCP is bounded there, see :mod:`sptoc.verify.model`);
- :func:`smoothed_ops`: with |y| smoothed, for the certificate's differentiable twin.
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np

from sptoc.ops import casadi_ops


def unclipped_ops(delta_max: float, base: SimpleNamespace | None = None) -> SimpleNamespace:
    """CasADi ops (``base``, default :func:`sptoc.ops.casadi_ops`) without the rudder clip:
    fmin(delta_max, y) and fmax(y, -delta_max) (the two halves of ``scaling.sat``, a constant
    bound of exactly +-delta_max against an expression) return y; every other fmin/fmax is
    kept."""
    ops = base or casadi_ops()

    def bound(v) -> float | None:
        if isinstance(v, (ca.SX, ca.MX)) and not v.is_constant():
            return None
        return float(v)

    def clip(op, sign):
        def f(a, b):
            for c, e in ((a, b), (b, a)):
                if bound(c) == sign * delta_max and bound(e) is None:
                    return e
            return op(a, b)

        return f

    return SimpleNamespace(
        **{**vars(ops), "fmin": clip(ops.fmin, 1.0), "fmax": clip(ops.fmax, -1.0)}
    )


def smoothed_ops(
    x: ca.SX, widths: np.ndarray, used: list | None = None, base: SimpleNamespace | None = None
) -> SimpleNamespace:
    """CasADi ops (``base``, default :func:`sptoc.ops.casadi_ops`) with |y| replaced by
    y tanh(y / eps): C-infinity, within 0.28 eps of |y| and equal to it to rounding for
    |y| > 20 eps. eps is ``widths[i]`` when y is the state x[i] (the smallest width otherwise).
    Each use of |.| is appended to ``used``."""

    def fabs(y):
        if used is not None:
            used.append(y)
        eps = next((widths[i] for i in range(x.numel()) if ca.is_equal(y, x[i])), np.min(widths))
        return y * ca.tanh(y / eps)

    return SimpleNamespace(**{**vars(base or casadi_ops()), "fabs": fabs})
