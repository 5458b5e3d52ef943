"""The C export of a controller step (sptoc.export, ``sptoc export --lang c``).

The exported C is the Python controller's step traced on CasADi symbols and printed by CasADi,
so it must give the Python controller's rudder at every sample. The reference is the Python
controller itself, run in the same closed loop: WL-3 at 3 V, the 30 deg step of Sec. IV-C with
the disturbance (scenario sptoc-3v, shortened), once with the Python step and once with the
compiled C step in its place (through ctypes). The two loops are independent, so any difference
of the rudder would also move the plant; 1e-12 rad allows rounding only (a wrong parameter or a
missed term moves the rudder by far more than that on the first sample that uses it).
Without a C compiler the tests that compile are skipped; the export itself needs none.
"""

import json
from dataclasses import replace

import numpy as np
import pytest

from sptoc.ccompiler import CFLAGS, compiler
from sptoc.cli import main
from sptoc.controllers import SPTOC
from sptoc.export import design_controller, export_c
from sptoc.export.c import field_name, prefix_of
from sptoc.export.native import NativeStep, build
from sptoc.export.step import _ranges, cited_equations, trace_step
from sptoc.scenarios import SCENARIOS
from sptoc.simulation import build as build_setup
from sptoc.simulation import run_reference
from sptoc.vehicle import load_vehicle

CONTROLLERS = ("toc", "rtoc", "mc-adrc", "sptoc", "sytoc")
MARINER_U0 = load_vehicle("mariner").u0
TOL_RAD = 1e-12
needs_cc = pytest.mark.skipif(
    compiler() is None, reason="no C compiler (cc or gcc) on PATH: the exported C is not compiled"
)


def loop(controller="sptoc", **kw):
    """sptoc-3v shortened: 30 deg step at 1 s, the disturbance from 8 s, end at 11 s."""
    short = {"t_step": 1.0, "dist_t": 8.0, "duration": 11.0, **kw}
    return build_setup(SCENARIOS["sptoc-3v"].with_(sweep=(), controller=controller, **short))


def native(su, tmp_path):
    ex = export_c(su.controller, su.vehicle)
    lib, diagnostics = build(ex.files, tmp_path)
    return NativeStep(lib, ex.traced), diagnostics


def assert_same_loop(su, tmp_path):
    step, diagnostics = native(su, tmp_path)
    assert {"-std=c99", "-Wall", "-Wextra", "-pedantic"} <= set(CFLAGS)
    assert diagnostics == "", diagnostics  # warning-free under those flags
    ref = run_reference(su)
    res = run_reference(replace(su, controller=step))
    assert res.delta.shape == ref.delta.shape == (su.n + 1,)
    assert np.max(np.abs(res.delta - ref.delta)) <= TOL_RAD
    for name, sig in ref.signals.items():
        assert np.max(np.abs(res.signals[name] - sig)) <= TOL_RAD * max(1.0, np.max(np.abs(sig)))
    return ref


@pytest.mark.slow
@needs_cc
@pytest.mark.parametrize("controller", CONTROLLERS)
def test_c_step_drives_the_closed_loop_as_the_python_step(controller, tmp_path):
    ref = assert_same_loop(loop(controller), tmp_path)
    # the run holds the step response and the disturbance (the rudder moves in both)
    k_dist = int(round(8.0 / 1e-3))
    assert np.ptp(ref.delta[: k_dist - 1]) > np.radians(20.0)
    assert np.ptp(ref.delta[k_dist:]) > 0.0


@pytest.mark.slow
@needs_cc
@pytest.mark.parametrize(
    "kw",
    [
        {"volt": 5.0, "self_tuning": True},  # scheduled on the measured speed (29), (36)
        {"readings": SCENARIOS["sptoc-3v"].readings.with_(controller_units="deg")},
        # another vehicle: the Mariner at its 15 kn, Ts = 50 ms, 60 s of its 30 deg turn
        {
            "vehicle": "mariner",
            "speed_m_s": MARINER_U0,
            "ts": 0.05,
            "dist_t": 40.0,
            "duration": 61.0,
        },
    ],
    ids=["self-tuning-5v", "degrees", "mariner"],
)
def test_c_step_matches_in_the_other_designs(kw, tmp_path):
    assert_same_loop(loop("sptoc", **kw), tmp_path)


