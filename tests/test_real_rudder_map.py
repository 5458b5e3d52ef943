"""The vehicle's own rudder as data, and the certified gap map on a real rudder.

Expected numbers: the Mariner's servo is MSS ``mariner.m``'s (l. 54: Ddelta_max = 5 deg/s; l. 89:
delta_dot = delta_c - delta, T_s = 1 s); the map's optimum is checked against
``solve_optimum`` of the same rudder solved here, and the rudder's activity and the seeds'
medians and worsts against plain NumPy / statistics on the runs simulated here again. The map is
reduced: the Nomoto plant (its OCP solves in seconds), 30 deg at 3 V, one rate, two seeds.
"""

from __future__ import annotations

import json
import math
import statistics
import tomllib
from importlib import resources

import numpy as np
import pytest

from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.runsetup import build
from sptoc.scenarios import Scenario, with_vehicle_rudder
from sptoc.vehicle import load_vehicle, parse_vehicle

RATE, LAG, NOISE = 30.0, 0.05, (0.1, 0.1)


# --- the vehicle's own rudder ------------------------------------------------------------------


def test_the_mariner_file_gives_mss_steering_gear_and_wl3_remus_stay_ideal():
    mariner = load_vehicle("mariner")
    assert (mariner.rudder_rate_max_deg_s, mariner.servo_lag_s) == (5.0, 1.0)  # mariner.m
    assert "Ddelta_max = 5" in mariner.entries["rate_max"].source
    assert "delta_dot = delta_c - delta" in mariner.entries["servo_lag"].source
    for name in ("wl3", "remus100"):  # the paper gives none; no public source for the REMUS
        v = load_vehicle(name)
        assert (v.rudder_rate_max_deg_s, v.servo_lag_s) == (None, 0.0)


def test_a_scenario_takes_the_vehicle_rudder_unless_a_flag_or_ideal_says_otherwise():
    sc, rudder = with_vehicle_rudder(Scenario(vehicle="mariner"))
    assert (sc.rudder_rate_max_deg_s, sc.servo_lag_s) == (5.0, 1.0)
    assert rudder["from"] == {
        "rudder_rate_max_deg_s": "vehicle file",
        "servo_lag_s": "vehicle file",
    }
    given = Scenario(vehicle="mariner", rudder_rate_max_deg_s=3.0)
    sc, rudder = with_vehicle_rudder(given, frozenset({"rudder_rate_max_deg_s"}))
    assert (sc.rudder_rate_max_deg_s, sc.servo_lag_s) == (3.0, 1.0)
    assert rudder["from"]["rudder_rate_max_deg_s"] == "command line"
    sc, rudder = with_vehicle_rudder(Scenario(vehicle="mariner"), ideal=True)
    assert (sc.rudder_rate_max_deg_s, sc.servo_lag_s) == (None, 0.0)
    assert set(rudder["from"].values()) == {"ideal"}
    wl3 = Scenario()
    sc, rudder = with_vehicle_rudder(wl3)
    assert sc is wl3 and set(rudder["from"].values()) == {"ideal"}


def test_the_built_plant_runs_the_vehicle_servo():
    sc, _ = with_vehicle_rudder(Scenario(vehicle="mariner", speed_m_s=7.7175, ts=0.05))
    plant = build(sc).plant
    assert plant.rate == math.radians(5.0) and plant.lag == 1.0


def _wl3_with(rudder_lines: str) -> dict:
    text = (resources.files("sptoc.vehicles") / "wl3.toml").read_text()
    head = 'delta_max = { value = 24.0, unit = "deg", source = "Section IV, delta_max = 24 deg" }'
    assert head in text
    return tomllib.loads(text.replace(head, head + "\n" + rudder_lines))


@pytest.mark.parametrize(
    "line, message",
    [
        ('rate_max = { value = 0.0, unit = "deg/s", source = "x" }', "rate_max = 0 deg/s is out"),
        ('rate_max = { value = 5.0, unit = "rad/s", source = "x" }', 'give it in "deg/s"'),
        ('servo_lag = { value = 500.0, unit = "s", source = "x" }', "servo_lag = 500 s is out"),
        ('servo_lag = { value = -1.0, unit = "s", source = "x" }', "servo_lag = -1 s is out"),
    ],
)
def test_a_servo_entry_out_of_its_range_is_refused(line, message):
    with pytest.raises(InputError, match=message):
        parse_vehicle(_wl3_with(line))


