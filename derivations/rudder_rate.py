"""A rate-limited rudder on the Nomoto model (8), beyond the paper: the arcs of the trapezoidal
rudder in closed form, and the first-order cost of the rate limit.

The rudder becomes a state, d delta/dt = u with |u| <= R (the rate limit) and |delta| <=
delta_max. On each arc of the time-optimal rudder u is constant: +-R on a ramp, 0 where the
rudder is held at +-delta_max. :func:`ramp_solution` solves (8) under a constant u by ``dsolve``
(the generated ``nomoto_rate_arc``, with which the closed-form-in-arcs shooting of
``sptoc.verify.adjusting`` cross-checks the OCP). :func:`ramp_first_order` expands a ramp in its
duration; :func:`rest_constant` and :func:`adjusting_constant` derive how much the rate limit
costs to first order in tau = delta_max / R (the time the rudder takes from amidships to full):
t_f(R) = t_f(inf) + c tau + O(tau^2), c = 1 rest-to-rest and c = 1/2 for the 2 % adjusting time
entered under full rudder.

The simulator's real rudder is the same model: :func:`servo` gives the rudder rate of the
first-order servo T_s delta_dot = delta_c - delta, rate-limited to |delta_dot| <= R (generated
``servo_lag``, ``servo_rate``; with no lag the servo's T_s is the sample time Ts, evaluated once
per sample: the rudder ramps to the command by the next sample, at most at R, and is the OCP's
d delta/dt = u with |u| <= R). :func:`quantiser` is a sensor's resolution (generated
``quantise``).
"""

from __future__ import annotations

import sympy as sp

from sptoc.derivations.codegen import Law
from sptoc.derivations.record import Notes, Section, is_zero

NOTES = Notes("rudder_rate")

t, s = sp.symbols("t s", real=True)
K, T, dmax, tau = sp.symbols("K T delta_max tau", positive=True)
psi_e0, r0, delta0, u = sp.symbols("psi_e0 r0 delta0 u", real=True)
psi_e, r, delta = sp.symbols("psi_e r delta", real=True)
h1, h2, band = sp.symbols("h1 h2 b", positive=True)
D, c = sp.symbols("D c", real=True)
rate = sp.Symbol("rate", positive=True)
delta_c, y = sp.symbols("delta_c y", real=True)
T_s, q, Ts = sp.symbols("T_s q T_sample", positive=True)

_NAMES = {dmax: r"\delta_{\max}", psi_e0: r"\psi_{e0}", r0: "r_0", delta0: r"\delta_0", rate: "R"}


def _tex(e) -> str:
    return sp.latex(e, symbol_names=_NAMES)


