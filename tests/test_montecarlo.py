"""The Monte-Carlo study (sptoc.verify.montecarlo, 'sptoc sweep --spec montecarlo --report').

The bundled spec is checked against the study it claims (every registered controller, 1000
draws each, b~ and T~ uniform in +-30 %, the step on whole degrees 5..90, the disturbance's
onset after the settle window of sptoc.runsetup.settle_window_s for the largest step). A reduced
study (10 draws, 2 controllers, steps of 29 or 30 deg: two certified optima) runs through the
CLI: each of its rows equals a direct simulate() of the same draws (numpy.random.default_rng of
the seed, as the sweep draws them), each ratio is that run's adjusting time over the optimum of
its step and no controller beats the optimum (ratio >= 1 - RATIO_TOL, the gap table's bound).
"""

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sptoc import registry
from sptoc.errors import InputError
from sptoc.metrics import BAND
from sptoc.runsetup import build, settle_window_s
from sptoc.simulation import simulate
from sptoc.sweep import SweepSpec, Uniform, spec_from_toml, tasks
from sptoc.verify.gap import RATIO_TOL
from sptoc.verify.montecarlo import (
    MAX_OPTIMA,
    NEVER_SETTLES,
    OVERSHOOTS,
    check,
    known_optima,
    montecarlo,
    montecarlo_spec,
)


def test_the_bundled_spec_is_the_study():
    spec = montecarlo_spec()
    assert spec.grid == (("controller", tuple(registry.CONTROLLERS)),)
    assert spec.n >= 1000
    draws = {u.field: u for u in spec.random}
    assert draws["b_scale"] == Uniform("b_scale", 0.7, 1.3)
    assert draws["T_scale"] == Uniform("T_scale", 0.7, 1.3)
    assert draws["step_deg"] == Uniform("step_deg", 5.0, 90.0, integers=True)
    onset = draws["dist_t"]
    base = spec.base
    assert base.disturbance and base.plant == "wl3" and base.volt == 3.0
    assert not base.self_tuning and base.b_scale == base.T_scale == 1.0
    window = settle_window_s(build(base.with_(step_deg=90.0)))
    assert onset.lo >= base.t_step + window
    assert base.duration > onset.hi
    assert len(check(spec)) == 86  # one optimum per whole degree 5..90


def test_a_continuous_step_is_refused_before_any_work():
    spec = montecarlo_spec(n=MAX_OPTIMA + 1)
    cont = SweepSpec(spec.base, spec.grid, (Uniform("step_deg", 5.0, 90.0),), spec.n, spec.seed)
    with pytest.raises(InputError, match="integers:LO:HI"):
        check(cont)


def test_integer_draws_are_whole_and_follow_the_seed():
    u = Uniform.parse("step_deg", "integers:5:90")
    x = np.random.default_rng(3).random(2000)
    got = u.draw(x)
    assert np.array_equal(got, 5.0 + np.floor(86.0 * x))
    assert set(got) == set(np.arange(5.0, 91.0))  # every whole degree, none outside


REDUCED = """\
scenario = "sptoc-3v"
n = 10
seed = 4
[base]
t_step = 1.0
duration = 85.0
disturbance = true
[grid]
controller = ["mc-adrc", "sptoc"]
[random]
b_scale = "uniform:0.7:1.3"
T_scale = "uniform:0.7:1.3"
step_deg = "integers:29:30"
dist_t = "uniform:64:74"
"""


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("mc")
    (tmp / "mc.toml").write_text(REDUCED, encoding="utf-8")
    exe = Path(sys.executable).parent / "sptoc"
    cmd = [str(exe), "sweep", "--spec", str(tmp / "mc.toml"), "--report", "--jobs", "2"]
    proc = subprocess.run(
        [*cmd, "--out", str(tmp / "out"), "--quiet"], capture_output=True, text=True, timeout=900
    )
    assert proc.returncode == 0, proc.stderr
    return tmp, proc