def test_a_vehicle_file_with_a_bad_servo_exits_2_before_any_run(tmp_path, capsys):
    text = (resources.files("sptoc.vehicles") / "wl3.toml").read_text()
    head = 'delta_max = { value = 24.0, unit = "deg", source = "Section IV, delta_max = 24 deg" }'
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(head, head + '\nrate_max = { value = -3.0, unit = "deg/s" }'))
    assert main(["simulate", "--vehicle", str(bad), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "[rudder] rate_max = -3 deg/s is outside" in err and "Traceback" not in err


@pytest.mark.slow
def test_sptoc_simulate_says_which_rudder_ran(tmp_path, capsys):
    base = ["simulate", "--vehicle", "mariner", "--speed-m-s", "7.7175", "--ts", "0.05"]
    base += ["--duration", "40", "--controller", "toc", "--quiet"]
    docs = {}
    for name, extra in (("own", []), ("flag", ["--servo-lag", "2"]), ("ideal", ["--ideal-rudder"])):
        out = tmp_path / f"{name}.json"
        assert main([*base, *extra, "--json", str(out)]) == 0, capsys.readouterr().err
        docs[name] = json.loads(out.read_text())
    assert docs["own"]["rudder"] == {
        "rudder_rate_max_deg_s": 5.0,
        "servo_lag_s": 1.0,
        "from": {"rudder_rate_max_deg_s": "vehicle file", "servo_lag_s": "vehicle file"},
    }
    assert docs["own"]["inputs"]["rudder_rate_max_deg_s"] == 5.0
    assert docs["flag"]["rudder"]["servo_lag_s"] == 2.0
    assert docs["flag"]["rudder"]["from"]["servo_lag_s"] == "command line"
    assert docs["ideal"]["inputs"]["rudder_rate_max_deg_s"] is None
    # the rudder differs, so does the run (5 deg/s against an instant rudder)
    assert docs["own"]["rudder_effort"] != docs["ideal"]["rudder_effort"]


# --- the map on a real rudder ------------------------------------------------------------------


@pytest.fixture(scope="module")
def noisy_map():
    from sptoc.verify.realmap import Rudder, rudder_map

    rudder = Rudder(RATE, LAG, *NOISE, seeds=2)
    # SYTOC settles with both seeds, SPTOC with neither (it hunts beyond the run): a median and a
    # worst of numbers, and of seeds that never settle (measured when the test was written)
    return rudder_map("nomoto", ("sytoc", "sptoc"), (30.0,), (3.0,), (RATE,), rudder)


def _case(seed: int = 0):
    from sptoc.verify.gap import Case
    from sptoc.verify.realmap import Rudder, RudderCase

    return RudderCase(Case("nomoto", 3.0, 30.0), Rudder(RATE, LAG, *NOISE, seeds=2), seed)


@pytest.mark.slow
def test_the_cell_optimum_is_the_certified_optimum_of_its_rudder(noisy_map):
    from sptoc.verify.gap import Case
    from sptoc.verify.gapmap import SETTINGS, model_from_scenario
    from sptoc.verify.optimum import solve_optimum

    real = Case("nomoto", 3.0, 30.0).scenario()
    real = real.with_(rudder_rate_max_deg_s=RATE, servo_lag_s=LAG)
    opt = solve_optimum(model_from_scenario(real), "adjusting", 100, settings=SETTINGS)
    ideal = solve_optimum(
        model_from_scenario(Case("nomoto", 3.0, 30.0).scenario()),
        "adjusting",
        100,
        settings=SETTINGS,
    )
    (row,) = noisy_map.optima
    assert row["certified"] and row["tf_s"] == opt.tf and row["optimal_s"] == opt.tf
    assert (row["rudder_rate_max_deg_s"], row["servo_lag_s"]) == (RATE, LAG)
    assert opt.tf > ideal.tf  # the slower rudder costs time: it is not the ideal optimum
    for cell in noisy_map.cells:
        assert cell.optimal_s == opt.tf
        assert (cell.rudder_rate_max_deg_s, cell.servo_lag_s) == (RATE, LAG)
        assert (cell.heading_noise_deg, cell.rate_noise_deg_s) == NOISE
    assert noisy_map.ok


def _rerun(controller: str, seed: int, horizon: float):
    from sptoc.simulation import simulate

    sc = _case(seed).scenario(controller)
    return simulate(sc.with_(duration=sc.t_step + horizon), path="fast")


def _activity(res) -> tuple[float, float]:
    """Reversals per second and RMS rate (deg/s) after band entry, by hand: the first sample of
    the step window with |psi - psi_d| <= 2 % of the step, then sign changes of the rudder
    (|delta| <= 1e-6 rad skipped, metrics.RUDDER_DEADBAND) over the samples' duration, and the
    RMS of (delta_k+1 - delta_k) / Ts."""
    psi, psi_d = res.psi[res.k_step : res.k_end], res.psi_d[res.k_step : res.k_end]
    delta = res.delta[res.k_step : res.k_end]
    err = (psi - psi_d + np.pi) % (2 * np.pi) - np.pi
    first = next(i for i, e in enumerate(err) if abs(e) <= 0.02 * abs(res.step))
    d = delta[first:]
    signs = [1 if x > 1e-6 else -1 for x in d if abs(x) > 1e-6]
    flips = sum(a != b for a, b in zip(signs, signs[1:], strict=False))
    ts = res.scenario.ts
    rms = math.sqrt(sum(((b - a) / ts) ** 2 for a, b in zip(d, d[1:], strict=False)) / (d.size - 1))
    return flips / (d.size * ts), math.degrees(rms)


@pytest.mark.slow
def test_activity_and_noise_statistics_are_those_of_the_seeds_runs(noisy_map):
    from sptoc.verify.gap import horizon_s

    horizon = horizon_s(noisy_map.optima[0]["tf_s"])
    settled = {}
    for cell in noisy_map.cells:
        seeds = cell.noise["per_seed"]
        assert [s["seed"] for s in seeds] == [0, 1] and cell.noise["seeds"] == 2
        for s in seeds:
            res = _rerun(cell.controller, s["seed"], horizon)
            assert s["controller_s"] == res.metrics()["adjusting_time_s"]
            assert res.scenario.t_step == 0.0  # with noise the step is at the start (from rest)
            if s["controller_s"] is None:
                continue
            per_s, rms = _activity(res)
            assert s["reversals_per_s"] == pytest.approx(per_s, rel=1e-12)
            assert s["rudder_rate_rms_deg_s"] == pytest.approx(rms, rel=1e-12)
        times = [s["controller_s"] for s in seeds]
        settled[cell.controller] = sum(t is not None for t in times)
        # the median with a seed that never settles as infinitely slow; the worst None then
        median = statistics.median(math.inf if t is None else t for t in times)
        median = None if math.isinf(median) else median
        worst = None if None in times else max(times)
        t_opt = cell.optimal_s
        assert cell.controller_s == median == cell.noise["controller_s_median"]
        assert cell.noise["controller_s_worst"] == worst
        assert cell.noise["ratio_worst"] == (None if worst is None else worst / t_opt)
        assert cell.ratio == (None if median is None else median / t_opt)
        assert cell.noise["settled_seeds"] == settled[cell.controller]
        if median is None:
            never = 2 - settled[cell.controller]
            assert f"never keeps the band within the run ({never} of 2 seeds)" in cell.reason
        else:
            assert times[0] != times[1]  # the seeds do differ
            per_s = [s["reversals_per_s"] for s in seeds]
            assert cell.reversals_per_s == statistics.median(per_s)
    assert settled == {"sytoc": 2, "sptoc": 0}


@pytest.mark.slow
def test_the_cli_writes_the_map_and_heat_maps_per_rate(tmp_path, capsys):
    out = tmp_path / "map"
    argv = ["verify", "--map", "--plant", "nomoto", "--steps", "30", "--volts", "3", "--quiet"]
    argv += [
        "--controllers",
        "toc",
        "--jobs",
        "1",
        "--rudder-rate-max",
        "30",
        "--servo-lag",
        "0.05",
    ]
    assert main([*argv, "--out", str(out)]) == 0, capsys.readouterr().err
    doc = json.loads((out / "map.json").read_text())
    assert doc["rates_deg_s"] == [30.0] and doc["rudder"]["servo_lag_s"] == 0.05
    (cell,) = doc["cells"]
    assert "noise" not in cell  # exact sensors: one run, no seeds
    assert {"reversals_per_s", "rudder_rate_rms_deg_s", "rudder_rate_max_deg_s"} <= set(cell)
    assert doc["summary"]["30"]["toc"]["cells"] == 1
    assert sorted(p.name for p in (out / "rate-30").iterdir()) == [
        "gapmap-toc.png",
        "gapmap-toc.svg",
    ]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--rudder-rate-max", "0"], "--rudder-rate-max = 0 deg/s is outside"),
        (["--rudder-rate-max", "30,x"], "expected numbers (deg/s)"),
        (["--rudder-rate-max", ","], "empty list"),
        (["--seeds", "0"], "--seeds: 0 seeds is outside [1, 1000]"),
        (["--seeds", "2.5"], "expected an integer"),
        (["--heading-noise-deg", "-0.1"], "is outside [0, 90] deg"),
        (["--rate-noise-deg-s", "1e9"], "is outside [0, 360] deg/s"),
        (["--servo-lag", "-1"], "is outside [0, 100] s"),
        (["--rudder-rate-max", "30", "--servo-lag", "0.0005"], "shorter than the integration"),
    ],
)
def test_bad_map_input_exits_2_before_any_run(argv, message, tmp_path, capsys):
    out = tmp_path / "map"
    code = main(["verify", "--map", "--steps", "30", "--volts", "3", "--out", str(out), *argv])
    err = capsys.readouterr().err
    assert code == 2 and message in err and "Traceback" not in err
    assert not out.exists()


