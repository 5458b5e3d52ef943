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

import sympy as sp
from sptoc.derivations import wl3_model as W
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Section
from sptoc.derivations.wl3_model import C, Iz, L, delta, dist_r, m, r, rdot, rho, u, v, vdot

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
    return out


def yaw_only() -> dict:
    """(38): the yaw equation of (3) with the sway coupling dropped (v = vdot = 0)."""
    res = W.residuals()[2:, :].subs({v: 0, vdot: 0})
    M, A, B = linearise(res, [r], [rdot])
    # M rdot = A r + B delta  <=>  T rdot + r = K delta with T = M/(-A), K = B/(-A).
    return {"K": sp.cancel(B[0] / -A[0]), "T": sp.cancel(M[0] / -A[0])}


CH = Nr * Yv + Nv * (mp - Yr)  # (5) as printed
CN = Yd * Nv - Nd * Yv


def printed_T7(factor=Nr - Nd) -> sp.Expr:
    """T0 of (7) as printed; ``factor`` is the printed (N'_r - N'_delta)."""
    return -(L / u0) * (((Izp - Nrd) * Yv + factor * (mp - Yvd)) / CH + (mp - Yvd) * Nd / CN)


def printed_forms() -> dict:
    """(5), (7) and (38) as printed, in the primed coefficients."""
    T5 = -(L / u) * (((Izp - Nr) * Yv + (Nr - Nd) * (mp - Yv)) / CH + (mp - Yv) * Nd / CN)
    return {
        "K5": (u / L) * CN / CH,
        "T5": T5,
        "K7": (u0 / L) * CN / CH,
        "T7": printed_T7(),
        "T38": (Nr - Izp) * L / (Nr * u0),
        "K38": -Nd * u0 / (Nr * L),
    }


def presented() -> dict:
    """The derived K, T1 + T2, T1 T2, T3 laid out with C_H, C_N (checked equal in build())."""
    return {
        "K": (u / L) * CN / CH,
        "sum": -(L / u) * ((Izp - Nrd) * Yv + Nr * (mp - Yvd) + Nv * Yrd - Nvd * (mp - Yr)) / CH,
        "prod": (L / u) ** 2 * ((mp - Yvd) * (Izp - Nrd) - Nvd * Yrd) / CH,
        "T3": (L / u) * ((mp - Yvd) * Nd + Nvd * Yd) / CN,
    }


def corrected_T() -> sp.Expr:
    """The derived T = T1 + T2 - T3 laid out as (5)/(7) (checked equal to the derivation)."""
    return -(L / u) * (
        ((Izp - Nrd) * Yv + Nr * (mp - Yvd) + Nv * Yrd - Nvd * (mp - Yr)) / CH
        + ((mp - Yvd) * Nd + Nvd * Yd) / CN
    )


def _latex(obj) -> str:
    return obj if isinstance(obj, str) else tex(obj)


def _numbers(exprs: dict, values: dict) -> dict:
    return {k: float(sp.sympify(e).subs(values)) for k, e in exprs.items()}


