"""The rate-limited optimum of small steps: a rudder too slow to reach delta_max before it must
reverse (a triangle, or a trapezoid with short holds), with and without the servo lag.

What is expected and why:
- The guess's least squares in (t_s, t_c - t_s) has a plateau: while the reversal ends before
  the rudder crosses amidships, the end state does not depend on t_c (the command 0 after t_c
  carries the rudder on to zero at the same rate). Exact by construction of the trapezoid: the
  two end states agree to rounding. The ``crossing`` fit (the second unknown the time past
  amidships) solves its own equations, psi_e = r = 0 when the rudder is back at zero (the
  exact conditions it is fitted to; 1e-6 of the step), and reverses the rudder past amidships.
- Nomoto plant, rest-to-rest: the closed-form-in-arcs shooting ``rate_limited_rest`` (the
  generated ``nomoto_rate_arc`` composed arc by arc; its (1, -1, 1) sequence is the triangle),
  to 1e-6 relative, also with the servo lag 0.05 s (its holds then command arcs, the generated
  ``nomoto_lag_arc``; a triangle never holds, so it is the lagless triangle).
- Nomoto plant, adjusting time: no closed form; two independent bounds. Below: the band entry
  under the fastest rudder ``rate_limited_entry`` (ramp at R to full, then held: psi_e(t) is
  the rudder's convolution with the positive step response K (1 - exp(-t / T)), so no rudder
  turns faster). Above: ``rate_limited_band_cut``, the rate-limited rest-to-rest optimum to the
  band's far edge (closed-form shooting) cut where it enters the band, an admissible manoeuvre.
- WL-3 (no closed form): certified by the maximum principle (verify/certificate.py), and the
  lagged optimum no faster than the lagless one (the lagged rudder is a rate-limited one).
- ``bounded_ramps`` on the arcs read from WL-3 10 deg at 10 deg/s: the ramp from amidships is
  cut at delta_max / R (exact: the rudder reaches the bound then).
"""

import json
import math

import numpy as np
import pytest

from sptoc.cli import main
from sptoc.scenarios import Scenario
from sptoc.verify import adjusting
from sptoc.verify.guesses import RampedBangBang, ramped_bang_bang
from sptoc.verify.multiphase import Arc
from sptoc.verify.ocp import solve_direct
from sptoc.verify.optimum import arc_label, solve_optimum
from sptoc.verify.rudders.rate import bounded_ramps
from sptoc.verify.scenario import model_from_scenario

N = 50
CASES = [(5.0, 30.0), (2.0, 10.0)]  # (step deg, rudder rate deg/s)


def model(plant, step, rate, lag=0.0):
    return model_from_scenario(
        Scenario(plant=plant, volt=3.0, step_deg=step, rudder_rate_max_deg_s=rate, servo_lag_s=lag)
    )


def end_state(m, g: RampedBangBang, steps=4000):
    t = np.linspace(0.0, g.t_f, steps + 1)
    return m.simulate(g.control(t), np.diff(t), substeps=1)[:, -1]


@pytest.mark.slow
def test_the_plateau_of_the_first_fit():
    # WL-3 5 deg at 30 deg/s: two reversals that end before the rudder crosses amidships
    # (0.2 s and 0.5 s of -delta_max command) reach the same end state
    m = model("wl3", 5.0, 30.0)
    dm, R = m.delta_max, m.steering.rate
    t_s = 1.2  # past delta_max / R = 0.8 s: the rudder held at delta_max from 0.8 s
    a, b = (RampedBangBang(1.0, t_s, t_s + d, dm, R) for d in (0.2, 0.5))  # both < 0.8 s
    assert a.t_f == b.t_f
    assert end_state(m, a) == pytest.approx(end_state(m, b), rel=1e-12, abs=1e-15)
    # and the first fit stalls there: its rudder never goes past amidships
    assert np.min(np.sign(ramped_bang_bang(m).corners[1])) >= 0.0


@pytest.mark.slow
@pytest.mark.parametrize("plant", ["nomoto", "wl3"])
@pytest.mark.parametrize("lag", [0.0, 0.05])
@pytest.mark.parametrize("step,rate", CASES)
def test_the_crossing_guess_solves_its_equations(plant, lag, step, rate):
    m = model(plant, step, rate, lag)
    g = ramped_bang_bang(m, crossing=True)
    x = end_state(m, g)
    assert np.all(np.isfinite(x))
    assert abs(m.psi_e(x)) < 1e-6 * abs(m.step)
    assert abs(x[m.rate]) * m.nomoto_KT[1] < 1e-6 * abs(m.step)
    assert abs(x[m.rudder]) < 1e-12  # back at zero by construction
    assert np.min(g.corners[1]) < 0.0 < np.max(g.corners[1])  # the rudder reverses


