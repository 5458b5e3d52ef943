"""Model (3): the WL-3 3-DOF horizontal-plane dynamics, solved for the accelerations.

(3) is transcribed with the paper's symbols (surge, sway, yaw; m, I_z, rho, l and the primed
coefficients of Tables 2-3, named as the vehicle file's keys). Three readings are needed to run
it, each recorded as ``ambiguous`` with the evidence:

- the surge drag X'_uu multiplies u|u| (Table 2 labels it X'_{u|u|}; (3) prints u^2), the
  reading ``FIXED.surge_drag`` of ``sptoc/readings.py`` (fixed when the laws are derived);
- the rudder term of the surge equation multiplies ``delta_surge`` (the runtime passes delta^2
  or delta according to ``Readings.rudder_surge``; (3) prints delta, odd in delta);
- the sea disturbance ``dist_r`` (a yaw acceleration in the Nomoto form, rad/s^2) enters the yaw
  equation as the moment (I_z - rho/2 l^5 N'_rdot) dist_r (``Readings.disturbance``).

Surge is decoupled; sway and yaw are coupled through the 2x2 added-mass matrix, which is
inverted symbolically (adjugate over determinant, not simplified). The solve is checked by
substituting back into (3) with exact rational values. The corrected kinematics (1)-(2) of
:mod:`sptoc.derivations.kinematics` complete the right-hand side.
"""

from __future__ import annotations

import functools
import random

import sympy as sp

from sptoc.derivations.codegen import Law
from sptoc.derivations.kinematics import psi, rotation
from sptoc.derivations.record import Equation, Notes, Section, is_zero
from sptoc.readings import FIXED
from sptoc.vehicle import (
    CG_FOLD,
    COEFFICIENT_NAMES,
    DIMENSIONAL_UNIT,
    HIGHER_ORDER,
    RIGID_BODY,
    dimension,
    load_vehicle,
)

NOTES = Notes("wl3_model")

# --- symbols -------------------------------------------------------------------------------
L, m, Iz, rho = sp.symbols("L m Iz rho", positive=True)
u, v, r, delta, delta_surge, tau_u, dist_r = sp.symbols(
    "u v r delta delta_surge tau_u dist_r", real=True
)
udot, vdot, rdot = sp.symbols("udot vdot rdot", real=True)

#: The primed coefficients of (3), Tables 2-3, as symbols named by the vehicle file's keys
#: (sptoc.vehicle.COEFFICIENT_NAMES, in (3)'s order).
C = {name: sp.Symbol(name, real=True) for name in COEFFICIENT_NAMES}

#: LaTeX for the symbols, as the paper writes them.
LATEX_NAMES = {
    L: "l",
    Iz: "I_z",
    udot: r"\dot u",
    vdot: r"\dot v",
    rdot: r"\dot r",
    delta_surge: r"\delta_s",
    tau_u: r"\tau_u",
    dist_r: "d_r",
    C["X_udot"]: r"X'_{\dot u}",
    C["X_uu"]: "X'_{u|u|}",
    C["X_vr"]: "X'_{vr}",
    C["X_rr"]: "X'_{rr}",
    C["X_delta"]: r"X'_{\delta}",
    C["Y_vdot"]: r"Y'_{\dot v}",
    C["Y_rdot"]: r"Y'_{\dot r}",
    C["Y_vv"]: "Y'_{v|v|}",
    C["Y_rr"]: "Y'_{r|r|}",
    C["Y_r"]: "Y'_r",
    C["Y_v"]: "Y'_v",
    C["Y_delta"]: r"Y'_{\delta}",
    C["N_rdot"]: r"N'_{\dot r}",
    C["N_vdot"]: r"N'_{\dot v}",
    C["N_vv"]: "N'_{v|v|}",
    C["N_rr"]: "N'_{r|r|}",
    C["N_r"]: "N'_r",
    C["N_v"]: "N'_v",
    C["N_vr"]: "N'_{|v|r}",
    C["N_delta"]: r"N'_{\delta}",
    C["Y_vvv"]: "Y'_{vvv}",
    C["Y_vvr"]: "Y'_{vvr}",
    C["N_vvv"]: "N'_{vvv}",
    C["N_vvr"]: "N'_{vvr}",
}

