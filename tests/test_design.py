"""``sptoc design`` (sptoc.verify.design): Nomoto, scaling, the gap to the optimum, refusals.

Expected values and why:
- at WL-3's u0 the design is the Table 8 set-up at 3 V: each controller's adjusting time is the
  one of its Table 8 scenario simulated on its own (the reproduction's route);
- no controller beats the optimum of its metric (a theorem about optima: ratio >= 1 - RATIO_TOL),
  and TOC, the time-optimal law of the Nomoto model, comes within 0.1 % of it on WL-3;
- the yaw-only Nomoto form (38) is linear in u (K) and in 1/u (T), and the self-tuning (29)
  is exact for it: a WL-3 copy whose cruising speed is U has the K, T of WL-3 at U scaled by
  U/u0, and its controllers, designed at U, have the b~, T~, kp, kd that WL-3's controllers
  schedule to at U (to rounding). The closed forms of (29) are written out below.
"""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.plants import nominal_nomoto
from sptoc.scenarios import table8_scenario
from sptoc.simulation import build, simulate
from sptoc.vehicle import load_vehicle
from sptoc.verify import design as design_mod
from sptoc.verify.design import design, scaled
from sptoc.verify.gap import RATIO_TOL, Case

WL3 = Path(__file__).resolve().parent.parent / "sptoc" / "vehicles" / "wl3.toml"
N = 30  # intervals of the OCP's direct method (the switch-time refinement makes t_f exact)
U_COPY = 1.3  # m/s: the copy's cruising speed (WL-3: 1.04)


def wl3_copy(tmp_path, u0=U_COPY) -> Path:
    """WL-3 with the cruising speed u0 and a propeller table scaled to it."""
    text = WL3.read_text()
    text = re.sub(r'name = "WL-3"', 'name = "WL-3 copy"', text)
    text = re.sub(r"u0 = \{ value = 1\.04,", f"u0 = {{ value = {u0!r},", text)
    k = u0 / 1.04
    text = text.replace(
        "speed_m_s = [0.52, 1.04, 2.08]", f"speed_m_s = [{0.52 * k!r}, {u0!r}, {2.08 * k!r}]"
    )
    path = tmp_path / "copy.toml"
    path.write_text(text)
    assert load_vehicle(str(path)).u0 == u0
    return path