@pytest.mark.slow
@needs_cc
def test_parameters_are_read_from_the_struct(tmp_path):
    """One build, another gamma in the struct: the rudder of a Python SPTOC built with it."""
    su = loop("sptoc")
    step, _ = native(su, tmp_path)
    step.params.gamma = 7.5
    other = replace(su, controller=SPTOC(su.controller.design, gamma=7.5))
    ref = run_reference(other)
    res = run_reference(replace(other, controller=step))
    assert np.max(np.abs(res.delta - ref.delta)) <= TOL_RAD
    assert np.max(np.abs(ref.delta - run_reference(su).delta)) > 1e-3  # gamma matters


def test_parameters_are_the_numbers_the_step_reads():
    fixed = trace_step(loop("sptoc").controller)
    tuned = trace_step(loop("sptoc", volt=5.0, self_tuning=True).controller)
    # at u0 the schedule (29) and r_max (36) are computed once: K0, T0, u0 are not read
    assert "_fixed.kp" in fixed.param_names and "design.K0" not in fixed.param_names
    assert "_r_max_fixed" in fixed.param_names and "r_max0" not in fixed.param_names
    # scheduled on the measured speed: the design numbers are read, the fixed values are None
    assert {"design.K0", "design.T0", "design.u0", "r_max0"} <= set(tuned.param_names)
    ctrl = loop("sptoc").controller
    values = dict(zip(fixed.param_names, fixed.param_values, strict=True))
    assert values["_fixed.kp"] == ctrl._fixed.kp and values["gamma"] == ctrl.gamma
    assert values["observer.gains.beta1"] == 6.0  # Table 6


def test_cited_equations_come_from_the_docstrings():
    assert _ranges([22, 23, 25, 29, 30, 31]) == "(22), (23), (25), (29)-(31)"
    assert cited_equations(type(loop("toc").controller)) == "(6), (17), (39)"
    sptoc = cited_equations(SPTOC)
    for eq in ("(22)", "(23)", "(29)"):  # MC-RESO, compensation, self-tuning
        assert eq in sptoc
    assert "(33)-(37)" in sptoc  # the soft switch


def test_export_writes_the_files_without_a_compiler(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", "")  # no compiler to be found: export only writes text
    out = tmp_path / "c"
    args = ["export", "--controller", "mc-adrc", "--lang", "c", "--out", str(out), "--json", "-"]
    assert main(args) == 0
    res = json.loads(capsys.readouterr().out)
    assert res["files"] == [str(out / "sptoc_mc_adrc.h"), str(out / "sptoc_mc_adrc.c")]
    assert res["state"] == ["psi_prev", "r_hat", "f_hat"] and res["signals"] == ["r_hat", "f_hat"]
    header = (out / "sptoc_mc_adrc.h").read_text()
    source = (out / "sptoc_mc_adrc.c").read_text()
    for name in ("sptoc_mc_adrc_state", "sptoc_mc_adrc_params", "sptoc_mc_adrc_step("):
        assert name in header
    for field in res["parameters"]:
        assert f"double {field};" in header and f"p->{field} = " in source
    assert "malloc" not in source and "Equations (22)" in header
    assert "WL-3" in header and "u0 = 1.04 m/s" in header
    # the same design gives the same bytes
    assert main(["export", "--controller", "mc-adrc", "--lang", "c", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "sptoc_mc_adrc.c").read_text() == source


def test_every_exported_field_is_a_c_identifier():
    for name in CONTROLLERS:
        ctrl, _ = design_controller(name, "wl3")
        tr = trace_step(ctrl)
        assert prefix_of(name).isidentifier()
        for n in tr.param_names:
            assert field_name(n).isidentifier(), n


@pytest.mark.parametrize(
    "args, message",
    [
        (["--controller", "pid"], "unknown controller 'pid'"),
        (["--controller", "toc", "--ts", "2"], "choose a smaller --ts"),
        (["--controller", "toc", "--vehicle", "nowhere.toml"], "unknown vehicle"),
    ],
)
def test_export_rejects_bad_input(args, message, tmp_path, capsys):
    assert main(["export", *args, "--lang", "c", "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_export_refuses_a_file_as_out_dir(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("")
    assert main(["export", "--controller", "toc", "--lang", "c", "--out", str(f)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err


@pytest.mark.slow
def test_bench_times_both_steps_on_the_same_inputs():
    from sptoc.bench import step_times

    res = step_times(loop("sptoc"), repeats=1)
    assert res["python_step_us"] > 0.0
    if compiler() is None:
        assert res["c_step_us"] is None
        return
    assert 0.0 < res["c_step_us"] and res["c_step_samples"] > 10_000
    assert res["c_step_ratio"] == pytest.approx(res["python_step_us"] / res["c_step_us"])
    assert res["c_step_max_rudder_diff_rad"] <= TOL_RAD
