"""SYTOC, beyond the paper: near-time-optimal heading control on the sway-yaw model (3).

The paper's TOC (17) and RTOC (30)-(31) switch on the braking curve of the yaw-only Nomoto
model (38). SYTOC keeps the structure (full rudder, one reversal, braking onto the target) but
takes every ingredient from model (3) itself:

- the controller's model: the sway-yaw part of (3) at the measured surge speed, solved for
  (vdot, rdot) and split into its rudder-free part and its rudder gain (:func:`model_parts`);
  the perturbation of the controller's model scales the two parts (theta_h = 1/T_scale,
  theta_b = b_scale), the nonlinear generalisation of b~ = b_scale b0, T~ = T_scale T0;
- the braking curve: the heading change D under full reverse rudder until r = 0, as the
  integral of dpsi/dr = r/rdot with dv/dr = vdot/rdot (:func:`braking_rates`), which on the
  first-order model (4) is exactly the switching curve l_T (15) (:func:`check_15`);
- the aim: the braking is aimed at an overshoot c inside the 2 % band (:func:`aim_offset`), the
  reversal comes when the heading error reaches max(D - c, (1 + eps) b) (:func:`reversal_margin`)
  and the braking rudder is the fraction D/(e + c) of delta_max that ends the braking at -c
  (:func:`braking_fraction`);
- the observer: a linear ESO on the same model, with the unmeasured sway integrated by the
  model (:func:`eso_rates`), the linear special case of (22);
- the terminal law: the yaw channel of (3) inverted (feedback linearisation) with a critically
  damped heading loop and the ESO's disturbance compensated (:func:`terminal_rudder`), which on
  the first-order model is the PD (25) with the compensation (23) (:func:`check_25`);
- speed: model (3) is similar in the primed variables v/u, r l/u, t u/l (:func:`check_6`), so
  every rate of the controller is a constant times u/l (:func:`speed_rate`), the scaling (29).
"""

from __future__ import annotations

import functools
import math

import numpy as np
import sympy as sp

from sptoc.derivations import wl3_model as W
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section, is_zero
from sptoc.derivations.toc import f_T
from sptoc.derivations.wl3_model import C, Iz, L, delta, dist_r, m, r, rho, u, v

NOTES = Notes("sytoc")

theta_h, theta_b, dmax = sp.symbols("theta_h theta_b delta_max", positive=True)
a_pen = sp.Symbol("a_pen", nonnegative=True)
a_v, a_r, g_v, g_r = sp.symbols("a_v a_r g_v g_r", real=True)
psi_e, e, D, b, c = sp.symbols("psi_e e D b c", real=True)
psi_e0, band, kappa, c_max, eps = sp.symbols("psi_e0 band kappa c_max epsilon", positive=True)
d_peak = sp.Symbol("d_peak", nonnegative=True)
m_0 = sp.Symbol("m_0", positive=True)
v_hat, r_hat, d_hat, r_meas = sp.symbols("v_hat r_hat d_hat r_meas", real=True)
omega_o, omega_r, k_rate = sp.symbols("omega_o omega_r k_rate", positive=True)
k_ts, ts = sp.symbols("k_ts T_s", positive=True)
K, T, bn = sp.symbols("K T b", positive=True)
up, nu, rho_p = sp.symbols("u_p nu rho_p", positive=True)
s = sp.Symbol("s")

_NAMES = {
    theta_h: r"\theta_h",
    theta_b: r"\theta_b",
    dmax: r"\delta_{\max}",
    a_pen: r"a_{pen}",
    psi_e: r"\psi_e",
    psi_e0: r"\psi_{e0}",
    d_peak: r"\hat d_{\max}",
    m_0: "m_0",
    c_max: r"c_{\max}",
    v_hat: r"\hat v",
    r_hat: r"\hat r",
    d_hat: r"\hat d",
    r_meas: r"\tilde r",
    omega_o: r"\omega_o",
    omega_r: r"\omega_r",
    a_v: "a_v",
    a_r: "a_r",
    g_v: "g_v",
    g_r: "g_r",
}
#: The vehicle coefficients the sway-yaw rates take (after the state), in the laws' order.
COEFFS = (L, m, Iz, rho) + tuple(
    C[n] for n in W.COEFFICIENT_NAMES if n[0] in "YN"
)  # the surge coefficients do not enter sway and yaw
#: the floor of the braking yaw acceleration, as a fraction of the rudder's own (a guard: the
#: braking integral divides by rdot)
RDOT_FLOOR = 1e-2


