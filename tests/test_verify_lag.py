"""The minimum-time OCP with the servo lag: the rudder a state following the command.

What is expected and why:
- Nomoto plant, rest-to-rest: an independent formulation, closed-form shooting on the arcs
  (the generated ``nomoto_lag_arc`` of derivations/rudder_rate.py for the arcs with the command
  held, ``nomoto_rate_arc`` for the ramps; scipy's least squares on the arc durations; no
  transcription, no IPOPT: ``verify.adjusting.lagged_rest`` and ``rate_limited_rest``). The
  refined optimum agrees to 1e-6 relative (the brief's bound; RK4 at T_s / 8 with the switches
  placed exactly gives about 1e-11).
- As T_s -> 0 the optimum tends to the lagless one. Without a rate limit the excess is first
  order, c T_s, with c derived in derivations/rudder_rate.py (``lag_cost``): 2 ln 2
  rest-to-rest (a lagged jump is the jump delayed by T_s, and the last arc lasts T_s ln 2), 1
  for the adjusting time entered under full command; the remainder is O(T_s^2), so the distance
  of excess / T_s to c halves with T_s. With a rate limit the lagged rudder ramps as the
  rate-limited one does and only meets the bound differently, a difference of O(T_s^2)
  (``lag_rate_order``): halving T_s quarters the excess (4 + O(T_s)), and the excess is, to
  leading order, the rudder area R T_s^2 / 2 the lag loses at the hold's entry (derived) times
  the lagless optimum's multiplier density there (the maximum principle's sensitivity).
- The simulator's ServoPlant (its generated servo laws, its RK4) driven open loop with the
  optimum's command reproduces the optimum's states: both integrate the same servo by RK4 at
  T_s / 8 or finer, so they agree to their integration error (~1e-10; tolerance 1e-8).
- The certificate's checks hold (tolerances and their reasons in verify/certificate.py).
- Bad input exits 2 before any solve (the simulator's check_servo).
"""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sptoc.cli import main
from sptoc.errors import InputError, SolverFailed
from sptoc.laws.rudder_rate import lag_cost, nomoto_lag_arc
from sptoc.ops import FLOAT
from sptoc.scenarios import Scenario
from sptoc.verify import adjusting
from sptoc.verify.model import lagged
from sptoc.verify.ocp import solve_direct
from sptoc.verify.optimum import arc_label, solve_optimum
from sptoc.verify.phases import Guess, Settings, solve
from sptoc.verify.replay import simulator_replay
from sptoc.verify.scenario import model_from_scenario
from sptoc.verify.studies import lag_convergence

N = 50


def scenario(plant="nomoto", rate=None, lag=0.05, step=30.0):
    return Scenario(
        plant=plant,
        controller="toc",
        volt=3.0,
        step_deg=step,
        rudder_rate_max_deg_s=rate,
        servo_lag_s=lag,
    )


def labels(opt):
    return " ".join(arc_label(a) for a in opt.arcs)


@pytest.mark.slow
@pytest.mark.parametrize("lag", [0.05, 0.02])
def test_lag_rest_agrees_with_the_closed_form_shooting(lag):
    model = model_from_scenario(scenario(lag=lag))
    opt = solve_optimum(model, "rest", n=N)
    switch, t_f, seq = adjusting.lagged_rest(model)
    assert opt.tf == pytest.approx(t_f, rel=1e-6)
    assert opt.switch_times == pytest.approx(switch, rel=0, abs=1e-6 * t_f)
    assert labels(opt) == "+ - +" and seq == (1, -1, 1)
    # the last arc brings the rudder from delta_2 (-delta_max to e^(-h_2/T_s)) to zero under
    # the command +delta_max: T_s ln(1 - delta_2 / delta_max), T_s ln 2 as T_s -> 0 (derived)
    k = int(np.argmin(np.abs(opt.refined.t - opt.switch_times[-1])))
    delta_2 = opt.refined.x[model.rudder, k]
    last = lag * math.log(1.0 - delta_2 / model.delta_max)
    assert t_f - switch[-1] == pytest.approx(last, rel=1e-6)
    assert last == pytest.approx(lag * math.log(2.0), rel=1e-3)
    assert opt.certificate["closed_form_tf"].ok and opt.ok, opt.certificate


