"""`sptoc reproduce`: the files exist, the figures are real plots with the paper's panels, the
report and results.json hold this run's numbers (nothing pasted), the README's Table 8 block is
the one this run writes, and a second run gives the same numbers.

One reproduction (full resolution, compiled path, with the optimum; the sensitivity re-runs are
skipped here and tested on one alternative below) is shared by the tests of this module.
"""

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib.image as mpimg
import pytest
from sptoc.derivations import build
from sptoc.verify.reproduction import optima

from sptoc import report
from sptoc.reproduce import reproduce, run_many, table8_runs
from sptoc.scenarios import PAPER_TABLE8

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
def repro(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    data = reproduce(
        out,
        derivation_record=build.record(),
        optimum=optima,
        jobs=2,
        path="fast",
        quiet=True,
        sensitivity=False,
    )
    return out, data


def test_every_file_is_written(repro):
    out, _ = repro
    for stem in PANELS:
        assert (out / f"{stem}.png").is_file() and (out / f"{stem}.svg").is_file(), stem
    assert (out / "report.md").is_file() and (out / "results.json").is_file()


@pytest.mark.parametrize("stem", sorted(PANELS))
def test_figures_are_readable_plots_with_the_papers_panels(repro, stem):
    out, data = repro
    img = mpimg.imread(out / f"{stem}.png")
    assert img.ndim == 3 and img.shape[0] >= 400 and img.shape[1] >= 600  # 150 dpi, a real figure
    assert img[..., :3].std() > 0.05  # not a blank canvas
    ET.parse(out / f"{stem}.svg")  # a well-formed SVG
    panels = data["figure_panels"][stem]["panels"]
    labelled = [p["title"][:3] for p in panels if p["title"][:1] == "(" and p["title"][2:3] == ")"]
    assert labelled == ["(a)", "(b)", "(c)", "(d)"][: PANELS[stem]]
    assert len(panels) == max(1, PANELS[stem])
    for p in panels:  # units on every axis: "name (unit)", "(-)" for a pure number
        for label in (p["xlabel"], p["ylabel"]):
            assert label.endswith(")"), label


def test_results_json_table8_keys_and_paper_values(repro):
    out, data = repro
    doc = json.loads((out / "results.json").read_text())
    rows = doc["table8"]
    assert {(r["controller"], r["volt"]) for r in rows} == set(PAPER_TABLE8)
    for r in rows:
        assert set(r) >= {"volt", "controller", "paper_s", "reproduced_s", "optimal_s"}
        assert r["paper_s"] == PAPER_TABLE8[(r["controller"], r["volt"])]  # the paper's Table 8
        # within 15 % of the paper, and no controller beats the optimum
        assert r["reproduced_s"] == pytest.approx(r["paper_s"], rel=0.15)
        assert r["optimal_s"] is not None and r["reproduced_s"] >= r["optimal_s"]
    assert doc == json.loads(json.dumps(data, default=report._json_default))


def test_report_shows_this_runs_numbers(repro):
    out, data = repro
    text = (out / "report.md").read_text()
    assert report.table8_markdown(data["table8"]) in text
    # an independent re-run of one case on the reference path gives the reported number
    from sptoc.scenarios import table8_scenario
    from sptoc.simulation import simulate

    sc = table8_scenario("sptoc", 3.0)
    sc = sc.with_(disturbance=False, duration=sc.dist_t)  # same step window, shorter run
    ref = simulate(sc, path="reference").metrics()["adjusting_time_s"]
    row = next(r for r in data["table8"] if (r["controller"], r["volt"]) == ("sptoc", 3.0))
    assert row["reproduced_s"] == pytest.approx(ref, abs=1e-9)


def test_readme_table8_block_is_this_runs(repro):
    _, data = repro
    readme = (REPO / "README.md").read_text()
    assert report.readme_block(data) in readme, (
        "README.md's generated block is stale: run `sptoc reproduce --readme README.md`"
    )


def test_a_second_run_gives_the_same_numbers():
    runs = table8_runs(window_only=True)
    a = run_many(runs, 1, "fast")
    b = run_many(runs, 1, "fast")
    for k in runs:
        assert a[k].metrics() == b[k].metrics()
