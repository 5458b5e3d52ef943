"""Takagi-Sugeno soft switching between PD and RTOC: Sec. III-C, eqs. (35)-(37), Fig. 9.

The domains (35)-(36), the weighted-average blend (37) and the triangular membership functions
of the two inputs. The rule tables (Tables 4-5) are data and live in the runtime
(``sptoc/fuzzy.py``); which variable indexes their rows, the empty cells, the AND operator and
the outer membership shape are decided in ``sptoc/readings.py``.
"""

from __future__ import annotations

import sympy as sp
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Section, verdict_of

x, psi_d, psi_s0 = sp.symbols("x psi_d psi_s0", real=True)
p1, p2, shoulder = sp.symbols("p1 p2 shoulder", positive=True)
u, u0, rmax0, K0, dmax = sp.symbols("u u0 rmax0 K0 delta_max", positive=True)
w_pd, w_rt = sp.symbols("w_pd w_rt", nonnegative=True)
u_pd, u_rt = sp.symbols("u_pd u_rt", real=True)

_NAMES = {
    w_pd: r"\omega_{PD}",
    w_rt: r"\omega_{RT}",
    u_pd: "u_{PD}",
    u_rt: "u_{RT}",
    rmax0: r"r_{\max 0}",
    dmax: r"\delta_{\max}",
    psi_s0: r"\psi_{s0}",
    u0: "u_0",
    K0: "K_0",
}

#: Sec. III-C: peaks of the membership functions of psi_e and r_hat; Sec. IV/Table 7 numbers.
PEAKS = {
    "psi_e": (sp.Rational(15, 100), sp.Rational(30, 100)),
    "r_hat": (sp.Rational(25, 100), sp.Rational(50, 100)),
}
K0_PAPER, DMAX_DEG, RMAX0_DEG_S = 0.194, 24.0, 5.0


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def _tri(v, lo, peak, hi):
    """Triangle with feet lo, hi and peak 1 at ``peak``."""
    return sp.Max(0, sp.Min((v - lo) / (peak - lo), (hi - v) / (hi - peak)))


def _outer(v, p1_, p2_, shoulder_):
    """PB: rises from p1 to 1 at p2; beyond p2 it stays at 1 (shoulder = 1) or falls to 0 at
    v = 1 (shoulder = 0)."""
    return sp.Max(0, sp.Min((v - p1_) / (p2_ - p1_), sp.Max(shoulder_, (1 - v) / (1 - p2_))))


def memberships_of(v, p1_, p2_, shoulder_):
    """(NB, NS, Z, PS, PB) at v on the normalised domain, peaks (-p2, -p1, 0, p1, p2)."""
    return (
        _outer(-v, p1_, p2_, shoulder_),
        _tri(v, -p2_, -p1_, 0),
        _tri(v, -p1_, 0, p1_),
        _tri(v, 0, p1_, p2_),
        _outer(v, p1_, p2_, shoulder_),
    )


def _sum_on_breakpoints(p1_, p2_, shoulder_):
    """Sum of the five memberships at every breakpoint of [-1, 1] (and the midpoints)."""
    pts = [-1, -p2_, -p1_, 0, p1_, p2_, 1]
    pts = pts + [(a + b) / 2 for a, b in zip(pts, pts[1:], strict=False)]
    return [_settle(sum(memberships_of(v, p1_, p2_, shoulder_))) for v in pts]


def _settle(e):
    """Evaluate Min/Max whose arguments' order follows from the symbols' signs once they are
    expanded (e.g. Min(1, (b + c)/b) = Min(1, 1 + c/b) = 1 for b, c > 0)."""

    def rebuild(n):
        return type(n)(*(sp.expand(sp.cancel(a)) for a in n.args))

    while e.has(sp.Min, sp.Max):
        new = e.replace(lambda n: isinstance(n, (sp.Min, sp.Max)), rebuild)
        if new == e:
            break
        e = new
    return sp.simplify(e)


