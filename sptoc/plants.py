"""Plants: the continuous dynamics the controllers are simulated on.

- :class:`NomotoPlant`: the first-order Nomoto model (4), ``T r_dot + r = K delta``, state
  ``(psi, r)``, with K and T from the simplified form (38) at the plant's speed (the speed
  scaling (6) is exact for (38), which is linear in u and 1/u).
- :class:`WL3Plant`: the WL-3 3-DOF nonlinear model (3) with the corrected kinematics (1)-(2),
  state ``(x, y, psi, u, v, r)``, driven by a constant propeller thrust: the thrust that holds the
  propeller's steady speed at the run's voltage (``vehicle.propeller``, replaceable in the vehicle
  file) in straight running.

Both clip the rudder to +-delta_max (saturation in the plant) and take the sea disturbance
``dist_r`` as a Nomoto-form yaw acceleration (rad/s^2; Section IV: ``tau_rd = b~ (-5 deg)``).
How it enters is ``Readings.disturbance``: "yaw-acceleration" passes it to the dynamics,
"rudder-offset" turns it back into the rudder offset ``dist_r / b`` (b = K/T of the plant at its
speed, :attr:`Plant.b_nominal`) added to the clipped rudder. The dynamics themselves are the
generated laws (:mod:`sptoc.laws.toc`, :mod:`sptoc.laws.wl3_model`); this module only composes.

``rhs`` = ``f`` after ``hold``: ``hold(ops, delta, dist_r)`` forms the inputs the dynamics take
(clipped rudder, surge rudder factor, disturbance), which a sampled-data loop computes once per
sample, and ``f(ops, x, held)`` is the dynamics with them held (what RK4 evaluates four times).
"""

from __future__ import annotations

import math

from sptoc import ops as O
from sptoc.binding import bind
from sptoc.errors import InputError
from sptoc.laws import nomoto as nomoto_laws
from sptoc.laws import scaling, wl3_model
from sptoc.laws import toc as toc_laws
from sptoc.readings import PAPER, Readings, validate

#: The inputs of the WL-3 model (3) (``wl3_model.wl3_rhs``) before its vehicle coefficients.
WL3_INPUTS = ("psi", "u", "v", "r", "delta", "delta_surge", "tau_u", "dist_r")


def nominal_nomoto(vehicle, u: float | None = None) -> tuple[float, float]:
    """(K, T) of the simplified Nomoto form (38) at speed ``u`` (default: the vehicle's u0).

    Parameters
    ----------
    vehicle : sptoc.vehicle.Vehicle
        The vehicle whose coefficients (38) takes.
    u : float, optional
        Surge speed (m/s); the vehicle's ``u0`` when None.

    Returns
    -------
    tuple of (float, float)
        K (1/s) and T (s), the generated ``nomoto.nomoto_simplified``.
    """
    u = vehicle.u0 if u is None else u
    return bind(nomoto_laws.nomoto_simplified, vehicle, "u")(O.FLOAT, u)


def run_speed(plant: str, vehicle, volt: float, speed: float | None) -> float:
    """The plant's speed (m/s): ``speed`` if given, else the propeller's steady speed at
    ``volt``.

    Parameters
    ----------
    plant : str
        The plant's name (for the message).
    vehicle : sptoc.vehicle.Vehicle
        Its propeller gives the speed at ``volt``.
    volt : float
        Propeller input voltage (V).
    speed : float or None
        A given surge speed (m/s), which takes the place of the voltage's.

    Returns
    -------
    float
        The surge speed (m/s).

    Raises
    ------
    InputError
        A voltage outside the propeller's range, or a speed that is not positive and finite.
    """
    if speed is None:
        return vehicle.propeller.speed(volt)
    if not (math.isfinite(speed) and speed > 0):
        raise InputError(f"{plant} plant: the speed must be positive, got {speed!r} m/s")
    return float(speed)


