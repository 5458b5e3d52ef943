"""TOC with an unsaturated region (RTOC): Sec. III-B, eqs. (30)-(33).

f_s (31) is related to f_T of (17) (derived in :mod:`sptoc.derivations.toc`) through b = K/T; the
regions (32) are where the sat of (30) saturates; the law (30) is continuous except at r = 0,
where the offset y_s of (31) jumps (the register's ``FIXED.rtoc_offset`` takes it as printed).
The robust RTOC (33) is derived as one composition, (30) at the MC-RESO estimate r^ followed by
the compensation (23) of :mod:`sptoc.derivations.scaling`, and generated as one law.
"""

from __future__ import annotations

import math

import sympy as sp

from sptoc.derivations import scaling, toc, wl3_model
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section, verdict_of
from sptoc.derivations.toc import f_T, to_log1p
from sptoc.paper import paper
from sptoc.readings import FIXED

NOTES = Notes("rtoc")

r, psi_e, x = sp.symbols("r psi_e x", real=True)
r_hat, f_hat = scaling.r_hat, scaling.f_hat
b, T, dmax, gamma = sp.symbols("b T delta_max gamma", positive=True)
p, sig = sp.symbols("p sigma", positive=True)

_NAMES = {
    dmax: r"\delta_{\max}",
    b: r"\tilde b",
    T: r"\tilde T",
    r_hat: r"\hat r",
    f_hat: r"\hat f",
}


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def _same(a, b_) -> bool:
    """Exact identity of expressions with sat (Min/Max): equal once expanded (Min/Max keep
    their arguments, which ``expand`` brings to one canonical form; ``simplify`` would turn them
    into Piecewise and may fail on a difference that is not zero)."""
    return sp.expand(a - b_) == 0


def sat(v):
    """sat(v) = clip(v, -1, 1), the unit saturation of (30)."""
    return sp.Min(1, sp.Max(-1, v))


def y_s(reading: str = FIXED.rtoc_offset):
    """The heading offset of (31) (``FIXED.rtoc_offset``): delta_max/gamma as printed."""
    return {"printed": dmax / gamma, "unit": 1 / gamma}[reading]


def f_s(r_=r, reading: str = FIXED.rtoc_offset):
    """f_s of (31) as printed: sgn(r) (T^2 b delta_max ln(1 + |r|/(T b delta_max)) - y_s) - T r."""
    return (
        sp.sign(r_) * (T**2 * b * dmax * sp.log(1 + sp.Abs(r_) / (T * b * dmax)) - y_s(reading))
        - T * r_
    )


def f_s_from_f_T(r_=r, reading: str = FIXED.rtoc_offset):
    """(31) derived: f_T of (17) with K = b T (b = K/T), shifted by -sgn(r) y_s."""
    return f_T(r_, b * T, T, dmax) - sp.sign(r_) * y_s(reading)


def rtoc_law(psi_e_, f_s_):
    """(30): delta = delta_max sat[gamma (f_s + psi_e)], given the value f_s of (31)."""
    return dmax * sat(gamma * (f_s_ + psi_e_))


def robust_rtoc(f_s_hat):
    """(33) = (23) o (30) at r^: (u_RT, delta) with u_RT = (30) of f_s(r^) = ``f_s_hat`` and
    delta = sat(u_RT - f^/b~) the compensation (23)."""
    u_rt = rtoc_law(psi_e, f_s_hat)
    return u_rt, scaling.compensate(u_rt, f_hat, b)


def printed_33():
    """(33) as printed, with f_s of (31) and both sats written out: (u_RT, delta)."""
    f_s_hat = (
        sp.sign(r_hat)
        * (T**2 * b * dmax * sp.log(1 + sp.Abs(r_hat) / (T * b * dmax)) - dmax / gamma)
        - T * r_hat
    )
    u_rt = dmax * sp.Min(1, sp.Max(-1, gamma * (f_s_hat + psi_e)))
    return u_rt, sp.Min(dmax, sp.Max(-dmax, u_rt - f_hat / b))


# --- checks: one Equation record per printed form ------------------------------------------


def check_31() -> Equation:
    fs = f_s()
    return Equation(
        "31",
        "RTOC switching function f_s and its relation to f_T",
        printed=_tex(sp.Eq(sp.Function("f_s")(r), fs)) + r",\quad y_s = \delta_{\max}/\gamma",
        derived=_tex(sp.Eq(sp.Function("f_s")(r), sp.Function("f_T")(r) - sp.sign(r) * y_s())),
        verdict=verdict_of(fs, f_s_from_f_T()),
        note=NOTES("31"),
    )


def check_32() -> Equation:
    """(32): S+ and S- are where dmax sat(x) saturates (x = +-(1 + p)), U the linear slab."""
    law = dmax * sat(x)
    ok = law.subs(x, 1 + p) == dmax and law.subs(x, -1 - p) == -dmax
    arg = gamma * (f_s() + psi_e)
    return Equation(
        "32",
        "operating regions S+, S-, U",
        printed=r"S^\mp = \{\gamma(f_s(r) + \psi_e) \lessgtr \mp 1\},\quad "
        r"U = \{|\gamma(f_s(r) + \psi_e)| \le 1\}",
        derived=r"\delta_{\max}\,\mathrm{sat}(x) = \pm\delta_{\max}\ \text{for}\ \pm x > 1,"
        r"\quad \delta_{\max}x\ \text{for}\ |x| \le 1,\quad x = " + _tex(arg),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("32"),
    )


