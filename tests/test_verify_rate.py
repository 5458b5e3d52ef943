"""The rate-limited minimum-time OCP: the rudder is a state, its rate the control.

What is expected and why:
- Nomoto plant, rest-to-rest: an independent formulation, the closed-form-in-arcs shooting
  ``verify.adjusting.rate_limited_rest`` (the generated ``nomoto_rate_arc`` of
  derivations/rudder_rate.py composed arc by arc, scipy's least squares; no transcription, no
  IPOPT). The refined optimum agrees to 1e-6 relative (the brief's bound; RK4 on arcs of fixed
  control with the corners placed exactly gives about 1e-9).
- As the rate R grows the optimum tends to the ideal rudder's, and its excess over it in units
  of tau = delta_max / R tends to the constant derived in derivations/rudder_rate.py: 1
  rest-to-rest, 1/2 for the adjusting time entered under full rudder. The remainder is
  O(tau^2), so the distance to the constant shrinks about in proportion to 1/R.
- Nomoto, adjusting time with a fast rudder: the band is entered under full rudder, the time
  of the closed form ``rate_limited_entry`` (ramp, then full rudder until psi_e = band).
- The certificate's checks hold (tolerances and their reasons in verify/certificate.py).
- The generated arc law against a numerical integration of (8) with the rudder ramped
  (scipy's solve_ivp at rtol 1e-12).
"""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sptoc.cli import main
from sptoc.errors import InputError, SolverFailed
from sptoc.laws.rudder_rate import nomoto_rate_arc, rate_limit_cost
from sptoc.ops import FLOAT
from sptoc.scenarios import Scenario
from sptoc.verify import adjusting
from sptoc.verify.guesses import ramped_bang_bang
from sptoc.verify.model import rate_limited
from sptoc.verify.ocp import solve_direct
from sptoc.verify.optimum import arc_label, solve_optimum
from sptoc.verify.phases import Guess, Settings, solve
from sptoc.verify.rudders.ideal import IDEAL
from sptoc.verify.scenario import model_from_scenario

N = 50


def nomoto(rate=None, step=30.0):
    return model_from_scenario(
        Scenario(
            plant="nomoto", controller="toc", volt=3.0, step_deg=step, rudder_rate_max_deg_s=rate
        )
    )


@pytest.fixture(scope="module")
def ideal():
    return {m: solve_optimum(nomoto(), m, n=N) for m in ("rest", "adjusting")}


@pytest.mark.parametrize(
    "rate,arcs",
    [(2.5, "+ - +"), (10.0, "+ =+ - +"), (1000.0, "+ =+ - =- +")],
)
def test_rest_agrees_with_the_closed_form_shooting(rate, arcs):
    model = nomoto(rate)
    opt = solve_optimum(model, "rest", n=N)
    corners, t_f, seq = adjusting.rate_limited_rest(model)
    assert opt.tf == pytest.approx(t_f, rel=1e-6)
    assert opt.switch_times == pytest.approx(corners, rel=0, abs=1e-6 * t_f)
    assert " ".join(arc_label(a) for a in opt.arcs) == arcs  # (triangle, one-sided, trapezoid)
    assert len(seq) == len(opt.arcs)
    assert opt.certificate["closed_form_tf"].ok and opt.ok, opt.certificate


@pytest.mark.slow
@pytest.mark.parametrize(
    "metric,const,rates", [("rest", 1.0, (10.0, 200.0, 1000.0)), ("adjusting", 0.5, (10.0, 1000.0))]
)
def test_convergence_to_the_ideal_rudder(ideal, metric, const, rates):
    # the excess over the ideal rudder, in units of tau = delta_max / R, against the derived
    # first-order constants (rate_limit_cost: tau rest-to-rest, tau / 2 adjusting)
    excess, distance = [], []
    for rate in rates:
        model = nomoto(rate)
        opt = solve_optimum(model, metric, n=N)
        assert opt.ok, (rate, opt.certificate)
        tau = model.delta_max / model.steering.rate
        first = rate_limit_cost(FLOAT, model.delta_max, model.steering.rate)
        assert first[0 if metric == "rest" else 1] == pytest.approx(const * tau, rel=1e-15)
        excess.append(opt.tf - ideal[metric].tf)
        distance.append(abs(excess[-1] / tau - const))
    assert all(e > 0 for e in excess) and excess == sorted(excess, reverse=True)
    # O(tau^2) remainder: 5x the rate (or more) at least thirds the distance to the constant
    assert distance[-1] < distance[-2] / 3
    assert distance[-1] < 0.02


@pytest.mark.slow
def test_adjusting_with_a_fast_rudder_is_entered_under_full_rudder():
    model = nomoto(1000.0)
    opt = solve_optimum(model, "adjusting", n=N)
    assert [arc_label(a) for a in opt.arcs] == ["+", "=+"]
    assert opt.tf == pytest.approx(adjusting.rate_limited_entry(model), rel=1e-7)
    assert opt.ok, opt.certificate


