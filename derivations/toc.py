"""Time-optimal heading control of the first-order Nomoto model: Sec. II-B, eqs. (8)-(17), (39).

Everything is derived from the problem (8) (itself from the Nomoto model (4)) and the
Hamiltonian (9): the costates by ``dsolve``, the minimising control, the phase loci by solving
the state equations under constant rudder and eliminating t, the switching curves, and the
closed-form minimum time (one switch) from any state. The paper's printed forms are compared
with these.
"""

from __future__ import annotations

import math

import sympy as sp
from sptoc.derivations.codegen import Law, log1p
from sptoc.derivations.record import Equation, Section, is_zero, verdict_of

t = sp.Symbol("t", real=True)
K, T, dmax = sp.symbols("K T delta_max", positive=True)
psi, r, delta, psi_e, x1, x2 = sp.symbols("psi r delta psi_e x1 x2", real=True)
lam1, lam2, C1, C2 = sp.symbols("lam1 lam2 C1 C2", real=True)
x10, x20, C3, C4 = sp.symbols("x_10 x_20 C_3' C_4'", real=True)
psi_e0, r0 = sp.symbols("psi_e0 r0", real=True)
psi_tol, r_tol = sp.symbols("psi_tol r_tol", positive=True)
p = sp.Symbol("p", positive=True)  # a positive magnitude, to test each sign branch exactly

_NAMES = {
    lam1: r"\lambda_1",
    lam2: r"\lambda_2",
    dmax: r"\delta_{\max}",
    psi_e0: r"\psi_{e0}",
    r0: r"r_0",
    psi_tol: r"\psi_{tol}",
    r_tol: r"r_{tol}",
}

#: Nomoto parameters for the numbers table: the paper's rounded K0, T0 (Sec. IV), and the
#: unrounded values that (38) gives with rho = 1025 kg/m^3 and u0 = 1.04 m/s (see
#: sptoc/vehicles/wl3.toml and derivations/nomoto.py).
PAPER_KT = (0.194, 0.695)
UNROUNDED_KT = (0.193935, 0.695285)
#: Sec. IV-A: delta_max = 24 deg, a 30 deg step from rest; the paper's reported numbers.
STEP_DEG, DMAX_DEG = 30.0, 24.0
PAPER_SWITCH_S, PAPER_SWITCH_PSI_DEG, PAPER_SWITCH_R_DEG_S = 6.927, 0.997, 4.654
PAPER_ADJUST_S = 7.026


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


def to_log1p(e):
    """ln(1 + x) -> log1p(x), the accurate form for the generated code."""
    return e.replace(sp.log, lambda a: log1p(a - 1))


def f_T_of(r_, K_, T_, dmax_):
    """f_T of (17) as printed (confirmed in build() to equal -l_T); other derivations use it."""
    return -T_ * r_ + sp.sign(r_) * K_ * T_ * dmax_ * sp.log(1 + sp.Abs(r_) / (K_ * dmax_))


def _state_solution(u):
    """x1(t), x2(t) of (8) under the constant rudder u from (x_10, x_20), by dsolve."""
    f1, f2 = sp.Function("x1"), sp.Function("x2")
    sol = sp.dsolve(
        [sp.Eq(f1(t).diff(t), -f2(t)), sp.Eq(f2(t).diff(t), -f2(t) / T + K * u / T)],
        [f1(t), f2(t)],
        ics={f1(0): x10, f2(0): x20},
    )
    return sol[0].rhs, sol[1].rhs


def _locus(u):
    """The phase locus under constant rudder u: x1 as a function of x2 (t eliminated)."""
    x1t, x2t = _state_solution(u)
    (t_of_x2,) = sp.solve(sp.Eq(x2, x2t), t)
    return x1t.subs(t, t_of_x2)


