"""The vehicle library (WL-3, the Mariner, REMUS 100): published Nomoto numbers, python-control on
the linearised model, the turn the controllers assume, every controller's 30 deg step, and
`sptoc vehicles`.

Expected numbers: MSS's exNomoto.m (Mariner at 15 kn: K = 0.185 1/s, T1 = 118 s, T2 = 7.8 s,
T3 = 18.5 s, printed to their digits); python-control (a test-only dependency) on the Mariner's
linear sway-yaw model typed here from MSS's mariner.m (its own convention, independent of the
loader); the steady 20 deg turn of MSS's force model (with and without the terms the model
drops), solved here.
"""

import copy
import inspect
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
from sptoc.laws.wl3_model import wl3_rhs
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


def _mss_sway_yaw(x, d, terms):
    """MSS mariner.m's sway force and yaw moment (primed, u = U0), lines 60-76 and 86-92:
    ``terms`` "linear", "cubic" (+ Yvvv, Yvvr, Nvvv, Nvvr: what the model keeps) or "full"."""
    v, r = x
    Y, N = YV * v + YR * r + YD * d, NV * v + NR * r + ND * d
    if terms in ("cubic", "full"):
        Y += -8078e-5 * v**3 + 15356e-5 * v**2 * r
        N += 1636e-5 * v**3 - 5483e-5 * v**2 * r
    if terms == "full":
        Y += -90e-5 * d**3 - 4e-5 * v * d**2 + 1190e-5 * v**2 * d - 4e-5
        N += 45e-5 * d**3 + 13e-5 * v * d**2 - 489e-5 * v**2 * d + 3e-5
    return [Y, N]


def _model_turn(delta: float) -> float:
    """Steady turn rate (rad/s) of the generated (3) with the Mariner file at u = U0, rudder
    ``delta`` (the model's sign), from dv = dr = 0 of wl3_rhs."""
    c = load_vehicle("mariner").coeffs
    names = list(inspect.signature(wl3_rhs).parameters)[9:]
    coeffs = [c[n] for n in names]

    def accel(x):
        out = wl3_rhs(FLOAT, 0.0, U_MAR, x[0], x[1], delta, delta, 0.0, 0.0, *coeffs)
        return [out[4], out[5]]

    return float(fsolve(accel, [0.0, 0.0], xtol=1e-10)[1])


def test_mariner_turn_with_the_kept_and_the_dropped_terms():
    """The steady turn rate at 20 deg rudder to starboard (fixed speed 15 kn): the model against
    MSS's force model with the same terms, with all of them, and with the linear part only."""
    rates = {}
    for terms in ("linear", "cubic", "full"):
        v, r = fsolve(_mss_sway_yaw, [0.0, 0.0], args=(math.radians(-20.0), terms), xtol=1e-10)
        rates[terms] = math.degrees(r * U_MAR / L_MAR)  # MSS's -20 deg turns to starboard
    ours = math.degrees(_model_turn(math.radians(20.0)))
    assert ours == pytest.approx(rates["cubic"], rel=1e-8)  # the cubic terms as MSS has them
    assert ours == pytest.approx(0.840, abs=0.001)  # deg/s
    assert rates["full"] == pytest.approx(0.871, abs=0.001)  # + rudder nonlinearity, asymmetry
    assert rates["linear"] == pytest.approx(3.700, abs=0.001)  # without the cubic terms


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
