"""Model (3): the WL-3 3-DOF horizontal-plane dynamics, solved for the accelerations.

(3) is transcribed with the paper's symbols (surge, sway, yaw; m, I_z, rho, l and the primed
coefficients of Tables 2-3, named as the vehicle file's keys). Three readings are needed to run
it, each recorded as ``ambiguous`` with the evidence:

- the surge drag X'_uu multiplies u|u| (Table 2 labels it X'_{u|u|}; (3) prints u^2);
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
from sptoc.derivations.record import Equation, Section

# --- symbols -------------------------------------------------------------------------------
L, m, Iz, rho = sp.symbols("L m Iz rho", positive=True)
u, v, r, delta, delta_surge, tau_u, dist_r = sp.symbols(
    "u v r delta delta_surge tau_u dist_r", real=True
)
udot, vdot, rdot = sp.symbols("udot vdot rdot", real=True)

#: The primed coefficients of (3), Tables 2-3, by the vehicle file's keys.
COEFF_NAMES = (
    "X_udot",
    "X_uu",
    "X_vr",
    "X_rr",
    "X_delta",
    "Y_vdot",
    "Y_rdot",
    "Y_vv",
    "Y_rr",
    "Y_r",
    "Y_v",
    "Y_delta",
    "N_rdot",
    "N_vdot",
    "N_vv",
    "N_rr",
    "N_r",
    "N_v",
    "N_vr",
    "N_delta",
)
C = {name: sp.Symbol(name, real=True) for name in COEFF_NAMES}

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


def equations(uu=u**2, surge_rudder=delta, yaw_moment=0) -> tuple[sp.Eq, sp.Eq, sp.Eq]:
    """(3) as printed, with three slots for the readings.

    ``uu`` is what X'_uu multiplies (printed u^2), ``surge_rudder`` what X'_delta u^2 multiplies
    (printed delta), ``yaw_moment`` an extra yaw moment (printed: none).
    """
    surge = sp.Eq(
        m * (udot - v * r),
        q * L**4 * C["X_rr"] * r**2
        + q * L**3 * (C["X_udot"] * udot + C["X_vr"] * v * r)
        + q * L**2 * (C["X_uu"] * uu + C["X_delta"] * u**2 * surge_rudder)
        + tau_u,
    )
    sway = sp.Eq(
        m * (vdot + u * r),
        q * L**4 * (C["Y_rdot"] * rdot + C["Y_rr"] * r * sp.Abs(r))
        + q * L**3 * (C["Y_vdot"] * vdot + C["Y_r"] * u * r)
        + q * L**2 * (C["Y_v"] * u * v + C["Y_vv"] * v * sp.Abs(v) + C["Y_delta"] * u**2 * delta),
    )
    yaw = sp.Eq(
        Iz * rdot,
        q * L**5 * (C["N_rdot"] * rdot + C["N_rr"] * r * sp.Abs(r))
        + q * L**4 * (C["N_vdot"] * vdot + C["N_r"] * u * r + C["N_vr"] * sp.Abs(v) * r)
        + q * L**3 * (C["N_v"] * u * v + C["N_vv"] * v * sp.Abs(v) + C["N_delta"] * u**2 * delta)
        + yaw_moment,
    )
    return surge, sway, yaw


#: The yaw moment that gives the yaw acceleration dist_r in the yaw-only model (38).
DISTURBANCE_MOMENT = (Iz - q * L**5 * C["N_rdot"]) * dist_r

PRINTED = equations()
MODEL = equations(uu=u * sp.Abs(u), surge_rudder=delta_surge, yaw_moment=DISTURBANCE_MOMENT)


def residuals(eqs=MODEL) -> sp.Matrix:
    """lhs - rhs of each equation of (3): zero on solutions."""
    return sp.Matrix([e.lhs - e.rhs for e in eqs])


def added_mass_matrix(eqs=MODEL) -> sp.Matrix:
    """The constant 2x2 matrix multiplying (vdot, rdot) in the sway and yaw equations of (3)."""
    return residuals(eqs)[1:, :].jacobian(sp.Matrix([vdot, rdot]))


def solve_accelerations(eqs=MODEL) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(udot, vdot, rdot) from (3): surge alone, sway-yaw by inverting the added-mass matrix."""
    res = residuals(eqs)
    du = -res[0].subs(udot, 0) / sp.diff(res[0], udot)
    M = added_mass_matrix(eqs)
    f = -res[1:, :].subs({vdot: 0, rdot: 0})  # forces and moment without the accelerations
    dv, dr = M.adjugate() * f / M.det()
    return du, dv, dr


def _check_by_substitution(eqs, acc, n=3, seed=3) -> bool:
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