def build() -> Section:
    eqs: list[Equation] = []

    # --- (4) -> (8): the state equations ---------------------------------------------------------
    nomoto = sp.Eq(T * sp.Symbol("rdot") + r, K * delta)
    rdot = sp.solve(nomoto, sp.Symbol("rdot"))[0]
    # x1 = psi_d - psi (psi_d constant), x2 = r:  x1' = -psi' = -r,  x2' = r'
    f_derived = sp.Matrix([-x2, rdot.subs(r, x2)])
    f_printed = sp.Matrix([-x2, -x2 / T + K / T * delta])
    eqs.append(
        Equation(
            "8",
            "state equations of the time-optimal problem, from the Nomoto model (4)",
            printed=r"\dot x_1 = -x_2,\quad \dot x_2 = -\frac{1}{T}x_2 + \frac{K}{T}\delta,\quad "
            r"|\delta| \le \delta_{\max}",
            derived=_tex(
                sp.Eq(sp.Matrix([sp.Symbol(r"\dot x_1"), sp.Symbol(r"\dot x_2")]), f_derived)
            ),
            verdict=verdict_of(f_printed, f_derived),
            note="With $x_1 = \\psi_e = \\psi_d - \\psi$ (constant $\\psi_d$) and $x_2 = r$, "
            "$\\dot x_1 = -r$ and (4) solved for $\\dot r$ give exactly the printed system.",
        )
    )

    # --- (9) Hamiltonian -------------------------------------------------------------------------
    lam = sp.Matrix([lam1, lam2])
    H = sp.expand(1 + (lam.T * f_derived)[0])  # running cost 1 (J = t_f) plus lambda^T f
    H_printed = 1 - lam1 * x2 + lam2 * (-x2 / T + K / T * delta)
    eqs.append(
        Equation(
            "9",
            "Hamiltonian",
            printed=_tex(H_printed),
            derived=_tex(H),
            verdict=verdict_of(H_printed, H),
            note="$H = L + \\lambda^T f$ with the running cost $L = 1$ of $J = t_f$.",
        )
    )

    # --- (10) costate equations ------------------------------------------------------------------
    costate_rhs = sp.Matrix([-sp.diff(H, x1), -sp.diff(H, x2)])
    costate_printed = sp.Matrix([0, lam1 + lam2 / T])
    eqs.append(
        Equation(
            "10",
            "costate equations",
            printed=_tex(costate_printed),
            derived=_tex(
                sp.Eq(
                    sp.Matrix([sp.Symbol(r"\dot\lambda_1"), sp.Symbol(r"\dot\lambda_2")]),
                    costate_rhs,
                )
            ),
            verdict=verdict_of(costate_printed, costate_rhs),
            note="$\\dot\\lambda = -\\partial H/\\partial x$.",
        )
    )

    # --- (11) their solution by dsolve -----------------------------------------------------------
    L1, L2 = sp.Function("lambda1"), sp.Function("lambda2")
    sol = sp.dsolve(
        [
            sp.Eq(L1(t).diff(t), costate_rhs[0].subs({lam1: L1(t), lam2: L2(t)})),
            sp.Eq(L2(t).diff(t), costate_rhs[1].subs({lam1: L1(t), lam2: L2(t)})),
        ],
        [L1(t), L2(t)],
    )
    l1_ds, l2_ds = sol[0].rhs, sol[1].rhs
    # dsolve's constants, renamed to the paper's: lambda1 = C1 and C2 the coefficient of e^{t/T}
    ds_consts = sorted(((l1_ds + l2_ds).free_symbols - {t, T}), key=lambda s: s.name)
    rename = sp.solve([l1_ds - C1, l2_ds.coeff(sp.exp(t / T)) - C2], ds_consts, dict=True)[0]
    lam_derived = sp.Matrix([l1_ds, l2_ds]).subs(rename)
    lam_printed = sp.Matrix([C1, -C1 * T + C2 * sp.exp(t / T)])
    residual = sp.Matrix([lam_printed[0].diff(t), lam_printed[1].diff(t)]) - costate_rhs.subs(
        {lam1: lam_printed[0], lam2: lam_printed[1]}
    )
    eqs.append(
        Equation(
            "11",
            "costates",
            printed=_tex(lam_printed),
            derived=_tex(lam_derived),
            verdict=(
                "confirmed"
                if is_zero(lam_printed - lam_derived) and is_zero(residual)
                else "erratum"
            ),
            note="`dsolve` of (10) gives the printed family once its two constants are renamed "
            "($\\lambda_1 = C_1$, $C_2$ the coefficient of $e^{t/T}$); the printed form also "
            "satisfies (10) identically. $\\dot\\lambda_2 = (C_2/T)e^{t/T}$ has the constant "
            "sign of $C_2$, so $\\lambda_2$ is monotone and changes sign at most once: at most "
            "one rudder reversal.",
        )
    )

    # --- (12) the minimising control -------------------------------------------------------------
    dH = sp.diff(H, delta)  # H is affine in delta: dH/ddelta = lambda2 K/T does not involve delta
    assert sp.diff(dH, delta) == 0
    delta_star = -dmax * sp.sign(dH)  # the minimum of an affine function over [-dmax, dmax]
    law12 = sp.Piecewise((dmax, lam2 < 0), (-dmax, lam2 > 0))
    ok12 = all(law12.subs(lam2, s * p) == delta_star.subs(lam2, s * p) for s in (1, -1))
    eqs.append(
        Equation(
            "12",
            "the control that minimises H",
            printed=_tex(law12),
            derived=_tex(sp.Eq(sp.Symbol(r"\delta^*"), delta_star)),
            verdict="confirmed" if ok12 else "erratum",
            note="$H$ is affine in $\\delta$ with slope $\\partial H/\\partial\\delta = "
            "\\lambda_2 K/T$, "
            "so its minimum over $|\\delta|\\le\\delta_{\\max}$ is at $\\delta^* = "
            "-\\delta_{\\max}\\,\\mathrm{sgn}(\\lambda_2 K/T)$; with $K/T > 0$ this is "
            "$+\\delta_{\\max}$ for $\\lambda_2 < 0$ and $-\\delta_{\\max}$ for $\\lambda_2 > 0$, "
            "as printed (checked on each sign branch).",
        )
    )

    # --- (13) phase locus under +delta_max -------------------------------------------------------
    x1_plus = _locus(dmax)
    x1_13 = sp.solve(x1 / T - x2 - K * dmax * sp.log((x2 - K * dmax) / C3) - C4, x1)[0]
    x1_13 = x1_13.subs({C3: x20 - K * dmax, C4: x10 / T - x20})
    eqs.append(
        Equation(
            "13",
            "phase locus under delta = +delta_max",
            printed=r"\frac{1}{T}x_1 - x_2 - K\delta_{\max}\ln\frac{x_2 - K\delta_{\max}}{C'_3} = C'_4,"
            r"\quad C'_3 = x_{20} - K\delta_{\max},\ C'_4 = \frac{x_{10}}{T} - x_{20}",
            derived=_tex(sp.Eq(x1, _display(x1_plus))),
            verdict="confirmed" if _same_function(x1_plus, x1_13, x2, x20) else "erratum",
            note="Solving (8) with $\\delta = \\delta_{\\max}$ from $(x_{10}, x_{20})$ by `dsolve` "
            "gives $x_2(t) = K\\delta_{\\max} + (x_{20} - K\\delta_{\\max})e^{-t/T}$; solving "
            "that for $t$ and substituting into $x_1(t)$ gives the locus shown, identical to "
            'the printed one solved for $x_1$. (The text after (13) calls it "Equation (12)": '
            "a typo for (13).)",
        )
    )

    # --- (14) l1, l2 and (15) l_T ----------------------------------------------------------------
    at_origin = {x10: 0, x20: 0}
    l1_curve = x1_plus.subs(at_origin)  # +dmax locus through the origin (used for x2 <= 0)
    l2_curve = _locus(-dmax).subs(at_origin)  # -dmax locus through the origin (used for x2 >= 0)
    l1_printed = sp.solve(x1 - T * x2 - K * T * dmax * sp.log(1 - x2 / (K * dmax)), x1)[0]
    eqs.append(
        Equation(
            "14",
            "switching curve l1 (reaches the origin under +delta_max, x2 <= 0)",
            printed=r"x_1 - Tx_2 - KT\delta_{\max}\ln\left(1 - \frac{x_2}{K\delta_{\max}}\right) = 0,"
            r"\quad x_2 \le 0",
            derived=_tex(sp.Eq(x1, _display(l1_curve))),
            verdict="confirmed" if _same_function(l1_curve, l1_printed, x2, 0) else "erratum",
            note="(13) with $x_{10} = x_{20} = 0$. Under $+\\delta_{\\max}$, $x_2$ rises towards "
            "$K\\delta_{\\max}$, so the arc that ends at the origin has $x_2 \\le 0$ before it.",
        )
    )
    lT_derived = sp.Piecewise((l1_curve, x2 <= 0), (l2_curve, True))
    lT_printed = T * x2 - K * T * dmax * sp.sign(x2) * sp.log(1 + sp.Abs(x2) / (K * dmax))
    ok15 = all(
        _same_function(lT_derived.subs(x2, s * p), lT_printed.subs(x2, s * p), p, 0)
        for s in (1, -1)
    )
    eqs.append(
        Equation(
            "15",
            "complete switching curve l_T = l1 U l2",
            printed=_tex(sp.Eq(x1, lT_printed)),
            derived=_tex(sp.Eq(x1, sp.Piecewise(*((_display(v), c) for v, c in lT_derived.args)))),
            verdict="confirmed" if ok15 else "erratum",
            note="$l_2$ is the $-\\delta_{\\max}$ locus through the origin (derived the same way, "
            "not by symmetry) for $x_2 \\ge 0$. The printed one-line form equals the derived "
            "piecewise curve on each sign branch of $x_2$.",
        )
    )

    # --- (16)/(17) the TOC law -------------------------------------------------------------------
    fT_derived = -lT_derived.subs(x2, r)  # sigma = psi_e - l_T(r) = psi_e + f_T(r)
    fT_printed = f_T_of(r, K, T, dmax)
    ok17 = all(
        _same_function(fT_derived.subs(r, s * p), fT_printed.subs(r, s * p), p, 0) for s in (1, -1)
    )
    sigma = psi_e + fT_printed
    # sigma is constant along the braking arcs: -dmax with r > 0 (and +dmax with r < 0)
    # (r = s p, so d sigma/dr = (d sigma/dp)/s; rudder -s dmax; psi_e' = -r)
    dsigma = {
        s: sp.cancel(
            sp.diff(sigma.subs(r, s * p), p) / s * f_derived[1].subs({x2: s * p, delta: -s * dmax})
            + sp.diff(sigma, psi_e) * (-s * p)
        )
        for s in (1, -1)
    }
    eqs.append(
        Equation(
            "16",
            "TOC law by regions",
            printed=r"\delta_{TC} = \delta_{\max}\ \text{on}\ S^+\cup l_1,\quad "
            r"-\delta_{\max}\ \text{on}\ S^-\cup l_2",
            derived=r"S^\pm = \{\pm(\psi_e + f_T(r)) > 0\}",
            verdict="confirmed" if sigma.subs({psi_e: p, r: 0}).is_positive else "erratum",
            note="$l_T$ is the graph $\\psi_e = l_T(r)$ of a continuous function, so it splits the "
            "plane into two connected sets on which $\\sigma = \\psi_e - l_T(r)$ has one sign. "
            "At rest with $\\psi_e > 0$ ($\\sigma > 0$) the heading must increase, i.e. "
            "$\\delta = +\\delta_{\\max}$ ($K > 0$): so $S^+ = \\{\\sigma > 0\\}$. The "
            "closed-form minimum time (after the equations) confirms it (first arc "
            "$+\\delta_{\\max}$ from $S^+$).",
        )
    )
    eqs.append(
        Equation(
            "17",
            "TOC law delta = delta_max sgn(psi_e + f_T(r)), f_T = -l_T",
            printed=_tex(sp.Eq(sp.Function("f_T")(r), fT_printed)),
            derived=_tex(
                sp.Eq(
                    sp.Function("f_T")(r),
                    sp.Piecewise(
                        *((_display(-v.subs(x2, r)), c.subs(x2, r)) for v, c in lT_derived.args)
                    ),
                )
            ),
            verdict="confirmed" if ok17 and all(v == 0 for v in dsigma.values()) else "erratum",
            note="$f_T = -l_T$ on each sign branch, so $\\mathrm{sgn}(\\psi_e + f_T(r))$ is the "
            "sign of $\\sigma$ and (17) equals (16) everywhere except on $l_T$ itself, where "
            "$\\mathrm{sgn}(0) = 0$ gives $\\delta = 0$ instead of $\\pm\\delta_{\\max}$. That "
            "does not matter in practice: $\\dot\\sigma = 0$ identically along the braking arcs "
            "($-\\delta_{\\max}$ with $r > 0$, $+\\delta_{\\max}$ with $r < 0$; checked), so a "
            "sampled state that has crossed $l_T$ keeps its $\\sigma$ and its rudder until $r$ "
            "reaches 0. Near the origin $f_T(r) \\approx -T r|r|/(2K\\delta_{\\max})$: $f_T'(0) "
            "= 0$, i.e. the curve $r(\\psi_e)$ has infinite slope at the origin, which is the "
            'chattering the paper attributes to "the infinite slope of $f_T$" (Sec. III-B).',
        )
    )

    # --- (39) relaxed stop -----------------------------------------------------------------------
    toc39 = sp.Piecewise(
        (0, sp.And(sp.Abs(psi_e) <= psi_tol, sp.Abs(r) <= r_tol)),
        (dmax * sp.sign(psi_e + fT_printed), True),
    )
    eqs.append(
        Equation(
            "39",
            "TOC with the relaxed stopping condition",
            printed=r"\delta_{TC} = 0\ \text{if}\ \psi_e \le 5\cdot10^{-3}{}^\circ\ \&\ "
            r"r \le 5\cdot10^{-9}{}^\circ/\text{s},\ \text{else}\ "
            r"\delta_{\max}\,\mathrm{sgn}(\psi_e + f(r))",
            derived=_tex(sp.Eq(sp.Symbol(r"\delta_{TC}"), toc39)),
            verdict="ambiguous",
            note="Read with absolute values, $|\\psi_e| \\le \\psi_{tol}$ and $|r| \\le r_{tol}$. "
            "As printed (no $|\\cdot|$) every state with $\\psi_e \\le 5\\cdot10^{-3}$ deg and "
            "$r \\le 5\\cdot10^{-9}$ deg/s would stop the rudder, including the whole "
            "half-plane of negative errors at rest, so a negative step would never start; the "
            "intended box around the origin needs the absolute values. $f(r)$ is $f_T$ of (17).",
        )
    )

    # --- closed-form minimum time (one switch) ---------------------------------------------------
    times = _minimum_time()

    laws = [
        Law(
            "nomoto_rhs",
            (r, delta, K, T),
            (r, rdot),
            "(4)",
            "First-order Nomoto model (4) in state form: (dpsi/dt, dr/dt) = (r, (K delta - r)/T).",
            domain=(("K", 0.05, 1.0), ("T", 0.2, 2.0)),
        ),
        Law(
            "hamiltonian",
            (x2, delta, lam1, lam2, K, T),
            H,
            "(9)",
            "Hamiltonian (9) of the time-optimal problem (8): H = 1 - lam1 x2 + lam2 (-x2 + K "
            "delta)/T.",
            domain=(("K", 0.05, 1.0), ("T", 0.2, 2.0)),
        ),
        Law(
            "costates",
            (t, C1, C2, T),
            tuple(lam_printed),
            "(11)",
            "Costates (11), the solution of (10): lam1 = C1, lam2 = -C1 T + C2 exp(t/T).",
            domain=(("t", 0.0, 5.0), ("T", 0.2, 2.0)),
        ),
        Law(
            "f_T",
            (r, K, T, dmax),
            to_log1p(fT_printed),
            "(17)",
            "f_T(r) of (17) = -l_T(r) of (15): -T r + sgn(r) K T delta_max ln(1 + |r|/(K "
            "delta_max)).",
            domain=_KTD,
        ),
        Law(
            "switching_curve",
            (r, K, T, dmax),
            to_log1p(lT_printed.subs(x2, r)),
            "(15)",
            "Time-optimal switching curve l_T (15): the heading error psi_e = x1 on l_T at rate "
            "r = x2.",
            domain=_KTD,
        ),
        Law(
            "toc_rudder",
            (psi_e, r, K, T, dmax, psi_tol, r_tol),
            to_log1p(toc39),
            "(17), (39)",
            "TOC rudder (17) with the relaxed stop (39) read with absolute values: 0 if |psi_e| <= "
            "psi_tol and |r| <= r_tol, else delta_max sgn(psi_e + f_T(r)).",
            domain=_KTD + (("psi_tol", 0.0, 1.0), ("r_tol", 0.0, 1.0)),
        ),
        Law(
            "toc_times",
            (psi_e0, K, T, dmax),
            times["rest"],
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
            times["state"],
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
            times["switch_state"],
            "(8), (15)",
            "State (psi_e_s, r_s) of the time-optimal trajectory from (psi_e0, r0) at its rudder "
            "reversal (on l_T): r_s = a K delta_max s, psi_e_s = a K T delta_max (s - ln(1 + s)), "
            "a = +-1 the sign of the first arc, s = sqrt(1 - q) as in toc_times_from_state.",
            domain=(("psi_e0", -2.0, 2.0), ("r0", -0.5, 0.5)) + _KTD[1:],
        ),
    ]
    return Section(
        module="toc",
        title="Time-optimal control of the Nomoto model (Sec. II-B)",
        intro=_INTRO,
        equations=eqs,
        laws=laws,
        extra_md=times["md"] + "\n\n" + _numbers_table(times),
    )


