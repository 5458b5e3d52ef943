"""Parts of the reproduction layer that need no full run: the vehicle file's alternatives are
built from the parsed vehicle (each changes exactly its assumption, by a closed form), a
scenario carries such a record to the simulation (also through worker processes), the run keys,
and the figures leave matplotlib's global state alone.
"""

import math
import pickle
import subprocess
import sys
from dataclasses import asdict

import pytest

from sptoc.reproduction import variants
from sptoc.reproduction.runs import paper_runs, run_many, table8_key
from sptoc.scenarios import SCENARIOS
from sptoc.simulation import simulate
from sptoc.units import KNOT_EXACT_M_S
from sptoc.vehicle import load_vehicle

WL3 = load_vehicle("wl3")


def changed(a, b) -> set[str]:
    """The entries in which two vehicles differ (coefficients, u0, propeller speeds)."""
    da, db = asdict(a), asdict(b)
    out = {k for k in da["coeffs"] if da["coeffs"][k] != db["coeffs"][k]}
    out |= {k for k in ("u0", "delta_max", "name") if da[k] != db[k]}
    out |= {"propeller" for _ in [0] if da["propeller"] != db["propeller"]}
    return out


def test_vehicle_alternatives_change_exactly_their_assumption():
    alts = {a.field: a for a in variants.vehicle_alternatives(WL3)}
    assert list(alts) == ["rho", "knot", "propeller_1v"]
    rho, knot, p1 = (alts[k].vehicle for k in ("rho", "knot", "propeller_1v"))
    assert changed(WL3, rho) == {"rho"} and rho.rho == 1000.0  # fresh water
    assert rho.entries["rho"].value == 1000.0  # the record states what it holds
    # the exact knot: 2 kn = 2 * 1852/3600 m/s, the table at 1, 2, 4 kn
    assert changed(WL3, knot) == {"u0", "propeller"}
    assert knot.u0 == pytest.approx(2 * 1852 / 3600, rel=1e-15)
    assert knot.propeller.speed_m_s == pytest.approx([k * KNOT_EXACT_M_S for k in (1, 2, 4)])
    assert knot.propeller.speed(3.0) == knot.u0 == knot.entries["u0"].value  # cruise at 3 V
    # the power law u = a V^p through (3 V, 1.04 m/s) and (5 V, 2.08 m/s): p = ln 2 / ln(5/3)
    p = math.log(2) / math.log(5 / 3)
    assert changed(WL3, p1) == {"propeller"}
    assert p1.propeller.speed_m_s[1:] == WL3.propeller.speed_m_s[1:]
    assert p1.propeller.speed_m_s[0] == pytest.approx(1.04 * 3.0**-p, rel=1e-12)
    assert "1.357" in alts["propeller_1v"].alternative  # p = 1.3569 as stated in wl3.toml
    assert WL3 == load_vehicle("wl3")  # the parsed vehicle itself is untouched


@pytest.mark.slow
def test_a_scenario_carries_a_vehicle_record_like_its_name():
    sc = SCENARIOS["sptoc-3v"].with_(sweep=(), disturbance=False, t_step=0.5, duration=12.5)
    by_name, by_record = sc, sc.with_(vehicle=WL3)
    assert by_name.to_dict()["vehicle"] == "wl3"
    assert pickle.loads(pickle.dumps(by_record)) == by_record  # for the worker processes
    a = simulate(by_name, path="reference").metrics()
    assert simulate(by_record, path="reference").metrics() == a
    # through worker processes (the record is pickled there and back), and a variant differs
    rho = next(a for a in variants.vehicle_alternatives(WL3) if a.field == "rho").vehicle
    scs = {"name": by_name, "record": by_record, "rho": by_record.with_(vehicle=rho)}
    res = {k: r.metrics() for k, r in run_many(scs, 2, "fast").items()}
    assert res["record"] == res["name"]
    assert res["rho"]["adjusting_time_s"] != res["name"]["adjusting_time_s"] is not None


def test_run_keys_are_the_runs_inputs():
    runs = paper_runs()
    assert len(set(runs)) == len(runs)  # every run has its own key
    for key, sc in runs.items():
        assert (key.controller, key.volt, key.b_scale, key.T_scale) == (
            sc.controller,
            sc.volt,
            sc.b_scale,
            sc.T_scale,
        )
    k = table8_key("sptoc", 5.0)  # Fig. 17
    assert (k.scenario, k.controller, k.volt) == ("sptoc-5v", "sptoc", 5.0)
    assert runs[k].self_tuning and runs[k].step_deg == 30.0


@pytest.mark.slow
def test_figures_leave_matplotlibs_global_state_alone(tmp_path):
    # rcParams["backend"] is not read: reading it makes matplotlib resolve (import) pyplot
    code = f"""
import sys, matplotlib
def rc():
    return {{k: matplotlib.rcParams[k] for k in matplotlib.rcParams if k != "backend"}}
before = rc()
from sptoc.readings import PAPER
from sptoc.reproduction import figures
from sptoc.vehicle import load_vehicle
assert rc() == before, "import changed rcParams"
inputs = figures.Inputs({{}}, None, load_vehicle("wl3"), PAPER)
plan = [f for f in figures.PLAN if f.stem in ("fig07_rtoc_regions", "fig09_10_memberships")]
drawn = figures.draw(inputs, {str(tmp_path)!r}, plan)
assert [d.stem for d in drawn] == ["fig07_rtoc_regions", "fig09_10_memberships"]
assert rc() == before, "drawing changed rcParams"
assert "matplotlib.pyplot" not in sys.modules
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (tmp_path / "fig07_rtoc_regions.png").is_file()
