"""The readings fixed at derivation time (sptoc/readings.py, FIXED): register and effect.

Each field of FixedReadings has its alternatives and evidence in the register, and the
derivation reads it: deriving with the alternative gives a different law (so the register, not
the derivation's code, decides), and the committed generated law follows the default. Expected
values are closed forms of the two readings.
"""

import dataclasses
import inspect
import math

import pytest
import sympy as sp

from sptoc import readings as RD
from sptoc.derivations import rtoc, scaling, toc, wl3_model
from sptoc.laws import rtoc as RL
from sptoc.laws import scaling as SL
from sptoc.laws import toc as TL
from sptoc.laws import wl3_model as WL
from sptoc.ops import FLOAT
from sptoc.vehicle import load_vehicle

CO = load_vehicle("wl3").coeffs
DMAX = math.radians(24.0)

#: field -> (the derivation function that reads it, what it derives under a reading)
DERIVED = {
    "surge_drag": (wl3_model.model, lambda v: wl3_model.model(v)[0].rhs),
    "b0": (scaling.self_tuning, lambda v: scaling.self_tuning(v)["b"]),
    "rtoc_offset": (rtoc.y_s, lambda v: rtoc.f_s(reading=v)),
    "stop_box": (toc.stop_box, lambda v: toc.toc_39(v)),
    "compensation_limit": (
        scaling.compensation_limit,
        lambda v: scaling.compensate(scaling.u_c, reading=v),
    ),
}


def test_every_fixed_reading_is_registered():
    names = [f.name for f in dataclasses.fields(RD.FixedReadings)]
    assert set(names) == set(RD.FIXED_CHOICES) == set(RD.FIXED_REGISTER)
    for name in names:
        assert getattr(RD.FIXED, name) == RD.FIXED_CHOICES[name][0]  # the default comes first
        assert len(RD.FIXED_CHOICES[name]) >= 2
        entry = RD.FIXED_REGISTER[name]
        assert set(entry) == {"paper", "evidence", "fixed"} and all(entry.values())
    # a fixed reading is not a run-time one: the reproduction re-runs only Readings' fields
    assert not set(names) & {f.name for f in dataclasses.fields(RD.Readings)}


def test_surge_drag_reading_decides_model_3():
    u = wl3_model.u
    # the default reading u|u| reaches the generated law: the drag opposes the motion astern
    for speed in (0.8, -0.8):
        want = -CO["rho"] / 2 * CO["L"] ** 2 * CO["X_uu"] * speed * abs(speed)
        got = WL.straight_thrust(FLOAT, speed, CO["L"], CO["rho"], CO["X_uu"])
        assert got == pytest.approx(want, rel=1e-14)
        assert math.copysign(1, got) == math.copysign(1, speed)
    # the derivation follows the register: with "u^2" the surge drag is as printed
    printed = wl3_model.model("u^2")[0].rhs
    chosen = wl3_model.model()[0].rhs
    assert sp.simplify(printed - chosen) != 0
    assert sp.simplify((printed - chosen).subs(u, sp.Symbol("p", positive=True))) == 0
    assert wl3_model.check_surge_drag("u^2").verdict == "confirmed"
    assert wl3_model.check_surge_drag().verdict == "ambiguous"


#: field -> a point where its readings' laws differ: simplify() of the whole Piecewise of (39)
#: takes ~25 s, at the point it is immediate. A nonzero difference at one point shows the laws
#: differ (a stronger statement than simplify() not reaching 0). Stop box: a negative error at
#: rest, outside the tolerances (only the absolute box then turns the rudder).
TOL = sp.Rational(1, 1000)
WITNESS = {
    "stop_box": {toc.psi_e: -0.5, toc.r: 0, toc.psi_tol: TOL, toc.r_tol: TOL},
}


@pytest.mark.parametrize("name", sorted(DERIVED))
def test_the_derivation_reads_the_register(name):
    reader, derived = DERIVED[name]
    default = getattr(RD.FIXED, name)
    # the derivation's default is the register's (not a value of its own)
    (param,) = (p for p in inspect.signature(reader).parameters.values() if p.default != p.empty)
    assert param.default == default
    # and another reading derives another law
    for alternative in RD.FIXED_CHOICES[name][1:]:
        difference = (derived(alternative) - derived(default)).subs(WITNESS.get(name, {}))
        assert sp.simplify(difference) != 0


def test_b0_reading_reaches_self_tuning():
    # b0 = K0/T0 (Sec. IV): b~ = b0 (u/u0)^2, kp = kp_bar/(b0 T0^2) (closed form of (29))
    b0, T0, u0, u = 0.28, 0.695, 1.04, 2.08
    b, T, kp, kd = SL.self_tuning(FLOAT, b0, T0, u0, u, 20.43, 16.0)
    assert (b, T) == pytest.approx((b0 * (u / u0) ** 2, T0 * u0 / u), rel=1e-14)
    assert kp == pytest.approx(20.43 / (b0 * T0**2), rel=1e-14)
    assert scaling.check_29().verdict == "ambiguous"  # right under one meaning of b0 only


def test_rtoc_offset_reading_reaches_f_s():
    # y_s = delta_max/gamma as printed: f_s jumps by -2 delta_max/gamma at r = 0
    b, T, gamma, eps = 0.28, 0.695, 20.0, 1e-12
    jump = RL.f_s(FLOAT, eps, b, T, DMAX, gamma) - RL.f_s(FLOAT, -eps, b, T, DMAX, gamma)
    assert jump == pytest.approx(-2 * DMAX / gamma, abs=1e-9)


def test_stop_box_reading_reaches_toc_rudder():
    # |psi_e| <= psi_tol: a negative error at rest turns the rudder (the printed box would stop)
    K, T, tol = 0.194, 0.695, (math.radians(5e-3), math.radians(5e-9))
    assert TL.toc_rudder(FLOAT, -0.5, 0.0, K, T, DMAX, *tol) == -DMAX
    stop_printed = toc.toc_39("printed").subs(
        {toc.psi_e: -0.5, toc.r: 0, toc.psi_tol: tol[0], toc.r_tol: tol[1]}
    )
    assert stop_printed == 0
    assert toc.check_39().verdict == "ambiguous"


def test_compensation_limit_reading_reaches_the_rudder():
    # sat(u - f^/b~) is limited at delta_max (rad), not at 1
    assert SL.compensated_rudder(FLOAT, 0.9, 0.0, 0.28, DMAX) == DMAX
    _, delta = RL.robust_rtoc(FLOAT, 1.0, 0.0, -0.2, 0.28, 0.695, DMAX, 20.0)
    assert delta == DMAX
