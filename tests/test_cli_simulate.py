"""`sptoc simulate`: Table 8 from the CLI, JSON keys, exports, and bad input (exit 2, one line)."""

import json

import pytest

from sptoc.cli import main
from sptoc.paper import paper

KEYS = (
    "adjusting_time_s",
    "overshoot_deg",
    "first_reversal_s",
    "settle_to_rest_s",
    "rudder_effort",
    "rudder_reversals",
)


def run_json(capsys, *argv):
    code = main(["simulate", *argv, "--json", "-", "--quiet"])
    out = capsys.readouterr().out
    assert code == 0
    return json.loads(out)


@pytest.fixture(scope="module")
def table8():
    """Table 8 from the CLI: each named 1/3/5 V scenario with --controller, a 20 s window after
    the step (the step moved to 0.5 s: the vehicle rests exactly at its equilibrium before it)."""
    import contextlib
    import io

    out = {}
    for volt, name in ((1.0, "sptoc-1v"), (3.0, "sptoc-3v"), (5.0, "sptoc-5v")):
        for ctrl in ("mc-adrc", "sptoc"):
            buf = io.StringIO()
            with contextlib.redirect_stdout(buf):
                code = main(
                    [
                        "simulate",
                        "--scenario",
                        name,
                        "--controller",
                        ctrl,
                        "--t-step",
                        "0.5",
                        "--duration",
                        "20.5",
                        "--no-disturbance",
                        "--json",
                        "-",
                        "--quiet",
                    ]
                )
            assert code == 0
            out[ctrl, volt] = json.loads(buf.getvalue())
    return out


@pytest.mark.parametrize("key", sorted(paper().table8))
def test_table8_within_15_percent(table8, key):
    # Table 8 of the paper (adjusting time, 2 %, 30 deg step); overshoot below 0.3 deg.
    doc = table8[key]
    assert doc["adjusting_time_s"] == pytest.approx(paper().table8[key], rel=0.15)
    assert doc["overshoot_deg"] < 0.3


@pytest.mark.parametrize("volt", [1.0, 3.0, 5.0])
def test_sptoc_faster_than_mcadrc(table8, volt):
    assert table8["sptoc", volt]["adjusting_time_s"] < table8["mc-adrc", volt]["adjusting_time_s"]


def test_table8_runs_are_the_papers_cases(table8):
    # 3 V: b~ = b0, T~ = T0 (Fig. 14); 1 V and 5 V: self-tuning (29), (36) (Figs. 16-17)
    for (ctrl, volt), doc in table8.items():
        assert doc["inputs"]["controller"] == ctrl and doc["inputs"]["volt"] == volt
        assert doc["inputs"]["self_tuning"] is (volt != 3.0)
        assert doc["inputs"]["step_deg"] == 30.0


def test_json_keys_and_inputs(capsys):
    doc = run_json(
        capsys, "--plant", "nomoto", "--controller", "toc", "--step", "10", "--duration", "6"
    )
    for k in KEYS:
        assert k in doc
    assert doc["inputs"]["plant"] == "nomoto" and doc["inputs"]["step_deg"] == 10.0
    assert doc["plant_parameters"]["T_s"] > 0


def test_null_metric_with_reason(capsys):
    doc = run_json(capsys, "--controller", "mc-adrc", "--step", "30", "--duration", "2")
    assert doc["adjusting_time_s"] is None
    assert doc["undefined"]["adjusting_time_s"]


def test_sweep_scenario_runs_every_member(capsys, tmp_path):
    doc = run_json(
        capsys,
        "--scenario",
        "mcadrc-perturbed",
        "--t-step",
        "0.5",
        "--duration",
        "3",
        "--no-disturbance",
        "--csv",
        str(tmp_path / "r.csv"),
    )
    scales = [r["inputs"]["b_scale"] for r in doc["runs"]]
    assert scales == [1.0, 0.7, 1.3]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r-1.csv", "r-2.csv", "r-3.csv"]


def test_plot(capsys, tmp_path):
    out = tmp_path / "run.png"
    assert main(["simulate", "--step", "10", "--duration", "3", "--plot", str(out), "--quiet"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv,what",
    [
        (["--scenario", "nope"], "unknown scenario"),
        (["--controller", "pid"], "unknown controller"),
        (["--plant", "tanker"], "unknown plant"),
        (["--step", "0"], "must not be 0"),
        (["--ts", "0"], "--ts: 0 s is outside (0, 10] s"),
        (["--ts", "0.9"], "time constant"),
        (["--volt", "7"], "outside the propeller"),
        (["--speed-kn", "0"], "--speed-kn: 0 kn is outside [0.0194384, 97.1922] kn"),
        (["--reading", "controller_units=grad"], "choose one of"),
    ],
)
def test_bad_input_exits_2_with_one_line(capsys, argv, what):
    code = main(["simulate", *argv, "--duration", "1", "--quiet"])
    err = capsys.readouterr().err
    assert code == 2
    assert what in err
    assert len(err.strip().splitlines()) == 1


def test_the_compiled_path_is_the_default(capsys):
    doc = run_json(capsys, "--scenario", "toc-nomoto", "--t-step", "1", "--duration", "9")
    assert doc["path"] == "fast"


def test_a_large_step_extends_the_run_until_it_settles(capsys):
    # toc-nomoto ends 10 s after its step: a 90 deg step needs longer. The run is extended by
    # the rule of sptoc.runsetup.settle_window_s and says so; its adjusting time lies between
    # two closed-form bounds on T r' + r = K delta, |delta| <= delta_max, from rest: the yaw
    # rate stays below K delta_max, so reaching the 2 % band takes >= 0.98 |step| / (K delta_max);
    # bang-bang to rest takes <= |step| / (K delta_max) + (1 + ln 2) T (TOC is near that optimum).
    import math

    from sptoc.runsetup import build
    from sptoc.scenarios import get_scenario

    doc = run_json(capsys, "--scenario", "toc-nomoto", "--step", "90")
    assert doc["inputs"]["duration"] > 60.0  # the scenario ends at 60 s
    su = build(get_scenario("toc-nomoto"))
    k_delta = su.plant.b_nominal * su.plant.T * su.vehicle.delta_max
    step = math.radians(90.0)
    assert 0.98 * step / k_delta <= doc["adjusting_time_s"]
    assert doc["adjusting_time_s"] <= step / k_delta + (1 + math.log(2)) * su.plant.T


def test_an_extended_run_is_said_on_stderr(capsys):
    assert main(["simulate", "--scenario", "toc-nomoto", "--step", "90", "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "extended from 60 s" in err and "--duration" in err
    assert "undefined" not in err
