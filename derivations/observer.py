"""Reduced-order ESO (RESO) and model-compensation RESO (MC-RESO): Sec. III-A, eqs. (20)-(22).

fal (21) is checked for continuity and oddness. The observers' estimation-error dynamics are
derived against the plant (18) in fal's linear region |e| <= sigma, where fal is exactly linear
(gain sigma^(alpha-1)); their characteristic polynomials decide which error sign is stable.
"""

from __future__ import annotations

import math

import sympy as sp

from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section, is_zero
from sptoc.paper import paper

NOTES = Notes("observer")

e, r_hat, f_hat, r_tilde, delta, sign_e = sp.symbols(
    "e r_hat f_hat r_tilde delta sign_e", real=True
)
alpha, sigma = sp.symbols("alpha sigma", positive=True)
b, T = sp.symbols("b T", positive=True)
beta1, alpha1, sigma1, beta2, alpha2, sigma2 = sp.symbols(
    "beta1 alpha1 sigma1 beta2 alpha2 sigma2", positive=True
)
l1, l2 = sp.symbols("l1 l2", positive=True)
_REAL_GAINS = {l1: sp.Symbol("l1", real=True), l2: sp.Symbol("l2", real=True)}
s = sp.Symbol("s")

_NAMES = {
    r_hat: r"\hat r",
    f_hat: r"\hat f",
    r_tilde: r"\tilde r",
    b: r"\tilde b",
    T: r"\tilde T",
    sign_e: r"s_e",
}


def _tex(x) -> str:
    return sp.latex(x, symbol_names=_NAMES)


def fal(e_=e, alpha_=alpha, sigma_=sigma):
    """fal(e, alpha, sigma) of (21) as printed."""
    return sp.Piecewise(
        (sp.Abs(e_) ** alpha_ * sp.sign(e_), sp.Abs(e_) > sigma_),
        (e_ / sigma_ ** (1 - alpha_), True),
    )


def rates(err, model_rate):
    """(d r_hat/dt, d f_hat/dt) of (20)/(22) for the observer error ``err``; ``model_rate`` is
    the known part added to d r_hat/dt (0 for RESO (20), -r_hat/T for MC-RESO (22))."""
    return (
        f_hat - beta1 * fal(err, alpha1, sigma1) + model_rate + b * delta,
        -beta2 * fal(err, alpha2, sigma2),
    )


def reso_rates():
    """(20): RESO with e = r_hat - r_tilde."""
    return rates(r_hat - r_tilde, 0)


def mc_reso_rates(sign=sign_e):
    """(22): MC-RESO with e = sign (r_hat - r_tilde) (printed: sign = -1) and f0 = -r_hat/T."""
    return rates(sign * (r_hat - r_tilde), -r_hat / T)


def error_dynamics(err_sign, model_rate, plant_known):
    """Characteristic polynomial and matrix of the linearised estimation error (e_r, e_f).

    Plant (18): r' = plant_known(r) + f + b delta with f the part the observer estimates
    (constant for the poles). The measurement is r_tilde = r; e_r = r_hat - r, e_f = f_hat - f.
    In |e| <= sigma, fal(e) = e sigma^(alpha-1) exactly: gains l1, l2.
    """
    r_, f_, er, ef = sp.symbols("r_ f_ e_r e_f", real=True)
    lin = {sigma1 ** (alpha1 - 1): l1 / beta1, sigma2 ** (alpha2 - 1): l2 / beta2}
    dr_hat, df_hat = (
        sp.piecewise_fold(x).args[-1][0] for x in rates(err_sign * (r_hat - r_tilde), model_rate)
    )  # the linear branch |e| <= sigma
    at = {r_hat: r_ + er, f_hat: f_ + ef, r_tilde: r_}
    der = sp.expand((dr_hat.subs(at) - (plant_known(r_) + f_ + b * delta)).subs(lin))
    def_ = sp.expand(df_hat.subs(at).subs(lin))
    A = sp.Matrix([[der.coeff(er), der.coeff(ef)], [def_.coeff(er), def_.coeff(ef)]])
    # the error dynamics are linear and autonomous: no r, f or delta left (separation)
    assert is_zero(sp.Matrix([der, def_]) - A * sp.Matrix([er, ef]))
    return sp.Poly((s * sp.eye(2) - A).det(), s), A


def reso_error():
    """(20) against the plant r' = f + b delta."""
    return error_dynamics(1, 0, lambda r_: 0)


def mc_reso_error(err_sign):
    """(22) against the plant (18), r' = -r/T + f1 + b delta (f0 = -r/T of Remark 2)."""
    return error_dynamics(err_sign, -r_hat / T, lambda r_: -r_ / T)


