"""The CLI contract under bad input, across every command: exit 2, one line on stderr naming the
input, no traceback, and nothing heavy started (every check happens before the work).

The work of each command (the simulation, the OCP solve, the verification suite, the
reproduction, the derivation, the benchmark) is replaced by an alarm: a bad input that reached
it fails the test. Expected messages: the contract of ``sptoc.limits`` (the option, its unit
and its range) and ``sptoc.cli.outputs`` (the path and what is wrong with it). Hypothesis
generates numeric extremes for the main flags; a value is refused if and only if it is outside
its range in ``sptoc.limits.LIMITS`` (or the scenario's own checks refuse it, with a message).
"""

from __future__ import annotations

import importlib
import json
import math
import os
import signal
import subprocess
import sys
import time
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sptoc import limits
from sptoc.cli import main

#: the work of each command; a bad input must never get there
WORK = (
    "sptoc.simulation.simulate",
    "sptoc.verify.optimum.solve_optimum",
    "sptoc.verify.suite.verify",
    "sptoc.verify.gapmap.gap_map",
    "sptoc.reproduction.reproduce.reproduce",
    "sptoc.derivations.build.sections",
    "sptoc.derivations.build.record",
    "sptoc.bench.bench",
    "sptoc.sweep.run_sweep",
)


class Reached(Exception):
    """The command got to its work."""


@pytest.fixture
def alarm(monkeypatch):
    def reached(*args, **kwargs):
        raise Reached

    for target in WORK:  # import them all first: a module imported while a target is patched
        importlib.import_module(target.rpartition(".")[0])  # would keep the alarm for good
    for target in WORK:
        monkeypatch.setattr(target, reached)


def run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def assert_refused(code, out, err, needle):
    assert code == 2, err
    assert out == ""
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    assert needle in err, err


@pytest.fixture
def paths(tmp_path):
    """Placeholders in the cases: {dir} an existing folder, {file} an existing file."""
    (tmp_path / "a-file.json").write_text("{}")
    return {"dir": str(tmp_path), "file": str(tmp_path / "a-file.json")}


#: (argv, what the one-line message must contain); {dir}, {file} are filled in
OUTPUT_PATHS = [
    # derive
    (["derive", "--json", "{dir}"], "--json: {dir}: is a folder"),
    (["derive", "--json", "{dir}/d.txt"], "writes .json files"),
    (["derive", "--json", "/nonexistent/x.json"], "'/nonexistent' does not exist"),
    (["derive", "--json", "/proc/x.json"], "'/proc' is not writable"),
    (["derive", "--check", "--json", "{file}/x.json"], "is not a folder"),
    # nomoto
    (["nomoto", "--json", "{dir}"], "--json: {dir}: is a folder"),
    (["nomoto", "--json", "{dir}/n.csv"], "writes .json files"),
    (["nomoto", "--json", "{dir}/missing/n.json"], "does not exist"),
    # simulate
    (["simulate", "--json", "{dir}"], "--json: {dir}: is a folder"),
    (["simulate", "--csv", "{dir}/r.json"], "--csv: {dir}/r.json: the csv writer writes .csv"),
    (["simulate", "--csv", "{dir}"], "--csv: {dir}: is a folder"),
    (["simulate", "--csv", ""], "empty file name"),
    (["simulate", "--npz", "-"], "--npz: -: a npz file cannot go to stdout"),
    (["simulate", "--npz", "{dir}/r.csv"], "writes .npz files"),
    (["simulate", "--plot", "{dir}/out.txt"], "--plot: {dir}/out.txt: the plot writer writes"),
    (["simulate", "--plot", "-"], "--plot: -: a plot file cannot go to stdout"),
    (["simulate", "--plot", "{dir}/missing/p.png"], "does not exist"),
    (["simulate", "--json", "-", "--csv", "-"], "--json and --csv both ask for stdout"),
    (["simulate", "--scenario", "sptoc-3v", "--csv", "-"], "--csv -: scenario sptoc-3v has 2 runs"),
    # optimum
    (["optimum", "--json", "{dir}/o.txt"], "writes .json files"),
    (["optimum", "--plot", "-"], "--plot: -: a plot file cannot go to stdout"),
    (["optimum", "--plot", "{dir}/o.jpg"], "writes .png, .svg, .pdf files"),
    # verify
    (["verify", "--quick", "--json", "{dir}"], "--json: {dir}: is a folder"),
    (["verify", "--json", "/nonexistent/v.json"], "does not exist"),
    (["verify", "--quick", "--json", "{dir}/v.txt"], "writes .json files"),
    (["verify", "--map", "--out", "{file}"], "--out: {file}: is a file, not a folder"),
    (["verify", "--map", "--out", "/proc/map"], "is not writable"),
    (["verify", "--map", "--out", "{dir}/missing/map"], "does not exist"),
    (["verify", "--map"], "--map writes its files to a folder: give --out DIR"),
    (["verify", "--map", "--json", "{dir}/v.json", "--out", "{dir}"], "give neither --json"),
    # reproduce
    (["reproduce", "--out", "{file}"], "--out: {file}: is a file, not a folder"),
    (["reproduce", "--out", "{dir}/missing/rep"], "does not exist"),
    (["reproduce", "--out", "/proc/rep"], "is not writable"),
    (["reproduce", "--map", "{dir}", "--out", "{dir}/r"], "--map {dir}: no map.json there"),
    (["reproduce", "--out", ""], "empty folder name"),
    # bench
    (["bench", "--json", "{dir}/b.txt"], "writes .json files"),
    (["bench", "--json", "{dir}"], "--json: {dir}: is a folder"),
]

