"""The reproduction's section "a real rudder" (sptoc.reproduction.rudder), at reduced size: two
rudders (ideal, 30 deg/s), both noise levels, SPTOC and MC-ADRC, 20 s after the step.

Expected values: the optimum with the same rudder is a lower bound of every controller's
adjusting time (the plant and the OCP are the same model, noise only reaches the controller), a
slower rudder cannot make the optimum faster, a rate-limited rudder's rate from sample to sample
is at most its limit, and the metrics' closed forms on synthetic rudders.
"""

import json
import math

import numpy as np
import pytest

from sptoc import metrics as M
from sptoc.reproduction import markdown
from sptoc.reproduction import rudder as R
from sptoc.reproduction.records import RealRudder, to_json

SMALL = R.Study(rates=(None, 30.0), controllers=("sptoc", "mc-adrc"), after=20.0)


@pytest.fixture(scope="module")
def section(tmp_path_factory):
    out = tmp_path_factory.mktemp("real-rudder")
    return out, R.real_rudder(out, jobs=2, study=SMALL)


@pytest.mark.slow
def test_the_table_has_every_controller_rudder_and_noise(section):
    _, rr = section
    assert isinstance(rr, RealRudder)
    keys = {(r.controller, r.rate_deg_s, r.noise) for r in rr.table}
    assert keys == {
        (c, rate, n.name) for c in SMALL.controllers for rate in SMALL.rates for n in SMALL.noise
    }


@pytest.mark.slow
def test_the_optimum_bounds_every_controller_from_below(section):
    _, rr = section
    best = {o.rate_deg_s: o for o in rr.optima}
    assert all(o.certificate_ok and o.ipopt_status == "Solve_Succeeded" for o in rr.optima)
    assert best[30.0].adjusting_s > best[None].adjusting_s
    for r in rr.table:
        assert r.optimum_s == best[r.rate_deg_s].adjusting_s
        if r.adjusting_time_s is None:
            assert r.ratio_to_optimum is None and "ratio_to_optimum" in r.undefined
        else:
            assert r.ratio_to_optimum >= 1.0 - 1e-6
            assert r.ratio_to_optimum == pytest.approx(r.adjusting_time_s / r.optimum_s)


@pytest.mark.slow
def test_a_rate_limited_rudder_moves_at_most_at_its_limit(section):
    _, rr = section
    for r in rr.table:
        if r.rate_deg_s is not None:
            assert 0.0 < r.rudder_rate_rms_deg_s <= r.rate_deg_s * (1 + 1e-9)
        assert r.reversals_per_s >= 0.0


@pytest.mark.slow
def test_the_claims_under_noise_are_measured(section):
    _, rr = section
    over, reso = rr.claims
    assert len(over.measured) == 6 and all(v >= 0.0 for v in over.measured.values())
    assert over.holds == all(v < R.NO_OVERSHOOT_DEG for v in over.measured.values())
    assert "f_hat_within_10pct_s" in reso.measured and reso.measured["f_hat_change_deg_s2"] < 0


@pytest.mark.slow
def test_figures_and_serialisation(section):
    out, rr = section
    assert sorted(rr.figures) == sorted(
        f"real_rudder_noise_{i}.{ext}" for i in range(len(SMALL.noise)) for ext in ("png", "svg")
    )
    for name in rr.figures:
        assert (out / name).stat().st_size > 10_000
    for desc in rr.figure_panels.values():
        assert len(desc.panels) == 2 * len(SMALL.rates)
        assert {p.ylabel for p in desc.panels} == {
            "heading $\\psi$ (deg)",
            "rudder $\\delta$ (deg)",
        }
    doc = json.loads(json.dumps(to_json(rr), allow_nan=False))
    assert set(doc) >= {"optima", "table", "claims", "figures"}
    assert "trajectory" not in doc["optima"][0]
    text = "\n".join(markdown.real_rudder_markdown(rr))
    assert "## A real rudder" in text and "30 deg/s" in text


def test_busy_rudder_metrics_closed_forms():
    ts = 0.01
    square = np.tile([0.1, 0.1, -0.1, -0.1], 25)  # 100 samples, a sign change every 2 samples
    assert M.reversals_per_s(square, ts) == pytest.approx(49 / 1.0)
    ramp = 0.2 * ts * np.arange(50)  # 0.2 rad/s
    assert M.rudder_rate_rms(ramp, ts) == pytest.approx(0.2)
    assert M.rudder_rate_rms(np.r_[0.0, 0.0, math.pi * ts], ts) == pytest.approx(
        math.pi / math.sqrt(2)
    )


@pytest.mark.slow
def test_the_lagged_optimum_beside_the_section(section):
    # the section's case with its 30 deg/s rudder and the simulator's servo lag of 0.05 s: a
    # lagged rudder is a rate-limited one (|delta_dot| <= R, |delta| <= delta_max), so its
    # optimum cannot be faster than the section's at that rate (and costs O(T_s^2) only, derived
    # on (8)); the simulator reproduces it open loop (both RK4 at T_s / 8 or finer)
    _, rr = section
    lag = R.lag_optimum(rr)
    assert lag.rate_deg_s == 30.0 and lag.servo_lag_s == 0.05
    assert lag.certificate_ok and lag.ipopt_status == "Solve_Succeeded"
    assert lag.lagless_adjusting_s == next(o.adjusting_s for o in rr.optima if o.rate_deg_s == 30.0)
    assert lag.excess_s > 0.0 and lag.excess_s == lag.adjusting_s - lag.lagless_adjusting_s
    assert lag.arcs == "+ =+ -"
    assert lag.simulator_replay < 1e-8
    assert set(to_json(lag)) >= {"adjusting_s", "lagless_adjusting_s", "excess_s"}
