"""The minimum-time OCP on the Nomoto plant against closed forms, and its certificate.

Expected numbers: the closed form ``toc_times`` of derivations/toc.py; the paper (Sec. IV-A:
the rudder reverses at 6.927 s on the Nomoto model, 30 deg step); and, for the adjusting time,
an independent calculation from the textbook solution of (4) under full rudder from rest,
psi(t) = K delta_max (t - T (1 - exp(-t/T))), by root finding. Tolerances come from the method:
1e-8 relative for the switch-time refinement (RK4 on arcs of constant rudder with the switch
placed exactly, IPOPT to 1e-10), the O(1/N^2) of the uniform grid for the direct method.
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from sptoc.errors import InputError, SolverFailed
from sptoc.ops import FLOAT
from sptoc.scenarios import Scenario
from sptoc.verify.guesses import bang_bang
from sptoc.verify.ocp import solve_direct
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.phases import Guess, Phase, Settings, solve
from sptoc.verify.scenario import model_from_scenario

STEP = 30.0


@pytest.fixture(scope="module")
def model():
    return model_from_scenario(Scenario(plant="nomoto", controller="toc", volt=3.0, step_deg=STEP))


@pytest.fixture(scope="module")
def rest(model):
    return solve_optimum(model, "rest", n=50)


def test_rest_to_rest_equals_the_closed_form(model, rest):
    from sptoc.laws.toc import toc_times

    K, T = model.nomoto_KT
    t_switch, t_f = toc_times(FLOAT, math.radians(STEP), K, T, model.delta_max)
    assert rest.tf == pytest.approx(t_f, rel=1e-8)
    assert rest.switch_times == pytest.approx([t_switch], rel=1e-8)
    assert rest.refined.status == "Solve_Succeeded"
    # the paper's TOC run reverses the rudder at 6.927 s (Sec. IV-A), sampled at 1 ms
    assert t_switch == pytest.approx(6.927, abs=1e-3)


def test_certificate_passes(rest):
    failed = {k: c for k, c in rest.certificate.items() if not c.ok}
    assert not failed
    # the costates of the NLP follow (11); H = 1 + lambda.f = 0 (free final time)
    assert rest.certificate["costates_11"].value < 1e-5
    assert rest.certificate["hamiltonian_zero"].value < 1e-6
    assert rest.certificate["n_switches"].value == 1  # (12): one reversal from rest


def test_direct_method_converges_towards_the_closed_form(model, rest):
    errors = [
        (solve_direct(model, n).cost - rest.closed_form[1]) / rest.closed_form[1]
        for n in (25, 50, 100)
    ]
    # a uniform grid restricts the rudder: never below the optimum (up to IPOPT's 1e-6)
    assert min(errors) > -1e-7
    # slow decay; O(1/N^2) with the switch smeared over one interval (see verify.optimum)
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 10.0 / 100**2


@pytest.mark.slow
def test_adjusting_time_against_an_independent_calculation(model):
    opt = solve_optimum(model, "adjusting", n=50)
    K, T = model.nomoto_KT
    a, step = K * model.delta_max, math.radians(STEP)
    band = 0.02 * step
    # full rudder from rest reaches psi_e = band with r < K delta_max; braking from there stops
    # within T K delta_max (1 - ln 2) < 2 band, so the band is entered on full rudder
    assert T * a * (1 - math.log(2)) < 2 * band
    t_a = brentq(
        lambda t: a * (t - T * (1 - math.exp(-t / T))) - (step - band), 0.0, 100.0, xtol=1e-14
    )
    assert opt.tf == pytest.approx(t_a, rel=1e-7)
    assert opt.closed_form[1] == pytest.approx(t_a, rel=1e-12)
    assert opt.switch_times == [] and opt.ok


@pytest.mark.slow
def test_adjusting_with_a_switch_before_the_band(model):
    # 5 deg: the band (0.1 deg) is too narrow to stop in from full speed: case (B), one reversal
    m = model_from_scenario(Scenario(plant="nomoto", controller="toc", volt=3.0, step_deg=5.0))
    opt = solve_optimum(m, "adjusting", n=50)
    assert len(opt.closed_form[0]) == 1 and len(opt.switch_times) == 1
    assert opt.ok  # closed_form_tf within phase 2's O(h^2), and the certificate
    # phase 2 brakes to rest at -band on its uniform grid: the stop is smeared over one
    # interval h2, which moves the reversal by O(h2^2 / T)
    p = next(i for i, ph in enumerate(opt.refined.phases) if not ph.counted)
    h2 = opt.refined.durations[p] / opt.refined.phases[p].intervals
    tol = h2**2 / m.nomoto_KT[1]
    assert opt.switch_times[0] == pytest.approx(opt.closed_form[0][0], abs=tol)
    assert opt.tf == pytest.approx(opt.closed_form[1], abs=tol)


def test_a_negative_step_mirrors_a_positive_one(rest):
    m = model_from_scenario(Scenario(plant="nomoto", controller="toc", volt=3.0, step_deg=-STEP))
    neg = solve_optimum(m, "rest", n=50)
    assert neg.tf == pytest.approx(rest.tf, rel=1e-9)
    assert [a.sign for a in neg.arcs] == [-a.sign for a in rest.arcs]


def test_the_guess_is_the_closed_form_on_the_nomoto_plant(model, rest):
    bb = bang_bang(model)
    assert bb.t_s == pytest.approx(rest.closed_form[0][0], rel=1e-4)
    assert bb.t_f == pytest.approx(rest.closed_form[1], rel=1e-4)


def test_unconverged_solve_raises_with_its_status(model):
    bb = bang_bang(model)
    t = np.linspace(0.0, bb.t_f, 21)
    u = bb.rudder(t)
    guess = Guess(np.array([bb.t_f]), model.simulate(u, np.diff(t)), u)
    with pytest.raises(SolverFailed) as info:
        solve(model, (Phase(20),), guess, hit_target=True, settings=Settings(max_iter=1))
    assert info.value.status == "Maximum_Iterations_Exceeded"


@pytest.mark.parametrize("kw", [{"n": 5}, {"metric": "fastest"}])
def test_bad_input(model, kw):
    with pytest.raises(InputError):
        solve_direct(model, **kw)


def test_the_hamiltonian_is_the_papers_9(model, rest):
    # the certificate's H = 1 + lambda . f of the transcription equals (9) of the paper, the
    # generated toc.hamiltonian, at every node of the refined optimum
    from sptoc.laws.toc import hamiltonian
    from sptoc.ops import NUMPY
    from sptoc.verify.certificate import Evaluated

    tr = rest.refined
    K, T = model.nomoto_KT
    h9 = hamiltonian(NUMPY, tr.x[1, 1:], tr.u, tr.lam[0], tr.lam[1], K, T)
    np.testing.assert_allclose(Evaluated(model, tr).H, h9, rtol=0, atol=1e-12)
    assert np.max(np.abs(h9)) < 1e-8  # and it vanishes along the optimum
