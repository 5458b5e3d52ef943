"""The real rudder and sensors of a run: the servo as a plant state, sensor noise, quantisation,
delay (sptoc.actuator, sptoc.sensors, sptoc.sampling.measure).

Expected values: the servo's closed forms (a ramp at the rate limit reaches R t; the lag's step
response is delta_c (1 - exp(-t/T_s))), the arc law of the rate-limited OCP (generated
``nomoto_rate_arc``, solved by ``dsolve`` in derivations/rudder_rate.py), the ideal run (zero
noise, no servo: bit for bit), and the reference loop (the compiled path agrees to rounding).
"""

import math

import numpy as np
import pytest
from test_fastpath import assert_agree

from sptoc import fastpath
from sptoc import ops as O
from sptoc.actuator import ServoPlant
from sptoc.errors import InputError
from sptoc.laws.rudder_rate import nomoto_rate_arc
from sptoc.plants import NomotoPlant
from sptoc.results import METRIC_KEYS
from sptoc.sampling import measure, rk4
from sptoc.scenarios import Scenario, table8_scenario
from sptoc.sensors import Sensors
from sptoc.simulation import build, run_reference, simulate
from sptoc.sweep import FIELDS, parse_value

TS = 1e-3
RATE = math.radians(10.0)


def _short(**kw):
    base = table8_scenario("sptoc", 3.0).with_(t_step=0.5, duration=4.5, disturbance=False)
    return base.with_(**kw)


def _roll(plant, command, samples, substeps=1):
    """The plant's state after ``samples`` samples of the held ``command``, from rest."""
    x = plant.initial_state(0.0)
    for _ in range(samples):
        held = plant.hold_at(O.FLOAT, x, command, 0.0)
        for _ in range(substeps):
            x = rk4(O.FLOAT, plant.f, x, held, TS / substeps)
    return x


def test_rate_limited_rudder_ramps_at_the_limit_and_stops_on_the_command():
    nomoto = NomotoPlant(0.2, 0.5, math.radians(35.0))
    servo = ServoPlant(nomoto, RATE, 0.0, TS, TS)
    far = math.radians(24.0)  # farther than 100 samples at 10 deg/s = 1 deg
    assert _roll(servo, far, 100)[-1] == pytest.approx(RATE * 0.1, rel=1e-12)
    near = 0.5 * RATE * TS  # within one sample's reach: reached at the next sample exactly
    assert _roll(servo, near, 1)[-1] == pytest.approx(near, rel=1e-12)
    assert _roll(servo, near, 5)[-1] == pytest.approx(near, rel=1e-12)


def test_rate_limited_rudder_is_the_ocp_arc():
    # Under full command the rudder ramps at R: the state of (8) along the ramp is the OCP's
    # arc law nomoto_rate_arc (psi_e = psi_d - psi with psi_d = 0 here: psi = -psi_e).
    K, T = 0.2, 0.5
    servo = ServoPlant(NomotoPlant(K, T, math.radians(35.0)), RATE, 0.0, TS, TS)
    x = _roll(servo, math.radians(30.0), 500)
    psi_e, r, delta = nomoto_rate_arc(O.FLOAT, 0.0, 0.0, 0.0, RATE, 0.5, K, T)
    assert x[0] == pytest.approx(-psi_e, rel=1e-9)
    assert x[1] == pytest.approx(r, rel=1e-9)
    assert x[2] == pytest.approx(delta, rel=1e-12)


def test_servo_lag_is_first_order():
    lag, command = 0.1, math.radians(10.0)
    servo = ServoPlant(NomotoPlant(0.2, 0.5, math.radians(35.0)), None, lag, TS, TS)
    x = _roll(servo, command, 300)
    assert x[-1] == pytest.approx(command * (1 - math.exp(-0.3 / lag)), rel=1e-9)
    # rate-limited lag: the initial rate command/lag = 100 deg/s is cut to 10 deg/s
    limited = ServoPlant(NomotoPlant(0.2, 0.5, math.radians(35.0)), RATE, lag, TS, TS)
    assert _roll(limited, command, 50)[-1] == pytest.approx(RATE * 0.05, rel=1e-9)


def test_no_servo_and_no_sensors_is_the_ideal_run_bit_for_bit(monkeypatch):
    sc = _short()
    ideal_ref, ideal_fast = simulate(sc), fastpath.simulate_fast(sc, jit=False)
    # zero noise through the noisy program (the noise as an input): the same arrays
    monkeypatch.setattr(Sensors, "noise", lambda self, n: np.zeros((n, 2)))
    noisy = sc.with_(heading_noise_deg=0.1, rate_noise_deg_s=0.1, sensor_seed=5)
    assert build(noisy).sensors.noisy
    for ideal, res in ((ideal_ref, simulate(noisy)), (ideal_fast, fastpath.simulate_fast(noisy))):
        for name in ("psi", "r", "delta", "u", "psi_d"):
            np.testing.assert_array_equal(getattr(res, name), getattr(ideal, name))


def test_zero_settings_build_the_ideal_plant_and_sensors():
    su = build(_short(servo_lag_s=0.0, heading_noise_deg=0.0, delay_samples=0, sensor_seed=9))
    assert not isinstance(su.plant, ServoPlant) and su.sensors.ideal and su.noise() is None