NUMBERS = [
    # nomoto: speeds (m/s and real knots)
    (["nomoto", "--speed-kn", "1e160"], "--speed-kn: 1e+160 kn is outside [0.0194384, 97.1922] kn"),
    (["nomoto", "--speed-kn", "-2"], "--speed-kn: -2 kn is outside"),
    (["nomoto", "--speed-kn", "0"], "--speed-kn: 0 kn is outside"),
    (["nomoto", "--speed-kn", "nan"], "--speed-kn: must be a finite number"),
    (["nomoto", "--speed-kn", "inf"], "--speed-kn: must be a finite number"),
    (["nomoto", "--speed-kn", "two"], "--speed-kn: expected a number, got 'two'"),
    (["nomoto", "--speed-m-s", "0"], "--speed-m-s: 0 m/s is outside [0.01, 50] m/s"),
    (["nomoto", "--speed-m-s", "1e160"], "--speed-m-s: 1e+160 m/s is outside"),
    (["nomoto", "--speed-m-s", "-1"], "--speed-m-s: -1 m/s is outside"),
    # simulate: angles
    (["simulate", "--psi0", "1e300"], "--psi0: 1e+300 deg is outside [-360, 360] deg"),
    (["simulate", "--psi0", "nan"], "--psi0: must be a finite number"),
    (["simulate", "--step", "0"], "the heading step must not be 0 deg"),
    (["simulate", "--step", "360"], "the heading step must not be 0 deg"),
    (["simulate", "--step", "720"], "--step: 720 deg is outside [-360, 360] deg"),
    (["simulate", "--step", "1e308"], "--step: 1e+308 deg is outside"),
    (["simulate", "--dist-deg", "1e3"], "--dist-deg: 1000 deg is outside [-90, 90] deg"),
    # simulate: times and sample counts
    (["simulate", "--ts", "1e-9"], "the run has 3e+10 samples"),
    (["simulate", "--ts", "0"], "--ts: 0 s is outside (0, 10] s"),
    (["simulate", "--ts", "-1"], "--ts: -1 s is outside"),
    (["simulate", "--ts", "0.9"], "larger than the plant's time constant"),
    (["simulate", "--ts", "5e-324"], "samples"),
    (["simulate", "--duration", "0"], "--duration: 0 s is outside (0, 86400] s"),
    (["simulate", "--duration", "1e9"], "--duration: 1e+09 s is outside"),
    (["simulate", "--duration", "inf"], "--duration: must be a finite number"),
    (["simulate", "--duration", "1e4", "--ts", "1e-4"], "the run has 1e+08 samples"),
    (["simulate", "--duration", "200", "--substeps", "1000"], "2e+08 RK4 steps"),
    (["simulate", "--t-step", "-1"], "--t-step: -1 s is outside [0, 86400] s"),
    (["simulate", "--t-step", "30"], "need t_step < duration"),
    (["simulate", "--dist-t", "-5"], "--dist-t: -5 s is outside"),
    (["simulate", "--substeps", "0"], "--substeps: 0 is outside [1, 1000]"),
    (["simulate", "--substeps", "2.5"], "--substeps: expected an integer, got '2.5'"),
    (["simulate", "--substeps", "100000"], "--substeps: 100000 is outside"),
    # simulate: voltage, speed, scales, rudder rate
    (["simulate", "--volt", "7"], "outside the propeller"),
    (["simulate", "--volt", "0"], "--volt: 0 V is outside (0, 100] V"),
    (["simulate", "--volt", "-3"], "--volt: -3 V is outside"),
    (["simulate", "--speed-kn", "1e160"], "--speed-kn: 1e+160 kn is outside"),
    (["simulate", "--b-scale", "0"], "--b-scale: 0 is outside [0.01, 100]"),
    (["simulate", "--T-scale", "-1"], "--T-scale: -1 is outside"),
    (["simulate", "--T-scale", "1e9"], "--T-scale: 1e+09 is outside"),
    (["simulate", "--rudder-rate-max", "0"], "--rudder-rate-max: 0 deg/s is outside"),
    (["simulate", "--rudder-rate-max", "nan"], "--rudder-rate-max: must be a finite number"),
    (["simulate", "--rudder-rate-max", "-10"], "--rudder-rate-max: -10 deg/s is outside"),
    # simulate and sweep: servo and sensors
    (["simulate", "--servo-lag", "-0.1"], "--servo-lag: -0.1 s is outside [0, 100] s"),
    (["simulate", "--servo-lag", "8"], "servo lag = 8 s is longer than 10 T"),
    (["simulate", "--servo-lag", "0.0001"], "shorter than the integration step"),
    (["simulate", "--heading-noise-deg", "-1"], "--heading-noise-deg: -1 deg is outside"),
    (["simulate", "--rate-noise-deg-s", "-1"], "--rate-noise-deg-s: -1 deg/s is outside"),
    (["simulate", "--rate-noise-deg-s", "inf"], "--rate-noise-deg-s: must be a finite number"),
    (["simulate", "--quantisation-deg", "-0.1"], "--quantisation-deg: -0.1 deg is outside"),
    (["simulate", "--delay-samples", "1.5"], "--delay-samples: expected an integer, got '1.5'"),
    (["simulate", "--delay-samples", "-1"], "--delay-samples: -1 samples is outside"),
    (["simulate", "--delay-samples", "30000"], "delay_samples = 30000 is as long as the run"),
    (["simulate", "--seed", "-3"], "--seed: -3 is outside"),
    (["sweep", "--out", "x", "--servo-lag", "-1"], "--servo-lag: -1 s is outside"),
    (["sweep", "--out", "x", "--grid", "delay_samples=1.5"], "expected an integer"),
    (["sweep", "--out", "x", "--grid", "heading_noise_deg=-1"], "heading_noise_deg"),
    # optimum
    (["optimum", "--n", "5"], "--n: 5 intervals is outside [10, 10000] intervals"),
    (["optimum", "--n", "1e9"], "--n: expected an integer, got '1e9'"),
    (["optimum", "--n", "100000"], "--n: 100000 intervals is outside"),
    (["optimum", "--step", "0"], "the heading step must not be 0 deg"),
    (["optimum", "--step", "1e300"], "--step: 1e+300 deg is outside"),
    (["optimum", "--volt", "99"], "outside the propeller"),
    (["optimum", "--speed-m-s", "0"], "--speed-m-s: 0 m/s is outside"),
    # verify
    (["verify", "--n", "0"], "--n: 0 intervals is outside"),
    (["verify", "--n", "abc"], "--n: expected an integer, got 'abc'"),
    (["verify", "--quick", "--n", "10001"], "--n: 10001 intervals is outside"),
    (["verify", "--map", "--jobs", "0", "--out", "{dir}"], "--jobs: 0 processes is outside"),
    (["verify", "--map", "--jobs", "two", "--out", "{dir}"], "--jobs: expected an integer"),
    (["verify", "--map", "--volts", "9", "--out", "{dir}"], "outside the propeller"),
    (["verify", "--map", "--steps", "200", "--out", "{dir}"], "give steps in (0, 180] deg"),
    (["verify", "--map", "--steps", "5,x", "--out", "{dir}"], "--steps '5,x': expected numbers"),
    (["verify", "--map", "--volts", ",", "--out", "{dir}"], "--volts ',': empty list"),
    # reproduce
    (["reproduce", "--jobs", "0"], "--jobs: 0 processes is outside [1, 64] processes"),
    (["reproduce", "--jobs", "1000"], "--jobs: 1000 processes is outside"),
    # bench
    (["bench", "--steps", "10"], "--steps: 10 samples is outside [1000, 1e+07] samples"),
    (["bench", "--steps", "1000000000000"], "--steps: 1e+12 samples is outside"),
    (["bench", "--reference-steps", "-1"], "--reference-steps: -1 samples is outside"),
    (["bench", "--repeats", "0"], "--repeats: 0 runs is outside [1, 100] runs"),
]