@pytest.fixture(scope="module")
def wl3_cli(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("design")
    code = main(["design", "--n", str(N), "--quiet", "--json", str(tmp / "d.json"), "--plot",
                 str(tmp / "d.png")])  # fmt: skip
    return code, json.loads((tmp / "d.json").read_text()), tmp / "d.png"


@pytest.mark.slow
def test_wl3_design_is_table8_at_3v(wl3_cli):
    code, res, png = wl3_cli
    assert code == 0 and res["ok"] and res["failures"] == []
    assert res["vehicle"] == "WL-3" and res["speed_m_s"] == 1.04 and res["self_tuning"] is False
    assert [r["controller"] for r in res["rows"]] == ["toc", "rtoc", "mc-adrc", "sptoc", "sytoc"]
    for row in res["rows"]:
        assert set(row) == {"controller", "adjusting_time_s", "optimal_s", "ratio", "overshoot_deg"}
        alone = simulate(table8_scenario(row["controller"], 3.0), path="fast").metrics()
        assert row["adjusting_time_s"] == pytest.approx(alone["adjusting_time_s"], rel=1e-12)
        assert row["overshoot_deg"] == pytest.approx(alone["overshoot_deg"], rel=1e-12, abs=1e-12)
        assert row["optimal_s"] == res["optimum"]["tf_s"]
        assert row["ratio"] == pytest.approx(row["adjusting_time_s"] / row["optimal_s"], rel=1e-15)
        assert row["ratio"] >= 1.0 - RATIO_TOL
    assert res["rows"][0]["ratio"] < 1.001  # TOC: time-optimal on the Nomoto model
    assert res["optimum"]["certificate_ok"] and res["optimum"]["ipopt_status"] == "Solve_Succeeded"
    assert png.stat().st_size > 10_000


@pytest.mark.slow
def test_wl3_design_reports_both_nomoto_forms_and_the_scaling(wl3_cli):
    _, res, _ = wl3_cli
    nom = res["nomoto"]
    K0, T0 = nominal_nomoto(load_vehicle("wl3"))
    assert nom["K_simplified"] == K0 and nom["T_simplified"] == T0
    assert nom["T_sway_yaw"] == pytest.approx(nom["T1"] + nom["T2"] - nom["T3"], rel=1e-12)
    b0 = K0 / T0  # (19); (29) at u = u0: b~ = b0, T~ = T0, kp = kp_bar/(b0 T0^2), kd = ...
    sp = res["scaling"]["sptoc"]
    assert sp["b"] == pytest.approx(b0, rel=1e-15) and sp["T"] == T0
    assert sp["kp"] == pytest.approx(20.43 / (b0 * T0**2), rel=1e-14)  # Table 7
    assert sp["kd"] == pytest.approx(16.0 / (b0 * T0), rel=1e-14)
    assert sp["r_max_deg_s"] == pytest.approx(5.0, rel=1e-14)  # (36) at u0: r_max0
    assert res["scaling"]["mc-adrc"]["kp"] == pytest.approx(2.97 / (b0 * T0**2), rel=1e-14)
    assert set(res["scaling"]["rtoc"]) == {"b", "T"} and res["scaling"]["toc"] == {"K": K0, "T": T0}


@pytest.mark.slow
def test_a_wl3_copy_at_another_speed(tmp_path):
    copy = wl3_copy(tmp_path)
    res = design(str(copy), n=N)
    assert res.ok and res.vehicle == "WL-3 copy" and res.speed_m_s == U_COPY
    assert res.accepted == ["toc", "rtoc", "mc-adrc", "sptoc", "sytoc"]
    assert all(r.ratio >= 1.0 - RATIO_TOL for r in res.rows)
    K0, T0 = nominal_nomoto(load_vehicle("wl3"))
    k = U_COPY / 1.04
    assert res.nomoto["K_simplified"] == pytest.approx(K0 * k, rel=1e-12)  # (38): K ~ u
    assert res.nomoto["T_simplified"] == pytest.approx(T0 / k, rel=1e-12)  # (38): T ~ 1/u
    # WL-3's self-tuning controllers scheduled to U_COPY: the copy's own design, by (29)
    case = Case("wl3", 3.0, 30.0, speed_m_s=U_COPY, self_tuning=True)
    for name in ("rtoc", "mc-adrc", "sptoc"):
        wl3_at_u = scaled(build(case.scenario(name)).controller, U_COPY)
        for key in ("b", "T", "kp", "kd"):
            if key in wl3_at_u:
                assert res.scaling[name][key] == pytest.approx(wl3_at_u[key], rel=1e-12), key
    b0 = K0 / T0
    assert res.scaling["sptoc"]["b"] == pytest.approx(b0 * k**2, rel=1e-12)  # b ~ u^2 (29)
    assert res.scaling["sptoc"]["kd"] == pytest.approx(16.0 / (b0 * T0) / k, rel=1e-12)


def test_refusals_carry_their_reasons(monkeypatch):
    """A controller the simulation rejects, and one that never settles, are refused."""
    import sptoc.runsetup

    def rejecting(sc):
        if sc.controller == "rtoc":
            raise InputError("rtoc cannot steer this vehicle (test)")
        return build(sc)

    def run_case(case, controllers, n, progress, metrics, min_horizon_s):
        assert controllers == ["toc", "mc-adrc", "sptoc", "sytoc"] and metrics == ("adjusting",)
        assert min_horizon_s == 30.0  # WL-3: 10 T1 = 28.6 s is below Table 8's 30 s
        rows = [
            {"controller": c, "controller_s": None if c == "toc" else 9.0, "optimal_s": 7.0,
             "ratio": None if c == "toc" else 9.0 / 7.0, "ok": True, "overshoot_deg": 0.0}
            for c in controllers
        ]  # fmt: skip
        return rows, {"adjusting": _FakeOptimum()}

    monkeypatch.setattr(sptoc.runsetup, "build", rejecting)
    monkeypatch.setattr(design_mod, "run_case", run_case)
    res = design("wl3", n=N)
    by = {r.controller: r for r in res.rows}
    assert by["rtoc"].refused == "rtoc cannot steer this vehicle (test)"
    assert "never keeps the 2 % band" in by["toc"].refused
    assert by["sptoc"].refused is None and by["sptoc"].ratio == 9.0 / 7.0
    assert res.accepted == ["mc-adrc", "sptoc", "sytoc"]
    assert res.as_json()["rows"][1] == {"controller": "rtoc", "refused": by["rtoc"].refused}


def test_a_vehicle_no_controller_can_steer_is_refused_by_every_one(tmp_path, capsys):
    """WL-3 with its rudder convention flipped: K0 < 0 in (38), which every controller refuses
    (the vehicle check names the convention to set); exit 2, the JSON still says why."""
    bad = tmp_path / "port.toml"
    bad.write_text(WL3.read_text().replace("positive-turns-starboard", "positive-turns-port"))
    dest = tmp_path / "d.json"
    assert main(["design", "--vehicle", str(bad), "--quiet", "--json", str(dest)]) == 2
    err = capsys.readouterr().err
    assert "no controller can be designed" in err and "rudder" in err
    res = json.loads(dest.read_text())
    assert [r["controller"] for r in res["rows"]] == ["toc", "rtoc", "mc-adrc", "sptoc", "sytoc"]
    assert all("turns the vehicle to port" in r["refused"] for r in res["rows"])
    assert res["optimum"] is None


def test_a_speed_outside_the_propeller_is_bad_input(capsys):
    assert main(["design", "--quiet", "--speed-m-s", "9"]) == 2
    assert "outside the speeds vehicle 'WL-3' is given for" in capsys.readouterr().err


def test_a_slow_vehicle_is_run_for_ten_of_its_slowest_time_constants(monkeypatch):
    """The Mariner's slowest pole is T1 = 118 s (MSS): its runs last 1180 s after the step."""
    seen = {}

    def run_case(case, controllers, n, progress, metrics, min_horizon_s):
        seen["horizon"] = min_horizon_s
        rows = [
            {"controller": c, "controller_s": 50.0, "optimal_s": 28.0, "ratio": 50.0 / 28.0,
             "ok": True, "overshoot_deg": 0.0}
            for c in controllers
        ]  # fmt: skip
        return rows, {"adjusting": _FakeOptimum()}

    monkeypatch.setattr(design_mod, "run_case", run_case)
    res = design("mariner", n=N)
    assert res.nomoto["T1"] == pytest.approx(118.0, abs=0.05)
    assert seen["horizon"] == pytest.approx(10.0 * res.nomoto["T1"], rel=1e-15)


class _FakeOptimum:
    tf, switch_times, elapsed_s, certificate, failed_checks = 7.0, [6.9], 0.0, {}, ()
    refined = type("T", (), {"status": "Solve_Succeeded"})


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--speed-m-s", "-1"], "outside [0.01, 50] m/s"),
        (["--step", "0"], "must not be 0 deg"),
        (["--step", "nan"], "finite"),
        (["--vehicle", "nowhere.toml"], "unknown vehicle"),
        (["--n", "5"], "outside [10, 10000]"),
        (["--plot", "fig.txt"], "writes .png"),
    ],
)
def test_design_rejects_bad_input_before_the_work(argv, message, capsys):
    assert main(["design", "--quiet", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.slow
def test_a_course_unstable_vehicle_gets_a_certified_optimum():
    """The REMUS 100 is straight-line unstable at u0 (sway-yaw pole +1.0 1/s): the optimum's
    certificate must hold all the same (its integration check measures the transcription over
    the counted phases, not the vehicle's open-loop divergence over the 50 s hold), so the design
    reports no failure; TOC within 1 % of the optimum, as on WL-3 (it is time-optimal on (38)).

    At N = 30 phase 2's coarse part is 18 T = 50 s on 15 intervals of 3.3 s: the guess with the
    rudder amidships drifts into a turn, and 4 RK4 steps per interval (0.83 s) diverge on it (the
    NaN guess gave NaN bounds, an IPOPT error; the test ran at N = 100 then). The guess is now
    integrated again with steps of at most T/5 (the refinement's rule, verify/ocp.py)."""
    from sptoc.verify.guesses import bang_bang
    from sptoc.verify.ocp import _band_entry, band_phases

    d = design("remus100", n=N)
    model = d.optimum.model
    bb = bang_bang(model)
    _, _, nodes = band_phases(model, N, "adjusting", _band_entry(model, bb))
    with np.errstate(over="ignore", invalid="ignore"):
        old = model.simulate(bb.control(nodes), np.diff(nodes), substeps=4)
    assert not np.all(np.isfinite(old))  # the cause: the guess as it was integrated
    assert np.all(np.isfinite(d.optimum.direct.x)) and d.optimum.n == N
    assert d.optimum.failed_checks == () and d.failures == ()
    toc = next(r for r in d.rows if r.controller == "toc")
    assert 1.0 - RATIO_TOL <= toc.ratio <= 1.01


def test_a_guess_that_diverges_is_a_reported_failure(monkeypatch, capsys):
    """Still not finite (here forced): SolverFailed with its status and the hint, exit 3, one
    line and no traceback, before IPOPT is called."""
    from sptoc.verify import phases
    from sptoc.verify.model import HeadingModel

    def nan_guess(self, control, h, substeps=4):
        return np.full((self.nx, len(control) + 1), np.nan)

    def no_ipopt(*args, **kwargs):
        raise AssertionError("IPOPT called on a NaN guess")

    monkeypatch.setattr(HeadingModel, "simulate", nan_guess)
    monkeypatch.setattr(phases, "solve", no_ipopt)
    monkeypatch.setattr("sptoc.verify.ocp.solve", no_ipopt)
    assert main(["optimum", "--plant", "nomoto", "--step", "30", "--n", "30"]) == 3
    err = capsys.readouterr().err
    assert "status: Invalid_Guess" in err and "give a larger N" in err and "N = 30" in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
