"""The rudder servo as part of the plant: a rate limit and a first-order lag, the rudder a state.

:class:`ServoPlant` wraps a plant of :mod:`sptoc.plants` (the paper's ideal rudder: the commanded
rudder acts at once) and makes the rudder angle delta its last state, moved by the servo
(generated :mod:`sptoc.laws.rudder_rate`, ``derivations/rudder_rate.py``):

- with a lag T_s > 0: ``T_s delta_dot = delta_c - delta``, the rate saturated at +-R when the
  servo is rate-limited (``servo_rate``; ``servo_lag`` without a limit), inside RK4;
- with the rate limit alone: the rudder ramps to the command held over the sample at the
  constant rate that reaches it by the next sample, at most R: ``servo_rate`` with T_s = Ts,
  evaluated once per sample (:meth:`ServoPlant.hold_at`). This is the minimum-time OCP's rudder
  (:func:`sptoc.verify.model.rate_limited`): d delta/dt = u, |u| <= R, u held over an interval.

The vehicle's dynamics see the rudder state (clipped by the wrapped plant's ``hold``, the
identity here: the command is clipped to +-delta_max and the servo moves towards it). The
rudder starts amidships. Without a rate limit and a lag the simulation builds no ServoPlant:
the plant and every number are the paper's ideal rudder, exactly.
"""

from __future__ import annotations

import math

from sptoc.errors import InputError
from sptoc.laws.rudder_rate import servo_lag, servo_rate
from sptoc.plants import Plant

#: The slowest servo lag accepted, in time constants T of the plant: a servo slower than this
#: cannot steer the vehicle (the rudder would still be moving long after the turn is over).
MAX_LAG_T = 10.0


class ServoPlant(Plant):
    """``base`` with the rudder as its last state, moved by a rate-limited and/or lagging servo.

    ``rate`` (rad/s) or None, ``lag`` T_s (s) or 0, ``ts`` the sample time (s), ``h`` the
    integration step. Which of the two is on is the program's structure (None: off), not a
    number: the compiled path lifts the numbers to parameters.
    """

    def __init__(self, base: Plant, rate: float | None, lag: float, ts: float, h: float):
        check_servo(base, rate, lag, h)
        self.base = base
        self.readings = base.readings
        self.name = base.name
        self.state_names = (*base.state_names, "delta")
        self.HEADING, self.RATE, self.RUDDER = base.HEADING, base.RATE, len(base.state_names)
        self.delta_max, self.K, self.T = base.delta_max, base.K, base.T
        self.b_nominal, self.speed = base.b_nominal, base.speed
        self.rate = None if rate is None else float(rate)
        self.lag = float(lag) if lag > 0.0 else None
        self.ts = float(ts)

    def hold_at(self, ops, x, delta, dist_r):
        """(command, rudder rate of the sample or 0 with a lag, disturbance)."""
        if self.lag is not None:
            return (delta, 0.0, dist_r)
        return (delta, servo_rate(ops, delta, x[self.RUDDER], self.ts, self.rate), dist_r)

    def f(self, ops, x, held):
        command, held_rate, dist = held
        rudder = x[self.RUDDER]
        if self.lag is None:
            rate = held_rate
        elif self.rate is None:
            rate = servo_lag(ops, command, rudder, self.lag)
        else:
            rate = servo_rate(ops, command, rudder, self.lag, self.rate)
        plant = x[: self.RUDDER]
        return (*self.base.f(ops, plant, self.base.hold_at(ops, plant, rudder, dist)), rate)

    def rudder_angle(self, x, delta):
        return x[self.RUDDER]

    def initial_state(self, psi0: float, r0: float = 0.0) -> tuple:
        return (*self.base.initial_state(psi0, r0), 0.0)

    def surge(self, x):
        return self.base.surge(x[: self.RUDDER])

    def describe(self) -> dict:
        return dict(
            self.base.describe(),
            rudder_rate_max_deg_s=None if self.rate is None else math.degrees(self.rate),
            servo_lag_s=0.0 if self.lag is None else self.lag,
        )


def check_servo(plant: Plant, rate: float | None, lag: float, h: float) -> None:
    """InputError on a servo the plant cannot be simulated with: a lag above
    :data:`MAX_LAG_T` T, or a positive lag shorter than the integration step h (RK4 on the
    lag's pole -1/T_s needs h / T_s within its stability interval, 2.78; below h the lag is
    not resolved: give 0 for no lag).

    Parameters
    ----------
    plant : Plant
        The plant the servo drives (its time constant ``T`` at the run's speed).
    rate : float or None
        Rudder rate limit (rad/s); None for none.
    lag : float
        Servo lag T_s (s); 0 for none.
    h : float
        The integration step Ts / substeps (s).

    Raises
    ------
    InputError
        A rate limit that is not positive and finite, a lag longer than :data:`MAX_LAG_T` T,
        or a positive lag shorter than ``h``.
    """
    if rate is not None and not (math.isfinite(rate) and rate > 0):
        raise InputError(f"the rudder rate limit must be positive and finite, got {rate!r}")
    if lag > MAX_LAG_T * plant.T:
        raise InputError(
            f"servo lag = {lag:g} s is longer than {MAX_LAG_T:g} T = {MAX_LAG_T * plant.T:.4g} s "
            "(T the plant's time constant at this speed): a servo that slow cannot steer the "
            "vehicle; give a shorter --servo-lag"
        )
    if 0.0 < lag < h:
        raise InputError(
            f"servo lag = {lag:g} s is shorter than the integration step Ts / substeps = {h:g} s: "
            "RK4 cannot resolve it; give 0 (no lag), a longer lag or more --substeps"
        )
