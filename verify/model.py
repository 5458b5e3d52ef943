"""A plant posed for the minimum-time heading OCP.

A :class:`HeadingModel` holds the dynamics as a CasADi function ``f(x, delta)`` built by
evaluating a generated law (or ``Plant.rhs``) on CasADi symbols with :func:`sptoc.ops.casadi_ops`,
so that no equation is typed here. It also holds the initial state, how the heading error
``psi_e`` reads off the state, which states must vanish at the end ("at rest") and the rudder
bound.

- :func:`nomoto_model`: problem (8) on the first-order Nomoto model (4), state
  ``x = (psi_e, r)`` from ``(step, r0)`` to the origin, with :func:`sptoc.laws.toc.nomoto_rhs`.
- :func:`plant_model`: any :class:`sptoc.plants.Plant` (the WL-3 model (3) in particular), with
  exactly the right-hand side the controllers are simulated on. States that no derivative
  depends on and that carry no end condition (the position x, y) are dropped.
- :func:`rate_limited`: either of them with a rate-limited rudder: the rudder angle delta becomes
  the last state, the control is its rate delta_dot, |delta_dot| <= rate, |delta| <= delta_max,
  and delta = 0 at the start and at the end.
- :func:`lagged`: either of them with the simulator's servo lag (and optionally its rate limit):
  the rudder is the last state, following the command delta_c, T_s delta_dot = delta_c - delta
  (generated ``servo_lag``), |delta_c| <= delta_max, and with a rate limit the mixed constraint
  |delta_c - delta| <= R T_s (exact: ``derivations/rudder_rate.py``, ``command_interval``).

The *control* of a model is the rudder delta (bound ``delta_max``), on a rate-limited model the
rudder rate delta_dot (bound ``rudder_rate``), on a lagged model the command delta_c (bound
``delta_max``), held by the transcription as its offset from the rudder, delta_c - delta (bound
R T_s), when the lag is rate-limited: :attr:`HeadingModel.u_max` is its bound.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from types import SimpleNamespace

import casadi as ca
import numpy as np

from sptoc.errors import InputError
from sptoc.metrics import BAND
from sptoc.ops import casadi_ops
from sptoc.verify.ops import smoothed_ops, unclipped_ops

#: Fraction of the step that defines the paper's adjusting time (2 % error bound), the one the
#: simulator's metrics use.
ADJUSTING_BAND = BAND


@dataclass(frozen=True)
class HeadingModel:
    """Dynamics ``dx/dt = f(x, delta)`` (SI units, radians) and the heading change to make."""

    plant: str
    state_names: tuple[str, ...]
    f: ca.Function
    x0: np.ndarray
    #: psi_e = error_offset + error_sign * x[heading]
    heading: int
    #: index of the yaw rate
    rate: int
    error_sign: float
    error_offset: float
    #: indices of the states that are zero at the end (yaw rate; and sway velocity for WL-3)
    rest: tuple[int, ...]
    delta_max: float
    #: Nomoto (K, T) used for the bang-bang initial guess (the plant's own for the Nomoto plant)
    nomoto_KT: tuple[float, float]
    #: plant parameters for the JSON output
    params: dict = field(default_factory=dict)
    #: when f has |x|: widths (one per state, SI) -> the same model with |x| smoothed
    smoothed: Callable[[np.ndarray], HeadingModel] | None = None
    #: the rudder rate limit (rad/s) of a rate-limited model (see :func:`rate_limited`), or None
    #: when the control is the rudder itself (the paper's ideal rudder)
    rudder_rate: float | None = None
    #: CasADi ops -> f evaluated with them (a plant's right-hand side), or None when f is final
    f_of: Callable[[SimpleNamespace], ca.Function] | None = None
    #: the heading change whose 2 % band the adjusting time uses (rad; default: the initial
    #: error psi_e(x0), the step); a manoeuvre re-planned on its way keeps its step's band
    band_of: float | None = None
    #: how far past the target the band phase may go (rad; default: the band): a planner that
    #: limits its overshoot (sptoc.verify.nmpc) sets it below the band
    overshoot: float | None = None
    #: the servo lag T_s (s) of a lagged model (see :func:`lagged`), or None
    servo_lag: float | None = None
    #: on a lagged, rate-limited model: the dynamics under the command itself, f_command(x,
    #: delta_c), for the arcs on which the command is held at +-delta_max (``f`` takes the
    #: command's offset from the rudder); None otherwise
    f_command: ca.Function | None = None

    @property
    def nx(self) -> int:
        return len(self.state_names)

    @property
    def u_max(self) -> float:
        """Bound of the control: the rudder rate limit, delta_max when the control is the
        rudder or the command of a lag, R T_s when it is the command's offset from the rudder
        (a lag with a rate limit)."""
        if self.servo_lag is not None:
            return self.delta_max if self.rudder_rate is None else self.rudder_rate * self.servo_lag
        return self.delta_max if self.rudder_rate is None else self.rudder_rate

    @property
    def rudder(self) -> int | None:
        """Index of the rudder state (the last one) of a rate-limited or lagged model, else
        None."""
        return None if self.rudder_rate is None and self.servo_lag is None else self.nx - 1

    @property
    def ramp_time(self) -> float:
        """The time the rate-limited rudder takes from amidships to delta_max, delta_max / R."""
        return self.delta_max / self.rudder_rate

    @property
    def command_entry(self) -> float:
        """On a lagged, rate-limited model: the rudder |delta| = delta_max - R T_s at which a
        ramp meets the command bound (where the feasible interval's end delta + R T_s, generated
        ``servo_command_bounds``, reaches delta_max) and the command arc begins."""
        return self.delta_max - self.rudder_rate * self.servo_lag

    @property
    def max_step(self) -> float:
        """The largest RK4 step of the refinement: T/5 (T the Nomoto time constant)."""
        return self.nomoto_KT[1] / 5.0

    @property
    def lag_step(self) -> float:
        """The largest RK4 step where the rudder follows a held command (the lag's pole -1/T_s
        resolved): T_s / :data:`LAG_STEPS`, at most :attr:`max_step`; :attr:`max_step` on a
        model without a lag."""
        if self.servo_lag is None:
            return self.max_step
        return min(self.max_step, self.servo_lag / LAG_STEPS)

    def commanded(self, phases, phase_of) -> np.ndarray:
        """Per interval: whether it integrates ``f_command`` (a command arc of a lagged,
        rate-limited model)."""
        if self.f_command is None:
            return np.zeros(len(phase_of), dtype=bool)
        return np.array([phases[p].hold is not None for p in phase_of], dtype=bool)

    def rudder_at_nodes(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The rudder angle at the nodes of a trajectory (states x at the nodes, control u on
        the intervals): the rudder state, or the control held from each node to the next."""
        return x[self.rudder] if self.rudder is not None else np.append(u, u[-1])

    @property
    def step(self) -> float:
        """psi_e(0), rad."""
        return float(self.psi_e(self.x0))

    @property
    def band(self) -> float:
        """The 2 % band of the adjusting time, rad."""
        return ADJUSTING_BAND * abs(self.step if self.band_of is None else self.band_of)

    @property
    def rate_band(self) -> float:
        """The yaw-rate band of the rest box: 2 % of the full-rudder yaw rate K delta_max, rad/s."""
        return ADJUSTING_BAND * self.nomoto_KT[0] * self.delta_max

    def psi_e(self, x):
        """Heading error of a state (NumPy: the last axis, or rows of a (nx, n) array)."""
        x = np.asarray(x, dtype=float)
        return self.error_offset + self.error_sign * x[self.heading]

    def band_bounds(self, band: float) -> tuple[float, float]:
        """Bounds on x[heading] of a band phase: |psi_e| <= band, and at most ``overshoot``
        past the target (on the side opposite to the initial error)."""
        past = band if self.overshoot is None else min(band, self.overshoot)
        towards = self.step if self.band_of is None else self.band_of
        lo, hi = (-past, band) if towards > 0 else (-band, past)
        return self.heading_bounds(lo, hi)

    def heading_bounds(self, lo: float, hi: float) -> tuple[float, float]:
        """Bounds on x[heading] equivalent to lo <= psi_e <= hi."""
        a = (lo - self.error_offset) / self.error_sign
        b = (hi - self.error_offset) / self.error_sign
        return min(a, b), max(a, b)

    @property
    def affine_in_rudder(self) -> bool:
        """Whether f is affine in the rudder (then H is linear in it and the optimum is bang-bang).

        Checked numerically: the second difference in delta over (-delta_max/2, 0, delta_max/2)
        vanishes at the initial state and at perturbed states.
        """
        rng = np.random.default_rng(0)
        dm = self.u_max / 2
        for k in range(4):
            spread = np.maximum(np.abs(self.x0), 0.1)
            x = self.x0 + (0.1 * k) * rng.standard_normal(self.nx) * spread
            second = self.f(x, dm) - 2 * self.f(x, 0.0) + self.f(x, -dm)
            first = self.f(x, dm) - self.f(x, -dm)
            if float(ca.norm_inf(second)) > 1e-9 * max(float(ca.norm_inf(first)), 1e-300):
                return False
        return True

    def rk4(self, substeps: int = 1, command: bool = False) -> ca.Function:
        """``F(x, u, h)``: ``substeps`` classical RK4 steps of length h/substeps, the control u
        held (``command``: ``f_command``'s, the command itself)."""
        f = self.f_command if command else self.f
        x = ca.SX.sym("x", self.nx)
        d = ca.SX.sym("delta")
        h = ca.SX.sym("h")
        dt = h / substeps
        y = x
        for _ in range(substeps):
            k1 = f(y, d)
            k2 = f(y + dt / 2 * k1, d)
            k3 = f(y + dt / 2 * k2, d)
            k4 = f(y + dt * k3, d)
            y = y + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return ca.Function("F", [x, d, h], [y])

    def simulate(
        self,
        control: np.ndarray,
        h: np.ndarray,
        substeps: int = 4,
        command: np.ndarray | None = None,
    ) -> np.ndarray:
        """States at the nodes of a piecewise-constant control, shape (nx, len(control) + 1);
        ``command``: per interval, whether the control is the command itself (``f_command``)."""
        steps = [self.rk4(substeps)]
        if command is not None and np.any(command):
            steps.append(self.rk4(substeps, command=True))
        flags = np.zeros(len(control), dtype=int) if command is None else np.asarray(command, int)
        xs = [self.x0]
        for d, hk, k in zip(control, h, flags, strict=True):
            xs.append(np.asarray(steps[k](xs[-1], d, hk)).ravel())
        return np.array(xs).T


