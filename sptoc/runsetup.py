"""A run's set-up: a :class:`~sptoc.scenarios.Scenario` made concrete for both simulation paths.

:func:`build` checks a scenario, builds its plant and controller by name
(:mod:`sptoc.registry`) and turns its times into sample indices: the :class:`Setup` that the
reference loop (:mod:`sptoc.reference`) and the compiled path (:mod:`sptoc.fastpath`) both run,
sample by sample, with the one per-sample semantics of :mod:`sptoc.sampling`. It checks
everything that needs the plant: the propeller's voltage range and Ts against the plant's time
constant.

The samples are t_k = k Ts, k = 0..n with n = round(duration / Ts); the setpoint changes at
k_step = round(t_step / Ts) and the disturbance tau_rd = b (dist_deg) (b = K/T of the plant at
its speed, :attr:`sptoc.plants.Plant.b_nominal`) is on from k_dist = round(dist_t / Ts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sptoc.actuator import ServoPlant
from sptoc.controllers import Controller, Design
from sptoc.errors import InputError
from sptoc.nomoto import check_vehicle
from sptoc.plants import Plant, nominal_nomoto
from sptoc.registry import make_controller, make_plant
from sptoc.scenarios import Scenario
from sptoc.sensors import Sensors
from sptoc.units import rad
from sptoc.vehicle import load_vehicle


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
    sensors: Sensors
    k_end: int  # end (exclusive) of the step-response window

    def noise(self) -> np.ndarray | None:
        """The sensor noise of samples 0..n, shape (n + 1, 2); None when the sensors have none."""
        return self.sensors.noise(self.n + 1) if self.sensors.noisy else None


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
    rate = sc.rudder_rate_max_deg_s
    if rate is not None or sc.servo_lag_s > 0.0:
        rate = None if rate is None else rad(rate)
        plant = ServoPlant(plant, rate, sc.servo_lag_s, sc.ts, sc.ts / sc.substeps)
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
        vehicle=vehicle,
        rudder_rate=rate,
        servo_lag=sc.servo_lag_s if sc.servo_lag_s > 0.0 else None,
    )
    controller = make_controller(sc.controller, design)
    n = int(round(sc.duration / sc.ts))
    k_step = int(round(sc.t_step / sc.ts))
    k_dist = int(round(sc.dist_t / sc.ts)) if sc.disturbance else None
    if k_dist is not None and k_dist > n:
        k_dist = None
    k_end = k_dist if k_dist is not None and k_dist > k_step + 1 else n + 1
    psi0 = rad(sc.psi0_deg)
    sensors = Sensors(
        rad(sc.heading_noise_deg),
        rad(sc.rate_noise_deg_s),
        rad(sc.quantisation_deg),
        sc.delay_samples,
        sc.sensor_seed,
    )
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
        sensors,
        k_end,
    )


#: Factor on the optimum's time bound in :func:`settle_window_s`.
SETTLE_FACTOR = 3.0


def settle_window_s(su: Setup) -> float:
    """How long after the step a run must last for its 2 % adjusting time to be measured:
    ``SETTLE_FACTOR * (|step| / (K delta_max) + 2 T)`` with the plant's Nomoto K, T at its
    speed (K = b T, b = :attr:`~sptoc.plants.Plant.b_nominal`).

    Why: on T r' + r = K delta with |delta| <= delta_max, full rudder then full opposite rudder
    to rest turns |step| in at most |step| / (K delta_max) + (1 + ln 2) T (the yaw rate tends to
    K delta_max with time constant T; stopping it from below K delta_max takes at most T ln 2),
    so the minimum time is below |step| / (K delta_max) + 2 T. The controllers here settle
    within 1.8x of the minimum (the gap table); the factor 3 leaves room for the 2 % tail."""
    k_delta = su.plant.b_nominal * su.plant.T * su.vehicle.delta_max
    return SETTLE_FACTOR * (abs(su.step) / k_delta + 2.0 * su.plant.T)