@pytest.mark.slow
def test_lag_and_rate_rest_agrees_with_the_closed_form_shooting():
    model = model_from_scenario(scenario(rate=30.0, lag=0.05))
    opt = solve_optimum(model, "rest", n=N)
    corners, t_f, seq = adjusting.rate_limited_rest(model)
    assert opt.tf == pytest.approx(t_f, rel=1e-6)
    assert opt.switch_times == pytest.approx(corners, rel=0, abs=1e-6 * t_f)
    assert labels(opt) == "+ =+ - +" and len(seq) == 4
    # the first ramp ends where the command meets its bound: delta_max - R T_s, at rate R
    R, dm = model.steering.rate, model.delta_max
    assert corners[0] == pytest.approx((dm - R * 0.05) / R, rel=1e-9)
    assert opt.ok, {k: v for k, v in opt.certificate.items() if not v.ok}


@pytest.mark.slow
def test_a_rate_limit_beyond_the_command_range_starts_on_the_command_bound():
    # R T_s = 30 deg > delta_max = 24 deg: at rest the feasible interval's end is delta_max
    # itself (min(delta_max, 0 + R T_s)), so the first arc holds the command there; after the
    # reversal the command delta - R T_s is inside +-delta_max until |delta| = R T_s - delta_max
    # = 6 deg: a ramp, then the command arc; the way back to rest the same.
    opt = solve_optimum(model_from_scenario(scenario(rate=300.0, lag=0.1)), "rest", n=N)
    assert labels(opt) == "=+ - =- + =+"
    assert opt.ok, {k: v for k, v in opt.certificate.items() if not v.ok}


@pytest.mark.slow
def test_the_lag_costs_first_order_without_a_rate_limit():
    model = model_from_scenario(scenario(lag=0.0))
    out = lag_convergence(model, (0.04, 0.02, 0.01), metric="rest", n=N)
    c = 2.0 * math.log(2.0)
    distance = []
    for row in out["rows"]:
        assert row["certificate_ok"] and row["arcs"] == "+ - +"
        assert row["first_order_s"] == pytest.approx(c * row["lag_s"], rel=1e-15)
        distance.append(row["excess_over_lag"] - c)
    assert out["order"] == 1 and all(d > 0 for d in distance)
    # O(T_s^2) remainder: the distance to the constant halves with T_s (ratio 2 + O(T_s))
    assert 1.8 < distance[0] / distance[1] < 2.2 and 1.8 < distance[1] / distance[2] < 2.2


@pytest.mark.slow
def test_the_adjusting_time_entered_under_full_command_pays_the_lag_once():
    model = model_from_scenario(scenario(lag=0.0))
    out = lag_convergence(model, (0.04, 0.02), metric="adjusting", n=N)
    for row in out["rows"]:
        assert row["certificate_ok"] and row["arcs"] == "+"
        assert row["first_order_s"] == pytest.approx(row["lag_s"], rel=1e-15)
        # entered under full command: c = 1 (derived), remainder O(T_s^2) (measured ~1e-6)
        assert row["excess_over_lag"] == pytest.approx(1.0, abs=1e-3)


@pytest.mark.slow
def test_with_a_rate_limit_the_lag_costs_second_order():
    model = model_from_scenario(scenario(lag=0.0))
    out = lag_convergence(model, (0.05, 0.025), rate=30.0, metric="rest", n=N)
    first, second = out["rows"]
    assert out["order"] == 2 and first["certificate_ok"] and second["certificate_ok"]
    assert first["excess_s"] > second["excess_s"] > 0
    assert 3.8 < first["excess_s"] / second["excess_s"] < 4.2  # 4 + O(T_s)
    # its leading term: the area R T_s^2 / 2 lost at the hold's entry (derived) times the
    # lagless optimum's multiplier density there; the remainder is O(T_s^3) (measured 4e-6
    # relative)
    for row in (first, second):
        assert row["excess_s"] == pytest.approx(row["second_order_s"], rel=1e-3)


@pytest.fixture(scope="module")
def wl3():
    # the README's case: 30 deg, 3 V, 30 deg/s, T_s = 0.05 s, as sptoc optimum runs it
    sc = scenario("wl3", 30.0, 0.05)
    return sc, solve_optimum(model_from_scenario(sc), "adjusting", n=100)


@pytest.mark.slow
@pytest.mark.parametrize("plant,rate", [("nomoto", None), ("nomoto", 30.0), ("wl3", 30.0)])
def test_the_simulator_reproduces_the_optimum_open_loop(plant, rate, wl3):
    if plant == "wl3":
        sc, opt = wl3  # the adjusting time: the counted phase, up to t_a
    else:
        sc = scenario(plant=plant, rate=rate, lag=0.05)
        opt = solve_optimum(model_from_scenario(sc), "rest", n=N)
    assert opt.ok, {k: v for k, v in opt.certificate.items() if not v.ok}
    assert simulator_replay(opt, sc) < 1e-8