def _vector_function(nx: int, exprs_of) -> tuple[ca.SX, ca.SX, ca.SX]:
    x = ca.SX.sym("x", nx)
    d = ca.SX.sym("delta")
    return x, d, ca.vertcat(*exprs_of(x, d))


def nomoto_model(
    K: float, T: float, delta_max: float, step: float, r0: float = 0.0, params: dict | None = None
) -> HeadingModel:
    """Problem (8): Nomoto (4) in x = (psi_e, r), from (step, r0) to the origin.

    ``nomoto_rhs`` gives (d psi/dt, dr/dt); with psi_e = psi_d - psi, d psi_e/dt = -d psi/dt.
    """
    from sptoc.laws.toc import nomoto_rhs

    _check(
        K > 0 and T > 0 and math.isfinite(K) and math.isfinite(T),
        f"Nomoto K and T must be positive and finite (got K={K!r}, T={T!r})",
    )
    _check_step(step)
    ops = casadi_ops()

    def rhs(x, d):
        dpsi, dr = nomoto_rhs(ops, x[1], d, K, T)
        return -dpsi, dr

    x, d, dx = _vector_function(2, rhs)
    return HeadingModel(
        plant="nomoto",
        state_names=("psi_e", "r"),
        f=ca.Function("f", [x, d], [dx]),
        x0=np.array([step, r0]),
        heading=0,
        rate=1,
        error_sign=1.0,
        error_offset=0.0,
        rest=(1,),
        delta_max=delta_max,
        nomoto_KT=(K, T),
        params=dict(params or {}),
    )


