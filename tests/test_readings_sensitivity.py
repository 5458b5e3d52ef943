"""How much Table 8 moves under each alternative reading of sptoc/readings.py.

Each alternative is run on the six Table 8 cases (30 deg steps at 1, 3, 5 V, MC-ADRC and SPTOC,
full resolution, compiled path) and compared with the paper's readings. The bounds are the
claims the register makes about each reading (sptoc/readings.py, REGISTER), so a change that
invalidates a claim fails here; the paper's numbers come from Table 8.
"""

import pytest

from sptoc import readings as RD
from sptoc.paper import paper
from sptoc.reproduction.runs import run_many, table8_runs

TABLE8 = paper().table8  # the paper's Table 8, by (controller, volt)


def table8(readings):
    """Adjusting time (s) by Table 8 cell (controller, volt)."""
    res = run_many(table8_runs(readings, window_only=True), 2, "fast")
    return {(k.controller, k.volt): r.metrics()["adjusting_time_s"] for k, r in res.items()}


@pytest.fixture(scope="module")
def base():
    return table8(RD.PAPER)


def rel_err_sum(t8):
    return sum(abs(t8[k] - TABLE8[k]) / TABLE8[k] for k in TABLE8)


#: alternative -> largest |change| of a Table 8 entry (s) the register claims for it
SMALL = {
    ("fuzzy_rows", "psi_e"): 0.05,  # "the blend only acts within the last degree"
    ("empty_cells", "zero"): 0.01,  # "no empty cell fires on any step response"
    ("fuzzy_and", "product"): 0.02,  # "the AND only reshapes the blend near the target"
    ("outer_mf", "triangle"): 0.01,  # "the outer region is reached only far from the target"
    ("rate_measurement", "gyro"): 0.01,  # "the difference lags the rate by Ts/2"
    ("disturbance", "rudder-offset"): 0.0,  # step metrics end at the disturbance's onset
    ("controller_units", "deg"): 0.3,  # both units within 15 %; the rudder decides
}


@pytest.mark.slow
@pytest.mark.parametrize("field,value", sorted(SMALL))
def test_alternative_moves_table8_by_at_most_the_registered_amount(base, field, value):
    alt = table8(RD.PAPER.with_(**{field: value}))
    moves = {k: abs(alt[k] - base[k]) for k in base}
    assert max(moves.values()) <= SMALL[(field, value)], moves
    for k, t in alt.items():  # and the alternative still reproduces Table 8 within 15 %
        assert t == pytest.approx(TABLE8[k], rel=0.15)


def test_printed_observer_sign_never_settles():
    # (22) as printed is unstable (derivations/observer.py): no Table 8 run settles
    alt = table8(RD.PAPER.with_(reso_error_sign="printed"))
    assert all(t is None for t in alt.values())


@pytest.mark.slow
def test_printed_surge_term_reproduces_table8_closer_than_delta_squared(base):
    # the register's reason for taking (3)'s surge rudder term as printed
    alt = table8(RD.PAPER.with_(rudder_surge="delta-squared"))
    for k, t in alt.items():
        assert t == pytest.approx(TABLE8[k], rel=0.15)
    assert rel_err_sum(base) < rel_err_sum(alt)


def test_every_alternative_is_covered():
    named = set(SMALL) | {("reso_error_sign", "printed"), ("rudder_surge", "delta-squared")}
    assert {(f, v) for f, v, _ in RD.alternatives()} == named
