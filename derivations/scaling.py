"""Model-compensation ADRC and controller scaling: Sec. III-A, eqs. (19), (23)-(29), (34).

The compensation (23) turns the heading model (18) into the Nomoto form (24); the transfer
function of (24) gives K_r and omega_p of (26)-(27), the controller-scaling rule gives (28), and
the speed scalings (6), (19) give the self-tuning law (29). The closed loop of (24) with the PD
law (25) is then shown to keep its damping at every speed.
"""

from __future__ import annotations

import sympy as sp
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Section, is_zero, verdict_of

u, u0, K0, T0, b0 = sp.symbols("u u0 K0 T0 b0", positive=True)
b, T, kp, kd, kp_bar, kd_bar = sp.symbols("b T kp kd kp_bar kd_bar", positive=True)
K_r, w_p = sp.symbols("K_r omega_p", positive=True)
psi_e, r_hat, u_c, f_hat, f1, x, r = sp.symbols("psi_e r_hat u_c f_hat f_1 x r", real=True)
limit, delta_max = sp.symbols("limit delta_max", positive=True)
s = sp.Symbol("s")

_NAMES = {
    b: r"\tilde b",
    T: r"\tilde T",
    kp_bar: r"\bar k_p",
    kd_bar: r"\bar k_d",
    kp: "k_p",
    kd: "k_d",
    r_hat: r"\hat r",
    f_hat: r"\hat f",
    u_c: r"u_0",
    K0: "K_0",
    T0: "T_0",
    b0: "b_0",
    u0: "u_0",
}

#: Sec. IV: K0 = 0.194, T0 = 0.695, b0 = K0/T0 = 0.28; u0 = 1.04 m/s (sptoc/vehicles/wl3.toml).
K0_PAPER, T0_PAPER, B0_PAPER, U0 = 0.194, 0.695, 0.28, 1.04
#: (kp_bar, kd_bar) of Table 6 (MC-ADRC) and Table 7 (SPTOC).
GAINS = {"Table 6 (MC-ADRC)": (2.97, 4.17), "Table 7 (SPTOC)": (20.43, 16.0)}


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def sat_of(x_, limit_):
    """sat(x) with limit: clip(x, -limit, limit)."""
    return sp.Min(limit_, sp.Max(-limit_, x_))


