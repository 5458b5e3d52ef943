"""Controllers: heading wrap, TOC (39), MC-RESO, the T-S soft switch, ops-generic steps."""

import math

import pytest

from sptoc import ops as O
from sptoc.controllers import Design
from sptoc.errors import InputError
from sptoc.fuzzy import TABLE4_PD, TABLE5_RT, SoftSwitch
from sptoc.laws import toc as toc_laws
from sptoc.plants import nominal_nomoto
from sptoc.readings import PAPER
from sptoc.registry import CONTROLLERS, make_controller
from sptoc.units import rad, wrap
from sptoc.vehicle import load_vehicle

VEH = load_vehicle("wl3")
K0, T0 = nominal_nomoto(VEH)


def design(**kw):
    base = dict(u0=VEH.u0, delta_max=VEH.delta_max, ts=1e-3, vehicle=VEH)
    base.update(kw)
    return Design.perturbed(K0, T0, base.pop("b_scale", 1.0), base.pop("T_scale", 1.0), **base)


def test_wrap_350_deg_is_minus_10():
    assert wrap(O.FLOAT, rad(350.0)) == pytest.approx(rad(-10.0), abs=1e-15)
    assert wrap(O.FLOAT, rad(-190.0)) == pytest.approx(rad(170.0), abs=1e-15)
    assert wrap(O.FLOAT, math.pi) == pytest.approx(math.pi)


def test_perturbed_design_scales_b_and_T():
    # Sec. IV-B: b~ = 0.7 b0, T~ = 0.7 T0 (b0 = K0/T0 = 0.28 for WL-3).
    d0, d = design(), design(b_scale=0.7, T_scale=0.7)
    assert d0.b0 == pytest.approx(0.28, abs=5e-3)
    assert d.b0 == pytest.approx(0.7 * d0.b0, rel=1e-12)
    assert d.T0 == pytest.approx(0.7 * T0, rel=1e-12)


@pytest.mark.parametrize("units", ["rad", "deg"])
def test_toc_step_is_law_39_in_either_unit(units):
    # TOC is homogeneous in the angle unit: (39) in degrees gives the same rudder (in rad).
    c = make_controller("toc", design(readings=PAPER.with_(controller_units=units)))
    for psi, r in ((0.0, 0.0), (0.1, 0.05), (-0.3, 0.02), (0.02, 0.08)):
        _, d, _ = c.step(O.FLOAT, (), 0.0, psi, VEH.u0, 0.5, 0.0, r)
        want = toc_laws.toc_rudder(
            O.FLOAT, 0.5 - psi, r, K0, T0, VEH.delta_max, rad(5e-3), rad(5e-9)
        )
        assert d == pytest.approx(want, abs=1e-12)
    # at the origin the relaxed stop (39) gives no rudder
    _, d, _ = c.step(O.FLOAT, (), 0.0, 0.5, VEH.u0, 0.5, 0.0, 0.0)
    assert d == 0.0


def test_self_tuning_at_u0_equals_fixed_parameters():
    for name in CONTROLLERS:
        fixed = make_controller(name, design())
        tuned = make_controller(name, design(self_tuning=True))
        s = fixed.initial_state(0.0)
        args = (0.0, 0.01, VEH.u0, 0.3, 0.0, 0.01)
        (s1, d1, g1), (s2, d2, g2) = fixed.step(O.FLOAT, s, *args), tuned.step(O.FLOAT, s, *args)
        assert [*s1, d1, *g1] == pytest.approx([*s2, d2, *g2], rel=1e-12)


def test_mcreso_estimates_a_constant_disturbance_on_the_exact_model():
    # On the Nomoto plant the controller's model is exact, so the total disturbance f1 of (18)
    # is the yaw acceleration d alone. At the observer's fixed point e = 0 and f^ = d; the
    # compensation (23) then holds the heading with delta = -d/b (a +5 deg rudder for -5 deg).
    from sptoc.scenarios import Scenario
    from sptoc.simulation import build, run_reference

    sc = Scenario(
        plant="nomoto",
        controller="mc-adrc",
        step_deg=3.0,
        t_step=0.0,
        duration=40.0,
        disturbance=True,
        dist_t=5.0,
        ts=2e-3,
    )
    res = run_reference(build(sc))
    d = res.plant["b_1_s2"] * rad(-5.0)
    assert res.signals["f_hat"][-1] == pytest.approx(d, rel=1e-4)
    assert res.delta[-1] == pytest.approx(rad(5.0), rel=1e-4)
    assert res.psi[-1] == pytest.approx(rad(3.0), abs=1e-6)


