"""The control-law derivations (toc, rtoc, observer, scaling, fuzzy): verdicts and numbers.

Expected values come from (a) the paper's printed numbers (Sec. IV-A), (b) independent
numerical calculations here (ODE integration with scipy, finite-difference Jacobians, a grid
minimisation), or (c) exact properties (oddness, partition of unity). Each test says which.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from sptoc import ops as O
from sptoc.derivations import rtoc as d_rtoc
from sptoc.derivations import toc as d_toc
from sptoc.laws import fuzzy, observer, rtoc, scaling, toc
from sptoc.paper import paper

F = O.FLOAT
DMAX = math.radians(24.0)  # Sec. IV: delta_max = 24 deg
K0, T0 = d_toc.unrounded_KT()
#: Table 6 observer gains and Sec. IV's T0, b0 (paper.toml)
TABLE6 = paper().table6
OBS_GAINS = tuple(
    getattr(TABLE6, k) for k in ("beta01", "alpha1", "sigma1", "beta02", "alpha2", "sigma2")
)
T0_PAPER, B0_PAPER = paper().nomoto38.T0, paper().nomoto38.b0


@pytest.fixture(scope="module")
def built(sections):
    """The Sections of these derivations, from the session's build (tests/conftest.py: the full
    SymPy build, so the tests that read it are slow), by module name."""
    return {s.module: s for s in sections}


EXPECTED_VERDICTS = {
    "toc": {
        "8": "confirmed",
        "9": "confirmed",
        "10": "confirmed",
        "11": "confirmed",
        "12": "confirmed",
        "13": "confirmed",
        "14": "confirmed",
        "15": "confirmed",
        "16": "confirmed",
        "17": "confirmed",
        "39": "ambiguous",
    },
    "rtoc": {"30": "ambiguous", "31": "confirmed", "32": "confirmed", "33": "confirmed"},
    "observer": {"20": "confirmed", "21": "confirmed", "22": "erratum"},
    "scaling": {
        "19": "confirmed",
        "24": "confirmed",
        "26": "confirmed",
        "27": "confirmed",
        "28": "confirmed",
        "29": "ambiguous",
    },
    "fuzzy": {"35": "confirmed", "36": "confirmed", "37": "confirmed"},
}


@pytest.mark.slow
@pytest.mark.parametrize("module", sorted(EXPECTED_VERDICTS))
def test_verdicts(built, module):
    got = {e.number: e.verdict for e in built[module].equations}
    assert got == EXPECTED_VERDICTS[module]
    for e in built[module].equations:
        if e.verdict == "erratum":
            assert e.corrected is not None and e.note.strip()
        if e.verdict == "ambiguous":
            assert "Read" in e.note or "Reading" in e.note


# --- independent numerical minimum time: the ODE (8) only, no switching-curve formula ---------


def _rhs(K, T, u):
    return lambda t, x: [-x[1], (-x[1] + K * u) / T]


def _rest_event(t, x):
    return x[1]


_rest_event.terminal, _rest_event.direction = True, -1
_TOL = {"rtol": 1e-11, "atol": 1e-13, "method": "DOP853"}


def _numerical_bang_bang(a, b, K, T, d):
    """Minimum time from (a, b) in S+: +d for t1, then -d until r = 0, with t1 chosen by
    brentq so that the heading error is 0 when the rate reaches 0."""
    t_lo = 0.0
    if b < 0:  # wait until the +d arc has brought r up to 0

        def up(t, x):
            return x[1]

        up.terminal, up.direction = True, 1
        s0 = solve_ivp(_rhs(K, T, d), (0, 100 * T), [a, b], events=up, **_TOL)
        t_lo = float(s0.t_events[0][0])
    t_hi = t_lo + 2 * (abs(a) + T * abs(b)) / (K * d) + 10 * T
    arc1 = solve_ivp(_rhs(K, T, d), (0, t_hi), [a, b], dense_output=True, **_TOL)

    def end_error(t1):
        x = arc1.sol(t1)
        if x[1] <= 0:  # already at rest: the second arc is empty
            return x[0]
        arc2 = solve_ivp(_rhs(K, T, -d), (0, 100 * T), x, events=_rest_event, **_TOL)
        return float(arc2.y_events[0][0][0])

    t1 = brentq(end_error, t_lo, t_hi, xtol=1e-13, rtol=1e-13)
    x_s = arc1.sol(t1)
    arc2 = solve_ivp(_rhs(K, T, -d), (0, 100 * T), x_s, events=_rest_event, **_TOL)
    return t1, t1 + float(arc2.t_events[0][0]), x_s


def test_toc_times_section_iv_a_against_integration():
    # independent: the bang-bang trajectory integrated numerically (tolerance 1e-7 s, set by
    # the integrator tolerances 1e-11 and brentq's 1e-13, far below the 1 ms of the paper)
    a = math.radians(30.0)
    t1, tf = toc.toc_times(F, a, K0, T0, DMAX)
    n1, nf, x_s = _numerical_bang_bang(a, 0.0, K0, T0, DMAX)
    assert t1 == pytest.approx(n1, abs=1e-7)
    assert tf == pytest.approx(nf, abs=1e-7)
    ps, rs = toc.toc_switch_state(F, a, 0.0, K0, T0, DMAX)
    assert (ps, rs) == pytest.approx(tuple(x_s), abs=1e-9)


_KT = st.tuples(st.floats(0.1, 0.5), st.floats(0.3, 2.0), st.floats(0.2, 0.5))


@settings(max_examples=8, deadline=None)
@given(_KT, st.floats(-1.0, 1.0), st.floats(-0.15, 0.15))
def test_toc_times_from_state_against_integration(ktd, psi0, r0):
    # independent: numerical integration of (8); the first-arc side from f_T (tested below)
    K, T, d = ktd
    sigma = psi0 + toc.f_T(F, r0, K, T, d)
    if abs(sigma) < 1e-6:
        return  # on l_T: no reversal, covered by the l_T test
    s = 1.0 if sigma > 0 else -1.0
    n1, nf, x_s = _numerical_bang_bang(s * psi0, s * r0, K, T, d)
    t1, tf = toc.toc_times_from_state(F, psi0, r0, K, T, d)
    assert t1 == pytest.approx(n1, abs=1e-6)
    assert tf == pytest.approx(nf, abs=1e-6)
    ps, rs = toc.toc_switch_state(F, psi0, r0, K, T, d)
    assert (ps, rs) == pytest.approx((s * x_s[0], s * x_s[1]), abs=1e-8)


@pytest.mark.parametrize("r0", [0.02, 0.05, -0.03])
def test_toc_on_switching_curve_has_no_reversal(r0):
    # exact: on l_T the whole trajectory is one arc along l_T, t_f = T ln(1 + |r0|/(K d)).
    # The minimum time grows like sqrt(distance to l_T) off the curve, so the round-off of
    # psi0 (~1e-17) shows as ~1e-8 s: tolerance 1e-7 s.
    psi0 = toc.switching_curve(F, r0, K0, T0, DMAX)
    t1, tf = toc.toc_times_from_state(F, psi0, r0, K0, T0, DMAX)
    assert tf == pytest.approx(T0 * math.log1p(abs(r0) / (K0 * DMAX)), abs=1e-7)
    assert t1 == pytest.approx(tf, abs=1e-7)


@given(st.floats(1e-3, 3.0))
def test_toc_times_equal_from_state_at_rest_and_mirror(a):
    # exact: toc_times is the r0 = 0 case of toc_times_from_state; the problem is odd
    rest = toc.toc_times(F, a, K0, T0, DMAX)
    assert toc.toc_times_from_state(F, a, 0.0, K0, T0, DMAX) == pytest.approx(rest, rel=1e-12)
    assert toc.toc_times_from_state(F, -a, 0.0, K0, T0, DMAX) == pytest.approx(rest, rel=1e-12)


@pytest.mark.slow
def test_section_iv_a_numbers_against_paper(built):
    # paper, Sec. IV-A: reversal at 6.927 s at (0.997 deg, 4.654 deg/s), adjusting time 7.026 s.
    # Tolerances of the reproduction: 0.01 s and 0.02 deg (0.01 deg/s for the rate).
    a = math.radians(30.0)
    t1, tf = toc.toc_times(F, a, K0, T0, DMAX)
    ps, rs = toc.toc_switch_state(F, a, 0.0, K0, T0, DMAX)
    assert t1 == pytest.approx(6.927, abs=0.01)
    assert math.degrees(ps) == pytest.approx(0.997, abs=0.02)
    assert math.degrees(rs) == pytest.approx(4.654, abs=0.01)
    # 2 % adjusting time: the last crossing of psi_e = 0.6 deg, on the braking arc (integrated)
    _, _, x_s = _numerical_bang_bang(a, 0.0, K0, T0, DMAX)

    def band(t, x):
        return x[0] - 0.02 * a

    band.terminal = True
    arc2 = solve_ivp(_rhs(K0, T0, -DMAX), (0, 10), x_s, events=band, **_TOL)
    assert t1 + arc2.t_events[0][0] == pytest.approx(7.026, abs=0.01)
    assert f"| {t1:.4f} |" in built["toc"].extra_md  # the table prints the same closed form


def test_unrounded_nomoto_values_match_the_nomoto_derivation():
    # independent: the runtime Nomoto parameters from (38) (derivations/nomoto.py) at u0
    nomoto = pytest.importorskip("sptoc.nomoto")
    from sptoc.vehicle import load_vehicle

    v = load_vehicle("wl3")
    p = nomoto.nomoto_params(v, v.u0)
    assert p["K_simplified"] == pytest.approx(K0, abs=5e-7)
    assert p["T_simplified"] == pytest.approx(T0, abs=5e-7)


@pytest.mark.parametrize("lam2", [-0.7, -1e-3, 1e-3, 2.0])
def test_minimising_control_sign(lam2):
    # independent: minimise the generated Hamiltonian (9) over a grid of |delta| <= d; the
    # minimiser is the endpoint -d sgn(lam2) of (12) (K/T > 0)
    grid = np.linspace(-DMAX, DMAX, 2001)
    H = toc.hamiltonian(O.NUMPY, 0.03, grid, 0.4, lam2, K0, T0)
    assert grid[int(np.argmin(H))] == pytest.approx(-DMAX * math.copysign(1, lam2))


def test_costates_satisfy_costate_equations():
    # independent: finite-difference derivative of the generated (11) against (10)
    t, h, C1, C2 = 1.3, 1e-6, 0.4, -0.2
    l1p, l2p = toc.costates(F, t + h, C1, C2, T0)
    l1m, l2m = toc.costates(F, t - h, C1, C2, T0)
    l1, l2 = toc.costates(F, t, C1, C2, T0)
    assert (l2p - l2m) / (2 * h) == pytest.approx(l1 + l2 / T0, rel=1e-7)
    assert l1p == l1m == C1


def test_relaxed_stop_reads_absolute_values():
    # (39) read with |.|: a negative error at rest must turn the rudder, not stop it
    tol = (math.radians(5e-3), math.radians(5e-9))
    assert toc.toc_rudder(F, -0.5, 0.0, K0, T0, DMAX, *tol) == -DMAX
    assert toc.toc_rudder(F, 0.5, 0.0, K0, T0, DMAX, *tol) == DMAX
    assert toc.toc_rudder(F, -1e-6, 1e-12, K0, T0, DMAX, *tol) == 0


@given(st.floats(1e-6, 2.0), st.floats(0.05, 1.0), st.floats(0.2, 2.0), st.floats(0.1, 0.6))
def test_f_T_odd_and_minus_switching_curve(r, K, T, d):
    # exact properties: f_T is odd and f_T = -l_T (15), (17)
    assert toc.f_T(F, -r, K, T, d) == -toc.f_T(F, r, K, T, d)
    assert toc.f_T(F, r, K, T, d) == pytest.approx(
        -toc.switching_curve(F, r, K, T, d), rel=1e-15, abs=1e-15
    )


@given(st.floats(1e-4, 1.0), st.floats(0.05, 1.0), st.floats(0.2, 2.0), st.floats(0.5, 30.0))
def test_f_s_is_shifted_f_T_and_jumps_at_zero(r, b, T, gamma):
    # (31): f_s = f_T - sgn(r) y_s with K = b T; the argument of (30) jumps by 2 delta_max at 0
    for x in (r, -r):
        want = toc.f_T(F, x, b * T, T, DMAX) - math.copysign(DMAX / gamma, x)
        assert rtoc.f_s(F, x, b, T, DMAX, gamma) == pytest.approx(want, rel=1e-12, abs=1e-12)
    eps = 1e-12
    jump = gamma * (rtoc.f_s(F, eps, b, T, DMAX, gamma) - rtoc.f_s(F, -eps, b, T, DMAX, gamma))
    assert jump == pytest.approx(-2 * DMAX, abs=1e-9)


def test_rtoc_saturates_outside_the_slab():
    # (32): far in S+ the law is +delta_max, far in S- it is -delta_max (no disturbance)
    b, gamma = K0 / T0, 20.0
    assert rtoc.robust_rtoc(F, 1.0, 0.0, 0.0, b, T0, DMAX, gamma) == (DMAX, DMAX)
    assert rtoc.robust_rtoc(F, -1.0, 0.0, 0.0, b, T0, DMAX, gamma) == (-DMAX, -DMAX)


# --- (33): one composed law ------------------------------------------------------------------


def _two_step_33(psi_e, r_hat, f_hat, b, T, d, gamma):
    """(33) typed here from the paper in NumPy, as the runtime composed it before: the RTOC law
    (30) at r_hat with f_s of (31), then the compensation sat(u - f_hat/b, d) of (23)."""
    f_s = np.sign(r_hat) * (T**2 * b * d * np.log1p(np.abs(r_hat) / (T * b * d)) - d / gamma)
    u_rt = d * np.clip(gamma * (f_s - T * r_hat + psi_e), -1.0, 1.0)
    return u_rt, np.clip(u_rt - f_hat / b, -d, d)


def _law_points(built, n, seed):
    law = next(law for law in built["rtoc"].laws if law.name == "robust_rtoc")
    rng = np.random.default_rng(seed)
    return law, [rng.uniform(lo, hi, n) for lo, hi in law.sample_box()]


@pytest.mark.slow
def test_robust_rtoc_matches_the_paper_and_the_composed_sympy_expression(built):
    # independent: the two lines of (33) typed in NumPy, and lambdify of the composition
    # (30) o (23) as SymPy expressions (steps substituted, no CSE, no custom printer)
    law, pts = _law_points(built, 20000, 33)
    got = rtoc.robust_rtoc(O.NUMPY, *pts)
    ref = law.lambdify_reference()(*pts)
    for g, want, lam in zip(got, _two_step_33(*pts), ref, strict=True):
        np.testing.assert_allclose(g, want, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(g, lam, rtol=1e-12, atol=1e-12)
    assert np.all(np.abs(got[0]) <= pts[5]) and np.all(np.abs(got[1]) <= pts[5])


@pytest.mark.slow
def test_robust_rtoc_is_bit_identical_to_the_former_two_laws(built):
    # the runtime composed (33) from two generated laws: (30) at r_hat, then
    # scaling.compensated_rudder; the one law must give the same bits (the reproduction's
    # numbers stay identical). The former (30) law is regenerated here from its derivation.
    from sptoc.derivations.codegen import Law, render_function

    former = Law(
        "rtoc_u",
        (d_rtoc.psi_e, d_rtoc.r, d_rtoc.b, d_rtoc.T, d_rtoc.dmax, d_rtoc.gamma),
        d_rtoc.rtoc_law(d_rtoc.psi_e, d_toc.to_log1p(d_rtoc.f_s())),
        "(30)",
        "former law",
    )
    space = {}
    exec(render_function(former), space)  # the generated code of the derivation
    rtoc_u = space["rtoc_u"]
    _, pts = _law_points(built, 20000, 7)
    psi_e, r_hat, f_hat, b, T, d, gamma = pts
    u_rt, delta = rtoc.robust_rtoc(O.NUMPY, *pts)
    old_u = rtoc_u(O.NUMPY, psi_e, r_hat, b, T, d, gamma)
    np.testing.assert_array_equal(u_rt, old_u)
    np.testing.assert_array_equal(delta, scaling.compensated_rudder(O.NUMPY, old_u, f_hat, b, d))
    for i in range(0, 20000, 97):  # the scalar path too
        x = [float(p[i]) for p in pts]
        old = rtoc_u(F, x[0], x[1], x[3], x[4], x[5], x[6])
        assert rtoc.robust_rtoc(F, *x) == (
            old,
            scaling.compensated_rudder(F, old, x[2], x[3], x[5]),
        )


def test_check_33_can_fail():
    # the composition check is not vacuous: with the offset y_s = 1/gamma the derived law is
    # not the printed (33)
    assert d_rtoc.check_33().verdict == "confirmed"
    assert d_rtoc.check_33("unit").verdict == "erratum"


def test_rtoc_and_sptoc_apply_the_one_law():
    # RTOC's rudder is the delta of robust_rtoc; far from the target SPTOC's RTOC weight is 1
    # and its rudder is the compensation of robust_rtoc's u_RT, i.e. the same delta
    from sptoc.controllers import RTOC, SPTOC, Design

    d = Design(K0=K0, T0=T0, u0=1.04, delta_max=DMAX, ts=1e-3)
    b, T, _, _ = scaling.self_tuning(F, d.b0, d.T0, d.u0, d.u0, 1.0, 1.0)
    state, psi_d = (0.0, 0.01, 0.02), math.radians(30.0)  # psi_prev, r_hat, f_hat
    want = rtoc.robust_rtoc(F, psi_d, 0.01, 0.02, b, T, DMAX, paper().table7.gamma)[1]
    for cls in (RTOC, SPTOC):
        c = cls(d)
        _, delta, _ = c.step(F, state, 0.0, 0.0, d.u0, psi_d, 0.0, 0.0)
        assert delta == want


@settings(max_examples=200)
@given(st.floats(-2.0, 2.0), st.floats(0.05, 1.0), st.floats(0.01, 0.5))
def test_fal_odd_and_continuous(e, alpha, sigma):
    # (21): exact oddness; continuity across |e| = sigma (both sides within 1e-9 relative)
    assert observer.fal(F, -e, alpha, sigma) == -observer.fal(F, e, alpha, sigma)
    above = observer.fal(F, sigma * (1 + 1e-12), alpha, sigma)
    below = observer.fal(F, sigma * (1 - 1e-12), alpha, sigma)
    assert above == pytest.approx(below, rel=1e-9)
    assert above == pytest.approx(sigma**alpha, rel=1e-9)


def _mc_reso_jacobian(sign_e):
    """Finite-difference Jacobian of plant (4) + MC-RESO (22) at rest, Table 6 gains: the state
    is (r, r_hat, f_hat), the rate is measured exactly (r_tilde = r), the disturbance f1 = 0."""
    b, T = B0_PAPER, T0_PAPER

    def rhs(z):
        r, r_hat, f_hat = (float(v) for v in z)
        _, dr = toc.nomoto_rhs(F, r, 0.0, b * T, T)
        dr_hat, df_hat = observer.mc_reso_rates(
            F,
            r_hat,
            f_hat,
            r,
            0.0,
            b,
            T,
            *OBS_GAINS,
            sign_e,
        )
        return np.array([dr, dr_hat, df_hat])

    h = 1e-7  # far inside fal's linear region |e| <= sigma = 0.05
    cols = [(rhs(h * np.eye(3)[i]) - rhs(-h * np.eye(3)[i])) / (2 * h) for i in range(3)]
    return np.array(cols).T


@pytest.mark.slow
def test_mc_reso_stability_numerically(built):
    # independent of the symbolic result: eigenvalues of the finite-difference Jacobian.
    # The plant contributes -1/T; the observer poles must match the derivation's table.
    stable = np.sort(np.linalg.eigvals(_mc_reso_jacobian(+1)).real)
    printed = np.sort(np.linalg.eigvals(_mc_reso_jacobian(-1)).real)
    assert np.all(stable < 0)
    assert printed.max() > 20.0  # the printed (22) has a fast unstable pole (25.94 1/s)
    obs = sorted(set(np.round(stable, 3)) - {round(-1 / T0_PAPER, 3)})
    assert obs == pytest.approx([-27.761, -0.511], abs=2e-3)
    md = built["observer"].extra_md
    assert "-27.761, -0.511" in md and "-0.547, 25.941" in md


def test_reso_stable_with_printed_sign():
    # (20): Jacobian of the observer error (r_hat, f_hat) at fixed r_tilde: eigenvalues < 0
    def rhs(z):
        return np.array(
            observer.reso_rates(
                F,
                float(z[0]),
                float(z[1]),
                0.0,
                0.0,
                0.28,
                *OBS_GAINS,
            )
        )

    h = 1e-7
    J = np.array([(rhs(h * np.eye(2)[i]) - rhs(-h * np.eye(2)[i])) / (2 * h) for i in range(2)]).T
    assert np.all(np.linalg.eigvals(J).real < 0)


# (kp_bar, kd_bar) of Table 6 (MC-ADRC) and Table 7 (SPTOC)
GAINS = [(t.kp_bar, t.kd_bar) for t in (paper().table6, paper().table7)]


@pytest.mark.parametrize("kbar", GAINS)
def test_self_tuning_keeps_damping(kbar):
    # independent: closed-loop poles of (24) + (25),
    # psi'' = -psi'/T + b (kp (psi_d - psi) - kd psi'), by numpy.roots at three speeds:
    # same damping, natural frequency proportional to u
    out = []
    for u in (0.52, 1.04, 2.08):
        b, T, kp, kd = scaling.self_tuning(F, 0.28, 0.695, 1.04, u, *kbar)
        poles = np.roots([1.0, 1.0 / T + b * kd, b * kp])
        wn = math.sqrt(abs(np.prod(poles)))
        out.append((-np.sum(poles).real / (2 * wn), wn / u))
    assert all(z == pytest.approx(out[0][0], rel=1e-12) for z, _ in out)
    assert all(w == pytest.approx(out[0][1], rel=1e-12) for _, w in out)
    assert out[0][0] > 1.0  # overdamped: no overshoot, as the paper requires


def test_compensated_rudder_saturates():
    assert scaling.compensated_rudder(F, 1.0, 0.0, 0.28, DMAX) == DMAX
    assert scaling.compensated_rudder(F, 0.0, 0.028, 0.28, DMAX) == pytest.approx(-0.1)
    assert scaling.sat(F, -3.0, 0.5) == -0.5


@settings(max_examples=200)
@given(st.floats(-1.0, 1.0), st.floats(0.05, 0.45), st.floats(0.05, 0.5))
def test_memberships_partition_of_unity_with_shoulders(x, p1, gap):
    # exact property stated in derivations/fuzzy.py: with shoulders the five sets sum to 1
    p2 = min(p1 + gap, 0.95)
    mu = fuzzy.memberships(F, x, p1, p2, 1.0)
    assert sum(mu) == pytest.approx(1.0, abs=1e-12)
    assert all(0.0 <= m <= 1.0 for m in mu)


def test_membership_peaks_and_outer_shapes():
    p1, p2 = 0.15, 0.3
    for i, peak in enumerate((-p2, -p1, 0.0, p1, p2)):
        mu = fuzzy.memberships(F, peak, p1, p2, 1.0)
        assert mu[i] == 1.0 and sum(mu) == 1.0
    assert fuzzy.memberships(F, 1.0, p1, p2, 1.0)[4] == 1.0  # shoulder
    assert fuzzy.memberships(F, 1.0, p1, p2, 0.0)[4] == 0.0  # triangle ends at the domain edge
    assert fuzzy.memberships(F, -0.65, p1, p2, 0.0)[0] == pytest.approx(0.5)


def test_blend_and_rmax():
    assert fuzzy.sptoc_blend(F, 1.0, 0.0, 0.1, 0.4) == 0.1
    assert fuzzy.sptoc_blend(F, 0.5, 0.5, 0.1, 0.4) == pytest.approx(0.25)
    assert fuzzy.rmax_scaled(F, 5.0, 1.04, 0.52) == pytest.approx(2.5)