def build() -> Section:
    eqs: list[Equation] = []

    # --- (19): b = K/T from (6) ------------------------------------------------------------------
    K_u, T_u = K0 * u / u0, T0 * u0 / u  # (6), checked in derivations/nomoto.py
    b_derived = sp.simplify(K_u / T_u)
    b0_19 = K0 / (T0 * u0**2)  # the definition printed after (19)
    chain = [(u / u0) ** 2 * K0 / T0, u**2 * b0_19]
    eqs.append(
        Equation(
            "19",
            "control gain b = K/T at speed u",
            printed=r"b = \frac{K}{T} = \left(\frac{u}{u_0}\right)^2\frac{K_0}{T_0} = u^2 b_0,\quad "
            r"b_0 = \frac{K_0}{T_0u_0^2}",
            derived=_tex(sp.Eq(sp.Symbol("b"), b_derived)),
            verdict="confirmed" if all(is_zero(c - b_derived) for c in chain) else "erratum",
            note="(6) gives $K/T = K_0T_0^{-1}(u/u_0)^2$, and each printed form equals it with the "
            "$b_0$ defined after (19). That $b_0$ is not the one Sec. IV and (29) use: see (29).",
        )
    )

    # --- (23) -> (24): the compensated plant -----------------------------------------------------
    u_s = u_c - f_hat / b  # (23)
    rdot_18 = -r / T + f1 + b * u_s  # (18) with f0 = -r/T~ and delta = u_s
    rdot_24 = sp.expand(rdot_18.subs(f_hat, f1))  # perfect estimate f_hat = f1
    eqs.append(
        Equation(
            "24",
            "compensated plant: (18) with the control (23) and f_hat = f1",
            printed=r"\dot\psi = r,\quad \dot r \approx -\frac{1}{\tilde T}r + \tilde b u_0",
            derived=_tex(sp.Eq(sp.Symbol(r"\dot r"), rdot_24)),
            verdict=verdict_of(-r / T + b * u_c, rdot_24),
            note="With $u_s = u_0 - \\hat f/\\tilde b$ (23) unsaturated and $\\hat f = f_1$, the "
            "disturbance cancels and (18) becomes the Nomoto form (24). ($u_0$ here is the PD "
            "output of (25), not the cruising speed $u_0$ of (6): the paper uses one symbol for "
            "both.) When the rudder saturates, $\\delta = \\mathrm{sat}(u_s)$ and (24) does not "
            "hold.",
        )
    )

    # --- (26)-(27): transfer function of (24) ----------------------------------------------------
    Psi, R, U = sp.symbols("Psi R U")
    sol = sp.solve([s * Psi - R, s * R - (-R / T + b * U)], [Psi, R], dict=True)[0]
    G = sp.factor(sol[Psi] / U)
    G_26 = K_r / ((s / w_p) * (s / w_p + 1))
    match = sp.Poly(sp.numer(sp.together(G_26 - G)), s).all_coeffs()
    (kr_wp,) = sp.solve(match, [K_r, w_p], dict=True)
    eqs.append(
        Equation(
            "26",
            "transfer function of the compensated plant (24)",
            printed=r"G_p(s) = \frac{K_r}{\frac{s}{\omega_p}\left(\frac{s}{\omega_p} + 1\right)}",
            derived=r"\frac{\Psi(s)}{U_0(s)} = " + _tex(G),
            verdict="confirmed" if is_zero(G_26.subs(kr_wp) - G) else "erratum",
            note="Laplace transform of (24): $G_p(s) = \\tilde b/(s(s + 1/\\tilde T))$, which has "
            "the printed form with the $K_r$, $\\omega_p$ of (27).",
        )
    )
    printed_27 = {K_r: T**2 * b, w_p: 1 / T}
    eqs.append(
        Equation(
            "27",
            "K_r and omega_p",
            printed=r"K_r = \tilde T^2\tilde b,\quad \omega_n = 1/\tilde T",
            derived=_tex(sp.Eq(K_r, kr_wp[K_r])) + r",\quad " + _tex(sp.Eq(w_p, kr_wp[w_p])),
            verdict="confirmed"
            if all(is_zero(printed_27[k] - kr_wp[k]) for k in printed_27)
            else "erratum",
            note="Matching the coefficients of (26) with $G_p(s)$ gives the printed values. The print "
            "names the frequency $\\omega_n$ in (27) but $\\omega_p$ in (26) and (28): one "
            "quantity (a notation slip), the plant pole $1/\\tilde T$, not a natural frequency.",
        )
    )

    # --- (28): controller scaling ----------------------------------------------------------------
    sb = sp.Symbol("sbar")  # normalised frequency s/omega_p
    # loop gain of (25) around (26): K_r Gbar(s/w_p) (kp + kd s); the normalised design is
    # (kp_bar + kd_bar sbar) Gbar(sbar), Gbar = 1/(sbar (sbar + 1)): equal for s = w_p sbar
    loop = K_r * (kp + kd * w_p * sb)
    loop_bar = kp_bar + kd_bar * sb
    gains = sp.solve(sp.Poly(loop - loop_bar, sb).all_coeffs(), [kp, kd], dict=True)[0]
    printed_28 = {kp: kp_bar / K_r, kd: kd_bar / (K_r * w_p)}
    eqs.append(
        Equation(
            "28",
            "PD gains by controller scaling",
            printed=_tex(sp.Eq(kp, printed_28[kp])) + r",\quad " + _tex(sp.Eq(kd, printed_28[kd])),
            derived=_tex(sp.Eq(kp, gains[kp])) + r",\quad " + _tex(sp.Eq(kd, gains[kd])),
            verdict="confirmed"
            if all(is_zero(printed_28[k] - gains[k]) for k in gains)
            else "erratum",
            note="Controller scaling: a PD law $\\bar k_p + \\bar k_d\\bar s$ designed for the "
            "normalised plant $1/(\\bar s(\\bar s + 1))$ is mapped to $G_p(s) = K_r\\bar G(s/"
            "\\omega_p)$ by requiring the same loop gain at $s = \\omega_p\\bar s$; the PD of "
            "(25) differentiates the measurement ($\\hat r$), which leaves the loop gain, and so "
            "the closed-loop poles, as for $k_p + k_d s$.",
        )
    )

    # --- (29): self-tuning -----------------------------------------------------------------------
    b_29, T_29 = b0 * (u / u0) ** 2, T0 * u0 / u  # (29), first line, with b0 = K0/T0
    at_speed = {K_r: (T**2 * b).subs({T: T_29, b: b_29}), w_p: (1 / T).subs(T, T_29)}
    kp_u, kd_u = (sp.simplify(g.subs(at_speed)) for g in (gains[kp], gains[kd]))
    printed_29 = (kp_bar / (b0 * T0**2), kd_bar / (b0 * T0) * (u0 / u))
    # closed loop of (24) + (25): s^2 + (1/T + b kd) s + b kp
    cl = sp.Poly(s**2 + (1 / T + b * kd) * s + b * kp, s)
    cl_u = [
        sp.simplify(c.subs({kp: kp_u, kd: kd_u}).subs({T: T_29, b: b_29})) for c in cl.all_coeffs()
    ]
    wn = sp.sqrt(cl_u[2])
    zeta = sp.simplify(cl_u[1] / (2 * wn))
    b_ok = is_zero(b_29.subs(b0, K0 / T0) - b_derived) and not is_zero(
        b_29.subs(b0, b0_19) - b_derived
    )
    ok29 = (
        is_zero(kp_u - printed_29[0])
        and is_zero(kd_u - printed_29[1])
        and b_ok
        and not zeta.has(u)
        and is_zero(sp.diff(wn / u, u))
    )
    eqs.append(
        Equation(
            "29",
            "self-tuning MC-ADRC: b~, T~, kp, kd at speed u",
            printed=r"\tilde b = b_0\left(\frac{u}{u_0}\right)^2,\ \tilde T = T_0\frac{u_0}{u},\ "
            + _tex(sp.Eq(kp, printed_29[0]))
            + r",\ "
            + _tex(sp.Eq(kd, printed_29[1])),
            derived=(
                _tex(sp.Eq(kp, kp_u))
                + r",\ "
                + _tex(sp.Eq(kd, kd_u))
                + r";\ \text{closed loop}\ "
                + _tex(sp.Eq(sp.Poly(cl_u, s).as_expr(), 0))
                + r",\ \zeta = "
                + _tex(zeta)
                + r",\ \omega_n = "
                + _tex(wn)
            ),
            verdict="ambiguous" if ok29 else "erratum",
            note="Substituting (6) and (19) into (27)-(28): $K_r = \\tilde T^2\\tilde b = b_0T_0^2$ "
            "does not depend on $u$, so $k_p$ is speed independent, and $k_d \\propto u_0/u$, as "
            "printed. The closed loop of (24) with (25) has $\\zeta = (1 + \\bar k_d)/(2\\sqrt{"
            "\\bar k_p})$, independent of $u$, and $\\omega_n = \\sqrt{\\bar k_p}\\,u/(T_0u_0)"
            "\\propto u$: the response keeps its shape and speeds up with $u$. **Ambiguous "
            "symbol $b_0$**: (29) (and Sec. IV, $\\tilde b = b_0 = K_0/T_0 = 0.28$) needs "
            "$b_0 = K_0/T_0$ (then $\\tilde b = b_0(u/u_0)^2$ is (19)); with the $b_0 = "
            "K_0/(T_0u_0^2)$ printed after (19), (29) would be wrong by the factor $u_0^2$. "
            f"Numerically $K_0/T_0 = {K0_PAPER / T0_PAPER:.4f}$ (the paper's 0.28) while "
            f"$K_0/(T_0u_0^2) = {K0_PAPER / T0_PAPER / U0**2:.4f}$ s$^{{-2}}$(m/s)$^{{-2}}$ at "
            f"$u_0 = {U0}$ m/s. Reading chosen: $b_0 = K_0/T_0$ in (29) and in `self_tuning`.",
        )
    )

    laws = [
        Law(
            "sat",
            (x, limit),
            sat_of(x, limit),
            "(23), (33), (34)",
            "Saturation sat(x) = clip(x, -limit, limit) (the rudder limit delta_max in (23), "
            "(33), (34)).",
            domain=(("limit", 0.1, 1.0),),
        ),
        Law(
            "pd_u",
            (psi_e, r_hat, kp, kd),
            kp * psi_e - kd * r_hat,
            "(25), (34)",
            "PD law (25)/(34): u_0 = kp psi_e - kd r_hat.",
            domain=(("kp", 0.0, 30.0), ("kd", 0.0, 30.0)),
        ),
        Law(
            "compensated_rudder",
            (u_c, f_hat, b, delta_max),
            sat_of(u_s, delta_max),
            "(23), (33), (34)",
            "Disturbance-compensated rudder (23)/(33)/(34): delta = sat(u_c - f_hat/b, delta_max), "
            "u_c the PD (25) or RTOC (30) output, b = b~.",
            domain=(("b", 0.05, 1.0), ("delta_max", 0.1, 0.6)),
        ),
        Law(
            "self_tuning",
            (b0, T0, u0, u, kp_bar, kd_bar),
            (b_29, T_29, kp_u, kd_u),
            "(29)",
            "Self-tuning (29) at surge speed u: (b~, T~, kp, kd) = (b0 (u/u0)^2, T0 u0/u, "
            "kp_bar/(b0 T0^2), kd_bar/(b0 T0) (u0/u)), with b0 = K0/T0 (the reading of Sec. IV).",
            domain=(
                ("b0", 0.05, 1.0),
                ("T0", 0.2, 2.0),
                ("u0", 0.2, 3.0),
                ("u", 0.2, 3.0),
                ("kp_bar", 0.1, 30.0),
                ("kd_bar", 0.1, 30.0),
            ),
        ),
    ]
    return Section(
        module="scaling",
        title="Model-compensation ADRC and controller scaling (Sec. III-A)",
        intro=_INTRO,
        equations=eqs,
        laws=laws,
        extra_md=_gains_md(kp_u, kd_u, zeta, wn),
    )