def plant_model(
    plant,
    step: float,
    nomoto_KT: tuple[float, float],
    params: dict | None = None,
    x0: np.ndarray | None = None,
) -> HeadingModel:
    """The OCP on a :class:`sptoc.plants.Plant`: its own ``rhs`` with the disturbance off.

    The heading change is ``psi: psi0 -> psi0 + step`` from ``x0`` (default the plant's
    ``initial_state(0)``); at the end the yaw rate and, if the plant has one, the sway velocity
    are zero. ``nomoto_KT`` is only used for the initial guess. When the right-hand side has
    |.| (the r|r|, v|v|, |v|r terms of (3)), :attr:`HeadingModel.smoothed` builds the twin with
    |x| replaced by x tanh(x / eps) for the Pontryagin certificate (see
    :mod:`sptoc.verify.optimum`).
    """
    _check_step(step)
    names = tuple(plant.state_names)
    full0 = np.asarray(plant.initial_state(0.0) if x0 is None else x0, dtype=float)
    rest_names = [n for n in ("v", "r") if n in names]
    xf = ca.SX.sym("x", len(names))
    d = ca.SX.sym("delta")
    exact = ca.vertcat(*_as_list(plant.rhs(casadi_ops(), xf, d, 0.0)))
    required = {plant.HEADING, plant.RATE, *(names.index(n) for n in rest_names)}
    keep = _needed_states(xf, exact, required)
    dropped = [i for i in range(len(names)) if i not in keep]

    def reduced(dx):
        if dropped:
            dx = ca.substitute(dx, ca.vertcat(*[xf[i] for i in dropped]), ca.DM.zeros(len(dropped)))
        return ca.Function("f", [xf[keep], d], [dx[keep]])

    def f_on(ops) -> ca.Function:
        return reduced(ca.vertcat(*_as_list(plant.rhs(ops, xf, d, 0.0))))

    kept = tuple(names[i] for i in keep)
    model = HeadingModel(
        plant=getattr(plant, "name", "plant"),
        state_names=kept,
        f=reduced(exact),
        x0=full0[keep],
        heading=kept.index(names[plant.HEADING]),
        rate=kept.index(names[plant.RATE]),
        error_sign=-1.0,
        error_offset=float(full0[plant.HEADING] + step),
        rest=tuple(kept.index(n) for n in rest_names),
        delta_max=float(plant.delta_max),
        nomoto_KT=nomoto_KT,
        params=dict(params or {}),
        f_of=f_on,
    )
    probe: list = []
    plant.rhs(smoothed_ops(xf, np.ones(len(names)), probe), xf, d, 0.0)
    if not probe:
        return model

    def smoothed(widths: np.ndarray) -> HeadingModel:
        full = np.full(len(names), float(np.min(widths)))
        full[keep] = widths

        def f_smooth(ops) -> ca.Function:
            return f_on(smoothed_ops(xf, full, base=ops))

        return replace(model, f=f_smooth(casadi_ops()), smoothed=None, f_of=f_smooth)

    return replace(model, smoothed=smoothed)


