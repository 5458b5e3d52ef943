"""The readings fixed at derivation time (sptoc/readings.py, FIXED): register and effect.

Each field of FixedReadings has its alternatives and evidence in the register, and the
derivation reads it: deriving with the alternative gives a different law (so the register, not
the derivation's code, decides), and the committed generated law follows the default. Expected
values are closed forms of the two readings.
"""

import dataclasses
import math

import pytest
import sympy as sp
from sptoc.derivations import wl3_model

from sptoc import readings as RD
from sptoc.laws import wl3_model as WL
from sptoc.ops import FLOAT
from sptoc.vehicle import load_vehicle

CO = load_vehicle("wl3").coeffs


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
