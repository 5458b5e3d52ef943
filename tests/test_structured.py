"""The switching-time solver (verify/structured.py) against the direct method and closed forms.

What is expected and why:
- Nomoto plant, rest-to-rest, ideal rudder, from the guess's one-switch manoeuvre: the closed
  form ``toc_times`` (generated from derivations/toc.py) to 1e-8 relative, the bound the direct
  method's own ``closed_form_tf`` check uses for RK4 on bang arcs with the switch placed
  exactly; and the direct method's refined optimum (the same discrete problem) to 1e-7.
- Rate-limited rudder (10 deg/s), rest: the closed-form-in-arcs shooting
  ``verify.adjusting.rate_limited_rest`` (no transcription, no IPOPT) to 1e-8, and the direct
  method to 1e-7.
- The costates by the discrete adjoint are the direct method's NLP multipliers: the same
  discrete problem, so the certificate's values agree (relative 1e-4 on the checks that are
  residuals, each ~1e-9 and rounding-limited).
- WL-3, adjusting (the gap map's cells, steps and voltages as verify/gapmap.py poses them),
  each cell started from its certified neighbour's optimum: the optimal time equals the
  direct method's to 1e-7 relative and the optimum is certified (slow: a few cells); chained
  along steps (3 V, 30 -> 45 -> 60 deg) where the arc sequence changes (a reversal before the
  band at 30 deg, none at 45 and 60 deg: the baseline map's switch times) the certificate
  refuses the old arcs and the direct method runs, and the next step is structured again.
- A duration that moves across the substep rule's boundary is re-solved with the solution's
  substeps, the direct method's (WL-3 3 V rest, 50 -> 60 deg).
- The mixed constraint's multipliers on a lagged, rate-limited rudder's free intervals (the check
  ``mixed_constraint_multiplier`` of the lagged rudder's checks, verify/rudders/lag.py): they
  hold on an optimum and fail when a multiplier is put where the command is off its bound
  (complementarity).
- A servo lag without a rate limit (rest, Nomoto): the closed-form-in-arcs shooting
  ``verify.adjusting.lagged_rest`` to 1e-8 and the direct method to 1e-7.
- Bad input: an unknown method, ``structured`` with no arc sequence (also the gap map's, whose
  chains' first cells have none): InputError, before work.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.laws.toc import toc_times
from sptoc.ops import FLOAT
from sptoc.scenarios import Scenario
from sptoc.units import rad
from sptoc.verify import structured as st
from sptoc.verify.adjusting import lagged_rest, rate_limited_rest
from sptoc.verify.certificate import Evaluated
from sptoc.verify.gap import Case
from sptoc.verify.gapmap import SETTINGS, solve_cell
from sptoc.verify.model import nomoto_model
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.rudders.lag import MIXED_TOL, mixed_constraint_multipliers
from sptoc.verify.rudders.rate import rate_limited
from sptoc.verify.scenario import model_from_scenario

K, T, DM, STEP = 0.5, 0.7, rad(35.0), rad(30.0)


def nomoto(rate=None):
    model = nomoto_model(K, T, DM, STEP)
    return model if rate is None else rate_limited(model, rad(rate))


def rel(a, b):
    return abs(a - b) / abs(b)


def test_ideal_rest_from_the_guess_is_the_closed_form():
    model = nomoto()
    opt = st.solve_structured(model, "rest", st.from_guess(model, "rest"))
    t_s, t_f = (float(v) for v in toc_times(FLOAT, STEP, K, T, DM))
    assert rel(opt.tf, t_f) <= 1e-8
    assert rel(opt.switch_times[0], t_s) <= 1e-8
    assert opt.ok and opt.direct is None
    assert rel(opt.tf, solve_optimum(model, "rest").tf) <= 1e-7


def test_rate_limited_rest_from_the_guess_is_the_closed_form_shooting():
    model = nomoto(10.0)
    opt = st.solve_structured(model, "rest", st.from_guess(model, "rest"))
    corners, t_f = rate_limited_rest(model)[:2]
    assert rel(opt.tf, t_f) <= 1e-8
    assert len(opt.switch_times) == len(corners)
    assert opt.ok
    assert rel(opt.tf, solve_optimum(model, "rest").tf) <= 1e-7


def test_the_adjoint_costates_give_the_direct_methods_certificate():
    model = nomoto()
    direct = solve_optimum(model, "rest")
    opt = st.solve_structured(model, "rest", st.from_optimum(model, "rest", direct))
    for name in ("hamiltonian_zero", "switching_function_at_switches", "costates_11"):
        assert rel(opt.certificate[name].value, direct.certificate[name].value) <= 1e-4, name
    assert "direct_vs_refined" not in opt.certificate


def test_auto_without_a_start_is_the_direct_method():
    model = nomoto()
    solved = st.solve(model, "rest", "auto")
    assert solved.method == "direct" and solved.reason is None
    assert solved.optimum.tf == solve_optimum(model, "rest").tf


@pytest.mark.slow
def test_a_structure_that_does_not_hold_falls_back_to_the_direct_method():
    # the 1000 deg/s rudder's optimum is + =+ - =- + (five arcs); started from the 10 deg/s
    # optimum's four arcs (+ =+ - +) the structure cannot end at rest: the direct method runs
    fast = nomoto(1000.0)
    start = solve_optimum(nomoto(10.0), "rest")
    solved = st.solve(fast, "rest", "auto", start=start)
    assert solved.method == "direct"
    assert solved.reason.startswith("structured solve fell back")
    assert solved.optimum.tf == solve_optimum(fast, "rest").tf


@pytest.mark.slow
def test_a_servo_lag_without_a_rate_limit_from_a_neighbour_is_the_closed_form_shooting():
    # Nomoto 3 V rest with T_s = 0.05 s, 30 -> 40 deg: the command bang-bang, every arc on the
    # lag's step; against the closed-form-in-arcs shooting verify.adjusting.lagged_rest (1e-8,
    # the direct method's closed_form_tf bound for rest) and the direct method (1e-7)
    def lagged(step):
        scenario = Scenario(plant="nomoto", step_deg=step, volt=3.0, servo_lag_s=0.05)
        return model_from_scenario(scenario)

    start = solve_optimum(lagged(30.0), "rest")
    model = lagged(40.0)
    opt = st.solve_structured(model, "rest", st.from_optimum(model, "rest", start))
    assert opt.ok and "command_side" in opt.certificate
    assert rel(opt.tf, lagged_rest(model)[1]) <= 1e-8
    assert rel(opt.tf, solve_optimum(model, "rest").tf) <= 1e-7


@pytest.mark.parametrize("method", ["fast", "", "Direct"])
def test_an_unknown_method_is_refused(method):
    with pytest.raises(InputError, match="--method"):
        st.solve(nomoto(), "rest", method)


def test_structured_needs_an_arc_sequence():
    with pytest.raises(InputError, match="arc sequence"):
        st.solve(nomoto(), "adjusting", "structured")


@pytest.mark.slow
@pytest.mark.parametrize("step", [30.0])
def test_wl3_adjusting_cells_chained_agree_with_the_direct_method(step):
    # the direct chain as the gap map runs it (each direct solve warm-started from the previous
    # voltage's), the structured one from the previous voltage's structured optimum
    record, warm = solve_cell(Case("wl3", 1.0, step))
    assert record.certified
    prev = warm
    for volt in (2.0, 3.0):
        direct, warm = solve_cell(Case("wl3", volt, step), warm=warm)
        model = model_from_scenario(Case("wl3", volt, step).scenario())
        structure = st.from_optimum(model, "adjusting", prev)
        opt = st.solve_structured(model, "adjusting", structure, settings=SETTINGS)
        assert opt.ok and direct.certified
        assert rel(opt.tf, direct.tf_s) <= 1e-7
        assert math.isclose(opt.switch_times[0], direct.switch_times_s[0], rel_tol=1e-6)
        prev = opt


@pytest.mark.slow
def test_wl3_adjusting_chained_along_steps_falls_back_where_the_structure_changes():
    # 3 V, 30 -> 45 -> 60 deg (the map's steps): 30 deg reverses the rudder before the band, 45
    # and 60 deg do not (the baseline's switch times: one, none, none). From 30 deg the arcs do
    # not carry the 45 deg optimum: the certificate refuses it and the direct method runs; from
    # 45 deg the 60 deg optimum is structured and agrees with the direct method
    models = {s: model_from_scenario(Case("wl3", 3.0, s).scenario()) for s in (30.0, 45.0, 60.0)}
    prev = solve_optimum(models[30.0], "adjusting", settings=SETTINGS)
    at45 = st.solve(models[45.0], "adjusting", "auto", prev, settings=SETTINGS)
    assert at45.method == "direct" and "switching_sign" in at45.reason
    assert at45.optimum.ok and at45.optimum.switch_times == []
    at60 = st.solve(models[60.0], "adjusting", "auto", at45.optimum, settings=SETTINGS)
    direct = solve_optimum(models[60.0], "adjusting", settings=SETTINGS)
    assert at60.method == "structured" and at60.reason is None and at60.optimum.ok
    assert rel(at60.optimum.tf, direct.tf) <= 1e-7


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["optimum", "--plant", "nomoto", "--method", "fast"], "unknown --method 'fast'"),
        (
            ["optimum", "--plant", "nomoto", "--metric", "adjusting", "--method", "structured"],
            "needs an arc sequence",
        ),
        (["verify", "--map", "--method", "fast", "--out", "MAP"], "unknown --method 'fast'"),
        (["verify", "--map", "--method", "structured", "--out", "MAP"], "use --method auto"),
        (["verify", "--quick", "--method", "auto"], "give it with --map"),
    ],
)
def test_the_cli_refuses_a_bad_method_with_exit_2(capsys, tmp_path, argv, needle):
    argv = [str(tmp_path / a) if a == "MAP" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err
    assert not (tmp_path / "MAP").exists()


def test_the_optimum_cli_says_its_method(capsys):
    assert main(["optimum", "--plant", "nomoto", "--method", "structured", "--json", "-"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["solve_method"] == "structured" and doc["fallback_reason"] is None
    assert doc["direct_tf_s"] is None and doc["certificate_ok"]
    t_f = float(
        toc_times(FLOAT, abs(rad(doc["step_deg"])), doc["K"], doc["T"], rad(doc["delta_max_deg"]))[
            1
        ]
    )
    assert rel(doc["tf_s"], t_f) <= 1e-8


@pytest.fixture(scope="module")
def lagged_adjusting():
    # a lagged, rate-limited rudder's adjusting time: its band phases are free intervals
    scenario = Scenario(
        plant="nomoto", step_deg=10.0, volt=3.0, rudder_rate_max_deg_s=10.0, servo_lag_s=0.05
    )
    model = model_from_scenario(scenario)
    return model, solve_optimum(model, "adjusting")


@pytest.mark.slow
def test_the_mixed_constraints_multipliers_are_checked_on_free_intervals(lagged_adjusting):
    model, opt = lagged_adjusting
    check = opt.certificate["mixed_constraint_multiplier"]
    assert check.ok and check.tolerance == MIXED_TOL
    # a multiplier where the command is off its bound breaks complementarity: the check fails
    traj = opt.certified
    wrong = dataclasses.replace(traj, mu=traj.mu + 1e-3 * float(np.max(np.abs(traj.mu)) + 1.0))
    bad = mixed_constraint_multipliers(Evaluated(model, wrong))["mixed_constraint_multiplier"]
    assert not bad.ok


@pytest.mark.slow
def test_a_duration_across_a_step_boundary_is_solved_with_the_direct_methods_substeps():
    # WL-3 3 V rest, 50 -> 60 deg: the first arc is guessed 13.05 s and solved 15.57 s, across
    # 100 intervals of T/5 = 0.139 s (1 substep, then 2): the re-solve takes the solution's count,
    # the one the direct method's refinement uses
    def wl3(step):
        return model_from_scenario(Scenario(plant="wl3", step_deg=step, volt=3.0))

    start = solve_optimum(wl3(50.0), "rest")
    model = wl3(60.0)
    opt = st.solve_structured(model, "rest", st.from_optimum(model, "rest", start))
    direct = solve_optimum(model, "rest")
    assert [p.substeps for p in opt.refined.phases] == [p.substeps for p in direct.refined.phases]
    assert opt.refined.phases[0].substeps == 2
    assert rel(opt.tf, direct.tf) <= 1e-7 and opt.ok
