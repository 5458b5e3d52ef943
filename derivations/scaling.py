"""Model-compensation ADRC and controller scaling: Sec. III-A, eqs. (19), (23)-(29), (34).

The compensation (23) turns the heading model (18) into the Nomoto form (24); the transfer
function of (24) gives K_r and omega_p of (26)-(27), the controller-scaling rule gives (28), and
the speed scalings (6), (19) give the self-tuning law (29). The closed loop of (24) with the PD
law (25) is then shown to keep its damping at every speed. Two readings of the register
(``sptoc/readings.py``, fixed at derivation time) enter here: the meaning of b0 in (29)
(``FIXED.b0``) and the limit of the outer sat of (23) (``FIXED.compensation_limit``).
"""

from __future__ import annotations

import functools

import sympy as sp

from sptoc.derivations import wl3_model
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section, is_zero, verdict_of
from sptoc.paper import paper
from sptoc.readings import FIXED, FIXED_CHOICES

NOTES = Notes("scaling")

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


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


# --- the laws of Sec. III-A ------------------------------------------------------------------


def sat(x_, limit_):
    """sat(x) with limit: clip(x, -limit, limit)."""
    return sp.Min(limit_, sp.Max(-limit_, x_))


def compensation_limit(reading: str = FIXED.compensation_limit):
    """The limit of the outer sat of (23), (33), (34) (``FIXED.compensation_limit``)."""
    return {"delta_max": delta_max, "unit": sp.Integer(1)}[reading]


def compensation_input(u_c_, f_hat_, b_):
    """u_s = u_c - f^/b~ of (23): what the outer sat receives."""
    return u_c_ - f_hat_ / b_


def compensate(u_c_, f_hat_=f_hat, b_=b, reading: str = FIXED.compensation_limit):
    """(23): delta = sat(u_c - f^/b~), u_c the virtual control (PD (25), RTOC (30), (37))."""
    return sat(compensation_input(u_c_, f_hat_, b_), compensation_limit(reading))


def plant_18(delta):
    """(18) with f0 = -r/T~: r' = -r/T~ + f1 + b~ delta."""
    return -r / T + f1 + b * delta


def compensated_plant(u_c_):
    """(18) under the unsaturated compensation (23) with a perfect estimate f^ = f1."""
    return sp.expand(plant_18(compensation_input(u_c_, f_hat, b)).subs(f_hat, f1))


def pd_law():
    """(25)/(34): u_0 = kp psi_e - kd r^."""
    return kp * psi_e - kd * r_hat


def speed_scaled_gain():
    """(19) from (6): b = K/T with K = K0 u/u0, T = T0 u0/u."""
    K_u, T_u = K0 * u / u0, T0 * u0 / u
    return sp.simplify(K_u / T_u)


def b0_meaning(reading: str = FIXED.b0):
    """What b0 stands for (``FIXED.b0``): K0/T0 (Sec. IV) or K0/(T0 u0^2) (after (19))."""
    return {"K0/T0": K0 / T0, "K0/(T0 u0^2)": K0 / (T0 * u0**2)}[reading]


def gain_from_b0(reading: str = FIXED.b0):
    """b~ at speed u in terms of b0: (19) with K0 eliminated by the meaning of b0."""
    (K0_of_b0,) = sp.solve(b0 - b0_meaning(reading), K0)
    return speed_scaled_gain().subs(K0, K0_of_b0)


@functools.cache
def transfer_function():
    """Psi(s)/U_0(s) of (24) and the (K_r, omega_p) that give it the form (26)."""
    Psi, R, U = sp.symbols("Psi R U")
    sol = sp.solve([s * Psi - R, s * R - (-R / T + b * U)], [Psi, R], dict=True)[0]
    G = sp.factor(sol[Psi] / U)
    G_26 = K_r / ((s / w_p) * (s / w_p + 1))
    match = sp.Poly(sp.numer(sp.together(G_26 - G)), s).all_coeffs()
    (kr_wp,) = sp.solve(match, [K_r, w_p], dict=True)
    return G, G_26, kr_wp


@functools.cache
def scaled_gains():
    """(28) derived: kp, kd that give the loop gain of the normalised design at s = w_p sbar."""
    sb = sp.Symbol("sbar")  # normalised frequency s/omega_p
    # loop gain of (25) around (26): K_r Gbar(s/w_p) (kp + kd s); the normalised design is
    # (kp_bar + kd_bar sbar) Gbar(sbar), Gbar = 1/(sbar (sbar + 1)): equal for s = w_p sbar
    loop = K_r * (kp + kd * w_p * sb)
    loop_bar = kp_bar + kd_bar * sb
    return sp.solve(sp.Poly(loop - loop_bar, sb).all_coeffs(), [kp, kd], dict=True)[0]


