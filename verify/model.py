"""A plant posed for the minimum-time heading OCP: :class:`HeadingModel` and its builders.

A :class:`HeadingModel` holds the dynamics as a CasADi function ``f(x, u)`` built by evaluating
a generated law (or ``Plant.rhs``) on CasADi symbols with :func:`sptoc.ops.casadi_ops`, so that
no equation is typed here; the initial state; how the heading error ``psi_e`` reads off the
state; which states vanish at the end ("at rest"); the rudder bound delta_max; and its rudder
model, ``steering`` (:mod:`sptoc.verify.rudders`), which decides what the control u is and what
its bound :attr:`HeadingModel.u_max` is.

- :func:`nomoto_model`: problem (8) on the first-order Nomoto model (4), state
  ``x = (psi_e, r)`` from ``(step, r0)`` to the origin, with :func:`sptoc.laws.toc.nomoto_rhs`;
  the ideal rudder.
- :func:`plant_model`: any :class:`sptoc.plants.Plant` (the WL-3 model (3) in particular), with
  exactly the right-hand side the controllers are simulated on. States that no derivative
  depends on and that carry no end condition (the position x, y) are dropped; the ideal rudder.
- :func:`rate_limited` (:mod:`sptoc.verify.rudders.rate`) and :func:`lagged`
  (:mod:`sptoc.verify.rudders.lag`): either of them with the rudder a state, rate-limited or
  following the simulator's servo.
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
from sptoc.verify.ops import smoothed_ops
from sptoc.verify.rudders.base import Rudder
from sptoc.verify.rudders.ideal import IDEAL
from sptoc.verify.rudders.lag import lagged
from sptoc.verify.rudders.rate import rate_limited

__all__ = [
    "ADJUSTING_BAND",
    "HeadingModel",
    "lagged",
    "nomoto_model",
    "plant_model",
    "rate_limited",
]

#: Fraction of the step that defines the paper's adjusting time (2 % error bound), the one the
#: simulator's metrics use.
ADJUSTING_BAND = BAND


@dataclass(frozen=True)
class HeadingModel:
    """Dynamics ``dx/dt = f(x, u)`` (SI units, radians) and the heading change to make."""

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
    #: CasADi ops -> f evaluated with them (a plant's right-hand side), or None when f is final
    f_of: Callable[[SimpleNamespace], ca.Function] | None = None
    #: the heading change whose 2 % band the adjusting time uses (rad; default: the initial
    #: error psi_e(x0), the step); a manoeuvre re-planned on its way keeps its step's band
    band_of: float | None = None
    #: how far past the target the band phase may go (rad; default: the band): a planner that
    #: limits its overshoot (sptoc.verify.nmpc) sets it below the band
    overshoot: float | None = None
    #: the rudder model (:mod:`sptoc.verify.rudders`): the paper's ideal rudder by default
    steering: Rudder = IDEAL

    @property
    def nx(self) -> int:
        return len(self.state_names)

    @property
    def u_max(self) -> float:
        """Bound of the control (the rudder's :meth:`~sptoc.verify.rudders.base.Rudder.u_max`)."""
        return self.steering.u_max(self)

    @property
    def rudder(self) -> int | None:
        """Index of the rudder state (the last one) when the rudder is a state, else None."""
        return self.nx - 1 if self.steering.has_state else None

    @property
    def max_step(self) -> float:
        """The largest RK4 step of the refinement: T/5 (T the Nomoto time constant)."""
        return self.nomoto_KT[1] / 5.0

    @property
    def lag_step(self) -> float:
        """The largest RK4 step where the rudder follows a held command (s; :attr:`max_step`
        without a lag)."""
        return self.steering.lag_step(self)

    def commanded(self, phases, phase_of) -> np.ndarray:
        """Per interval: whether it integrates the rudder's ``f_command`` (a command arc)."""
        return self.steering.commanded(phases, phase_of)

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
        held (``command``: the rudder's ``f_command``, the control the command itself)."""
        f = self.steering.f_command if command else self.f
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
        ``command``: per interval, whether the control is the command itself (the rudder's
        ``f_command``)."""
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