_KTD = (("r", -2.0, 2.0), ("K", 0.05, 1.0), ("T", 0.2, 2.0), ("delta_max", 0.1, 0.6))


def _minimum_time():
    """Closed-form minimum time of (8) with one switch, derived from the state solution.

    From a state (a, b) in S+ the first arc is +delta_max until the state reaches l2, then
    -delta_max along l2 to the origin. With z = e^{t1/T} = w e^c, c = (a - T b)/(K delta_max T),
    the reach condition becomes the quadratic w^2 - 2 w + q = 0, q = (1 - b/(K delta_max)) e^{-c}.
    """
    a, b = sp.symbols("a b", real=True)
    w, q = sp.symbols("w q", positive=True)
    s = sp.Symbol("s", nonnegative=True)  # s = sqrt(1 - q)
    kd = K * dmax
    x1t, x2t = (e.subs({x10: a, x20: b}) for e in _state_solution(dmax))
    l2 = _locus(-dmax).subs({x10: 0, x20: 0})  # x1 on the -dmax locus through the origin
    c = (a - T * b) / (kd * T)
    beta = 1 - b / kd
    # the +dmax arc meets that locus at t1 = T ln(w e^c) iff w = 2 - q/w (checked identically)
    reach_w = (x1t - l2.subs(x2, x2t)).subs(t, T * sp.log(w * sp.exp(c)))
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
    x1s = sp.expand_log(l2.subs(x2, x2s), force=True)
    assert is_zero(_log_normal(x1s - kd * T * (s - sp.log(1 + s))))
    x1s = kd * T * (s - sp.log(1 + s))
    # second arc: -dmax from x2s until x2 = 0: t2 = T ln(1 + s)
    (t2,) = sp.solve(_state_solution(-dmax)[1].subs(x20, x2s), t)
    assert is_zero(_log_normal(t2 - T * sp.log(1 + s)))
    t2 = T * sp.log(1 + s)
    t1 = T * c + T * sp.log(w_plus)  # T ln z = T (c + ln w)
    # any state: mirror S- onto S+ with the sign of the first arc (the problem is odd)
    sigma0 = psi_e0 + to_log1p(f_T_of(r0, K, T, dmax))
    arc = sp.Piecewise((1, sigma0 > 0), (-1, sigma0 < 0), (-sp.sign(r0), True))
    mirror = {a: arc * psi_e0, b: arc * r0}
    # 1 - q >= 0 on S+; the Max only absorbs round-off for states on l_T
    s_state = sp.sqrt(sp.Max(0, 1 - (beta * sp.exp(-c)).subs(mirror)))
    state_times = tuple(to_log1p(e).subs(mirror).subs(s, s_state) for e in (t1, t1 + t2))
    switch_state = tuple(arc * to_log1p(e).subs(s, s_state) for e in (x1s, x2s))
    rest = {a: psi_e0, b: 0}
    s_rest = sp.sqrt(1 - sp.exp(-c.subs(rest)))
    rest_times_ln = tuple(e.subs(rest).subs(s, s_rest) for e in (t1, t1 + t2))
    rest_times = tuple(to_log1p(e) for e in rest_times_ln)
    rest_switch = tuple(e.subs(s, s_rest) for e in (x1s, x2s))
    md = (
        "#### Closed-form minimum time (one switch)\n\n"
        "From a state $(a, b)$ in $S^+$ the optimal control is $+\\delta_{\\max}$ until the "
        "state reaches $l_2$, then $-\\delta_{\\max}$ along $l_2$ to the origin ((12): at most "
        "one switch). With $t_1 = T\\ln z$, $z = w e^c$, $c = (a - Tb)/(K\\delta_{\\max}T)$ "
        "and $q = (1 - b/(K\\delta_{\\max}))e^{-c}$, the condition that the "
        "$+\\delta_{\\max}$ arc meets the $-\\delta_{\\max}$ locus through the origin is "
        "(derived, then checked identically)\n\n"
        f"$$ 0 = {_tex(kd * T * (sp.log(2 - q / w) - sp.log(w)))} $$\n\n"
        f"i.e. ${_tex(sp.Eq(quad, 0))}$ with roots $w = 1 \\pm s$, $s = \\sqrt{{1 - q}}$. The "
        "rate at the switch is $K\\delta_{\\max}(1 - q/w)$, non-negative (the state is on "
        "$l_2$, not on the $x_2 < 0$ continuation of the locus) only for $w = 1 + s$. Then, with "
        "the second arc ending where $x_2 = 0$:\n\n"
        f"$$ t_1 = {_tex(t1)},\\quad t_f - t_1 = {_tex(t2)},\\quad r_s = {_tex(x2s)},\\quad "
        f"\\psi_{{e,s}} = {_tex(x1s)} $$\n\n"
        "On $S^+$, $0 \\le s$ and $q \\le 1$ (for $b < 0$ that is exactly $\\psi_e + f_T(b) "
        "\\ge 0$), and $t_1 = 0$ exactly on $l_2$. States in $S^-$ are mirrored, "
        "$(\\psi_e, r) \\to -(\\psi_e, r)$. From rest ($b = 0$, $q = e^{-c}$), as in "
        "Sec. IV-A:\n\n"
        f"$$ t_{{switch}} = {_tex(rest_times_ln[0])},\\quad t_f = {_tex(rest_times_ln[1])} $$\n\n"
        "This is the form $t_1 = \\psi_{e0}/(K\\delta_{\\max}) + T\\ln(1 + \\sqrt{1 - "
        "e^{-c}})$, $t_f = t_1 + T\\ln(2 - 1/z)$, since $z = e^c(1 + s)$ gives $2 - 1/z = 1 + s$."
    )
    return {
        "rest": rest_times,
        "state": state_times,
        "switch_state": switch_state,
        "md": md,
        "rest_switch_state": rest_switch,
    }