@functools.cache
def self_tuning(reading: str = FIXED.b0):
    """(29) derived: (b~, T~, kp, kd) at speed u from (19), (6), (27), (28); and the closed
    loop of (24) with (25) at that speed (its coefficients, zeta and omega_n)."""
    b_29, T_29 = gain_from_b0(reading), T0 * u0 / u
    at_speed = {K_r: (T**2 * b).subs({T: T_29, b: b_29}), w_p: (1 / T).subs(T, T_29)}
    gains = scaled_gains()
    kp_u, kd_u = (sp.simplify(g.subs(at_speed)) for g in (gains[kp], gains[kd]))
    # closed loop of (24) + (25): s^2 + (1/T + b kd) s + b kp
    cl = sp.Poly(s**2 + (1 / T + b * kd) * s + b * kp, s)
    cl_u = [
        sp.simplify(c.subs({kp: kp_u, kd: kd_u}).subs({T: T_29, b: b_29})) for c in cl.all_coeffs()
    ]
    wn = sp.sqrt(cl_u[2])
    zeta = sp.simplify(cl_u[1] / (2 * wn))
    return {"b": b_29, "T": T_29, "kp": kp_u, "kd": kd_u, "cl": cl_u, "zeta": zeta, "wn": wn}


def printed_29() -> dict:
    """(29) as printed."""
    return {
        "b": b0 * (u / u0) ** 2,
        "T": T0 * u0 / u,
        "kp": kp_bar / (b0 * T0**2),
        "kd": kd_bar / (b0 * T0) * (u0 / u),
    }


# --- checks: one Equation record per printed form ------------------------------------------


def check_19() -> Equation:
    b_derived = speed_scaled_gain()
    chain = [(u / u0) ** 2 * K0 / T0, u**2 * b0_meaning("K0/(T0 u0^2)")]
    return Equation(
        "19",
        "control gain b = K/T at speed u",
        printed=r"b = \frac{K}{T} = \left(\frac{u}{u_0}\right)^2\frac{K_0}{T_0} = u^2 b_0,\quad "
        r"b_0 = \frac{K_0}{T_0u_0^2}",
        derived=_tex(sp.Eq(sp.Symbol("b"), b_derived)),
        verdict="confirmed" if all(is_zero(c - b_derived) for c in chain) else "erratum",
        note=NOTES("19"),
    )


def check_24() -> Equation:
    derived = compensated_plant(u_c)
    return Equation(
        "24",
        "compensated plant: (18) with the control (23) and f_hat = f1",
        printed=r"\dot\psi = r,\quad \dot r \approx -\frac{1}{\tilde T}r + \tilde b u_0",
        derived=_tex(sp.Eq(sp.Symbol(r"\dot r"), derived)),
        verdict=verdict_of(-r / T + b * u_c, derived),
        note=NOTES("24"),
    )


def check_26() -> Equation:
    G, G_26, kr_wp = transfer_function()
    return Equation(
        "26",
        "transfer function of the compensated plant (24)",
        printed=r"G_p(s) = \frac{K_r}{\frac{s}{\omega_p}\left(\frac{s}{\omega_p} + 1\right)}",
        derived=r"\frac{\Psi(s)}{U_0(s)} = " + _tex(G),
        verdict="confirmed" if is_zero(G_26.subs(kr_wp) - G) else "erratum",
        note=NOTES("26"),
    )


def check_27() -> Equation:
    kr_wp = transfer_function()[2]
    printed = {K_r: T**2 * b, w_p: 1 / T}
    return Equation(
        "27",
        "K_r and omega_p",
        printed=r"K_r = \tilde T^2\tilde b,\quad \omega_n = 1/\tilde T",
        derived=_tex(sp.Eq(K_r, kr_wp[K_r])) + r",\quad " + _tex(sp.Eq(w_p, kr_wp[w_p])),
        verdict="confirmed" if all(is_zero(printed[k] - kr_wp[k]) for k in printed) else "erratum",
        note=NOTES("27"),
    )


def check_28() -> Equation:
    gains = scaled_gains()
    printed = {kp: kp_bar / K_r, kd: kd_bar / (K_r * w_p)}
    return Equation(
        "28",
        "PD gains by controller scaling",
        printed=_tex(sp.Eq(kp, printed[kp])) + r",\quad " + _tex(sp.Eq(kd, printed[kd])),
        derived=_tex(sp.Eq(kp, gains[kp])) + r",\quad " + _tex(sp.Eq(kd, gains[kd])),
        verdict="confirmed" if all(is_zero(printed[k] - gains[k]) for k in gains) else "erratum",
        note=NOTES("28"),
    )


