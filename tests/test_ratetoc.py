"""RATETOC: the braking curve of the rate-limited rudder (sptoc.laws.ratetoc) and the controller
that brakes on it (sptoc.controllers.ratetoc).

Expected values: the laws against an independent integration of the Nomoto model (8), T r' + r
= K delta(t), with the trapezoidal or triangular rudder written out as a function of time
(scipy's solve_ivp at rtol 1e-12, no closed form used); the controller against the certified
optimum of the same rudder (``sptoc optimum --plant wl3 --metric adjusting --step 30 --volt V
--rudder-rate-max R --servo-lag 0.05``, solved and certified on 2026-12-22: 7.897921 s at 3 V,
30 deg/s; 9.062179 s at 3 V, 10 deg/s; 5.455714 s at 5 V, 10 deg/s), the 2 % band of the step
(35) and the rudder's sign changes after the band entry (sptoc.metrics.reversals_in_band); the
compiled path against the reference loop (to rounding, as tests/test_fastpath.py), the exported
C against the Python step (1e-12 rad, as tests/test_export_c.py).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from test_export_c import assert_same_loop, loop, needs_cc
from test_fastpath import assert_agree, both, short

from sptoc import metrics as M
from sptoc import ops as O
from sptoc.laws import ratetoc as curve
from sptoc.scenarios import Scenario
from sptoc.simulation import build, simulate

K, T, DM = 0.19, 0.7, math.radians(24.0)


def integrate(rho, d, legs):
    """(psi turned, r) at the end of the rudder legs [(rate, duration), ...] from (rho, d): (8)
    integrated numerically, the rudder the piecewise-linear function of time."""
    psi, r, delta = 0.0, rho, d
    for rate, dur in legs:
        sol = solve_ivp(
            lambda t, y, d0=delta, u=rate: [y[1], (K * (d0 + u * t) - y[1]) / T],
            (0.0, dur),
            [psi, r],
            rtol=1e-12,
            atol=1e-14,
        )
        psi, r = sol.y[0, -1], sol.y[1, -1]
        delta += rate * dur
    return psi, r


@pytest.mark.parametrize(("rho", "d", "rate_deg"), [(0.07, DM, 300.0), (0.05, 0.1, 600.0)])
def test_the_trapezoid_stops_the_yaw_where_the_integration_does(rho, d, rate_deg):
    R = math.radians(rate_deg)
    X = curve.trapezoid_hold(O.FLOAT, rho, d, K, T, R, DM)
    assert 0.0 < X <= 1.0  # a trapezoid at these fast rudders
    h = -T * math.log(X)
    psi, r = integrate(rho, d, [(-R, (d + DM) / R), (0.0, h), (R, DM / R)])
    assert abs(r) < 1e-10
    D = curve.trapezoid_distance(O.FLOAT, rho, d, h, K, T, R, DM)
    assert D == pytest.approx(psi, rel=1e-9)


@pytest.mark.parametrize(("rho", "d", "d1"), [(0.05, DM, -0.2), (0.02, 0.0, -0.1)])
def test_the_triangle_is_the_integration_and_its_slope_the_difference_quotient(rho, d, d1):
    R = math.radians(10.0)
    r_end, slope, D = curve.triangle_end(O.FLOAT, rho, d, d1, K, T, R)
    psi, r = integrate(rho, d, [(-R, (d - d1) / R), (R, -d1 / R)])
    assert r_end == pytest.approx(r, rel=1e-9, abs=1e-12)
    assert D == pytest.approx(psi, rel=1e-9)
    eps = 1e-6
    up = curve.triangle_end(O.FLOAT, rho, d, d1 + eps, K, T, R)[0]
    down = curve.triangle_end(O.FLOAT, rho, d, d1 - eps, K, T, R)[0]
    assert slope == pytest.approx((up - down) / (2 * eps), rel=1e-6)


def test_the_controllers_triangle_ends_at_rest():
    """The Newton root delta_1 of the controller's curve: the integration ends with r = 0."""
    su = build(scenario(10.0))
    c = su.controller
    R = c.rate
    rho, d = 0.05, DM
    D, trapezoid, d1 = c.braking_distance_rate(O.FLOAT, rho, d, K, T)
    assert not trapezoid and -DM < d1 < 0.0
    psi, r = integrate(rho, d, [(-R, (d - d1) / R), (R, -d1 / R)])
    assert abs(r) < 1e-9 and D == pytest.approx(psi, rel=1e-9)


def scenario(rate, step=30.0, volt=3.0, after=30.0, lag=0.05):
    return Scenario(
        name="ratetoc",
        plant="wl3",
        controller="ratetoc",
        step_deg=step,
        volt=volt,
        t_step=1.0,
        duration=1.0 + after,
        rudder_rate_max_deg_s=rate,
        servo_lag_s=lag,
        disturbance=False,
    )


#: the certified optima (s) of the 30 deg step with the 0.05 s lag (module doc), by (rate, volt)
OPTIMA = {(30.0, 3.0): 7.897921, (10.0, 3.0): 9.062179, (10.0, 5.0): 5.455714}


@pytest.mark.slow
@pytest.mark.parametrize(("rate", "volt"), list(OPTIMA))
def test_it_settles_without_a_reversal_after_the_band_entry(rate, volt):
    step, optimum = 30.0, OPTIMA[rate, volt]
    res = simulate(scenario(rate, step, volt), path="fast")
    m = res.metrics()
    band = 0.02 * math.radians(step)
    assert m["adjusting_time_s"] is not None
    assert m["overshoot_deg"] < math.degrees(band)
    err = math.radians(step) - res.psi
    assert M.reversals_in_band(err, res.delta, band) == 0
    assert optimum <= m["adjusting_time_s"] <= 1.03 * optimum


@pytest.mark.parametrize("rate", [None, 30.0])
def test_the_compiled_path_is_the_reference(rate):
    sc = short("sptoc-3v", after=3.0, controller="ratetoc", rudder_rate_max_deg_s=rate)
    assert_agree(*both(sc.with_(servo_lag_s=0.05 if rate else 0.0)))


def test_on_an_instant_rudder_it_is_sytoc():
    sc = short("sptoc-3v", after=3.0)
    a = simulate(sc.with_(controller="ratetoc"), path="reference")
    b = simulate(sc.with_(controller="sytoc"), path="reference")
    np.testing.assert_array_equal(a.delta, b.delta)


@pytest.mark.slow
@needs_cc
@pytest.mark.parametrize("rate", [None, 30.0])
def test_the_c_step_is_the_python_step(rate, tmp_path):
    lag = 0.05 if rate else 0.0
    assert_same_loop(
        loop("ratetoc", rudder_rate_max_deg_s=rate, servo_lag_s=lag, disturbance=False), tmp_path
    )