def _numbers_table(times) -> str:
    """Sec. IV-A numbers from the closed form, beside the paper's."""
    f = sp.lambdify((psi_e0, K, T, dmax), (*times["rest"], *times["rest_switch_state"]), "math")
    a, d = math.radians(STEP_DEG), math.radians(DMAX_DEG)
    rows, last = [], None
    for label, (k, tt) in (
        ("closed form, K0 = 0.194, T0 = 0.695 (paper's rounded)", PAPER_KT),
        ("closed form, K0 = 0.193935, T0 = 0.695285 ((38), unrounded)", UNROUNDED_KT),
    ):
        t1, tf, xs, rs = f(a, k, tt, d)
        band = 0.02 * a  # the 2 % band is reached on l2 (psi_e decreases monotonically there)
        y = float(sp.nsolve(sp.Symbol("y") - sp.log(1 + sp.Symbol("y")) - band / (k * d * tt), 1))
        last = (t1, math.degrees(xs), math.degrees(rs), tf - tt * math.log(1 + y))
        rows.append(
            f"| {label} | {last[0]:.4f} | {last[1]:.4f} | {last[2]:.4f} | "
            f"{last[3]:.4f} | {tf:.4f} |"
        )
    paper = (PAPER_SWITCH_S, PAPER_SWITCH_PSI_DEG, PAPER_SWITCH_R_DEG_S, PAPER_ADJUST_S)
    dt, dpsi, dr, dadj = (abs(x - y) for x, y in zip(last, paper, strict=True))
    return "\n".join(
        [
            "#### Sec. IV-A numbers (30 deg step from rest, delta_max = 24 deg)",
            "",
            "| source | t_switch (s) | psi_e at switch (deg) | r at switch (deg/s) | 2 % adjusting "
            "time (s) | t_f (s) |",
            "|---|---|---|---|---|---|",
            *rows,
            f"| paper (Sec. IV-A, sampled, Ts = 1 ms) | {PAPER_SWITCH_S} | {PAPER_SWITCH_PSI_DEG} | "
            f"{PAPER_SWITCH_R_DEG_S} | {PAPER_ADJUST_S} | - |",
            "",
            "The 2 % adjusting time is $t_f - T\\ln(1 + y)$ with $y - \\ln(1+y) = 0.02\\,\\psi_{e0}/"
            "(K\\delta_{\\max}T)$ (the band is entered on $l_2$). With the unrounded parameters the "
            f"closed form differs from the paper by {dt * 1e3:.1f} ms in the switch time, "
            f"{dr:.4f} deg/s in the rate, {dadj * 1e3:.1f} ms in the adjusting time and {dpsi:.4f} deg "
            f"in the heading error at the switch; the last is {dpsi / last[2] * 1e3:.1f} ms of travel "
            f"at {last[2]:.3f} deg/s, i.e. about one sample of the paper's $T_s = 1$ ms (the "
            "reproduction allows 0.01 s and 0.02 deg).",
        ]
    )


_INTRO = r"""
The heading error $x_1 = \psi_e = \psi_d - \psi$ and the yaw rate $x_2 = r$ obey (8), which is the
Nomoto model (4) in state form. Minimising $J = t_f$ with $|\delta| \le \delta_{\max}$ gives the
Hamiltonian (9), the costates (10)-(11) and the bang-bang control (12). Under a constant rudder
$u = \pm\delta_{\max}$ the state equations are linear with solution
$x_2(t) = Ku + (x_{20} - Ku)e^{-t/T}$, $x_1(t) = x_{10} - Kut - T(x_{20} - x_2(t))$; eliminating
$t$ gives the phase loci (13), and the two loci through the origin are the switching curves
$l_1$ (under $+\delta_{\max}$, $x_2 \le 0$) and $l_2$ (under $-\delta_{\max}$, $x_2 \ge 0$),
joined in $l_T$ (15). The feedback form (17) is
$\delta = \delta_{\max}\,\mathrm{sgn}(\psi_e + f_T(r))$ with
$f_T = -l_T$.
"""
