"""The sampled-data loop: Section IV-A (TOC on Nomoto), properties, mirror, wrap, export.

Runs start the step at t_step = 0.5-1 s instead of the paper's 50/100 s: before the step the
plant rests exactly at its equilibrium (checked in test_plants), so the response after the step is
the same and the tests stay fast.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from sptoc import ops as O
from sptoc.errors import InputError
from sptoc.laws import toc as toc_laws
from sptoc.paper import paper
from sptoc.plants import nominal_nomoto
from sptoc.readings import PAPER
from sptoc.scenarios import SCENARIOS, Scenario, table8_scenario
from sptoc.simulation import build, simulate
from sptoc.units import deg, rad
from sptoc.vehicle import load_vehicle

VEH = load_vehicle("wl3")
K0, T0 = nominal_nomoto(VEH)
#: (3) with the surge rudder term even in delta (Readings.rudder_surge = "delta-squared") is
#: mirror-symmetric; the paper's printed, odd term (the default reading) is not.
SYMMETRIC = PAPER.with_(rudder_surge="delta-squared")
A = K0 * VEH.delta_max  # the largest steady yaw rate K delta_max


@pytest.fixture(scope="module")
def toc_run():
    return simulate(SCENARIOS["toc-nomoto"].with_(t_step=1.0, duration=9.0))


def test_toc_nomoto_reproduces_section_iv_a(toc_run):
    # Sec. IV-A: adjusting time 7.026 s, reversal at 6.927 s (within 0.01 s), state at the
    # reversal (0.997 deg, 4.654 deg/s) within 0.02 deg and 0.01 deg/s.
    m, p = toc_run.metrics(), paper().toc_nomoto
    assert m["adjusting_time_s"] == pytest.approx(p.adjusting_time_s, abs=0.01)
    assert m["first_reversal_s"] == pytest.approx(p.first_reversal_s, abs=0.01)
    assert m["first_reversal_psi_e_deg"] == pytest.approx(p.psi_e_deg, abs=0.02)
    assert m["first_reversal_r_deg_s"] == pytest.approx(p.r_deg_s, abs=0.01)
    assert m["overshoot_deg"] < 0.01


def test_toc_nomoto_against_the_closed_form(toc_run):
    # Closed form (derivations: toc_times, toc_switch_state): the sampled TOC reverses at the
    # first sample at or after the optimal switch time; the adjusting time is where the braking
    # arc psi_e(s) = psi_s + a s - (r_s + a) T (1 - e^{-s/T}) (delta = -delta_max) reaches 2 %
    # of 30 deg, the sampled loop lagging by less than one sample.
    ts, step = 1e-3, rad(30.0)
    t_sw, _ = toc_laws.toc_times(O.FLOAT, step, K0, T0, VEH.delta_max)
    psi_s, r_s = toc_laws.toc_switch_state(O.FLOAT, step, 0.0, K0, T0, VEH.delta_max)
    m = toc_run.metrics()
    assert m["first_reversal_s"] == pytest.approx(math.ceil(t_sw / ts) * ts, abs=1e-9)
    arc = lambda s: psi_s + A * s - (r_s + A) * T0 * (1 - math.exp(-s / T0)) - 0.02 * step  # noqa: E731
    t_adj = t_sw + brentq(arc, 0.0, 0.4)
    assert 0.0 <= t_adj - m["adjusting_time_s"] <= ts


@pytest.mark.slow
@settings(max_examples=8, deadline=None)
@given(psi0=st.floats(-40.0, 40.0).filter(lambda x: abs(x) > 1.0), r0=st.floats(-0.9, 0.9))
def test_toc_reaches_the_origin_with_at_most_one_reversal(psi0, r0):
    # (12): from any state the time-optimal rudder changes sign at most once. The sampled loop
    # reaches a neighbourhood of the origin whose size is set by one sample of late switching
    # (|r| Ts ~ 5e-3 deg): we ask for 0.05 deg and 0.05 deg/s, ten times that.
    r_init = r0 * A
    tf = toc_laws.toc_times_from_state(O.FLOAT, -rad(psi0), r_init, K0, T0, VEH.delta_max)[-1]
    sc = Scenario(
        plant="nomoto",
        controller="toc",
        step_deg=-psi0,
        psi0_deg=psi0,
        r0_deg_s=deg(r_init),
        t_step=0.0,
        duration=tf + 1.0,
    )
    res = simulate(sc)
    e = deg(np.abs(res.psi - res.psi_d))
    near = np.flatnonzero((e <= 0.05) & (deg(np.abs(res.r)) <= 0.05))
    assert near.size, f"never reached the origin (final error {e[-1]:.3g} deg)"
    d = np.sign(res.delta[: near[0] + 1])
    d = d[d != 0]
    assert np.count_nonzero(d[1:] != d[:-1]) <= 1
    assert res.t[near[0]] <= tf + 0.05  # and about as fast as the optimum


@pytest.mark.slow
@pytest.mark.parametrize(
    "controller,readings",
    [("mc-adrc", SYMMETRIC), ("rtoc", SYMMETRIC), ("sptoc", SYMMETRIC.with_(fuzzy_rows="psi_e"))],
)
def test_negative_step_mirrors_positive(controller, readings):
    # WL-3 (3) with the rudder drag even in delta is mirror-symmetric, and so are these laws.
    base = table8_scenario(controller, 3.0).with_(
        t_step=0.5, duration=10.5, disturbance=False, readings=readings
    )
    a, b = simulate(base.with_(step_deg=25.0)), simulate(base.with_(step_deg=-25.0))
    assert np.max(np.abs(a.psi + b.psi)) < 1e-9
    assert np.max(np.abs(a.delta + b.delta)) < 1e-9


@pytest.mark.slow
def test_sptoc_mirror_breaks_exactly_at_the_asymmetric_cell():
    # With rows = r_hat, Table 4 gives omega_PD = 1 at (r_hat NB, psi_e Z) but its mirror cell
    # (PB, Z) is empty: a negative step follows the mirror of a positive one exactly until the
    # first sample at which (NB, Z) fires.
    from sptoc.units import wrap

    base = table8_scenario("sptoc", 3.0).with_(
        t_step=0.5, duration=8.5, disturbance=False, readings=SYMMETRIC
    )
    a, neg = simulate(base), base.with_(step_deg=-30.0)
    b = simulate(neg)
    differ = np.flatnonzero(np.abs(a.delta + b.delta) > 0)
    ctrl = build(neg).controller
    x_psi = np.clip(wrap(O.NUMPY, b.psi_d - b.psi) / abs(b.step), -1, 1)
    x_r = np.clip(b.signals["r_hat"] / ctrl.r_max0, -1, 1)
    fires = np.flatnonzero(ctrl.switch.firing(O.NUMPY, x_psi, x_r)[("NB", "Z")] > 0)
    assert differ.size and fires.size and differ[0] == fires[0]


@pytest.mark.slow
def test_350_deg_command_turns_minus_10():
    sc = table8_scenario("sptoc", 3.0).with_(
        step_deg=350.0, t_step=0.5, duration=8.5, disturbance=False
    )
    res = simulate(sc)
    assert deg(res.psi.max()) < 1e-6  # never turns the long way
    assert deg(res.psi[-1]) == pytest.approx(-10.0, abs=0.2)
    assert res.metrics()["adjusting_time_s"] is not None


def test_undefined_metric_is_null_with_reason(tmp_path):
    sc = table8_scenario("mc-adrc", 3.0).with_(t_step=0.5, duration=2.5, disturbance=False)
    res = simulate(sc)
    doc = res.to_json_dict()
    assert doc["adjusting_time_s"] is None and "2 %" in doc["undefined"]["adjusting_time_s"]
    text = json.dumps(doc, allow_nan=False)
    assert "NaN" not in text
    res.to_csv(tmp_path / "run.csv")
    header = (tmp_path / "run.csv").read_text().splitlines()[0].split(",")
    assert header[:6] == ["t_s", "psi_deg", "psi_d_deg", "r_deg_s", "delta_deg", "u_m_s"]
    assert "r_hat_deg_s" in header and "f_hat_deg_s2" in header
    res.to_npz(tmp_path / "run.npz")
    with np.load(tmp_path / "run.npz") as z:
        assert np.array_equal(z["psi"], res.psi)


def test_rudder_rate_limit():
    # a limit of 10 deg/s: the held rudder changes by at most 10 deg/s * Ts per sample
    res = simulate(
        table8_scenario("sptoc", 3.0).with_(
            t_step=0.5, duration=3.5, disturbance=False, rudder_rate_max_deg_s=10.0
        )
    )
    assert deg(np.max(np.abs(np.diff(res.delta)))) <= 10.0 * 1e-3 + 1e-12
    assert deg(res.delta.max()) == pytest.approx(24.0)


def test_build_checks_ts_against_T():
    # 5 V: T = T0 u0 / u = T0 / 2 ~ 0.35 s
    with pytest.raises(InputError, match="time constant"):
        build(Scenario(volt=5.0, ts=0.4, duration=10.0))
    with pytest.raises(InputError, match="must not be 0"):
        build(Scenario(step_deg=360.0))


@pytest.mark.slow
def test_controller_units_reading_evidence():
    # Readings.controller_units (REGISTER evidence): MC-ADRC is the same in either unit, since its
    # observer error stays in fal's linear band |e| <= sigma, where fal (21) is unit-free; SPTOC's
    # RTOC slab 2/gamma is 0.1 rad (5.7 deg) in "rad" but 0.1 deg in "deg", where the RTOC is
    # nearly bang-bang: its rudder jumps by more than 1 deg within one sample, against less than
    # 0.2 deg in "rad" (the paper calls the control signal smooth). Both stay within Table 8's 15 %.
    # (The MC-ADRC equality is shown on the symmetric plant: with the printed, odd surge term the
    # observer error briefly exceeds sigma = 0.05 deg/s in degrees, leaving the linear band.)
    base = dict(t_step=0.5, duration=8.5, disturbance=False)
    deg_units = PAPER.with_(controller_units="deg")
    ad_rad = simulate(table8_scenario("mc-adrc", 3.0).with_(**base, readings=SYMMETRIC))
    ad_deg = simulate(
        table8_scenario("mc-adrc", 3.0).with_(
            **base, readings=SYMMETRIC.with_(controller_units="deg")
        )
    )
    assert np.max(np.abs(ad_rad.psi - ad_deg.psi)) < 1e-12
    sp_rad = simulate(table8_scenario("sptoc", 3.0).with_(**base))
    sp_deg = simulate(table8_scenario("sptoc", 3.0).with_(**base, readings=deg_units))
    jump = [deg(np.max(np.abs(np.diff(r.delta[r.k_step :])))) for r in (sp_rad, sp_deg)]
    assert jump[0] < 0.2 < 1.0 < jump[1]
    for r in (sp_rad, sp_deg):
        assert r.metrics()["adjusting_time_s"] == pytest.approx(7.7, rel=0.15)  # Table 8, 3 V
