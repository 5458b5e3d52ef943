"""The simulator's rudder servo: the rudder delta a state following the command delta_c.

T_s delta_dot = delta_c - delta (generated ``servo_lag``, the simulator's ServoPlant),
|delta_c| <= delta_max; delta = 0 at the start and at the end (a rest state). The control is the
command, bang-bang in the switching function sigma = lambda_delta / T_s at the end of its
feasible interval [max(-delta_max, delta - R T_s), min(delta_max, delta + R T_s)] (generated
``servo_command_bounds``).

- :class:`Lagged` (no rate limit): the control is the command; arcs of the command held at
  +-delta_max (bang arcs) and interior arcs; each interval takes enough RK4 substeps to resolve
  the lag (:data:`LAG_STEPS` per T_s).
- :class:`RateLimitedLag` (with the rate limit R): the command is also bound by |delta_c -
  delta| <= R T_s (the saturated servo's rates exactly, ``derivations/rudder_rate.py``,
  ``command_interval``). The transcription holds the command as its offset from the rudder,
  w = delta_c - delta, |w| <= R T_s (the rudder ramps at w / T_s; a ramp at the rate limit is
  w = +-R T_s, a bang arc), with |delta + w| <= delta_max the mixed constraint at the right node
  of each free interval (exact: the rudder moves towards w's side); on a *command arc* (a bound
  arc) it holds the command itself at +-delta_max, integrated with ``f_command``, s delta >=
  delta_max - R T_s at its first node, pinned there after a ramp of its side.

Both evaluate the plant without its rudder clip, as :mod:`~sptoc.verify.rudders.rate` does.

Certificate: where the command sits at an end of its feasible interval, the multiplier of the
active bound (the command bound on a command arc, the mixed constraint on a ramp) is -side
sigma, which must be positive; sigma vanishes where the command changes sides, not at a ramp's
junction with the command arc of its side. The state-constraint checks of the rate-limited
rudder do not apply (the rudder reaches delta_max only asymptotically):

- ``command_side``: fraction of the arcs' intervals away from the switches with -side sigma >
  0; must be 1.
- ``command_at_bound``: max over the arcs' nodes of |delta_c - the end of the feasible interval
  of its side| / delta_max: the command is where the arc says. Tolerance 1e-7 (IPOPT relaxes
  bounds by 1e-8 relative).
- ``mixed_constraint_sign`` (with a rate limit): the same sign on the ramps, where the mixed
  constraint is the active one; must be 1.
- ``mixed_constraint_multiplier`` (with a rate limit and free intervals: the band phases,
  interior arcs): complementarity of the NLP's multipliers of the mixed constraint on the free
  intervals (:func:`mixed_constraint_multipliers`). Tolerance :data:`MIXED_TOL`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from sptoc.errors import InputError, SolverFailed
from sptoc.ops import FLOAT, NUMPY, casadi_ops
from sptoc.units import deg
from sptoc.verify import adjusting as closed
from sptoc.verify.certificate import Check, at_most
from sptoc.verify.guesses import bang_bang
from sptoc.verify.multiphase import SATURATED, switches
from sptoc.verify.ops import unclipped_ops
from sptoc.verify.rudders.base import Rudder, check, with_rudder_state
from sptoc.verify.rudders.rate import RateLimited, check_rate

#: RK4 steps per servo lag T_s where the rudder follows a held command: the amplification of
#: RK4 at h / T_s = 1/8 matches e^(-1/8) to 2.8e-7 relative (1e-5 at 1/4), and the transient
#: it errs on decays within a few T_s.
LAG_STEPS = 8


def lagged(model, lag: float, rate: float | None = None):
    """``model`` (the ideal rudder) with the simulator's servo (the module docstring). The
    smoothed twin, when ``model`` has one, is the lagged twin of its twin.

    Parameters
    ----------
    model
        A :class:`~sptoc.verify.model.HeadingModel` with the ideal rudder.
    lag
        The servo lag T_s (s).
    rate
        The servo's rate limit R (rad/s), or None for none.

    Returns
    -------
    HeadingModel
        The model with the rudder its last state, ``steering`` a :class:`Lagged` or (with a
        rate) a :class:`RateLimitedLag`.

    Raises
    ------
    InputError
        ``lag`` not positive and finite, ``model`` with a rudder state already, or ``rate`` not
        a rate limit :func:`~sptoc.verify.rudders.rate.rate_limited` accepts.
    """
    check(
        isinstance(lag, (int, float)) and math.isfinite(lag) and lag > 0,
        f"the servo lag must be a positive, finite number (got {lag!r} s)",
    )
    check(model.rudder is None, "the model's rudder is rate-limited or lagged already")
    if rate is None:
        return Lagged(float(lag)).attach(model)
    check_rate(model, rate)
    return RateLimitedLag(float(rate), float(lag)).attach(model)


def _servo_dynamics(model, lag: float):
    """(x, u, rhs): the symbols of the lagged state and control, and rhs(command) the lagged
    model's right-hand side under that command."""
    from sptoc.laws.rudder_rate import servo_lag

    n = model.nx
    ops = casadi_ops()
    x, u = ca.SX.sym("x", n + 1), ca.SX.sym("u")
    plant_f = model.f if model.f_of is None else model.f_of(unclipped_ops(model.delta_max))

    def rhs(command):
        return ca.vertcat(plant_f(x[:n], x[n]), servo_lag(ops, command, x[n], lag))

    return x, u, rhs


