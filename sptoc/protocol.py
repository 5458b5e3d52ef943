"""The controller protocol, checked on a class: what ``sptoc check-controller`` and the plug-in
loader ask of a controller before any study runs it.

The contract is :class:`sptoc.controllers.Controller`'s (its module doc): built by
``cls(design)``; :meth:`~sptoc.controllers.Controller.initial_state` gives a tuple of
``len(state_names)`` entries; :meth:`~sptoc.controllers.Controller.step` is pure (the same
outputs twice from the same state), keeps the state's shape, returns ``len(signal_names)``
signals and a finite rudder within ``delta_max``; a controller that says it is ops-generic
(``traceable = True``) gives the same numbers on CasADi symbols as on floats.

Every check runs on the probe design (:func:`probe_design`: the bundled WL-3 at its u0,
Ts = 1 ms, the design a simulation builds) over :func:`grid` (headings x yaw rates, the target
at 0), each state from ``initial_state`` at the measured heading.
"""

from __future__ import annotations

import math
import time

from sptoc import ops as O
from sptoc.controllers.base import Controller, Design

#: the grid's headings (deg) and yaw rates (deg/s); the target heading is 0
HEADINGS_DEG = (-170.0, -90.0, -30.0, -5.0, 0.0, 5.0, 30.0, 90.0, 170.0)
RATES_DEG_S = (-20.0, -5.0, 0.0, 5.0, 20.0)
#: |CasADi - float| allowed per output (rad): the same arithmetic in IEEE doubles, evaluated
#: in CasADi's virtual machine instead of Python, may round differently in the last digits
#: (the compiled path and the reference one agree "to rounding", sptoc.simulation.simulate)
SYMBOLIC_TOL = 1e-9
#: |delta| may exceed delta_max by this factor: a rudder saturated in degrees and converted
#: back to radians (Readings.controller_units "deg") lands on delta_max to rounding
LIMIT_RTOL = 1e-12


def probe_design(ts: float = 1e-3) -> Design:
    """The design every check builds the controller on: the bundled WL-3 at its u0.

    Parameters
    ----------
    ts : float
        The sample time (s).

    Returns
    -------
    Design
        K0, T0 of (38) at u0, WL-3's rudder limit, ``ts``, the vehicle itself.
    """
    from sptoc.plants import nominal_nomoto
    from sptoc.vehicle import load_vehicle

    vehicle = load_vehicle("wl3")
    K0, T0 = nominal_nomoto(vehicle)
    return Design(K0, T0, vehicle.u0, vehicle.delta_max, ts, vehicle=vehicle)


def grid(design: Design) -> list[tuple]:
    """The measurements checked: ``(psi_meas, u_meas, psi_d, psi_s0, r_meas)`` (rad, m/s).

    Parameters
    ----------
    design : Design
        Gives u0.

    Returns
    -------
    list of tuple
        One per heading of :data:`HEADINGS_DEG` and rate of :data:`RATES_DEG_S`, the step
        started at the measured heading (``psi_s0 = psi_meas``).
    """
    rad = math.pi / 180.0
    return [(h * rad, design.u0, 0.0, h * rad, r * rad) for h in HEADINGS_DEG for r in RATES_DEG_S]


def _step(ctrl, ops, point, state=None):
    psi, u, psi_d, psi_s0, r = point
    state = ctrl.initial_state(psi) if state is None else state
    return state, ctrl.step(ops, state, 0.1, psi, u, psi_d, psi_s0, r)


def probe(cls: type) -> str | None:
    """The quick probe at load: the first violation of the protocol's shape, or None.

    Parameters
    ----------
    cls : type
        The controller class.

    Returns
    -------
    str or None
        ``None`` when ``cls`` subclasses :class:`~sptoc.controllers.Controller`, builds on
        :func:`probe_design`, its initial state has ``len(state_names)`` entries and one step
        from it at a 30 deg error gives a finite rudder; else one line naming the method and
        what to change.
    """
    if not issubclass(cls, Controller):
        return f"class {cls.__name__} does not subclass sptoc.Controller: derive it from it"
    try:
        ctrl = cls(probe_design())
    except Exception as exc:
        return f"{cls.__name__}(design) raises {error_line(exc)}: it must build from a Design alone"
    point = grid(ctrl.design)[len(RATES_DEG_S) * 2 + 2]
    try:
        state, out = _step(ctrl, O.FLOAT, point)
    except Exception as exc:
        return f"step raises {error_line(exc)} on floats: it must run on the FLOAT ops"
    return _shape(ctrl, state, out)


def _shape(ctrl, state, out) -> str | None:
    """The first shape violation of one step's output (None if none)."""
    if not isinstance(state, tuple) or len(state) != len(ctrl.state_names):
        return (
            f"initial_state returns {state!r}: it must return a tuple of "
            f"len(state_names) = {len(ctrl.state_names)} entries"
        )
    if not isinstance(out, tuple) or len(out) != 3:
        return "step must return (new_state, delta_cmd, signals)"
    new, delta, signals = out
    if not isinstance(new, tuple) or len(new) != len(state):
        return f"step changes the state's shape ({len(state)} entries in): keep it"
    if len(signals) != len(ctrl.signal_names):
        return (
            f"step returns {len(signals)} signals for signal_names {ctrl.signal_names}: "
            "return one per name"
        )
    named = [("the rudder", delta)]
    named += [(f"signal {n}", v) for n, v in zip(ctrl.signal_names, signals, strict=True)]
    # a controller of the reference path only may carry objects in its state (NMPC's plan)
    states = zip(_names(ctrl.state_names, new), new, strict=True)
    named += [(f"state {n}", v) for n, v in states if ctrl.traceable or _number(v)]
    for what, v in named:
        if not _finite(v):
            return f"step returns {what} = {repr(v)[:60]}, not a finite number: keep it finite"
    return None