def hurwitz2(poly, gains_real=False) -> sp.Expr:
    """Routh-Hurwitz for a monic quadratic s^2 + a1 s + a0: a1 > 0 and a0 > 0. With
    ``gains_real`` the gains l1, l2 are taken of any sign (the condition is then shown, not
    evaluated to True)."""
    _, a1, a0 = (sp.expand(c.subs(_REAL_GAINS) if gains_real else c) for c in poly.all_coeffs())
    return sp.And(a1 > 0, a0 > 0)


def _poly_tex(poly) -> str:
    _, a1, a0 = (sp.expand(c) for c in poly.all_coeffs())
    return f"s^2 + \\left({_tex(a1)}\\right)s + \\left({_tex(a0)}\\right) = 0"


# --- checks: one Equation record per printed form ------------------------------------------


def check_21() -> Equation:
    """(21): both branches meet at |e| = sigma, and each branch is odd."""
    (power, _), (linear, _) = fal().args
    at_edge = [sp.powsimp(x.subs(e, k * sigma)) for x in (power, linear) for k in (1, -1)]
    continuous = is_zero(at_edge[0] - at_edge[2]) and is_zero(at_edge[1] - at_edge[3])
    odd = all(is_zero(x.subs(e, -e) + x) for x in (power, linear))
    return Equation(
        "21",
        "fal: power function with a linear region",
        printed=_tex(sp.Eq(sp.Function("fal")(e, alpha, sigma), fal())),
        derived=(
            r"\text{both branches at } e = \pm\sigma:\ \pm\sigma^\alpha,\quad "
            r"\mathrm{fal}(-e) = -\mathrm{fal}(e)"
        ),
        verdict="confirmed" if continuous and odd else "erratum",
        note=NOTES("21"),
    )


def check_20() -> Equation:
    poly, A = reso_error()
    return Equation(
        "20",
        "RESO: linearised estimation-error dynamics and stability",
        printed=r"e = \hat r - \tilde r,\ \dot{\hat r} = \hat f - \beta_1\mathrm{fal}(e,\alpha_1,"
        r"\sigma_1) + \tilde b\,\mathrm{sat}(u_s),\ \dot{\hat f} = -\beta_2\mathrm{fal}(e,"
        r"\alpha_2,\sigma_2)",
        derived=_poly_tex(poly) + r",\quad \text{stable} \iff " + _tex(hurwitz2(poly, True)),
        verdict="confirmed" if hurwitz2(poly) == sp.true else "erratum",
        note=NOTES("20", A=_tex(A)),
    )


def check_22() -> Equation:
    """(22): the printed error sign gives a positive real pole for every beta2 > 0; the sign
    of (20) is stable."""
    poly_printed, A_printed = mc_reso_error(-1)
    poly_fixed, A_fixed = mc_reso_error(1)
    a0 = poly_printed.all_coeffs()[2]
    unstable = a0.is_negative  # a0 = -l2 < 0 for every l2 > 0: a real root in s > 0
    return Equation(
        "22",
        "MC-RESO: error sign and stability",
        printed=r"e = \tilde r - \hat r,\ \dot{\hat r} = \hat f - \beta_1\mathrm{fal}(e,\alpha_1,"
        r"\sigma_1) - \frac{1}{\tilde T}\hat r + \tilde b\delta,\ \dot{\hat f} = "
        r"-\beta_2\mathrm{fal}(e,\alpha_2,\sigma_2)",
        derived=_poly_tex(poly_printed) + r"\ \text{(as printed: unstable)}",
        verdict="erratum" if unstable and hurwitz2(poly_fixed) == sp.true else "confirmed",
        corrected=(
            r"e = \hat r - \tilde r:\quad "
            + _poly_tex(poly_fixed)
            + r",\ \text{stable} \iff "
            + _tex(hurwitz2(poly_fixed, gains_real=True))
        ),
        note=NOTES(
            "22",
            A_printed=_tex(A_printed),
            a0_printed=_tex(a0),
            hurwitz_printed=_tex(hurwitz2(poly_printed, gains_real=True)),
            A_stable=_tex(A_fixed),
        ),
    )


# --- the equivalent linear observer of the paper's gains --------------------------------------


def _first_time(f, level, t_hi=100.0):
    """First t in [0, t_hi] with f(t) = level, f increasing from below (bisection)."""
    lo, hi = 0.0, t_hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < level else (lo, mid)
    return 0.5 * (lo + hi)