class _Servo:
    """What every lagged rudder shares (``lag``, T_s in s)."""

    lag: float

    def lag_step(self, model) -> float:
        """T_s / :data:`LAG_STEPS`, at most ``model.max_step``."""
        return min(model.max_step, self.lag / LAG_STEPS)

    def switch_signal(self, u: np.ndarray) -> np.ndarray:
        """The side of the command (a switch is where it changes sides)."""
        return np.sign(u)

    def switching_scope(self, ev) -> np.ndarray:
        """Every counted interval: sigma does not vanish on a command arc."""
        return ev.counted

    def checks(self, ev) -> dict:
        return command_side(ev, self)

    def rest_arcs(self, model) -> list:
        """InputError: the switching-time solver poses a lag only from a neighbour's arcs."""
        raise InputError("--method structured does not pose a servo lag (use direct or auto)")

    def check_replay(self) -> None:
        return None


@dataclass(frozen=True)
class Lagged(_Servo, Rudder):
    """The servo without a rate limit, its lag ``lag`` (s): the control is the command."""

    lag: float

    def attach(self, model):
        x, u, rhs = _servo_dynamics(model, self.lag)
        f = ca.Function("f", [x, u], [rhs(u)])
        return with_rudder_state(model, f, self, {"servo_lag_s": self.lag})

    def u_max(self, model) -> float:
        return model.delta_max

    def starts(self, model) -> tuple:
        """The one-switch bang-bang manoeuvre, as the command."""
        return (lambda: bang_bang(model),)

    def free_substeps(self, model, duration: float, intervals: int) -> int:
        """Enough to resolve the lag (:meth:`lag_step`)."""
        return max(1, math.ceil(duration / intervals / self.lag_step(model)))

    def interval_step(self, model, held: bool) -> float:
        return self.lag_step(model)

    def command_rate(self) -> float:
        """The rate limit of :func:`servo_command_bounds`: none."""
        return np.inf

    def commands(self, ev, k: np.ndarray, d: np.ndarray) -> np.ndarray:
        """The command on the intervals ``k`` (rudder ``d`` at one of their nodes)."""
        return ev.traj.u[k]

    def switch_times(self, found) -> list[float]:
        return switches(found)

    def describe(self, signs: str) -> str:
        compact = signs.replace(" ", "") or "-"
        return f"{_lag_text(self.lag)}; arcs {compact} (+/- full command, i interior)"

    def arc_json(self, model, a) -> dict:
        """``type`` ``delta_c=+delta_max``, ``delta_c=-delta_max`` (the command held at its
        bound) or ``interior``, ``command_deg`` and ``delta_dot_deg_s`` (None)."""
        if not a.sign:
            return _INTERIOR.copy()
        return _command_arc(model, a)

    def closed_form(self, model, metric: str):
        """``rest``: the closed-form shooting :func:`sptoc.verify.adjusting.lagged_rest` (None
        when it finds no solution); ``adjusting``: none."""
        if metric != "rest":
            return None
        try:
            return closed.lagged_rest(model)[:2]
        except SolverFailed:
            return None

    def direct_bound(self, model, found, h: float, T: float) -> tuple[float, str]:
        """(1 + switches) h^2 / T + max(0, h - T_s ln 2): the last arc, T_s ln 2 from
        -delta_max to rest, spread over one interval."""
        bound = (1 + len(switches(found))) * h * h / T
        bound += max(0.0, h - self.lag * math.log(2.0))
        return bound, " + max(0, h - T_s ln 2)"

    def replay_command(self, model, u: float, held: bool) -> float:
        """The command itself."""
        return u


