"""Sweeps (sptoc.sweep, sptoc.executor, 'sptoc sweep'): a sweep's row is the run's own
simulate() metrics; the same spec gives the same rows on every executor (this process, a local
pool, a Dask LocalCluster); a killed sweep resumes; bad input is exit 2.

The expected numbers are independent calculations: each row is compared with a direct
``simulate()`` of the same scenario, the draws with ``numpy.random.default_rng(seed)``."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sptoc.executor import open_executor
from sptoc.scenarios import get_scenario
from sptoc.simulation import simulate
from sptoc.sweep import SweepSpec, Uniform, run_sweep, tasks

#: a short run (12 s, the step at 1 s, Ts = 5 ms): the sweep's bookkeeping, not the physics
BASE = get_scenario("sptoc-3v").with_(
    sweep=(), t_step=1.0, duration=12.0, ts=0.005, disturbance=False
)
GRID = SweepSpec(BASE, (("controller", ("sptoc", "mc-adrc")), ("step_deg", (10.0, 30.0))))


def test_grid_rows_are_the_runs_own_metrics():
    rows = run_sweep(GRID)
    assert [(r["controller"], r["step_deg"]) for r in rows] == [
        ("sptoc", 10.0),
        ("sptoc", 30.0),
        ("mc-adrc", 10.0),
        ("mc-adrc", 30.0),
    ]
    for r in rows:
        m = simulate(BASE.with_(controller=r["controller"], step_deg=r["step_deg"]), "fast")
        assert r["adjusting_time_s"] == m.metrics()["adjusting_time_s"]
        assert r["overshoot_deg"] == m.metrics()["overshoot_deg"]
        assert "trajectory" not in r


def test_random_draws_follow_the_seed_and_are_shared_by_grid_points():
    spec = SweepSpec(
        BASE, (("controller", ("sptoc", "mc-adrc")),), (Uniform("b_scale", 0.7, 1.3),), 3, 7
    )
    ts = tasks(spec)
    expect = 0.7 + (1.3 - 0.7) * np.random.default_rng(7).random((3, 1))[:, 0]
    got = [dict(t.inputs)["b_scale"] for t in ts]
    assert got == list(expect) + list(expect)
    assert [t.scenario.b_scale for t in ts] == got


def test_local_pool_gives_the_same_rows():
    with open_executor(jobs=2) as ex:
        assert run_sweep(GRID, ex) == run_sweep(GRID)


def test_dask_local_cluster_gives_the_same_rows():
    distributed = pytest.importorskip("distributed", reason="the optional extra sptoc[cluster]")
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    ) as cluster:
        with open_executor(scheduler=cluster.scheduler_address) as ex:
            assert run_sweep(GRID, ex) == run_sweep(GRID)


def _cli(*args, cwd=None):
    return subprocess.run(
        [str(Path(sys.executable).parent / "sptoc"), "sweep", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


SHORT = ["--scenario", "sptoc-3v", "--t-step", "1", "--duration", "12", "--ts", "0.005"]


@pytest.mark.slow
def test_cli_writes_json_and_csv_and_resumes(tmp_path):
    out = tmp_path / "sw"
    args = [*SHORT, "--no-disturbance", "--grid", "step_deg=10,30", "--out", str(out)]
    proc = _cli(*args)
    assert proc.returncode == 0, proc.stderr
    assert "ETA" in proc.stderr
    doc = json.loads((out / "runs.json").read_text())
    rows = doc["runs"]
    assert [r["step_deg"] for r in rows] == [10.0, 30.0]
    assert rows == run_sweep(SweepSpec(BASE, (("step_deg", (10.0, 30.0)),)))
    csv_lines = (out / "runs.csv").read_text().splitlines()
    assert len(csv_lines) == 3 and "adjusting_time_s" in csv_lines[0]
    # a finished sweep run again recomputes nothing: mark a row, it must survive
    doc["runs"][0]["overshoot_deg"] = -1.0
    (out / "runs.json").write_text(json.dumps(doc))
    again = _cli(*args)
    assert again.returncode == 0, again.stderr
    assert "resuming, 2 of 2" in again.stderr
    assert json.loads((out / "runs.json").read_text())["runs"][0]["overshoot_deg"] == -1.0


@pytest.mark.slow
@pytest.mark.parametrize(
    ("extra", "says"),
    [
        (["--grid", "stepp=1,2"], "unknown sweep field 'stepp'"),
        (["--grid", "step_deg="], "empty list"),
        (["--random", "b_scale=uniform:1.3:0.7"], "empty range"),
        (["--random", "b_scale=uniform:0.7:1.3", "--n", "2000000"], "--yes"),
        (["--seed", "1.5"], "not an integer seed"),
        (["--grid", "controller=nope"], "unknown controller"),
        # an unreachable --scheduler: tests/test_cli_contract.py (the message, exit 2, no folder,
        # within the connect timeout; here it waited the same 5 s timeout a second time)
    ],
)
def test_cli_bad_input_exit_2(tmp_path, extra, says):
    proc = _cli(*SHORT, *extra, "--out", str(tmp_path / "o"))
    assert proc.returncode == 2, proc.stderr
    assert says in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "o" / "runs.json").exists()
