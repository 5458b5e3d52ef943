"""Metrics on synthetic signals with known answers."""

import math

import numpy as np
import pytest

from sptoc import metrics as M


def test_adjusting_time_of_a_first_order_response():
    # psi = 1 - exp(-t/tau): |psi - 1| <= 0.02 from t = tau ln 50 (closed form); the linear
    # interpolation between samples of dt = 1e-3 is exact to O(dt^2 / tau^2).
    tau, t_step, dt = 2.0, 1.0, 1e-3
    t = np.arange(0, 20, dt) + t_step
    err = -np.exp(-(t - t_step) / tau)
    assert M.adjusting_time(t, err, 0.02, t_step) == pytest.approx(tau * math.log(50), abs=1e-6)


def test_adjusting_time_undefined_and_immediate():
    t = np.linspace(0, 1, 11)
    assert M.adjusting_time(t, np.ones(11), 0.02, 0.0) is None  # never inside
    assert M.adjusting_time(t, np.zeros(11), 0.02, 0.0) == 0.0  # never outside
    # leaves the band again after entering: the LAST exit counts (at 0.65 by interpolation)
    err = np.array([1, 0, 0, 0, 0, 0, 0.03, 0.01, 0, 0, 0], dtype=float)
    assert M.adjusting_time(t, err, 0.02, 0.0) == pytest.approx(0.65)


def test_overshoot_in_the_step_direction():
    err = np.array([-1.0, -0.5, 0.1, 0.3, -0.05])
    assert M.overshoot(err, 1.0) == pytest.approx(0.3)
    assert M.overshoot(-err, -1.0) == pytest.approx(0.3)
    assert M.overshoot(np.array([-1.0, -0.1]), 1.0) == 0.0


def test_reversals_and_effort():
    t = np.arange(8) * 0.5
    d = np.array([0.0, 0.4, 0.4, 0.0, -0.4, -0.4, 0.1, 0.1])
    assert M.first_reversal(t, d, 0.0) == (2.0, 4)
    assert M.rudder_reversals(d) == 2
    assert M.rudder_effort(d, 0.5) == pytest.approx(0.5 * 1.8)
    assert M.first_reversal(t, np.abs(d), 0.0) == (None, None)


def test_reversals_in_band_count_from_the_first_entry():
    # the heading enters the 2 % band (0.02) at index 3; the rudder reverses twice before
    # (+ - +) and twice after (+ - + from index 3 on: + at 3, - at 4, + at 6)
    err = np.array([1.0, 0.5, 0.1, 0.01, -0.01, 0.03, 0.0, 0.0])
    d = np.array([0.4, -0.4, 0.4, 0.1, -0.1, 0.0, 0.2, 0.2])
    assert M.reversals_in_band(err, d, 0.02) == 2
    assert M.reversals_in_band(err[:3], d[:3], 0.02) is None  # never in the band


def test_settle_to_rest():
    t = np.arange(6, dtype=float)
    err = np.array([1.0, 0.5, 0.01, 0.01, 0.0, 0.0])
    r = np.array([0.0, 1.0, 0.5, 0.01, 0.0, 0.0])
    # heading in band from index 2, rate <= 2 % of its peak (1.0) from index 3
    assert M.settle_to_rest(t, err, r, 0.02, 0.0) == 3.0
    assert M.settle_to_rest(t, err, np.r_[r[:-1], 1.0], 0.02, 0.0) is None


def test_heading_error_wraps():
    assert M.heading_error(math.radians(350), 0.0) == pytest.approx(math.radians(-10))
