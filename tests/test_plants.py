"""The plants: Nomoto (4) and WL-3 (3) dynamics, saturation, disturbance, propeller range."""

import math

import pytest

from sptoc import ops as O
from sptoc.errors import InputError
from sptoc.plants import NomotoPlant, WL3Plant, nominal_nomoto
from sptoc.readings import PAPER
from sptoc.registry import make_plant
from sptoc.sampling import rk4
from sptoc.units import rad
from sptoc.vehicle import load_vehicle

VEH = load_vehicle("wl3")
DMAX = rad(24.0)


def test_nominal_nomoto_matches_paper():
    # Sec. IV: K0 = 0.194 1/s, T0 = 0.695 s from (38) at u0 (printed to 3 decimals).
    K0, T0 = nominal_nomoto(VEH)
    assert K0 == pytest.approx(0.194, abs=5e-4)
    assert T0 == pytest.approx(0.695, abs=5e-4)


def test_nomoto_rhs_is_model_4_and_clips_the_rudder():
    # (4): r_dot = (K delta - r)/T; the rudder is clipped to +-delta_max in the plant.
    p = NomotoPlant(0.2, 0.7, DMAX, 1.04)
    assert p.rhs(O.FLOAT, (0.3, 0.05), 0.1, 0.0) == pytest.approx((0.05, (0.2 * 0.1 - 0.05) / 0.7))
    assert p.rhs(O.FLOAT, (0.0, 0.0), 1.0, 0.0) == p.rhs(O.FLOAT, (0.0, 0.0), DMAX, 0.0)
    assert p.rhs(O.FLOAT, (0.0, 0.0), -1.0, 0.0) == p.rhs(O.FLOAT, (0.0, 0.0), -DMAX, 0.0)
    # the disturbance is a yaw acceleration added to r_dot
    assert p.rhs(O.FLOAT, (0.0, 0.0), 0.0, -0.01)[1] == pytest.approx(-0.01)


def test_nomoto_disturbance_readings_agree():
    # For (4) a rudder offset d/b (b = K/T) is the yaw acceleration d: both readings coincide.
    a = NomotoPlant(0.2, 0.7, DMAX, 1.04, PAPER.with_(disturbance="yaw-acceleration"))
    b = NomotoPlant(0.2, 0.7, DMAX, 1.04, PAPER.with_(disturbance="rudder-offset"))
    for x, d in (((0.1, 0.02), 0.1), ((0.0, -0.03), -0.2)):
        assert a.rhs(O.FLOAT, x, d, -0.02) == pytest.approx(b.rhs(O.FLOAT, x, d, -0.02), rel=1e-12)


def test_nomoto_rk4_step_response_matches_closed_form():
    # From rest at constant rudder: r = K d (1 - e^{-t/T}), psi = K d (t - T (1 - e^{-t/T})).
    K, T, d, h = 0.194, 0.695, 0.3, 1e-3
    p = NomotoPlant(K, T, DMAX, 1.04)
    x = (0.0, 0.0)
    held = p.hold(O.FLOAT, d, 0.0)
    for _ in range(2000):
        x = rk4(O.FLOAT, p.f, x, held, h)
    t = 2.0
    assert x[1] == pytest.approx(K * d * (1 - math.exp(-t / T)), rel=1e-10)
    assert x[0] == pytest.approx(K * d * (t - T * (1 - math.exp(-t / T))), rel=1e-10)


def test_make_plant_nomoto_uses_38_at_the_propeller_speed():
    # (38) is linear in u (K) and 1/u (T): at 5 V (u = 2 u0) K doubles and T halves.
    K0, T0 = nominal_nomoto(VEH)
    p = make_plant("nomoto", VEH, 5.0, PAPER)
    assert (p.K, p.T) == pytest.approx((2 * K0, T0 / 2), rel=1e-12)
    assert p.b_nominal == pytest.approx(4 * K0 / T0, rel=1e-12)


def test_wl3_initial_state_is_straight_running_equilibrium():
    # The thrust is the straight-running drag at the propeller's speed, so u_dot = 0 exactly
    # and nothing turns: x_dot = (u cos psi, u sin psi, 0, 0, 0, 0).
    for volt in (1.0, 3.0, 5.0):
        p = WL3Plant(VEH, volt)
        x0 = p.initial_state(0.4)
        u = VEH.propeller.speed(volt)
        assert p.surge(x0) == u
        dx = p.rhs(O.FLOAT, x0, 0.0, 0.0)
        assert dx == pytest.approx((u * math.cos(0.4), u * math.sin(0.4), 0, 0, 0, 0), abs=1e-12)


def test_wl3_mirror_symmetry_with_delta_squared():
    # With the surge rudder term even in delta, (3) is symmetric under (y, psi, v, r, delta) -> -.
    p = WL3Plant(VEH, 3.0, PAPER.with_(rudder_surge="delta-squared"))
    x = (1.0, 0.5, 0.3, 0.9, 0.05, 0.04)
    m = (1.0, -0.5, -0.3, 0.9, -0.05, -0.04)
    a = p.rhs(O.FLOAT, x, 0.2, 0.01)
    b = p.rhs(O.FLOAT, m, -0.2, -0.01)
    assert b == pytest.approx((a[0], -a[1], -a[2], a[3], -a[4], -a[5]), rel=1e-12, abs=1e-15)


def test_wl3_clips_rudder_and_rudder_offset_reading():
    p = WL3Plant(VEH, 3.0)
    x = p.initial_state(0.0)
    assert p.rhs(O.FLOAT, x, 2.0, 0.0) == p.rhs(O.FLOAT, x, DMAX, 0.0)
    off = WL3Plant(VEH, 3.0, PAPER.with_(disturbance="rudder-offset"))
    d = p.b_nominal * rad(-5.0)
    # "rudder-offset": the disturbance b (-5 deg) is -5 deg added to the clipped rudder
    assert off.rhs(O.FLOAT, x, 0.1, d) == pytest.approx(p.rhs(O.FLOAT, x, 0.1 + rad(-5.0), 0.0))


def test_wl3_voltage_outside_propeller_range_is_input_error():
    with pytest.raises(InputError, match="outside the propeller"):
        WL3Plant(VEH, 7.0)
    with pytest.raises(InputError, match="speed must be positive"):
        make_plant("wl3", VEH, 3.0, speed=0.0)


def test_make_plant_unknown():
    with pytest.raises(InputError, match="unknown plant"):
        make_plant("tanker", VEH, 3.0)
