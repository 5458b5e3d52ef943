"""Reduced-order ESO (RESO) and model-compensation RESO (MC-RESO): Sec. III-A, eqs. (20)-(22).

fal (21) is checked for continuity and oddness. The observers' estimation-error dynamics are
derived against the plant (18) in fal's linear region |e| <= sigma, where fal is exactly linear
(gain sigma^(alpha-1)); their characteristic polynomials decide which error sign is stable.
"""

from __future__ import annotations

import math

import sympy as sp
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Section, is_zero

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

#: Table 6 observer parameters (beta01, beta02 read as beta1, beta2 at u0) and T~ = T0 (Sec. IV).
TABLE6 = {"beta1": 6.0, "alpha1": 0.5, "sigma1": 0.05, "beta2": 1.5, "alpha2": 0.25, "sigma2": 0.05}
T0, B0, DIST_DEG = 0.695, 0.28, 5.0  # T~ = T0, b~ = b0, tau_rd = b~ (-5 deg) (Sec. IV-B)


def _tex(x) -> str:
    return sp.latex(x, symbol_names=_NAMES)


def fal_of(e_, alpha_, sigma_):
    """fal(e, alpha, sigma) of (21) as printed."""
    return sp.Piecewise(
        (sp.Abs(e_) ** alpha_ * sp.sign(e_), sp.Abs(e_) > sigma_),
        (e_ / sigma_ ** (1 - alpha_), True),
    )


def _rates(err, model_rate):
    """(d r_hat/dt, d f_hat/dt) of (20)/(22) for the observer error ``err``; ``model_rate`` is
    the known part added to d r_hat/dt (0 for RESO (20), -r_hat/T for MC-RESO (22))."""
    return (
        f_hat - beta1 * fal_of(err, alpha1, sigma1) + model_rate + b * delta,
        -beta2 * fal_of(err, alpha2, sigma2),
    )


def _error_charpoly(err_sign, model_rate, plant_known):
    """Characteristic polynomial of the linearised estimation error (e_r, e_f).

    Plant (18): r' = plant_known(r) + f + b delta with f the part the observer estimates
    (constant for the poles). The measurement is r_tilde = r; e_r = r_hat - r, e_f = f_hat - f.
    In |e| <= sigma, fal(e) = e sigma^(alpha-1) exactly: gains l1, l2.
    """
    r_, f_, er, ef = sp.symbols("r_ f_ e_r e_f", real=True)
    lin = {sigma1 ** (alpha1 - 1): l1 / beta1, sigma2 ** (alpha2 - 1): l2 / beta2}
    dr_hat, df_hat = (
        sp.piecewise_fold(x).args[-1][0] for x in _rates(err_sign * (r_hat - r_tilde), model_rate)
    )  # the linear branch |e| <= sigma
    at = {r_hat: r_ + er, f_hat: f_ + ef, r_tilde: r_}
    der = sp.expand((dr_hat.subs(at) - (plant_known(r_) + f_ + b * delta)).subs(lin))
    def_ = sp.expand(df_hat.subs(at).subs(lin))
    A = sp.Matrix([[der.coeff(er), der.coeff(ef)], [def_.coeff(er), def_.coeff(ef)]])
    # the error dynamics are linear and autonomous: no r, f or delta left (separation)
    assert is_zero(sp.Matrix([der, def_]) - A * sp.Matrix([er, ef]))
    return sp.Poly((s * sp.eye(2) - A).det(), s), A


def _hurwitz2(poly, gains_real=False) -> sp.Expr:
    """Routh-Hurwitz for a monic quadratic s^2 + a1 s + a0: a1 > 0 and a0 > 0. With
    ``gains_real`` the gains l1, l2 are taken of any sign (the condition is then shown, not
    evaluated to True)."""
    _, a1, a0 = (sp.expand(c.subs(_REAL_GAINS) if gains_real else c) for c in poly.all_coeffs())
    return sp.And(a1 > 0, a0 > 0)


def _poly_tex(poly) -> str:
    _, a1, a0 = (sp.expand(c) for c in poly.all_coeffs())
    return f"s^2 + \\left({_tex(a1)}\\right)s + \\left({_tex(a0)}\\right) = 0"


