"""Backends for the generated laws: the few non-arithmetic primitives they call.

Every function in :mod:`sptoc.laws` takes an ``ops`` namespace as its first argument and uses
only ``+ - * / **``, comparisons and the primitives below. The same generated law therefore runs

- in a scalar Python loop (:data:`FLOAT`, the reference simulation path),
- vectorised over NumPy arrays (:data:`NUMPY`, batches of scenarios, plotting),
- inside a CasADi graph (:func:`casadi_ops`, the optimal-control problems in ``verify/`` and the
  compiled closed loop in :mod:`sptoc.fastpath`).

The CasADi namespace lives here rather than in ``verify/`` because the runtime's compiled path
needs it too, and one definition serves both; CasADi is imported only when it is asked for.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np


def _float_sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0)


def _float_if_else(c, a, b):
    return a if c else b


FLOAT = SimpleNamespace(
    name="float",
    sign=_float_sign,
    fabs=math.fabs,
    sqrt=math.sqrt,
    log=math.log,
    log1p=math.log1p,
    exp=math.exp,
    floor=lambda x: float(math.floor(x)),
    sin=math.sin,
    cos=math.cos,
    atan2=math.atan2,
    fmin=min,
    fmax=max,
    if_else=_float_if_else,
    logic_and=lambda a, b: bool(a) and bool(b),
    logic_or=lambda a, b: bool(a) or bool(b),
)

NUMPY = SimpleNamespace(
    name="numpy",
    sign=np.sign,
    fabs=np.abs,
    sqrt=np.sqrt,
    log=np.log,
    log1p=np.log1p,
    exp=np.exp,
    floor=np.floor,
    sin=np.sin,
    cos=np.cos,
    atan2=np.arctan2,
    fmin=np.minimum,
    fmax=np.maximum,
    if_else=np.where,
    logic_and=np.logical_and,
    logic_or=np.logical_or,
)

_CASADI = None


def casadi_ops() -> SimpleNamespace:
    """The ops namespace for CasADi SX/MX symbols (built on first use).

    Returns
    -------
    types.SimpleNamespace
        The same functions as :data:`FLOAT` and :data:`NUMPY`, on CasADi symbols (one
        namespace per process; CasADi is imported here, not at import time).
    """
    global _CASADI
    if _CASADI is None:
        import casadi as ca

        _CASADI = SimpleNamespace(
            name="casadi",
            sign=ca.sign,
            fabs=ca.fabs,
            sqrt=ca.sqrt,
            log=ca.log,
            log1p=ca.log1p,
            exp=ca.exp,
            floor=ca.floor,
            sin=ca.sin,
            cos=ca.cos,
            atan2=ca.atan2,
            fmin=ca.fmin,
            fmax=ca.fmax,
            if_else=ca.if_else,
            logic_and=ca.logic_and,
            logic_or=ca.logic_or,
        )
    return _CASADI