@pytest.mark.slow
def test_wl3_lag_and_rate_adjusting_certifies(wl3):
    _, opt = wl3
    c = opt.certificate
    assert opt.refined.status == "Solve_Succeeded"
    assert opt.ok, {k: v for k, v in c.items() if not v.ok}
    assert labels(opt) == "+ =+ -"
    assert c["command_side"].value == 1.0 and c["mixed_constraint_sign"].value == 1.0
    assert c["command_at_bound"].value <= 1e-7
    assert "smoothing_shift" in c and "state_constraint_sign" not in c
    delta = opt.refined.x[opt.model.rudder]
    assert delta[0] == 0.0 and abs(delta[-1]) < 1e-12
    assert np.max(np.abs(delta)) <= opt.model.delta_max


def test_the_lag_arc_law_against_a_numerical_integration():
    K, T = 0.19, 0.7
    rng = np.random.default_rng(5)
    for _ in range(5):
        psi0, r0, d0, c = rng.uniform(-0.5, 0.5, 4)
        t, lag = float(rng.uniform(0.1, 4.0)), float(rng.uniform(0.01, 0.2))

        def rhs(_, x, c=c, lag=lag):
            return [-x[1], (K * x[2] - x[1]) / T, (c - x[2]) / lag]

        num = solve_ivp(rhs, (0.0, t), [psi0, r0, d0], rtol=1e-12, atol=1e-14).y[:, -1]
        got = nomoto_lag_arc(FLOAT, psi0, r0, d0, c, t, K, T, lag)
        np.testing.assert_allclose(got, num, rtol=0, atol=1e-10)


def test_lag_cost_is_the_derived_constants():
    assert lag_cost(FLOAT, 0.1) == pytest.approx((0.2 * math.log(2.0), 0.1), rel=1e-15)


def test_unconverged_lagged_solve_reports_its_status():
    model = model_from_scenario(scenario(rate=30.0))
    direct = solve_direct(model, 20)
    guess = Guess(direct.durations, direct.x, direct.u)
    with pytest.raises(SolverFailed) as info:
        solve(model, direct.phases, guess, hit_target=True, settings=Settings(max_iter=1))
    assert info.value.status == "Maximum_Iterations_Exceeded"


@pytest.mark.parametrize("lag", [0.0, -0.1, float("nan"), float("inf")])
def test_bad_lag_is_refused(lag):
    with pytest.raises(InputError):
        lagged(model_from_scenario(scenario(lag=0.0)), lag)


@pytest.mark.slow
def test_cli_optimum_with_a_lag_and_a_rate_limit(capsys):
    argv = ["optimum", "--plant", "nomoto", "--step", "30", "--n", str(N)]
    assert main([*argv, "--servo-lag", "0.05", "--rudder-rate-max", "30", "--json", "-"]) == 0
    out = json.loads(capsys.readouterr().out)
    keys = "tf_s switch_times_s n_switches method converged ipopt_status solve_s certificate"
    assert set(keys.split()) | {"K", "T", "servo_lag_s", "rudder_rate_max_deg_s"} <= set(out)
    assert out["servo_lag_s"] == 0.05 and out["rudder_rate_max_deg_s"] == pytest.approx(30.0)
    assert [a["type"] for a in out["arcs"]] == [
        "delta_dot=+rate",
        "delta_c=+delta_max",
        "delta_dot=-rate",
        "delta_dot=+rate",
    ]
    assert out["arcs"][1]["command_deg"] == pytest.approx(24.0)
    assert out["arcs"][0]["delta_dot_deg_s"] == pytest.approx(30.0)
    assert out["tf_s"] == pytest.approx(out["closed_form"]["tf_s"], rel=1e-6)
    assert out["certificate_ok"] and out["ipopt_status"] == "Solve_Succeeded"
    assert {"command_side", "command_at_bound", "mixed_constraint_sign"} <= set(out["certificate"])


@pytest.mark.parametrize(
    "value,message",
    [
        ("-1", "outside"),
        ("500", "outside"),
        ("8", "longer than 10 T"),  # the Nomoto plant at 3 V: T = 0.70 s
        ("0.0005", "shorter than the integration step"),  # Ts / substeps = 0.001 s
    ],
)
def test_cli_bad_lag_exits_2(value, message, capsys):
    assert main(["optimum", "--plant", "nomoto", "--servo-lag", value]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