@dataclass(frozen=True)
class RateLimitedLag(_Servo, RateLimited):
    """The servo with its rate limit ``rate`` (rad/s) and lag ``lag`` (s): the control is the
    command's offset from the rudder, w = delta_c - delta."""

    lag: float
    switching_time_refusal = "a rate-limited servo lag is not posed by the switching-time solver"
    f_command: ca.Function | None = field(default=None, compare=False, repr=False)

    def attach(self, model):
        x, u, rhs = _servo_dynamics(model, self.lag)
        f = ca.Function("f", [x, u], [rhs(x[model.nx] + u)])
        f_command = ca.Function("f_command", [x, u], [rhs(u)])
        params = {"servo_lag_s": self.lag, "rudder_rate_max_deg_s": math.degrees(self.rate)}
        attached = RateLimitedLag(self.rate, self.lag, f_command)
        return with_rudder_state(model, f, attached, params)

    def u_max(self, model) -> float:
        """R T_s, the bound of the command's offset."""
        return self.rate * self.lag

    @property
    def control_per_rate(self) -> float:
        """T_s: the offset that ramps the rudder at a unit rate."""
        return self.lag

    def hold_entry(self, model) -> float:
        """|delta| = delta_max - R T_s, where a ramp meets the command bound (the feasible
        interval's end delta + R T_s reaches delta_max) and the command arc begins."""
        return model.delta_max - self.rate * self.lag

    def hold_gap(self, model, duration: float) -> float:
        """How far the lag leaves the rudder short of delta_max after a command arc of
        ``duration`` from :meth:`hold_entry`: R T_s e^(-duration / T_s)."""
        return (model.delta_max - self.hold_entry(model)) * math.exp(-duration / self.lag)

    def nomoto_hold(self, model, x, sign: float, duration: float, K: float, T: float):
        """The Nomoto state after a command arc at sign * delta_max (generated
        ``nomoto_lag_arc``)."""
        from sptoc.laws.rudder_rate import nomoto_lag_arc

        return nomoto_lag_arc(FLOAT, *x, sign * model.delta_max, duration, K, T, self.lag)

    def commanded(self, phases, phase_of) -> np.ndarray:
        """The command arcs (``Phase.hold``)."""
        return np.array([phases[p].hold is not None for p in phase_of], dtype=bool)

    def node_bounds(self, model, phases, first, lbz, ubz, scale) -> None:
        """A ramp keeps its command within +-delta_max: s delta <= delta_max - R T_s
        (:meth:`hold_entry`) at its nodes past the first (binding at the last: the rudder moves
        towards the bound). A command arc (s delta_max held) keeps |s delta_max - delta| <= R
        T_s: s delta >= delta_max - R T_s at its first node (the gap only shrinks along it);
        after a ramp of the same side both hold at the junction, so the rudder is pinned there
        to s (delta_max - R T_s) (one bound, not two on the same value: unique multipliers).
        The rudder bound |delta| <= delta_max is implied (the rudder follows a bounded
        command) and not imposed."""
        i, entry = model.rudder, self.hold_entry(model) / scale[model.rudder]
        for p, ph in enumerate(phases):
            if ph.control is None or ph.hold is not None:
                continue
            nodes = slice(first[p] + 1, first[p + 1] + 1)
            if ph.control > 0:
                ubz[i, nodes] = np.minimum(ubz[i, nodes], entry)
            else:
                lbz[i, nodes] = np.maximum(lbz[i, nodes], -entry)
        for p, ph in enumerate(phases):
            if ph.hold is None:
                continue
            s, k = np.sign(ph.hold), first[p]
            prev = phases[p - 1] if p else None
            if prev is not None and prev.hold is None and prev.control is not None:
                if np.sign(prev.control) == s:
                    lbz[i, k] = ubz[i, k] = s * entry
                    continue
            if s > 0:
                lbz[i, k], ubz[i, k] = entry, np.inf
            else:
                lbz[i, k], ubz[i, k] = -np.inf, -entry

    def n_mixed(self, phases) -> int:
        """One row per free interval."""
        return sum(p.intervals for p in phases if p.control is None)

    def mixed_rows(self, model, X, U, free: np.ndarray):
        """The command delta + w over delta_max at the right node of each free interval (the
        rudder moves towards w's side, so the right node is where |delta + w| is largest)."""
        k = np.flatnonzero(free).tolist()
        rudder = X[model.rudder, [j + 1 for j in k]]
        return ca.vec((rudder + U[:, k]) / model.delta_max)

    def held_signs(self, model, traj, idx, u):
        """A command arc: the command delta + w at |.| >= SATURATED delta_max at the right
        node."""
        d = traj.x[model.rudder, idx[0] : idx[-1] + 2] / model.delta_max
        out = []
        for k in range(len(u)):
            c = d[k + 1] + u[k] * self.u_max(model) / model.delta_max
            out.append(float(np.sign(c)) if abs(c) >= SATURATED else None)
        return out

    def hold_control(self, model, sign: float) -> float:
        """The command itself, sign * delta_max (``Phase.hold`` the same)."""
        return sign * model.delta_max

    def interval_step(self, model, held: bool) -> float:
        """On a command arc the lag's step; on a ramp (exact on any grid) ``max_step``."""
        return self.lag_step(model) if held else model.max_step

    def command_rate(self) -> float:
        return self.rate

    def commands(self, ev, k: np.ndarray, d: np.ndarray) -> np.ndarray:
        """The command itself on a command arc, delta + w on a ramp."""
        return np.where(ev.commanded[k], ev.traj.u[k], d + ev.traj.u[k])

    def checks(self, ev) -> dict:
        out = command_side(ev, self)
        ramp = ev.counted & ev.fixed & ev.away & ~ev.hold
        mu = -np.sign(ev.traj.u) * ev.sigma
        frac = float(np.mean(mu[ramp] > 0.0)) if ramp.any() else 1.0
        out["mixed_constraint_sign"] = Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the ramps' intervals (the rate bound |delta_c - delta| <= R T_s "
            "active) with its multiplier -side lambda_delta / T_s > 0",
        )
        out.update(mixed_constraint_multipliers(ev))
        return out

    def describe(self, signs: str) -> str:
        return (
            f"{_lag_text(self.lag)} within +-R T_s of the rudder; arcs {signs or '-'} (+R/-R "
            "ramps, the command delta +- R T_s; =+/=- the command held at +/-delta_max, the "
            "rudder approaching it; i interior)"
        )

    def arc_json(self, model, a) -> dict:
        """``type`` ``delta_c=+delta_max`` / ``delta_c=-delta_max`` (a command arc),
        ``delta_dot=+rate`` / ``delta_dot=-rate`` (a ramp, the command delta +- R T_s) or
        ``interior``; ``command_deg`` (None where it moves with the rudder) and
        ``delta_dot_deg_s`` (None where the rudder approaches the command)."""
        if not a.sign:
            return _INTERIOR.copy()
        if a.bound:
            return _command_arc(model, a)
        sign = "+" if a.sign > 0 else "-"
        rate = deg(a.sign * self.rate)
        return {"type": f"delta_dot={sign}rate", "command_deg": None, "delta_dot_deg_s": rate}

    def direct_bound(self, model, found, h: float, T: float) -> tuple[float, str]:
        """The rate-limited rudder's bound plus R T_s h / (2 delta_max) per command arc: the
        direct method's approach to the command bound is the implicit Euler step of the lag,
        short of the exponential by a rudder area up to R T_s h / 2 (|sigma| delta_max <= 1)."""
        bound, extra = RateLimited.direct_bound(self, model, found, h, T)
        held = sum(1 for a in found if a.bound)
        bound += held * self.rate * self.lag * h / (2.0 * model.delta_max)
        return bound, extra + " + (command arcs) R T_s h / (2 delta_max)"

    def replay_command(self, model, u: float, held: bool) -> float:
        """The command on a command arc; on a ramp the bound of its side: the simulator
        saturates the servo's rate inside RK4, so a command farther than R T_s is approached at
        exactly R, which is the ramp (it ends where the command arc begins, at a node)."""
        return u if held else math.copysign(model.delta_max, u)


