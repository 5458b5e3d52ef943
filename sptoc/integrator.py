"""The classical RK4 step, ops-generic: the one integrator of the simulated plants and models.

:func:`sptoc.sampling.sample` integrates the plant over a sample with it, and SYTOC
(:mod:`sptoc.controllers.sytoc`) its braking integral. It stands in the lowest layer (it
imports nothing) so that a controller can use it without importing the sampled loop above the
controllers.
"""

from __future__ import annotations


def rk4(ops, f, x, held, h):
    """One classical RK4 step of x' = f(ops, x, held).

    Parameters
    ----------
    ops : the backend of the arithmetic (:mod:`sptoc.ops`), passed on to ``f``
    f : the right-hand side, ``f(ops, x, held)`` -> the derivatives, one per state
    x : the state at the start of the step (a sequence)
    held : the inputs held over the step (the plant's ``hold_at``; None where ``f`` takes none)
    h : the step length

    Returns
    -------
    tuple
        The state after the step, one entry per entry of ``x``.
    """
    hh = 0.5 * h
    k1 = f(ops, x, held)
    k2 = f(ops, [a + hh * b for a, b in zip(x, k1, strict=True)], held)
    k3 = f(ops, [a + hh * b for a, b in zip(x, k2, strict=True)], held)
    k4 = f(ops, [a + h * b for a, b in zip(x, k3, strict=True)], held)
    h6 = h / 6.0
    return tuple(
        [
            a + h6 * (b1 + 2.0 * (b2 + b3) + b4)
            for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4, strict=True)
        ]
    )


__all__ = ["rk4"]
