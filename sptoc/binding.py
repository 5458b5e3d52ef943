"""A vehicle's coefficients bound to a generated law, by name: the one way they reach a law.

A generated law of :mod:`sptoc.laws` takes ``ops``, then its inputs (state, rudder, speed...),
then the vehicle coefficients it needs, each named as in the vehicle file (``L``, ``Iz``,
``N_r``...). :func:`bind` checks that the law's inputs are the ones the caller will pass, fills
every other argument from the vehicle by its name, once, and returns the law with them bound:
``bind(law, vehicle, "u")(ops, u)``. A coefficient the vehicle lacks, or one that is not finite,
is an :class:`~sptoc.errors.InputError` naming it and the law; what the vehicle has is what its
``coeffs`` answer (:class:`sptoc.vehicle.Coefficients` reads a higher-order term the file does
not state as zero: that rule is the vehicle's, not repeated here).

The bound values are a tuple of floats (:attr:`Bound.values`), so the compiled simulation path
lifts them to parameters of its traced sample like every other number a plant holds.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

from sptoc.errors import InputError


@dataclass(frozen=True)
class Bound:
    """``law`` with its vehicle coefficients bound: ``bound(ops, *inputs)``."""

    law: Callable
    #: the coefficient arguments, in the law's order (after its inputs)
    names: tuple[str, ...]
    values: tuple[float, ...]

    def __call__(self, ops, *inputs):
        return self.law(ops, *inputs, *self.values)


@cache
def _parameters(law: Callable) -> tuple[str, ...]:
    return tuple(inspect.signature(law).parameters)


def bind(law: Callable, vehicle, *inputs: str) -> Bound:
    """``law`` with every argument after ``ops`` and ``inputs`` filled from ``vehicle.coeffs``.

    ``inputs`` names the arguments the caller passes, in order; a law whose leading arguments
    differ has changed under its caller (RuntimeError, a programming error).
    """
    params = _parameters(law)
    lead = params[1 : 1 + len(inputs)]
    if params[:1] != ("ops",) or lead != inputs:
        raise RuntimeError(f"{law.__name__} takes the inputs {lead}, not {inputs}")
    names = params[1 + len(inputs) :]
    try:
        values = tuple(float(vehicle.coeffs[n]) for n in names)
    except KeyError as exc:
        raise InputError(
            f"vehicle {vehicle.name!r} has no coefficient {exc.args[0]} (needed by {law.__name__})"
        ) from None
    for n, x in zip(names, values, strict=True):
        if not math.isfinite(x):
            raise InputError(f"vehicle {vehicle.name!r}: coefficient {n} is not finite ({x!r})")
    return Bound(law, names, values)
