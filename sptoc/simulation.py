"""The sampled-data closed loop (reference path): controller every Ts, rudder held, plant by RK4.

At each sample t_k = k Ts (k = 0..n, n = round(duration / Ts)):

1. the setpoint: psi_d = psi0 before the step sample k_step = round(t_step / Ts), psi0 + step
   from it; psi_s0 (35) is the measured heading at the sample where psi_d changes;
2. the controller's ``step`` with the measured heading, surge speed and yaw rate (exact
   measurements: the paper has no sensor model);
3. the optional rudder rate limit: the held rudder moves at most ``rate Ts`` per sample;
4. the plant integrated over [t_k, t_k+1) by ``substeps`` classical RK4 steps with the rudder
   and the disturbance held (tau_rd = b (dist_deg) from the sample round(dist_t / Ts) on, b = K/T
   of the plant at its speed, :attr:`sptoc.plants.Plant.b_nominal`).

:func:`build` turns a :class:`~sptoc.scenarios.Scenario` into a :class:`Setup` (plant, controller,
sample indices) and checks everything that needs the plant: the propeller's voltage range and
Ts against the plant's time constant. ``simulate(..., path="fast")`` hands the same Setup to the
compiled path in :mod:`sptoc.fastpath`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from sptoc import ops as O
from sptoc.controllers import Controller, Design, make_controller
from sptoc.errors import InputError
from sptoc.nomoto import check_vehicle
from sptoc.plants import Plant, make_plant, nominal_nomoto
from sptoc.results import Result
from sptoc.sampling import sample, schedule
from sptoc.scenarios import Scenario
from sptoc.units import rad
from sptoc.vehicle import load_vehicle

PATHS = ("reference", "fast")


@dataclass(frozen=True)
class Setup:
    """A scenario made concrete: everything the loop needs, in SI units and sample indices."""

    scenario: Scenario
    vehicle: object
    plant: Plant
    controller: Controller
    n: int  # samples t_0..t_n
    ts: float
    substeps: int
    psi0: float  # initial heading (rad)
    r0: float  # initial yaw rate (rad/s)
    psi_target: float  # psi_d after the step (rad, psi0 + step as given)
    step: float  # the step wrapped to (-pi, pi] (rad)
    k_step: int
    k_dist: int | None  # first sample with the disturbance on (None: none in the run)
    dist_r: float  # the disturbance when on (rad/s^2)
    rate_step: float | None  # largest rudder change per sample (rad), None: no rate limit
    k_end: int  # end (exclusive) of the step-response window


def build(scenario: Scenario) -> Setup:
    """Check a scenario and build its plant and controller (InputError on bad input)."""
    sc = scenario.check()
    vehicle = load_vehicle(sc.vehicle)
    check_vehicle(vehicle)  # the controllers' assumptions on the vehicle (InputError if not)
    if sc.speed_m_s is not None:
        vehicle.check_speed(sc.speed_m_s, "the scenario's speed_m_s")
    plant = make_plant(sc.plant, vehicle, sc.volt, sc.readings, speed=sc.speed_m_s)
    if sc.ts > plant.T:
        raise InputError(
            f"Ts = {sc.ts:g} s is larger than the plant's time constant "
            f"T = {plant.T:.4g} s at this speed; choose a smaller --ts"
        )
    K0, T0 = nominal_nomoto(vehicle)
    design = Design.perturbed(
        K0,
        T0,
        sc.b_scale,
        sc.T_scale,
        u0=vehicle.u0,
        delta_max=vehicle.delta_max,
        ts=sc.ts,
        self_tuning=sc.self_tuning,
        readings=sc.readings,
    )
    controller = make_controller(sc.controller, design)
    n = int(round(sc.duration / sc.ts))
    k_step = int(round(sc.t_step / sc.ts))
    k_dist = int(round(sc.dist_t / sc.ts)) if sc.disturbance else None
    if k_dist is not None and k_dist > n:
        k_dist = None
    k_end = k_dist if k_dist is not None and k_dist > k_step + 1 else n + 1
    psi0 = rad(sc.psi0_deg)
    rate = None if sc.rudder_rate_max_deg_s is None else rad(sc.rudder_rate_max_deg_s) * sc.ts
    return Setup(
        sc,
        vehicle,
        plant,
        controller,
        n,
        sc.ts,
        sc.substeps,
        psi0,
        rad(sc.r0_deg_s),
        psi0 + rad(sc.step_deg),
        rad(math.remainder(sc.step_deg, 360.0)),
        k_step,
        k_dist,
        plant.b_nominal * rad(sc.dist_deg),
        rate,
        k_end,
    )


def run_reference(su: Setup, progress=None) -> Result:
    """The readable per-sample loop on floats (sptoc.ops.FLOAT).

    Each sample is :func:`sptoc.sampling.schedule` and :func:`sptoc.sampling.sample`, the very
    functions the compiled path traces (one semantics for both paths). The last sample's plant
    step is computed and dropped (the run ends at t_n).
    """
    start = time.perf_counter()
    F = O.FLOAT
    plant, ctrl = su.plant, su.controller
    H, R, surge = plant.HEADING, plant.RATE, plant.surge
    n, ts, h, subs = su.n, su.ts, su.ts / su.substeps, su.substeps
    k_step, k_dist = su.k_step, (su.n + 1 if su.k_dist is None else su.k_dist)
    psi0, psi_target, dist_on, rate = su.psi0, su.psi_target, su.dist_r, su.rate_step
    x = plant.initial_state(su.psi0, su.r0)
    cs = ctrl.initial_state(su.psi0)
    psi_s0 = su.psi0
    d = 0.0
    X, D, PD, S = [], [], [], []
    every = max(1, n // 100)
    for k in range(n + 1):
        psi_d, psi_s0, dist = schedule(
            F, k, k_step, k_dist, psi0, psi_target, x[H], psi_s0, dist_on
        )
        X.append(x)
        x, cs, d, sig = sample(F, plant, ctrl, x, cs, d, k * ts, psi_d, psi_s0, dist, rate, h, subs)
        D.append(d)
        PD.append(psi_d)
        S.append(sig)
        if progress is not None and k % every == 0:
            progress(k / n)
    Xa = np.asarray(X, dtype=float)
    Sa = np.asarray(S, dtype=float).reshape(len(S), len(ctrl.signal_names))
    return Result(
        scenario=su.scenario,
        t=np.arange(n + 1) * ts,
        psi=Xa[:, H],
        r=Xa[:, R],
        delta=np.asarray(D),
        u=np.asarray([surge(xk) for xk in X], dtype=float),
        psi_d=np.asarray(PD),
        signals={name: Sa[:, i] for i, name in enumerate(ctrl.signal_names)},
        plant=dict(plant.describe(), controller=ctrl.name),
        step=su.step,
        k_step=su.k_step,
        k_end=su.k_end,
        k_dist=su.k_dist,
        path="reference",
        elapsed_s=time.perf_counter() - start,
    )


def simulate(scenario: Scenario, path: str = "reference", progress=None) -> Result:
    """Run one scenario (its sweep is ignored: see :func:`simulate_runs`).

    ``progress``: optional callable taking the fraction done (0..1).
    """
    if path not in PATHS:
        raise InputError(f"unknown simulation path {path!r}; choose one of: {', '.join(PATHS)}")
    if path == "fast":
        try:
            from sptoc.fastpath import simulate_fast
        except ModuleNotFoundError as exc:
            if exc.name != "sptoc.fastpath":
                raise
            raise InputError(
                "the fast simulation path is not installed (sptoc/fastpath.py); "
                "use --path reference"
            ) from None
        return simulate_fast(scenario, progress=progress)
    return run_reference(build(scenario), progress)


def simulate_runs(scenario: Scenario, path: str = "reference", progress=None) -> list[Result]:
    """Every run of a scenario's sweep (or the scenario alone), in order."""
    runs = scenario.runs()
    out = []
    for i, sc in enumerate(runs):
        sub = None if progress is None else (lambda f, i=i: progress((i + f) / len(runs)))
        out.append(simulate(sc, path, sub))
    return out