def build() -> Section:
    sy = sway_yaw()
    yo = yaw_only()
    pf = printed_forms()
    at_u0 = {u: u0}

    # T1, T2 are the roots: their sum and product are those of the denominator (exact).
    assert same(sy["T1"] + sy["T2"], sy["sum"])
    assert same(sp.expand(sy["T1"] * sy["T2"]), sy["prod"])
    # The high-frequency gain is K T3 / (T1 T2) (the transfer function's limit s G(s)).
    assert same(sy["b_hf"], sy["K"] * sy["T3"] / sy["prod"])
    # The layouts with C_H, C_N shown in the docs are the derivation.
    shown = presented()
    assert all(same(shown[k], sy[k]) for k in shown)
    T_corr = corrected_T()
    assert same(T_corr, sy["T"])
    # Yaw-only forms in primed coefficients.
    K38, T38 = primed(yo["K"]), primed(yo["T"])

    # (6): K/u and T u do not depend on u, for every derived time constant and gain.
    ratio_K = sp.cancel(sy["K"] / sy["K"].subs(at_u0))
    ratio_T = sp.cancel(sy["T"] / sy["T"].subs(at_u0))
    for name, power in (("K", -1), ("sum", 1), ("prod", 2), ("T3", 1), ("T", 1)):
        # K/u, (T1 + T2) u, T1 T2 u^2, T3 u, T u are free of u, hence so are T1 u and T2 u.
        assert sp.cancel(sp.diff(sy[name] * u**power, u)) == 0, f"{name} does not scale with u"
    assert sp.cancel(K38 / K38.subs(at_u0) - ratio_K) == 0
    assert sp.cancel(T38 / T38.subs(at_u0) - ratio_T) == 0
    K_scaled, T_scaled = K0 * ratio_K, T0 * ratio_T
    b_scaled = sp.cancel(K_scaled / T_scaled)

    # (4) as the reduction: K/(1 + T s) matches the second-order G(s) to first order in s.
    G2 = K_ * (1 + T3_ * s) / ((1 + T1_ * s) * (1 + T2_ * s))
    G1 = (K_ / (1 + T_ * s)).subs(T_, T1_ + T2_ - T3_)
    assert sp.expand(sp.series(G2 - G1, s, 0, 2).removeO()) == 0

    eqs = [
        Equation(
            number="4",
            title="first-order Nomoto model",
            printed=sp.Eq(T_ * rdot + r, K_ * delta),
            derived=r"\frac{r}{\delta}(s) = \frac{K(1 + T_3 s)}{(1 + T_1 s)(1 + T_2 s)}"
            r" = \frac{K}{1 + (T_1 + T_2 - T_3)s} + O(s^2)",
            verdict="confirmed",
            note=r"""
The linearised sway-yaw dynamics of (3) have the second-order transfer function above; (4),
$T\dot r + r = K\delta$, is its first-order (Nomoto) reduction with the same DC gain $K$ and the
same first moment, $T = T_1 + T_2 - T_3$ (checked by series expansion). The yaw-only model (38)
has the form (4) exactly.
""",
        ),
        Equation(
            number="5",
            title="K, C_H, C_N",
            printed=sp.Eq(K_, pf["K5"]),
            derived=sp.Eq(K_, sy["K"]),
            verdict=verdict(pf["K5"], sy["K"]),
            note=r"""
The DC gain of the linearised sway-yaw dynamics is $K = (u/l)\, C_N / C_H$ with
$C_H = N'_r Y'_v + N'_v (m' - Y'_r)$ and $C_N = Y'_\delta N'_v - N'_\delta Y'_v$ exactly as
printed. $C_H$ is, up to a positive factor, the constant term of the characteristic polynomial
$\det(sM - A)$, whose leading coefficient $\det M$ is positive: the linearised sway-yaw motion
is stable only if $C_H > 0$ (straight-line stability).
""",
        ),
        Equation(
            number="5",
            title="T (first-order reduction)",
            printed=sp.Eq(T_, pf["T5"]),
            derived=sp.Eq(T_, T_corr),
            verdict=verdict(pf["T5"], sy["T"]),
            corrected=sp.Eq(T_, T_corr),
            note=r"""
Derived $T = T_1 + T_2 - T_3$ of the transfer function, shown laid out as (5) (the layout is
checked equal to the normalised rational function of the derivation). The print
of (5) differs from (7) and from the derivation in three places: $(I'_z - N'_r)$ where
$(I'_z - N'_{\dot r})$ belongs, $(m' - Y'_v)$ (twice) where $(m' - Y'_{\dot v})$ belongs, and the
factor $(N'_r - N'_\delta)$ where the derivation has $N'_r$. That factor looks like the textbook
form's $(N'_r - m' x'_G)$ with the centre-of-gravity term mis-set (here $x_G = 0$). (5) and (7)
also omit the cross added-mass terms $N'_v Y'_{\dot r} - N'_{\dot v}(m' - Y'_r)$ and
$N'_{\dot v} Y'_\delta$ (their effect on the WL-3's $T$ is in the table below).
""",
        ),
        Equation(
            number="6",
            title="speed scaling of T and K",
            printed=sp.Eq(sp.Tuple(T_, K_), sp.Tuple(T0 * u0 / u, K0 * u / u0)),
            derived=sp.Eq(sp.Tuple(T_, K_), sp.Tuple(T_scaled, K_scaled)),
            verdict=verdict(sp.Tuple(T0 * u0 / u, K0 * u / u0), sp.Tuple(T_scaled, K_scaled)),
            note=r"""
From the derived closed forms: $K\,l/u$ and $T\,u/l$ (and $T_1 u$, $T_2 u$, $T_3 u$) are
functions of the primed coefficients only, so $K(u)/K(u_0) = u/u_0$ and $T(u)/T(u_0) = u_0/u$,
for the sway-yaw linearisation and for the yaw-only (38) alike (checked). This holds as long as
the primed coefficients do not change with speed, which the paper assumes. It follows that
$b = K/T = (u/u_0)^2 K_0/T_0$, the first equalities of (19) (`control_gain`); the definition of
$b_0$ in (19) is examined in the scaling section.
""",
        ),
        Equation(
            number="7",
            title="K0",
            printed=sp.Eq(K0, pf["K7"]),
            derived=sp.Eq(K0, sy["K"].subs(at_u0)),
            verdict=verdict(pf["K7"], sy["K"].subs(at_u0)),
            note="(7)'s $K_0$ is (5)'s $K$ at $u = u_0$: confirmed as (5).",
        ),
        Equation(
            number="7",
            title="T0",
            printed=sp.Eq(T0, pf["T7"]),
            derived=sp.Eq(T0, T_corr.subs(at_u0)),
            verdict=verdict(pf["T7"], sy["T"].subs(at_u0)),
            corrected=sp.Eq(T0, T_corr.subs(at_u0)),
            note=r"""
(7) has the added masses $N'_{\dot r}$, $Y'_{\dot v}$ where (5) has $N'_r$, $Y'_v$; the
derivation agrees with (7) there. With the factor $(N'_r - N'_\delta)$ replaced by $N'_r$, (7)
equals the derived $T_0$ with the cross added masses $N'_{\dot v}$, $Y'_{\dot r}$ set to zero
(checked exactly), so (7) is an approximation with one typo. The paper takes its numbers from
(38), not from (7).
""",
        ),
        Equation(
            number="38",
            title="K0 (yaw only)",
            printed=sp.Eq(K0, pf["K38"]),
            derived=sp.Eq(K0, K38.subs(at_u0)),
            verdict=verdict(pf["K38"], K38.subs(at_u0)),
            note=r"""
Dropping the sway coupling from the yaw equation of (3) ($v = \dot v = 0$) and linearising
about $r = \delta = 0$: $(I'_z - N'_{\dot r})\,\dot r = \frac{u}{l} N'_r\, r + \frac{u^2}{l^2}
N'_\delta\,\delta$, which is (4) with $T = (I'_z - N'_{\dot r})\, l/(-N'_r u)$ and
$K = -N'_\delta u/(N'_r l)$. $K_0$ is as printed.
""",
        ),
        Equation(
            number="38",
            title="T0 (yaw only)",
            printed=sp.Eq(T0, pf["T38"]),
            derived=sp.Eq(T0, T38.subs(at_u0)),
            verdict=verdict(pf["T38"], T38.subs(at_u0)),
            corrected=sp.Eq(T0, T38.subs(at_u0)),
            note=r"""
The print has $N'_r$ where the yaw added mass $N'_{\dot r}$ belongs: $(N'_r - I'_z)$ instead of
$(N'_{\dot r} - I'_z)$ in the numerator. The printed form gives $T_0 \approx 2.8$ s for the
WL-3, the derived one 0.695 s, which is the paper's own number: the paper evidently computed
with the correct form, and the typo is in the print only (table below).
""",
        ),
    ]
    # (7) with the typo fixed is the derivation without the cross added masses.
    T7_fixed = printed_T7(factor=Nr)
    assert same(T7_fixed, sy["T"].subs(at_u0).subs({Nvd: 0, Yrd: 0}))

    for e in eqs:  # LaTeX with the paper's symbol names
        e.printed, e.derived = _latex(e.printed), _latex(e.derived)
        e.corrected = None if e.corrected is None else _latex(e.corrected)

    def dimensional(expr):
        return expr.subs(UNPRIMED)

    lawdom = (("u", 0.2, 3.0),)
    laws = [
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
            outputs=(K_scaled, T_scaled),
            equation="(6)",
            doc="""K and T at surge speed u from K0, T0 at u0: K = K0 u/u0, T = T0 u0/u.""",
            domain=(("K0", 0.05, 1.0), ("T0", 0.1, 5.0), ("u0", 0.2, 3.0), ("u", 0.2, 3.0)),
        ),
        Law(
            name="control_gain",
            args=(K0, T0, u0, u),
            outputs=b_scaled,
            equation="(19)",
            doc="""Control gain b = K/T (rad/s^2 per rad) at surge speed u: (u/u0)^2 K0/T0.""",
            domain=(("K0", 0.05, 1.0), ("T0", 0.1, 5.0), ("u0", 0.2, 3.0), ("u", 0.2, 3.0)),
        ),
    ]
    return Section(
        module="nomoto",
        title="Nomoto models (4)-(7), (38) and speed scaling (6)",
        intro=r"""
The sway-yaw part of (3) is linearised about straight running at surge speed $u$
($v = r = \delta = 0$), giving $M\dot x = A x + B\delta$ with $x = (v, r)$; the transfer function
$r(s)/\delta(s) = [0\ 1](sM - A)^{-1}B$ is read off the adjugate and normalised to
$K(1 + T_3 s)/((1 + T_1 s)(1 + T_2 s))$. Closed forms are in the primed coefficients,
$m' = m/(\frac{\rho}{2} l^3)$ and $I'_z = I_z/(\frac{\rho}{2} l^5)$. The simplified form (38)
drops the sway coupling from the yaw equation.
"""
        + "\n\nDerived (exact, from the transfer function):\n\n"
        + f"$$ K = {tex(shown['K'])}, \\qquad T_3 = {tex(shown['T3'])} $$\n\n"
        + f"$$ T_1 + T_2 = {tex(shown['sum'])} $$\n\n"
        + f"$$ T_1 T_2 = {tex(shown['prod'])} $$\n\n"
        + f"$$ C_H = {tex(CH)}, \\qquad C_N = {tex(CN)} $$\n\n"
        + "$T_{1,2} = \\tfrac12\\left((T_1 + T_2) \\pm \\sqrt{(T_1 + T_2)^2 - 4 T_1 T_2}\\right)$, "
        "$T_1 \\ge T_2$.",
        equations=eqs,
        laws=laws,
        extra_md=_tables(sy, yo, pf, T7_fixed),
    )


