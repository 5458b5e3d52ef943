"""The NMPC peer: registered, reference path only, its gap to the certified optimum.

The expected values: the optimum solved and certified in the test (reduced resolution); the
NMPC's own OCP is the same problem with the overshoot limited to SYTOC's aim, so its ratio can
only be >= 1 (RATIO_TOL) and is bounded by its re-planning error (1.05 at N = 20).
"""

from dataclasses import replace

import numpy as np
import pytest

import sptoc.verify.nmpc as nmpc
from sptoc import fastpath, registry
from sptoc.errors import InputError
from sptoc.simulation import build, simulate
from sptoc.units import rad
from sptoc.verify import phases
from sptoc.verify.gap import RATIO_TOL, Case
from sptoc.verify.ocp import band_phases, solve_direct
from sptoc.verify.scenario import model_from_scenario


def test_registered_and_reference_path_only():
    assert "nmpc" in registry.PEERS and "nmpc" not in registry.CONTROLLERS
    sc = Case("wl3", 3.0, 5.0).scenario("nmpc").with_(t_step=0.1, duration=0.2)
    with pytest.raises(InputError, match="reference path"):
        fastpath.run_fast(build(sc))
    with pytest.warns(UserWarning, match="reference path"):
        res = simulate(sc, path="fast")
    assert res.path == "reference"


def test_refuses_a_perturbed_model():
    sc = Case("wl3", 3.0, 5.0).scenario("nmpc").with_(b_scale=0.7)
    with pytest.raises(InputError, match="perturbed"):
        build(sc)


def test_band_bounds_limit_the_overshoot():
    model = model_from_scenario(Case("wl3", 3.0, 30.0).scenario())
    b, c = model.band, rad(0.05)
    assert model.band_bounds(b) == model.heading_bounds(-b, b)
    assert replace(model, overshoot=c).band_bounds(b) == model.heading_bounds(-c, b)
    # re-planned from a later state, the band stays the step's
    later = replace(model, x0=model.x0 + np.array([rad(20.0), 0, 0, 0]), band_of=model.step)
    assert later.band == pytest.approx(b)


@pytest.mark.slow
def test_fixed_scaling_reuses_one_nlp_and_gives_the_same_solution():
    model = model_from_scenario(Case("wl3", 3.0, 5.0).scenario())
    first = solve_direct(model, 20, "adjusting")
    scale = np.maximum(np.max(np.abs(first.x), axis=1), 1e-3)
    t_ref = np.maximum(first.durations, 1e-3 * float(np.sum(first.durations)))
    ph, durations, nodes = band_phases(model, 20, "adjusting", float(first.durations[0]))
    guess = phases.Guess(np.array(durations), first.x_at(nodes), first.u)
    phases._KEPT.clear()
    a = phases.solve(model, ph, guess, False, tol=1e-6, scaling=(scale, t_ref))
    b = phases.solve(model, ph, guess, False, tol=1e-6, scaling=(scale, t_ref))
    assert len(phases._KEPT) == 1
    assert a.cost == pytest.approx(first.cost, rel=1e-6)
    assert b.cost == a.cost


@pytest.mark.slow
def test_gap_against_the_certified_optimum(monkeypatch, optimum):
    monkeypatch.setattr(nmpc, "INTERVALS", 20)
    case = Case("wl3", 3.0, 5.0)
    # solve_optimum(model_from_scenario(case.scenario()), "adjusting", n=30, bang_intervals=30),
    # once per session (tests/conftest.py; SYTOC's test uses the same one)
    opt = optimum("wl3", 3.0, 5.0, "adjusting", 30, 30)
    assert opt.ok
    sc = case.scenario("nmpc").with_(t_step=0.2)
    res = simulate(sc.with_(duration=sc.t_step + 2 * opt.tf + 2.0))
    met = res.metrics()
    ratio = met["adjusting_time_s"] / opt.tf
    assert 1.0 - RATIO_TOL <= ratio <= 1.05
    assert met["overshoot_deg"] < 0.3
    solves = res.signals["solve_s"]
    assert np.count_nonzero(solves) >= 3  # the first plan and re-plans on the way