#: sweep: the fields, ranges, counts and seeds of the sweep machinery (sptoc.sweep)
SWEEPS = [
    (["sweep", "--out", "{dir}/o", "--grid", "stepp=1,2"], "unknown sweep field 'stepp'"),
    (["sweep", "--out", "{dir}/o", "--random", "stepp=uniform:1:2"], "unknown sweep field"),
    (["sweep", "--out", "{dir}/o", "--grid", "step_deg="], "--grid step_deg=: empty list"),
    (["sweep", "--out", "{dir}/o", "--random", "b_scale=uniform:0.7:0.7"], "empty range"),
    (["sweep", "--out", "{dir}/o", "--random", "b_scale=uniform:1.3:0.7"], "need LO < HI"),
    (["sweep", "--out", "{dir}/o", "--random", "b_scale=normal:1:2"], "expected uniform:LO:HI"),
    (["sweep", "--out", "{dir}/o", "--random", "controller=uniform:1:2"], "only number fields"),
    (
        ["sweep", "--out", "{dir}/o", "--random", "b_scale=uniform:0.7:1.3", "--n", "1000001"],
        "more than 1,000,000: give --yes",
    ),
    (
        ["sweep", "--out", "{dir}/o", "--grid", "step_deg=5,10", "--grid", "volt=1,2,3,4,5"]
        + ["--random", "b_scale=uniform:0.7:1.3", "--n", "100001"],
        "the sweep has 1,000,010 runs",
    ),
    (["sweep", "--out", "{dir}/o", "--seed", "1.5"], "'1.5' is not an integer seed"),
    (["sweep", "--out", "{dir}/o", "--seed", "one"], "'one' is not an integer seed"),
    (["sweep", "--out", "{dir}/o", "--seed", "-1"], "the seed must be >= 0"),
    (["sweep", "--out", "{dir}/o", "--grid", "step_deg=5,0"], "must not be 0 deg"),
    (["sweep", "--out", "{file}"], "--out {file}: is a file, not a folder"),
    (["sweep", "--out", "{dir}/o", "--spec", "{dir}/none.toml"], "cannot read it as TOML"),
]