#: Vehicle-file key -> symbol, for substituting a vehicle's numbers.
BY_NAME = {s.name: s for s in (L, m, Iz, rho, *C.values())}

q = rho / 2  # the paper's rho/2 factor of the dimensionless coefficients


def latex(expr, extra: dict | None = None) -> str:
    """LaTeX with the paper's symbol names (primes, dots, l for the length)."""
    names = {**LATEX_NAMES, **(extra or {})}
    return sp.latex(expr, symbol_names=names)


def latex_system(eqs, extra: dict | None = None) -> str:
    rows = [f"{latex(e.lhs, extra)} &= {latex(e.rhs, extra)}" for e in eqs]
    return r"\begin{aligned} " + r" \\ ".join(rows) + r" \end{aligned}"


def surge_drag(reading: str = FIXED.surge_drag) -> sp.Expr:
    """What X'_uu multiplies in the surge equation of (3): u|u| or u^2 (``FIXED.surge_drag``)."""
    return {"u|u|": u * sp.Abs(u), "u^2": u**2}[reading]


def surge(uu=u**2, surge_rudder=delta) -> sp.Eq:
    """The surge equation of (3); ``uu`` is what X'_uu multiplies (printed u^2),
    ``surge_rudder`` what X'_delta u^2 multiplies (printed delta)."""
    return sp.Eq(
        m * (udot - v * r),
        q * L**4 * C["X_rr"] * r**2
        + q * L**3 * (C["X_udot"] * udot + C["X_vr"] * v * r)
        + q * L**2 * (C["X_uu"] * uu + C["X_delta"] * u**2 * surge_rudder)
        + tau_u,
    )


def sway() -> sp.Eq:
    """The sway equation of (3)."""
    return sp.Eq(
        m * (vdot + u * r),
        q * L**4 * (C["Y_rdot"] * rdot + C["Y_rr"] * r * sp.Abs(r))
        + q * L**3 * (C["Y_vdot"] * vdot + C["Y_r"] * u * r)
        + q * L**2 * (C["Y_v"] * u * v + C["Y_vv"] * v * sp.Abs(v) + C["Y_delta"] * u**2 * delta),
    )


def yaw(yaw_moment=0) -> sp.Eq:
    """The yaw equation of (3); ``yaw_moment`` is an extra yaw moment (printed: none)."""
    return sp.Eq(
        Iz * rdot,
        q * L**5 * (C["N_rdot"] * rdot + C["N_rr"] * r * sp.Abs(r))
        + q * L**4 * (C["N_vdot"] * vdot + C["N_r"] * u * r + C["N_vr"] * sp.Abs(v) * r)
        + q * L**3 * (C["N_v"] * u * v + C["N_vv"] * v * sp.Abs(v) + C["N_delta"] * u**2 * delta)
        + yaw_moment,
    )


def equations(uu=u**2, surge_rudder=delta, yaw_moment=0) -> tuple[sp.Eq, sp.Eq, sp.Eq]:
    """(3) as printed, with three slots for the readings (see :func:`surge`, :func:`yaw`)."""
    return surge(uu, surge_rudder), sway(), yaw(yaw_moment)


def disturbance_moment() -> sp.Expr:
    """The yaw moment that gives the yaw acceleration dist_r in the yaw-only model (38)."""
    return (Iz - q * L**5 * C["N_rdot"]) * dist_r


def higher_order() -> tuple[sp.Expr, sp.Expr]:
    """The cubic sway force and yaw moment of Mariner-type models (not in (3); zero for WL-3).

    MSS's Y'_vvv v'^3 + Y'_vvr v'^2 r' on rho/2 l^2 U^2, with v' = v/U, r' = r l/U and the surge
    speed u for U as everywhere in (3): rho/2 l^2 (Y'_vvv v^3 + l Y'_vvr v^2 r)/u; the moment on
    rho/2 l^3 U^2 likewise. Zero derivative at straight running: no Nomoto parameter sees them.
    """
    return (
        q * L**2 * (C["Y_vvv"] * v**3 + L * C["Y_vvr"] * v**2 * r) / u,
        q * L**3 * (C["N_vvv"] * v**3 + L * C["N_vvr"] * v**2 * r) / u,
    )