@pytest.mark.parametrize(
    "kw",
    [
        {"rudder_rate_max_deg_s": 10.0},
        {"servo_lag_s": 0.05, "rudder_rate_max_deg_s": 30.0, "substeps": 2},
        {"heading_noise_deg": 0.1, "rate_noise_deg_s": 0.1, "quantisation_deg": 0.05},
        {"delay_samples": 20, "heading_noise_deg": 0.2, "servo_lag_s": 0.02},
    ],
    ids=["rate", "lag+rate", "noise+quantisation", "delay+noise+lag"],
)
def test_paths_agree_with_servo_and_sensors(kw):
    su = build(_short(**kw))
    assert_agree(fastpath.run_fast(su, jit=False), run_reference(su))


def test_noise_is_seeded_and_has_its_standard_deviation():
    s = Sensors(math.radians(0.1), math.radians(0.2), seed=3)
    a, b = s.noise(200_000), s.noise(200_000)
    np.testing.assert_array_equal(a, b)
    # the kept unit draw is the generator's own, drawn afresh here, to the bit; each call's
    # array is its own (a caller writing into it changes no later run's noise)
    fresh = np.random.default_rng(3).standard_normal((200_000, 2)) * np.array(
        [s.heading_noise, s.rate_noise]
    )
    assert a.tobytes() == fresh.tobytes() and a is not b
    b[:] = 0.0
    assert s.noise(200_000).tobytes() == fresh.tobytes()
    assert not np.array_equal(a, Sensors(s.heading_noise, s.rate_noise, seed=4).noise(10))
    # sample standard deviation of 2e5 normal draws: within 1 % (its own sd is 0.16 %)
    assert np.std(a[:, 0]) == pytest.approx(s.heading_noise, rel=0.01)
    assert np.std(a[:, 1]) == pytest.approx(s.rate_noise, rel=0.01)


def test_measure_quantises_and_delays():
    plant = NomotoPlant(0.2, 0.5, 0.6)
    q = math.radians(0.5)
    (psi, u, r), _ = measure(O.FLOAT, plant, (math.radians(1.3), 0.01), None, q, ())
    assert psi == pytest.approx(math.radians(1.5)) and r == 0.01 and u == plant.speed
    buffer = (1.0, 1.0, 1.0, 2.0, 2.0, 2.0)  # two samples of delay: oldest first
    meas, nxt = measure(O.FLOAT, plant, (3.0, 3.0), (0.5, -0.5), None, buffer)
    assert meas == (1.0, 1.0, 1.0) and nxt == (2.0, 2.0, 2.0, 3.5, plant.speed, 2.5)


def test_rudder_state_is_logged():
    res = simulate(_short(rudder_rate_max_deg_s=10.0))
    assert np.max(np.abs(np.diff(res.delta))) <= RATE * TS * (1 + 1e-12)
    assert math.degrees(res.delta.max()) == pytest.approx(24.0)
    assert res.plant["rudder_rate_max_deg_s"] == pytest.approx(10.0)


def test_bad_servo_and_sensor_settings():
    with pytest.raises(InputError, match="10 T"):
        build(_short(servo_lag_s=50.0))
    with pytest.raises(InputError, match="integration step"):
        build(_short(servo_lag_s=1e-4))
    with pytest.raises(InputError, match="as long as the run"):
        build(_short(delay_samples=4000))
    for field, value in (("heading_noise_deg", -1.0), ("rate_noise_deg_s", math.inf)):
        with pytest.raises(InputError, match=field):
            Scenario(**{field: value}).check()
    with pytest.raises(InputError, match="integer"):
        Scenario(delay_samples=2.5).check()


def test_a_diverged_run_is_reported_as_diverged():
    res = simulate(_short())
    res.psi[3000:] = np.nan
    m = res.metrics()
    assert all(m[k] is None for k in METRIC_KEYS)
    assert (
        "diverged" in m["undefined"]["adjusting_time_s"]
        and "t = 3 s" in m["undefined"]["overshoot_deg"]
    )


def test_sweep_fields_include_the_servo_and_sensors():
    for name in ("servo_lag_s", "heading_noise_deg", "rate_noise_deg_s", "quantisation_deg"):
        assert parse_value(name, "0.5") == 0.5
    assert parse_value("delay_samples", "3") == 3 and parse_value("sensor_seed", "7") == 7
    assert FIELDS["rudder_rate_max_deg_s"].endswith("| None")


@pytest.mark.slow
def test_the_plant_s_rudder_is_the_rate_limited_ocp_s():
    # The simulator's rate-limited WL-3 plant, driven open loop by the certified rate-limited
    # optimum's rudder rate (held over each of its intervals), reproduces the optimum's states
    # at its nodes: the same equations. Their gap is the OCP's own RK4 error (~1e-8 here); a
    # rudder held instead of ramped over an interval would miss by ~1e-3 rad.
    from sptoc.verify.optimum import solve_optimum
    from sptoc.verify.scenario import model_from_scenario

    sc = table8_scenario("sptoc", 3.0).with_(rudder_rate_max_deg_s=30.0, disturbance=False)
    su = build(sc)
    opt = solve_optimum(model_from_scenario(sc), "adjusting")
    assert opt.ok
    tr, plant = opt.refined, su.plant
    x, xs = plant.initial_state(su.psi0), []
    xs.append(x)
    for u, h in zip(tr.u, np.diff(tr.t), strict=True):
        for _ in range(8):
            x = rk4(O.FLOAT, plant.f, x, (0.0, float(u), 0.0), h / 8)
        xs.append(x)
    cols = [plant.state_names.index(n) for n in opt.model.state_names]
    sim = np.asarray(xs)[:, cols].T
    scale = np.max(np.abs(tr.x), axis=1)
    assert np.all(np.max(np.abs(sim - tr.x), axis=1) <= 1e-6 * scale)
