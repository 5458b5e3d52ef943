"""Nomoto parameters of a vehicle at a surge speed, from the generated laws.

Two models (see docs/derivations.md, section "Nomoto models"):

- the yaw-only form (38) (corrected: N'_rdot in T), which the paper's controllers use;
- the linearisation of the sway-yaw part of (3), r/delta = K (1 + T3 s)/((1 + T1 s)(1 + T2 s)),
  with its first-order reduction T = T1 + T2 - T3 (Nomoto (4)-(5)).

Every formula is in :mod:`sptoc.laws.nomoto`; this module only feeds it a vehicle's
coefficients (:func:`sptoc.binding.bind`) and checks the input and the result. Each public
function checks its speed once, on entry (:func:`_speed`: the physical range of
:mod:`sptoc.limits`, then the vehicle's propeller range), and then only evaluates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sptoc import limits
from sptoc.binding import bind
from sptoc.errors import InputError
from sptoc.laws import nomoto as laws
from sptoc.ops import FLOAT


def _evaluate(law, vehicle, u, degenerate: str):
    """Call a generated law with the vehicle's coefficients; bad numbers become InputError."""
    bound = bind(law, vehicle, "u")  # outside the try: InputError is a ValueError
    try:
        return bound(FLOAT, u)
    except ZeroDivisionError:
        raise InputError(
            f"vehicle {vehicle.name!r}: {law.__name__} at u = {u:g} m/s is degenerate "
            f"({degenerate}); check the vehicle's coefficients"
        ) from None
    except ValueError:  # math.sqrt of a negative discriminant (nomoto_sway_yaw)
        raise InputError(
            f"vehicle {vehicle.name!r}: the sway-yaw linearisation at u = {u:g} m/s has complex "
            "poles (oscillatory yaw), so T1 and T2 are not real; check the sway-yaw coefficients"
        ) from None


def check_speed(u) -> float:
    """``u`` (m/s) within the range of :data:`sptoc.limits.LIMITS` (the Nomoto time constants are
    infinite at u <= 0 and the laws overflow at absurd speeds), else InputError."""
    return float(limits.check("speed_m_s", u, "surge speed"))


def _speed(vehicle, u) -> float:
    """``u`` checked against the physical range, then against the vehicle's propeller."""
    return vehicle.check_speed(check_speed(u))


def nomoto_params(vehicle, u: float) -> dict[str, float]:
    """Nomoto K (1/s) and T, T1, T2, T3 (s) of ``vehicle`` at surge speed ``u`` (m/s).

    Keys: u_m_s, K_simplified, T_simplified (yaw-only (38)), K_sway_yaw, T1, T2, T3 and
    T_sway_yaw = T1 + T2 - T3 (sway-yaw linearisation of (3)). InputError for a speed out of
    range or a degenerate or non-finite result.
    """
    return _params(vehicle, _speed(vehicle, u))


def _params(vehicle, u: float) -> dict[str, float]:
    """:func:`nomoto_params` at a speed already checked."""
    K_s, T_s = _evaluate(laws.nomoto_simplified, vehicle, u, "N'_r = 0: the yaw has no damping")
    K, T1, T2, T3, T = _evaluate(
        laws.nomoto_sway_yaw, vehicle, u, "C_H = 0 or C_N = 0 in (5): no static yaw-rate gain"
    )
    out = {
        "u_m_s": u,
        "K_simplified": K_s,
        "T_simplified": T_s,
        "K_sway_yaw": K,
        "T_sway_yaw": T,
        "T1": T1,
        "T2": T2,
        "T3": T3,
    }
    bad = [k for k, x in out.items() if not math.isfinite(x)]
    if bad:
        raise InputError(
            f"vehicle {vehicle.name!r}: {bad[0]} is not finite at u = {u:g} m/s; "
            "check the vehicle's coefficients"
        )
    return out


def sway_yaw_poles(params: dict) -> tuple[float, float]:
    """Poles (1/s) of the sway-yaw linearisation: -1/T1 and -1/T2 (its time constants)."""
    return (-1.0 / params["T1"], -1.0 / params["T2"])


