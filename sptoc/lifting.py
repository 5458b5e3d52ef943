"""Numbers lifted to CasADi SX symbols: how a plant or a controller becomes a parametric program.

The plants and controllers are ops-generic and hold their numbers as plain float attributes
(coefficients, thrust, K~, T~, gains, Ts...). :meth:`Params.lift` returns a copy of such an
object whose floats are fresh SX symbols, and remembers each symbol's value and name in order.
Tracing the copy's methods on SX then gives a program whose parameters are those numbers, not
baked-in constants. Both the compiled closed loop (:mod:`sptoc.fastpath`: plant and controller)
and the C export of a controller step (:mod:`sptoc.export`) lift with this one function.

What is lifted: a float; a tuple of floats (a NamedTuple's fields keep their names); and, in an
object of :data:`LIFTED_TYPES`, every attribute in ``vars()`` that is one of those, at any depth.
Everything else (class attributes, strings, the readings, tables held in other types) stays a
constant of the traced program. A name is the attribute path below the lifted object, e.g.
``design.K0``, ``observer.gains.beta1``, ``_fixed.kp``.
"""

from __future__ import annotations

import copy

from sptoc.binding import Bound
from sptoc.controllers import Controller
from sptoc.controllers.base import Design
from sptoc.controllers.observer import MCRESO
from sptoc.plants import Plant

#: Objects whose float attributes become parameters of a traced program (a plant's bound
#: vehicle coefficients included).
LIFTED_TYPES = (Plant, Controller, MCRESO, Design, Bound)


class Params:
    """Lifts numbers to fresh SX symbols and remembers their values and names, in order."""

    def __init__(self, ca):
        self.ca, self.symbols, self.values, self.names = ca, [], [], []

    def __call__(self, value: float, name: str = ""):
        s = self.ca.SX.sym(f"p{len(self.values)}")
        self.symbols.append(s)
        self.values.append(float(value))
        self.names.append(name or f"p{len(self.names)}")
        return s

    def lift(self, value, name: str = ""):
        """``value`` with its floats replaced by symbols (a plant, controller...: a lifted copy).

        Parameters
        ----------
        value : object
            A float, a tuple of floats (a named tuple's fields name its symbols), an instance
            of :data:`LIFTED_TYPES` (lifted attribute by attribute, recursively), or anything
            else (returned as it is).
        name : str
            The parameter's name, the prefix of its attributes' names.

        Returns
        -------
        object
            ``value`` itself when it holds no float to lift, else a copy whose floats are fresh
            SX symbols (their values and names appended to :attr:`values`, :attr:`names`).
        """
        if isinstance(value, float):
            return self(value, name)
        if isinstance(value, tuple) and value and all(isinstance(v, float) for v in value):
            fields = getattr(value, "_fields", None) or tuple(str(i) for i in range(len(value)))
            return tuple(self(v, _join(name, f)) for v, f in zip(value, fields, strict=True))
        if isinstance(value, LIFTED_TYPES):
            twin = copy.copy(value)
            for attr, item in vars(value).items():
                lifted = self.lift(item, _join(name, attr))
                if lifted is not item:
                    object.__setattr__(twin, attr, lifted)  # also on frozen dataclasses (Design)
            return twin
        return value


def _join(prefix: str, name: str) -> str:
    return f"{prefix}.{name}" if prefix else name