def build() -> Section:
    eqs: list[Equation] = []
    fal = fal_of(e, alpha, sigma)

    # --- (21) fal: continuity at |e| = sigma and oddness -----------------------------------------
    (power, _), (linear, _) = fal.args
    at_edge = [sp.powsimp(x.subs(e, k * sigma)) for x in (power, linear) for k in (1, -1)]
    continuous = is_zero(at_edge[0] - at_edge[2]) and is_zero(at_edge[1] - at_edge[3])
    odd = all(is_zero(x.subs(e, -e) + x) for x in (power, linear))
    eqs.append(
        Equation(
            "21",
            "fal: power function with a linear region",
            printed=_tex(sp.Eq(sp.Function("fal")(e, alpha, sigma), fal)),
            derived=(
                r"\text{both branches at } e = \pm\sigma:\ \pm\sigma^\alpha,\quad "
                r"\mathrm{fal}(-e) = -\mathrm{fal}(e)"
            ),
            verdict="confirmed" if continuous and odd else "erratum",
            note="At $|e| = \\sigma$ both branches equal $\\sigma^\\alpha\\,\\mathrm{sgn}(e)$, so fal "
            "is continuous; each branch is odd and the condition depends on $|e|$ only, so fal "
            "is odd. In $|e| \\le \\sigma$ fal is exactly linear with slope "
            "$\\sigma^{\\alpha - 1}$ (not an approximation): the observers below are linear "
            "there, with equivalent gains $l_i = \\beta_i\\sigma_i^{\\alpha_i - 1}$.",
        )
    )

    # --- (20) RESO: error dynamics ---------------------------------------------------------------
    poly20, A20 = _error_charpoly(1, 0, lambda r_: 0)
    stable20 = _hurwitz2(poly20)
    eqs.append(
        Equation(
            "20",
            "RESO: linearised estimation-error dynamics and stability",
            printed=r"e = \hat r - \tilde r,\ \dot{\hat r} = \hat f - \beta_1\mathrm{fal}(e,\alpha_1,"
            r"\sigma_1) + \tilde b\,\mathrm{sat}(u_s),\ \dot{\hat f} = -\beta_2\mathrm{fal}(e,"
            r"\alpha_2,\sigma_2)",
            derived=_poly_tex(poly20)
            + r",\quad \text{stable} \iff "
            + _tex(_hurwitz2(poly20, gains_real=True)),
            verdict="confirmed" if stable20 == sp.true else "erratum",
            note="Against the plant $\\dot r = f + \\tilde b\\delta$ ($f$ the total disturbance, "
            "$\\tilde r = r$), the errors $e_r = \\hat r - r$, $e_f = \\hat f - f$ obey "
            f"$\\dot{{\\mathbf e}} = {_tex(A20)}\\,\\mathbf e - (0, \\dot f)^T$, independent of "
            "the control (separation). The Hurwitz conditions $l_1 > 0$, $l_2 > 0$ hold for all "
            "positive $\\beta_i$: the printed sign convention of (20) is stable.",
        )
    )

    # --- (22) MC-RESO: both sign conventions -----------------------------------------------------
    def plant(r_):
        return -r_ / T  # f0 = -r/T~ of Remark 2, the known part (18)

    poly_printed, A_printed = _error_charpoly(-1, -r_hat / T, plant)
    poly_fixed, A_fixed = _error_charpoly(1, -r_hat / T, plant)
    a_p = poly_printed.all_coeffs()
    unstable = a_p[2].is_negative  # a0 = -l2 < 0 for every l2 > 0: a real root in s > 0
    cond_printed = _hurwitz2(poly_printed, gains_real=True)
    stable_fixed = _hurwitz2(poly_fixed)
    eqs.append(
        Equation(
            "22",
            "MC-RESO: error sign and stability",
            printed=r"e = \tilde r - \hat r,\ \dot{\hat r} = \hat f - \beta_1\mathrm{fal}(e,\alpha_1,"
            r"\sigma_1) - \frac{1}{\tilde T}\hat r + \tilde b\delta,\ \dot{\hat f} = "
            r"-\beta_2\mathrm{fal}(e,\alpha_2,\sigma_2)",
            derived=_poly_tex(poly_printed) + r"\ \text{(as printed: unstable)}",
            verdict="erratum" if unstable and stable_fixed == sp.true else "confirmed",
            corrected=(
                r"e = \hat r - \tilde r:\quad "
                + _poly_tex(poly_fixed)
                + r",\ \text{stable} \iff "
                + _tex(_hurwitz2(poly_fixed, gains_real=True))
            ),
            note="With the plant $\\dot r = -r/\\tilde T + f_1 + \\tilde b\\delta$ of (18) and "
            "$e_f = \\hat f - f_1$, the printed error $e = \\tilde r - \\hat r$ (the opposite of "
            "(20), with the same $-\\beta_i\\,\\mathrm{fal}(e)$ terms) gives "
            f"$A = {_tex(A_printed)}$: the correction becomes positive feedback, the constant "
            f"coefficient is ${_tex(a_p[2])} < 0$ for every $\\beta_2 > 0$, so the polynomial has "
            "a real root in $s > 0$ (Routh-Hurwitz would need "
            f"${_tex(cond_printed)}$, i.e. a negative $\\beta_2$). With the error of (20), "
            f"$e = \\hat r - \\tilde r$: $A = {_tex(A_fixed)}$, stable for all positive gains "
            "(and even for $-1/\\tilde T < l_1$). The runtime uses the stable sign "
            '(`Readings.reso_error_sign = "stable"`), reading the printed sign as a typo.',
        )
    )

    laws = [
        Law(
            "fal",
            (e, alpha, sigma),
            fal,
            "(21)",
            "fal(e, alpha, sigma) of (21): |e|^alpha sgn(e) for |e| > sigma, e/sigma^(1-alpha) "
            "otherwise (continuous and odd).",
            domain=(("e", -0.5, 0.5), ("alpha", 0.1, 1.0), ("sigma", 0.01, 0.3)),
        ),
        Law(
            "reso_rates",
            (r_hat, f_hat, r_tilde, delta, b, beta1, alpha1, sigma1, beta2, alpha2, sigma2),
            _rates(r_hat - r_tilde, 0),
            "(20)",
            "RESO (20): (d r_hat/dt, d f_hat/dt) with e = r_hat - r_tilde: r_hat' = f_hat - beta1 "
            "fal(e, alpha1, sigma1) + b delta, f_hat' = -beta2 fal(e, alpha2, sigma2); delta = "
            "sat(u_s) is the applied rudder.",
            domain=_OBS_DOMAIN,
        ),
        Law(
            "mc_reso_rates",
            (
                r_hat,
                f_hat,
                r_tilde,
                delta,
                b,
                T,
                beta1,
                alpha1,
                sigma1,
                beta2,
                alpha2,
                sigma2,
                sign_e,
            ),
            _rates(sign_e * (r_hat - r_tilde), -r_hat / T),
            "(22)",
            "MC-RESO (22): (d r_hat/dt, d f_hat/dt) with e = sign_e (r_hat - r_tilde): r_hat' = "
            "f_hat - beta1 fal(e, alpha1, sigma1) - r_hat/T + b delta, f_hat' = -beta2 fal(e, "
            "alpha2, sigma2). sign_e = +1 is the stable error of (20); sign_e = -1 is the print "
            "of (22), e = r_tilde - r_hat, which is unstable (erratum).",
            domain=_OBS_DOMAIN + (("T", 0.2, 2.0), ("sign_e", -1.0, 1.0)),
        ),
    ]
    return Section(
        module="observer",
        title="Reduced-order extended state observers RESO and MC-RESO (Sec. III-A)",
        intro=_INTRO,
        equations=eqs,
        laws=laws,
        extra_md=_table6_md(poly_fixed, poly_printed),
    )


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


