"""The one place where units cross the API boundary.

Inside sptoc every angle is in radians, every rate in rad/s and every speed in m/s. The CLI,
the reports and the paper speak degrees and knots; each conversion goes through this module.

The knot: the paper's "2 kn" is read as 1.04 m/s (1 kn taken as 0.52 m/s), not the exact
1852/3600 m/s; see ``sptoc/vehicles/wl3.toml`` (``[speed]``) for the evidence. The exact knot
is :data:`KNOT_EXACT_M_S`; the vehicle file decides which one the paper's speeds mean.
"""

import math

KNOT_EXACT_M_S = 1852.0 / 3600.0


def deg(x_rad):
    """Radians to degrees (works on floats and NumPy arrays)."""
    return x_rad * (180.0 / math.pi)


def rad(x_deg):
    """Degrees to radians (works on floats and NumPy arrays)."""
    return x_deg * (math.pi / 180.0)


def wrap(ops, x_rad):
    """An angle wrapped to (-pi, pi] (ops-generic, see :mod:`sptoc.ops`): a 350 deg command
    from 0 deg is a -10 deg turn. The controllers call it on their inputs, the metrics on arrays."""
    return ops.atan2(ops.sin(x_rad), ops.cos(x_rad))


#: The paper states speeds in knots; its cruising speed "2 kn" is the vehicle file's u0.
PAPER_CRUISE_KN = 2.0


def knots_to_m_s(kn, vehicle=None):
    """Knots to m/s in the paper's knot: u0 / 2 kn of the vehicle file (0.52 m/s for WL-3).

    Without a vehicle the exact knot (1852/3600 m/s) is used.
    """
    per_kn = vehicle.u0 / PAPER_CRUISE_KN if vehicle is not None else KNOT_EXACT_M_S
    return kn * per_kn


def m_s_to_knots(u, vehicle=None):
    per_kn = vehicle.u0 / PAPER_CRUISE_KN if vehicle is not None else KNOT_EXACT_M_S
    return u / per_kn