def tex(expr) -> str:
    return W.latex(expr, _NAMES)


# --- the controller's model ------------------------------------------------------------------


@functools.cache
def sway_yaw_rates() -> tuple[sp.Expr, sp.Expr]:
    """(vdot, rdot) of (3) without the disturbance: the added-mass matrix inverted."""
    _, dv, dr = W.solve_accelerations()
    return dv.subs(dist_r, 0), dr.subs(dist_r, 0)


@functools.cache
def rudder_split() -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
    """(a_v, a_r, g_v, g_r) with (vdot, rdot) = (a_v + g_v delta, a_r + g_r delta) exactly:
    the sway and yaw equations of (3) are affine in the rudder."""
    out = []
    for rate in sway_yaw_rates():
        gain = sp.diff(rate, delta)
        assert sp.diff(gain, delta) == 0, "the sway-yaw rates are not affine in the rudder"
        out.append((rate.subs(delta, 0), gain))
    (av, gv), (ar, gr) = out
    assert is_zero(av + gv * delta - sway_yaw_rates()[0])
    return av, ar, gv, gr


def model_parts() -> tuple[sp.Expr, ...]:
    """The controller's model: (a_v, a_r) scaled by theta_h, (g_v, g_r) by theta_b."""
    av, ar, gv, gr = rudder_split()
    return theta_h * av, theta_h * ar, theta_b * gv, theta_b * gr


@functools.cache
def braking_rates() -> tuple[sp.Expr, sp.Expr]:
    """(dpsi/dr, dv/dr) under delta = -delta_max for r > 0, rdot weakened by a_pen >= 0 and
    floored at -RDOT_FLOOR theta_b g_r delta_max."""
    av, ar, gv, gr = model_parts()
    rdot = ar - gr * dmax + a_pen
    rdot = sp.Min(rdot, -RDOT_FLOOR * gr * dmax)
    return r / rdot, (av - gv * dmax) / rdot


# --- the switching logic and the terminal law ------------------------------------------------


def aim_offset() -> tuple[sp.Expr, sp.Expr]:
    """(b, c): the band b = band psi_e0 and the aim c = clip(D - b, 0, min(kappa b, c_max))."""
    b_ = band * psi_e0
    return b_, sp.Min(sp.Max(D - b_, 0), kappa * b_, c_max)


def aim_confidence() -> sp.Expr:
    """gamma = max(0, 1 - d^_max/(m_0 g_r delta_max)): the share of c_max the aim keeps when
    the observer has seen the mismatch d^_max (the largest |d^| of the manoeuvre) against the
    rudder's own yaw acceleration g_r delta_max; 1 on the exact model, 0 from m_0 on."""
    return sp.Max(0, 1 - d_peak / (m_0 * g_r * dmax))


def reversal_margin() -> sp.Expr:
    """e - max(D - c, (1 + eps) b): the rudder reverses when it is <= 0."""
    return e - sp.Max(D - c, (1 + eps) * b)


#: the smallest e + c the braking fraction divides by (rad): keeps the float path finite
MIN_TO_GO = 1e-12


def braking_fraction() -> sp.Expr:
    """alpha = clip(D/(e + c), 0, 1), and 1 once e + c <= 0 (past the aim)."""
    to_go = e + c
    return sp.Piecewise((1, to_go <= 0), (sp.Min(1, sp.Max(0, D / sp.Max(to_go, MIN_TO_GO))), True))


def terminal_rudder() -> sp.Expr:
    """delta = (omega_r (omega_r/4 psi_e - r^) - a_r - d^)/g_r: rdot is made
    omega_r (omega_psi psi_e - r^) with omega_psi = omega_r/4 (a critically damped loop)."""
    omega_psi = omega_r / 4
    return (omega_r * (omega_psi * psi_e - r_hat) - a_r - d_hat) / g_r