def _gains_md(kp_u, kd_u, zeta, wn) -> str:
    args = (b0, T0, u0, u, kp_bar, kd_bar)
    f = sp.lambdify(args, (kp_u, kd_u, zeta, wn), "math")
    rows = []
    for label, (kpb, kdb) in GAINS.items():
        for v in (0.5 * U0, U0, 2 * U0):
            kp_, kd_, z_, w_ = f(B0_PAPER, T0_PAPER, U0, v, kpb, kdb)
            rows.append(f"| {label} | {v:.2f} | {kp_:.3f} | {kd_:.3f} | {z_:.3f} | {w_:.3f} |")
    return "\n".join(
        [
            f"#### Gains from (29) with $b_0 = {B0_PAPER}$, $T_0 = {T0_PAPER}$ s, $u_0 = {U0}$ m/s",
            "",
            "| gains | u (m/s) | kp | kd (s) | closed-loop zeta | omega_n (rad/s) |",
            "|---|---|---|---|---|---|",
            *rows,
            "",
            'Both designs are overdamped ($\\zeta > 1$), consistent with "no overshoot" (Sec. IV), '
            "at every speed. The linear closed loop does not depend on the angle unit.",
        ]
    )


_INTRO = r"""
With the MC-RESO estimate $\hat f \approx f_1$, the control $u_s = u_0 - \hat f/\tilde b$ (23)
cancels the disturbance and leaves the Nomoto form (24), $\ddot\psi = -\dot\psi/\tilde T + \tilde b
u_0$, driven by the PD law $u_0 = k_p\psi_e - k_d\hat r$ (25). Its transfer function
$\tilde b/(s(s + 1/\tilde T))$ is a normalised plant $1/(\bar s(\bar s + 1))$ scaled in gain by
$K_r$ and in frequency by $\omega_p$, so one PD design $(\bar k_p, \bar k_d)$ for the normalised
plant serves every speed once $K_r$ and $\omega_p$ follow the speed scalings (6) and (19).
"""