def _names(names, values) -> list[str]:
    """The state's entry names (their indices where ``state_names`` does not name them all)."""
    return list(names) if len(names) == len(values) else [str(i) for i in range(len(values))]


def traces(cls: type) -> str | None:
    """Why the step does not run on CasADi symbols (None when it does).

    Parameters
    ----------
    cls : type
        A class :func:`probe` accepts.

    Returns
    -------
    str or None
        The error of one step on SX symbols, with the controller's numbers lifted to
        parameters as the compiled path lifts them (:class:`sptoc.lifting.Params`), or None.
    """
    try:
        _symbolic(cls(probe_design()))
    except Exception as exc:
        return f"step on CasADi symbols raises {error_line(exc)}"
    return None


def _symbolic(ctrl):
    """The step as a CasADi function of (state, measurements) at the controller's numbers."""
    import casadi as ca

    from sptoc.lifting import Params

    par = Params(ca)
    lifted = par.lift(ctrl, "controller")
    n = len(ctrl.initial_state(0.0))
    s, m = ca.SX.sym("s", n), ca.SX.sym("m", 5)
    state = tuple(s[i] for i in range(n))
    new, delta, signals = lifted.step(O.casadi_ops(), state, 0.1, m[0], m[1], m[2], m[3], m[4])
    fn = ca.Function("probe", [s, m, ca.vertcat(*par.symbols)], [ca.vertcat(delta, *new, *signals)])
    return lambda st, pt: [float(v) for v in fn(list(st), list(pt), par.values).full().ravel()]


def check(cls: type, repeats: int = 200) -> dict:
    """Every check of the protocol on ``cls``, and its cost per step.

    Parameters
    ----------
    cls : type
        The controller class.
    repeats : int
        Passes over the grid for the timing.

    Returns
    -------
    dict
        ``violations`` (one line each: the method and what to change; empty when it follows
        the protocol), ``points`` (states checked), ``ops_generic`` (whether it claims to be),
        ``max_symbolic_diff`` (rad; None when not checked), ``step_us`` (mean cost of one
        step on floats, microseconds; None when it does not run).
    """
    out = {"violations": [], "points": 0, "ops_generic": bool(getattr(cls, "traceable", False))}
    out.update(max_symbolic_diff=None, step_us=None)
    first = probe(cls)
    if first:
        out["violations"].append(first)
        return out
    ctrl = cls(probe_design())
    bad = out["violations"]
    limit = ctrl.design.delta_max * (1.0 + LIMIT_RTOL)
    results = []
    for pt in grid(ctrl.design):
        try:
            state, res = _step(ctrl, O.FLOAT, pt)
            again = _step(ctrl, O.FLOAT, pt, state)[1]
        except Exception as exc:
            bad.append(f"step raises {error_line(exc)} at {_where(pt)}: it must run on every state")
            break
        shape = _shape(ctrl, state, res)
        if shape:
            bad.append(f"{shape} at {_where(pt)}")
            break
        if _numbers(again) != _numbers(res):
            bad.append(
                f"step is not pure at {_where(pt)} (two calls from the same state differ): "
                "keep every value that changes in the state tuple, not on self"
            )
            break
        if abs(res[1]) > limit:
            bad.append(
                f"step returns the rudder {res[1]!r} rad beyond delta_max = "
                f"{ctrl.design.delta_max!r} at {_where(pt)}: saturate it"
            )
            break
        results.append((pt, state, res))
    out["points"] = len(results)
    if out["ops_generic"] and not bad:
        try:
            fn = _symbolic(ctrl)
        except Exception as exc:
            bad.append(
                f"step on CasADi symbols raises {error_line(exc)}: use the ops backend "
                "(ops.if_else, ops.fabs, ...) for every signal, or set traceable = False"
            )
        else:
            diff = 0.0
            for pt, state, (new, delta, signals) in results:
                got = fn(state, pt)
                diff = max(
                    diff, *(abs(a - b) for a, b in zip(got, (delta, *new, *signals), strict=True))
                )
            out["max_symbolic_diff"] = diff
            if diff > SYMBOLIC_TOL:
                bad.append(
                    f"step on CasADi symbols differs from floats by {diff:.3g} rad "
                    f"(> {SYMBOLIC_TOL:g}): branch with ops.if_else, not Python's if"
                )
    if results:
        t0 = time.perf_counter()
        for _ in range(repeats):
            for pt, state, _res in results:
                ctrl.step(O.FLOAT, state, 0.1, *pt)
        out["step_us"] = (time.perf_counter() - t0) / (repeats * len(results)) * 1e6
    return out


def _numbers(out) -> tuple:
    """The numbers of one step's output (rudder, state, signals; objects of a state left out)."""
    new, delta, signals = out
    return tuple(float(v) for v in (delta, *new, *signals) if _number(v))


def _number(v) -> bool:
    try:
        float(v)
    except (TypeError, ValueError):
        return False
    return True


def _finite(v) -> bool:
    try:
        return math.isfinite(float(v))
    except (TypeError, ValueError):
        return False


def _where(pt) -> str:
    return f"psi = {math.degrees(pt[0]):g} deg, r = {math.degrees(pt[4]):g} deg/s"


def error_line(exc: BaseException) -> str:
    """An exception as one line: its type and its message's first line."""
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}({text[0] if text else ''})"
