"""sptoc/paper.toml: the paper's numbers, each with its source, parsed into typed records.

The expected values are transcribed from the paper (Tables 4-8, Sec. III-C, Sec. IV, IV-A and
(39)) independently of the data file, so a typo in either shows up here.
"""

import copy
import tomllib
from importlib import resources

import pytest

from sptoc.paper import PaperDataError, paper, parse

_ = None


def _raw():
    return tomllib.loads(resources.files("sptoc").joinpath("paper.toml").read_text())


def test_tables_6_to_8_as_printed():
    p = paper()
    t6, t7 = p.table6, p.table7
    assert (t6.kp_bar, t6.kd_bar, t6.beta01, t6.beta02) == (2.97, 4.17, 6.0, 1.5)
    assert (t6.alpha1, t6.sigma1, t6.alpha2, t6.sigma2) == (0.5, 0.05, 0.25, 0.05)
    assert (t7.gamma, t7.r_max0_deg_s, t7.kp_bar, t7.kd_bar) == (20.0, 5.0, 20.43, 16.0)
    assert p.table8 == {
        ("mc-adrc", 1.0): 17.96,
        ("mc-adrc", 3.0): 8.84,
        ("mc-adrc", 5.0): 4.57,
        ("sptoc", 1.0): 15.98,
        ("sptoc", 3.0): 7.7,
        ("sptoc", 5.0): 4.03,
    }


def test_rule_tables_4_and_5_as_printed():
    p = paper()
    assert p.table4_pd == (
        (0, 0, 1, 1, _),
        (0, 0.5, 0.5, 1, _),
        (0, 0.5, 1, 0.5, 0),
        (_, _, 0.5, 0.5, 0),
        (_, _, _, 0, 0),
    )
    assert p.table5_rt == (
        (1, 1, _, 1, 1),
        (1, 0.5, 0.5, 1, 1),
        (1, 0.5, 0, 0.5, 1),
        (_, _, 0.5, 0.5, 1),
        (_, _, _, 1, 1),
    )


def test_section_iv_numbers_as_printed():
    p = paper()
    assert p.cases.volts == (1.0, 3.0, 5.0)
    assert (p.cases.step_deg, p.cases.step_t_s, p.cases.dist_deg, p.cases.dist_t_s) == (
        30.0,
        100.0,
        -5.0,
        150.0,
    )
    assert (p.nomoto38.K0, p.nomoto38.T0, p.nomoto38.b0) == (0.194, 0.695, 0.28)
    t = p.toc_nomoto
    assert (t.ts, t.step_deg, t.step_t_s) == (0.001, 30.0, 50.0)
    assert (t.adjusting_time_s, t.first_reversal_s, t.psi_e_deg, t.r_deg_s) == (
        7.026,
        6.927,
        0.997,
        4.654,
    )
    assert (p.stop39.psi_tol_deg, p.stop39.r_tol_deg_s) == (5e-3, 5e-9)
    assert p.fuzzy.psi_peaks == (0.15, 0.3) and p.fuzzy.r_peaks == (0.25, 0.5)


def test_every_number_has_a_source():
    p = paper()
    assert all(s.strip() for s in p.sources.values())
    assert "[table7] gamma" in p.sources and "[table4] cells" in p.sources


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["table6"].pop("kp_bar"), r"\[table6\] kp_bar needs a value and a source"),
        (lambda d: d["table6"]["kp_bar"].pop("source"), r"\[table6\] kp_bar needs a value"),
        (lambda d: d["table7"].update(extra={"value": 1.0, "source": "x"}), "unknown keys"),
        (lambda d: d["stop39"]["psi_tol_deg"].update(value=float("nan")), "finite"),
        (lambda d: d["table8"]["sptoc"].update(value=[1.0, 2.0]), "one time per volt"),
        (lambda d: d["table4"]["cells"].pop(), "5 x 5"),
    ],
)
def test_a_malformed_file_is_refused(edit, message):
    data = copy.deepcopy(_raw())
    edit(data)
    with pytest.raises(PaperDataError, match=message):
        parse(data)