#: The slowest rudder :func:`rate_limited` accepts: from amidships to delta_max in this many
#: Nomoto time constants T (beyond, the manoeuvre's horizon is so long in T that the guess's
#: fixed-step integration, T / 5 at most, would need far more steps than it takes).
SLOWEST_RUDDER = 1000.0


def rate_limited(model: HeadingModel, rate: float) -> HeadingModel:
    """``model`` with a rate-limited rudder: state (x, delta), control delta_dot.

    dx/dt = f(x, delta), d delta/dt = delta_dot, |delta_dot| <= rate (rad/s), |delta| <=
    delta_max; delta = 0 at the start (the vehicle at rest with the rudder amidships) and at the
    end (it is one of the rest states: with the rudder still deflected the vehicle would turn
    on). The smoothed twin, when ``model`` has one, is the rate-limited twin of its twin.

    A plant clips the rudder to +-delta_max (``Plant.rhs``); here the OCP bounds the rudder
    state itself, so that clip is the identity on every admissible state, but its kink sits
    exactly on the arcs where the rudder is held at its bound (there CasADi differentiates it as
    1/2, or 0 a rounding error beyond). So the plant is evaluated without it
    (:func:`unclipped_ops`).
    """
    _check_rate(model, rate)
    _check(model.rudder_rate is None, "the model's rudder is rate-limited already")
    n = model.nx
    x, u = ca.SX.sym("x", n + 1), ca.SX.sym("delta_dot")
    plant_f = model.f if model.f_of is None else model.f_of(unclipped_ops(model.delta_max))
    f = ca.Function("f", [x, u], [ca.vertcat(plant_f(x[:n], x[n]), u)])
    return _with_rudder(
        model,
        f,
        lambda twin: rate_limited(twin, rate),
        {"rudder_rate_max_deg_s": math.degrees(rate)},
        rudder_rate=float(rate),
    )


def _check_rate(model: HeadingModel, rate) -> None:
    """InputError unless ``rate`` (rad/s) is a rudder rate limit the OCP can solve with."""
    _check(
        isinstance(rate, (int, float)) and math.isfinite(rate) and rate > 0,
        f"the rudder rate limit must be a positive, finite number (got {rate!r} rad/s)",
    )
    T = model.nomoto_KT[1]
    _check(
        model.delta_max / rate <= SLOWEST_RUDDER * T,
        f"the rudder rate limit {math.degrees(rate):g} deg/s is too slow for the OCP: the rudder "
        f"must reach delta_max within {SLOWEST_RUDDER:g} Nomoto time constants "
        f"(at least {math.degrees(model.delta_max / (SLOWEST_RUDDER * T)):.3g} deg/s)",
    )