#: spec files of 'sptoc sweep --spec': (text, what the message must name)
SPEC_FILES = {
    "unknown key": ("scenario = 'sptoc-3v'\nruns = 3\n", "unknown key 'runs'"),
    "unknown field": ("[grid]\nstepp = [1, 2]\n", "unknown sweep field 'stepp'"),
    "empty grid": ("[grid]\nstep_deg = []\n", "--grid step_deg: empty list"),
    "empty range": ("n = 2\n[random]\nT_scale = 'uniform:1.3:1.3'\n", "empty range"),
    "seed": ("seed = 1.5\n[random]\nT_scale = 'uniform:0.7:1.3'\n", "seed must be"),
    "too many": ("n = 2000000\n[random]\nT_scale = 'uniform:0.7:1.3'\n", "give --yes"),
    "not TOML": ("n = = 2\n", "cannot read it as TOML"),
}

NAMES = [
    (["simulate", "--controller", "pid"], "unknown controller 'pid'"),
    (["simulate", "--plant", "tanker"], "unknown plant 'tanker'"),
    (["simulate", "--scenario", "nope"], "unknown scenario 'nope'"),
    (["simulate", "--path", "warp"], "unknown --path 'warp'"),
    (["simulate", "--reading", "x=y"], "--reading 'x=y'"),
    (["optimum", "--metric", "fastest"], "argument --metric: invalid choice: 'fastest'"),
    (["nomoto", "--vehicle", "wl4"], "unknown vehicle 'wl4'"),
    (["verify", "--map", "--plant", "tanker", "--out", "{dir}"], "unknown plant 'tanker'"),
    (["verify", "--map", "--controllers", "pid", "--out", "{dir}"], "unknown controller 'pid'"),
    (["reproduce", "--path", "warp"], "argument --path: invalid choice: 'warp'"),
    (["bench", "--scenario", "nope"], "unknown scenario 'nope'"),
    (["simulate", "--no-such-option"], "unrecognized arguments: --no-such-option"),
    (["teleport"], "invalid choice: 'teleport'"),
]


