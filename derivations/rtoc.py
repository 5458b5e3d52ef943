"""TOC with an unsaturated region (RTOC): Sec. III-B, eqs. (30)-(33).

f_s (31) is related to f_T of (17) (derived in :mod:`sptoc.derivations.toc`) through b = K/T; the
regions (32) are where the sat of (30) saturates; the law (30) is continuous except at r = 0,
where the offset y_s of (31) jumps.
"""

from __future__ import annotations

import math

import sympy as sp
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Section, is_zero
from sptoc.derivations.toc import f_T_of, to_log1p

r, psi_e, x = sp.symbols("r psi_e x", real=True)
b, T, dmax, gamma = sp.symbols("b T delta_max gamma", positive=True)
p, sig = sp.symbols("p sigma", positive=True)
y_s = dmax / gamma

_NAMES = {dmax: r"\delta_{\max}", b: r"\tilde b", T: r"\tilde T"}

#: Table 7: gamma = 20; Sec. IV: delta_max = 24 deg.
GAMMA_TABLE7, DMAX_DEG = 20.0, 24.0


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def sat(v):
    """sat(v) = clip(v, -1, 1), the unit saturation of (30)."""
    return sp.Min(1, sp.Max(-1, v))


def f_s_of(r_, b_, T_, dmax_, gamma_):
    """f_s of (31) as printed, y_s = delta_max/gamma."""
    return (
        sp.sign(r_)
        * (T_**2 * b_ * dmax_ * sp.log(1 + sp.Abs(r_) / (T_ * b_ * dmax_)) - dmax_ / gamma_)
        - T_ * r_
    )


