"""The rudder models of verify/ as objects (sptoc.verify.rudders): the model record carries no
variant flags, the OCP code never asks which rudder it has, each rudder answers the whole
protocol, and the attached rudder is the one its builder was given (also on the smoothed twin).

Expected numbers: the bounds of each rudder's control as the transcription states them
(``verify/rudders/*.py`` module docstrings: delta_max for the ideal rudder and a lag's command,
R for the rate-limited rudder's rate, R T_s for the offset of a rate-limited lag's command) on
the Nomoto plant of Sec. IV-A (K0, T0 from (38) at 3 V); 2 delta_max / R from one bound to the
other at the rate R; delta_max - R T_s where the ramp's command delta + R T_s meets delta_max.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import re
from pathlib import Path

import numpy as np
import pytest

from sptoc.errors import InputError
from sptoc.scenarios import Scenario
from sptoc.units import rad
from sptoc.verify.model import HeadingModel, lagged, rate_limited
from sptoc.verify.phases import Phase
from sptoc.verify.rudders.base import Rudder
from sptoc.verify.rudders.ideal import IDEAL, Ideal
from sptoc.verify.rudders.lag import LAG_STEPS, Lagged, RateLimitedLag
from sptoc.verify.rudders.rate import RateLimited
from sptoc.verify.scenario import model_from_scenario

VERIFY = Path(__file__).resolve().parents[1] / "verify"
#: the modules that ask the rudder object (and must not test which rudder it is)
ASKING = (
    "phases",
    "ocp",
    "multiphase",
    "certificate",
    "optimum",
    "guesses",
    "replay",
    "structured",
)
#: the old variant flags, a type test, a rudder class named
FLAGS = (
    r"\bmodel\.(rudder_rate|servo_lag|f_command|ramp_time|command_entry)\b",
    r"\b(isinstance|type)\([^)]*steering",
    r"\b(Ideal|RateLimited|Lagged|RateLimitedLag)\b",
)
R, LAG = rad(30.0), 0.05


def nomoto(**fields):
    return model_from_scenario(Scenario(plant="nomoto", controller="toc", volt=3.0, **fields))


def test_the_model_record_has_no_variant_flags():
    names = {f.name for f in dataclasses.fields(HeadingModel)}
    assert not names & {"rudder_rate", "servo_lag", "f_command"}
    assert "steering" in names and nomoto().steering is IDEAL


@pytest.mark.parametrize("module", ASKING)
def test_the_ocp_code_never_asks_which_rudder_it_has(module):
    source = (VERIFY / f"{module}.py").read_text()
    for pattern in FLAGS:
        assert not re.search(pattern, source), f"verify/{module}.py: {pattern!r}"


def test_every_rudder_answers_the_protocol():
    required = [
        name
        for name, f in vars(Rudder).items()
        if inspect.isfunction(f) and "raise NotImplementedError" in inspect.getsource(f)
    ]
    optional = {"mixed_rows", "hold_control", "replay_command", "attach"}  # features it may lack
    assert {"u_max", "starts", "switch_times", "describe", "arc_json"} <= set(required)
    for cls in (Ideal, RateLimited, Lagged, RateLimitedLag):
        missing = [
            n for n in required if n not in optional and getattr(cls, n) is getattr(Rudder, n)
        ]
        assert not missing, f"{cls.__name__} lacks {missing}"
    for cls in (RateLimited, Lagged, RateLimitedLag):
        assert cls.attach is not Rudder.attach


def test_each_rudder_bounds_its_control_as_its_transcription_states():
    ideal = nomoto()
    dm, T = ideal.delta_max, ideal.nomoto_KT[1]
    rate, lag, both = rate_limited(ideal, R), lagged(ideal, LAG), lagged(ideal, LAG, R)
    assert [m.u_max for m in (ideal, rate, lag, both)] == [dm, R, dm, R * LAG]
    assert [m.rudder for m in (ideal, rate, lag, both)] == [None, 2, 2, 2]
    assert rate.steering.sweep_time(rate) == pytest.approx(2 * dm / R, rel=1e-15)
    assert both.steering.hold_entry(both) == pytest.approx(dm - R * LAG, rel=1e-15)
    assert lag.lag_step == both.lag_step == min(T / 5, LAG / LAG_STEPS)
    assert ideal.lag_step == rate.lag_step == T / 5
    assert rate.params["rudder_rate_max_deg_s"] == pytest.approx(30.0, rel=1e-15)
    assert both.params["servo_lag_s"] == LAG and "rudder_rate_max_deg_s" in both.params


def test_only_the_rate_limited_lag_integrates_the_held_command():
    ideal = nomoto()
    phases = (Phase(3, control=1.0), Phase(2, control=1.0, hold=1.0), Phase(4))
    phase_of = np.repeat(np.arange(3), [p.intervals for p in phases])
    for m in (ideal, rate_limited(ideal, R), lagged(ideal, LAG)):
        assert m.steering.f_command is None and not m.commanded(phases, phase_of).any()
    both = lagged(ideal, LAG, R)
    assert both.steering.f_command is not None
    assert both.commanded(phases, phase_of).tolist() == [False] * 3 + [True] * 2 + [False] * 4


def test_the_smoothed_twin_keeps_the_rudder():
    sc = Scenario(plant="wl3", controller="toc", volt=3.0, rudder_rate_max_deg_s=30.0)
    model = model_from_scenario(sc)
    twin = model.smoothed(np.full(model.nx, 1e-2))
    assert type(twin.steering) is RateLimited and twin.steering.rate == model.steering.rate
    assert twin.nx == model.nx and twin.rudder == model.rudder


def test_a_rudder_state_is_attached_once():
    with pytest.raises(InputError, match="rate-limited or lagged already"):
        lagged(rate_limited(nomoto(), R), LAG)
    with pytest.raises(InputError, match="rate-limited or lagged already"):
        rate_limited(lagged(nomoto(), LAG), R)
    with pytest.raises(InputError, match="servo lag must be a positive"):
        lagged(nomoto(), math.nan)
