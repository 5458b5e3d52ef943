"""The WL-3 optimum, the gap of every controller, and the command line.

What is expected and why: the OCP is posed on the very Plant.rhs the controllers are simulated
on (checked by replaying a simulated rudder on it); its certificate holds (tolerances stated in
verify/certificate.py); no controller can beat the optimum of the metric it is measured by, so
every ratio is >= 1 (a theorem about optima, not a number from this code).
"""

import json
import math

import numpy as np
import pytest

from sptoc.cli import main
from sptoc.readings import PAPER
from sptoc.scenarios import Scenario, table8_scenario
from sptoc.simulation import simulate
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    path = tmp_path_factory.mktemp("verify") / "quick.json"
    code = main(["verify", "--quick", "--quiet", "--json", str(path)])
    return code, json.loads(path.read_text())


@pytest.mark.slow
def test_verify_quick_passes(quick):
    code, out = quick
    assert code == 0 and out["ok"] and not out["failures"]


@pytest.mark.slow
def test_every_controller_is_slower_than_the_optimum_on_wl3(quick):
    _, out = quick
    rows = [
        r for r in out["rows"] if r["plant"] == "wl3" and r["volt"] == 3.0 and r["step_deg"] == 30.0
    ]
    assert {(r["controller"], r["metric"]) for r in rows} == {
        (c, m) for c in ("toc", "rtoc", "mc-adrc", "sptoc", "sytoc") for m in ("adjusting", "rest")
    }
    for r in rows:
        assert r["controller_s"] is not None, r
        assert r["ratio"] >= 1.0, r
        assert r["ratio"] == pytest.approx(r["controller_s"] / r["optimal_s"], rel=1e-12)


@pytest.mark.slow
def test_wl3_optima_converged_and_certified(quick):
    _, out = quick
    wl3 = [o for o in out["optima"] if o["plant"] == "wl3"]
    assert {o["metric"] for o in wl3} == {"adjusting", "settle"}
    for o in wl3:
        assert o["ipopt_status"] == "Solve_Succeeded" and o["certificate_ok"], o


def test_the_ocp_is_the_simulated_plant():
    sc = table8_scenario("sptoc", 3.0).with_(disturbance=False, duration=110.0)
    res = simulate(sc, path="fast")
    model = model_from_scenario(sc)
    k = res.k_step
    d = res.delta[k : k + 2000]
    x = model.simulate(d, np.full(d.size, sc.ts), substeps=sc.substeps)
    assert model.state_names == ("psi", "u", "v", "r")
    np.testing.assert_allclose(x[model.heading, :-1], res.psi[k : k + 2000], rtol=0, atol=1e-12)
    np.testing.assert_allclose(x[model.rate, :-1], res.r[k : k + 2000], rtol=0, atol=1e-12)


@pytest.mark.slow
def test_even_rudder_drag_gives_smooth_reversals_that_satisfy_the_minimum_principle():
    # With Readings.rudder_surge = "delta-squared" H is quadratic in the rudder: the first
    # reversal is an interior arc on which the rudder minimises H (not bang-bang).
    sc = Scenario(
        plant="wl3", volt=3.0, step_deg=30.0, readings=PAPER.with_(rudder_surge="delta-squared")
    )
    opt = solve_optimum(model_from_scenario(sc), "rest", n=100)
    assert 0.0 in [a.sign for a in opt.arcs]
    assert "minimum_principle" in opt.certificate
    assert opt.ok, {k: c for k, c in opt.certificate.items() if not c.ok}
    assert opt.certificate["n_switches"].value == 2  # heading, sway, yaw: Feldbaum's n - 1


def test_cli_optimum_json(capsys):
    assert main(["optimum", "--plant", "nomoto", "--step", "30", "--n", "50", "--json", "-"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in (
        "tf_s",
        "switch_times_s",
        "n_switches",
        "method",
        "converged",
        "ipopt_status",
        "solve_s",
        "K",
        "T",
        "delta_max_deg",
        "certificate",
    ):
        assert key in out
    assert out["converged"] and out["ipopt_status"] == "Solve_Succeeded"
    assert out["delta_max_deg"] == pytest.approx(24.0)
    assert out["tf_s"] == pytest.approx(out["closed_form"]["tf_s"], rel=1e-8)
    for check in out["certificate"].values():
        assert set(check) >= {"value", "tolerance", "ok"} and check["ok"]
    assert all(math.isfinite(v) for v in (out["tf_s"], out["solve_s"]))


@pytest.mark.parametrize(
    "argv",
    [
        ["--step", "0"],
        ["--n", "5"],
        ["--plant", "wl3", "--volt", "9"],
        ["--scenario", "nope"],
    ],
)
def test_cli_optimum_bad_input_exits_2(argv, capsys):
    assert main(["optimum", *argv]) == 2
    err = capsys.readouterr().err
    assert "error" in err and "Traceback" not in err