def test_tables_transcription():
    # Tables 4-5 as printed (OCR: I, l = 1; '-', '_' empty): the empty cells.
    empty4 = {(i, j) for i in range(5) for j in range(5) if TABLE4_PD[i][j] is None}
    empty5 = {(i, j) for i in range(5) for j in range(5) if TABLE5_RT[i][j] is None}
    assert empty4 == {(0, 4), (1, 4), (3, 0), (3, 1), (4, 0), (4, 1), (4, 2)}
    assert empty5 == {(0, 2), (3, 0), (3, 1), (4, 0), (4, 1), (4, 2)}
    assert TABLE4_PD[2] == (0, 0.5, 1, 0.5, 0) and TABLE5_RT[2] == (1, 0.5, 0, 0.5, 1)


def test_soft_switch_start_and_target_cells():
    # rows = r_hat: the start of a positive step (psi_e PB, r_hat Z) is the cell (Z, PB):
    # PD 0, RT 1 (pure RTOC); at the target (Z, Z): PD 1, RT 0 (pure PD).
    sw = SoftSwitch(PAPER)
    assert sw.weights(O.FLOAT, 1.0, 0.0) == (0.0, 1.0)
    assert sw.weights(O.FLOAT, 0.0, 0.0) == (1.0, 0.0)
    assert sw.weights(O.FLOAT, -1.0, 0.0) == (0.0, 1.0)
    # half-way between Z and PS of psi_e at r_hat = 0: cells (Z,Z) and (Z,PS) fire 0.5 each
    assert sw.weights(O.FLOAT, 0.075, 0.0) == pytest.approx((0.75, 0.25))


def test_soft_switch_guard_when_no_rule_fires():
    # rows = psi_e: the start (psi_e PB, r_hat Z) is the cell (PB, Z), empty in both tables, so
    # no rule fires; the guard takes RTOC alone (omega_PD, omega_RT) = (0, 1).
    sw = SoftSwitch(PAPER.with_(fuzzy_rows="psi_e"))
    assert sw.firing(O.FLOAT, 1.0, 0.0)[("PB", "PS")] == 0.0
    assert sw.weights(O.FLOAT, 1.0, 0.0) == (0.0, 1.0)
    # triangular outer terms vanish at the domain's end: nothing fires at x_psi = 1 either
    tri = SoftSwitch(PAPER.with_(outer_mf="triangle"))
    assert tri.weights(O.FLOAT, 1.0, 1.0) == (0.0, 1.0)


def test_soft_switch_product_and_min_agree_on_single_terms():
    # At the peaks each input has one term with membership 1: min and product give the same.
    a, b = SoftSwitch(PAPER), SoftSwitch(PAPER.with_(fuzzy_and="product"))
    for xp in (-1.0, -0.3, -0.15, 0.0, 0.15, 0.3, 1.0):
        for xr in (-0.5, -0.25, 0.0, 0.25, 0.5):
            assert a.weights(O.FLOAT, xp, xr) == b.weights(O.FLOAT, xp, xr)


def test_sptoc_starts_with_full_rudder():
    # Far from the target SPTOC is RTOC, saturated: the first sample after a 30 deg step.
    c = make_controller("sptoc", design())
    _, d, sig = c.step(O.FLOAT, c.initial_state(0.0), 0.0, 0.0, VEH.u0, rad(30), 0.0, 0.0)
    assert d == pytest.approx(VEH.delta_max)
    assert sig[2:] == (0.0, 1.0)


@pytest.mark.parametrize("name", sorted(CONTROLLERS))
@pytest.mark.parametrize(
    "readings",
    [
        PAPER,
        PAPER.with_(
            controller_units="deg",
            fuzzy_rows="psi_e",
            fuzzy_and="product",
            outer_mf="triangle",
            empty_cells="zero",
        ),
    ],
)
def test_step_is_ops_generic(name, readings):
    # The compiled path traces step with CasADi symbols: it must agree with the float step.
    ca = pytest.importorskip("casadi")
    c = make_controller(name, design(self_tuning=True, readings=readings))
    n = len(c.initial_state(0.0))
    s, a = ca.SX.sym("s", n), ca.SX.sym("a", 6)
    new, d, sig = c.step(O.casadi_ops(), tuple(s[i] for i in range(n)), *(a[i] for i in range(6)))
    f = ca.Function("f", [s, a], [ca.vertcat(*new, d, *sig)])
    for state, args in (
        ((0.1, 0.02, -0.001), (1.0, 0.1, 1.0, 0.5, 0.0, 0.02)),
        ((0.4, 0.05, 0.002), (2.0, 0.41, 0.7, 0.5, 0.0, 0.06)),
        ((-0.2, -0.01, 0.0), (3.0, -0.2, 1.6, -0.25, 0.1, -0.01)),
    ):
        state = (state + c.initial_state(0.0)[len(state) :])[:n]
        new_f, d_f, sig_f = c.step(O.FLOAT, state, *args)
        got = [float(v) for v in f(state, args).full().ravel()]
        assert got == pytest.approx([*new_f, d_f, *sig_f], rel=1e-12, abs=1e-14)


def test_unknown_controller():
    with pytest.raises(InputError, match="unknown controller"):
        make_controller("pid", design())
