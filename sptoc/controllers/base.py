"""What every heading controller shares: its design data, the heading error, the units.

A controller is discrete-time: :meth:`Controller.step` is called once per sample ``Ts`` with the
measurements and returns the rudder command, held by the simulator over the sample (ZOH). It is
PURE and ops-generic: its state is an explicit tuple, its parameters are plain floats fixed at
construction, and it never branches in Python on a signal value (``ops.if_else`` does), so the
same ``step`` runs on floats (the reference simulation) and on CasADi symbols (the compiled path).

Units (``Readings.controller_units``): every signal crosses the controller's boundary in SI
(radians). With "rad" the controller computes in radians; with "deg" it converts its angular
inputs (heading error, rates) to degrees, computes in degrees (fal, sat, gamma, the tolerances of
(39) and r_max0 then act on degree values) and converts its rudder output back. Its state (the
observer's estimates) is kept in its own unit; the signals it reports are SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sptoc import ops as O
from sptoc.laws import nomoto as nomoto_laws
from sptoc.readings import PAPER, Readings, validate
from sptoc.vehicle import Vehicle

DEG_PER_RAD = 180.0 / math.pi


@dataclass(frozen=True)
class Design:
    """What a controller is built from: its model of the plant and its sampling.

    ``K0``, ``T0`` are the controller's Nomoto parameters at speed ``u0`` (38), already perturbed
    when the scenario asks for it (``b~ = b_scale b0``, ``T~ = T_scale T0``: the controller is built
    on a wrong model, the plant is not touched). ``self_tuning`` schedules b~, T~, kp, kd (29),
    r_max (36) and TOC's K, T (6) on the measured surge speed; without it they stay at u0.
    ``vehicle`` is the vehicle the plant is built from, for a controller whose model is (3)
    itself (its coefficients); the paper's controllers use K0, T0 only.

    Parameters
    ----------
    K0, T0 : float
        The controller's Nomoto gain (1/s) and time constant (s) at ``u0`` (38).
    u0 : float
        The design speed (m/s).
    delta_max : float
        The rudder limit (rad).
    ts : float
        The sample time (s).
    self_tuning : bool
        Schedule on the measured surge speed (29), (36).
    readings : Readings
        The readings of the paper's open points (:mod:`sptoc.readings`).
    vehicle : Vehicle, optional
        The plant's vehicle.
    rudder_rate : float, optional
        The rudder's rate limit (rad/s), for a controller that brakes on the rudder it has
        (None: an instant rudder).
    servo_lag : float, optional
        The rudder servo's lag T_s (s), for the same (None: no lag).
    """

    K0: float
    T0: float
    u0: float
    delta_max: float
    ts: float
    self_tuning: bool = False
    readings: Readings = PAPER
    vehicle: Vehicle | None = None
    #: the rudder the controller is designed for: its rate limit (rad/s; None: an instant
    #: rudder) and its servo lag T_s (s; None: none); the paper's controllers ignore it
    rudder_rate: float | None = None
    servo_lag: float | None = None

    def __post_init__(self):
        validate(self.readings)

    @property
    def b0(self) -> float:
        """b0 = K0/T0 (19) at u0 (the paper's 0.28 for WL-3, unrounded here)."""
        return nomoto_laws.control_gain(O.FLOAT, self.K0, self.T0, self.u0, self.u0)

    @property
    def scale(self) -> float:
        """Controller units per radian: 1 ("rad") or 180/pi ("deg")."""
        return DEG_PER_RAD if self.readings.controller_units == "deg" else 1.0

    @classmethod
    def perturbed(cls, K0: float, T0: float, b_scale: float = 1.0, T_scale: float = 1.0, **kw):
        """The design with b~ = b_scale K0/T0 and T~ = T_scale T0 (so K~ = b~ T~)."""
        return cls(K0=K0 * b_scale * T_scale, T0=T0 * T_scale, **kw)


class Controller:
    """Base of the heading controllers (see the module doc for the contract of :meth:`step`)."""

    name: str = ""
    #: names of the internal signals :meth:`step` returns (SI units), e.g. ("r_hat", "f_hat").
    signal_names: tuple[str, ...] = ()
    #: names of the entries of the state tuple :meth:`step` carries from sample to sample.
    state_names: tuple[str, ...] = ()
    #: whether :meth:`step` can be traced on CasADi symbols (the compiled path); a controller
    #: that calls an optimiser from Python cannot, and runs on the reference path only
    traceable: bool = True

    def __init__(self, design: Design):
        self.design = design
        self.scale = design.scale
        #: delta_max in controller units
        self.delta_max_c = design.delta_max * self.scale

    def speed(self, u_meas):
        """The speed the parameters are scheduled on: measured u with self-tuning, else u0."""
        return u_meas if self.design.self_tuning else self.design.u0

    def initial_state(self, psi0) -> tuple:
        """The state before the first sample.

        Parameters
        ----------
        psi0 : float or casadi.SX
            The initial heading (rad; ops-generic: a float or a symbol).

        Returns
        -------
        tuple
            ``len(state_names)`` entries (empty for a controller without state).
        """
        return ()

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        """One sample: ``(new_state, delta_cmd, signals)``.

        ``psi_meas`` heading (rad, continuous), ``u_meas`` surge speed (m/s, the DVL of Remark 3),
        ``psi_d`` target heading, ``psi_s0`` the heading when psi_d last changed (35), ``r_meas``
        the yaw rate (rad/s; used by TOC, which acts on the true state, and by the observer when
        Readings.rate_measurement is "gyro"). ``delta_cmd`` in rad.

        Parameters
        ----------
        ops : types.SimpleNamespace
            The backend (:data:`sptoc.ops.FLOAT`, :data:`sptoc.ops.NUMPY`,
            :func:`sptoc.ops.casadi_ops`): every branch on a signal goes through
            ``ops.if_else``, every non-arithmetic function through ``ops``.
        state : tuple
            The previous sample's ``new_state`` (:meth:`initial_state` at the first).
        t, psi_meas, u_meas, psi_d, psi_s0, r_meas : float or casadi.SX
            Time (s) and the measurements and targets above.

        Returns
        -------
        new_state : tuple
            The same length as ``state``.
        delta_cmd : float or casadi.SX
            The rudder command (rad), finite, ``|delta_cmd| <= design.delta_max``.
        signals : tuple
            One value per :attr:`signal_names` (SI units).
        """
        raise NotImplementedError  # pragma: no cover
