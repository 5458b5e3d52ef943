"""Time-optimal heading control of the first-order Nomoto model: Sec. II-B, eqs. (8)-(17), (39).

Everything is derived from the problem (8) (itself from the Nomoto model (4)) and the
Hamiltonian (9): the costates by ``dsolve``, the minimising control, the phase loci by solving
the state equations under constant rudder and eliminating t, the switching curves, and the
closed-form minimum time (one switch) from any state. The paper's printed forms are compared
with these. The stop box of (39) is the reading ``FIXED.stop_box`` of ``sptoc/readings.py``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import sympy as sp

from sptoc.derivations import nomoto, wl3_model
from sptoc.derivations.codegen import Law, log1p
from sptoc.derivations.record import Equation, Notes, Section, is_zero, verdict_of
from sptoc.paper import paper
from sptoc.readings import FIXED

NOTES = Notes("toc")

t = sp.Symbol("t", real=True)
K, T, dmax = sp.symbols("K T delta_max", positive=True)
psi, r, delta, psi_e, x1, x2 = sp.symbols("psi r delta psi_e x1 x2", real=True)
lam1, lam2, C1, C2 = sp.symbols("lam1 lam2 C1 C2", real=True)
x10, x20, C3, C4 = sp.symbols("x_10 x_20 C_3' C_4'", real=True)
psi_e0, r0 = sp.symbols("psi_e0 r0", real=True)
psi_tol, r_tol = sp.symbols("psi_tol r_tol", positive=True)
p = sp.Symbol("p", positive=True)  # a positive magnitude, to test each sign branch exactly
rdot = sp.Symbol("rdot")

_NAMES = {
    lam1: r"\lambda_1",
    lam2: r"\lambda_2",
    dmax: r"\delta_{\max}",
    psi_e0: r"\psi_{e0}",
    r0: r"r_0",
    psi_tol: r"\psi_{tol}",
    r_tol: r"r_{tol}",
}


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def _display(e):
    """A readable form of a locus for the docs: the log-free terms collected and cancelled."""
    terms = sp.Add.make_args(sp.expand(e, deep=False, log=False))
    logs = [a for a in terms if a.has(sp.log)]
    return sp.Add(sp.cancel(sp.Add(*(a for a in terms if not a.has(sp.log)))), *logs)


def _log_normal(e):
    """Logs with their arguments in cancelled form, then split (all arguments here are
    positive): a canonical form in which two ways of writing the same logarithm cancel."""
    return sp.expand_log(e.replace(sp.log, lambda a: sp.log(sp.cancel(sp.together(a)))), force=True)


def _same_function(f, g, var, at) -> bool:
    """Exact check that f == g as functions of ``var``: equal derivatives (logs differentiate
    to rational functions, so no branch of a logarithm is involved) and equal values at ``at``."""
    return is_zero(sp.cancel(sp.diff(f - g, var))) and is_zero((f - g).subs(var, at))


def _on_each_branch(f, g, var) -> bool:
    """f == g for var > 0 and for var < 0 (as functions of |var|, equal at 0)."""
    return all(_same_function(f.subs(var, k * p), g.subs(var, k * p), p, 0) for k in (1, -1))


def to_log1p(e):
    """ln(1 + x) -> log1p(x), the accurate form for the generated code."""
    return e.replace(sp.log, lambda a: log1p(a - 1))


def _sci_tex(x: float) -> str:
    """5e-3 -> 5\\cdot10^{-3} (the paper's way of printing the tolerances of (39))."""
    mantissa, exponent = f"{x:.0e}".split("e")
    return rf"{mantissa}\cdot10^{{{int(exponent)}}}"


# --- (4) -> (8) -> (9)-(12): the problem and the necessary conditions ------------------------


def nomoto_rdot() -> sp.Expr:
    """(4) solved for rdot: (K delta - r)/T."""
    return sp.solve(sp.Eq(T * rdot + r, K * delta), rdot)[0]


def state_equations() -> sp.Matrix:
    """(8): x1 = psi_d - psi (psi_d constant), x2 = r: x1' = -r, x2' = rdot of (4)."""
    return sp.Matrix([-x2, nomoto_rdot().subs(r, x2)])


def hamiltonian() -> sp.Expr:
    """(9): running cost 1 (J = t_f) plus lambda^T f."""
    return sp.expand(1 + (sp.Matrix([lam1, lam2]).T * state_equations())[0])


def costate_rhs() -> sp.Matrix:
    """(10): lambda' = -dH/dx."""
    H = hamiltonian()
    return sp.Matrix([-sp.diff(H, x1), -sp.diff(H, x2)])


@functools.cache
def costates() -> sp.Matrix:
    """(11) derived: ``dsolve`` of (10), its constants renamed to the paper's (lambda1 = C1,
    C2 the coefficient of e^{t/T})."""
    L1, L2 = sp.Function("lambda1"), sp.Function("lambda2")
    rhs = costate_rhs().subs({lam1: L1(t), lam2: L2(t)})
    sol = sp.dsolve([sp.Eq(L1(t).diff(t), rhs[0]), sp.Eq(L2(t).diff(t), rhs[1])], [L1(t), L2(t)])
    l1_ds, l2_ds = sol[0].rhs, sol[1].rhs
    ds_consts = sorted(((l1_ds + l2_ds).free_symbols - {t, T}), key=lambda s: s.name)
    rename = sp.solve([l1_ds - C1, l2_ds.coeff(sp.exp(t / T)) - C2], ds_consts, dict=True)[0]
    return sp.Matrix([l1_ds, l2_ds]).subs(rename)


def costates_printed() -> sp.Matrix:
    """(11) as printed."""
    return sp.Matrix([C1, -C1 * T + C2 * sp.exp(t / T)])


def minimising_control() -> sp.Expr:
    """(12) derived: H is affine in delta, so its minimum over |delta| <= delta_max is
    -delta_max sgn(dH/ddelta)."""
    dH = sp.diff(hamiltonian(), delta)
    assert sp.diff(dH, delta) == 0  # dH/ddelta = lambda2 K/T does not involve delta
    return -dmax * sp.sign(dH)


# --- (13)-(17): phase loci, switching curves, the feedback law --------------------------------


@functools.cache
def state_solution(u):
    """x1(t), x2(t) of (8) under the constant rudder u from (x_10, x_20), by dsolve."""
    f1, f2 = sp.Function("x1"), sp.Function("x2")
    sol = sp.dsolve(
        [sp.Eq(f1(t).diff(t), -f2(t)), sp.Eq(f2(t).diff(t), -f2(t) / T + K * u / T)],
        [f1(t), f2(t)],
        ics={f1(0): x10, f2(0): x20},
    )
    return sol[0].rhs, sol[1].rhs


@functools.cache
def locus(u):
    """The phase locus under constant rudder u: x1 as a function of x2 (t eliminated)."""
    x1t, x2t = state_solution(u)
    (t_of_x2,) = sp.solve(sp.Eq(x2, x2t), t)
    return x1t.subs(t, t_of_x2)


def locus_13_printed():
    """(13) as printed, solved for x1 (C3' = x20 - K delta_max, C4' = x10/T - x20)."""
    x1_13 = sp.solve(x1 / T - x2 - K * dmax * sp.log((x2 - K * dmax) / C3) - C4, x1)[0]
    return x1_13.subs({C3: x20 - K * dmax, C4: x10 / T - x20})


AT_ORIGIN = {x10: 0, x20: 0}


def l1():
    """(14): the +delta_max locus through the origin (used for x2 <= 0)."""
    return locus(dmax).subs(AT_ORIGIN)


def l2():
    """The -delta_max locus through the origin (used for x2 >= 0)."""
    return locus(-dmax).subs(AT_ORIGIN)


def l1_printed():
    """(14) as printed, solved for x1."""
    return sp.solve(x1 - T * x2 - K * T * dmax * sp.log(1 - x2 / (K * dmax)), x1)[0]


def l_T():
    """(15) derived: l1 for x2 <= 0, l2 for x2 >= 0."""
    return sp.Piecewise((l1(), x2 <= 0), (l2(), True))


def l_T_printed():
    """(15) as printed, one line."""
    return T * x2 - K * T * dmax * sp.sign(x2) * sp.log(1 + sp.Abs(x2) / (K * dmax))


def f_T(r_=r, K_=K, T_=T, dmax_=dmax):
    """f_T of (17) as printed (checked equal to -l_T by :func:`check_17`); RTOC (31) uses it."""
    return -T_ * r_ + sp.sign(r_) * K_ * T_ * dmax_ * sp.log(1 + sp.Abs(r_) / (K_ * dmax_))


def sigma():
    """The TOC switching function psi_e + f_T(r) (sgn of it is the rudder of (17))."""
    return psi_e + f_T()


def stop_box(reading: str = FIXED.stop_box):
    """The stop condition of (39) (``FIXED.stop_box``): with or without absolute values."""
    if reading == "absolute":
        return sp.And(sp.Abs(psi_e) <= psi_tol, sp.Abs(r) <= r_tol)
    return {"printed": sp.And(psi_e <= psi_tol, r <= r_tol)}[reading]


def toc_39(reading: str = FIXED.stop_box):
    """(39): rudder 0 inside the stop box, else delta_max sgn(psi_e + f_T(r)) (17)."""
    return sp.Piecewise((0, stop_box(reading)), (dmax * sp.sign(sigma()), True))


# --- the closed-form minimum time (one switch) -------------------------------------------------


@dataclass(frozen=True)
class MinimumTime:
    """The closed-form minimum time of (8) and what the docs show of its derivation."""

    reach: sp.Expr  # the reach condition in w (= 0)
    quadratic: sp.Expr  # the same as a quadratic in w (= 0)
    t1: sp.Expr  # switch time from (a, b) in S+
    t2: sp.Expr  # second arc
    r_s: sp.Expr  # rate at the switch
    psi_s: sp.Expr  # heading error at the switch
    rest_ln: tuple  # (t_switch, t_f) from rest, with ln
    rest: tuple  # the same with log1p (generated)
    state: tuple  # (t_switch, t_f) from any state (psi_e0, r0) (generated)
    switch_state: tuple  # (psi_e, r) at the switch from any state (generated)
    rest_switch_state: tuple  # (psi_e, r) at the switch from rest


@functools.cache
def minimum_time() -> MinimumTime:
    """Closed-form minimum time of (8) with one switch, derived from the state solution.

    From a state (a, b) in S+ the first arc is +delta_max until the state reaches l2, then
    -delta_max along l2 to the origin. With z = e^{t1/T} = w e^c, c = (a - T b)/(K delta_max T),
    the reach condition becomes the quadratic w^2 - 2 w + q = 0, q = (1 - b/(K delta_max)) e^{-c}.
    """
    a, b = sp.symbols("a b", real=True)
    w, q = sp.symbols("w q", positive=True)
    s = sp.Symbol("s", nonnegative=True)  # s = sqrt(1 - q)
    kd = K * dmax
    x1t, x2t = (e.subs({x10: a, x20: b}) for e in state_solution(dmax))
    c = (a - T * b) / (kd * T)
    beta = 1 - b / kd
    # the +dmax arc meets l2 at t1 = T ln(w e^c) iff w = 2 - q/w (checked identically)
    reach_w = (x1t - l2().subs(x2, x2t)).subs(t, T * sp.log(w * sp.exp(c)))
    reach_form = kd * T * (sp.log(2 - beta * sp.exp(-c) / w) - sp.log(w))
    assert is_zero(_log_normal(reach_w - reach_form))
    quad = sp.expand(w * (w - (2 - q / w)))
    roots = sp.solve(quad, w)
    assert {sp.simplify(x - 1) for x in roots} == {sp.sqrt(1 - q), -sp.sqrt(1 - q)}
    # x2 at the switch = K dmax (1 - q/w) >= 0 (on l2, not on its x2 < 0 continuation) iff
    # w >= q: with q = 1 - s^2, w+ - q = s (1 + s) >= 0 and w- - q = -s (1 - s) <= 0 (s <= 1).
    on_s = {q: 1 - s**2}
    assert is_zero((1 + s) - q.subs(on_s) - s * (1 + s))
    assert is_zero((1 - s) - q.subs(on_s) + s * (1 - s))
    w_plus = 1 + s
    x2s = sp.factor(kd * (1 - q.subs(on_s) / w_plus))
    assert is_zero(x2s - kd * s)
    x1s = sp.expand_log(l2().subs(x2, x2s), force=True)
    assert is_zero(_log_normal(x1s - kd * T * (s - sp.log(1 + s))))
    x1s = kd * T * (s - sp.log(1 + s))
    # second arc: -dmax from x2s until x2 = 0: t2 = T ln(1 + s)
    (t2,) = sp.solve(state_solution(-dmax)[1].subs(x20, x2s), t)
    assert is_zero(_log_normal(t2 - T * sp.log(1 + s)))
    t2 = T * sp.log(1 + s)
    t1 = T * c + T * sp.log(w_plus)  # T ln z = T (c + ln w)
    # any state: mirror S- onto S+ with the sign of the first arc (the problem is odd)
    sigma0 = psi_e0 + to_log1p(f_T(r0, K, T, dmax))
    arc = sp.Piecewise((1, sigma0 > 0), (-1, sigma0 < 0), (-sp.sign(r0), True))
    mirror = {a: arc * psi_e0, b: arc * r0}
    # 1 - q >= 0 on S+; the Max only absorbs round-off for states on l_T
    s_state = sp.sqrt(sp.Max(0, 1 - (beta * sp.exp(-c)).subs(mirror)))
    rest = {a: psi_e0, b: 0}
    s_rest = sp.sqrt(1 - sp.exp(-c.subs(rest)))
    rest_ln = tuple(e.subs(rest).subs(s, s_rest) for e in (t1, t1 + t2))
    return MinimumTime(
        reach=kd * T * (sp.log(2 - q / w) - sp.log(w)),
        quadratic=quad,
        t1=t1,
        t2=t2,
        r_s=x2s,
        psi_s=x1s,
        rest_ln=rest_ln,
        rest=tuple(to_log1p(e) for e in rest_ln),
        state=tuple(to_log1p(e).subs(mirror).subs(s, s_state) for e in (t1, t1 + t2)),
        switch_state=tuple(arc * to_log1p(e).subs(s, s_state) for e in (x1s, x2s)),
        rest_switch_state=tuple(e.subs(s, s_rest) for e in (x1s, x2s)),
    )


# --- checks: one Equation record per printed form ------------------------------------------


def check_8() -> Equation:
    printed = sp.Matrix([-x2, -x2 / T + K / T * delta])
    derived = state_equations()
    return Equation(
        "8",
        "state equations of the time-optimal problem, from the Nomoto model (4)",
        printed=r"\dot x_1 = -x_2,\quad \dot x_2 = -\frac{1}{T}x_2 + \frac{K}{T}\delta,\quad "
        r"|\delta| \le \delta_{\max}",
        derived=_tex(sp.Eq(sp.Matrix([sp.Symbol(r"\dot x_1"), sp.Symbol(r"\dot x_2")]), derived)),
        verdict=verdict_of(printed, derived),
        note=NOTES("8"),
    )


def check_9() -> Equation:
    printed = 1 - lam1 * x2 + lam2 * (-x2 / T + K / T * delta)
    return Equation(
        "9",
        "Hamiltonian",
        printed=_tex(printed),
        derived=_tex(hamiltonian()),
        verdict=verdict_of(printed, hamiltonian()),
        note=NOTES("9"),
    )


def check_10() -> Equation:
    printed = sp.Matrix([0, lam1 + lam2 / T])
    derived = costate_rhs()
    lhs = sp.Matrix([sp.Symbol(r"\dot\lambda_1"), sp.Symbol(r"\dot\lambda_2")])
    return Equation(
        "10",
        "costate equations",
        printed=_tex(printed),
        derived=_tex(sp.Eq(lhs, derived)),
        verdict=verdict_of(printed, derived),
        note=NOTES("10"),
    )


def check_11() -> Equation:
    """(11): dsolve of (10) is the printed family, and the printed form satisfies (10)."""
    printed, derived = costates_printed(), costates()
    residual = sp.Matrix([printed[0].diff(t), printed[1].diff(t)]) - costate_rhs().subs(
        {lam1: printed[0], lam2: printed[1]}
    )
    return Equation(
        "11",
        "costates",
        printed=_tex(printed),
        derived=_tex(derived),
        verdict="confirmed" if is_zero(printed - derived) and is_zero(residual) else "erratum",
        note=NOTES("11"),
    )


def check_12() -> Equation:
    """(12): the printed piecewise control equals -delta_max sgn(dH/ddelta) on each sign."""
    printed = sp.Piecewise((dmax, lam2 < 0), (-dmax, lam2 > 0))
    derived = minimising_control()
    ok = all(printed.subs(lam2, k * p) == derived.subs(lam2, k * p) for k in (1, -1))
    return Equation(
        "12",
        "the control that minimises H",
        printed=_tex(printed),
        derived=_tex(sp.Eq(sp.Symbol(r"\delta^*"), derived)),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("12"),
    )


def check_13() -> Equation:
    derived = locus(dmax)
    return Equation(
        "13",
        "phase locus under delta = +delta_max",
        printed=r"\frac{1}{T}x_1 - x_2 - K\delta_{\max}\ln\frac{x_2 - K\delta_{\max}}{C'_3} = C'_4,"
        r"\quad C'_3 = x_{20} - K\delta_{\max},\ C'_4 = \frac{x_{10}}{T} - x_{20}",
        derived=_tex(sp.Eq(x1, _display(derived))),
        verdict="confirmed" if _same_function(derived, locus_13_printed(), x2, x20) else "erratum",
        note=NOTES("13"),
    )


def check_14() -> Equation:
    return Equation(
        "14",
        "switching curve l1 (reaches the origin under +delta_max, x2 <= 0)",
        printed=r"x_1 - Tx_2 - KT\delta_{\max}\ln\left(1 - \frac{x_2}{K\delta_{\max}}\right) = 0,"
        r"\quad x_2 \le 0",
        derived=_tex(sp.Eq(x1, _display(l1()))),
        verdict="confirmed" if _same_function(l1(), l1_printed(), x2, 0) else "erratum",
        note=NOTES("14"),
    )


def check_15() -> Equation:
    derived = l_T()
    return Equation(
        "15",
        "complete switching curve l_T = l1 U l2",
        printed=_tex(sp.Eq(x1, l_T_printed())),
        derived=_tex(sp.Eq(x1, sp.Piecewise(*((_display(v), c) for v, c in derived.args)))),
        verdict="confirmed" if _on_each_branch(derived, l_T_printed(), x2) else "erratum",
        note=NOTES("15"),
    )


def check_16() -> Equation:
    """(16): S+ = {sigma > 0}: at rest with psi_e > 0 sigma is positive."""
    return Equation(
        "16",
        "TOC law by regions",
        printed=r"\delta_{TC} = \delta_{\max}\ \text{on}\ S^+\cup l_1,\quad "
        r"-\delta_{\max}\ \text{on}\ S^-\cup l_2",
        derived=r"S^\pm = \{\pm(\psi_e + f_T(r)) > 0\}",
        verdict="confirmed" if sigma().subs({psi_e: p, r: 0}).is_positive else "erratum",
        note=NOTES("16"),
    )


def check_17() -> Equation:
    """(17): f_T = -l_T on each branch, and sigma is constant along the braking arcs."""
    derived = -l_T().subs(x2, r)  # sigma = psi_e - l_T(r) = psi_e + f_T(r)
    # r = k p, so d sigma/dr = (d sigma/dp)/k; rudder -k dmax (braking); psi_e' = -r
    rate = state_equations()[1]
    dsigma = [
        sp.cancel(
            sp.diff(sigma().subs(r, k * p), p) / k * rate.subs({x2: k * p, delta: -k * dmax})
            + sp.diff(sigma(), psi_e) * (-k * p)
        )
        for k in (1, -1)
    ]
    shown = sp.Piecewise(*((_display(-v.subs(x2, r)), c.subs(x2, r)) for v, c in l_T().args))
    ok = _on_each_branch(derived, f_T(), r) and all(v == 0 for v in dsigma)
    return Equation(
        "17",
        "TOC law delta = delta_max sgn(psi_e + f_T(r)), f_T = -l_T",
        printed=_tex(sp.Eq(sp.Function("f_T")(r), f_T())),
        derived=_tex(sp.Eq(sp.Function("f_T")(r), shown)),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("17"),
    )


def check_39() -> Equation:
    """(39): the stop box as printed (no absolute values) against the register's reading."""
    tol = paper().stop39
    psi_tol_tex, r_tol_tex = _sci_tex(tol.psi_tol_deg), _sci_tex(tol.r_tol_deg_s)
    chosen = toc_39()
    return Equation(
        "39",
        "TOC with the relaxed stopping condition",
        printed=rf"\delta_{{TC}} = 0\ \text{{if}}\ \psi_e \le {psi_tol_tex}{{}}^\circ\ \&\ "
        rf"r \le {r_tol_tex}{{}}^\circ/\text{{s}},\ \text{{else}}\ "
        r"\delta_{\max}\,\mathrm{sgn}(\psi_e + f(r))",
        derived=_tex(sp.Eq(sp.Symbol(r"\delta_{TC}"), chosen)),
        verdict="confirmed" if chosen == toc_39("printed") else "ambiguous",
        note=NOTES("39", psi_tol=psi_tol_tex, r_tol=r_tol_tex),
    )


# --- prose with the closed form and the Sec. IV-A numbers ------------------------------------


def closed_form_md() -> str:
    mt = minimum_time()
    return NOTES(
        "closed-form",
        reach=_tex(mt.reach),
        quadratic=_tex(sp.Eq(mt.quadratic, 0)),
        t1=_tex(mt.t1),
        t2=_tex(mt.t2),
        r_s=_tex(mt.r_s),
        psi_s=_tex(mt.psi_s),
        t_switch=_tex(mt.rest_ln[0]),
        t_f=_tex(mt.rest_ln[1]),
    )


def unrounded_KT() -> tuple[float, float]:
    """K0, T0 of the WL-3 from (38) at u0 (vehicle file), to the 6 digits the table shows."""
    veh = wl3_model.wl3()
    yo = nomoto.yaw_only()
    at = {**wl3_model.vehicle_values(veh), wl3_model.u: veh.u0}
    return round(float(yo["K"].subs(at)), 6), round(float(yo["T"].subs(at)), 6)


def section_iv_a_md() -> str:
    """Sec. IV-A numbers from the closed form, beside the paper's."""
    mt, P, veh = minimum_time(), paper(), wl3_model.wl3()
    f = sp.lambdify((psi_e0, K, T, dmax), (*mt.rest, *mt.rest_switch_state), "math")
    a, d = math.radians(P.toc_nomoto.step_deg), veh.delta_max
    values = {}
    for prefix, (k, tt) in (("p", (P.nomoto38.K0, P.nomoto38.T0)), ("u", unrounded_KT())):
        t1, tf, xs, rs = f(a, k, tt, d)
        band = 0.02 * a  # the 2 % band is reached on l2 (psi_e decreases monotonically there)
        y = float(sp.nsolve(sp.Symbol("y") - sp.log(1 + sp.Symbol("y")) - band / (k * d * tt), 1))
        values.update(
            {
                f"{prefix}_t1": t1,
                f"{prefix}_psi": math.degrees(xs),
                f"{prefix}_r": math.degrees(rs),
                f"{prefix}_adj": tf - tt * math.log(1 + y),
                f"{prefix}_tf": tf,
            }
        )
    tn = P.toc_nomoto
    dpsi = abs(values["u_psi"] - tn.psi_e_deg)
    return NOTES(
        "section-iv-a",
        step=tn.step_deg,
        dmax=math.degrees(d),
        K_paper=P.nomoto38.K0,
        T_paper=P.nomoto38.T0,
        K_38=unrounded_KT()[0],
        T_38=unrounded_KT()[1],
        ts_ms=tn.ts * 1e3,
        paper_t1=tn.first_reversal_s,
        paper_psi=tn.psi_e_deg,
        paper_r=tn.r_deg_s,
        paper_adj=tn.adjusting_time_s,
        dt_ms=abs(values["u_t1"] - tn.first_reversal_s) * 1e3,
        dr=abs(values["u_r"] - tn.r_deg_s),
        dadj_ms=abs(values["u_adj"] - tn.adjusting_time_s) * 1e3,
        dpsi=dpsi,
        dpsi_ms=dpsi / values["u_r"] * 1e3,
        **values,
    )


# --- laws handed to the code generator -------------------------------------------------------

_KTD = (("r", -2.0, 2.0), ("K", 0.05, 1.0), ("T", 0.2, 2.0), ("delta_max", 0.1, 0.6))


def laws() -> list[Law]:
    mt = minimum_time()
    kt = (("K", 0.05, 1.0), ("T", 0.2, 2.0))
    return [
        Law(
            "nomoto_rhs",
            (r, delta, K, T),
            (r, nomoto_rdot()),
            "(4)",
            "First-order Nomoto model (4) in state form: (dpsi/dt, dr/dt) = (r, (K delta - r)/T).",
            domain=kt,
        ),
        Law(
            "hamiltonian",
            (x2, delta, lam1, lam2, K, T),
            hamiltonian(),
            "(9)",
            "Hamiltonian (9) of the time-optimal problem (8): H = 1 - lam1 x2 + lam2 (-x2 + K "
            "delta)/T.",
            domain=kt,
        ),
        Law(
            "costates",
            (t, C1, C2, T),
            tuple(costates_printed()),
            "(11)",
            "Costates (11), the solution of (10): lam1 = C1, lam2 = -C1 T + C2 exp(t/T).",
            domain=(("t", 0.0, 5.0), ("T", 0.2, 2.0)),
        ),
        Law(
            "f_T",
            (r, K, T, dmax),
            to_log1p(f_T()),
            "(17)",
            "f_T(r) of (17) = -l_T(r) of (15): -T r + sgn(r) K T delta_max ln(1 + |r|/(K "
            "delta_max)).",
            domain=_KTD,
        ),
        Law(
            "switching_curve",
            (r, K, T, dmax),
            to_log1p(l_T_printed().subs(x2, r)),
            "(15)",
            "Time-optimal switching curve l_T (15): the heading error psi_e = x1 on l_T at rate "
            "r = x2.",
            domain=_KTD,
        ),
        Law(
            "toc_rudder",
            (psi_e, r, K, T, dmax, psi_tol, r_tol),
            to_log1p(toc_39()),
            "(17), (39)",
            "TOC rudder (17) with the relaxed stop (39) read with absolute values: 0 if |psi_e| <= "
            "psi_tol and |r| <= r_tol, else delta_max sgn(psi_e + f_T(r)).",
            domain=_KTD + (("psi_tol", 0.0, 1.0), ("r_tol", 0.0, 1.0)),
        ),
        Law(
            "toc_times",
            (psi_e0, K, T, dmax),
            mt.rest,
            "(8), Sec. IV-A",
            "Minimum time of (8) from rest (psi_e0 > 0, r0 = 0) to the origin: (t_switch, t_f), "
            "t_switch = psi_e0/(K delta_max) + T ln(1 + sqrt(1 - exp(-c))), c = psi_e0/(K "
            "delta_max T), t_f = t_switch + T ln(1 + sqrt(1 - exp(-c))). Valid for psi_e0 > 0 "
            "only: callers pass |psi_e0| (the problem is odd in the state).",
            domain=(("psi_e0", 1e-3, 3.0),) + _KTD[1:],
        ),
        Law(
            "toc_times_from_state",
            (psi_e0, r0, K, T, dmax),
            mt.state,
            "(8), (16)",
            "Minimum time of (8) from any state (psi_e0, r0) to the origin: (t_switch, t_f). The "
            "first arc is a delta_max, a = sgn(psi_e0 + f_T(r0)) (on l_T, where that is 0, a = "
            "-sgn(r0): the arc along l_T, as in (16)); with c = a (psi_e0 - T r0)/(K delta_max T), "
            "q = (1 - a r0/(K delta_max)) exp(-c) and s = sqrt(1 - q): t_switch = T c + T ln(1 + "
            "s), t_f = t_switch + T ln(1 + s). On l_T there is no reversal (s = 0, t_switch = "
            "t_f).",
            domain=(("psi_e0", -2.0, 2.0), ("r0", -0.5, 0.5)) + _KTD[1:],
        ),
        Law(
            "toc_switch_state",
            (psi_e0, r0, K, T, dmax),
            mt.switch_state,
            "(8), (15)",
            "State (psi_e_s, r_s) of the time-optimal trajectory from (psi_e0, r0) at its rudder "
            "reversal (on l_T): r_s = a K delta_max s, psi_e_s = a K T delta_max (s - ln(1 + s)), "
            "a = +-1 the sign of the first arc, s = sqrt(1 - q) as in toc_times_from_state.",
            domain=(("psi_e0", -2.0, 2.0), ("r0", -0.5, 0.5)) + _KTD[1:],
        ),
    ]


def build() -> Section:
    return Section(
        module="toc",
        title="Time-optimal control of the Nomoto model (Sec. II-B)",
        intro=NOTES("intro"),
        equations=[
            check_8(),
            check_9(),
            check_10(),
            check_11(),
            check_12(),
            check_13(),
            check_14(),
            check_15(),
            check_16(),
            check_17(),
            check_39(),
        ],
        laws=laws(),
        extra_md=closed_form_md() + "\n\n" + section_iv_a_md(),
    )