def test_certificate_of_a_trapezoid():
    model = nomoto(200.0)
    opt = solve_optimum(model, "rest", n=N)
    assert [a.bound for a in opt.arcs] == [False, True, False, True, False]
    c = opt.certificate
    assert opt.ok, {k: v for k, v in c.items() if not v.ok}
    assert c["hamiltonian_zero"].value < 1e-6
    assert c["switching_sign"].value == 1.0  # delta_dot = -rate sign(lambda_delta) on ramps
    assert c["switching_function_at_switches"].value < 1e-4  # also at the holds' ends
    assert c["state_constraint_sign"].value == 1.0  # eta > 0 on both holds
    assert c["state_constraint_multiplier"].value < 2e-4  # pin multiplier = integral of eta
    assert c["costates_11"].value < 1e-5  # lambda_psi, lambda_r still follow (11)
    assert c["n_switches"].value == 2  # + -> - -> + in delta_dot: Feldbaum's n - 1, n = 3
    # the NLP multiplier of each pin has the sign of its bound (s nu > 0)
    first = np.concatenate([[0], np.cumsum([ph.intervals for ph in opt.refined.phases])])
    pins = [
        np.sign(ph.hold) * opt.refined.nu[model.rudder, first[p]]
        for p, ph in enumerate(opt.refined.phases)
        if ph.hold is not None
    ]
    assert len(pins) == 2 and min(pins) > 0


@pytest.mark.slow
def test_wl3_adjusting_converges_and_certifies():
    # the target case: 30 deg, 3 V, 10 deg/s, as sptoc optimum runs it (N = 100)
    sc = Scenario(plant="wl3", volt=3.0, step_deg=30.0, rudder_rate_max_deg_s=10.0)
    opt = solve_optimum(model_from_scenario(sc), "adjusting", n=100)
    assert opt.refined.status == "Solve_Succeeded"
    assert opt.ok, {k: v for k, v in opt.certificate.items() if not v.ok}
    assert [arc_label(a) for a in opt.arcs] == ["+", "=+", "-"]
    assert "state_constraint_multiplier" in opt.certificate
    assert "smoothing_shift" in opt.certificate  # certified on the smoothed twin
    # the rudder starts and ends amidships and stays within its bounds
    delta = opt.refined.x[opt.model.rudder]
    assert delta[0] == 0.0 and abs(delta[-1]) < 1e-12
    assert np.max(np.abs(delta)) <= opt.model.delta_max * (1 + 1e-9)


def test_the_guess_is_the_trapezoid_on_the_nomoto_plant():
    model = nomoto(60.0)
    _, t_f, _ = adjusting.rate_limited_rest(model)
    assert ramped_bang_bang(model).t_f == pytest.approx(t_f, rel=1e-4)


def test_the_arc_law_against_a_numerical_integration():
    K, T = 0.19, 0.7
    rng = np.random.default_rng(3)
    for _ in range(5):
        psi0, r0, d0, u = rng.uniform(-0.5, 0.5, 4)
        t = float(rng.uniform(0.1, 4.0))

        def rhs(_, x, u=u):
            return [-x[1], (K * x[2] - x[1]) / T, u]

        num = solve_ivp(rhs, (0.0, t), [psi0, r0, d0], rtol=1e-12, atol=1e-14).y[:, -1]
        got = nomoto_rate_arc(FLOAT, psi0, r0, d0, u, t, K, T)
        np.testing.assert_allclose(got, num, rtol=0, atol=1e-10)


def test_without_a_rate_nothing_changes():
    model = nomoto()
    assert model.steering is IDEAL and model.state_names == ("psi_e", "r")
    assert model.u_max == model.delta_max


def test_unconverged_solve_reports_its_status():
    model = nomoto(10.0)
    direct = solve_direct(model, 20)
    guess = Guess(direct.durations, direct.x, direct.u)
    with pytest.raises(SolverFailed) as info:
        solve(model, direct.phases, guess, hit_target=True, settings=Settings(max_iter=1))
    assert info.value.status == "Maximum_Iterations_Exceeded"


@pytest.mark.parametrize("rate", [0.0, -5.0, float("nan"), float("inf"), 1e-300])
def test_bad_rate_is_refused(rate):
    with pytest.raises(InputError):
        rate_limited(nomoto(), math.radians(rate))


def test_cli_optimum_with_a_rate_limit(capsys):
    argv = ["optimum", "--plant", "nomoto", "--step", "30", "--n", str(N)]
    assert main([*argv, "--rudder-rate-max", "60", "--json", "-"]) == 0
    out = json.loads(capsys.readouterr().out)
    # today's keys, the plant parameters, and what the rate adds
    keys = "tf_s switch_times_s n_switches method converged ipopt_status solve_s certificate"
    assert set(keys.split()) | {"K", "T", "delta_max_deg", "rudder_rate_max_deg_s"} <= set(out)
    assert out["rudder_rate_max_deg_s"] == pytest.approx(60.0)
    assert [a["type"] for a in out["arcs"]] == [
        "delta_dot=+rate",
        "delta=+delta_max",
        "delta_dot=-rate",
        "delta_dot=+rate",
    ]
    assert out["arcs"][0]["delta_dot_deg_s"] == pytest.approx(60.0)
    assert out["arcs"][1]["rudder_deg"] == pytest.approx(24.0)
    assert out["n_switches"] == len(out["switch_times_s"]) == 3
    assert out["tf_s"] == pytest.approx(out["closed_form"]["tf_s"], rel=1e-6)
    assert out["certificate_ok"] and out["ipopt_status"] == "Solve_Succeeded"


@pytest.mark.parametrize("value", ["0", "-5", "nan", "inf", "1e-300"])
def test_cli_bad_rate_exits_2(value, capsys):
    assert main(["optimum", "--plant", "nomoto", "--rudder-rate-max", value]) == 2
    err = capsys.readouterr().err
    assert "rate" in err and "Traceback" not in err