def test_the_ideal_map_is_asked_for_without_the_new_options():
    import argparse

    from sptoc.cli import realmap
    from sptoc.cli.gapmap import add_map_arguments

    p = argparse.ArgumentParser()
    add_map_arguments(p)
    assert not realmap.asked(p.parse_args(["--map"]))
    assert realmap.asked(p.parse_args(["--map", "--seeds", "3"]))


@pytest.mark.slow
def test_design_reports_the_gap_on_the_vehicle_own_rudder(tmp_path):
    from sptoc.verify.design import design
    from sptoc.verify.gapmap import SETTINGS, model_from_scenario
    from sptoc.verify.optimum import solve_optimum

    servo = 'rate_max = { value = 30.0, unit = "deg/s", source = "test" }\n'
    servo += 'servo_lag = { value = 0.05, unit = "s", source = "test" }'
    text = (resources.files("sptoc.vehicles") / "wl3.toml").read_text()
    head = 'delta_max = { value = 24.0, unit = "deg", source = "Section IV, delta_max = 24 deg" }'
    path = tmp_path / "wl3-servo.toml"
    path.write_text(text.replace(head, head + "\n" + servo))
    res = design(str(path), n=30)
    own = res.as_json()["own_rudder"]
    assert (own["rudder_rate_max_deg_s"], own["servo_lag_s"], own["from"]) == (
        30.0,
        0.05,
        "vehicle file",
    )
    sc = res.case.scenario().with_(rudder_rate_max_deg_s=30.0, servo_lag_s=0.05)
    opt = solve_optimum(model_from_scenario(sc), "adjusting", 30, settings=SETTINGS)
    assert own["optimum"]["tf_s"] == opt.tf and own["optimum"]["certified"]
    assert opt.tf > res.optimum.tf  # the vehicle's servo is slower than the ideal rudder
    assert [r["controller"] for r in own["rows"]] == res.accepted
    for r in own["rows"]:
        assert r["optimal_s"] == opt.tf and (r["rudder_rate_max_deg_s"], r["servo_lag_s"]) == (
            30.0,
            0.05,
        )
    assert res.ok