class Plant:
    """Continuous dynamics ``x_dot = rhs(ops, x, delta, dist_r)`` of one plant (see module doc)."""

    name: str = ""
    state_names: tuple[str, ...] = ()
    HEADING: int = 0
    RATE: int = 1
    #: rudder limit (rad); rhs clips the rudder to +-delta_max.
    delta_max: float
    #: Nomoto K (1/s) and T (s) at the plant's speed (the Ts check and the disturbance use them).
    K: float
    T: float
    #: b = K/T (19) at the plant's speed: the b~ of the disturbance tau_rd = b~ (-5 deg).
    b_nominal: float
    #: the plant's speed (m/s): the Nomoto plant's constant speed, the WL-3 propeller's steady
    #: speed.
    speed: float

    def __init__(self, readings: Readings):
        self.readings = validate(readings)
        self._rudder_offset = readings.disturbance == "rudder-offset"

    def _rudder(self, ops, delta, dist_r):
        """Clipped rudder and the disturbance passed to the dynamics (Readings.disturbance)."""
        d = scaling.sat(ops, delta, self.delta_max)
        if self._rudder_offset:
            return d + dist_r * (1.0 / self.b_nominal), 0.0
        return d, dist_r

    @classmethod
    def from_vehicle(
        cls, vehicle, volt: float, readings: Readings = PAPER, speed: float | None = None
    ) -> Plant:  # pragma: no cover - abstract
        """The plant of ``vehicle`` at propeller voltage ``volt`` (or the steady ``speed``): the
        one constructor :func:`sptoc.registry.make_plant` calls.

        Parameters
        ----------
        vehicle : sptoc.vehicle.Vehicle
            The vehicle's coefficients.
        volt : float
            Propeller input voltage (V).
        readings : Readings
            The run's readings (the disturbance's and the surge rudder term's form).
        speed : float, optional
            A steady surge speed (m/s) instead of the voltage's (:func:`run_speed`).

        Returns
        -------
        Plant
            The plant.
        """
        raise NotImplementedError

    def rhs(self, ops, x: tuple, delta, dist_r) -> tuple:
        """x_dot at rudder command ``delta`` (clipped here) and disturbance ``dist_r``.

        Parameters
        ----------
        ops : namespace
            The arithmetic (:mod:`sptoc.ops`).
        x : tuple
            The state, in the order of :attr:`state_names`.
        delta : float or symbol
            Rudder command (rad).
        dist_r : float or symbol
            Sea disturbance as a yaw acceleration (rad/s^2).

        Returns
        -------
        tuple
            x_dot, in the order of :attr:`state_names`.
        """
        return self.f(ops, x, self.hold_at(ops, x, delta, dist_r))

    def hold_at(self, ops, x: tuple, delta, dist_r) -> tuple:
        """The held inputs of a sample that starts in state ``x``: :meth:`hold` (a plant with
        the rudder as a state, :class:`sptoc.actuator.ServoPlant`, also reads the rudder).

        Parameters
        ----------
        ops : namespace
            The arithmetic.
        x : tuple
            The state at the sample's start.
        delta, dist_r : float or symbol
            Rudder command (rad) and disturbance (rad/s^2) of the sample.

        Returns
        -------
        tuple
            The inputs :meth:`f` takes, held over the sample.
        """
        return self.hold(ops, delta, dist_r)

    def rudder_angle(self, x: tuple, delta):
        """The rudder angle over a sample from state ``x`` with the command ``delta`` applied:
        the command itself (the ideal rudder acts at once).

        Parameters
        ----------
        x : tuple
            The state at the sample's start.
        delta : float or symbol
            Rudder command (rad).

        Returns
        -------
        float or symbol
            The rudder angle logged for the sample (rad).
        """
        return delta

    def hold(self, ops, delta, dist_r) -> tuple:  # pragma: no cover - abstract
        """The inputs as the dynamics take them (clipped rudder, ...), held over a sample.

        Parameters
        ----------
        ops : namespace
            The arithmetic.
        delta, dist_r : float or symbol
            Rudder command (rad) and disturbance (rad/s^2).

        Returns
        -------
        tuple
            The held inputs of :meth:`f`.
        """
        raise NotImplementedError

    def f(self, ops, x: tuple, held: tuple) -> tuple:  # pragma: no cover - abstract
        """x_dot with the held inputs of :meth:`hold` (``rhs`` = ``f`` after ``hold``).

        Parameters
        ----------
        ops : namespace
            The arithmetic.
        x : tuple
            The state.
        held : tuple
            The inputs of :meth:`hold`.

        Returns
        -------
        tuple
            x_dot, in the order of :attr:`state_names`.
        """
        raise NotImplementedError

    def initial_state(self, psi0: float, r0: float = 0.0) -> tuple:  # pragma: no cover - abstract
        """The state at heading psi0 and yaw rate r0 (the paper's runs start at rest, r0 = 0).

        Parameters
        ----------
        psi0 : float
            Heading (rad).
        r0 : float
            Yaw rate (rad/s).

        Returns
        -------
        tuple
            The state, in the order of :attr:`state_names`.
        """
        raise NotImplementedError

    def surge(self, x):
        """Surge speed u (m/s) in state ``x``.

        Parameters
        ----------
        x : tuple
            The state.

        Returns
        -------
        float or symbol
            u (m/s); the plant's constant speed unless the state has the surge.
        """
        return self.speed

    def describe(self) -> dict:
        """The plant's parameters, SI units (for a result's inputs).

        Returns
        -------
        dict
            ``plant``, ``speed_m_s``, ``K_1_s``, ``T_s``, ``b_1_s2``, ``delta_max_rad`` (a
            subclass adds its own).
        """
        return {
            "plant": self.name,
            "speed_m_s": self.speed,
            "K_1_s": self.K,
            "T_s": self.T,
            "b_1_s2": self.b_nominal,
            "delta_max_rad": self.delta_max,
        }