@dataclass(frozen=True)
class VehicleCheck:
    """What loading a vehicle found at a speed: the linearisation's poles and the warnings.

    ``initial_yaw_gain`` is K T3 / (T1 T2), the initial yaw acceleration per rudder angle of the
    sway-yaw linearisation (1/s^2): what a rudder step feels first, whatever the poles.
    """

    vehicle: str
    u_m_s: float
    poles: tuple[float, float] | None  # None: complex (oscillatory) sway-yaw poles
    straight_line_stable: bool | None
    initial_yaw_gain: float | None
    warnings: tuple[str, ...]


def _flip_hint(vehicle) -> str:
    other = {
        "positive-turns-starboard": "positive-turns-port",
        "positive-turns-port": "positive-turns-starboard",
    }[vehicle.conventions.rudder]
    return (
        f'set [conventions] rudder = "{other}" in the vehicle file (it says '
        f'"{vehicle.conventions.rudder}"), or negate its rudder coefficients X_delta, Y_delta, '
        "N_delta"
    )


def check_vehicle(vehicle, u: float | None = None) -> VehicleCheck:
    """The load-time checks of a vehicle at speed ``u`` (default u0); InputError when the
    controllers' assumptions fail, the warnings otherwise.

    Refused (the controllers assume a positive rudder turns to starboard, r > 0, with the
    first-order model (38): K0 > 0 and T0 > 0; the TOC/RTOC switching curves (15) and the
    scalings (19), (29) are undefined otherwise):

    - K0 <= 0 of (38): the rudder turns the vehicle the other way (the fix is the rudder
      convention) or not at all;
    - T0 <= 0 of (38): no yaw damping (N'_r >= 0);
    - the sway-yaw linearisation's initial yaw acceleration per rudder angle, or (when it is
      straight-line stable) its steady turn rate K, has the sign opposite to K0.

    Warned (handled: the controllers are designed on (38), which stays stable; the closed loop
    has to hold the vehicle): a straight-line unstable sway-yaw linearisation (a pole > 0).
    """
    u = _speed(vehicle, vehicle.u0 if u is None else u)
    K0, T0 = _evaluate(laws.nomoto_simplified, vehicle, u, "N'_r = 0: the yaw has no damping")
    where = f"vehicle {vehicle.name!r} at u = {u:g} m/s"
    if T0 <= 0:
        raise InputError(
            f"{where}: the yaw-only Nomoto model (38) has T0 = {T0:.4g} s <= 0 (N'_r = "
            f"{vehicle.coeffs['N_r']:.4g} >= 0: no yaw damping); the controllers' switching "
            "curves (15) and scalings (19), (29) need T0 > 0, so no controller is built: check N_r "
            "(and, with the MSS convention, [conventions] coefficients)"
        )
    if K0 <= 0:
        raise InputError(
            f"{where}: a positive rudder turns the vehicle to port (K0 = {K0:.4g} 1/s in (38)), "
            "but the controllers assume it turns to starboard (r > 0); " + _flip_hint(vehicle)
        )
    try:
        p = _params(vehicle, u)
    except InputError as exc:  # complex sway-yaw poles: oscillatory, T1 and T2 not real
        return VehicleCheck(vehicle.name, u, None, None, None, (f"{where}: {exc}",))
    poles = sway_yaw_poles(p)
    stable = all(x < 0 for x in poles)
    b_hf = p["K_sway_yaw"] * p["T3"] / (p["T1"] * p["T2"])  # the limit s G(s), derivations/nomoto
    if b_hf <= 0 or (stable and p["K_sway_yaw"] <= 0):
        raise InputError(
            f"{where}: the sway-yaw linearisation of (3) turns the other way from the yaw-only "
            f"model (38) (K0 = {K0:.4g} 1/s; sway-yaw K = {p['K_sway_yaw']:.4g} 1/s, initial yaw "
            f"acceleration per rudder angle {b_hf:.4g} 1/s^2): the controllers, designed on (38), "
            "would steer the wrong way; check the sway coefficients Y_delta, N_v, Y_v"
        )
    warnings = []
    if not stable:
        bad = ", ".join(f"{x:+.4g} 1/s" for x in poles if x >= 0)
        warnings.append(
            f"{where}: the sway-yaw linearisation of (3) is straight-line unstable (pole {bad}; "
            f"T1 = {p['T1']:.4g} s, T2 = {p['T2']:.4g} s): left alone the vehicle does not hold a "
            "straight course; the controllers (designed on (38)) must hold it"
        )
    return VehicleCheck(vehicle.name, u, poles, stable, b_hf, tuple(warnings))
