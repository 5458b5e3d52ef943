"""The one place where units cross the API boundary.

Inside sptoc every angle is in radians, every rate in rad/s and every speed in m/s. The CLI,
the reports and the paper speak degrees and knots; each conversion goes through this module.

The knot is the real one, 1852/3600 m/s (:data:`KNOT_EXACT_M_S`), on every vehicle. The paper's
"2 kn" read as 1.04 m/s is a property of the WL-3 file, whose ``u0`` and propeller table are in
m/s already (``sptoc/vehicles/wl3.toml``, ``[speed]``, with the evidence), not of this module.
"""

import math

KNOT_EXACT_M_S = 1852.0 / 3600.0


def deg(x_rad):
    """Radians to degrees (works on floats and NumPy arrays).

    Parameters
    ----------
    x_rad : float or numpy.ndarray
        An angle (rad), or an angular rate or acceleration per second (rad/s, rad/s^2).

    Returns
    -------
    float or numpy.ndarray
        The same in degrees (deg, deg/s, deg/s^2).
    """
    return x_rad * (180.0 / math.pi)


def rad(x_deg):
    """Degrees to radians (works on floats and NumPy arrays).

    Parameters
    ----------
    x_deg : float or numpy.ndarray
        An angle (deg), or its rate (deg/s).

    Returns
    -------
    float or numpy.ndarray
        The same in radians (rad, rad/s).
    """
    return x_deg * (math.pi / 180.0)


def wrap(ops, x_rad):
    """An angle wrapped to (-pi, pi] (ops-generic, see :mod:`sptoc.ops`): a 350 deg command
    from 0 deg is a -10 deg turn. The controllers call it on their inputs, the metrics on arrays.

    Parameters
    ----------
    ops : namespace
        The arithmetic (:data:`sptoc.ops.FLOAT`, :data:`sptoc.ops.NUMPY`, ``casadi_ops()``).
    x_rad : float, array or symbol
        The angle (rad).

    Returns
    -------
    float, array or symbol
        atan2(sin x, cos x), in (-pi, pi].
    """
    return ops.atan2(ops.sin(x_rad), ops.cos(x_rad))


def knots_to_m_s(kn):
    """Knots to m/s (1 kn = 1852/3600 m/s).

    Parameters
    ----------
    kn : float or numpy.ndarray
        A speed in knots.

    Returns
    -------
    float or numpy.ndarray
        The speed in m/s.
    """
    return kn * KNOT_EXACT_M_S


def m_s_to_knots(u):
    """m/s to knots (1 kn = 1852/3600 m/s).

    Parameters
    ----------
    u : float or numpy.ndarray
        A speed in m/s.

    Returns
    -------
    float or numpy.ndarray
        The speed in knots.
    """
    return u / KNOT_EXACT_M_S
