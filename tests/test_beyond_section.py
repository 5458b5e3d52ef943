"""The section beyond the paper (sptoc.reproduction.beyond) at reduced size: on a one-cell map
(30 deg at 3 V, the Table 8 case), its corners, the NMPC on that cell (N = 20).

Expected values: no controller beats the cell's certified optimum (RATIO_TOL, the gap's rule);
the summaries are recomputed from the map's cells; the NMPC solves at the setpoint change and
re-solves on the way (so at least 3 solves); the controller_map rule (the worst cell of the
targets' steps 5-150 deg) checked on hand-made cells.
"""

import json

import pytest

import sptoc.verify.nmpc as nmpc
from sptoc.reproduction import beyond as B
from sptoc.reproduction.markdown import beyond_markdown
from sptoc.reproduction.records import to_json
from sptoc.verify.gap import RATIO_TOL
from sptoc.verify.gapmap import Cell


@pytest.fixture(scope="module")
def section(wl3_cell_map):
    m = wl3_cell_map  # the session's one-cell map (tests/conftest.py): MAP_CONTROLLERS and MC-ADRC
    assert set(B.MAP_CONTROLLERS) <= set(m.controllers)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(nmpc, "INTERVALS", 20)
        bp = B.beyond_paper(m, "a one-cell map", nmpc_cells=((3.0, 30.0),))
    return m, bp


@pytest.mark.slow
def test_the_map_summary_is_its_cells(section):
    m, bp = section
    assert [o.certified for o in m.optima] == [True]
    by = {c.controller: c for c in m.cells}
    for cm in bp.maps:
        cell = by[cm.controller]
        assert cm.ratio_min == cm.ratio_max == cm.target_ratio_max == cell.ratio
        assert (cm.worst_volt, cm.worst_step_deg) == (3.0, 30.0)
        assert cm.ratio_min >= 1.0 - RATIO_TOL


@pytest.mark.slow
def test_corners_against_the_cells_optimum(section):
    _, bp = section
    assert {(c.b_scale, c.T_scale) for c in bp.corners} == set(B.CORNERS)
    assert {c.controller for c in bp.corners} == set(B.MAP_CONTROLLERS)
    for c in bp.corners:
        assert c.ratio is not None and c.ratio >= 1.0 - RATIO_TOL


@pytest.mark.slow
def test_the_nmpc_row(section):
    m, bp = section
    (row,) = bp.nmpc
    assert 1.0 - RATIO_TOL <= row.ratio
    assert row.solves >= 3 and row.first_solve_s <= row.max_solve_s
    assert row.solve_ms_per_sample > 0.0
    sytoc = next(c for c in m.cells if c.controller == "sytoc")
    assert bp.nmpc_sytoc_ratio == [sytoc.ratio]


@pytest.mark.slow
def test_markdown_and_json(section):
    _, bp = section
    text = "\n".join(beyond_markdown(bp, None))
    assert "| SPTOC |" in text and "| SYTOC |" in text and "| 30 deg, 3 V |" in text
    doc = json.loads(json.dumps(to_json(bp)))
    assert doc["maps"][1]["controller"] == "sytoc"


def _cell(controller, step, ratio, rev=0):
    return Cell("wl3", controller, 3.0, step, ratio, 1.0, ratio, 0.1, rev, True, None, 0.0, 0.0)


def test_the_worst_cell_is_of_the_targets_steps():
    class Map:
        cells = (
            _cell("sytoc", 2.0, 1.5, 1),
            _cell("sytoc", 5.0, 1.01),
            _cell("sytoc", 150.0, 1.002, 2),
            _cell("sytoc", 180.0, None),
        )

    m = B.controller_map(Map, "sytoc")
    assert (m.ratio_min, m.ratio_max) == (1.002, 1.5)
    assert (m.target_ratio_min, m.target_ratio_max, m.worst_step_deg) == (1.002, 1.01, 5.0)
    assert (m.reversals_in_band, m.cells_without_ratio) == (3, 1)
