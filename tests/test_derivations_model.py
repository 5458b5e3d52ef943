"""Kinematics (1)-(2), model (3) and the Nomoto forms (4)-(7), (38): verdicts and numbers.

Independent references: (3) is re-typed here in NumPy as printed (with the readings u|u|,
delta_surge and the disturbance moment) and the generated right-hand side must satisfy it; the
Nomoto K and T of the symbolic linearisation are compared with a finite-difference
linearisation of the generated wl3_rhs; the simplified numbers with the paper's K0 = 0.194,
T0 = 0.695 (Section IV).
"""

import inspect
import math

import numpy as np
import pytest

from sptoc.derivations import kinematics, wl3_model
from sptoc.laws import nomoto as NL
from sptoc.laws import wl3_model as WL
from sptoc.ops import FLOAT, NUMPY
from sptoc.vehicle import load_vehicle

VEH = load_vehicle("wl3")
CO = VEH.coeffs
U0 = VEH.u0
COEFF_ARGS = list(inspect.signature(WL.wl3_rhs).parameters)[9:]  # after ops and 8 states/inputs


@pytest.fixture(scope="module")
def sections(sections):
    """kinematics', wl3_model's and nomoto's Sections, of the session's build (conftest.py)."""
    return {s.module: s for s in sections if s.module in ("kinematics", "wl3_model", "nomoto")}


def _verdicts(sec):
    return {(e.number, e.title): e.verdict for e in sec.equations}


@pytest.mark.slow
def test_verdicts(sections):
    assert _verdicts(sections["kinematics"]) == {
        ("1-2", "rotation R(psi) from {B} to {I}"): "erratum"
    }
    assert _verdicts(sections["wl3_model"]) == {
        ("3", "WL-3 model: dimensional homogeneity"): "confirmed",
        ("3", "surge drag X'_uu u^2"): "ambiguous",
        ("3", "surge rudder term X'_delta u^2 delta"): "ambiguous",
        ("3", "sea disturbance in (3)"): "ambiguous",
    }
    assert _verdicts(sections["nomoto"]) == {
        ("4", "first-order Nomoto model"): "confirmed",
        ("5", "K, C_H, C_N"): "confirmed",
        ("5", "T (first-order reduction)"): "erratum",
        ("6", "speed scaling of T and K"): "confirmed",
        ("7", "K0"): "confirmed",
        ("7", "T0"): "erratum",
        ("38", "K0 (yaw only)"): "confirmed",
        ("38", "T0 (yaw only)"): "erratum",
    }
    for sec in sections.values():
        for e in sec.equations:
            assert (e.corrected is not None) == (e.verdict == "erratum"), e.title