def _first_time(f, level, t_hi=100.0):
    """First t in [0, t_hi] with f(t) = level, f increasing from below (bisection)."""
    lo, hi = 0.0, t_hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < level else (lo, mid)
    return 0.5 * (lo + hi)


def _table6_md(poly_fixed, poly_printed) -> str:
    """Equivalent linear observer of the Table 6 gains, and what it says about 'about 3 s'."""
    g = TABLE6
    lv = {
        l1: g["beta1"] * g["sigma1"] ** (g["alpha1"] - 1),
        l2: g["beta2"] * g["sigma2"] ** (g["alpha2"] - 1),
        T: T0,
    }

    def poles(poly):
        return sorted(
            (complex(x) for x in sp.Poly(poly.as_expr().subs(lv), s).nroots()), key=lambda z: z.real
        )

    roots, roots_p = poles(poly_fixed), poles(poly_printed)
    p2, p1 = (-x.real for x in roots)  # fast, slow
    a1 = float(lv[l1] + 1 / T0)
    wn, zeta = math.sqrt(lv[l2]), a1 / (2 * math.sqrt(lv[l2]))

    def step(t):  # f_hat / f1 for a step in f1: l2 / (s^2 + a1 s + l2), real poles
        return 1 - (p2 * math.exp(-p1 * t) - p1 * math.exp(-p2 * t)) / (p2 - p1)

    times = {k: _first_time(step, k / 100) for k in (50, 80, 90, 95)}
    t_peak = math.log(p2 / p1) / (p2 - p1)  # peak of e_r = -D (e^{-p1 t} - e^{-p2 t})/(p2 - p1)
    er_per_d = (math.exp(-p1 * t_peak) - math.exp(-p2 * t_peak)) / (p2 - p1)
    dist = {"rad": B0 * math.radians(DIST_DEG), "deg": B0 * DIST_DEG}
    peak = {u: er_per_d * d for u, d in dist.items()}
    return "\n".join(
        [
            "#### Equivalent linear MC-RESO of the Table 6 gains",
            "",
            f"$\\beta_1 = {g['beta1']}$, $\\alpha_1 = {g['alpha1']}$, $\\sigma_1 = {g['sigma1']}$, "
            f"$\\beta_2 = {g['beta2']}$, $\\alpha_2 = {g['alpha2']}$, $\\sigma_2 = {g['sigma2']}$, "
            f"$\\tilde T = {T0}$ s: $l_1 = \\beta_1\\sigma_1^{{\\alpha_1-1}} = {lv[l1]:.3f}$ 1/s, "
            f"$l_2 = \\beta_2\\sigma_2^{{\\alpha_2-1}} = {lv[l2]:.3f}$ 1/s$^2$ (the same numbers "
            "in rad or deg: only the width $\\sigma$ of the linear region changes with the unit).",
            "",
            "| quantity | value |",
            "|---|---|",
            f"| poles, stable sign $e = \\hat r - \\tilde r$ (1/s) | {roots[0].real:.3f}, "
            f"{roots[1].real:.3f} |",
            f"| poles, printed sign of (22) (1/s) | {roots_p[0].real:.3f}, {roots_p[1].real:.3f} |",
            f"| $\\omega_o = \\sqrt{{l_2}}$, $\\zeta_o = (l_1 + 1/\\tilde T)/(2\\sqrt{{l_2}})$ | "
            f"{wn:.3f} rad/s, {zeta:.3f} (overdamped) |",
            f"| slow time constant $1/{p1:.3f}$ | {1 / p1:.3f} s |",
            "| $\\hat f$ reaches 50 / 80 / 90 / 95 % of a step in $f_1$ | "
            + " / ".join(f"{times[k]:.2f}" for k in (50, 80, 90, 95))
            + " s |",
            f"| peak $|e_r|$ for the step $\\tau_{{rd}} = \\tilde b\\cdot 5^\\circ$, rad units | "
            f"{peak['rad']:.2e} rad/s ($\\sigma_1 = 0.05$) |",
            f"| the same in deg units | {peak['deg']:.4f} deg/s ($\\sigma_1 = 0.05$) |",
            "",
            "$\\hat f/f_1 = l_2/(s^2 + (l_1 + 1/\\tilde T)s + l_2)$ for a disturbance step: the slow "
            "pole dominates, and the estimate reaches 80 % after about 3.2 s and 90 % after about "
            '4.5 s, consistent with the paper\'s "about 3 s for a decent estimation" (Sec. IV-B). '
            "The estimation error stays inside the linear region of fal for that disturbance in "
            "either unit reading (in degrees only just), so this linear analysis applies and the "
            "3 s does not discriminate between the unit readings.",
        ]
    )


_INTRO = r"""
The heading model (18) is $\dot\psi = r$, $\dot r = f_0(r) + f_1 + \tilde b\delta$ with the
known part $f_0 = -r/\tilde T$ (Remark 2) and the total disturbance $f_1$. RESO (20) estimates
$r$ and the whole $f = f_0 + f_1$; MC-RESO (22) adds $f_0(\hat r)$ to the $\hat r$ equation and
estimates only $f_1$. Both use fal (21), which is exactly linear, slope $\sigma^{\alpha-1}$, in
$|e| \le \sigma$; there each observer is a linear observer with gains
$l_i = \beta_i\sigma_i^{\alpha_i - 1}$, and with $\tilde r = r$ the errors
$e_r = \hat r - r$, $e_f = \hat f - f$ obey a linear system that does not depend on the control.
"""