def _fmt(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}f}"


def _tables(sy, yo, pf, T7_fixed) -> str:
    """Numbers for the WL-3 (computed here from the vehicle file and the derived forms)."""
    from sptoc.units import KNOT_EXACT_M_S

    veh = W.wl3()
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

    K38, T38 = primed(yo["K"]), primed(yo["T"])
    rows = [
        "| rho (kg/m^3) | u0 (m/s) | K0 (1/s), derived (38) | T0 (s), derived (38) "
        "| T0 (s), (38) as printed |",
        "|---|---|---|---|---|",
    ]
    matches = []
    for rho_v in (1000.0, 1025.0):
        for u_v in (2 * KNOT_EXACT_M_S, veh.u0):
            n = _numbers({"K": K38, "T": T38, "Tp": pf["T38"]}, values(rho_v, u_v))
            rows.append(f"| {rho_v:g} | {u_v:.4f} | {n['K']:.5f} | {n['T']:.4f} | {n['Tp']:.4f} |")
            if (round(n["K"], 3), round(n["T"], 3)) == (0.194, 0.695):
                matches.append(f"rho = {rho_v:g} kg/m^3 with u0 = {u_v:.4f} m/s")
    verdict_rounding = (
        f"Rounding to the paper's three digits, {' and '.join(matches)} gives both printed values"
        if matches
        else "No combination rounds to both printed values"
    )

    at = values(base[rho], veh.u0)
    n = _numbers({k: sy[k] for k in ("K", "T1", "T2", "T3", "T", "b_hf")}, at)
    n.update(
        _numbers({"K38": K38, "T38": T38, "T5": pf["T5"], "T7": pf["T7"], "T7f": T7_fixed}, at)
    )
    b0 = n["K38"] / n["T38"]
    cmp_rows = [
        "| T at u0 | value (s) |",
        "|---|---|",
        f"| derived $T_1 + T_2 - T_3$ | {_fmt(n['T'])} |",
        f"| (5) as printed | {_fmt(n['T5'])} |",
        f"| (7) as printed | {_fmt(n['T7'])} |",
        f"| (7) with $(N'_r - N'_\\delta) \\to N'_r$ (= derived without cross added masses) "
        f"| {_fmt(n['T7f'])} |",
    ]
    sy_rows = [
        "| at u0 | K (1/s) | T (s) | T1 (s) | T2 (s) | T3 (s) | b = K/T (1/s^2) "
        "| initial yaw acceleration per rudder angle (1/s^2) |",
        "|---|---|---|---|---|---|---|---|",
        f"| yaw only (38) | {_fmt(n['K38'])} | {_fmt(n['T38'])} | | | | {_fmt(b0)} | {_fmt(b0)} |",
        f"| sway-yaw linearisation | {_fmt(n['K'])} | {_fmt(n['T'])} | {_fmt(n['T1'])} "
        f"| {_fmt(n['T2'])} | {_fmt(n['T3'])} | {_fmt(n['K'] / n['T'])} | {_fmt(n['b_hf'])} |",
    ]
    return "\n".join(
        [
            f"**WL-3 numbers** (vehicle file: rho = {base[rho]:g} kg/m^3, u0 = {veh.u0:g} m/s, the "
            "paper's 2 kn). The paper's $K_0 = 0.194$, $T_0 = 0.695$ (Section IV, from (38)):",
            "",
            *rows,
            "",
            f"{verdict_rounding}. The printed (38) gives T0 of about 2.8 s in every case, so the "
            "paper's numbers come from the corrected form; what remains is the print's rounding.",
            "",
            "Which T is right, numerically (all at u0 = 2 kn):",
            "",
            *cmp_rows,
            "",
            "Simplified against full sway-yaw dynamics at 2 kn:",
            "",
            *sy_rows,
            "",
            f"The sway-yaw linearisation has a DC gain {n['K'] / n['K38']:.2f} times the yaw-only "
            f"$K_0$ and an equivalent time constant {n['T'] / n['T38']:.2f} times $T_0$: letting the "
            "vehicle drift sideways in the turn makes the steady turn rate per rudder angle larger and "
            "slower to build up (a slow pole $T_1$, partly cancelled by the zero $T_3$). The "
            "initial yaw acceleration per rudder angle $K T_3/(T_1 T_2)$, what a bang-bang manoeuvre "
            f"feels first, is within {abs(n['b_hf'] / b0 - 1) * 100:.0f} % of the yaw-only "
            "$b_0 = K_0/T_0$. The controllers use the simplified $K_0$, $T_0$ as the paper does, "
            "while the WL-3 plant integrates the full model (3): the TOC switching curve (15) is then "
            "computed for a plant that is not the one it steers, and in MC-ADRC and SPTOC the "
            "MC-RESO has to absorb the difference as part of the total disturbance $f_1$.",
        ]
    )