def model(drag_reading: str = FIXED.surge_drag) -> tuple[sp.Eq, sp.Eq, sp.Eq]:
    """(3) with the readings: the surge drag of ``FIXED.surge_drag``, the surge rudder factor
    ``delta_surge`` (``Readings.rudder_surge`` at run time) and the disturbance moment
    (``Readings.disturbance``), and the higher-order terms a vehicle file may add."""
    surge_, sway_, yaw_ = equations(
        uu=surge_drag(drag_reading), surge_rudder=delta_surge, yaw_moment=disturbance_moment()
    )
    extra_sway, extra_yaw = higher_order()
    return surge_, sp.Eq(sway_.lhs, sway_.rhs + extra_sway), sp.Eq(yaw_.lhs, yaw_.rhs + extra_yaw)


PRINTED = equations()
MODEL = model()


def residuals(eqs=MODEL) -> sp.Matrix:
    """lhs - rhs of each equation of (3): zero on solutions."""
    return sp.Matrix([e.lhs - e.rhs for e in eqs])


def added_mass_matrix(eqs=MODEL) -> sp.Matrix:
    """The constant 2x2 matrix multiplying (vdot, rdot) in the sway and yaw equations of (3)."""
    return residuals(eqs)[1:, :].jacobian(sp.Matrix([vdot, rdot]))