#: vehicle files: (text of wl3.toml, its replacement, what the message must name)
WL3_TEXT = (resources.files("sptoc.vehicles") / "wl3.toml").read_text(encoding="utf-8")
VEHICLE_FILES = {
    "unit left out": (
        'delta_max = { value = 24.0, unit = "deg",',
        "delta_max = { value = 24.0,",
        "[rudder] delta_max",
    ),
    "bare number": (
        'delta_max = { value = 24.0, unit = "deg", source = "Section IV, delta_max = 24 deg" }',
        "delta_max = 24.0",
        "[rudder] delta_max",
    ),
    "no rudder authority": (
        "N_delta   = { value = 5.554e-3,",
        "N_delta   = { value = 0.0,",
        "[rudder] N_delta",
    ),
    "table out of order": (
        "speed_m_s = [0.52, 1.04, 2.08]",
        "speed_m_s = [1.04, 0.52, 2.08]",
        "[propeller] speed_m_s",
    ),
    "u0 against the table": ("u0 = { value = 1.04,", "u0 = { value = 1.10,", "[speed] u0"),
}


@pytest.mark.parametrize("command", ["nomoto", "simulate", "optimum"])
@pytest.mark.parametrize("case", sorted(VEHICLE_FILES))
def test_bad_vehicle_file_exits_2_naming_the_key(capsys, alarm, tmp_path, command, case):
    old, new, needle = VEHICLE_FILES[case]
    assert old in WL3_TEXT
    path = tmp_path / "bad.toml"
    path.write_text(WL3_TEXT.replace(old, new), encoding="utf-8")
    code, out, err = run(capsys, [command, "--vehicle", str(path)])
    assert_refused(code, out, err, needle)


def _fill(items, paths):
    return [s.format(**paths) for s in items]


@pytest.mark.parametrize(
    "argv,needle",
    OUTPUT_PATHS + NUMBERS + SWEEPS + NAMES,
    ids=lambda x: " ".join(x) if isinstance(x, list) else None,
)
def test_bad_input_exits_2_naming_it_before_the_work(capsys, alarm, paths, argv, needle):
    code, out, err = run(capsys, _fill(argv, paths))
    assert_refused(code, out, err, needle.format(**paths))


@pytest.mark.parametrize("case", sorted(SPEC_FILES))
def test_bad_sweep_spec_file_exits_2_naming_it(capsys, alarm, tmp_path, case):
    text, needle = SPEC_FILES[case]
    spec = tmp_path / "spec.toml"
    spec.write_text(text, encoding="utf-8")
    code, out, err = run(capsys, ["sweep", "--spec", str(spec), "--out", str(tmp_path / "o")])
    assert_refused(code, out, err, needle)
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_an_unreachable_scheduler_is_refused_within_seconds(capsys, alarm, tmp_path):
    """Nothing listens on port 9 (discard) of this machine: the connection is refused and the
    executor gives up after its timeout (sptoc.executor.CONNECT_TIMEOUT_S), before any folder."""
    pytest.importorskip("distributed", reason="the optional extra sptoc[cluster]")
    from sptoc.executor import CONNECT_TIMEOUT_S

    start = time.perf_counter()
    argv = ["sweep", "--scheduler", "tcp://127.0.0.1:9", "--out", str(tmp_path / "o")]
    code, out, err = run(capsys, argv)
    assert_refused(code, out, err, "--scheduler tcp://127.0.0.1:9: no Dask scheduler answers")
    assert time.perf_counter() - start < CONNECT_TIMEOUT_S + 5.0
    assert not (tmp_path / "o").exists()