class NomotoPlant(Plant):
    """First-order Nomoto model (4): state (psi, r), ``T r_dot = K delta - r + T dist_r``.

    ``speed`` (m/s) is the constant surge speed the plant reports (:meth:`surge`); only the
    controllers' self-tuning (29) reads it.
    """

    name = "nomoto"
    state_names = ("psi", "r")
    HEADING, RATE = 0, 1

    def __init__(
        self, K: float, T: float, delta_max: float, speed: float = 1.0, readings: Readings = PAPER
    ):
        super().__init__(readings)
        for what, val in (("K", K), ("T", T), ("delta_max", delta_max), ("speed", speed)):
            if not (math.isfinite(val) and val > 0):
                raise InputError(f"Nomoto plant: {what} must be positive and finite, got {val!r}")
        self.K, self.T = float(K), float(T)
        self.delta_max, self.speed = float(delta_max), float(speed)
        self.b_nominal = nomoto_laws.control_gain(O.FLOAT, self.K, self.T, self.speed, self.speed)

    @classmethod
    def from_vehicle(cls, vehicle, volt, readings=PAPER, speed=None) -> NomotoPlant:
        """K, T from (38) at the run's speed (default: the propeller's speed at ``volt``)."""
        speed = run_speed("Nomoto", vehicle, volt, speed)
        K, T = nominal_nomoto(vehicle, speed)
        return cls(K, T, vehicle.delta_max, speed, readings)

    def hold(self, ops, delta, dist_r):
        return self._rudder(ops, delta, dist_r)

    def f(self, ops, x, held):
        d, dist = held
        dpsi, dr = toc_laws.nomoto_rhs(ops, x[1], d, self.K, self.T)
        return (dpsi, dr + dist)

    def initial_state(self, psi0: float, r0: float = 0.0) -> tuple:
        return (float(psi0), float(r0))


class WL3Plant(Plant):
    """WL-3 3-DOF model (3): state (x, y, psi, u, v, r) with a constant propeller thrust.

    ``speed`` overrides the propeller: the thrust is then the one that holds that steady speed.
    """

    name = "wl3"
    state_names = ("x", "y", "psi", "u", "v", "r")
    HEADING, RATE = 2, 5

    def __init__(
        self, vehicle, volt: float, readings: Readings = PAPER, speed: float | None = None
    ):
        super().__init__(readings)
        self.vehicle, self.volt = vehicle, float(volt)
        self.speed = run_speed("WL-3", vehicle, volt, speed)
        self.delta_max = vehicle.delta_max
        self.tau_u = bind(wl3_model.straight_thrust, vehicle, "u")(O.FLOAT, self.speed)
        K0, T0 = nominal_nomoto(vehicle)
        self.K, self.T = nomoto_laws.nomoto_scaled(O.FLOAT, K0, T0, vehicle.u0, self.speed)
        self.b_nominal = nomoto_laws.control_gain(O.FLOAT, K0, T0, vehicle.u0, self.speed)
        self._rhs = bind(wl3_model.wl3_rhs, vehicle, *WL3_INPUTS)
        self._squared = readings.rudder_surge == "delta-squared"

    @classmethod
    def from_vehicle(cls, vehicle, volt, readings=PAPER, speed=None) -> WL3Plant:
        return cls(vehicle, volt, readings, speed)

    def hold(self, ops, delta, dist_r):
        d, dist = self._rudder(ops, delta, dist_r)
        return (d, d * d if self._squared else d, self.tau_u, dist)

    def f(self, ops, x, held):
        return self._rhs(ops, x[2], x[3], x[4], x[5], *held)

    def initial_state(self, psi0: float, r0: float = 0.0) -> tuple:
        """At rest in sway (and in yaw unless r0), surging at the propeller's steady speed."""
        return (0.0, 0.0, float(psi0), self.speed, 0.0, float(r0))

    def surge(self, x):
        return x[3]

    def describe(self) -> dict:
        return dict(
            super().describe(), volt=self.volt, tau_u_N=self.tau_u, vehicle=self.vehicle.name
        )