def straight_thrust_expr() -> sp.Expr:
    """tau_u holding surge speed u in straight running (v = r = delta = 0, udot = 0) from (3)."""
    surge = residuals()[0].subs({udot: 0, v: 0, r: 0, delta_surge: 0})
    (tau,) = sp.solve(surge, tau_u)
    return tau


def _dimension_check(eqs) -> bool:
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


def rhs_outputs(acc=None) -> tuple[sp.Expr, ...]:
    """(dx, dy, dpsi, du, dv, dr): corrected kinematics (1)-(2) and the solved (3)."""
    du, dv, dr = solve_accelerations() if acc is None else acc
    eta_dot = rotation(psi) * sp.Matrix([u, v, r])
    return (eta_dot[0], eta_dot[1], eta_dot[2], du, dv, dr)


@functools.cache
def wl3():
    """The bundled WL-3 vehicle (the numbers of Tables 1-3 and the file's readings)."""
    from sptoc.vehicle import load_vehicle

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


def _surge_rudder_numbers() -> str:
    """Size of the surge rudder term under both readings at u0 and delta_max (WL-3 values)."""
    veh = wl3()
    vals = {**vehicle_values(veh), u: veh.u0}
    force = float((q * L**2 * C["X_delta"] * u**2).subs(vals))
    drag = float((q * L**2 * C["X_uu"] * u**2).subs(vals))
    dm = veh.delta_max
    return (
        f"At $u_0$ = {veh.u0:g} m/s and $\\delta_{{max}}$ = {dm:.4f} rad (WL-3 values): "
        f"$\\rho/2\\, l^2 X'_\\delta u^2 \\delta$ = {force * dm:+.3f} N at $+\\delta_{{max}}$ "
        f"and {-force * dm:+.3f} N at $-\\delta_{{max}}$ as printed; "
        f"$\\rho/2\\, l^2 X'_\\delta u^2 \\delta^2$ = {force * dm**2:+.3f} N for either sign; "
        f"the hull drag $\\rho/2\\, l^2 X'_{{u|u|}} u^2$ is {drag:+.3f} N."
    )