def test_there_are_at_least_60_bad_inputs_over_every_command():
    cases = OUTPUT_PATHS + NUMBERS + SWEEPS + NAMES
    assert len(cases) + 3 * len(VEHICLE_FILES) >= 60
    commands = {argv[0] for argv, _ in cases}
    assert {"derive", "nomoto", "simulate", "optimum", "verify", "reproduce", "bench"} <= commands
    assert "sweep" in commands


def test_no_folder_is_created_for_a_bad_path(capsys, tmp_path):
    code, _, err = run(capsys, ["nomoto", "--json", str(tmp_path / "a" / "b" / "n.json")])
    assert code == 2 and not (tmp_path / "a").exists()


def test_csv_dash_is_stdout(capsys, tmp_path):
    code, out, _ = run(capsys, ["simulate", "--step", "10", "--duration", "0.5", "--csv", "-"])
    assert code == 0
    header, first = out.splitlines()[:2]
    assert header.startswith("t_s,psi_deg,psi_d_deg") and first.startswith("0,")
    assert not (Path.cwd() / "-").exists()


# -- said aloud: a wrapped step, an undefined metric, a row without a number ------------------


def test_a_wrapped_step_says_the_turn_it_made(capsys):
    argv = ["simulate", "--plant", "nomoto", "--controller", "toc", "--step", "350"]
    code, out, err = run(capsys, [*argv, "--duration", "3", "--json", "-", "--quiet"])
    assert code == 0
    doc = json.loads(out)
    assert doc["inputs"]["step_deg"] == 350.0
    assert doc["turn_deg"] == pytest.approx(-10.0, abs=1e-12)  # 350 deg wraps to -10 deg
    assert "the step of 350 deg is the turn of -10 deg" in err


def test_an_undefined_metric_is_said_with_its_reason_and_the_fix(capsys):
    # TOC on Nomoto: a 90 deg turn takes about 9 s (closed form, tests/test_verify_ocp.py);
    # 2.5 s after the step it has not settled, so the adjusting time is undefined
    argv = ["simulate", "--scenario", "toc-nomoto", "--step", "90", "--t-step", "0.5"]
    code, out, err = run(capsys, [*argv, "--duration", "3", "--json", "-", "--quiet"])
    assert code == 0  # data, not a failure
    doc = json.loads(out)
    assert doc["adjusting_time_s"] is None
    assert "adjusting_time_s is undefined (null)" in err
    assert "lengthen the run (--duration, now 3 s)" in err


def test_verify_names_every_row_without_a_number(capsys, monkeypatch):
    # a stand-in for the suite with one row that never keeps the band (as RTOC does on WL-3)
    row = {"plant": "wl3", "volt": 3.0, "step_deg": 30.0, "metric": "adjusting"}
    rows = [
        {**row, "controller": "sptoc", "ratio": 1.2, "note": ""},
        {**row, "controller": "rtoc", "ratio": None, "note": "never keeps the band within the run"},
    ]
    fake = {"rows": rows, "optima": [], "failures": [], "ok": True}
    monkeypatch.setattr("sptoc.verify.suite.verify", lambda *a, **k: dict(fake))
    code, _, err = run(capsys, ["verify", "--quick", "--quiet"])
    assert code == 0  # a controller that never keeps the band is data
    assert "no number: wl3 3 V 30 deg rtoc adjusting: never keeps the band within the run" in err
    assert "2 rows (1 without a number, listed above)" in err


# -- Ctrl-C: exit 130, one line, old outputs kept, nothing left behind ------------------------