def table6_md() -> str:
    """Equivalent linear observer of the Table 6 gains, and what it says about 'about 3 s'."""
    P = paper()
    g, T0, b0 = P.table6, P.nomoto38.T0, P.nomoto38.b0  # T~ = T0, b~ = b0 (Sec. IV)
    dist_deg = abs(P.cases.dist_deg)  # tau_rd = b~ (-5 deg) (Sec. IV-B)
    lv = {
        l1: g.beta01 * g.sigma1 ** (g.alpha1 - 1),
        l2: g.beta02 * g.sigma2 ** (g.alpha2 - 1),
        T: T0,
    }

    def poles(poly):
        return sorted(
            (complex(x) for x in sp.Poly(poly.as_expr().subs(lv), s).nroots()), key=lambda z: z.real
        )

    roots, roots_p = poles(mc_reso_error(1)[0]), poles(mc_reso_error(-1)[0])
    p2, p1 = (-x.real for x in roots)  # fast, slow
    a1 = float(lv[l1] + 1 / T0)

    def step(t):  # f_hat / f1 for a step in f1: l2 / (s^2 + a1 s + l2), real poles
        return 1 - (p2 * math.exp(-p1 * t) - p1 * math.exp(-p2 * t)) / (p2 - p1)

    t_peak = math.log(p2 / p1) / (p2 - p1)  # peak of e_r = -D (e^{-p1 t} - e^{-p2 t})/(p2 - p1)
    er_per_d = (math.exp(-p1 * t_peak) - math.exp(-p2 * t_peak)) / (p2 - p1)
    return NOTES(
        "table6",
        beta1=g.beta01,
        alpha1=g.alpha1,
        sigma1=g.sigma1,
        beta2=g.beta02,
        alpha2=g.alpha2,
        sigma2=g.sigma2,
        T0=T0,
        l1=lv[l1],
        l2=lv[l2],
        pole_s1=roots[0].real,
        pole_s2=roots[1].real,
        pole_p1=roots_p[0].real,
        pole_p2=roots_p[1].real,
        w_o=math.sqrt(lv[l2]),
        zeta_o=a1 / (2 * math.sqrt(lv[l2])),
        p_slow=p1,
        tau_slow=1 / p1,
        **{f"t{k}": _first_time(step, k / 100) for k in (50, 80, 90, 95)},
        dist_deg=dist_deg,
        peak_rad=er_per_d * b0 * math.radians(dist_deg),
        peak_deg=er_per_d * b0 * dist_deg,
    )


# --- laws handed to the code generator -------------------------------------------------------

_OBS_DOMAIN = (
    ("r_hat", -0.5, 0.5),
    ("f_hat", -0.5, 0.5),
    ("r_tilde", -0.5, 0.5),
    ("delta", -0.5, 0.5),
    ("b", 0.05, 1.0),
    ("beta1", 0.5, 10.0),
    ("alpha1", 0.1, 1.0),
    ("sigma1", 0.01, 0.3),
    ("beta2", 0.5, 10.0),
    ("alpha2", 0.1, 1.0),
    ("sigma2", 0.01, 0.3),
)


def laws() -> list[Law]:
    gains = (beta1, alpha1, sigma1, beta2, alpha2, sigma2)
    return [
        Law(
            "fal",
            (e, alpha, sigma),
            fal(),
            "(21)",
            "fal(e, alpha, sigma) of (21): |e|^alpha sgn(e) for |e| > sigma, e/sigma^(1-alpha) "
            "otherwise (continuous and odd).",
            domain=(("e", -0.5, 0.5), ("alpha", 0.1, 1.0), ("sigma", 0.01, 0.3)),
        ),
        Law(
            "reso_rates",
            (r_hat, f_hat, r_tilde, delta, b, *gains),
            reso_rates(),
            "(20)",
            "RESO (20): (d r_hat/dt, d f_hat/dt) with e = r_hat - r_tilde: r_hat' = f_hat - beta1 "
            "fal(e, alpha1, sigma1) + b delta, f_hat' = -beta2 fal(e, alpha2, sigma2); delta = "
            "sat(u_s) is the applied rudder.",
            domain=_OBS_DOMAIN,
        ),
        Law(
            "mc_reso_rates",
            (r_hat, f_hat, r_tilde, delta, b, T, *gains, sign_e),
            mc_reso_rates(),
            "(22)",
            "MC-RESO (22): (d r_hat/dt, d f_hat/dt) with e = sign_e (r_hat - r_tilde): r_hat' = "
            "f_hat - beta1 fal(e, alpha1, sigma1) - r_hat/T + b delta, f_hat' = -beta2 fal(e, "
            "alpha2, sigma2). sign_e = +1 is the stable error of (20); sign_e = -1 is the print "
            "of (22), e = r_tilde - r_hat, which is unstable (erratum).",
            domain=_OBS_DOMAIN + (("T", 0.2, 2.0), ("sign_e", -1.0, 1.0)),
        ),
    ]


def build() -> Section:
    return Section(
        module="observer",
        title="Reduced-order extended state observers RESO and MC-RESO (Sec. III-A)",
        intro=NOTES("intro"),
        equations=[check_21(), check_20(), check_22()],
        laws=laws(),
        extra_md=table6_md(),
    )
