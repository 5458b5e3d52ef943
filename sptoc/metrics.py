"""Metrics of a closed-loop run: plain functions of the sampled arrays (SI units, radians).

The step metrics are measured on the response to the setpoint change: from the sample at which
psi_d changes (``t_step``) up to the end of the run or, when the run has a sea disturbance, up to
its onset (the paper's Table 8 times are step responses; the disturbance at 150 s is a separate
event, summarised by :func:`disturbance_peak`). Every time is measured FROM the setpoint change.

- :func:`adjusting_time`: the paper's 2 % adjusting time: the time after which
  |psi - psi_d| <= 2 % of |step| for the rest of the window. The last exit from the band is
  located by linear interpolation of |psi - psi_d| between the two samples around it (the
  heading is smooth over a sample, so the error is O(Ts^2)); ``None`` if the heading is outside
  the band at the end of the window (it never settles in the run).
- :func:`overshoot`: the largest excursion beyond psi_d in the direction of the step (>= 0).
- :func:`first_reversal`: the first sample at which the rudder's sign is opposite to the sign it
  first took after the step (the rudder is held over each sample, so a reversal happens at a
  sample instant; no interpolation). Also returns that sample's index.
- :func:`rudder_reversals`: the number of sign changes of the rudder (angles within
  :data:`RUDDER_DEADBAND` of zero skipped).
- :func:`reversals_in_band`: the rudder reversals from the heading's first entry into the 2 %
  band to the end of the window (the hunting a controller does once it is nearly there).
- :func:`rudder_effort`: the integral of |delta| dt (rad s): exact for the held rudder.
- :func:`reversals_per_s`, :func:`rudder_rate_rms`: how busy the rudder is (sign changes per
  second; the RMS of its rate from sample to sample).
- :func:`settle_to_rest`: the first sample from which the heading stays in the 2 % band AND
  |r| stays <= 2 % of the window's peak |r| (the rate band scales with the manoeuvre).
"""

from __future__ import annotations

import numpy as np

from sptoc import ops as O
from sptoc.units import wrap

BAND = 0.02


def heading_error(psi, psi_d) -> np.ndarray:
    """psi - psi_d wrapped to (-pi, pi] (rad).

    Parameters
    ----------
    psi, psi_d : array_like
        Heading and its setpoint (rad), the same shape.

    Returns
    -------
    numpy.ndarray
        The wrapped heading error (rad).
    """
    return np.asarray(wrap(O.NUMPY, np.asarray(psi) - np.asarray(psi_d)), dtype=float)


def _last_out(inside: np.ndarray) -> int | None:
    """Index of the last False of ``inside``, or None when all are True."""
    out = np.flatnonzero(~inside)
    return int(out[-1]) if out.size else None


def adjusting_time(t, err, band: float, t_step: float) -> float | None:
    """2 % adjusting time (s from t_step) of |err| over a window starting at the step sample.

    The last sample outside the band and the next one are interpolated linearly for the time
    |err| falls to ``band``.

    Parameters
    ----------
    t : array_like
        Sample times (s) of the window.
    err : array_like
        Heading error (rad) at ``t``.
    band : float
        The band (rad): 2 % of the step.
    t_step : float
        Time of the setpoint change (s).

    Returns
    -------
    float or None
        Seconds from ``t_step`` after which |err| stays within ``band``; 0.0 when it never
        leaves it, None when it is outside at the window's last sample (never keeps the band).
    """
    a = np.abs(np.asarray(err, dtype=float))
    k = _last_out(a <= band)
    if k is None:
        return 0.0
    if k == a.size - 1:
        return None
    frac = (a[k] - band) / (a[k] - a[k + 1])
    return float(t[k] + frac * (t[k + 1] - t[k]) - t_step)


def overshoot(err, step_sign: float) -> float:
    """max(0, max(sign(step) (psi - psi_d))) (rad) over the window.

    Parameters
    ----------
    err : array_like
        Heading error psi - psi_d (rad) over the window.
    step_sign : float
        The sign of the step (+1 or -1).

    Returns
    -------
    float
        The overshoot past the setpoint (rad), 0.0 when there is none.
    """
    return float(max(0.0, np.max(step_sign * np.asarray(err, dtype=float))))


#: A rudder angle below this (rad, 6e-5 deg) has no sign for the reversal metrics: far below any
#: rudder servo's resolution and far above the ~1e-15 rad rounding noise of a rudder at rest (where
#: the two simulation paths, equal to 1e-15, would otherwise count different sign flips).
RUDDER_DEADBAND = 1e-6


def _signs(delta) -> np.ndarray:
    d = np.asarray(delta, dtype=float)
    return np.where(np.abs(d) > RUDDER_DEADBAND, np.sign(d), 0.0)