def eso_rates() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(v^', r^', d^'): the model with the estimates, the yaw rate corrected by the measured
    r~ with the gains (2 omega_o, omega_o^2)."""
    err = r_meas - r_hat
    return (
        a_v + g_v * delta,
        a_r + g_r * delta + d_hat + 2 * omega_o * err,
        omega_o**2 * err,
    )


def speed_rate() -> sp.Expr:
    """A rate of the controller at surge speed u: k_rate u/l (the similarity of (3))."""
    return k_rate * u / L


def sampled_rate() -> sp.Expr:
    """A bandwidth within the sampling's reach: min(omega, k_ts/Ts)."""
    return sp.Min(omega_o, k_ts / ts)


# --- checks ----------------------------------------------------------------------------------


def primed_parts() -> tuple[sp.Expr, ...]:
    """(a_v, a_r, g_v, g_r) of (3) at v = u nu, r = u rho_p/l over (u^2/l, u^2/l^2, u^2/l,
    u^2/l^2): the primed accelerations (per unit primed time squared)."""
    sub = {u: up, v: up * nu, r: up * rho_p / L}
    scales = (up**2 / L, up**2 / L**2, up**2 / L, up**2 / L**2)
    return tuple(sp.cancel(x.subs(sub) / k) for x, k in zip(rudder_split(), scales, strict=True))


def check_6() -> Equation:
    """(6), generalised: (3)'s sway-yaw rates in primed variables do not depend on u."""
    free = all(sp.cancel(sp.diff(x, up)) == 0 for x in primed_parts())
    return Equation(
        number="6",
        title="speed scaling of model (3) itself (primed variables)",
        printed=r"T = T_0 \frac{u_0}{u},\quad K = K_0 \frac{u}{u_0}",
        derived=r"\frac{l}{u^2}\dot v = F_v\!\left(\frac{v}{u}, \frac{r l}{u}, \delta\right),"
        r"\quad \frac{l^2}{u^2}\dot r = F_r\!\left(\frac{v}{u}, \frac{r l}{u}, \delta\right)",
        verdict="confirmed" if free else "erratum",
        note=NOTES("6"),
    )


@functools.cache
def nomoto_braking() -> sp.Expr:
    """D(r) = int_r^0 r'/rdot dr' on the first-order model (4) under delta = -delta_max."""
    rp = sp.Symbol("r_p", positive=True)
    rdot = (-K * dmax - rp) / T
    return sp.integrate(rp / rdot, (rp, rho_p, 0))


def check_15() -> Equation:
    """(15): the braking curve of (4) is the paper's switching curve, psi_e = -f_T(r), r > 0."""
    curve = -f_T(rho_p, K, T, dmax)
    ok = is_zero(sp.expand_log(nomoto_braking() - curve, force=True))
    return Equation(
        number="15",
        title="braking curve of the model = the switching curve l_T",
        printed=r"l_T:\ x_1 = T x_2 - K T \delta_{\max} \mathrm{sgn}(x_2)"
        r" \ln\left(1 + \frac{|x_2|}{K\delta_{\max}}\right)",
        derived=r"D(r) = \int_r^0 \frac{r'}{\dot r(r', -\delta_{\max})}\,dr' = "
        + tex(sp.simplify(nomoto_braking())),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("15"),
    )


def check_25() -> Equation:
    """(23), (25), (29): the terminal law on (4) is the compensated PD with pole-placed gains."""
    law = terminal_rudder().subs({a_r: -r_hat / T, g_r: bn})
    kp = omega_r**2 / (4 * bn)
    kd = (omega_r - 1 / T) / bn
    pd = kp * psi_e - kd * r_hat - d_hat / bn
    same = is_zero(law - pd)
    # closed loop on (4) with exact estimates (r^ = r, d^ = d): state (psi_e, r), psi_e' = -r
    rdot = (-r_hat / T + bn * law + d_hat).subs(psi_e, e)
    A = sp.Matrix([[0, -1], [sp.diff(rdot, e), sp.diff(rdot, r_hat)]])
    charpoly = sp.expand((s * sp.eye(2) - A).det())
    critical = is_zero(charpoly - (s + omega_r / 2) ** 2)
    # (29): omega_r = k u/l, b = b0 (u/u0)^2, T = T0 u0/u
    k, b0, T0, u0 = sp.symbols("k b_0 T_0 u_0", positive=True)
    sched = {omega_r: k * up / L, bn: b0 * (up / u0) ** 2, T: T0 * u0 / up}
    kp_u, kd_u = sp.cancel(kp.subs(sched)), sp.cancel(kd.subs(sched))
    scaling = sp.diff(kp_u, up) == 0 and sp.cancel(sp.diff(kd_u * up, up)) == 0
    ok = same and critical and scaling
    return Equation(
        number="25",
        title="terminal law on the first-order model: PD (25) + compensation (23), gains (29)",
        printed=r"\delta = \mathrm{sat}(k_p \psi_e - k_d \hat r - \hat f/\tilde b),\quad "
        r"k_p = \frac{\bar k_p}{b_0 T_0^2},\ k_d = \frac{\bar k_d}{b_0 T_0}\frac{u_0}{u}",
        derived=r"\delta = \frac{\omega_r(\omega_r\psi_e/4 - \hat r) - a_r - \hat d}{g_r}"
        r"\ \overset{(4)}{=}\ "
        + tex(kp)
        + r"\,\psi_e - "
        + tex(kd)
        + r"\,\hat r - \frac{\hat d}{b},\quad k_p = "
        + tex(kp_u)
        + r",\ k_d = "
        + tex(kd_u),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("25"),
    )


def check_22() -> Equation:
    """(22): the ESO's (r^, d^) part on (4) with a linear fal is MC-RESO; its error dynamics."""
    ar_nom = -r_hat / T
    _, dr, dd = eso_rates()
    dr = dr.subs({a_r: ar_nom, g_r: bn})
    beta1, beta2 = sp.symbols("beta_1 beta_2", positive=True)
    reso = (d_hat + beta1 * (r_meas - r_hat) - r_hat / T + bn * delta, beta2 * (r_meas - r_hat))
    gains = {beta1: 2 * omega_o, beta2: omega_o**2}
    same = is_zero(dr - reso[0].subs(gains)) and is_zero(dd - reso[1].subs(gains))
    # error dynamics of (r, d) with a constant d: e_r' = -(1/T + 2 w) e_r + e_d, e_d' = -w^2 e_r
    A = sp.Matrix([[-1 / T - 2 * omega_o, 1], [-(omega_o**2), 0]])
    poly = sp.expand((s * sp.eye(2) - A).det())
    hurwitz = all(sp.Poly(poly, s).all_coeffs()[i].is_positive for i in range(3))
    return Equation(
        number="22",
        title="the ESO on model (3), linear: MC-RESO (22) as its yaw-only special case",
        printed=r"\dot{\hat r} = \hat f - \beta_1 fal(e, \alpha_1, \sigma_1) - \frac{\hat r}"
        r"{\tilde T} + \tilde b\delta,\quad \dot{\hat f} = -\beta_2 fal(e, \alpha_2, \sigma_2)",
        derived=r"\dot{\hat v} = a_v + g_v\delta,\ \dot{\hat r} = a_r + g_r\delta + \hat d + "
        r"2\omega_o(\tilde r - \hat r),\ \dot{\hat d} = \omega_o^2(\tilde r - \hat r);\quad "
        r"\det(sI - A_e) = " + tex(poly),
        verdict="confirmed" if same and hurwitz else "erratum",
        note=NOTES("22"),
    )


# --- numbers for the notes -------------------------------------------------------------------


def rk4_in_r(rates, r0: float, v0: float, steps: int) -> float:
    """D by ``steps`` classical RK4 steps of (dpsi/dr, dv/dr) from r0 to 0 (the controller's
    quadrature; ``rates(v, r) -> (dpsi/dr, dv/dr)``)."""
    h = -r0 / steps
    psi_, v_, r_ = 0.0, v0, r0
    for _ in range(steps):
        k1 = rates(v_, r_)
        k2 = rates(v_ + h / 2 * k1[1], r_ + h / 2)
        k3 = rates(v_ + h / 2 * k2[1], r_ + h / 2)
        k4 = rates(v_ + h * k3[1], r_ + h)
        psi_ += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v_ += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        r_ += h
    return psi_


def quadrature_md() -> str:
    """The braking integral on the WL-3 at u0 from the steady full-rudder turn, by RK4 in r
    with 1, 2, 4 and 64 steps (the last as the reference)."""
    veh = W.wl3()
    stated = W.vehicle_values(veh)  # a higher-order term the vehicle does not state is zero
    vals = {**{x: 0.0 for x in COEFFS if x not in stated}, **stated}
    vals.update({u: veh.u0, theta_h: 1.0, theta_b: 1.0, a_pen: 0.0})
    vals[dmax] = veh.delta_max
    f_v, f_r = (sp.lambdify((v, r), x.subs(vals)) for x in braking_rates())
    av, ar, gv, gr = (sp.lambdify((v, r), x.subs(vals)) for x in model_parts())
    # the steady full-rudder turn at constant u0 (the rates vanish): a few Newton steps
    x = np.array([-0.05, 0.07])
    for _ in range(30):
        fx = np.array([av(*x) + gv(*x) * veh.delta_max, ar(*x) + gr(*x) * veh.delta_max])
        J = np.zeros((2, 2))
        for j in range(2):
            dx = np.zeros(2)
            dx[j] = 1e-7
            fj = np.array(
                [
                    av(*(x + dx)) + gv(*(x + dx)) * veh.delta_max,
                    ar(*(x + dx)) + gr(*(x + dx)) * veh.delta_max,
                ]
            )
            J[:, j] = (fj - fx) / 1e-7
        x = x - np.linalg.solve(J, fx)
    v_ss, r_ss = (float(y) for y in x)
    rows = []
    ref = rk4_in_r(lambda vv, rr: (f_v(vv, rr), f_r(vv, rr)), r_ss, v_ss, 64)
    for n in (1, 2, 4):
        d = rk4_in_r(lambda vv, rr: (f_v(vv, rr), f_r(vv, rr)), r_ss, v_ss, n)
        rows.append(f"| {n} | {math.degrees(d):.5f} | {math.degrees(d - ref):+.2e} |")
    return NOTES(
        "quadrature",
        u0=veh.u0,
        v_ss=v_ss,
        r_ss=math.degrees(r_ss),
        ref=math.degrees(ref),
        rows="\n".join(rows),
    )


# --- laws handed to the code generator -------------------------------------------------------

_STATE = (("u", 0.3, 2.5), ("v", -0.2, 0.2), ("r", -0.2, 0.2), ("delta", -0.45, 0.45))
_THETA = (("theta_h", 0.6, 1.5), ("theta_b", 0.6, 1.5))
_COEFF_DOMAIN = W.wl3_domain(*(x.name for x in COEFFS), spread=0.1)


def laws() -> list[Law]:
    """The generated laws of SYTOC (see each doc)."""
    return [
        Law(
            name="model_parts",
            args=(u, v, r, theta_h, theta_b) + COEFFS,
            outputs=model_parts(),
            equation="(3)",
            doc="""The controller's sway-yaw model at surge speed u: (a_v, a_r, g_v, g_r).

(vdot, rdot) = (a_v + g_v delta, a_r + g_r delta): the sway and yaw equations of (3) solved
for the accelerations (disturbance off), split into the rudder-free part (scaled by theta_h =
1/T_scale) and the rudder gain (scaled by theta_b = b_scale). SI units.""",
            domain=_STATE[:3] + _THETA + _COEFF_DOMAIN,
        ),
        Law(
            name="braking_rates",
            args=(u, v, r, dmax, theta_h, theta_b, a_pen) + COEFFS,
            outputs=braking_rates(),
            equation="(15)",
            doc="""The braking curve's rates (dpsi/dr, dv/dr) under full reverse rudder, r > 0.

The heading change D to r = 0 is the integral of dpsi/dr = r/rdot from r to 0, with the sway
dv/dr = vdot/rdot (u held); on the first-order model (4) it is the switching curve l_T (15).
rdot = a_r - g_r delta_max + a_pen (a_pen >= 0 weakens the braking), floored at
-1e-2 g_r delta_max.""",
            domain=(("u", 0.3, 2.5), ("v", -0.1, 0.1), ("r", 0.0, 0.12))
            + (("delta_max", 0.2, 0.5), *_THETA, ("a_pen", 0.0, 0.05))
            + _COEFF_DOMAIN,
        ),
        Law(
            name="eso_rates",
            args=(v_hat, r_hat, d_hat, r_meas, delta, a_v, a_r, g_v, g_r, omega_o),
            outputs=eso_rates(),
            equation="(22)",
            doc="""The ESO on the sway-yaw model: (v^', r^', d^').

v^' = a_v + g_v delta (the sway integrated by the model), r^' = a_r + g_r delta + d^ +
2 omega_o (r~ - r^), d^' = omega_o^2 (r~ - r^): the linear special case of MC-RESO (22) with the
model of (3); (a_v, a_r, g_v, g_r) at the estimates.""",
            domain=(("omega_o", 1.0, 50.0), ("g_v", -1.0, -0.01), ("g_r", 0.05, 2.0)),
        ),
        Law(
            name="terminal_rudder",
            args=(psi_e, r_hat, d_hat, a_r, g_r, omega_r),
            outputs=terminal_rudder(),
            equation="(23), (25)",
            doc="""The terminal law: rdot = omega_r (omega_r psi_e/4 - r^), critically damped.

delta = (omega_r (omega_r psi_e/4 - r^) - a_r - d^)/g_r: the yaw channel of (3) inverted with the
disturbance estimate compensated; on the first-order model the PD (25) with (23). Unclipped.""",
            domain=(("g_r", 0.05, 2.0), ("omega_r", 0.5, 10.0)),
        ),
        Law(
            name="aim_offset",
            args=(D, psi_e0, band, kappa, c_max),
            outputs=aim_offset(),
            equation="(35)",
            doc="""The band b = band psi_e0 (35), the aim c = clip(D - b, 0, min(kappa b, c_max)).

The braking is aimed at the overshoot c inside the band: only as much as the braking distance D
reaches beyond the band edge, at most kappa b and c_max.""",
            domain=(
                ("D", -0.05, 0.05),
                ("psi_e0", 0.01, 3.0),
                ("band", 0.01, 0.05),
                ("kappa", 0.1, 1.0),
                ("c_max", 1e-4, 0.01),
            ),
        ),
        Law(
            name="aim_confidence",
            args=(d_peak, g_r, dmax, m_0),
            outputs=aim_confidence(),
            equation="(35)",
            doc="""The share of c_max the aim keeps: max(0, 1 - d^_max/(m_0 g_r delta_max)).

d^_max is the largest |d^| of the manoeuvre, g_r delta_max the rudder's yaw acceleration of the
controller's model: on the exact model d^ stays near zero and the aim is kept; a model error the
observer sees (a wrong b~ or T~ predicts the braking wrong) shrinks the aim towards the target,
and from m_0 on the braking is aimed at the target itself.""",
            domain=(
                ("d_peak", 0.0, 0.1),
                ("g_r", 0.05, 2.0),
                ("delta_max", 0.2, 0.5),
                ("m_0", 0.01, 0.5),
            ),
        ),
        Law(
            name="reversal_margin",
            args=(e, D, b, c, eps),
            outputs=reversal_margin(),
            equation="(16)",
            doc="""e - max(D - c, (1 + eps) b): the rudder reverses when it is <= 0.

e is the heading error in the step's direction, D the braking distance, b the band, c the aim.
The reversal comes before the band entry ((1 + eps) b) when the braking distance fits inside.""",
            domain=(("eps", 0.0, 0.1),),
        ),
        Law(
            name="braking_fraction",
            args=(e, D, c),
            outputs=braking_fraction(),
            equation="(16)",
            doc="""The braking rudder over delta_max: clip(D/(e + c), 0, 1), and 1 past the aim.

D/(e + c) is the fraction of full braking that ends the braking at -c (exact on a double
integrator, where the braking distance is inversely proportional to the deceleration).""",
            domain=(("D", 0.0, 0.05), ("c", 0.0, 0.01), ("e", -0.01, 0.2)),
        ),
        Law(
            name="speed_rate",
            args=(k_rate, u, L),
            outputs=speed_rate(),
            equation="(6), (29)",
            doc="""A rate of the controller at surge speed u: k_rate u/l.

Model (3) is similar in the primed variables, so every bandwidth is a constant times u/l.""",
            domain=(("k_rate", 0.1, 50.0), ("u", 0.2, 3.0), ("L", 1.0, 5.0)),
        ),
        Law(
            name="sampled_rate",
            args=(omega_o, k_ts, ts),
            outputs=sampled_rate(),
            equation="(22)",
            doc="""A bandwidth omega of the controller capped at k_ts/Ts.

The forward-Euler ESO and the terminal loop stay well inside their discrete stability limit
(omega Ts < 2) at a coarse sample time; at Ts = 1 ms on the WL-3 the cap is far above them.""",
            domain=(("omega_o", 0.1, 50.0), ("k_ts", 0.05, 1.0), ("T_s", 1e-4, 0.1)),
        ),
    ]


def build() -> Section:
    return Section(
        module="sytoc",
        title="SYTOC: near-time-optimal control on the sway-yaw model (beyond the paper)",
        intro=NOTES("intro"),
        equations=[check_6(), check_15(), check_22(), check_25()],
        laws=laws(),
        extra_md=quadrature_md(),
        beyond_paper=True,
    )