def build() -> Section:
    eqs: list[Equation] = []
    fs = f_s_of(r, b, T, dmax, gamma)

    # --- (31): f_s = f_T - sgn(r) y_s with K = b T -----------------------------------------------
    fT_b = f_T_of(r, b * T, T, dmax)  # b = K/T  =>  K = b T, K T = b T^2
    relation = fT_b - sp.sign(r) * y_s
    eqs.append(
        Equation(
            "31",
            "RTOC switching function f_s and its relation to f_T",
            printed=_tex(sp.Eq(sp.Function("f_s")(r), fs)) + r",\quad y_s = \delta_{\max}/\gamma",
            derived=_tex(sp.Eq(sp.Function("f_s")(r), sp.Function("f_T")(r) - sp.sign(r) * y_s)),
            verdict="confirmed" if is_zero(fs - relation) else "erratum",
            note="With $b = K/T$ ($\\tilde T^2\\tilde b = \\tilde K\\tilde T$, $\\tilde T\\tilde b = "
            "\\tilde K$), (31) is exactly $f_T$ of (17) shifted by $-\\mathrm{sgn}(r)y_s$: the "
            "curve $f_s(r) + \\psi_e = 0$ is $l_T$ moved by $y_s$ in heading error away from the "
            "$r$ axis ($\\psi_e = l_T(r) + \\mathrm{sgn}(r)y_s$), so braking starts earlier.",
        )
    )

    # --- (32): the regions -----------------------------------------------------------------------
    law = dmax * sat(x)
    ok32 = law.subs(x, 1 + p) == dmax and law.subs(x, -1 - p) == -dmax
    arg = gamma * (fs + psi_e)
    eqs.append(
        Equation(
            "32",
            "operating regions S+, S-, U",
            printed=r"S^\mp = \{\gamma(f_s(r) + \psi_e) \lessgtr \mp 1\},\quad "
            r"U = \{|\gamma(f_s(r) + \psi_e)| \le 1\}",
            derived=r"\delta_{\max}\,\mathrm{sat}(x) = \pm\delta_{\max}\ \text{for}\ \pm x > 1,"
            r"\quad \delta_{\max}x\ \text{for}\ |x| \le 1,\quad x = " + _tex(arg),
            verdict="confirmed" if ok32 else "erratum",
            note="$S^\\pm$ are exactly the sets where (30) saturates at $\\pm\\delta_{\\max}$ "
            "(checked on $x = \\pm(1 + p)$, $p > 0$), and $U$ the slab where it is linear in "
            "$x$.",
        )
    )

    # --- (30): continuity, the jump at r = 0, the slab -------------------------------------------
    lim_plus = sp.limit(arg.subs(r, p), p, 0, "+")
    lim_minus = sp.limit(arg.subs(r, -p), p, 0, "+")
    jump = sp.simplify(lim_plus - lim_minus)
    # for r != 0 each branch is a composition of continuous functions of r (sign constant)
    branches_continuous = all(
        not (arg.subs(r, s * p)).has(sp.sign, sp.Abs, sp.Piecewise) for s in (1, -1)
    )
    # slab edges for r > 0: gamma (sigma - y_s) = +-1 with sigma = psi_e + f_T(r)
    edges = sorted(sp.solve(sp.Eq(sp.Abs(gamma * (sig - y_s)), 1), sig), key=sp.default_sort_key)
    rad, deg = math.radians(DMAX_DEG), DMAX_DEG
    eqs.append(
        Equation(
            "30",
            "RTOC law delta = delta_max sat[gamma (f_s(r) + psi_e)]: continuity",
            printed=r"\delta = \delta_{\max}\,\mathrm{sat}[\gamma(f_s(r) + \psi_e)],\quad "
            r"y_s = \delta_{\max}/\gamma",
            derived=(
                r"\lim_{r\to0^+}\gamma(f_s + \psi_e) - \lim_{r\to0^-}\gamma(f_s + \psi_e) = "
                + _tex(jump)
            ),
            verdict="ambiguous" if jump == -2 * dmax and branches_continuous else "erratum",
            note="Continuous for $r \\ne 0$ (on each half-plane $\\mathrm{sgn}(r)$ is constant and "
            "the argument is a composition of continuous functions), but at $r = 0$ the offset "
            "$-\\mathrm{sgn}(r)y_s$ jumps: the argument of sat jumps by $-2\\gamma y_s = "
            "-2\\delta_{\\max}$ when $r$ crosses 0 upwards, so the law is discontinuous across "
            "the whole $\\psi_e$ axis. This is why the RTOC alone would chatter near rest and "
            "the PD region and the fuzzy blend (35)-(37) are needed near the origin. "
            "**Reading chosen: (30)-(31) implemented as printed**, with $y_s = "
            "\\delta_{\\max}/\\gamma$ and $\\delta_{\\max}$ expressed in the controller unit "
            "(`Readings.controller_units`). The print is ambiguous because $\\gamma y_s = "
            "\\delta_{\\max}$ compares an angle with the dimensionless limit 1 of sat: for "
            "$r > 0$ the slab $U$ is $\\sigma = \\psi_e + f_T(r) \\in$ "
            f"$[{_tex(edges[0])}, {_tex(edges[1])}]$, whose inner edge lies on the "
            "time-optimal curve ($\\sigma = 0$) only if $\\gamma y_s = 1$ (i.e. $y_s = "
            "1/\\gamma$, or a sat limited at $\\delta_{\\max}$ instead of "
            "$\\delta_{\\max}\\,\\mathrm{sat}_1$). "
            f"With $\\gamma = 20$ (Table 7) and $\\delta_{{\\max}} = {rad:.4f}$ rad the slab is "
            f"$\\sigma \\in [{(rad - 1) / GAMMA_TABLE7:.4f}, {(rad + 1) / GAMMA_TABLE7:.4f}]$ rad "
            "and straddles $l_T$; with $\\delta_{\\max} = 24$ deg it is $\\sigma \\in "
            f"[{(deg - 1) / GAMMA_TABLE7:.2f}, {(deg + 1) / GAMMA_TABLE7:.2f}]$ deg, entirely "
            "before $l_T$. The controller unit also changes the slab width $2/\\gamma$ by a "
            "factor $180/\\pi \\approx 57$ (0.1 rad = 5.7 deg against 0.1 deg).",
        )
    )

    # --- (33): robust RTOC -----------------------------------------------------------------------
    eqs.append(
        Equation(
            "33",
            "robust RTOC with the MC-RESO estimates",
            printed=r"u_{RT} = \delta_{\max}\,\mathrm{sat}[\gamma(f_s(\hat r) + \psi_e)],\quad "
            r"\delta = \mathrm{sat}(u_{RT} - \hat f/\tilde b)",
            derived=r"\delta = \mathrm{sat}_{\delta_{\max}}(u_{RT} - \hat f/\tilde b):\ "
            r"\text{(30) at } r = \hat r \text{, compensated as in (23)}",
            verdict="confirmed",
            note="(30) evaluated at the estimate $\\hat r$, followed by the compensation (23) whose "
            "effect (24) is derived in the scaling section; the outer sat is read with the rudder "
            "limit $\\delta_{\\max}$ (as in (23), (34)). The jump of (30) at $r = 0$ is now at "
            "$\\hat r = 0$.",
        )
    )

    fs_law = to_log1p(fs)
    laws = [
        Law(
            "f_s",
            (r, b, T, dmax, gamma),
            fs_law,
            "(31)",
            "RTOC switching function f_s(r) (31): sgn(r) (T^2 b delta_max ln(1 + |r|/(T b "
            "delta_max)) - y_s) - T r, y_s = delta_max/gamma; equals f_T(r) - sgn(r) y_s with "
            "K = b T.",
            domain=_DOMAIN[1:],
        ),
        Law(
            "rtoc_u",
            (psi_e, r, b, T, dmax, gamma),
            dmax * sat(gamma * (fs_law + psi_e)),
            "(30), (33)",
            "RTOC law (30)/(33): delta_max sat(gamma (f_s(r) + psi_e)), sat = clip to [-1, 1]; in "
            "(33) r is the MC-RESO estimate r_hat. Discontinuous at r = 0 (jump 2 delta_max in "
            "the argument of sat).",
            domain=_DOMAIN,
        ),
    ]
    return Section(
        module="rtoc",
        title="Proximate time-optimal control: RTOC (Sec. III-B)",
        intro=_INTRO,
        equations=eqs,
        laws=laws,
    )


_DOMAIN = (
    ("psi_e", -1.0, 1.0),
    ("r", -1.0, 1.0),
    ("b", 0.05, 1.0),
    ("T", 0.2, 2.0),
    ("delta_max", 0.1, 0.6),
    ("gamma", 0.5, 30.0),
)

_INTRO = r"""
RTOC replaces the switching curve $l_T$ of (15) by a slab $U$ in which the rudder is not
saturated: $\delta = \delta_{\max}\,\mathrm{sat}[\gamma(f_s(r) + \psi_e)]$ with
$f_s(r) = f_T(r) - \mathrm{sgn}(r)\,y_s$. Writing $\sigma = \psi_e + f_T(r)$ (the TOC switching
function), the argument of sat is $\gamma\sigma - \mathrm{sgn}(r)\,\gamma y_s$, so the slab is
$|\gamma\sigma - \mathrm{sgn}(r)\gamma y_s| \le 1$, of width $2/\gamma$ in $\sigma$, centred at
$\sigma = \mathrm{sgn}(r)\,y_s$. Along the braking arcs ($-\delta_{\max}$ with $r > 0$) $\sigma$ is
constant (see (17)), so a state that enters the braking saturation keeps its offset from $l_T$ until
$r = 0$.
"""
