"""sptoc.binding: a vehicle's coefficients reach a generated law by name, and only so."""

import math
from dataclasses import replace

import pytest

from sptoc import ops as O
from sptoc.binding import bind
from sptoc.errors import InputError
from sptoc.laws import nomoto as NL
from sptoc.laws import wl3_model as WL
from sptoc.plants import WL3_INPUTS
from sptoc.vehicle import HIGHER_ORDER, load_vehicle

VEH = load_vehicle("wl3")


def test_bind_fills_the_coefficients_by_name():
    b = bind(WL.wl3_rhs, VEH, *WL3_INPUTS)
    # model (3) takes L, m, Iz, rho, the 20 hydrodynamic and rudder derivatives of Tables 2-3 and
    # the 4 higher-order terms a vehicle file may add (WL-3 states none: they bind as zero)
    assert b.names[:4] == ("L", "m", "Iz", "rho") and len(b.names) == 28
    assert b.names[-4:] == HIGHER_ORDER and b.values[-4:] == (0.0,) * 4
    assert b.values == tuple(VEH.coeffs[n] for n in b.names)
    # the bound law is the law called with the coefficients as keywords
    x = (0.3, 1.04, 0.01, 0.02, 0.1, 0.1, 40.0, 0.0)
    assert b(O.FLOAT, *x) == WL.wl3_rhs(O.FLOAT, *x, **{n: VEH.coeffs[n] for n in b.names})


def test_bind_checks_the_inputs_and_the_vehicle():
    with pytest.raises(RuntimeError, match="inputs"):
        bind(NL.nomoto_simplified, VEH, "speed")
    partial = replace(VEH, coeffs={k: v for k, v in VEH.coeffs.items() if k != "N_r"})
    with pytest.raises(InputError, match="no coefficient N_r .needed by nomoto_simplified"):
        bind(NL.nomoto_simplified, partial, "u")
    bad = replace(VEH, coeffs={**VEH.coeffs, "N_r": math.nan})
    with pytest.raises(InputError, match="N_r is not finite"):
        bind(NL.nomoto_simplified, bad, "u")