def ramp_solution() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(psi_e, r, delta) at time t of (8) with d delta/dt = u held, from (psi_e0, r0, delta0):
    r by ``dsolve`` of T r' + r = K delta(t), psi_e = psi_e0 - integral of r. Checked: the three
    state equations and the initial state hold identically."""
    x2 = sp.Function("x2")
    delta_t = delta0 + u * t
    sol = sp.dsolve(sp.Eq(x2(t).diff(t), (-x2(t) + K * delta_t) / T), x2(t), ics={x2(0): r0})
    r_t = sp.expand(sol.rhs)
    psi_t = sp.expand(psi_e0 - sp.integrate(r_t.subs(t, s), (s, 0, t)))
    assert is_zero(psi_t.diff(t) + r_t)
    assert is_zero(r_t.diff(t) - (-r_t + K * delta_t) / T)
    assert is_zero(psi_t.subs(t, 0) - psi_e0) and is_zero(r_t.subs(t, 0) - r0)
    return psi_t, r_t, delta_t


def arc(solution, state, rate, duration) -> tuple[sp.Expr, ...]:
    """The state after an arc of constant rudder rate ``rate`` lasting ``duration``."""
    sub = {psi_e0: state[0], r0: state[1], delta0: state[2], u: rate, t: duration}
    return tuple(sp.expand(e.subs(sub, simultaneous=True)) for e in solution)


def ramp_first_order(solution) -> tuple[sp.Expr, ...]:
    """The state after a ramp that changes the rudder by D in c tau (rate D / (c tau)) from
    (psi_e, r, delta), to first order in tau. It equals the rudder delta + D/2 (the ramp's mean)
    held for c tau: to first order a ramp is a step delayed by half its duration (checked)."""
    ramp = arc(solution, (psi_e, r, delta), D / (c * tau), c * tau)
    first = tuple(sp.series(e, tau, 0, 2).removeO() for e in ramp)
    held = arc(solution, (psi_e, r, delta + D / 2), 0, c * tau)
    held_first = tuple(sp.series(e, tau, 0, 2).removeO() for e in held)
    assert all(is_zero(a - b) for a, b in zip(first[:2], held_first[:2], strict=True))
    assert is_zero(first[2] - (delta + D))
    return first


def _ramp(first, state, change, share):
    sub = {psi_e: state[0], r: state[1], delta: state[2], D: change, c: share}
    return tuple(sp.expand(e.subs(sub, simultaneous=True)) for e in first)


def rest_constant(solution, first) -> sp.Expr:
    """d t_f / d tau at tau = 0 rest-to-rest: the trapezoid (ramp tau to +delta_max, hold h1,
    ramp 2 tau to -delta_max, hold h2, ramp tau back to zero) with t_f = 4 tau + h1 + h2; its
    end conditions psi_e = r = 0 fix h1(tau), h2(tau) (implicit function theorem at the
    bang-bang optimum tau = 0, where r = 0 gives e^(-h2/T) = 1 / (2 - e^(-h1/T))). Equals 1."""
    st = _ramp(first, (psi_e0, 0, 0), dmax, 1)
    st = arc(solution, st, 0, h1)
    st = _ramp(first, st, -2 * dmax, 2)
    st = arc(solution, st, 0, h2)
    st = _ramp(first, st, dmax, 1)
    assert is_zero(st[2])
    F0 = sp.Matrix([e.subs(tau, 0) for e in st[:2]])
    F1 = sp.Matrix([e.coeff(tau, 1) for e in st[:2]])
    dh = -F0.jacobian([h1, h2]).LUsolve(F1)
    dtf = 4 + dh[0] + dh[1]
    X, Y = sp.symbols("X Y", positive=True)
    as_xy = {h1: -T * sp.log(X), h2: -T * sp.log(Y)}
    (y_of_x,) = sp.solve(sp.simplify(F0[1].subs(as_xy)), Y)
    assert is_zero(y_of_x - 1 / (2 - X))
    const = sp.simplify(dtf.subs(as_xy).subs(Y, y_of_x))
    assert const == 1
    return const


def adjusting_constant(solution, first) -> sp.Expr:
    """d t_a / d tau at tau = 0 when the band psi_e = b is entered under full rudder from rest
    (case (A) of ``sptoc.verify.adjusting``): ramp tau, hold until psi_e = b at t_a = tau + h1.
    For small tau the braking after t_a still fits in the band (case (A) has slack), so only the
    first ramp costs at first order. Equals 1/2."""
    st = arc(solution, _ramp(first, (psi_e0, 0, 0), dmax, 1), 0, h1)
    G = st[0] - band
    const = sp.simplify(1 - G.coeff(tau, 1) / sp.diff(G.subs(tau, 0), h1))
    assert const == sp.Rational(1, 2)
    return const


def servo() -> tuple[sp.Expr, sp.Expr]:
    """(delta_dot of the servo T_s delta_dot = delta_c - delta, the same rate-limited to
    |delta_dot| <= R). Checked: with T_s = Ts held over one sample from delta, a command within
    R Ts is reached exactly at the next sample, a farther one is approached at exactly R."""
    dd = sp.Symbol("delta_dot", real=True)
    (lag_rate,) = sp.solve(sp.Eq(T_s * dd, delta_c - delta), dd)
    limited = sp.Min(rate, sp.Max(lag_rate, -rate))
    held = lag_rate.subs(T_s, Ts)
    assert is_zero(delta + Ts * held - delta_c)
    far = {delta_c: delta + 2 * rate * Ts}
    assert is_zero(limited.subs(T_s, Ts).subs(far) - rate)
    assert is_zero(limited.subs(T_s, Ts).subs({delta_c: delta - 2 * rate * Ts}) + rate)
    return lag_rate, limited


def command_interval() -> tuple[sp.Expr, sp.Expr]:
    """(lo, hi): the commands of the linear lag that reach the same rudder rates as the
    saturated servo, [max(-delta_max, delta - R T_s), min(delta_max, delta + R T_s)]. The
    saturated rate Min(R, Max((delta_c - delta) / T_s, -R)) is non-decreasing in delta_c, so the
    rates of |delta_c| <= delta_max are the interval between its values at -+delta_max; checked:
    those equal (lo - delta) / T_s and (hi - delta) / T_s on a grid of states and servos on both
    sides of every kink, and the lag is not saturated on [lo, hi]."""
    lo = sp.Max(-dmax, delta - rate * T_s)
    hi = sp.Min(dmax, delta + rate * T_s)
    _, limited = servo()
    one = sp.Rational(1)
    for d_val in (-one, -one / 2, 0, one / 3, one * 9 / 10, one):
        for r_val, ts_val in ((one, one / 10), (one * 5, one / 10), (one / 2, one), (30, one / 20)):
            at = {delta: d_val, rate: r_val, T_s: ts_val, dmax: one}
            for end, bound in ((lo, -one), (hi, one)):
                assert limited.subs({**at, delta_c: bound}) == ((end - delta) / T_s).subs(at)
                assert abs(((end - delta) / T_s).subs(at)) <= r_val
    return lo, hi


def lag_solution() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(psi_e, r, delta) at time t of (8) with the servo T_s delta_dot = delta_c - delta under
    a held command delta_c, from (psi_e0, r0, delta0) (T_s != T): the rudder delta_c + (delta0 -
    delta_c) e^(-t/T_s), r = K delta_c + A e^(-t/T) + B e^(-t/T_s) with B = K (delta0 -
    delta_c) T_s / (T_s - T), psi_e = psi_e0 - integral of r. Checked: the three state equations
    (the lag by the generated ``servo_lag``'s expression) and the initial state hold
    identically."""
    lag_rate, _ = servo()
    E, Es = sp.exp(-t / T), sp.exp(-t / T_s)
    B = K * (delta0 - delta_c) * T_s / (T_s - T)
    A = r0 - K * delta_c - B
    r_t = K * delta_c + A * E + B * Es
    d_t = delta_c + (delta0 - delta_c) * Es
    psi_t = psi_e0 - (K * delta_c * t + A * T * (1 - E) + B * T_s * (1 - Es))
    assert is_zero(d_t.diff(t) - lag_rate.subs(delta, d_t))
    assert is_zero(r_t.diff(t) - (K * d_t - r_t) / T)
    assert is_zero(psi_t.diff(t) + r_t)
    assert is_zero(psi_t.subs(t, 0) - psi_e0) and is_zero(r_t.subs(t, 0) - r0)
    assert is_zero(d_t.subs(t, 0) - delta0)
    return psi_t, r_t, d_t


def lag_arc(solution, state, command, duration, settled: bool = False) -> list[sp.Expr]:
    """The state after an arc of the held command ``command`` lasting ``duration``; ``settled``:
    with the rudder's transient e^(-duration/T_s) dropped (an arc of fixed length as T_s -> 0:
    the term vanishes beyond all orders in T_s)."""
    sub = {psi_e0: state[0], r0: state[1], delta0: state[2], delta_c: command}
    if settled:
        sub[sp.exp(-t / T_s)] = 0
    return [e.subs(sub, simultaneous=True).subs(t, duration) for e in solution]


def lag_constants(solution) -> tuple[sp.Expr, sp.Expr]:
    """(d t_f / d T_s, d t_a / d T_s) at T_s = 0 on the ideal rudder (no rate limit).

    Rest-to-rest the command is bang-bang +, -, + (three arcs, Feldbaum's bound with the rudder
    a state): +delta_max for h1, -delta_max for h2 (their transients settled), then
    +delta_max for theta T_s until the rudder, at -delta_max, reaches zero: e^(-theta) = 1/2,
    theta = ln 2 (derived). psi_e = r = 0 at the end fix h1(T_s), h2(T_s) by the implicit
    function theorem at the bang-bang optimum (as :func:`rest_constant`): d t_f / d T_s = ln 2 +
    h1' + h2' = 2 ln 2. Why first order: a lagged jump of the rudder equals, to first order,
    the jump delayed by T_s (the difference has zero area and O(T_s) width), the final arc
    included (its equivalent jump at T_s (1 - ln 2) after the last switch, its duration
    T_s ln 2). The adjusting time entered under full command (case (A)): the first jump
    delayed by T_s, d t_a / d T_s = 1."""
    h1s, h2s, th, bnd = sp.symbols("h1 h2 theta b", positive=True)
    st = lag_arc(solution, (psi_e0, 0, 0), dmax, h1s, settled=True)
    st = lag_arc(solution, st, -dmax, h2s, settled=True)
    assert is_zero(st[2] + dmax)
    st = lag_arc(solution, st, dmax, T_s * th)
    (theta,) = sp.solve(sp.Eq(st[2], 0), th)
    assert is_zero(theta - sp.log(2))
    first = [sp.series(e.subs(th, theta), T_s, 0, 2).removeO() for e in st[:2]]
    F0 = sp.Matrix([e.subs(T_s, 0) for e in first])
    F1 = sp.Matrix([e.coeff(T_s, 1) for e in first])
    dh = -F0.jacobian([h1s, h2s]).LUsolve(F1)
    X, Y = sp.symbols("X Y", positive=True)
    as_xy = {h1s: -T * sp.log(X), h2s: -T * sp.log(Y)}
    (y_of_x,) = sp.solve(sp.simplify(F0[1].subs(as_xy)), Y)
    assert is_zero(y_of_x - 1 / (2 - X))
    c_rest = sp.simplify((theta + dh[0] + dh[1]).subs(as_xy).subs(Y, y_of_x))
    assert is_zero(c_rest - 2 * sp.log(2))
    G = sp.series(lag_arc(solution, (psi_e0, 0, 0), dmax, h1s, True)[0] - bnd, T_s, 0, 2)
    G = G.removeO()
    c_adj = sp.simplify(-G.coeff(T_s, 1) / sp.diff(G.subs(T_s, 0), h1s))
    assert c_adj == 1
    return 2 * sp.log(2), c_adj


def lag_rate_order(ramp, solution) -> tuple[int, sp.Expr]:
    """(The order in T_s at which the lag costs with a rate limit R (R T_s < delta_max): 2, the
    rudder area the lag loses where a ramp meets the bound: R T_s^2 / 2).

    With the lag the rudder ramps at R whenever the command's bound is farther than R T_s (the
    feasible interval's end delta +- R T_s), so it ramps as the rate-limited rudder does, from
    each reversal on (the command jumps to delta -+ R T_s: the rate is at once -+R). It
    differs only where it meets the bound: the ramp ends at delta_max - R T_s and the rudder
    approaches delta_max exponentially. Checked: from any state, the ramp from delta0 to
    delta_max - R T_s followed by the approach (settled) agrees with the ramp to delta_max and
    the hold for the same total time to O(T_s^2) in (psi_e, r) (no first-order term), and so do
    the end conditions: the switch times and t_f move by O(T_s^2). The area between the two
    rudders, from where the lagged ramp ends (s = 0) on: the rate-limited one ramps on for T_s
    and holds, the lagged one approaches delta_max, integral of (R s - R T_s + R T_s e^(-s/T_s))
    over [0, T_s] plus R T_s e^(-s/T_s) beyond = R T_s^2 / 2 (derived). To first order in it
    (the maximum principle's sensitivity) the lag costs that area times the hold's multiplier
    density eta at its entry (see verify/certificate.py), per hold."""
    hold = sp.Symbol("H", positive=True)
    start = (psi_e0, r0, delta0)
    up = (dmax - rate * T_s - delta0) / rate
    lagged = lag_arc(solution, arc(ramp, start, rate, up), dmax, hold + T_s, settled=True)
    full = arc(ramp, arc(ramp, start, rate, (dmax - delta0) / rate), 0, hold)
    for a, b in zip(lagged[:2], full[:2], strict=True):
        diff = sp.series(a - b, T_s, 0, 2).removeO()
        assert is_zero(diff)
    assert is_zero(sp.simplify(lagged[2] - dmax))
    approach = dmax - rate * T_s * sp.exp(-s / T_s)  # the lagged rudder, s after its ramp ended
    ramped = sp.Min(dmax - rate * T_s + rate * s, dmax)
    area = sp.integrate((ramped - approach).rewrite(sp.Piecewise), (s, 0, sp.oo))
    area = sp.simplify(area)
    assert is_zero(area - rate * T_s**2 / 2)
    return 2, area


def quantiser() -> sp.Expr:
    """A sensor of resolution q: y rounded to the nearest multiple of q (halves up). Checked:
    the error is within q/2 at sample points and a multiple of q reads as itself."""
    out = q * sp.floor(y / q + sp.Rational(1, 2))
    for val, res in ((sp.Rational(7, 10), sp.Rational(1, 4)), (sp.Rational(-3, 2), 1)):
        assert abs(out.subs({y: val, q: res}) - val) <= res / 2
    assert out.subs({y: 3 * sp.Rational(1, 4), q: sp.Rational(1, 4)}) == sp.Rational(3, 4)
    return out


# --- prose with the derived forms ------------------------------------------------------------


def notes(solution, first, c_rest, c_adj) -> str:
    """The arc law and the first-order cost, for the docs."""
    return (
        NOTES("arc", r=_tex(sp.collect(solution[1], sp.exp(-t / T))), psi=_tex(solution[0]))
        + "\n\n"
        + NOTES(
            "first-order",
            ramp_psi=_tex(first[0]),
            ramp_r=_tex(first[1]),
            c_rest=_tex(c_rest),
            c_adj=_tex(c_adj),
        )
    )


# --- laws handed to the code generator -------------------------------------------------------


def laws(solution, c_rest, c_adj, servo_rates, quantised, lagged=None) -> list[Law]:
    """nomoto_rate_arc (the arc of (8) under a constant rudder rate), rate_limit_cost (the
    first-order cost of the rate limit), servo_lag and servo_rate (the simulator's rudder
    servo), quantise (a sensor's resolution); with ``lagged`` = (lag solution, its constants,
    the command interval, the lagged ramp's lost area): nomoto_lag_arc, lag_cost, lag_rate_area,
    servo_command_bounds (the OCP with the servo lag)."""
    lag_rate, limited = servo_rates
    extra = []
    if lagged is not None:
        lag_sol, (l_rest, l_adj), (lo, hi), area = lagged
        extra = [
            Law(
                "nomoto_lag_arc",
                (psi_e0, r0, delta0, delta_c, t, K, T, T_s),
                lag_sol,
                "(8) with T_s d delta/dt = delta_c - delta",
                "State (psi_e, r, delta) of (8) after t seconds of the held command delta_c "
                "from (psi_e0, r0, delta0), the rudder following it with the lag T_s (T_s != "
                "T): an arc of the lagged rudder on the command bound.",
                domain=(
                    ("t", 0.0, 5.0),
                    ("K", 0.05, 1.0),
                    ("T", 0.3, 2.0),
                    ("T_s", 0.01, 0.2),
                ),
            ),
            Law(
                "lag_cost",
                (T_s,),
                (l_rest * T_s, l_adj * T_s),
                "(8) with T_s d delta/dt = delta_c - delta, |delta_c| <= delta_max",
                "First-order cost of the servo lag T_s on (8) with the ideal rudder: (t_f(T_s) "
                "- t_f(0), t_a(T_s) - t_a(0)) = (2 ln 2 T_s, T_s), rest-to-rest and for the 2 % "
                "adjusting time entered under full command; O(T_s^2) beyond. With a rate limit "
                "R (R T_s < delta_max) the lag costs O(T_s^2) only.",
                domain=(("T_s", 0.0, 0.5),),
            ),
            Law(
                "lag_rate_area",
                (rate, T_s),
                area,
                "(8) with T_s d delta/dt = delta_c - delta, |d delta/dt| <= R",
                "The rudder area (rad s) the lagged, rate-limited rudder loses against the "
                "rate-limited one where a ramp meets the bound, R T_s^2 / 2: times the hold's "
                "multiplier density at its entry, the lag's cost to second order.",
                domain=(("rate", 0.05, 20.0), ("T_s", 0.0, 0.5)),
            ),
            Law(
                "servo_command_bounds",
                (delta, T_s, dmax, rate),
                (lo, hi),
                "|delta_c| <= delta_max, |delta_c - delta| <= R T_s",
                "The feasible command interval (lo, hi) of the lagged, rate-limited rudder: the "
                "linear lag on it reaches exactly the rudder rates of the saturated servo.",
                domain=(("T_s", 0.001, 1.0), ("delta_max", 0.1, 0.6), ("rate", 0.05, 20.0)),
            ),
        ]
    return extra + [
        Law(
            "nomoto_rate_arc",
            (psi_e0, r0, delta0, u, t, K, T),
            solution,
            "(8) with d delta/dt = u",
            "State (psi_e, r, delta) of (8) after t seconds of the constant rudder rate u from "
            "(psi_e0, r0, delta0): a ramp of the rate-limited rudder (u = +-R) or a hold (u = 0).",
            domain=(("t", 0.0, 5.0), ("K", 0.05, 1.0), ("T", 0.2, 2.0), ("u", -1.0, 1.0)),
        ),
        Law(
            "rate_limit_cost",
            (dmax, rate),
            (c_rest * dmax / rate, c_adj * dmax / rate),
            "(8) with |d delta/dt| <= R",
            "First-order cost of the rudder rate limit R = rate on (8): (t_f(R) - t_f(inf), "
            "t_a(R) - t_a(inf)) = (delta_max / R, delta_max / (2 R)), rest-to-rest and for the "
            "2 % adjusting time entered under full rudder; O((delta_max/R)^2) beyond.",
            domain=(("delta_max", 0.1, 0.6), ("rate", 0.05, 20.0)),
        ),
        Law(
            "servo_lag",
            (delta_c, delta, T_s),
            lag_rate,
            "T_s d delta/dt = delta_c - delta",
            "Rudder rate of the first-order servo of lag T_s following the command delta_c.",
            domain=(("T_s", 0.001, 5.0),),
        ),
        Law(
            "servo_rate",
            (delta_c, delta, T_s, rate),
            limited,
            "T_s d delta/dt = delta_c - delta, |d delta/dt| <= R",
            "Rudder rate of the rate-limited servo: the first-order servo's rate saturated at "
            "+-rate. With no lag, T_s is the sample time: the rudder ramps to the held command "
            "by the next sample, at most at the rate limit.",
            domain=(("T_s", 0.001, 5.0), ("rate", 0.01, 20.0)),
        ),
        Law(
            "quantise",
            (y, q),
            quantised,
            "a sensor's resolution q: q round(y / q)",
            "y read by a sensor of resolution q: rounded to the nearest multiple of q.",
            domain=(("q", 0.001, 1.0),),
        ),
    ]


def build() -> Section:
    solution = ramp_solution()
    first = ramp_first_order(solution)
    c_rest, c_adj = rest_constant(solution, first), adjusting_constant(solution, first)
    lag_sol = lag_solution()
    lag_c = lag_constants(lag_sol)
    order, area = lag_rate_order(solution, lag_sol)
    bounds = command_interval()
    return Section(
        module="rudder_rate",
        title="A rate-limited rudder on the Nomoto model (beyond the paper)",
        intro=NOTES("intro"),
        equations=[],
        laws=laws(solution, c_rest, c_adj, servo(), quantiser(), (lag_sol, lag_c, bounds, area)),
        extra_md=notes(solution, first, c_rest, c_adj)
        + "\n\n"
        + NOTES(
            "lag",
            lo=_tex(bounds[0]),
            hi=_tex(bounds[1]),
            delta=_tex(lag_sol[2]),
            c_rest=_tex(lag_c[0]),
            c_adj=_tex(lag_c[1]),
            order=str(order),
            area=_tex(area),
        ),
    )