def _with_rudder(model: HeadingModel, f, twin, params: dict, **fields) -> HeadingModel:
    """``model`` with the rudder delta as its last state: right-hand side ``f`` of (x, delta),
    delta = 0 at the start and among the rest states, ``params`` added to its parameters, the
    smoothed twin ``twin(model's twin)`` when ``model`` has one, and the other ``fields``."""
    n = model.nx
    smoothed = None
    if model.smoothed is not None:

        def smoothed(widths: np.ndarray) -> HeadingModel:
            return twin(model.smoothed(np.asarray(widths)[:n]))

    return replace(
        model,
        state_names=(*model.state_names, "delta"),
        f=f,
        x0=np.append(model.x0, 0.0),
        rest=(*model.rest, n),
        params={**model.params, **params},
        smoothed=smoothed,
        f_of=None,
        **fields,
    )


#: RK4 steps per servo lag T_s where the rudder follows a held command (see
#: :attr:`HeadingModel.lag_step`): the amplification of RK4 at h / T_s = 1/8 matches e^(-1/8)
#: to 2.8e-7 relative (1e-5 at 1/4), and the transient it errs on decays within a few T_s.
LAG_STEPS = 8


def lagged(model: HeadingModel, lag: float, rate: float | None = None) -> HeadingModel:
    """``model`` (the ideal rudder) with the simulator's servo: state (x, delta), the rudder
    following the command delta_c, T_s delta_dot = delta_c - delta (generated ``servo_lag``),
    |delta_c| <= delta_max; delta = 0 at the start and at the end (a rest state).

    Without a rate limit the control is the command. With the rate limit ``rate`` (rad/s) the
    command is also bound by |delta_c - delta| <= R T_s (the saturated servo's rates exactly,
    ``derivations/rudder_rate.py``), and the transcription holds the command as its offset from
    the rudder, w = delta_c - delta, |w| <= R T_s (the rudder then ramps at w / T_s; a ramp at
    the rate limit is w = +-R T_s), with |delta + w| <= delta_max the mixed constraint; on an arc
    where the command sits at +-delta_max it holds the command itself (``f_command``). The
    smoothed twin, when ``model`` has one, is the lagged twin of its twin. The plant is
    evaluated without its rudder clip, as in :func:`rate_limited` (the rudder stays within
    +-delta_max by itself)."""
    _check(
        isinstance(lag, (int, float)) and math.isfinite(lag) and lag > 0,
        f"the servo lag must be a positive, finite number (got {lag!r} s)",
    )
    _check(model.rudder is None, "the model's rudder is rate-limited or lagged already")
    if rate is not None:
        _check_rate(model, rate)
    from sptoc.laws.rudder_rate import servo_lag

    n = model.nx
    ops = casadi_ops()
    x, u = ca.SX.sym("x", n + 1), ca.SX.sym("u")
    plant_f = model.f if model.f_of is None else model.f_of(unclipped_ops(model.delta_max))

    def rhs(command):
        return ca.vertcat(plant_f(x[:n], x[n]), servo_lag(ops, command, x[n], float(lag)))

    if rate is None:
        f, f_command = ca.Function("f", [x, u], [rhs(u)]), None
    else:
        f = ca.Function("f", [x, u], [rhs(x[n] + u)])
        f_command = ca.Function("f_command", [x, u], [rhs(u)])
    extra = {"servo_lag_s": float(lag)}
    if rate is not None:
        extra["rudder_rate_max_deg_s"] = math.degrees(rate)
    return _with_rudder(
        model,
        f,
        lambda twin: lagged(twin, lag, rate),
        extra,
        rudder_rate=None if rate is None else float(rate),
        servo_lag=float(lag),
        f_command=f_command,
    )


def _needed_states(x: ca.SX, dx: ca.SX, required: set[int]) -> list[int]:
    """Indices of the states to keep: the required ones and all they depend on (fixed point)."""
    n = x.numel()
    dep = [[j for j in range(n) if ca.depends_on(dx[i], x[j])] for i in range(n)]
    keep = set(required)
    while True:
        grown = keep | {j for i in keep for j in dep[i]}
        if grown == keep:
            return sorted(keep)
        keep = grown


def _as_list(v):
    if isinstance(v, (ca.SX, ca.MX)):
        return [v[i] for i in range(v.numel())]
    return list(v)


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise InputError(message)


def _check_step(step: float) -> None:
    _check(
        math.isfinite(step) and step != 0.0,
        f"the heading step must be a finite, non-zero angle (got {step!r} rad)",
    )
    _check(
        abs(step) <= math.pi,
        "the heading step must be at most 180 deg in magnitude "
        "(a larger command is the shorter turn the other way)",
    )
