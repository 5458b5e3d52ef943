"""Nomoto parameters of a vehicle at a surge speed, from the generated laws.

Two models (see docs/derivations.md, section "Nomoto models"):

- the yaw-only form (38) (corrected: N'_rdot in T), which the paper's controllers use;
- the linearisation of the sway-yaw part of (3), r/delta = K (1 + T3 s)/((1 + T1 s)(1 + T2 s)),
  with its first-order reduction T = T1 + T2 - T3 (Nomoto (4)-(5)).

Every formula is in :mod:`sptoc.laws.nomoto`; this module only feeds it a vehicle's
coefficients and checks the input and the result.
"""

from __future__ import annotations

import inspect
import math

from sptoc import limits
from sptoc.errors import InputError
from sptoc.laws import nomoto as laws
from sptoc.ops import FLOAT


def _coefficients(vehicle, law) -> dict[str, float]:
    """The vehicle coefficients a generated law takes (every argument after ``ops`` and ``u``)."""
    names = list(inspect.signature(law).parameters)[2:]
    missing = [n for n in names if n not in vehicle.coeffs]
    if missing:
        raise InputError(
            f"vehicle {vehicle.name!r} has no coefficient {missing[0]} (needed by {law.__name__})"
        )
    out = {n: vehicle.coeffs[n] for n in names}
    for n, x in out.items():
        if not math.isfinite(x):
            raise InputError(f"vehicle {vehicle.name!r}: coefficient {n} is not finite ({x!r})")
    return out


def _evaluate(law, vehicle, u, degenerate: str):
    """Call a generated law with the vehicle's coefficients; bad numbers become InputError."""
    coeffs = _coefficients(vehicle, law)  # outside the try: InputError is a ValueError
    try:
        return law(FLOAT, u, **coeffs)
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


def nomoto_params(vehicle, u: float) -> dict[str, float]:
    """Nomoto K (1/s) and T, T1, T2, T3 (s) of ``vehicle`` at surge speed ``u`` (m/s).

    Keys: u_m_s, K_simplified, T_simplified (yaw-only (38)), K_sway_yaw, T1, T2, T3 and
    T_sway_yaw = T1 + T2 - T3 (sway-yaw linearisation of (3)).
    """
    u = check_speed(u)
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