_INTERIOR = {"type": "interior", "command_deg": None, "delta_dot_deg_s": None}


def _command_arc(model, a) -> dict:
    """The JSON keys of an arc on which the command is held at a.sign * delta_max."""
    sign = "+" if a.sign > 0 else "-"
    command = deg(a.sign * model.delta_max)
    return {"type": f"delta_c={sign}delta_max", "command_deg": command, "delta_dot_deg_s": None}


def _lag_text(lag: float) -> str:
    return f"servo lag T_s = {lag:g} s, the rudder a state, control the command"


def command_side(ev, rudder) -> dict[str, Check]:
    """``command_side`` and ``command_at_bound`` of a lagged rudder (the module docstring)."""
    from sptoc.laws.rudder_rate import servo_command_bounds

    traj, model = ev.traj, ev.model
    fixed = ev.counted & ev.fixed
    side = np.sign(traj.u)  # the end of the feasible interval the arc's command sits at
    mu = -side * ev.sigma  # the multiplier (density) of the bound the command sits at
    sel = fixed & ev.away
    frac = float(np.mean(mu[sel] > 0.0)) if sel.any() else 1.0
    out = {
        "command_side": Check(
            frac,
            0.0,
            frac >= 1.0,
            "fraction of the arcs' intervals (away from the switches) on which the command sits "
            "at the end of its feasible interval that minimises H: side = -sign(lambda_delta / "
            "T_s), the multiplier of the active bound -side lambda_delta / T_s > 0",
        )
    }
    worst = 0.0
    k = np.flatnonzero(fixed)
    for nodes in (k, k + 1):  # both ends of each interval
        d = traj.x[model.rudder, nodes]
        lo, hi = servo_command_bounds(NUMPY, d, rudder.lag, model.delta_max, rudder.command_rate())
        command = rudder.commands(ev, k, d)
        end = np.where(side[k] > 0, hi, lo)
        worst = max(worst, float(np.max(np.abs(command - end), initial=0.0)) / model.delta_max)
    out["command_at_bound"] = at_most(
        worst,
        1e-7,
        "max |delta_c - end of [max(-delta_max, delta - R T_s), min(delta_max, delta + R T_s)]| "
        "/ delta_max at the nodes of the arcs (IPOPT's bound relaxation 1e-8 relative)",
    )
    return out


