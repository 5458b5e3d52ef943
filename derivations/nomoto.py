"""Nomoto models (4)-(7), (38) and the speed scaling (6), (19) from model (3).

The sway-yaw part of (3) is linearised symbolically about straight running at surge speed u
(v = r = delta = 0; the quadratic terms v|v|, r|r|, |v|r have zero derivative there), giving
M xdot = A x + B delta with x = (v, r). Its transfer function

    r(s)/delta(s) = K (1 + T3 s) / ((1 + T1 s)(1 + T2 s))

is read off the adjugate of (sM - A) and normalised; the first-order reduction (4) keeps the DC
gain K and the first moment, T = T1 + T2 - T3 (Nomoto). The closed forms are written in the
primed coefficients with m' = m/(rho/2 l^3) and I'_z = I_z/(rho/2 l^5) and compared with (5)
and (7). The yaw-only form (38) drops the sway coupling (v = vdot = 0) from the yaw equation.
The speed scaling (6) is read off the derived forms (K/u and T u do not depend on u), and (19)
b = K/T follows from it.
"""

from __future__ import annotations

import functools

import sympy as sp

from sptoc.derivations import wl3_model as W
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section
from sptoc.derivations.wl3_model import C, Iz, L, delta, dist_r, m, r, rdot, rho, u, v, vdot
from sptoc.paper import paper
from sptoc.units import KNOT_EXACT_M_S

NOTES = Notes("nomoto")

s = sp.Symbol("s")
u0, K0, T0 = sp.symbols("u0 K0 T0", positive=True)
mp, Izp = sp.symbols("m_p Iz_p", real=True)
K_, T_, T1_, T2_, T3_ = sp.symbols("K T T1 T2 T3", real=True)
q = rho / 2
PRIMED = {m: mp * q * L**3, Iz: Izp * q * L**5}  # m = m' rho/2 l^3, Iz = I'z rho/2 l^5
UNPRIMED = {mp: m / (q * L**3), Izp: Iz / (q * L**5)}
EXTRA_LATEX = {mp: "m'", Izp: "I'_z", u0: "u_0", K0: "K_0", T0: "T_0"}

Yv, Yvd, Yr, Yrd, Yd = (C[k] for k in ("Y_v", "Y_vdot", "Y_r", "Y_rdot", "Y_delta"))
Nv, Nvd, Nr, Nrd, Nd = (C[k] for k in ("N_v", "N_vdot", "N_r", "N_rdot", "N_delta"))

STRAIGHT = {v: 0, r: 0, delta: 0, vdot: 0, rdot: 0, dist_r: 0}
AT_U0 = {u: u0}


def tex(expr) -> str:
    return W.latex(expr, EXTRA_LATEX)


def same(a, b) -> bool:
    """Exact identity of rational functions (``cancel`` gives 0 iff a - b is identically 0)."""
    a, b = sp.sympify(a), sp.sympify(b)
    if isinstance(a, sp.Tuple):
        return all(same(x, y) for x, y in zip(a, b, strict=True))
    return sp.cancel(a - b) == 0


def verdict(printed, derived) -> str:
    """``confirmed`` if printed and derived are the same rational function, else ``erratum``."""
    return "confirmed" if same(printed, derived) else "erratum"


def linearise(residuals, states, accels):
    """M xdot = A x + B delta: Jacobians of (3)'s residuals at straight running."""
    assert all(e == 0 for e in residuals.subs(STRAIGHT)), "straight running is not an equilibrium"
    M = residuals.jacobian(accels).subs(STRAIGHT)
    A = -residuals.jacobian(states).subs(STRAIGHT)
    B = -residuals.jacobian([delta]).subs(STRAIGHT)
    return M, A, B


def primed(expr) -> sp.Expr:
    """expr in the primed m', I'z (a rational function, normalised by ``cancel``)."""
    return sp.cancel(expr.subs(PRIMED))


# --- the derivation ----------------------------------------------------------------------------


