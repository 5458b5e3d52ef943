"""RATETOC, beyond the paper: the braking curve of a rate-limited rudder on the Nomoto model (8).

TOC's switching curve (15) brakes with an instant reversal of the rudder. A real rudder moves at
most at R: the time-optimal rest-to-rest manoeuvre ends with a ramp to the opposite bound, a hold
there and a ramp back to amidships (a trapezoid; a triangle when the hold would be negative),
arriving with r = 0 and delta = 0. Every arc is the closed form ``nomoto_rate_arc`` of
``derivations/rudder_rate.py`` (:func:`sptoc.derivations.rudder_rate.ramp_solution`).

In the step's direction (e = s psi_e the heading still to go, rho = s r, d = s delta, s the
step's sign) the braking from (rho, d) is

- trapezoid: ramp at -R from d to -delta_max ((d + delta_max)/R), hold for h, ramp at +R back to
  0 (delta_max/R). The final yaw rate is affine in X = e^(-h/T), so r = 0 at the end gives X in
  closed form (:func:`trapezoid`, generated ``trapezoid_hold``), and the braking distance D is
  the heading turned, with h = -T ln X (generated ``trapezoid_distance``). It is the braking
  curve when X <= 1 (h >= 0);
- triangle: ramp at -R from d down to delta_1 >= -delta_max, ramp at +R back to 0. The final
  yaw rate is transcendental in delta_1; :func:`triangle` gives it, its derivative in delta_1
  (for the controller's Newton iteration) and the distance (generated ``triangle_end``). With
  delta_1 = d it is the ramp back from the present rudder: the braking ends (the ramp back
  starts) when its final yaw rate is <= 0.

The servo lag T_s is left out of the curve: with a rate limit it costs O(T_s^2) only
(``lag_rate_order`` of derivations/rudder_rate.py: the lagged ramp has the rate-limited ramp's
rate; it differs where it meets the bound, by the area R T_s^2 / 2).
"""

from __future__ import annotations

import sympy as sp

from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Notes, Section, is_zero
from sptoc.derivations.rudder_rate import arc, ramp_solution

NOTES = Notes("ratetoc")

K, T, dmax, R = sp.symbols("K T delta_max R", positive=True)
rho, d, delta_1 = sp.symbols("rho d delta_1", real=True)
X, h = sp.symbols("X h", positive=True)


def _hold_as_x(state):
    """An arc state with e^(-h/T) written X (the hold's exponential as a symbol)."""
    return tuple(sp.expand(sp.expand(e).subs(sp.exp(-h / T), X)) for e in state)


def trapezoid(solution) -> tuple[sp.Expr, sp.Expr]:
    """(X, D): the hold's X = e^(-h/T) that ends the trapezoidal braking from (rho, d) with
    r = 0, and the heading turned by the whole braking as a function of h. Checked: the rudder
    ends at 0, the final yaw rate is affine in X and vanishes at the X returned."""
    st = arc(solution, (0, rho, d), -R, (d + dmax) / R)
    st = arc(solution, st, 0, h)
    st = arc(solution, st, R, dmax / R)
    assert is_zero(st[2])
    r_end = _hold_as_x(st)[1]
    assert sp.diff(r_end, X, 2) == 0
    (x_stop,) = sp.solve(sp.Eq(r_end, 0), X)
    assert is_zero(r_end.subs(X, x_stop))
    distance = sp.expand(-st[0])
    return sp.simplify(x_stop), distance


def triangle(solution) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(r_end, d r_end / d delta_1, D) of the triangular braking from (rho, d): ramp at -R to
    delta_1, ramp at +R back to 0. Checked: the rudder ends at 0, and at delta_1 = -delta_max
    the final yaw rate and distance equal the trapezoid's with h = 0."""
    st = arc(solution, (0, rho, d), -R, (d - delta_1) / R)
    st = arc(solution, st, R, -delta_1 / R)
    assert is_zero(st[2])
    trap = arc(solution, arc(solution, (0, rho, d), -R, (d + dmax) / R), R, dmax / R)
    for a, b in zip(st[:2], trap[:2], strict=True):
        assert is_zero(sp.simplify(a.subs(delta_1, -dmax) - b))
    r_end = sp.expand(st[1])
    return r_end, sp.diff(r_end, delta_1), sp.expand(-st[0])


def laws(x_stop, trap_distance, tri) -> list[Law]:
    r_end, slope, tri_distance = tri
    return [
        Law(
            "trapezoid_hold",
            (rho, d, K, T, R, dmax),
            x_stop,
            "(8) with d delta/dt = -R, 0, +R",
            "X = e^(-h/T) of the hold at -delta_max that ends the braking from (rho, d) (ramp "
            "down, hold h, ramp back to 0) with r = 0; the braking is a trapezoid when X <= 1.",
            domain=(
                ("rho", 0.0, 0.2),
                ("d", -0.4, 0.4),
                ("K", 0.05, 1.0),
                ("T", 0.3, 2.0),
                ("R", 0.04, 1.2),
                ("delta_max", 0.4, 0.6),
            ),
        ),
        Law(
            "trapezoid_distance",
            (rho, d, h, K, T, R, dmax),
            trap_distance,
            "(8) with d delta/dt = -R, 0, +R",
            "D: the heading turned by the trapezoidal braking from (rho, d) with the hold h at "
            "-delta_max (h = -T ln X, X of trapezoid_hold).",
            domain=(
                ("rho", 0.0, 0.2),
                ("d", -0.4, 0.4),
                ("h", 0.0, 5.0),
                ("K", 0.05, 1.0),
                ("T", 0.3, 2.0),
                ("R", 0.04, 1.2),
                ("delta_max", 0.4, 0.6),
            ),
        ),
        Law(
            "triangle_end",
            (rho, d, delta_1, K, T, R),
            (r_end, slope, tri_distance),
            "(8) with d delta/dt = -R, +R",
            "(r_end, d r_end/d delta_1, D) of the triangular braking from (rho, d): ramp down "
            "to delta_1, ramp back to 0; with delta_1 = d the ramp back from the present rudder.",
            domain=(
                ("rho", 0.0, 0.2),
                ("d", -0.4, 0.4),
                ("delta_1", -0.4, 0.0),
                ("K", 0.05, 1.0),
                ("T", 0.3, 2.0),
                ("R", 0.04, 1.2),
            ),
        ),
    ]


def build() -> Section:
    solution = ramp_solution()
    x_stop, trap_distance = trapezoid(solution)
    tri = triangle(solution)
    return Section(
        module="ratetoc",
        title="RATETOC: the braking curve of a rate-limited rudder (beyond the paper)",
        intro=NOTES("intro"),
        equations=[],
        laws=laws(x_stop, trap_distance, tri),
        extra_md=NOTES("curve", x_stop=sp.latex(x_stop)),
        beyond_paper=True,
    )
