"""Takagi-Sugeno soft switching between PD and RTOC: Sec. III-C, eqs. (35)-(37), Fig. 9.

The domains (35)-(36), the weighted-average blend (37) and the triangular membership functions
of the two inputs. The rule tables (Tables 4-5) are data and live in the runtime
(``sptoc/fuzzy.py``); which variable indexes their rows, the empty cells, the AND operator and
the outer membership shape are decided in ``sptoc/readings.py``.
"""

from __future__ import annotations

import math

import sympy as sp

from sptoc.derivations import wl3_model
from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Equation, Notes, Section, verdict_of
from sptoc.paper import paper

NOTES = Notes("fuzzy")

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


def peaks() -> dict[str, tuple[sp.Rational, sp.Rational]]:
    """Sec. III-C: the membership peaks (p1, p2) of psi_e and r_hat (paper.toml), exact."""
    fz = paper().fuzzy
    return {
        k: tuple(sp.Rational(str(p)) for p in v)
        for k, v in (("psi_e", fz.psi_peaks), ("r_hat", fz.r_peaks))
    }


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


def rmax_scaled():
    """(36): r_max = (u/u0) r_max0."""
    return u / u0 * rmax0


def blend():
    """(37): u_sp = (w_pd u_pd + w_rt u_rt)/(w_pd + w_rt)."""
    return (w_pd * u_pd + w_rt * u_rt) / (w_pd + w_rt)


# --- checks: one Equation record per printed form ------------------------------------------


def check_35() -> Equation:
    """(35): the quantised error psi_e/psi_e0 starts at +-1 at the set-point change."""
    psi_e0 = sp.Abs(psi_d - psi_s0)
    start = (psi_d - psi_s0) / psi_e0  # normalised error at the instant the set-point changes
    k = sp.Symbol("k", positive=True)
    at_edge = all(start.subs(psi_d, psi_s0 + j).simplify() in (1, -1) for j in (k, -k))
    return Equation(
        "35",
        "practical domain of the heading error",
        printed=_tex(sp.Eq(sp.Symbol(r"\psi_{e0}"), psi_e0)),
        derived=r"\psi_e(t_0)/\psi_{e0} = " + _tex(start) + r" = \pm 1",
        verdict="confirmed" if at_edge else "erratum",
        note=NOTES("35"),
    )


def check_36() -> Equation:
    """(36): the largest steady yaw rate K delta_max of (4), K by (6), scales as u/u0."""
    r_ss = K0 * (u / u0) * dmax  # steady yaw rate K delta_max of (4) at full rudder, K from (6)
    rmax_36 = rmax_scaled()
    P = paper()
    return Equation(
        "36",
        "practical domain of the yaw rate",
        printed=_tex(sp.Eq(sp.Symbol(r"r_{\max}"), rmax_36)),
        derived=_tex(
            sp.Eq(sp.Symbol(r"r_{\max}(u)/r_{\max}(u_0)"), sp.simplify(r_ss / r_ss.subs(u, u0)))
        ),
        verdict=verdict_of(rmax_36 / rmax0, r_ss / r_ss.subs(u, u0)),
        note=NOTES(
            "36",
            rmax0=P.table7.r_max0_deg_s,
            r_ss=P.nomoto38.K0 * math.degrees(wl3_model.wl3().delta_max),
        ),
    )


def check_37() -> Equation:
    """(37): the weighted average is the convex combination u_PD + theta (u_RT - u_PD)."""
    theta = w_rt / (w_pd + w_rt)
    convex = u_pd + theta * (u_rt - u_pd)
    return Equation(
        "37",
        "SPTOC output: weighted average of PD and RTOC",
        printed=_tex(sp.Eq(sp.Symbol("u_{sp}"), blend())),
        derived=_tex(sp.Eq(sp.Symbol("u_{sp}"), convex)) + r",\quad \theta = " + _tex(theta),
        verdict=verdict_of(blend(), convex),
        note=NOTES("37"),
    )


def memberships_md() -> str:
    """The membership functions and their partition of unity (checked exactly here)."""
    nb, ns, z, ps, pb = memberships_of(x, p1, p2, shoulder)
    # general peaks 0 < p1 < p2 < 1 as p1 = a/(a+b+c), p2 = (a+b)/(a+b+c) with a, b, c > 0
    a, b, c = sp.symbols("a b c", positive=True)
    general = (a / (a + b + c), (a + b) / (a + b + c))
    sums_general = _sum_on_breakpoints(*general, 1)
    pk = peaks()
    sums_paper = {k: _sum_on_breakpoints(*v, 1) for k, v in pk.items()}
    tri_edge = _sum_on_breakpoints(*pk["psi_e"], 0)
    # the note's claim: with shoulders every sum is 1, for general and for the paper's peaks
    assert all(v == 1 for v in sums_general) and all(
        v == 1 for sums in sums_paper.values() for v in sums
    )
    fz = paper().fuzzy
    return NOTES(
        "memberships",
        psi_p1=fz.psi_peaks[0],
        psi_p2=fz.psi_peaks[1],
        r_p1=fz.r_peaks[0],
        r_p2=fz.r_peaks[1],
        Z=_tex(z),
        PS=_tex(ps),
        PB=_tex(pb),
        triangle_sums=", ".join(str(v) for v in tri_edge),
    )


# --- laws handed to the code generator -------------------------------------------------------


def laws() -> list[Law]:
    return [
        Law(
            "rmax_scaled",
            (rmax0, u0, u),
            rmax_scaled(),
            "(36)",
            "r_max = (u/u0) r_max0 (36): the yaw-rate domain of the fuzzy input at speed u.",
            domain=(("rmax0", 0.01, 0.2), ("u0", 0.2, 3.0), ("u", 0.2, 3.0)),
        ),
        Law(
            "sptoc_blend",
            (w_pd, w_rt, u_pd, u_rt),
            blend(),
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
            memberships_of(x, p1, p2, shoulder),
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


def build() -> Section:
    return Section(
        module="fuzzy",
        title="Takagi-Sugeno soft switching (Sec. III-C)",
        intro=NOTES("intro"),
        equations=[check_35(), check_36(), check_37()],
        laws=laws(),
        extra_md=memberships_md(),
    )
