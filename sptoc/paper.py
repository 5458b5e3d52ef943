"""The paper's numbers, loaded once from ``paper.toml`` into typed, checked records.

Every number of the paper that the suite uses and that is not a property of the vehicle (those
are in ``vehicles/wl3.toml``) lives in ``sptoc/paper.toml`` with its source: Tables 4-8, the
Sec. IV-A results, the tolerances of (39), the membership peaks, the cases of Section IV.
:func:`paper` parses it once; derivations (their tables), controllers (their defaults),
scenarios and the report read it from there and nowhere else.

Units are kept as the paper prints them (degrees, deg/s): each field's name says its unit.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources

#: A rule table of Tables 4-5: 5 x 5 cells, rows and columns NB..PB; None is an empty cell.
RuleTable = tuple[tuple[float | None, ...], ...]


@dataclass(frozen=True)
class Cases:
    """The cases of Section IV."""

    volts: tuple[float, ...]
    step_deg: float
    step_t_s: float
    dist_deg: float
    dist_t_s: float
    mcadrc_step_deg: float
    perturbation: tuple[float, ...]
    #: the cruising speed (kn) at 3 V, in the paper's knot (the vehicle file's u0)
    cruise_kn: float


@dataclass(frozen=True)
class Nomoto38:
    """K0, T0 and b0 = K0/T0 as printed in Section IV (from (38))."""

    K0: float
    T0: float
    b0: float


@dataclass(frozen=True)
class TocNomoto:
    """Section IV-A: TOC on the Nomoto model, its set-up and its results."""

    ts: float
    step_deg: float
    step_t_s: float
    adjusting_time_s: float
    first_reversal_s: float
    psi_e_deg: float
    r_deg_s: float


@dataclass(frozen=True)
class Stop39:
    """The relaxed stop of TOC (39)."""

    psi_tol_deg: float
    r_tol_deg_s: float


@dataclass(frozen=True)
class Fuzzy:
    """Sec. III-C: the membership maxima (X1, X2) of the normalised psi_e and r^."""

    psi_peaks: tuple[float, float]
    r_peaks: tuple[float, float]


@dataclass(frozen=True)
class Table6:
    """MC-ADRC; the observer's parameters are shared by SPTOC (Sec. IV-C)."""

    kp_bar: float
    kd_bar: float
    beta01: float
    beta02: float
    alpha1: float
    sigma1: float
    alpha2: float
    sigma2: float


@dataclass(frozen=True)
class Table7:
    """SPTOC."""

    gamma: float
    r_max0_deg_s: float
    kp_bar: float
    kd_bar: float


@dataclass(frozen=True)
class Paper:
    title: str
    cases: Cases
    nomoto38: Nomoto38
    toc_nomoto: TocNomoto
    stop39: Stop39
    fuzzy: Fuzzy
    table4_pd: RuleTable
    table5_rt: RuleTable
    table6: Table6
    table7: Table7
    #: Table 8: adjusting time (s) by (controller, volt), at the volts of ``cases``
    table8: dict[tuple[str, float], float]
    #: "[section] key" -> where the number stands in the paper
    sources: dict[str, str]


class PaperDataError(ValueError):
    """paper.toml is malformed (a packaging error, not a user's input)."""


def _number(where: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise PaperDataError(f"paper.toml: {where} must be a finite number, got {v!r}")
    return float(v)


def _value(section: dict, name: str, key: str, sources: dict):
    where = f"[{name}] {key}"
    entry = section.get(key)
    if not isinstance(entry, dict) or "value" not in entry or not entry.get("source"):
        raise PaperDataError(f"paper.toml: {where} needs a value and a source")
    sources[where] = entry["source"]
    v = entry["value"]
    if isinstance(v, list):
        return tuple(_number(where, x) for x in v)
    return _number(where, v)


def _record(cls, data: dict, name: str, sources: dict):
    section = data.get(name, {})
    names = [f.name for f in fields(cls)]
    extra = sorted(set(section) - set(names))
    if extra:
        raise PaperDataError(f"paper.toml: [{name}] has unknown keys {extra}")
    return cls(**{k: _value(section, name, k, sources) for k in names})


def _rules(data: dict, name: str, sources: dict) -> RuleTable:
    section = data.get(name, {})
    cells = section.get("cells")
    if (
        not section.get("source")
        or not isinstance(cells, list)
        or len(cells) != 5
        or any(not isinstance(row, list) or len(row) != 5 for row in cells)
    ):
        raise PaperDataError(f"paper.toml: [{name}] needs a source and 5 x 5 cells")
    sources[f"[{name}] cells"] = section["source"]
    return tuple(
        tuple(None if c == "" else _number(f"[{name}] cells", c) for c in row) for row in cells
    )


def parse(data: dict) -> Paper:
    """The typed record of a parsed paper.toml.

    Parameters
    ----------
    data : dict
        ``paper.toml`` as ``tomllib`` parsed it.

    Returns
    -------
    Paper
        Every number checked finite, with where it stands in the paper (``sources``).

    Raises
    ------
    PaperDataError
        A missing or malformed entry (the message names it), or a Table 8 row without one
        time per volt of ``[cases]``.
    """
    src: dict[str, str] = {}
    cases = _record(Cases, data, "cases", src)
    t8 = data.get("table8", {})
    table8 = {}
    for controller in sorted(k for k in t8 if k != "source"):
        times = _value(t8, "table8", controller, src)
        if not isinstance(times, tuple) or len(times) != len(cases.volts):
            raise PaperDataError(f"paper.toml: [table8] {controller} needs one time per volt")
        table8.update({(controller, v): t for v, t in zip(cases.volts, times, strict=True)})
    fz = _record(Fuzzy, data, "fuzzy", src)
    return Paper(
        title=data["paper"]["title"],
        cases=cases,
        nomoto38=_record(Nomoto38, data, "nomoto38", src),
        toc_nomoto=_record(TocNomoto, data, "toc_nomoto", src),
        stop39=_record(Stop39, data, "stop39", src),
        fuzzy=fz,
        table4_pd=_rules(data, "table4", src),
        table5_rt=_rules(data, "table5", src),
        table6=_record(Table6, data, "table6", src),
        table7=_record(Table7, data, "table7", src),
        table8=table8,
        sources=src,
    )


@cache
def paper() -> Paper:
    """The paper's numbers (parsed once per process).

    Returns
    -------
    Paper
        :func:`parse` of the bundled ``sptoc/paper.toml``.
    """
    text = resources.files("sptoc").joinpath("paper.toml").read_text(encoding="utf-8")
    return parse(tomllib.loads(text))