def first_reversal(t, delta, t_step: float) -> tuple[float | None, int | None]:
    """(time from t_step, index) of the first rudder sign reversal, or (None, None).

    Parameters
    ----------
    t : array_like
        Sample times (s).
    delta : array_like
        Rudder angle (rad) at ``t``; below :data:`RUDDER_DEADBAND` it has no sign.
    t_step : float
        Time of the setpoint change (s).

    Returns
    -------
    tuple of (float or None, int or None)
        The first sample whose rudder sign is opposite to the first signed sample's: its time
        from ``t_step`` and its index; (None, None) when the rudder never reverses.
    """
    s = _signs(delta)
    nz = np.flatnonzero(s)
    if nz.size == 0:
        return None, None
    first = s[nz[0]]
    opp = nz[s[nz] == -first]
    if opp.size == 0:
        return None, None
    k = int(opp[0])
    return float(t[k] - t_step), k


def rudder_reversals(delta) -> int:
    """Sign changes of the rudder, angles within :data:`RUDDER_DEADBAND` of 0 skipped.

    Parameters
    ----------
    delta : array_like
        Rudder angle (rad) per sample.

    Returns
    -------
    int
        The number of sign changes between successive signed samples.
    """
    s = _signs(delta)
    s = s[s != 0]
    return int(np.count_nonzero(s[1:] != s[:-1]))


def reversals_in_band(err, delta, band: float) -> int | None:
    """Rudder reversals (:func:`rudder_reversals`) from the first sample with |err| <= band to
    the end of the window; None when the heading never enters the band.

    Parameters
    ----------
    err : array_like
        Heading error (rad) per sample.
    delta : array_like
        Rudder angle (rad) at the same samples.
    band : float
        The band (rad).

    Returns
    -------
    int or None
        The reversals inside the band, None when |err| never reaches ``band``.
    """
    inside = np.flatnonzero(np.abs(np.asarray(err, dtype=float)) <= band)
    if not inside.size:
        return None
    return rudder_reversals(np.asarray(delta, dtype=float)[int(inside[0]) :])


def rudder_effort(delta, ts: float) -> float:
    """Integral of |delta| dt (rad s) of the held rudder.

    Parameters
    ----------
    delta : array_like
        Rudder angle (rad) held over each sample.
    ts : float
        Sample time (s).

    Returns
    -------
    float
        sum |delta_k| Ts (rad s).
    """
    return float(np.sum(np.abs(np.asarray(delta, dtype=float))) * ts)


def settle_to_rest(t, err, r, band: float, t_step: float) -> float | None:
    """First time (s from t_step) after which |err| <= band and |r| <= 2 % of the peak |r|.

    Parameters
    ----------
    t : array_like
        Sample times (s).
    err : array_like
        Heading error (rad) at ``t``.
    r : array_like
        Yaw rate (rad/s) at ``t``.
    band : float
        The heading band (rad).
    t_step : float
        Time of the setpoint change (s).

    Returns
    -------
    float or None
        The time of the first sample from which both stay inside, from ``t_step`` (no
        interpolation); 0.0 when they never leave, None when the last sample is outside.
    """
    r = np.abs(np.asarray(r, dtype=float))
    inside = (np.abs(np.asarray(err, dtype=float)) <= band) & (r <= BAND * float(np.max(r)))
    k = _last_out(inside)
    if k is None:
        return 0.0
    if k == inside.size - 1:
        return None
    return float(t[k + 1] - t_step)


def disturbance_peak(err) -> float:
    """Largest |psi - psi_d| (rad) after the disturbance's onset.

    Parameters
    ----------
    err : array_like
        Heading error (rad) from the disturbance's onset on.

    Returns
    -------
    float
        max |err| (rad).
    """
    return float(np.max(np.abs(np.asarray(err, dtype=float))))


def reversals_per_s(delta, ts: float) -> float:
    """Rudder sign changes (:func:`rudder_reversals`) per second of the samples ``delta``.

    Parameters
    ----------
    delta : array_like
        Rudder angle (rad) per sample.
    ts : float
        Sample time (s).

    Returns
    -------
    float
        Reversals over the samples' duration, len(delta) Ts (1/s).
    """
    d = np.asarray(delta, dtype=float)
    return rudder_reversals(d) / (d.size * ts)


def rudder_rate_rms(delta, ts: float) -> float:
    """Root mean square of the rudder's rate (rad/s) from sample to sample, (delta_k+1 -
    delta_k) / Ts: a held rudder's jumps count as the rate a servo would need to follow it.

    Parameters
    ----------
    delta : array_like
        Rudder angle (rad) per sample (at least two).
    ts : float
        Sample time (s).

    Returns
    -------
    float
        The RMS rate (rad/s).
    """
    return float(np.sqrt(np.mean((np.diff(np.asarray(delta, dtype=float)) / ts) ** 2)))