def build() -> Section:
    acc = solve_accelerations()
    assert _check_by_substitution(MODEL, acc), "the solved accelerations do not satisfy (3)"
    assert _dimension_check(PRINTED) and _dimension_check(MODEL), "(3) is not homogeneous"
    thrust = straight_thrust_expr()
    outputs = rhs_outputs(acc)
    coeff_args = tuple(C[n] for n in COEFF_NAMES)
    args = (psi, u, v, r, delta, delta_surge, tau_u, dist_r, L, m, Iz, rho) + coeff_args
    domain = STATE_DOMAIN + wl3_domain(*PHYSICAL, *COEFF_NAMES)

    surge_p, sway_p, yaw_p = PRINTED
    surge_d, _, yaw_d = MODEL
    eqs = [
        Equation(
            number="3",
            title="WL-3 model: dimensional homogeneity",
            printed=latex_system(PRINTED),
            derived=latex_system(PRINTED),
            verdict="confirmed",
            note=r"""
Every additive term of the surge and sway equations has the dimension of a force
($\mathrm{kg\,m\,s^{-2}}$) and every term of the yaw equation that of a moment
($\mathrm{kg\,m^2\,s^{-2}}$), with $\rho$ in $\mathrm{kg\,m^{-3}}$, $l$ in m and dimensionless
primed coefficients (checked term by term). So the powers of $l$ in (3) are consistent with the
usual non-dimensionalisation (forces on $\rho/2\, l^2 u^2$, moments on $\rho/2\, l^3 u^2$), and
Tables 2-3 can be used as printed. The origin of $\{B\}$ is the centre of mass ($x_G = 0$), so
there are no $m x_G$ terms.
""",
        ),
        Equation(
            number="3",
            title="surge drag X'_uu u^2",
            printed=latex(surge_p.rhs),
            derived=latex(surge_d.rhs.subs(delta_surge, delta)),
            verdict="ambiguous",
            note=r"""
(3) prints $X'_{uu} u^2$, Table 2 names the coefficient $X'_{u|u|}$. Reading taken: $u|u|$
(quadratic drag, opposing the motion in either direction). The two are identical for $u \ge 0$,
which is every case of the paper, so the choice changes no result; it only keeps the model
physical if it is ever run astern.
""",
        ),
        Equation(
            number="3",
            title="surge rudder term X'_delta u^2 delta",
            printed=latex(C["X_delta"] * u**2 * delta),
            derived=latex(C["X_delta"] * u**2 * delta**2),
            verdict="ambiguous",
            note=r"""
(3) prints $X'_\delta u^2 \delta$, odd in $\delta$: with $X'_\delta < 0$ (Table 3) a rudder
deflection to one side brakes the vehicle and to the other side pushes it forward, which a
passive rudder cannot do (its induced drag is even in $\delta$; the physical form is
$X'_\delta u^2 \delta^2$, shown as "derived"). Reading taken for the reproduction: **as printed**,
because it is the model the paper simulated and it reproduces Table 8 more closely (the sum of the
six relative differences to the paper is about 13 % as printed against 31 % with $\delta^2$; both
are within 15 % case by case, see the assumptions register of `sptoc reproduce`). For another
vehicle, or physical studies, choose `Readings.rudder_surge = "delta-squared"`. The generated
`wl3_rhs` takes the factor as the argument `delta_surge` $=\delta_s$; the runtime passes $\delta$
("printed", the default) or $\delta^2$ ("delta-squared").
"""
            + _surge_rudder_numbers(),
        ),
        Equation(
            number="3",
            title="sea disturbance in (3)",
            printed=latex(sp.Eq(yaw_p.lhs, yaw_p.rhs)),
            derived=latex(sp.Eq(yaw_d.lhs, yaw_d.rhs)),
            verdict="ambiguous",
            note=r"""
Section IV gives the disturbance as $\tau_{rd} = \tilde b \cdot (-5^\circ)$ for $t \ge 150$ s, a
yaw acceleration in the units of the Nomoto form ($\dot r = -r/T + b\delta + \tau_{rd}$), and
does not say how it enters (3). Reading taken (`Readings.disturbance = "yaw-acceleration"`):
it is the yaw moment $(I_z - \frac{\rho}{2} l^5 N'_{\dot r})\, d_r$ with $d_r = \tau_{rd}$, which
gives exactly the yaw acceleration $d_r$ in the yaw-only model (38) (the sway coupling of (3)
then shares it between $\dot v$ and $\dot r$ as it does the rudder moment). The alternative
"rudder-offset" ($-5^\circ$ added to the rudder in all of (3)) needs no law: the runtime adds the
offset to $\delta$ and passes $d_r = 0$.
""",
        ),
    ]
    M = added_mass_matrix()
    extra = (
        "Solved form. Surge is decoupled:\n\n"
        f"$$ \\dot u = {latex(acc[0])} $$\n\n"
        "Sway and yaw are coupled through the added-mass matrix\n\n"
        f"$$ M = {latex(M)}, \\qquad "
        "M \\begin{pmatrix} \\dot v \\\\ \\dot r \\end{pmatrix} = f, $$\n\n"
        "inverted symbolically ($M^{-1} = \\operatorname{adj} M / \\det M$, not simplified; the "
        "generated code shares subexpressions by CSE). The solution is checked by substituting it "
        "back into (3) at exact rational points, independently of the solve.\n\n"
        "Straight running ($v = r = \\delta = 0$, $\\dot u = 0$) at surge speed $u$ needs the "
        "thrust\n\n"
        f"$$ \\tau_u = {latex(thrust)} $$\n\n"
        "which is how the propeller's speed table becomes a thrust (`straight_thrust`). Rudder "
        "saturation is not part of the law: the plant clips the rudder before calling it."
    )
    laws = [
        Law(
            name="wl3_rhs",
            args=args,
            outputs=outputs,
            equation="(1)-(3)",
            doc="""WL-3 3-DOF model (3) with the corrected kinematics (1)-(2): state derivative.

Returns (dx, dy, dpsi, du, dv, dr) in {I} (x north, y east, psi clockwise from north) and {B}.
`delta_surge` is the factor multiplying X'_delta u^2 in the surge equation (delta**2 or delta per
Readings.rudder_surge); `dist_r` is the sea disturbance as a Nomoto-form yaw acceleration (rad/s^2),
entering as the yaw moment (Iz - rho/2 L^5 N'_rdot) dist_r; `tau_u` is the thrust (N). The rudder
is not clipped here (the plant clips it). SI units, radians; coefficients are the primed ones.""",
            domain=domain,
        ),
        Law(
            name="straight_thrust",
            args=(u, L, rho, C["X_uu"]),
            outputs=thrust,
            equation="(3)",
            doc="""Thrust tau_u (N) that holds surge speed u (m/s) in straight running.

The surge equation of (3) at v = r = delta = 0, udot = 0: the hull drag -rho/2 L^2 X'_uu u|u|.""",
            domain=(("u", -3.0, 3.0),) + wl3_domain("L", "rho", "X_uu"),
        ),
    ]
    return Section(
        module="wl3_model",
        title="WL-3 model (3)",
        intro=r"""
Model (3) transcribed with the paper's symbols: surge, sway and yaw of the WL-3 in the
horizontal plane, with the dimensionless coefficients of Tables 2-3. Three places need a
reading (below); the model the runtime uses is (3) with those readings, solved for
$(\dot u, \dot v, \dot r)$ and completed by the corrected kinematics (1)-(2).
""",
        equations=eqs,
        laws=laws,
        extra_md=extra,
    )
