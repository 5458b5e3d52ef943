"""`sptoc reproduce`: the files exist, the figures are real plots with the paper's panels, the
report and results.json hold this run's numbers (nothing pasted), the README's Table 8 block is
the one this run writes, and a second run gives the same numbers.

One reproduction (full resolution, compiled path, with the optimum; the sensitivity re-runs are
skipped here: tests/test_readings_sensitivity.py runs them; so is the section on a real
rudder: tests/test_real_rudder_section.py runs it at reduced size) is shared by the tests of this
module. It runs with a private temporary folder, to see that it leaves nothing behind there.
Its gap map is the session's one-cell WL-3 map (tests/conftest.py), given as a map folder the
way ``sptoc reproduce --map DIR`` reads one, instead of the 15-cell coarse map a reproduction
solves (tests/test_gapmap.py tests the map and its section); its derivation record is the
session's build (the same build.sections(), run once).
"""

import json
import os
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib.image as mpimg
import pytest

from sptoc.paper import paper
from sptoc.reproduction import markdown, readme
from sptoc.reproduction.records import to_json
from sptoc.reproduction.reproduce import reproduce
from sptoc.reproduction.runs import run_many, table8_key, table8_runs

REPO = Path(__file__).resolve().parent.parent

#: figure stem -> panels labelled (a), (b), ... (the paper's captions; Figs. 4, 7, 8 have one panel)
PANELS = {
    "fig04_switching_curve": 0,
    "fig07_rtoc_regions": 0,
    "fig08_phase_loci": 0,
    "fig09_10_memberships": 3,
    "fig11_toc_nomoto": 4,
    "fig12_mcadrc_perturbed": 4,
    "fig13_mcadrc_selftuning": 2,
    "fig14_sptoc_3v": 4,
    "fig15_sptoc_perturbed": 2,
    "fig16_sptoc_1v": 3,
    "fig17_sptoc_5v": 3,
}


@pytest.fixture(scope="module")
def private_tmp(tmp_path_factory):
    """The process's (and its workers') temporary folder, for the run: a fresh one."""
    tmp = tmp_path_factory.mktemp("tmp")
    saved = tempfile.tempdir, os.environ.get("TMPDIR")
    tempfile.tempdir, os.environ["TMPDIR"] = str(tmp), str(tmp)
    yield tmp
    tempfile.tempdir = saved[0]
    if saved[1] is None:
        del os.environ["TMPDIR"]
    else:
        os.environ["TMPDIR"] = saved[1]


@pytest.fixture(scope="module")
def repro(tmp_path_factory, private_tmp, sections, wl3_cell_map):
    from sptoc.derivations import build

    out = tmp_path_factory.mktemp("reproduction")
    folder = tmp_path_factory.mktemp("map")
    (folder / "map.json").write_text(json.dumps(wl3_cell_map.as_json()))
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(build, "sections", lambda: list(sections))
        rep = reproduce(
            out,
            optimum=True,
            jobs=2,
            path="fast",
            quiet=True,
            sensitivity=False,
            real_rudder=False,
            gap_map=folder,
            beyond_paper=False,
        )
    return out, rep


@pytest.mark.slow
def test_the_run_leaves_no_temporary_folder(repro, private_tmp):
    assert list(private_tmp.iterdir()) == []


@pytest.mark.slow
def test_every_file_is_written(repro):
    out, _ = repro
    for stem in PANELS:
        assert (out / f"{stem}.png").is_file() and (out / f"{stem}.svg").is_file(), stem
    assert (out / "report.md").is_file() and (out / "results.json").is_file()


@pytest.mark.slow
@pytest.mark.parametrize("stem", sorted(PANELS))
def test_figures_are_readable_plots_with_the_papers_panels(repro, stem):
    out, rep = repro
    img = mpimg.imread(out / f"{stem}.png")
    assert img.ndim == 3 and img.shape[0] >= 400 and img.shape[1] >= 600  # 150 dpi, a real figure
    assert img[..., :3].std() > 0.05  # not a blank canvas
    ET.parse(out / f"{stem}.svg")  # a well-formed SVG
    panels = rep.figure_panels[stem].panels
    labelled = [p.title[:3] for p in panels if p.title[:1] == "(" and p.title[2:3] == ")"]
    assert labelled == ["(a)", "(b)", "(c)", "(d)"][: PANELS[stem]]
    assert len(panels) == max(1, PANELS[stem])
    for p in panels:  # units on every axis: "name (unit)", "(-)" for a pure number
        for label in (p.xlabel, p.ylabel):
            assert label.endswith(")"), label