#: tolerance of ``mixed_constraint_multiplier``: IPOPT stops with each complementarity product
#: below its tol (1e-8, :data:`sptoc.verify.phases.TOL_FREE`, times max(1, mean |multiplier| /
#: 100); a product is the same in the rows' scaling and in the model's), here with 100x margin
MIXED_TOL = 1e-6


def mixed_constraint_multipliers(ev) -> dict[str, Check]:
    """``mixed_constraint_multiplier`` of a lagged, rate-limited model with free intervals: the
    NLP's multipliers mu of the mixed constraint -1 <= (delta + w) / delta_max <= 1 at each free
    interval's right node (:attr:`sptoc.verify.phases.Trajectory.mu`, > 0 on the upper bound)
    obey complementarity: the multiplier times the slack to the bound its sign names, |mu|
    delta_max (1 - sign(mu) (delta + w) / delta_max), vanishes (a multiplier on the wrong side,
    or away from the bound, is a violation). The value is the largest product; tolerance
    :data:`MIXED_TOL`. Empty when the model has no free intervals. (A threshold on the command
    alone does not tell active from inactive: where the command approaches -delta_max within a
    few 1e-6 relative the multiplier is already ~1e-3: WL-3 30 deg, 3 V, 30 deg/s, T_s 0.05 s,
    adjusting.)"""
    traj, model = ev.traj, ev.model
    k = np.flatnonzero(~ev.fixed)
    if not k.size:
        return {}
    command = (traj.x[model.rudder, k + 1] + traj.u[k]) / model.delta_max
    product = np.abs(traj.mu) * model.delta_max * (1.0 - np.sign(traj.mu) * command)
    return {
        "mixed_constraint_multiplier": at_most(
            float(np.max(product)),
            MIXED_TOL,
            "free intervals: complementarity of the mixed constraint |delta_c| <= delta_max, "
            "max |mu| delta_max (1 - sign(mu) delta_c / delta_max)",
        )
    }
