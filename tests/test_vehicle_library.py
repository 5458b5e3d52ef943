"""The vehicle library (WL-3, the Mariner, REMUS 100): published Nomoto numbers, python-control on
the linearised model, the turn the controllers assume, every controller's 30 deg step, and
`sptoc vehicles`.

Expected numbers: MSS's exNomoto.m (Mariner at 15 kn: K = 0.185 1/s, T1 = 118 s, T2 = 7.8 s,
T3 = 18.5 s, printed to their digits); python-control (a test-only dependency) on the Mariner's
linear sway-yaw model typed here from MSS's mariner.m (its own convention, independent of the
loader); the steady 20 deg turn of the full MSS force model, solved here.
"""

import copy
import json
import math
import tomllib
from importlib import resources

import control
import numpy as np
import pytest
from scipy.optimize import fsolve

from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.nomoto import check_vehicle, nomoto_params
from sptoc.ops import FLOAT
from sptoc.registry import CONTROLLERS, make_plant
from sptoc.scenarios import Scenario
from sptoc.simulation import simulate
from sptoc.vehicle import load_vehicle, parse_vehicle

LIBRARY = ("wl3", "mariner", "remus100")

# mariner.m (MSS), lines 56-68: the linear sway-yaw part in MSS's convention (primed, -m' in Yr,
# -m' xG' in Nr, rudder positive to port).
M_, IZ, XG = 798e-5, 39.2e-5, -0.023
YVD, YRD, NVD, NRD = -748e-5, -9.354e-5, 4.646e-5, -43.8e-5
YV, YR, NV, NR, YD, ND = -1160e-5, -499e-5, -264e-5, -166e-5, 278e-5, -139e-5
L_MAR, U_MAR = 160.93, 7.7175


def test_mariner_nomoto_against_mss_exnomoto():
    p = nomoto_params(load_vehicle("mariner"), U_MAR)
    assert p["K_sway_yaw"] == pytest.approx(0.185, abs=0.0005)
    assert p["T1"] == pytest.approx(118.0, abs=0.5)
    assert p["T2"] == pytest.approx(7.8, abs=0.05)
    assert p["T3"] == pytest.approx(18.5, abs=0.05)


def test_mariner_nomoto_against_python_control():
    # Primed state space in MSS's own form: M x' = N x + b delta_mss, time in L/U, r' = r L/U.
    M = np.array([[M_ - YVD, M_ * XG - YRD], [M_ * XG - NVD, IZ - NRD]])
    N = np.array([[YV, YR], [NV, NR]])
    b = np.array([[YD], [ND]])
    A, B = np.linalg.solve(M, N) * U_MAR / L_MAR, np.linalg.solve(M, b) * U_MAR**2 / L_MAR**2
    sys = control.ss(A, -B, [[0.0, 1.0]], [[0.0]])  # r per model rudder (= -MSS's delta)
    poles, zeros = np.sort(control.poles(sys).real), control.zeros(sys).real
    K = float(control.dcgain(sys))
    p = nomoto_params(load_vehicle("mariner"), U_MAR)
    assert p["K_sway_yaw"] == pytest.approx(K, rel=1e-9)
    assert (p["T1"], p["T2"]) == pytest.approx((-1 / poles[1], -1 / poles[0]), rel=1e-9)
    assert p["T3"] == pytest.approx(-1 / zeros[0], rel=1e-9)


def _mss_sway_yaw(x, d, full):
    """MSS mariner.m's sway force and yaw moment (primed, u = U0), lines 60-76 and 86-92."""
    v, r = x
    Y, N = YV * v + YR * r + YD * d, NV * v + NR * r + ND * d
    if full:
        Y += -8078e-5 * v**3 + 15356e-5 * v**2 * r - 90e-5 * d**3 - 4e-5 * v * d**2
        Y += 1190e-5 * v**2 * d - 4e-5
        N += 1636e-5 * v**3 - 5483e-5 * v**2 * r + 45e-5 * d**3 + 13e-5 * v * d**2
        N += -489e-5 * v**2 * d + 3e-5
    return [Y, N]