@pytest.mark.slow
def test_results_json_table8_keys_and_paper_values(repro):
    out, rep = repro
    doc = json.loads((out / "results.json").read_text())
    rows = doc["table8"]
    t8 = paper().table8
    assert [(r["controller"], r["volt"]) for r in rows] == list(t8)
    for r in rows:
        assert set(r) >= {"volt", "controller", "paper_s", "reproduced_s", "optimal_s"}
        assert r["paper_s"] == t8[(r["controller"], r["volt"])]  # the paper's Table 8
        # within 15 % of the paper, and no controller beats the optimum
        assert r["reproduced_s"] == pytest.approx(r["paper_s"], rel=0.15)
        assert r["optimal_s"] is not None and r["reproduced_s"] >= r["optimal_s"]
    assert doc == json.loads(markdown.dumps(rep)) == to_json(rep)


@pytest.mark.slow
def test_results_json_names_the_runs_by_their_keys(repro):
    out, rep = repro
    doc = json.loads((out / "results.json").read_text())
    assert list(doc["runs"]) == [k.id for k in rep.runs]
    key = table8_key("mc-adrc", 3.0)  # Fig. 14: MC-ADRC beside SPTOC at 3 V
    assert (key.scenario, key.controller, key.volt, key.nominal) == (
        "sptoc-3v",
        "mc-adrc",
        3.0,
        True,
    )
    row = next(r for r in rep.table8 if (r.controller, r.volt) == ("mc-adrc", 3.0))
    assert doc["runs"][key.id]["adjusting_time_s"] == row.reproduced_s


@pytest.mark.slow
def test_report_shows_this_runs_numbers(repro):
    out, rep = repro
    text = (out / "report.md").read_text()
    assert markdown.table8_markdown(rep.table8) in text
    # an independent re-run of one case on the reference path gives the reported number
    from sptoc.scenarios import table8_scenario
    from sptoc.simulation import simulate

    sc = table8_scenario("sptoc", 3.0)
    sc = sc.with_(disturbance=False, duration=sc.dist_t)  # same step window, shorter run
    ref = simulate(sc, path="reference").metrics()["adjusting_time_s"]
    row = next(r for r in rep.table8 if (r.controller, r.volt) == ("sptoc", 3.0))
    assert row.reproduced_s == pytest.approx(ref, abs=1e-9)


@pytest.mark.slow
def test_readme_table8_block_is_this_runs(repro):
    _, rep = repro
    text = (REPO / "README.md").read_text()
    assert readme.block(rep) in text, (
        "README.md's generated block is stale: run `sptoc reproduce --readme README.md`"
    )


@pytest.mark.slow
def test_readme_rewrite_replaces_only_the_block(repro):
    _, rep = repro
    text = f"# top\n\n{readme.BEGIN}\nold\n{readme.END}\n\ntail\n"
    new = readme.rewrite(Path("README.md"), text, rep)
    assert new == f"# top\n\n{readme.block(rep)}\n\ntail\n"
    assert readme.rewrite(Path("README.md"), new, rep) == new  # idempotent


@pytest.mark.slow
def test_readme_is_never_written_from_a_run_without_the_optimum(repro):
    from dataclasses import replace

    from sptoc.errors import InputError

    _, rep = repro
    text = f"{readme.BEGIN}\nold\n{readme.END}\n"
    with pytest.raises(InputError, match="no optimum"):
        readme.rewrite(Path("README.md"), text, replace(rep, optimum=None))


@pytest.mark.slow
def test_a_second_run_gives_the_same_numbers():
    runs = table8_runs(window_only=True)
    a = run_many(runs, 1, "fast")
    b = run_many(runs, 1, "fast")
    assert list(a) == list(b) == list(runs)
    for k in runs:
        assert a[k].metrics() == b[k].metrics()
