"""The certified gap map (sptoc.verify.gapmap): cells checked against independent numbers.

- On the Nomoto plant the minimum 2 % adjusting time has a closed form
  (:func:`sptoc.verify.adjusting.adjusting`); the map's optimum (MX build, warm-started from the
  previous voltage) must meet it within the O(h_2^2) of the band phase's grid that the OCP leaves
  (its band holds at the nodes only): h_2^2 / T / t_a relative, h_2 = 2 T / N (the first part
  of the band phase, ``verify.ocp.SETTLE``: 2 T on N intervals).
- On WL-3 the map's cell at 3 V, 30 deg (MX build) equals the optimum that ``sptoc reproduce``
  solves with the default SX-expanded build (7.402876653615506 s, the baseline's results.json),
  to rounding (1e-12 relative): the same NLP built two ways.
- A solve capped at 2 IPOPT iterations has no number and says IPOPT's status.
"""

from __future__ import annotations

import pytest

from sptoc import registry
from sptoc.verify.adjusting import adjusting
from sptoc.verify.gap import Case
from sptoc.verify.gapmap import SETTINGS, gap_map, map_cell, solve_cell
from sptoc.verify.phases import Settings
from sptoc.verify.scenario import model_from_scenario

N = 100


@pytest.fixture(scope="module")
def nomoto_map():
    return gap_map("nomoto", steps=(5.0, 30.0), volts=(1.0, 3.0), n=N)


@pytest.mark.slow
def test_nomoto_map_meets_the_closed_form(nomoto_map):
    assert len(nomoto_map.optima) == 4
    for o in nomoto_map.optima:
        model = model_from_scenario(Case("nomoto", o.volt, o.step_deg).scenario())
        t_a = adjusting(model)[1]
        T = model.nomoto_KT[1]
        h2 = 2.0 * T / N
        assert o.certified and o.reason is None
        assert o.optimal_s == pytest.approx(t_a, rel=max(1e-8, h2 * h2 / T / t_a))
    # the 3 V cells were warm-started from the 1 V ones
    assert [o.warm_started for o in nomoto_map.optima] == [False, True, False, True]


@pytest.mark.slow
def test_nomoto_map_has_every_controller_and_says_why_a_number_is_missing(nomoto_map):
    doc = nomoto_map.as_json()
    assert {c["controller"] for c in doc["cells"]} == set(registry.CONTROLLERS)
    assert len(doc["cells"]) == 4 * len(registry.CONTROLLERS)
    for c in doc["cells"]:
        assert c["optimal_s"] is not None and c["certified"]
        if c["controller_s"] is None:
            assert c["ratio"] is None and "never keeps the band" in c["reason"]
        else:
            assert c["ratio"] == c["controller_s"] / c["optimal_s"]
            assert c["reason"] is None
    assert doc["ok"] and doc["wall_s"] > 0.0


@pytest.mark.slow
def test_a_wl3_cell_is_certified_and_equals_the_default_build(wl3_cell_map):
    # the session's one-cell map (tests/conftest.py: gap_map's defaults, N = 100 and SETTINGS):
    # its one chain is map_cell(Case("wl3", 3.0, 30.0), ...), the SPTOC row among its rows
    (record,) = wl3_cell_map.optima
    assert (record.volt, record.step_deg, record.warm_started) == (3.0, 30.0, False)
    assert SETTINGS.expand is False
    assert record.certified and record.failed_checks == ()
    assert record.optimal_s == pytest.approx(7.402876653615506, rel=1e-12)
    (cell,) = [c for c in wl3_cell_map.cells if c.controller == "sptoc"]
    assert cell.certified and cell.ratio == cell.controller_s / record.optimal_s
    assert cell.ratio > 1.0


def test_a_failed_solve_gives_its_status_and_no_number():
    capped = Settings(expand=False, max_iter=2)
    record, cells, opt = map_cell(Case("nomoto", 3.0, 30.0), ("sptoc",), N, capped)
    assert opt is None and not record.certified and record.optimal_s is None
    assert "Maximum_Iterations_Exceeded" in record.reason
    (cell,) = cells
    assert cell.optimal_s is None and cell.ratio is None and not cell.certified
    assert cell.controller_s is not None  # the controller's own time is still measured
    assert "Maximum_Iterations_Exceeded" in cell.reason


@pytest.mark.slow
def test_the_cli_writes_map_json_and_a_heat_map_per_controller(tmp_path, capsys):
    import json

    from sptoc.cli import main

    out = tmp_path / "map"
    argv = ["verify", "--map", "--plant", "nomoto", "--steps", "30", "--volts", "3"]
    code = main([*argv, "--controllers", "sptoc,toc", "--jobs", "1", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    doc = json.loads((out / "map.json").read_text())
    assert [c["controller"] for c in doc["cells"]] == ["sptoc", "toc"]
    keys = {"plant", "controller", "volt", "step_deg", "controller_s", "optimal_s", "ratio"}
    assert keys | {"overshoot_deg", "certified", "reason"} <= set(doc["cells"][0])
    assert doc["wall_s"] > 0 and doc["optima"][0]["switch_times_s"] is not None
    names = sorted(p.name for p in out.iterdir())
    assert names == [f"gapmap-{c}.{e}" for c in ("sptoc", "toc") for e in ("png", "svg")] + [
        "map.json"
    ]
    assert "1 cells x 2 controllers on nomoto: 1 optima certified, 0 not" in err


@pytest.mark.slow
def test_the_reproduction_section_of_a_map(nomoto_map, tmp_path):
    from sptoc.reproduction import gapmap as G

    s = G.section(nomoto_map, "a test map", tmp_path)
    assert s.controllers == ["sptoc", "mc-adrc"] and s.beyond_paper == ["sytoc"]
    for ctrl in G.controllers():
        ratios = [c.ratio for c in nomoto_map.cells if c.controller == ctrl and c.ratio]
        assert s.ratio_range[ctrl] == [min(ratios), max(ratios)]
        assert s.worst[ctrl]["ratio"] == max(ratios)
    assert sorted(s.figures) == sorted(p.name for p in tmp_path.iterdir())
    assert {c["controller"] for c in s.cells} == set(G.controllers())


@pytest.mark.slow
def test_reproduce_reads_only_a_wl3_map_folder(nomoto_map, tmp_path):
    import json

    from sptoc.errors import InputError
    from sptoc.reproduction.gapmap import read_map

    with pytest.raises(InputError, match="no map.json there"):
        read_map(tmp_path)
    (tmp_path / "map.json").write_text(json.dumps(nomoto_map.as_json()))
    with pytest.raises(InputError, match="a WL-3 map of sptoc, mc-adrc, sytoc is needed"):
        read_map(tmp_path)
    (tmp_path / "map.json").write_text("{}")
    with pytest.raises(InputError, match="map.json is not a gap map"):
        read_map(tmp_path)


def test_a_large_nomoto_step_has_its_closed_form():
    # 150 deg at 2 V: the yaw rate reaches K delta_max to rounding before the reversal, the
    # closed form's root sits at its bracket's end; the certificate's closed-form check holds
    record, opt = solve_cell(Case("nomoto", 2.0, 150.0))
    assert record.certified and "closed_form_tf" in opt.certificate
    assert opt.certificate["closed_form_tf"].ok