def build() -> Section:
    eqs: list[Equation] = []

    # --- (35) the practical domain of psi_e ------------------------------------------------------
    psi_e0 = sp.Abs(psi_d - psi_s0)
    start = (psi_d - psi_s0) / psi_e0  # normalised error at the instant the set-point changes
    eqs.append(
        Equation(
            "35",
            "practical domain of the heading error",
            printed=_tex(sp.Eq(sp.Symbol(r"\psi_{e0}"), psi_e0)),
            derived=r"\psi_e(t_0)/\psi_{e0} = " + _tex(start) + r" = \pm 1",
            verdict="confirmed"
            if all(
                start.subs(psi_d, psi_s0 + k).simplify() in (1, -1)
                for k in (sp.Symbol("k", positive=True), -sp.Symbol("k", positive=True))
            )
            else "erratum",
            note="At the set-point change $\\psi_e = \\psi_d - \\psi_{s0}$, so the quantised error "
            "$\\psi_e/\\psi_{e0}$ starts at the edge $\\pm1$ of the fuzzy domain and, without "
            "overshoot, stays in $[-1, 1]$. The difference must be the wrapped heading error "
            "(a 350 deg command from 0 deg is a -10 deg turn), as for $\\psi_e$ itself.",
        )
    )

    # --- (36) r_max scales with u ----------------------------------------------------------------
    r_ss = K0 * (u / u0) * dmax  # steady yaw rate K delta_max of (4) at full rudder, K from (6)
    rmax_36 = u / u0 * rmax0
    eqs.append(
        Equation(
            "36",
            "practical domain of the yaw rate",
            printed=_tex(sp.Eq(sp.Symbol(r"r_{\max}"), rmax_36)),
            derived=_tex(
                sp.Eq(sp.Symbol(r"r_{\max}(u)/r_{\max}(u_0)"), sp.simplify(r_ss / r_ss.subs(u, u0)))
            ),
            verdict=verdict_of(rmax_36 / rmax0, r_ss / r_ss.subs(u, u0)),
            note="The largest steady yaw rate of (4) is $K\\delta_{\\max}$ with $K = K_0u/u_0$ (6), so "
            "it scales as $u/u_0$, as printed. Table 7's $r_{\\max 0} = 5$ deg/s is a little "
            f"above $K_0\\delta_{{\\max}} = {K0_PAPER * DMAX_DEG:.3f}$ deg/s, the steady rate at "
            "$u_0$.",
        )
    )

    # --- (37) the blend --------------------------------------------------------------------------
    blend = (w_pd * u_pd + w_rt * u_rt) / (w_pd + w_rt)
    theta = w_rt / (w_pd + w_rt)
    convex = u_pd + theta * (u_rt - u_pd)
    eqs.append(
        Equation(
            "37",
            "SPTOC output: weighted average of PD and RTOC",
            printed=_tex(sp.Eq(sp.Symbol("u_{sp}"), blend)),
            derived=_tex(sp.Eq(sp.Symbol("u_{sp}"), convex)) + r",\quad \theta = " + _tex(theta),
            verdict=verdict_of(blend, convex),
            note="A convex combination for non-negative weights with $\\omega_{PD} + \\omega_{RT} > "
            "0$ ($0 \\le \\theta \\le 1$), so $|u_{sp}| \\le \\max(|u_{PD}|, |u_{RT}|)$: the "
            "blend "
            "never exceeds the rudder range of its two laws. It is undefined where no rule "
            "fires ($\\omega_{PD} = \\omega_{RT} = 0$); the runtime must not reach that case.",
        )
    )

    nb, ns, z, ps, pb = memberships_of(x, p1, p2, shoulder)
    laws = [
        Law(
            "rmax_scaled",
            (rmax0, u0, u),
            rmax_36,
            "(36)",
            "r_max = (u/u0) r_max0 (36): the yaw-rate domain of the fuzzy input at speed u.",
            domain=(("rmax0", 0.01, 0.2), ("u0", 0.2, 3.0), ("u", 0.2, 3.0)),
        ),
        Law(
            "sptoc_blend",
            (w_pd, w_rt, u_pd, u_rt),
            blend,
            "(37)",
            "SPTOC output (37): (w_pd u_pd + w_rt u_rt)/(w_pd + w_rt), weights from the T-S "
            "rules (Tables 4-5); needs w_pd + w_rt > 0.",
            domain=(
                ("w_pd", 0.01, 1.0),
                ("w_rt", 0.01, 1.0),
                ("u_pd", -0.5, 0.5),
                ("u_rt", -0.5, 0.5),
            ),
        ),
        Law(
            "memberships",
            (x, p1, p2, shoulder),
            (nb, ns, z, ps, pb),
            "Sec. III-C, Fig. 9",
            "Triangular memberships (NB, NS, Z, PS, PB) of the normalised input x in [-1, 1], "
            "peaks "
            "(-p2, -p1, 0, p1, p2), 0 < p1 < p2 < 1. Inner sets are triangles between neighbouring "
            "peaks; shoulder = 1.0 makes NB = 1 for x <= -p2 and PB = 1 for x >= p2, shoulder = "
            "0.0 "
            "makes NB, PB triangles that fall to 0 at x = -1, +1 (Readings.outer_mf).",
            domain=(("x", -1.2, 1.2), ("p1", 0.05, 0.3), ("p2", 0.35, 0.9), ("shoulder", 0.0, 1.0)),
        ),
    ]
    return Section(
        module="fuzzy",
        title="Takagi-Sugeno soft switching (Sec. III-C)",
        intro=_INTRO,
        equations=eqs,
        laws=laws,
        extra_md=_memberships_md(nb, ns, z, ps, pb),
    )