@functools.cache
def sway_yaw() -> dict:
    """K, T1 + T2, T1 T2, T3 and T of the linearised sway-yaw dynamics, in primed form."""
    res = W.residuals()[1:, :]
    M, A, B = linearise(res, [v, r], [vdot, rdot])
    sMA = s * M - A
    num = sp.Poly(sp.expand((sMA.adjugate() * B)[1]), s)  # r(s)/delta(s) numerator
    den = sp.Poly(sp.expand(sMA.det()), s)
    n0, n1 = num.coeff_monomial(1), num.coeff_monomial(s)
    d0, d1, d2 = den.coeff_monomial(1), den.coeff_monomial(s), den.coeff_monomial(s**2)
    out = {
        "K": primed(n0 / d0),
        "T3": primed(n1 / n0),
        "sum": primed(d1 / d0),
        "prod": primed(d2 / d0),
    }
    disc = out["sum"] ** 2 - 4 * out["prod"]
    out["T1"] = (out["sum"] + sp.sqrt(disc)) / 2
    out["T2"] = (out["sum"] - sp.sqrt(disc)) / 2
    out["T"] = sp.cancel(out["sum"] - out["T3"])
    out["disc"] = disc
    # High-frequency gain: initial yaw acceleration per rudder angle, (M^-1 B)_r.
    out["b_hf"] = primed((M.inv() * B)[1])
    # T1, T2 are the roots: their sum and product are those of the denominator (exact), and the
    # high-frequency gain is K T3 / (T1 T2) (the transfer function's limit s G(s)).
    assert same(out["T1"] + out["T2"], out["sum"])
    assert same(sp.expand(out["T1"] * out["T2"]), out["prod"])
    assert same(out["b_hf"], out["K"] * out["T3"] / out["prod"])
    return out


@functools.cache
def yaw_only() -> dict:
    """(38): the yaw equation of (3) with the sway coupling dropped (v = vdot = 0)."""
    res = W.residuals()[2:, :].subs({v: 0, vdot: 0})
    M, A, B = linearise(res, [r], [rdot])
    # M rdot = A r + B delta  <=>  T rdot + r = K delta with T = M/(-A), K = B/(-A).
    return {"K": sp.cancel(B[0] / -A[0]), "T": sp.cancel(M[0] / -A[0])}


def yaw_only_primed() -> tuple[sp.Expr, sp.Expr]:
    """(K, T) of (38), derived, in the primed coefficients."""
    yo = yaw_only()
    return primed(yo["K"]), primed(yo["T"])


CH = Nr * Yv + Nv * (mp - Yr)  # (5) as printed
CN = Yd * Nv - Nd * Yv


@functools.cache
def presented() -> dict:
    """The derived K, T1 + T2, T1 T2, T3 laid out with C_H, C_N (checked equal here)."""
    shown = {
        "K": (u / L) * CN / CH,
        "sum": -(L / u) * ((Izp - Nrd) * Yv + Nr * (mp - Yvd) + Nv * Yrd - Nvd * (mp - Yr)) / CH,
        "prod": (L / u) ** 2 * ((mp - Yvd) * (Izp - Nrd) - Nvd * Yrd) / CH,
        "T3": (L / u) * ((mp - Yvd) * Nd + Nvd * Yd) / CN,
    }
    assert all(same(shown[k], sway_yaw()[k]) for k in shown)
    return shown


@functools.cache
def corrected_T() -> sp.Expr:
    """The derived T = T1 + T2 - T3 laid out as (5)/(7) (checked equal to the derivation)."""
    T = -(L / u) * (
        ((Izp - Nrd) * Yv + Nr * (mp - Yvd) + Nv * Yrd - Nvd * (mp - Yr)) / CH
        + ((mp - Yvd) * Nd + Nvd * Yd) / CN
    )
    assert same(T, sway_yaw()["T"])
    return T