def test_corrected_rotation_is_ned_yaw():
    R = kinematics.rotation()
    # Heading east (psi = 90 deg): the body x axis (surge) points east, the body y axis
    # (starboard) points south, in x-north / y-east coordinates.
    east = np.array(R.subs(kinematics.psi, math.pi / 2), dtype=float)
    np.testing.assert_allclose(east @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(east @ [0, 1, 0], [-1, 0, 0], atol=1e-15)
    assert kinematics.printed_rotation().shape == (2, 3)


def test_dimension_check_can_fail():
    # A wrong power of l on one term must be caught (the check is not vacuous).
    surge, sway, yaw = wl3_model.PRINTED
    bad = surge.func(surge.lhs, surge.rhs + wl3_model.q * wl3_model.L**3 * wl3_model.r**2)
    assert wl3_model.is_homogeneous([surge, sway, yaw])
    assert not wl3_model.is_homogeneous([bad, sway, yaw])


def _random_points(rng, n):
    return dict(
        psi=rng.uniform(-math.pi, math.pi, n),
        u=rng.uniform(0.2, 3.0, n),
        v=rng.uniform(-0.5, 0.5, n),
        r=rng.uniform(-0.5, 0.5, n),
        delta=rng.uniform(-0.42, 0.42, n),
        delta_surge=rng.uniform(-0.42, 0.42, n),
        tau_u=rng.uniform(0.0, 200.0, n),
        dist_r=rng.uniform(-0.1, 0.1, n),
    )


def _rhs(x, coeffs=CO, ops=NUMPY):
    return WL.wl3_rhs(
        ops,
        x["psi"],
        x["u"],
        x["v"],
        x["r"],
        x["delta"],
        x["delta_surge"],
        x["tau_u"],
        x["dist_r"],
        *[coeffs[k] for k in COEFF_ARGS],
    )


def _residuals_of_3(x, du, dv, dr, c=CO):
    """(3) re-typed from the paper (lhs - rhs, and the size of its largest term)."""
    q = c["rho"] / 2
    L, m, Iz = c["L"], c["m"], c["Iz"]
    u, v, r, d, ds = x["u"], x["v"], x["r"], x["delta"], x["delta_surge"]
    surge = [
        m * du,
        -m * v * r,
        -q * L**4 * c["X_rr"] * r**2,
        -q * L**3 * c["X_udot"] * du,
        -q * L**3 * c["X_vr"] * v * r,
        -q * L**2 * c["X_uu"] * u * abs(u),
        -q * L**2 * c["X_delta"] * u**2 * ds,
        -x["tau_u"],
    ]
    sway = [
        m * dv,
        m * u * r,
        -q * L**4 * c["Y_rdot"] * dr,
        -q * L**4 * c["Y_rr"] * r * abs(r),
        -q * L**3 * c["Y_vdot"] * dv,
        -q * L**3 * c["Y_r"] * u * r,
        -q * L**2 * c["Y_v"] * u * v,
        -q * L**2 * c["Y_vv"] * v * abs(v),
        -q * L**2 * c["Y_delta"] * u**2 * d,
    ]
    yaw = [
        Iz * dr,
        -q * L**5 * c["N_rdot"] * dr,
        -q * L**5 * c["N_rr"] * r * abs(r),
        -q * L**4 * c["N_vdot"] * dv,
        -q * L**4 * c["N_r"] * u * r,
        -q * L**4 * c["N_vr"] * abs(v) * r,
        -q * L**3 * c["N_v"] * u * v,
        -q * L**3 * c["N_vv"] * v * abs(v),
        -q * L**3 * c["N_delta"] * u**2 * d,
        -(Iz - q * L**5 * c["N_rdot"]) * x["dist_r"],
    ]
    return [(sum(t), np.max(np.abs(t), axis=0)) for t in map(np.array, (surge, sway, yaw))]


def test_rhs_satisfies_model_3_and_kinematics():
    rng = np.random.default_rng(2024)
    x = _random_points(rng, 2000)
    dx, dy, dpsi, du, dv, dr = _rhs(x)
    for res, scale in _residuals_of_3(x, du, dv, dr):
        # Round-off only: a few ulps of the largest term.
        assert np.all(np.abs(res) <= 1e-12 * scale)
    c, s = np.cos(x["psi"]), np.sin(x["psi"])
    np.testing.assert_allclose(dx, x["u"] * c - x["v"] * s, rtol=0, atol=1e-14)
    np.testing.assert_allclose(dy, x["u"] * s + x["v"] * c, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(dpsi, x["r"])


def test_rhs_satisfies_model_3_with_other_coefficients():
    # Coefficients far from the WL-3's: the solve is generic, not tuned to one vehicle.
    rng = np.random.default_rng(7)
    coeffs = {k: (CO[k] * rng.uniform(0.5, 1.5)) for k in COEFF_ARGS}
    x = _random_points(rng, 500)
    _, _, _, du, dv, dr = _rhs(x, coeffs)
    for res, scale in _residuals_of_3(x, du, dv, dr, coeffs):
        assert np.all(np.abs(res) <= 1e-12 * scale)


@pytest.mark.parametrize("u", [0.52, 1.04, 2.08])
def test_straight_running_is_an_equilibrium(u):
    tau = WL.straight_thrust(FLOAT, u, CO["L"], CO["rho"], CO["X_uu"])
    # closed form: the hull drag rho/2 L^2 |X'_uu| u^2
    assert tau == pytest.approx(CO["rho"] / 2 * CO["L"] ** 2 * -CO["X_uu"] * u**2, rel=1e-14)
    psi = 0.7
    x = dict(psi=psi, u=u, v=0.0, r=0.0, delta=0.0, delta_surge=0.0, tau_u=tau, dist_r=0.0)
    dx, dy, dpsi, du, dv, dr = _rhs(x, ops=FLOAT)
    assert (du, dv, dr, dpsi) == (pytest.approx(0.0, abs=1e-15),) * 3 + (0.0,)
    assert (dx, dy) == (pytest.approx(u * math.cos(psi)), pytest.approx(u * math.sin(psi)))
    x["tau_u"] = 1.1 * tau  # more thrust accelerates
    assert _rhs(x, ops=FLOAT)[3] > 0


def _fd_linearisation(u, h=1e-6):
    """A, B of (v, r) about straight running at u by central differences of wl3_rhs."""
    tau = WL.straight_thrust(FLOAT, u, CO["L"], CO["rho"], CO["X_uu"])
    base = dict(psi=0.0, u=u, v=0.0, r=0.0, delta=0.0, delta_surge=0.0, tau_u=tau, dist_r=0.0)

    def f(**kw):
        out = _rhs({**base, **kw}, ops=FLOAT)
        return np.array([out[4], out[5]])

    A = np.column_stack([(f(v=h) - f(v=-h)) / (2 * h), (f(r=h) - f(r=-h)) / (2 * h)])
    B = (f(delta=h) - f(delta=-h)) / (2 * h)
    return A, B


@pytest.mark.parametrize("u", [0.52, 1.04, 2.08])
def test_sway_yaw_nomoto_matches_numerical_linearisation(u):
    A, B = _fd_linearisation(u)
    C = np.array([0.0, 1.0])
    Ainv = np.linalg.inv(A)
    # G(s) = C (sI - A)^-1 B = K (1 + T3 s)/((1 + T1 s)(1 + T2 s)):
    # DC gain G(0) = -C A^-1 B; first moment G'(0)/G(0) = -(T1 + T2 - T3) = -T.
    K_fd = -C @ Ainv @ B
    T_fd = -(C @ Ainv @ Ainv @ B) / (C @ Ainv @ B)
    T12_fd = sorted(-1.0 / np.linalg.eigvals(A).real, reverse=True)
    T3_fd = -1.0 / (A[0, 0] - A[1, 0] * B[0] / B[1])  # zero of C adj(sI - A) B
    args = [CO[k] for k in list(inspect.signature(NL.nomoto_sway_yaw).parameters)[2:]]
    K, T1, T2, T3, T = NL.nomoto_sway_yaw(FLOAT, u, *args)
    # Central differences: the v|v|, r|r| terms leave an O(h) = 1e-6 relative error.
    for got, want in ((K, K_fd), (T, T_fd), (T1, T12_fd[0]), (T2, T12_fd[1]), (T3, T3_fd)):
        assert got == pytest.approx(want, rel=1e-5)
    assert T1 >= T2 > 0


def test_simplified_numbers_match_the_paper():
    K, T = NL.nomoto_simplified(
        FLOAT, U0, CO["L"], CO["Iz"], CO["rho"], CO["N_rdot"], CO["N_r"], CO["N_delta"]
    )
    # Paper, Section IV: K0 = 0.194, T0 = 0.695 (three digits: within 0.0005).
    assert abs(K - 0.194) <= 0.0005 and abs(T - 0.695) <= 0.0005
    # Closed forms from Tables 1-3: K0 = -N'_d u0/(N'_r l), T0 = (I'z - N'_rdot) l/(-N'_r u0).
    Izp = CO["Iz"] / (CO["rho"] / 2 * CO["L"] ** 5)
    assert K == pytest.approx(-CO["N_delta"] * U0 / (CO["N_r"] * CO["L"]), rel=1e-14)
    assert T == pytest.approx((Izp - CO["N_rdot"]) * CO["L"] / (-CO["N_r"] * U0), rel=1e-14)
    # (38) as printed, (N'_r - I'z) l/(N'_r u0), is far from the paper's own 0.695: the erratum.
    T_printed = (CO["N_r"] - Izp) * CO["L"] / (CO["N_r"] * U0)
    assert 2.7 < T_printed < 2.9


def test_speed_scaling_6_and_19():
    args = [CO[k] for k in list(inspect.signature(NL.nomoto_sway_yaw).parameters)[2:]]
    at_u0 = NL.nomoto_sway_yaw(FLOAT, U0, *args)
    at_2u0 = NL.nomoto_sway_yaw(FLOAT, 2 * U0, *args)
    # (6): K ~ u, every time constant ~ 1/u.
    assert at_2u0[0] == pytest.approx(2 * at_u0[0], rel=1e-13)
    for t0, t in zip(at_u0[1:], at_2u0[1:], strict=True):
        assert t == pytest.approx(t0 / 2, rel=1e-13)
    assert NL.nomoto_scaled(FLOAT, 0.194, 0.695, 1.04, 0.52) == pytest.approx((0.097, 1.39))
    # (19): b = K/T = (u/u0)^2 K0/T0.
    assert NL.control_gain(FLOAT, 0.194, 0.695, 1.04, 2.08) == pytest.approx(4 * 0.194 / 0.695)


@pytest.mark.slow
def test_sway_yaw_domain_keeps_the_poles_real(sections):
    law = next(law for law in sections["nomoto"].laws if law.name == "nomoto_sway_yaw")
    rng = np.random.default_rng(11)
    pts = [rng.uniform(lo, hi, 20000) for lo, hi in law.sample_box()]
    K, T1, T2, T3, T = NL.nomoto_sway_yaw(NUMPY, *pts)
    assert np.all(np.isfinite(T1)) and np.all(T1 >= T2) and np.all(T2 > 0)
