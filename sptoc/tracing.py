"""The closed-loop sample traced on CasADi symbols: the program the compiled path rolls out.

The sample is the one the reference loop (:mod:`sptoc.reference`) runs
(:func:`sptoc.sampling.schedule` and :func:`sptoc.sampling.sample`), traced once on CasADi SX
symbols. Its state is

    z = (plant state x, controller state, psi_s0 (35), sample index k, the sensors' delay
         buffer)

and its parameters p are every number the plant and the controller hold (their float
attributes, lifted to symbols by :mod:`sptoc.lifting`: coefficients, thrust, K~, T~, gains, Ts,
a servo's rate limit and lag, ...) plus the run's schedule (k_step, k_dist, psi0, psi_target,
the disturbance) and the heading's resolution. The traced sample ``F(z, p[, w]) -> (z_next,
log)`` logs (psi, r, delta, u, psi_d, signals...) at t_k; with noisy sensors it takes the
sample's noise w (heading, yaw rate) as a third input, drawn up front
(:meth:`sptoc.runsetup.Setup.noise`).

Parameters are inputs, not constants of the code, so one trace serves every run of the same
structure (a sweep of steps, voltages, perturbations, disturbance times): :func:`traced` finds
a run's program by :func:`structure`, without tracing, and gives it this run's p. A number that
is not lifted (a table constant, a reading's choice) is part of the code: it is in the
structure, and in :attr:`Traced.key`, the sha256 of the generated C of F, by which the compiled
programs are shared (:func:`sptoc.fastpath.compiled`).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from sptoc import ops as O
from sptoc.errors import InputError
from sptoc.lifting import LIFTED_TYPES, Params
from sptoc.results import ROWS
from sptoc.runsetup import Setup
from sptoc.sampling import delay_buffer, measure, sample, schedule
from sptoc.vehicle import Vehicle


@dataclass(frozen=True)
class Traced:
    """A run's sample on symbols, ``step(z, p[, w]) -> (z_next, log)``, and the numbers of
    this run to call it with: ``p``, the state ``z0`` at t_0 and ``noise``, the run's w of every
    sample (None when ``step`` takes none). ``key`` names the program: the sha256 of the C
    source of ``step``."""

    step: object  # casadi.Function, SX
    p: np.ndarray
    z0: np.ndarray
    key: str  # sha256 of the C source of ``step``
    noise: np.ndarray | None = None


def trace(su: Setup) -> Traced:
    """Trace a run's closed-loop sample on SX symbols.

    Parameters
    ----------
    su : Setup
        The run (:func:`sptoc.runsetup.build`).

    Returns
    -------
    Traced
        Its sample F, its parameters p, its z at t_0 and its noise.

    Raises
    ------
    InputError
        When the run's controller cannot be traced (``Controller.traceable`` false).
    RuntimeError
        When the controller's signals do not match its ``signal_names`` (a bug).
    """
    import casadi as ca

    if not su.controller.traceable:
        raise InputError(
            f"the {su.controller.name} controller cannot be traced into the compiled loop; "
            "run it on the reference path"
        )
    C = O.casadi_ops()
    par = Params(ca)
    plant, ctrl = par.lift(su.plant, "plant"), par.lift(su.controller, "controller")
    k_dist = su.n + 1 if su.k_dist is None else su.k_dist
    k_step, k_dist, psi0, psi_target, dist_on, ts = (
        par(v) for v in (su.k_step, k_dist, su.psi0, su.psi_target, su.dist_r, su.ts)
    )
    resolution = None if su.sensors.quantisation == 0.0 else par(su.sensors.quantisation)

    x0 = su.plant.initial_state(su.psi0, su.r0)
    c0 = su.controller.initial_state(su.psi0)
    nx, nc, nb = len(x0), len(c0), 3 * su.sensors.delay
    z = ca.SX.sym("z", nx + nc + 2 + nb)
    x, cs = tuple(z[i] for i in range(nx)), tuple(z[nx + i] for i in range(nc))
    psi_s0_prev, k = z[nx + nc], z[nx + nc + 1]
    buffer = tuple(z[nx + nc + 2 + i] for i in range(nb))
    w = ca.SX.sym("w", 2) if su.sensors.noisy else None

    meas, buffer1 = measure(C, plant, x, None if w is None else (w[0], w[1]), resolution, buffer)
    psi_d, psi_s0, dist = schedule(
        C, k, k_step, k_dist, psi0, psi_target, meas[0], psi_s0_prev, dist_on
    )
    x1, cs1, d, sig = sample(
        C, plant, ctrl, x, cs, meas, k * ts, psi_d, psi_s0, dist, ts / su.substeps, su.substeps
    )
    z1 = ca.vertcat(*x1, *cs1, psi_s0, k + 1, *buffer1)
    log = ca.vertcat(x[plant.HEADING], x[plant.RATE], d, plant.surge(x), psi_d, *sig)
    if log.numel() != len(ROWS) + len(ctrl.signal_names):
        raise RuntimeError(f"{ctrl.name}: {len(sig)} signals for names {ctrl.signal_names}")
    unseen = unobserved(z, z1, log)
    z1 = ca.vertcat(*(z[i] if i in unseen else z1[i] for i in range(z.numel())))
    p = ca.vertcat(*par.symbols)
    ins, names = ([z, p], ["z", "p"]) if w is None else ([z, p, w], ["z", "p", "w"])
    step = ca.Function("sptoc_sample", ins, [z1, log], names, ["z_next", "log"])
    cg = ca.CodeGenerator("sptoc_sample", {"with_header": False})
    cg.add(step)
    key = hashlib.sha256(cg.dump().encode()).hexdigest()
    return Traced(step, np.asarray(par.values, dtype=float), initial(su), key, su.noise())


def initial(su: Setup) -> np.ndarray:
    """The state z of a run at t_0.

    Parameters
    ----------
    su : Setup
        The run.

    Returns
    -------
    numpy.ndarray
        The plant's and the controller's initial states, psi_s0 = psi0, k = 0 and the sensors'
        delay buffer, in the order of z.
    """
    x0 = su.plant.initial_state(su.psi0, su.r0)
    buffer = delay_buffer(su, x0)
    return np.array([*x0, *su.controller.initial_state(su.psi0), su.psi0, 0.0, *buffer])


def unobserved(z, z1, log) -> frozenset[int]:
    """The entries of the state that the log does not depend on, through any number of samples.

    On WL-3 these are the positions x, y, whose kinematics (the sin/cos of psi) feed nothing
    logged: the traced sample holds them constant instead of rolling them out, and every logged
    value stays the same to the bit.

    Parameters
    ----------
    z : casadi.SX
        The state's symbols.
    z1 : casadi.SX
        The next state, ``F(z)``.
    log : casadi.SX
        The logged values, ``L(z)``.

    Returns
    -------
    frozenset of int
        The indices of z that no logged value depends on (structurally: by the sparsity of the
        Jacobians, closed under the step).
    """
    import casadi as ca

    step = np.array(ca.DM(ca.jacobian_sparsity(z1, z), 1)) != 0  # step[i, j]: z1_i needs z_j
    seen = np.array(ca.DM(ca.jacobian_sparsity(log, z), 1)).any(axis=0)
    while True:
        more = seen | step[seen].any(axis=0)
        if (more == seen).all():
            break
        seen = more
    return frozenset(int(i) for i in np.flatnonzero(~seen))


#: id -> (vehicle, its token): a vehicle is frozen and every run of a sweep holds the same one
#: (sptoc.vehicle.load_vehicle's cache), so its ~1000-node token is made once per process
_VEHICLE_TOKENS: dict[int, tuple[Vehicle, object]] = {}


def _token(value):
    """What of ``value`` the traced program depends on, as a hashable value: every number that
    is not lifted (it is a constant of the code), every type, name and length. Floats of the
    lifted objects are left out (they are parameters): :func:`structure` walks them."""
    if isinstance(value, (bool, int, str, bytes, type(None))):
        return value
    if isinstance(value, Vehicle):
        hit = _VEHICLE_TOKENS.get(id(value))
        if hit is None or hit[0] is not value:
            hit = _VEHICLE_TOKENS[id(value)] = (
                value,
                (type(value).__qualname__, _token(vars(value))),
            )
        return hit[1]
    if isinstance(value, float):
        return ("float", value.hex())
    if isinstance(value, (tuple, list)):
        return (type(value).__name__, tuple(_token(v) for v in value))
    if isinstance(value, dict):
        return ("dict", tuple((_token(k), _token(v)) for k, v in value.items()))
    if isinstance(value, np.ndarray):
        return ("array", value.shape, value.dtype.str, hashlib.sha256(value.tobytes()).hexdigest())
    if callable(value) and hasattr(value, "__qualname__"):
        cells = tuple(_token(c.cell_contents) for c in getattr(value, "__closure__", None) or ())
        return ("fn", value.__module__, value.__qualname__, cells)
    if hasattr(value, "__dict__"):
        return (type(value).__qualname__, _token(vars(value)))
    return ("id", id(value))  # unknown: never shared (a miss, never a wrong hit)


def _walk(value, values: list) -> object:
    """The skeleton of ``value`` as :meth:`_Params.lift` sees it, its lifted floats appended
    to ``values`` in the order the trace lifts them."""
    if isinstance(value, float):
        values.append(value)
        return "p"
    if isinstance(value, tuple) and value and all(isinstance(v, float) for v in value):
        values.extend(value)
        return ("p", len(value))
    if isinstance(value, LIFTED_TYPES):  # the module too: two plug-ins may share a class name
        return (
            type(value).__module__,
            type(value).__qualname__,
            tuple((n, _walk(a, values)) for n, a in vars(value).items()),
        )
    return _token(value)


def structure(su: Setup) -> tuple[tuple, list[float]]:
    """A run's program structure and its parameters, without tracing.

    Parameters
    ----------
    su : Setup
        The run.

    Returns
    -------
    structure : tuple
        Hashable; equal structures trace to the same sample (every type, name, length and
        number that is not lifted).
    values : list of float
        The parameters p that :func:`trace` lifts, in its order.
    """
    values: list[float] = []
    key = (
        _walk(su.plant, values),
        _walk(su.controller, values),
        su.substeps,
        (su.sensors.noisy, su.sensors.quantisation == 0.0, su.sensors.delay),
        len(su.plant.initial_state(su.psi0, su.r0)),
        len(su.controller.initial_state(su.psi0)),
    )
    k_dist = su.n + 1 if su.k_dist is None else su.k_dist
    values += [float(v) for v in (su.k_step, k_dist, su.psi0, su.psi_target, su.dist_r, su.ts)]
    if su.sensors.quantisation != 0.0:
        values.append(float(su.sensors.quantisation))
    return key, values


#: structure -> the traced sample of the first Setup that had it (a sweep traces once)
_TRACES: dict[tuple, Traced] = {}


def traced(su: Setup) -> Traced:
    """:func:`trace` of a run, from this process's traces by :func:`structure`.

    Parameters
    ----------
    su : Setup
        The run.

    Returns
    -------
    Traced
        The sample of the first run of this structure, with this run's p, z0 and noise.

    Raises
    ------
    RuntimeError
        When the structure's parameter count differs from the trace's (a bug of
        :func:`structure`, not an input).
    """
    key, values = structure(su)
    hit = _TRACES.get(key)
    if hit is None:
        hit = _TRACES[key] = trace(su)
    p = np.asarray(values, dtype=float)
    if p.size != hit.p.size:  # the structure would have been wrong: a bug, not an input
        raise RuntimeError(f"structure of {su.scenario.name}: {p.size} != {hit.p.size} parameters")
    return Traced(hit.step, p, initial(su), hit.key, su.noise())
