"""A controller's sample step traced on CasADi SX: the program the C export prints.

:func:`trace_step` lifts the controller's numbers to symbols (:meth:`sptoc.lifting.Params.lift`,
the mechanism of the compiled closed loop) and calls its ops-generic ``initial_state`` and
``step`` on SX symbols:

    init(psi0, p) -> x0                                  the state before the first sample
    step(x, m, p) -> (x_next, delta, signals)            one sample, m = :data:`INPUTS`

Only the parameters the two functions read are kept (a design number that only fed a value
computed at construction, e.g. K0 when (b~, T~, kp, kd) are fixed at u0, is not a parameter of
the step), in the order they were lifted, each with its attribute path as its name.
"""

from __future__ import annotations

import inspect
import re
import sys
from dataclasses import dataclass

from sptoc import ops as O
from sptoc.controllers import Controller
from sptoc.lifting import Params

#: The step's measured inputs, in the order of ``Controller.step`` (SI units), with their meaning.
INPUTS = (
    ("t", "time of the sample (s)"),
    ("psi", "measured heading (rad, continuous)"),
    ("u", "measured surge speed (m/s)"),
    ("psi_d", "target heading (rad)"),
    ("psi_s0", "heading when psi_d last changed (rad), (35)"),
    ("r", "measured yaw rate (rad/s)"),
)


@dataclass(frozen=True)
class TracedStep:
    """A controller's init and step on symbols, with the names and values of its parameters."""

    controller: Controller
    init: object  # casadi.Function (psi0, p) -> x0
    step: object  # casadi.Function (x, m, p) -> (x_next, delta, signals)
    param_names: tuple[str, ...]  # attribute paths below the controller, e.g. "observer.ts"
    param_values: tuple[float, ...]
    equations: str  # the equation numbers the controller's docstrings cite, e.g. "(17), (39)"

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.controller.state_names

    @property
    def signal_names(self) -> tuple[str, ...]:
        return self.controller.signal_names


def trace_step(controller: Controller) -> TracedStep:
    """A controller's ``initial_state`` and ``step`` as CasADi functions of its numbers.

    Parameters
    ----------
    controller : Controller
        A designed controller with an ops-generic step.

    Returns
    -------
    TracedStep
        ``init(psi0, p) -> x0`` and ``step(x, m, p) -> (x_next, delta, signals)``, with the
        names and values of the parameters they read, and the equations the controller cites.

    Raises
    ------
    RuntimeError
        When the traced state or signals do not match the controller's names (a bug).
    """
    import casadi as ca

    C = O.casadi_ops()
    par = Params(ca)
    lifted = par.lift(controller)
    nx = len(controller.state_names)
    psi0 = ca.SX.sym("psi0")
    x = ca.SX.sym("x", nx)
    m = ca.SX.sym("m", len(INPUTS))
    x0 = lifted.initial_state(psi0)
    x1, delta, sig = lifted.step(
        C, tuple(x[i] for i in range(nx)), *(m[i] for i in range(m.numel()))
    )
    if not (len(x0) == len(x1) == nx and len(sig) == len(controller.signal_names)):
        raise RuntimeError(
            f"{controller.name}: state {len(x0)}/{len(x1)} entries for names "
            f"{controller.state_names}, {len(sig)} signals for {controller.signal_names}"
        )
    outs = [ca.vertcat(*x0), ca.vertcat(*x1), delta, ca.vertcat(*sig)]
    read = {s.name() for s in ca.symvar(ca.vertcat(*(ca.vec(o) for o in outs)))}
    keep = [i for i, s in enumerate(par.symbols) if s.name() in read]
    p = ca.vertcat(*(par.symbols[i] for i in keep))
    init = ca.Function("init", [psi0, p], [outs[0]], ["psi0", "p"], ["x0"])
    step = ca.Function("step", [x, m, p], outs[1:], ["x", "m", "p"], ["x_next", "delta", "signals"])
    return TracedStep(
        controller,
        init,
        step,
        tuple(par.names[i] for i in keep),
        tuple(par.values[i] for i in keep),
        cited_equations(type(controller)),
    )


def cited_equations(cls) -> str:
    """The equations a controller class cites.

    Parameters
    ----------
    cls : type
        A :class:`Controller` subclass.

    Returns
    -------
    str
        The numbers ``(n)`` and ranges ``(n)-(m)`` cited by the docstrings of ``cls``, its bases
        up to :class:`Controller` (excluded) and their modules, as one compact list (three in a
        row make a range), e.g. ``"(6), (17), (39)"``.
    """
    texts = []
    for c in inspect.getmro(cls):
        if not issubclass(c, Controller) or c is Controller:
            continue
        texts += [c.__doc__ or "", sys.modules[c.__module__].__doc__ or ""]
    numbers: set[int] = set()
    for a, b in re.findall(r"\((\d+)\)(?:-\((\d+)\))?", "\n".join(texts)):
        numbers.update(range(int(a), int(b or a) + 1))
    return _ranges(sorted(numbers))


def _ranges(ns: list[int]) -> str:
    """[22, 23, 25, 29, 30, 31] -> "(22), (23), (25), (29)-(31)" (three in a row make a range)."""
    parts, i = [], 0
    while i < len(ns):
        j = i
        while j + 1 < len(ns) and ns[j + 1] == ns[j] + 1:
            j += 1
        if j - i >= 2:
            parts.append(f"({ns[i]})-({ns[j]})")
        else:
            parts += [f"({n})" for n in ns[i : j + 1]]
        i = j + 1
    return ", ".join(parts)