@pytest.mark.slow
@pytest.mark.parametrize("lag", [0.0, 0.05])
@pytest.mark.parametrize("step,rate,arcs", [(5.0, 30.0, "+ =+ - +"), (2.0, 10.0, "+ - +")])
def test_nomoto_rest_agrees_with_the_closed_form(step, rate, arcs, lag):
    m = model("nomoto", step, rate, lag)
    opt = solve_optimum(m, "rest", n=N)
    corners, t_f, seq = adjusting.rate_limited_rest(m)
    assert opt.tf == pytest.approx(t_f, rel=1e-6)
    assert opt.switch_times == pytest.approx(corners, rel=0, abs=1e-6 * t_f)
    assert " ".join(arc_label(a) for a in opt.arcs) == arcs
    assert len(seq) == len(opt.arcs)
    if arcs == "+ - +":  # the triangle: the rudder never reaches delta_max
        assert np.max(np.abs(opt.refined.x[m.rudder])) < 0.9 * m.delta_max
    assert opt.ok, opt.failed_checks


@pytest.mark.slow
@pytest.mark.parametrize("step,rate", CASES)
def test_nomoto_adjusting_between_its_bounds(step, rate):
    m = model("nomoto", step, rate)
    opt = solve_optimum(m, "adjusting", n=N)
    assert opt.ok, opt.failed_checks
    lower, upper = adjusting.rate_limited_entry(m), adjusting.rate_limited_band_cut(m)
    assert lower < opt.tf < upper
    assert all(math.isfinite(float(v)) for v in opt.direct.durations)


@pytest.mark.slow
@pytest.mark.parametrize("metric", ["rest", "adjusting"])
@pytest.mark.parametrize("step,rate", CASES)
def test_wl3_small_steps_certify(step, rate, metric):
    plain = solve_optimum(model("wl3", step, rate), metric, n=N)
    lag = solve_optimum(model("wl3", step, rate, 0.05), metric, n=N)
    for opt in (plain, lag):
        assert opt.refined.status == "Solve_Succeeded"
        assert opt.ok, opt.failed_checks
        delta = opt.refined.x[opt.model.rudder]
        assert np.max(np.abs(delta)) <= opt.model.delta_max * (1 + 1e-9)
    assert lag.tf >= plain.tf * (1 - 1e-9)


@pytest.mark.slow
def test_a_direct_adjusting_guess_is_never_nan():
    # the case that gave a NaN phase bound (band entry at t = 0) and Invalid_Guess
    m = model("wl3", 5.0, 30.0)
    direct = solve_direct(m, N, "adjusting")
    assert direct.status == "Solve_Succeeded"
    assert np.all(np.isfinite(direct.durations)) and float(direct.durations[0]) > 0.0


def test_bounded_ramps_cuts_a_ramp_at_the_bound():
    m = model("wl3", 10.0, 10.0)
    tau = m.steering.ramp_time(m)
    found = [Arc(1.0, 0.0, 2.4136), Arc(-1.0, 2.4136, 6.1518), Arc(1.0, 6.1518, 7.9)]
    out = bounded_ramps(m, found)
    assert [arc_label(a) for a in out] == ["+", "=+", "-", "+"]
    assert out[0].end == pytest.approx(tau, rel=1e-15)
    assert out[1].end == 2.4136 and out[2:] == found[1:]
    assert bounded_ramps(m, [Arc(1.0, 0.0, 2.3), Arc(-1.0, 2.3, 6.0)]) is None


@pytest.mark.slow
def test_wl3_rest_with_a_hold_shorter_than_an_interval():
    # read as + - + - (the hold smeared into the first ramp), refined as + =+ - + -
    opt = solve_optimum(model("wl3", 2.0, 30.0), "rest", n=N)
    assert [arc_label(a) for a in opt.arcs] == ["+", "=+", "-", "+", "-"]
    assert opt.arcs[1].duration < opt.direct.durations[0] / N  # shorter than an interval
    assert opt.ok, opt.failed_checks


@pytest.mark.slow
def test_cli_the_reported_case(capsys):
    argv = ["optimum", "--plant", "wl3", "--step", "5", "--volt", "3", "--metric", "adjusting"]
    assert main([*argv, "--rudder-rate-max", "30", "--n", str(N), "--json", "-"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["certificate_ok"] and out["ipopt_status"] == "Solve_Succeeded"
    assert [a["type"] for a in out["arcs"]] == [
        "delta_dot=+rate",
        "delta=+delta_max",
        "delta_dot=-rate",
    ]