@functools.cache
def solve_accelerations(eqs=MODEL) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(udot, vdot, rdot) from (3): surge alone, sway-yaw by inverting the added-mass matrix."""
    res = residuals(eqs)
    du = -res[0].subs(udot, 0) / sp.diff(res[0], udot)
    M = added_mass_matrix(eqs)
    f = -res[1:, :].subs({vdot: 0, rdot: 0})  # forces and moment without the accelerations
    dv, dr = M.adjugate() * f / M.det()
    return du, dv, dr


def satisfies_model(eqs, acc, n=3, seed=3) -> bool:
    """Exact check: the solved accelerations satisfy (3) at random rational points."""
    rng = random.Random(seed)
    res = residuals(eqs).subs({udot: acc[0], vdot: acc[1], rdot: acc[2]})
    syms = sorted(set().union(*(e.free_symbols for e in res)), key=lambda s: s.name)
    for _ in range(n):
        point = {
            s: sp.Rational(rng.randint(1, 97), rng.randint(1, 13)) * rng.choice((1, -1))
            if not s.is_positive
            else sp.Rational(rng.randint(1, 97), rng.randint(1, 13))
            for s in syms
        }
        if any(e.subs(point) != 0 for e in res):
            return False
    return True


def straight_thrust() -> sp.Expr:
    """tau_u holding surge speed u in straight running (v = r = delta = 0, udot = 0) from (3)."""
    (tau,) = sp.solve(residuals()[0].subs({udot: 0, v: 0, r: 0, delta_surge: 0}), tau_u)
    return tau


def is_homogeneous(eqs) -> bool:
    """Every additive term of each equation of (3) has the dimension of the first one."""
    M_, L_, T_ = sp.symbols("M_ L_ T_", positive=True)
    base = {M_, L_, T_}
    dims = {
        L: L_,
        m: M_,
        Iz: M_ * L_**2,
        rho: M_ / L_**3,
        u: L_ / T_,
        v: L_ / T_,
        r: 1 / T_,
        udot: L_ / T_**2,
        vdot: L_ / T_**2,
        rdot: 1 / T_**2,
        delta: 1,
        delta_surge: 1,
        tau_u: M_ * L_ / T_**2,
        dist_r: 1 / T_**2,
        **{c: 1 for c in C.values()},
    }
    for e in eqs:
        terms = [t.subs(dims) for t in sp.Add.make_args(sp.expand(e.lhs - e.rhs))]
        if any(sp.powsimp(t / terms[0]).free_symbols & base for t in terms):
            return False
    return True


def rhs_outputs() -> tuple[sp.Expr, ...]:
    """(dx, dy, dpsi, du, dv, dr): corrected kinematics (1)-(2) and the solved (3)."""
    du, dv, dr = solve_accelerations()
    assert satisfies_model(MODEL, (du, dv, dr)), "the solved accelerations do not satisfy (3)"
    eta_dot = rotation(psi) * sp.Matrix([u, v, r])
    return (eta_dot[0], eta_dot[1], eta_dot[2], du, dv, dr)


@functools.cache
def wl3():
    """The bundled WL-3 vehicle (the numbers of Tables 1-3 and the file's readings)."""
    return load_vehicle("wl3")


def vehicle_values(veh) -> dict:
    """{symbol: number} for a vehicle's coefficients (L, m, Iz, rho and the primed ones)."""
    return {BY_NAME[k]: x for k, x in veh.coeffs.items()}


def wl3_domain(*names: str, spread: float = 0.2) -> tuple[tuple[str, float, float], ...]:
    """Sampling ranges for the law tests: coefficients within +-spread of the WL-3 values."""
    coeffs = wl3().coeffs
    out = []
    for name in names:
        a, b = coeffs[name] * (1 - spread), coeffs[name] * (1 + spread)
        out.append((name, min(a, b), max(a, b)))
    return tuple(out)


STATE_DOMAIN = (
    ("psi", -3.2, 3.2),
    ("u", 0.2, 3.0),
    ("v", -0.5, 0.5),
    ("r", -0.5, 0.5),
    ("delta", -0.45, 0.45),
    ("delta_surge", -0.45, 0.45),
    ("tau_u", 0.0, 200.0),
    ("dist_r", -0.1, 0.1),
)
PHYSICAL = ("L", "m", "Iz", "rho")
#: Sampling ranges of the higher-order terms (zero for WL-3): the Mariner's magnitudes (MSS).
HIGHER_ORDER_DOMAIN = tuple((name, -0.2, 0.2) for name in HIGHER_ORDER)


# --- checks: one Equation record per printed form ------------------------------------------


def check_homogeneity() -> Equation:
    """(3): every additive term of each equation has the dimension of its first term."""
    ok = is_homogeneous(PRINTED) and is_homogeneous(MODEL)
    return Equation(
        number="3",
        title="WL-3 model: dimensional homogeneity",
        printed=latex_system(PRINTED),
        derived=latex_system(PRINTED),
        verdict="confirmed" if ok else "erratum",
        note=NOTES("3-homogeneity"),
    )


def check_surge_drag(reading: str = FIXED.surge_drag) -> Equation:
    """(3): X'_uu u^2 as printed against the reading; ambiguous when they differ only astern."""
    printed, chosen = surge(), model(reading)[0]
    diff = printed.rhs - chosen.rhs.subs(delta_surge, delta)
    ahead = is_zero(diff.subs(u, sp.Symbol("p", positive=True)))
    return Equation(
        number="3",
        title="surge drag X'_uu u^2",
        printed=latex(printed.rhs),
        derived=latex(chosen.rhs.subs(delta_surge, delta)),
        verdict="confirmed" if is_zero(diff) else "ambiguous" if ahead else "erratum",
        note=NOTES("3-surge-drag"),
    )


def check_surge_rudder() -> Equation:
    """(3): X'_delta u^2 delta as printed (odd in delta) against the passive-rudder delta^2;
    the runtime reading ``Readings.rudder_surge`` chooses (the law takes the factor)."""
    printed, physical = C["X_delta"] * u**2 * delta, C["X_delta"] * u**2 * delta**2
    veh = wl3()
    vals = {**vehicle_values(veh), u: veh.u0}
    force = float((q * L**2 * C["X_delta"] * u**2).subs(vals))
    dm = veh.delta_max
    return Equation(
        number="3",
        title="surge rudder term X'_delta u^2 delta",
        printed=latex(printed),
        derived=latex(physical),
        verdict="confirmed" if is_zero(printed - physical) else "ambiguous",
        note=NOTES(
            "3-surge-rudder",
            u0=veh.u0,
            dmax=dm,
            at_plus=force * dm,
            at_minus=-force * dm,
            squared=force * dm**2,
            drag=float((q * L**2 * C["X_uu"] * u**2).subs(vals)),
        ),
    )


def check_disturbance() -> Equation:
    """(3): the yaw equation as printed (no disturbance) against the one with the disturbance
    moment of ``Readings.disturbance = "yaw-acceleration"``."""
    printed, chosen = yaw(), yaw(disturbance_moment())
    return Equation(
        number="3",
        title="sea disturbance in (3)",
        printed=latex(sp.Eq(printed.lhs, printed.rhs)),
        derived=latex(sp.Eq(chosen.lhs, chosen.rhs)),
        verdict="confirmed" if is_zero(printed.rhs - chosen.rhs) else "ambiguous",
        note=NOTES("3-disturbance"),
    )


def solved_form() -> str:
    """The Markdown after the equations: the solved accelerations and the straight thrust."""
    return NOTES(
        "solved-form",
        du=latex(solve_accelerations()[0]),
        M=latex(added_mass_matrix()),
        thrust=latex(straight_thrust()),
    )


# --- the centre-of-gravity offset and the vehicle files' conventions ---------------------------

xG = sp.Symbol("xG", real=True)
LATEX_NAMES[xG] = "x_G"


def equations_with_cg() -> tuple[sp.Eq, sp.Eq, sp.Eq]:
    """(3) with the centre of gravity x_G ahead of the origin of {B} (I_z about the origin).

    The rigid-body side gains the mass-matrix terms m x_G rdot (sway) and m x_G vdot (yaw) and the
    Coriolis/centripetal terms -m x_G r^2 (surge) and m x_G u r (yaw); x_G = 0 is (3) as used.
    """
    surge_, sway_, yaw_ = MODEL
    return (
        sp.Eq(surge_.lhs - m * xG * r**2, surge_.rhs),
        sp.Eq(sway_.lhs + m * xG * rdot, sway_.rhs),
        sp.Eq(yaw_.lhs + m * xG * (vdot + u * r), yaw_.rhs),
    )


def primed_rigid_body_term(sign: float, power: int) -> sp.Expr:
    """sign m' x'G^power in the prime system: m' = m/(rho/2 l^3), x'G = x_G/l."""
    return sp.nsimplify(sign) * (m / (q * L**3)) * (xG / L) ** power


def _shifted(table: dict) -> dict:
    return {C[k]: C[k] + primed_rigid_body_term(*term) for k, term in table.items()}


def cg_fold_holds() -> bool:
    """(3) with x_G equals (3) at x_G = 0 with the coefficients of ``vehicle.CG_FOLD`` shifted by
    their sign m' x'G (exactly, as polynomials in every symbol)."""
    folded = residuals(MODEL).subs(_shifted(CG_FOLD), simultaneous=True)
    return is_zero(residuals(equations_with_cg()) - folded)


def rigid_body_convention_holds() -> bool:
    """MSS's convention (``vehicle.RIGID_BODY``): its X_vr, X_rr, Y_r, N_r hold the rigid-body
    Coriolis terms of (3) with x_G. (3) with x_G and hydrodynamic coefficients equals the same
    equations with those terms dropped from the left and the coefficients shifted (exactly)."""
    coriolis = sp.Matrix([-m * v * r - m * xG * r**2, m * u * r, m * xG * u * r])
    with_cg = residuals(equations_with_cg())
    mss = (with_cg - coriolis).subs(_shifted(RIGID_BODY), simultaneous=True)
    return is_zero(with_cg - mss)


def dimensional_units_hold() -> bool:
    """The SI unit of each coefficient's dimensional form (``vehicle.DIMENSIONAL_UNIT``) is that of
    the rho/2 l^k multiplying it in (3): kg m^(k-3)."""
    states = {s: 1 for s in (u, v, r, udot, vdot, rdot, delta, delta_surge)} | {dist_r: 0}
    M_, L_ = sp.symbols("M_ L_", positive=True)
    for name, c in C.items():
        factor = -sum(sp.diff(e, c) for e in residuals(MODEL)).subs(states)  # rho/2 l^k
        mass, length, time = dimension(DIMENSIONAL_UNIT[name])
        ratio = sp.powsimp(factor.subs({rho: M_ / L_**3, L: L_}) / (M_**mass * L_**length))
        if time != 0 or ratio != sp.Rational(1, 2):
            return False
    return True


def higher_order_md() -> str:
    """The Markdown on the higher-order terms the runtime model adds to (3)."""
    extra_sway, extra_yaw = higher_order()
    return NOTES("higher-order", sway=latex(extra_sway), yaw=latex(extra_yaw))


def cg_and_conventions() -> str:
    """The Markdown on x_G and the coefficient conventions (the three tables checked here)."""
    assert cg_fold_holds(), "vehicle.CG_FOLD is not (3) with x_G"
    assert rigid_body_convention_holds(), "vehicle.RIGID_BODY is not the Coriolis terms of (3)"
    assert dimensional_units_hold(), "vehicle.DIMENSIONAL_UNIT is not the prime system of (3)"
    mp, xGp = sp.Symbol("m_p"), sp.Symbol("xG_p")
    names = {mp: "m'", xGp: "x'_G"}

    def shifted(table):
        return ", ".join(
            "$" + latex(C[k] + sp.nsimplify(sg) * mp * xGp**p, names) + "$"
            for k, (sg, p) in table.items()
        )

    return NOTES(
        "cg-and-conventions",
        with_cg=latex_system(equations_with_cg()),
        fold=shifted(CG_FOLD),
        folded=", ".join(f"${latex(C[k])}$" for k in CG_FOLD),
        rigid=", ".join(f"${latex(C[k])}$" for k in RIGID_BODY),
        rigid_terms=shifted(RIGID_BODY),
        units=", ".join(f"{k} [{unit}]" for k, unit in DIMENSIONAL_UNIT.items()),
    )


# --- laws handed to the code generator -------------------------------------------------------


def laws() -> list[Law]:
    """wl3_rhs (1)-(3) and straight_thrust (3)."""
    return [
        Law(
            name="wl3_rhs",
            args=(psi, u, v, r, delta, delta_surge, tau_u, dist_r, L, m, Iz, rho)
            + tuple(C[n] for n in COEFFICIENT_NAMES),
            outputs=rhs_outputs(),
            equation="(1)-(3)",
            doc="""WL-3 3-DOF model (3) with the corrected kinematics (1)-(2): state derivative.

Returns (dx, dy, dpsi, du, dv, dr) in {I} (x north, y east, psi clockwise from north) and {B}.
`delta_surge` is the factor multiplying X'_delta u^2 in the surge equation (delta**2 or delta per
Readings.rudder_surge); `dist_r` is the sea disturbance as a Nomoto-form yaw acceleration (rad/s^2),
entering as the yaw moment (Iz - rho/2 L^5 N'_rdot) dist_r; `tau_u` is the thrust (N). The rudder
is not clipped here (the plant clips it). SI units, radians; coefficients are the primed ones.
Y_vvv, Y_vvr, N_vvv, N_vvr are the higher-order sway-yaw terms some vehicles add to (3) (the
Mariner's cubic terms; zero for WL-3), multiplying v^3/u and L v^2 r/u; u > 0.""",
            domain=STATE_DOMAIN
            + wl3_domain(*PHYSICAL, *(n for n in COEFFICIENT_NAMES if n not in HIGHER_ORDER))
            + HIGHER_ORDER_DOMAIN,
        ),
        Law(
            name="straight_thrust",
            args=(u, L, rho, C["X_uu"]),
            outputs=straight_thrust(),
            equation="(3)",
            doc="""Thrust tau_u (N) that holds surge speed u (m/s) in straight running.

The surge equation of (3) at v = r = delta = 0, udot = 0: the hull drag -rho/2 L^2 X'_uu u|u|.""",
            domain=(("u", -3.0, 3.0),) + wl3_domain("L", "rho", "X_uu"),
        ),
    ]


def build() -> Section:
    return Section(
        module="wl3_model",
        title="WL-3 model (3)",
        intro=NOTES("intro"),
        equations=[
            check_homogeneity(),
            check_surge_drag(),
            check_surge_rudder(),
            check_disturbance(),
        ],
        laws=laws(),
        extra_md="\n\n".join((solved_form(), higher_order_md(), cg_and_conventions())),
    )