@pytest.mark.slow
def test_reduced_study_rows_are_direct_simulations_of_the_same_draws(reduced):
    tmp, proc = reduced
    doc = json.loads((tmp / "out" / "montecarlo.json").read_text())
    spec = spec_from_toml(tmp / "mc.toml")
    u = np.random.default_rng(4).random((10, 4))
    assert len(doc["runs"]) == 20
    optimal = {o["step_deg"]: o["optimal_s"] for o in doc["optima"]}
    assert sorted(optimal) == sorted({29.0 + np.floor(2.0 * x) for x in u[:, 2]})
    for row, task in zip(doc["runs"], tasks(spec), strict=True):
        i = row["run"] % 10
        assert row["controller"] == ("mc-adrc", "sptoc")[row["run"] // 10]
        assert row["b_scale"] == 0.7 + (1.3 - 0.7) * u[i, 0]
        assert row["T_scale"] == 0.7 + (1.3 - 0.7) * u[i, 1]
        assert row["step_deg"] == 29.0 + np.floor(2.0 * u[i, 2])
        assert row["dist_t"] == 64.0 + (74.0 - 64.0) * u[i, 3]
        m = simulate(task.scenario, "fast").metrics()
        assert row["adjusting_time_s"] == m["adjusting_time_s"]
        assert row["overshoot_deg"] == m["overshoot_deg"]
        assert row["disturbance_peak_deg"] == m["disturbance_peak_deg"]
        assert row["ratio"] == m["adjusting_time_s"] / optimal[row["step_deg"]]
        assert row["ratio"] >= 1.0 - RATIO_TOL
        band = BAND * row["step_deg"]
        assert row["failure"] == ("" if row["overshoot_deg"] <= band else OVERSHOOTS)
    assert all(o["certified"] for o in doc["optima"])
    assert doc["ok"] and not doc["failures"]
    for stem in ("montecarlo_cdf", "montecarlo_model_error"):
        assert (tmp / "out" / f"{stem}.png").stat().st_size > 0
    assert "sptoc" in proc.stderr and "ratio med" in proc.stderr


@pytest.mark.slow
def test_stats_are_those_of_the_rows_and_a_report_again_solves_nothing(reduced):
    tmp, _ = reduced
    out = tmp / "out"
    doc = json.loads((out / "montecarlo.json").read_text())
    spec = spec_from_toml(tmp / "mc.toml")
    rows = json.loads((out / "runs.json").read_text())["runs"]
    known = known_optima(out / "montecarlo.json", spec)
    assert len(known) == len(doc["optima"])
    mc = montecarlo(spec, rows=rows, known=known)
    assert mc.optima_s < 1.0  # nothing solved: every optimum was known
    assert mc.as_json()["runs"] == doc["runs"]
    for st in mc.stats:
        mine = [r for r in doc["runs"] if r["controller"] == st.controller]
        ratios = [r["ratio"] for r in mine if r["ratio"] is not None]
        assert st.runs == len(mine) == 10
        assert st.ratio.median == float(np.median(ratios))
        assert st.ratio.worst == max(ratios)
        assert st.overshoot_deg.worst == max(r["overshoot_deg"] for r in mine)
        assert st.failures == sum(r["failure"] in (NEVER_SETTLES, OVERSHOOTS) for r in mine)


@pytest.mark.slow
def test_reproduce_shows_the_study_of_a_folder(reduced, tmp_path):
    """reproduce --montecarlo DIR: the study read back is the one written (as_json round trip),
    its summary and table are its statistics, its figures drawn again; nothing is solved."""
    from sptoc.reproduction.markdown import montecarlo_markdown
    from sptoc.reproduction.montecarlo import read_study, summary
    from sptoc.verify.montecarlo import MonteCarlo

    tmp, _ = reduced
    doc = json.loads((tmp / "out" / "montecarlo.json").read_text())
    assert json.loads(json.dumps(MonteCarlo.from_json(doc).as_json())) == doc
    s = summary(tmp_path, tmp / "out")
    assert s.draws == 10 and s.seed == 4 and s.optima == len(doc["optima"])
    assert [st.controller for st in s.stats] == ["mc-adrc", "sptoc"]
    assert s.stats == list(read_study(tmp / "out").stats) and s.failures == []
    assert sorted(s.figures) == sorted(
        f"{stem}.{ext}"
        for stem in ("montecarlo_cdf", "montecarlo_model_error")
        for ext in ("png", "svg")
    )
    text = "\n".join(montecarlo_markdown(s))
    sptoc = next(st for st in s.stats if st.controller == "sptoc")
    assert f"| SPTOC | 10 | {sptoc.failures} (" in text
    assert f"{sptoc.ratio.median:.3f}, {sptoc.ratio.p95:.3f}, {sptoc.ratio.worst:.3f}" in text
    # the full study runs every registered controller: each row under its display name (the
    # paper's acronyms, sptoc.registry), none under its raw name
    every = dataclasses.replace(
        s, stats=[dataclasses.replace(sptoc, controller=c) for c in registry.CONTROLLERS]
    )
    rows = [line.split(" | ")[0] for line in montecarlo_markdown(every) if line.startswith("| ")]
    assert rows[1:] == ["| TOC", "| RTOC", "| MC-ADRC", "| SPTOC", "| SYTOC"]


@pytest.mark.parametrize(
    "make,message",
    [
        (lambda d: None, "no montecarlo.json there"),
        (lambda d: (d / "montecarlo.json").write_text("{}"), "not a Monte-Carlo study"),
    ],
    ids=["missing", "not-a-study"],
)
def test_reproduce_refuses_a_bad_study_folder_before_the_run(tmp_path, make, message, capsys):
    from sptoc.cli import main

    make(tmp_path)
    assert main(["reproduce", "--out", str(tmp_path / "o"), "--montecarlo", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o").exists()