@functools.cache
def speed_ratios() -> tuple[sp.Expr, sp.Expr]:
    """(6): K(u)/K(u0) and T(u)/T(u0) of the derived forms (checked to be u/u0 and u0/u for
    every derived gain and time constant, sway-yaw and yaw-only alike)."""
    sy = sway_yaw()
    K38, T38 = yaw_only_primed()
    ratio_K = sp.cancel(sy["K"] / sy["K"].subs(AT_U0))
    ratio_T = sp.cancel(sy["T"] / sy["T"].subs(AT_U0))
    for name, power in (("K", -1), ("sum", 1), ("prod", 2), ("T3", 1), ("T", 1)):
        # K/u, (T1 + T2) u, T1 T2 u^2, T3 u, T u are free of u, hence so are T1 u and T2 u.
        assert sp.cancel(sp.diff(sy[name] * u**power, u)) == 0, f"{name} does not scale with u"
    assert sp.cancel(K38 / K38.subs(AT_U0) - ratio_K) == 0
    assert sp.cancel(T38 / T38.subs(AT_U0) - ratio_T) == 0
    return ratio_K, ratio_T


def nomoto_scaled() -> tuple[sp.Expr, sp.Expr]:
    """(6): K and T at speed u from K0, T0 at u0, by the derived ratios."""
    ratio_K, ratio_T = speed_ratios()
    return K0 * ratio_K, T0 * ratio_T


def control_gain() -> sp.Expr:
    """(19): b = K/T at speed u from (6)."""
    K, T = nomoto_scaled()
    return sp.cancel(K / T)


# --- the printed forms -------------------------------------------------------------------------


def K_5() -> sp.Expr:
    """K of (5) as printed."""
    return (u / L) * CN / CH


def T_5() -> sp.Expr:
    """T of (5) as printed."""
    return -(L / u) * (((Izp - Nr) * Yv + (Nr - Nd) * (mp - Yv)) / CH + (mp - Yv) * Nd / CN)


def K_7() -> sp.Expr:
    """K0 of (7) as printed."""
    return (u0 / L) * CN / CH


def T_7(factor=Nr - Nd) -> sp.Expr:
    """T0 of (7) as printed; ``factor`` is the printed (N'_r - N'_delta)."""
    return -(L / u0) * (((Izp - Nrd) * Yv + factor * (mp - Yvd)) / CH + (mp - Yvd) * Nd / CN)


def K_38() -> sp.Expr:
    """K0 of (38) as printed."""
    return -Nd * u0 / (Nr * L)


def T_38() -> sp.Expr:
    """T0 of (38) as printed."""
    return (Nr - Izp) * L / (Nr * u0)


# --- checks: one Equation record per printed form ------------------------------------------


def check_4() -> Equation:
    """(4) is the first-order reduction: K/(1 + T s) matches G(s) to first order in s."""
    G2 = K_ * (1 + T3_ * s) / ((1 + T1_ * s) * (1 + T2_ * s))
    G1 = (K_ / (1 + T_ * s)).subs(T_, T1_ + T2_ - T3_)
    reduction = sp.expand(sp.series(G2 - G1, s, 0, 2).removeO()) == 0
    return Equation(
        number="4",
        title="first-order Nomoto model",
        printed=tex(sp.Eq(T_ * rdot + r, K_ * delta)),
        derived=r"\frac{r}{\delta}(s) = \frac{K(1 + T_3 s)}{(1 + T_1 s)(1 + T_2 s)}"
        r" = \frac{K}{1 + (T_1 + T_2 - T_3)s} + O(s^2)",
        verdict="confirmed" if reduction else "erratum",
        note=NOTES("4"),
    )


def compared(number, title, lhs, printed, derived, key, shown=None) -> Equation:
    """The record of ``lhs = printed`` against ``lhs = derived`` (an exact identity of rational
    functions); ``shown`` is the derived form as laid out in the docs (default: ``derived``),
    which an erratum carries as its corrected form."""
    v = verdict(printed, derived)
    derived_tex = tex(sp.Eq(lhs, derived if shown is None else shown))
    return Equation(
        number=number,
        title=title,
        printed=tex(sp.Eq(lhs, printed)),
        derived=derived_tex,
        verdict=v,
        corrected=derived_tex if v == "erratum" else None,
        note=NOTES(key),
    )