def _interrupt(*args, **kwargs):
    raise KeyboardInterrupt


def test_ctrl_c_exits_130_with_one_line(capsys, monkeypatch, tmp_path):
    dest = tmp_path / "r.json"
    dest.write_text("old")
    monkeypatch.setattr("sptoc.simulation.simulate", _interrupt)
    code, out, err = run(capsys, ["simulate", "--json", str(dest)])
    assert code == 130 and out == ""
    assert err == "sptoc simulate: interrupted\n"
    assert dest.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["r.json"]


def test_ctrl_c_in_reproduce_leaves_the_folder_as_it_was(capsys, monkeypatch, tmp_path):
    out_dir = tmp_path / "rep"
    out_dir.mkdir()
    (out_dir / "report.md").write_text("old")

    def half_then_interrupt(staging, **kwargs):
        (Path(staging) / "report.md").write_text("half")
        raise KeyboardInterrupt

    monkeypatch.setattr("sptoc.reproduction.reproduce.reproduce", half_then_interrupt)
    monkeypatch.setattr("sptoc.derivations.build.record", lambda: {})
    code, _, err = run(capsys, ["reproduce", "--no-optimum", "--out", str(out_dir)])
    assert code == 130 and err == "sptoc reproduce: interrupted\n"
    assert (out_dir / "report.md").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # the staging folder is gone


def test_ctrl_c_on_a_real_process(tmp_path):
    """SIGINT to a running `sptoc simulate`: exit 130, one line, no traceback, no JSON file, and
    its temporary folder (TMPDIR) left empty."""
    exe = Path(sys.executable).with_name("sptoc")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    dest = tmp_path / "r.json"
    proc = subprocess.Popen(
        [str(exe), "simulate", "--duration", "300", "--json", str(dest)],
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "TMPDIR": str(tmp)},
    )
    first = proc.stderr.readline()  # the first progress line: the run has started
    assert "sptoc simulate:" in first and "%" in first
    proc.send_signal(signal.SIGINT)
    rest = proc.stderr.read()
    assert proc.wait(timeout=60) == 130
    assert rest.strip().splitlines()[-1] == "sptoc simulate: interrupted"
    assert "Traceback" not in rest
    assert not dest.exists() and list(tmp.iterdir()) == []


# -- Hypothesis: numeric extremes of the main flags -------------------------------------------

#: option -> its range in sptoc.limits, with the other options of the command
FLAGS = {
    "--speed-kn": ("speed_kn", ["nomoto"]),
    "--speed-m-s": ("speed_m_s", ["nomoto"]),
    "--step": ("step_deg", ["simulate"]),
    "--psi0": ("heading_deg", ["simulate"]),
    "--ts": ("ts", ["simulate"]),
    "--duration": ("duration", ["simulate"]),
    "--volt": ("volt", ["simulate"]),
    "--b-scale": ("model_scale", ["simulate"]),
    "--T-scale": ("model_scale", ["simulate"]),
}

EXTREMES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 5e-324, 1e-300, 1e300, 1e160, -1e160, 1.7976931348623157e308]),
    st.floats(min_value=-1e3, max_value=1e3),
)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(flag=st.sampled_from(sorted(FLAGS)), value=EXTREMES)
def test_numeric_extremes_are_refused_iff_out_of_range(capsys, alarm, flag, value):
    key, command = FLAGS[flag]
    rng = limits.LIMITS[key]
    text = repr(value)
    try:
        code, out, err = run(capsys, [*command, flag, text, "--json", "-"])
    except Reached:  # accepted, the work would start: only a value in its range
        capsys.readouterr()
        assert math.isfinite(value) and rng.contains(value)
        return
    if not (math.isfinite(value) and rng.contains(value)):
        assert_refused(code, out, err, f"argument {flag}:")
        assert rng.text() in err
    elif code == 2:  # in range, refused by the scenario's own checks (Ts > T, the propeller...)
        assert_refused(code, out, err, "error:")
    else:  # nomoto runs: finite numbers
        assert code == 0 and "Traceback" not in err
        assert all(math.isfinite(v) for v in json.loads(out).values() if isinstance(v, float))