def test_mariner_dropped_terms_change_a_20_deg_turn():
    """What the Mariner file drops, measured: the steady turn rate at 20 deg rudder (starboard)."""
    d = math.radians(-20.0)  # MSS's sign: -20 deg turns to starboard
    rates = {}
    for full in (False, True):
        v, r = fsolve(_mss_sway_yaw, [0.0, 0.0], args=(d, full))
        rates[full] = math.degrees(r * U_MAR / L_MAR)
    # (3) with the file keeps the linear part: its steady turn is K delta (fixed speed).
    K = nomoto_params(load_vehicle("mariner"), U_MAR)["K_sway_yaw"]
    assert math.degrees(K * math.radians(20.0)) == pytest.approx(rates[False], rel=1e-9)
    assert rates[False] == pytest.approx(3.700, abs=0.001)  # deg/s, without the cubic terms
    assert rates[True] == pytest.approx(0.871, abs=0.001)  # deg/s, MSS's full model


@pytest.mark.parametrize("name", LIBRARY)
def test_positive_rudder_turns_to_starboard(name):
    v = load_vehicle(name)
    check = check_vehicle(v)
    assert check.initial_yaw_gain > 0
    plant = make_plant("wl3", v, 0.0, speed=v.u0)
    x = plant.initial_state(0.0)
    dx = plant.rhs(FLOAT, x, math.radians(5.0), 0.0)
    assert dx[plant.RATE] > 0  # r_dot > 0 at once: the turn the controllers assume


def test_reversed_rudder_convention_is_refused_naming_the_fix():
    data = tomllib.loads((resources.files("sptoc.vehicles") / "remus100.toml").read_text())
    data = copy.deepcopy(data)
    data["conventions"]["rudder"] = "positive-turns-starboard"  # Prestero's N_uudr < 0 as is
    v = parse_vehicle(data)
    with pytest.raises(InputError, match='rudder = "positive-turns-port"'):
        check_vehicle(v)


#: (sample time, duration) per vehicle for the 30 deg step: Ts about T0/70 to T0/200 of (38)
#: (coarse, on the compiled path), long enough for the slowest controller.
STEP = {"wl3": (0.01, 30.0), "mariner": (0.05, 300.0), "remus100": (0.05, 60.0)}


@pytest.mark.parametrize("controller", list(CONTROLLERS))
@pytest.mark.parametrize("name", LIBRARY)
def test_30_deg_step_settles_or_is_refused(name, controller):
    v = load_vehicle(name)
    ts, duration = STEP[name]
    sc = Scenario(
        plant="wl3",
        controller=controller,
        vehicle=name,
        speed_m_s=v.u0,
        step_deg=30.0,
        duration=duration,
        ts=ts,
    )
    try:
        res = simulate(sc, path="fast")
    except InputError as exc:  # refused: the reason is said
        assert str(exc)
        return
    m = res.metrics()
    assert m["adjusting_time_s"] is not None, f"{name} {controller} does not settle"
    assert abs(math.degrees(res.psi[-1]) - 30.0) <= 0.6  # in the 2 % band at the end


def test_sptoc_vehicles_lists_the_library_with_sources(capsys, tmp_path):
    dest = tmp_path / "vehicles.json"
    code = main(["vehicles", "--json", str(dest)])
    out, err = capsys.readouterr()
    assert code == 0
    rows = json.loads(dest.read_text())["vehicles"]
    assert [r["key"] for r in rows] == sorted(LIBRARY)
    for r in rows:
        assert r["coefficients"] and all(c["source"] for c in r["coefficients"].values())
        assert r["key"] in out and f"{r['nomoto']['T1']:.3f}" in out
    remus = next(r for r in rows if r["key"] == "remus100")
    assert remus["nomoto"]["straight_line_stable"] is False and "unstable" in err
    mariner = next(r for r in rows if r["key"] == "mariner")
    assert mariner["conventions"]["coefficients"] == "rigid-body-included"
    assert mariner["coefficients"]["N_r"] == {
        "value": pytest.approx(-166e-5, rel=1e-12),
        "given": -166e-5,
        "unit": "primed",
        "source": mariner["coefficients"]["N_r"]["source"],
    }