def check_5_K() -> Equation:
    """(5): K = (u/l) C_N/C_H, the DC gain of the sway-yaw linearisation."""
    return compared("5", "K, C_H, C_N", K_, K_5(), sway_yaw()["K"], "5-K")


def check_5_T() -> Equation:
    """(5): T against T1 + T2 - T3 of the sway-yaw linearisation."""
    return compared(
        "5", "T (first-order reduction)", T_, T_5(), sway_yaw()["T"], "5-T", corrected_T()
    )


def check_6() -> Equation:
    """(6): T0 u0/u and K0 u/u0 against the derived speed ratios."""
    return compared(
        "6",
        "speed scaling of T and K",
        sp.Tuple(T_, K_),
        sp.Tuple(T0 * u0 / u, K0 * u / u0),
        sp.Tuple(*reversed(nomoto_scaled())),
        "6",
    )


def check_7_K() -> Equation:
    """(7): K0 is (5)'s K at u0."""
    return compared("7", "K0", K0, K_7(), sway_yaw()["K"].subs(AT_U0), "7-K")


def check_7_T() -> Equation:
    """(7): T0 against the derived T at u0."""
    # the note's claim: (7) with the typo fixed is the derivation without the cross added masses
    assert same(T_7(factor=Nr), sway_yaw()["T"].subs(AT_U0).subs({Nvd: 0, Yrd: 0}))
    derived = sway_yaw()["T"].subs(AT_U0)
    return compared("7", "T0", T0, T_7(), derived, "7-T", corrected_T().subs(AT_U0))


def check_38_K() -> Equation:
    """(38): K0 of the yaw-only model."""
    return compared("38", "K0 (yaw only)", K0, K_38(), yaw_only_primed()[0].subs(AT_U0), "38-K")


def check_38_T() -> Equation:
    """(38): T0 of the yaw-only model (the print has N'_r where N'_rdot belongs)."""
    return compared("38", "T0 (yaw only)", T0, T_38(), yaw_only_primed()[1].subs(AT_U0), "38-T")


# --- prose with the derived forms and the WL-3 numbers ---------------------------------------


def intro() -> str:
    shown = presented()
    return NOTES(
        "intro",
        K=tex(shown["K"]),
        T3=tex(shown["T3"]),
        sum=tex(shown["sum"]),
        prod=tex(shown["prod"]),
        CH=tex(CH),
        CN=tex(CN),
    )


def _numbers(exprs: dict, values: dict) -> dict:
    return {k: float(sp.sympify(e).subs(values)) for k, e in exprs.items()}


def wl3_numbers() -> str:
    """The WL-3's K, T from every form at u0 (vehicle file), beside the paper's K0, T0."""
    veh, P = W.wl3(), paper().nomoto38
    base = W.vehicle_values(veh)

    def values(rho_v, u_v):
        """Numbers for every symbol: the vehicle's, with rho and u (= u0) as given."""
        q_v = rho_v / 2
        return {
            **base,
            rho: rho_v,
            u: u_v,
            u0: u_v,
            mp: base[m] / (q_v * base[L] ** 3),
            Izp: base[Iz] / (q_v * base[L] ** 5),
        }

    K38, T38 = yaw_only_primed()
    rows, matches = [], []
    for rho_v in (1000.0, 1025.0):
        for u_v in (2 * KNOT_EXACT_M_S, veh.u0):
            n = _numbers({"K": K38, "T": T38, "Tp": T_38()}, values(rho_v, u_v))
            rows.append(f"| {rho_v:g} | {u_v:.4f} | {n['K']:.5f} | {n['T']:.4f} | {n['Tp']:.4f} |")
            if (round(n["K"], 3), round(n["T"], 3)) == (P.K0, P.T0):
                matches.append(f"rho = {rho_v:g} kg/m^3 with u0 = {u_v:.4f} m/s")

    sy = sway_yaw()
    at = values(base[rho], veh.u0)
    n = _numbers({k: sy[k] for k in ("K", "T1", "T2", "T3", "T", "b_hf")}, at)
    n.update(_numbers({"K38": K38, "T38": T38, "T5": T_5(), "T7": T_7(), "T7f": T_7(Nr)}, at))
    b38 = n["K38"] / n["T38"]
    return NOTES(
        "wl3-numbers",
        rho=base[rho],
        u0=veh.u0,
        K0_paper=P.K0,
        T0_paper=P.T0,
        rows="\n".join(rows),
        matches=" and ".join(matches) if matches else "no combination",
        **{k: n[k] for k in ("T", "T5", "T7", "T7f", "K38", "T38", "K", "T1", "T2", "T3", "b_hf")},
        b38=b38,
        b=n["K"] / n["T"],
        K_ratio=n["K"] / n["K38"],
        T_ratio=n["T"] / n["T38"],
        b_hf_pct=abs(n["b_hf"] / b38 - 1) * 100,
    )