def _matches_29(reading: str) -> bool:
    """(29) as printed equals the derivation under one meaning of b0, with zeta independent of
    u and omega_n proportional to u."""
    st, pr = self_tuning(reading), printed_29()
    same = all(is_zero(pr[k] - st[k]) for k in pr)
    return same and not st["zeta"].has(u) and is_zero(sp.diff(st["wn"] / u, u))


def check_29() -> Equation:
    """(29): printed = derived under the register's b0, not under every meaning: ambiguous."""
    st, pr = self_tuning(), printed_29()
    fits = {m: _matches_29(m) for m in FIXED_CHOICES["b0"]}
    verdict = (
        "erratum" if not fits[FIXED.b0] else "confirmed" if all(fits.values()) else "ambiguous"
    )
    P, veh = paper().nomoto38, wl3_model.wl3()
    return Equation(
        "29",
        "self-tuning MC-ADRC: b~, T~, kp, kd at speed u",
        printed=r"\tilde b = b_0\left(\frac{u}{u_0}\right)^2,\ \tilde T = T_0\frac{u_0}{u},\ "
        + _tex(sp.Eq(kp, pr["kp"]))
        + r",\ "
        + _tex(sp.Eq(kd, pr["kd"])),
        derived=(
            _tex(sp.Eq(kp, st["kp"]))
            + r",\ "
            + _tex(sp.Eq(kd, st["kd"]))
            + r";\ \text{closed loop}\ "
            + _tex(sp.Eq(sp.Poly(st["cl"], s).as_expr(), 0))
            + r",\ \zeta = "
            + _tex(st["zeta"])
            + r",\ \omega_n = "
            + _tex(st["wn"])
        ),
        verdict=verdict,
        note=NOTES(
            "29",
            b0_paper=P.b0,
            b0_ratio=P.K0 / P.T0,
            b0_19=P.K0 / P.T0 / veh.u0**2,
            u0=veh.u0,
        ),
    )


def gains_md() -> str:
    """kp, kd, zeta, omega_n of (29) for the gains of Tables 6 and 7 at three speeds."""
    st, P, veh = self_tuning(), paper(), wl3_model.wl3()
    f = sp.lambdify(
        (b0, T0, u0, u, kp_bar, kd_bar), (st["kp"], st["kd"], st["zeta"], st["wn"]), "math"
    )
    designs = {
        "Table 6 (MC-ADRC)": (P.table6.kp_bar, P.table6.kd_bar),
        "Table 7 (SPTOC)": (P.table7.kp_bar, P.table7.kd_bar),
    }
    n, u_0 = P.nomoto38, veh.u0
    rows = []
    for label, (kpb, kdb) in designs.items():
        for v in (0.5 * u_0, u_0, 2 * u_0):
            kp_, kd_, z_, w_ = f(n.b0, n.T0, u_0, v, kpb, kdb)
            rows.append(f"| {label} | {v:.2f} | {kp_:.3f} | {kd_:.3f} | {z_:.3f} | {w_:.3f} |")
    return NOTES("gains", b0=n.b0, T0=n.T0, u0=u_0, rows="\n".join(rows))


# --- laws handed to the code generator -------------------------------------------------------


def laws() -> list[Law]:
    st = self_tuning()
    return [
        Law(
            "sat",
            (x, limit),
            sat(x, limit),
            "(23), (33), (34)",
            "Saturation sat(x) = clip(x, -limit, limit) (the rudder limit delta_max in (23), "
            "(33), (34)).",
            domain=(("limit", 0.1, 1.0),),
        ),
        Law(
            "pd_u",
            (psi_e, r_hat, kp, kd),
            pd_law(),
            "(25), (34)",
            "PD law (25)/(34): u_0 = kp psi_e - kd r_hat.",
            domain=(("kp", 0.0, 30.0), ("kd", 0.0, 30.0)),
        ),
        Law(
            "compensated_rudder",
            (u_c, f_hat, b, delta_max),
            compensate(u_c),
            "(23), (33), (34)",
            "Disturbance-compensated rudder (23)/(33)/(34): delta = sat(u_c - f_hat/b, delta_max), "
            "u_c the PD (25) or RTOC (30) output, b = b~.",
            domain=(("b", 0.05, 1.0), ("delta_max", 0.1, 0.6)),
        ),
        Law(
            "self_tuning",
            (b0, T0, u0, u, kp_bar, kd_bar),
            (st["b"], st["T"], st["kp"], st["kd"]),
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


def build() -> Section:
    return Section(
        module="scaling",
        title="Model-compensation ADRC and controller scaling (Sec. III-A)",
        intro=NOTES("intro"),
        equations=[check_19(), check_24(), check_26(), check_27(), check_28(), check_29()],
        laws=laws(),
        extra_md=gains_md(),
    )