def _memberships_md(nb, ns, z, ps, pb) -> str:
    # general peaks 0 < p1 < p2 < 1 as p1 = a/(a+b+c), p2 = (a+b)/(a+b+c) with a, b, c > 0
    a, b, c = sp.symbols("a b c", positive=True)
    general = (a / (a + b + c), (a + b) / (a + b + c))
    sums_general = _sum_on_breakpoints(*general, 1)
    sums_paper = {k: _sum_on_breakpoints(*v, 1) for k, v in PEAKS.items()}
    tri_edge = _sum_on_breakpoints(*PEAKS["psi_e"], 0)
    assert all(v == 1 for v in sums_general) and all(
        v == 1 for sums in sums_paper.values() for v in sums
    )
    return "\n".join(
        [
            "#### Membership functions (Fig. 9)",
            "",
            "Five triangular sets on the normalised domain $[-1, 1]$ (quantisation factors "
            "$1/\\psi_{e0}$ and $1/r_{\\max}$), peaks $(-p_2, -p_1, 0, p_1, p_2)$: "
            "$(p_1, p_2) = (0.15, 0.3)$ for $\\psi_e$ and $(0.25, 0.5)$ for $\\hat r$. With "
            "$\\mathrm{tri}(x; l, m, h) = \\max(0, \\min(\\frac{x - l}{m - l}, "
            "\\frac{h - x}{h - m}))$:",
            "",
            f"$$ Z = {_tex(z)},\\quad PS = {_tex(ps)} $$",
            "",
            f"$$ PB = {_tex(pb)} $$",
            "",
            "and $NS(x) = PS(-x)$, $NB(x) = PB(-x)$. The outer shape (`shoulder`) is not given by "
            "the text (Fig. 9 is missing): `Readings.outer_mf` decides it.",
            "",
            "**Partition of unity.** The sum of the five sets is piecewise linear with kinks only at "
            "$\\{-1, \\pm p_2, \\pm p_1, 0, 1\\}$, so it is 1 on all of $[-1, 1]$ iff it is 1 at those "
            "points. Checked exactly with shoulders for every $0 < p_1 < p_2 < 1$ (written $p_1 = "
            "a/(a+b+c)$, $p_2 = (a+b)/(a+b+c)$, $a, b, c > 0$) and for both sets of peaks of the "
            "paper, at the breakpoints and the midpoints: all sums are 1. With triangular outer sets "
            "the sum is 1 only on $[-p_2, p_2]$ and falls linearly to 0 at $\\pm 1$ (for $\\psi_e$: "
            f"{', '.join(str(v) for v in tri_edge)} at the same points), so at $|x| = 1$ no rule of "
            "that input fires and (37) would be 0/0: with triangles the runtime must keep inputs "
            "inside $(-1, 1)$.",
        ]
    )


_INTRO = r"""
The fuzzy switch takes the heading error $\psi_e$ and the estimated rate $\hat r$, each scaled to
$[-1, 1]$ by its practical domain (35)-(36), fuzzifies them with five triangular sets, fires the
rules of Tables 4-5 (each with a constant consequent) and outputs the weights $\omega_{PD}$,
$\omega_{RT}$ by the weighted average; the rudder command is the blend (37) of the PD law (34) and
the RTOC law (33).
"""
