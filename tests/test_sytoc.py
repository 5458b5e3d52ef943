"""SYTOC: its ratio to the certified optimum, its overshoot and reversals, its braking curve.

Expected values: the optimum is solved and certified in the test (reduced resolution, N = 30:
its refined switch times are exact, only the band phase's grid is coarser, which can only lower
the optimum and so only raise the ratio); the bounds are the controller's targets (1.02 on every
cell, 1.01 on the Table 8 cases, overshoot under 0.3 deg, no rudder reversal after the band
entry); the braking distance is checked against an independent integration of the plant's own
right-hand side (scipy's adaptive solver with an event at r = 0).
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from sptoc import metrics as M
from sptoc import ops as O
from sptoc.controllers import Design
from sptoc.plants import WL3Plant, nominal_nomoto
from sptoc.readings import PAPER
from sptoc.registry import make_controller
from sptoc.simulation import simulate
from sptoc.units import deg, rad
from sptoc.vehicle import load_vehicle
from sptoc.verify.gap import RATIO_TOL, Case

VEH = load_vehicle("wl3")
K0, T0 = nominal_nomoto(VEH)


def design(b_scale=1.0, T_scale=1.0):
    return Design.perturbed(
        K0, T0, b_scale, T_scale, u0=VEH.u0, delta_max=VEH.delta_max, ts=1e-3, vehicle=VEH
    )


def entry_reversals(res) -> int:
    """Rudder sign changes from the first sample inside the 2 % band on."""
    w = slice(res.k_step, res.k_end)
    inside = np.flatnonzero(
        np.abs(M.heading_error(res.psi[w], res.psi_d[w])) <= M.BAND * abs(res.step)
    )
    return M.rudder_reversals(res.delta[w][inside[0] :])


@pytest.mark.slow
@pytest.mark.parametrize(
    "volt,step,bound",
    [(3.0, 5.0, 1.02), (1.0, 30.0, 1.01)],
    ids=["3V-5deg", "1V-30deg-table8"],
)
def test_ratio_overshoot_and_reversals_against_the_certified_optimum(volt, step, bound, optimum):
    case = Case("wl3", volt, step)
    # solve_optimum(model_from_scenario(case.scenario()), "adjusting", n=30, bang_intervals=30),
    # once per session (tests/conftest.py; the NMPC's test uses the 3 V, 5 deg one)
    opt = optimum("wl3", volt, step, "adjusting", 30, 30)
    assert opt.ok, [k for k, c in opt.certificate.items() if not c.ok]
    sc = case.scenario("sytoc").with_(t_step=0.5)
    res = simulate(sc.with_(duration=sc.t_step + 2 * opt.tf + 5.0), path="fast")
    met = res.metrics()
    ratio = met["adjusting_time_s"] / opt.tf
    assert 1.0 - RATIO_TOL <= ratio <= bound
    assert 0.0 <= met["overshoot_deg"] < 0.3
    assert entry_reversals(res) == 0


def test_large_step_reverses_before_the_band_and_does_not_overshoot():
    # 90 deg: the braking distance (about 1.3 deg) fits in the 1.8 deg band, so the reversal
    # comes at the band edge, the braking is partial (fraction D/e < 1) and aimed at the target.
    sc = Case("wl3", 3.0, 90.0).scenario("sytoc").with_(t_step=0.5, duration=35.0)
    res = simulate(sc, path="fast")
    met = res.metrics()
    t_rev = met["first_reversal_s"]
    k = res.k_step + int(round(t_rev / sc.ts))
    assert -deg(M.heading_error(res.psi[k], res.psi_d[k])) > 0.02 * 90.0
    assert met["overshoot_deg"] < 0.05
    assert entry_reversals(res) == 0


def test_braking_distance_against_the_plant():
    # Full reverse rudder from a turning state until r = 0, on WL3Plant.f with the surge held
    # (the controller's prediction holds u): solve_ivp at rtol 1e-10 against the two RK4 steps
    # in r of the controller. Their error is 6e-4 relative on the steady turn (the derivation's
    # quadrature table), so 2e-3 relative bounds it.
    plant = WL3Plant(VEH, 3.0, PAPER)
    ctl = make_controller("sytoc", design())
    held = plant.hold(O.FLOAT, -VEH.delta_max, 0.0)
    for u, v, r in ((1.0, -0.06, rad(4.0)), (0.9, -0.02, rad(2.0)), (0.5, -0.03, rad(2.1))):

        def f(t, x, u=u):
            dx = plant.f(O.FLOAT, (0.0, 0.0, x[0], u, x[1], x[2]), held)
            return [dx[2], dx[4], dx[5]]

        stop = lambda t, x: x[2]  # noqa: E731
        stop.terminal = True
        sol = solve_ivp(f, (0.0, 10.0), [0.0, v, r], events=stop, rtol=1e-10, atol=1e-13)
        exact = sol.y_events[0][0][0]
        got = ctl.braking_distance(O.FLOAT, u, v, r, 0.0)
        assert got == pytest.approx(exact, rel=2e-3)


def test_braking_distance_is_similar_in_the_speed():
    # (3) is similar in v/u, r l/u: doubling u, v and r leaves the braking distance unchanged.
    ctl = make_controller("sytoc", design())
    for u, v, r in ((1.0, -0.06, 0.07), (0.52, -0.01, 0.02)):
        a = ctl.braking_distance(O.FLOAT, u, v, r, 0.0)
        b = ctl.braking_distance(O.FLOAT, 2 * u, 2 * v, 2 * r, 0.0)
        assert a == pytest.approx(b, rel=1e-12)


def test_perturbed_design_scales_the_model():
    # b~ = b_scale b0, T~ = T_scale T0: theta_b = b_scale on the rudder, theta_h = 1/T_scale.
    ctl = make_controller("sytoc", design(b_scale=1.3, T_scale=0.7))
    assert ctl.theta == pytest.approx((1 / 0.7, 1.3), rel=1e-12)


def test_step_is_odd():
    # The controller has no preferred side: mirrored measurements and state, mirrored rudder.
    ctl = make_controller("sytoc", design())
    rng = np.random.default_rng(5)
    for k in range(30):
        psi, psi_d, r = rng.uniform(-0.3, 0.3, 3)
        v_h, r_h, d_h = rng.uniform(-0.05, 0.05, 3)
        phase = float(k % 3)
        prev = psi_d if k % 2 else 0.5 * psi_d  # the same setpoint, or a new one
        st = (psi - r * 1e-3, v_h, r_h, d_h, phase, 1e-4, abs(d_h), prev)
        mirrored = (-st[0], -v_h, -r_h, -d_h, phase, 1e-4, abs(d_h), -prev)
        a = ctl.step(O.FLOAT, st, 0.0, psi, 1.0, psi_d, 0.0, r)
        b = ctl.step(O.FLOAT, mirrored, 0.0, -psi, 1.0, -psi_d, 0.0, -r)
        assert b[1] == pytest.approx(-a[1], rel=1e-12, abs=1e-15)


def test_holds_the_heading_against_the_sea_disturbance():
    # The paper's disturbance tau_rd = b (-5 deg) after a settled 5 deg step: the ESO's d^
    # is compensated by the terminal law, so the heading returns to the target.
    sc = Case("wl3", 3.0, 5.0).scenario("sytoc")
    sc = sc.with_(t_step=0.5, disturbance=True, dist_t=10.0, duration=30.0)
    res = simulate(sc, path="fast")
    assert abs(deg(M.heading_error(res.psi[-1], res.psi_d[-1]))) < 1e-3
    assert res.metrics()["disturbance_peak_deg"] < 0.3


def test_needs_the_vehicle():
    from sptoc.errors import InputError

    d = Design(K0=K0, T0=T0, u0=VEH.u0, delta_max=VEH.delta_max, ts=1e-3)
    with pytest.raises(InputError, match="vehicle"):
        make_controller("sytoc", d)


def test_corners_no_worse_than_sptoc():
    # The target: with b~ and T~ off by +-30 % (the four corners) at the Table 8 case of 3 V,
    # SYTOC's worst adjusting time and overshoot are no worse than SPTOC's worst (both measured
    # here on the same plant). The corner b~ 1.3, T~ 0.7 predicts the braking too strong while
    # the acceleration phase hardly shows it: the aim's confidence (the peak |d^|) keeps it in.
    worst = {}
    for ctrl in ("sptoc", "sytoc"):
        times, peaks = [], []
        for bs, ts in ((0.7, 0.7), (0.7, 1.3), (1.3, 0.7), (1.3, 1.3)):
            sc = Case("wl3", 3.0, 30.0).scenario(ctrl).with_(b_scale=bs, T_scale=ts, t_step=0.5)
            met = simulate(sc.with_(duration=25.0), path="fast").metrics()
            times.append(met["adjusting_time_s"])
            peaks.append(met["overshoot_deg"])
        worst[ctrl] = (max(times), max(peaks))
    assert worst["sytoc"][0] <= worst["sptoc"][0]
    assert worst["sytoc"][1] <= worst["sptoc"][1]


def test_aim_kept_on_the_exact_model_and_shrunk_by_a_seen_mismatch():
    # gamma = max(0, 1 - d^_max/(m_0 g_r delta_max)): 1 at d^_max = 0, 1/2 at half of m_0,
    # 0 from m_0 on (closed form of the law).
    from sptoc.laws import sytoc as laws

    g, dm, m0 = 0.4, 0.35, 0.05
    assert laws.aim_confidence(O.FLOAT, 0.0, g, dm, m0) == 1.0
    assert laws.aim_confidence(O.FLOAT, 0.5 * m0 * g * dm, g, dm, m0) == pytest.approx(0.5)
    assert laws.aim_confidence(O.FLOAT, 2 * m0 * g * dm, g, dm, m0) == 0.0