def check_30() -> Equation:
    """(30) as printed: continuous for r != 0, the argument of sat jumps by -2 delta_max at
    r = 0, and its slab straddles l_T only in one angle unit: ambiguous."""
    arg = gamma * (f_s(reading="printed") + psi_e)
    lim_plus = sp.limit(arg.subs(r, p), p, 0, "+")
    lim_minus = sp.limit(arg.subs(r, -p), p, 0, "+")
    jump = sp.simplify(lim_plus - lim_minus)
    # for r != 0 each branch is a composition of continuous functions of r (sign constant)
    branches_continuous = all(
        not (arg.subs(r, k * p)).has(sp.sign, sp.Abs, sp.Piecewise) for k in (1, -1)
    )
    # slab edges for r > 0: gamma (sigma - y_s) = +-1 with sigma = psi_e + f_T(r)
    edges = sorted(
        sp.solve(sp.Eq(sp.Abs(gamma * (sig - y_s("printed"))), 1), sig), key=sp.default_sort_key
    )
    g, rad = paper().table7.gamma, wl3_model.wl3().delta_max
    deg = math.degrees(rad)
    return Equation(
        "30",
        "RTOC law delta = delta_max sat[gamma (f_s(r) + psi_e)]: continuity",
        printed=r"\delta = \delta_{\max}\,\mathrm{sat}[\gamma(f_s(r) + \psi_e)],\quad "
        r"y_s = \delta_{\max}/\gamma",
        derived=(
            r"\lim_{r\to0^+}\gamma(f_s + \psi_e) - \lim_{r\to0^-}\gamma(f_s + \psi_e) = "
            + _tex(jump)
        ),
        verdict="ambiguous" if jump == -2 * dmax and branches_continuous else "erratum",
        note=NOTES(
            "30",
            edge_lo=_tex(edges[0]),
            edge_hi=_tex(edges[1]),
            gamma=g,
            dmax_rad=rad,
            lo_rad=(rad - 1) / g,
            hi_rad=(rad + 1) / g,
            dmax_deg=deg,
            lo_deg=(deg - 1) / g,
            hi_deg=(deg + 1) / g,
        ),
    )


def check_33(reading: str = FIXED.rtoc_offset) -> Equation:
    """(33) as one composition: (30) with the derived f_s at r^, then (23), equals the printed
    (33); and with f^ = f1 (outer sat unsaturated) the plant (18) is (4) under (30)."""
    derived = robust_rtoc(f_s_from_f_T(r_hat, reading))
    composed = all(_same(a, b_) for a, b_ in zip(printed_33(), derived, strict=True))
    u_rt = derived[0]
    nomoto_under_30 = toc.nomoto_rdot().subs({toc.K: b * T, toc.delta: u_rt})
    sees_30 = _same(scaling.compensated_plant(u_rt), nomoto_under_30)
    shown = robust_rtoc(sp.Function("f_s")(r_hat))[1]
    return Equation(
        "33",
        "robust RTOC with the MC-RESO estimates",
        printed=r"u_{RT} = \delta_{\max}\,\mathrm{sat}[\gamma(f_s(\hat r) + \psi_e)],\quad "
        r"\delta = \mathrm{sat}(u_{RT} - \hat f/\tilde b)",
        derived=r"\delta = "
        + _tex(shown)
        + r";\quad \hat f = f_1:\ \dot r = "
        + _tex(scaling.compensated_plant(sp.Symbol("u_{RT}"))),
        verdict="confirmed" if composed and sees_30 else "erratum",
        note=NOTES("33"),
    )


# --- laws handed to the code generator -------------------------------------------------------

_DOMAIN = (
    ("psi_e", -1.0, 1.0),
    ("r", -1.0, 1.0),
    ("b", 0.05, 1.0),
    ("T", 0.2, 2.0),
    ("delta_max", 0.1, 0.6),
    ("gamma", 0.5, 30.0),
)


U_RT = sp.Symbol("u_RT", real=True)


def laws() -> list[Law]:
    """f_s (31) and robust_rtoc (33), whose second output is the compensation (23) of its
    first, generated as the two stages of the composition."""
    return [
        Law(
            "f_s",
            (r, b, T, dmax, gamma),
            to_log1p(f_s()),
            "(31)",
            "RTOC switching function f_s(r) (31): sgn(r) (T^2 b delta_max ln(1 + |r|/(T b "
            "delta_max)) - y_s) - T r, y_s = delta_max/gamma; equals f_T(r) - sgn(r) y_s with "
            "K = b T.",
            domain=_DOMAIN[1:],
        ),
        Law(
            "robust_rtoc",
            (psi_e, r_hat, f_hat, b, T, dmax, gamma),
            (U_RT, scaling.compensate(U_RT, f_hat, b)),
            "(33)",
            "Robust RTOC (33) on the MC-RESO estimates: (u_RT, delta), u_RT = delta_max "
            "sat(gamma (f_s(r_hat) + psi_e)) the RTOC law (30) at r_hat (sat = clip to [-1, 1], "
            "f_s of (31)), delta = sat(u_RT - f_hat/b, delta_max) its compensation (23). "
            "Discontinuous at r_hat = 0 (jump 2 delta_max in the argument of sat).",
            domain=(("psi_e", -1.0, 1.0), ("r_hat", -1.0, 1.0), ("f_hat", -0.5, 0.5)) + _DOMAIN[2:],
            # the stages of the composition: (30) at r^, then (23) of its value
            steps=((U_RT, robust_rtoc(to_log1p(f_s(r_hat)))[0]),),
        ),
    ]


def build() -> Section:
    return Section(
        module="rtoc",
        title="Proximate time-optimal control: RTOC (Sec. III-B)",
        intro=NOTES("intro"),
        equations=[check_31(), check_32(), check_30(), check_33()],
        laws=laws(),
    )