# --- laws handed to the code generator -------------------------------------------------------


def laws() -> list[Law]:
    """nomoto_simplified (38), nomoto_sway_yaw (4)-(5), nomoto_scaled (6), control_gain (19)."""
    yo, sy = yaw_only(), sway_yaw()

    def dimensional(expr):
        return expr.subs(UNPRIMED)

    lawdom = (("u", 0.2, 3.0),)
    scale_dom = (("K0", 0.05, 1.0), ("T0", 0.1, 5.0), ("u0", 0.2, 3.0), ("u", 0.2, 3.0))
    return [
        Law(
            name="nomoto_simplified",
            args=(u, L, Iz, rho, Nrd, Nr, Nd),
            outputs=(yo["K"], yo["T"]),
            equation="(38)",
            doc="""Yaw-only Nomoto K (1/s) and T (s) at surge speed u: (38), corrected (N'_rdot).

K = -N'_delta u/(N'_r l), T = (I'z - N'_rdot) l/(-N'_r u), I'z = Iz/(rho/2 l^5).""",
            domain=lawdom + W.wl3_domain("L", "Iz", "rho", "N_rdot", "N_r", "N_delta"),
        ),
        Law(
            name="nomoto_sway_yaw",
            args=(u, L, m, Iz, rho, Yvd, Yrd, Yr, Yv, Yd, Nrd, Nvd, Nr, Nv, Nd),
            outputs=tuple(dimensional(sy[k]) for k in ("K", "T1", "T2", "T3", "T")),
            equation="(4)-(5)",
            doc="""Second-order Nomoto parameters of the linearised sway-yaw part of (3) at speed u.

Returns (K, T1, T2, T3, T): r/delta = K (1 + T3 s)/((1 + T1 s)(1 + T2 s)), T1 >= T2, and the
first-order reduction T = T1 + T2 - T3. K in 1/s, times in s. Real only when the poles are real
(discriminant of the characteristic polynomial > 0).""",
            domain=lawdom
            + W.wl3_domain(
                "L",
                "m",
                "Iz",
                "rho",
                "Y_vdot",
                "Y_rdot",
                "Y_r",
                "Y_v",
                "Y_delta",
                "N_rdot",
                "N_vdot",
                "N_r",
                "N_v",
                "N_delta",
                spread=0.1,
            ),
        ),
        Law(
            name="nomoto_scaled",
            args=(K0, T0, u0, u),
            outputs=nomoto_scaled(),
            equation="(6)",
            doc="""K and T at surge speed u from K0, T0 at u0: K = K0 u/u0, T = T0 u0/u.""",
            domain=scale_dom,
        ),
        Law(
            name="control_gain",
            args=(K0, T0, u0, u),
            outputs=control_gain(),
            equation="(19)",
            doc="""Control gain b = K/T (rad/s^2 per rad) at surge speed u: (u/u0)^2 K0/T0.""",
            domain=scale_dom,
        ),
    ]


def build() -> Section:
    return Section(
        module="nomoto",
        title="Nomoto models (4)-(7), (38) and speed scaling (6)",
        intro=intro(),
        equations=[
            check_4(),
            check_5_K(),
            check_5_T(),
            check_6(),
            check_7_K(),
            check_7_T(),
            check_38_K(),
            check_38_T(),
        ],
        laws=laws(),
        extra_md=wl3_numbers(),
    )
