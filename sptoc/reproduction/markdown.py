"""``report.md``: the :class:`~sptoc.reproduction.records.Report` as readable Markdown, and
:func:`write`, which writes it beside its serialisation ``results.json``.

The Markdown is rendered only from the report record, so ``report.md`` and ``results.json``
cannot disagree.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

from sptoc import registry
from sptoc.reproduction.gapmap import markdown as gapmap_markdown
from sptoc.reproduction.records import (
    BeyondPaper,
    MonteCarloSummary,
    ParameterTables,
    RealRudder,
    Report,
    Table8Row,
    to_json,
)


def _first_sentence(text: str, limit: int = 240) -> str:
    """The note's first sentence (a table cell; the whole note is in docs/derivations.md)."""
    flat = " ".join(text.split())
    cut = flat.find(". ")
    flat = flat if cut < 0 else flat[: cut + 1]
    return flat if len(flat) <= limit else flat[:limit].rsplit(" ", 1)[0] + " ..."


def _f(x, nd=3, unit=""):
    if x is None:
        return "n/a"
    return f"{x:.{nd}f}{unit}"


def _pct(x):
    return "n/a" if x is None else f"{100 * x:+.1f} %"


def volts(table8: list[Table8Row]) -> list[float]:
    """The volts of Table 8's columns, in order.

    Parameters
    ----------
    table8 : list of Table8Row
        Table 8's rows.

    Returns
    -------
    list of float
        Each volt once, in the order of first appearance.
    """
    return list(dict.fromkeys(r.volt for r in table8))


def table8_markdown(table8: list[Table8Row]) -> str:
    """Table 8 with three rows per controller: the paper, this reproduction, the optimum.

    Parameters
    ----------
    table8 : list of Table8Row
        Table 8's rows.

    Returns
    -------
    str
        A Markdown table: per controller the paper's time, the reproduced one (its difference
        to the paper in brackets) and its ratio to the optimum; last the optimum; no final
        newline (the README block embeds it).
    """
    vs = volts(table8)
    lines = [
        "| adjusting time (s) | " + " | ".join(f"{v:g} V" for v in vs) + " |",
        "|---" * (len(vs) + 1) + "|",
    ]

    def row(title, cells):
        lines.append(f"| {title} | " + " | ".join(cells) + " |")

    for c in dict.fromkeys(r.controller for r in table8):
        rows = {r.volt: r for r in table8 if r.controller == c}
        name = registry.title(c)
        row(f"{name}, paper", [_f(rows[v].paper_s, 2) for v in vs])
        row(
            f"{name}, reproduced",
            [f"{_f(rows[v].reproduced_s, 2)} ({_pct(rows[v].rel_diff_to_paper)})" for v in vs],
        )
        row(f"{name} / optimum", [_f(rows[v].ratio_to_optimal, 3) for v in vs])
    opt = {r.volt: r.optimal_s for r in table8}
    row("minimum achievable (optimum)", [_f(opt[v], 2) for v in vs])
    return "\n".join(lines)


def tables_markdown(t: ParameterTables) -> str:
    """Tables 3, 6 and 7 as used, b0 and T0, and the gains scaled per volt.

    Parameters
    ----------
    t : ParameterTables
        The tables.

    Returns
    -------
    str
        Markdown lines joined by newlines.
    """
    t3 = t.table3
    out = [
        "| Table 3 | X'_delta | Y'_delta | N'_delta | delta_max |",
        "|---|---|---|---|---|",
        f"| WL-3 | {t3.X_delta:.4g} | {t3.Y_delta:.4g} | {t3.N_delta:.4g} | "
        f"{t3.delta_max_deg:g} deg |",
        "",
        "Table 6 (MC-ADRC, and the MC-RESO of SPTOC): "
        + ", ".join(f"{k} = {v:g}" for k, v in to_json(t.table6).items())
        + ".",
        "Table 7 (SPTOC): " + ", ".join(f"{k} = {v:g}" for k, v in to_json(t.table7).items()) + ".",
        f"b0 = K0/T0 = {t.b0:.4f} 1/s^2, T0 = {t.T0_s:.4f} s (38).",
        "",
        "Scaled as used (29), (36) (the 3 V runs use u0; 1 V and 5 V self-tune on the "
        "measured speed):",
        "",
        "| volt | u (m/s) | b~ | T~ (s) | MC-ADRC kp | kd | SPTOC kp | kd | r_max (deg/s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in t.scaled:
        a, s = r.mcadrc, r.sptoc
        out.append(
            f"| {r.volt:g} V | {r.u_m_s:.3f} | {a.b:.4f} | {a.T_s:.4f} | {a.kp:.3f} | "
            f"{a.kd:.3f} | {s.kp:.3f} | {s.kd:.3f} | {s.r_max_deg_s:.3f} |"
        )
    return "\n".join(out)


def _measured(v) -> str:
    return _f(v, 3) if isinstance(v, (int, float)) else str(v)


def _rate(rate) -> str:
    return "ideal" if rate is None else f"{rate:g} deg/s"


def degradation_markdown(rr: RealRudder) -> str:
    """The degradation table: one row per controller and rudder, a column group per noise.

    Parameters
    ----------
    rr : RealRudder
        The section.

    Returns
    -------
    str
        The Markdown table.
    """
    lines = [
        "| controller | rudder | "
        + " | ".join(
            f"t_a / optimum, overshoot (deg), reversals/s, rate RMS (deg/s), noise {n.name}"
            for n in rr.noise
        )
        + " |",
        "|---|---" + "|---" * len(rr.noise) + "|",
    ]
    cells = {(r.controller, r.rate_deg_s, r.noise): r for r in rr.table}
    for c in dict.fromkeys(r.controller for r in rr.table):
        for rate in rr.rates_deg_s:
            row = []
            for n in rr.noise:
                r = cells[(c, rate, n.name)]
                ratio = "no settling" if r.adjusting_time_s is None else _f(r.ratio_to_optimum, 3)
                row.append(
                    f"{ratio}, {_f(r.overshoot_deg, 2)}, {_f(r.reversals_per_s, 2)}, "
                    f"{_f(r.rudder_rate_rms_deg_s, 1)}"
                )
            lines.append(f"| {registry.title(c)} | {_rate(rate)} | " + " | ".join(row) + " |")
    return "\n".join(lines)


def real_rudder_markdown(rr: RealRudder) -> list[str]:
    """The section "a real rudder": the optima, the degradation table, the claims under
    noise, the figures.

    Parameters
    ----------
    rr : RealRudder
        The section.

    Returns
    -------
    list of str
        Markdown lines.
    """
    out = [
        "## A real rudder (beyond the paper)",
        "",
        f"{rr.case}; the rudder rate-limited (a plant state, the same model as the rate-limited "
        "minimum-time OCP) and the sensors noisy (white, standard deviations as named).",
        "",
    ]
    if rr.optima is not None:
        out += [
            "| rudder | minimum 2 % adjusting time (s) | IPOPT | certificate |",
            "|---|---|---|---|",
        ]
        out += [
            f"| {_rate(o.rate_deg_s)} | {_f(o.adjusting_s, 4)} | {o.ipopt_status} | "
            f"{'ok' if o.certificate_ok else 'FAILED'} |"
            for o in rr.optima
        ]
        out.append("")
    out += [
        degradation_markdown(rr),
        "",
        "t_a / optimum: the 2 % adjusting time over the optimum with the same rudder; reversals "
        "and rate RMS over the step response.",
        "",
        *claims_markdown(rr.claims, "claim under noise"),
    ]
    out += [""] + [f"- [{f}]({f})" for f in rr.figures if f.endswith(".png")] + [""]
    return out


def claims_markdown(claims, heading: str = "claim") -> list[str]:
    """The table of measured claims: each claim, whether it holds, its criterion, the numbers.

    Parameters
    ----------
    claims : list of Claim
        The claims.
    heading : str
        The first column's heading.

    Returns
    -------
    list of str
        The table's Markdown lines.
    """
    out = [f"| {heading} | holds | criterion | measured |", "|---|---|---|---|"]
    for c in claims:
        meas = "; ".join(f"{k}: {_measured(v)}" for k, v in c.measured.items())
        out.append(f"| {c.claim} | {'yes' if c.holds else 'NO'} | {c.criterion} | {meas} |")
    return out


def _cell(volt, step) -> str:
    return "n/a" if volt is None else f"{step:g} deg, {volt:g} V"


def beyond_markdown(bp: BeyondPaper, rr: RealRudder | None) -> list[str]:
    """The section beyond the paper: the map's summary per controller, the model-error corners,
    the NMPC's cells beside SYTOC, the rate-limit and noise rows of SPTOC and SYTOC.

    Parameters
    ----------
    bp : BeyondPaper
        The section.
    rr : RealRudder or None
        The real rudder's section (its SPTOC and SYTOC rows), when run.

    Returns
    -------
    list of str
        Markdown lines.
    """
    steps = ", ".join(f"{s:g}" for s in bp.steps_deg)
    out = [
        "## Beyond the paper: SYTOC beside SPTOC, and the NMPC peer",
        "",
        f"{bp.plant}; on {bp.map_source} (steps {steps} deg at "
        f"{', '.join(f'{v:g}' for v in bp.volts)} V, the section above): the targets of SYTOC, "
        "ratio = the 2 % adjusting time over the cell's certified minimum.",
        "",
        "| controller | ratio, every cell | ratio, 5-150 deg | worst cell (5-150 deg) | "
        "largest overshoot (deg) | rudder reversals in the band (all cells) | cells without "
        "a ratio |",
        "|---|---|---|---|---|---|---|",
    ]
    for m in bp.maps:
        out.append(
            f"| {registry.title(m.controller)} | {_f(m.ratio_min, 4)} - "
            f"{_f(m.ratio_max, 4)} | {_f(m.target_ratio_min, 4)} - {_f(m.target_ratio_max, 4)} | "
            f"{_cell(m.worst_volt, m.worst_step_deg)} | {_f(m.overshoot_max_deg, 3)} | "
            f"{m.reversals_in_band} | {m.cells_without_ratio} |"
        )
    corners = list(dict.fromkeys((c.b_scale, c.T_scale) for c in bp.corners))
    out += [
        "",
        "Model error: b~ = b_scale b0 and T~ = T_scale T0 in the controller (the four corners of "
        "+-30 %), at the Table 8 cases; t_a / optimum, overshoot (deg).",
        "",
        "| controller | volt | "
        + " | ".join(f"b x {b:g}, T x {t:g}" for b, t in corners)
        + " | worst |",
        "|---|---" + "|---" * (len(corners) + 1) + "|",
    ]
    rows = {(c.controller, c.volt, c.b_scale, c.T_scale): c for c in bp.corners}
    for ctrl in dict.fromkeys(c.controller for c in bp.corners):
        for volt in dict.fromkeys(c.volt for c in bp.corners):
            cs = [rows[(ctrl, volt, b, t)] for b, t in corners]
            ratios = [c.ratio for c in cs if c.ratio is not None]
            worst = (
                f"{_f(max(ratios), 4) if ratios else 'n/a'}, {max(c.overshoot_deg for c in cs):.3f}"
            )
            out.append(
                f"| {registry.title(ctrl)} | {volt:g} V | "
                + " | ".join(f"{_f(c.ratio, 4)}, {c.overshoot_deg:.3f}" for c in cs)
                + f" | {worst} |"
            )
    out += [
        "",
        "The NMPC peer (`--controller nmpc`, reference path): the minimum adjusting-time OCP on "
        "(3) re-solved online, warm-started; wall seconds of IPOPT on this machine.",
        "",
        "| cell | NMPC / optimum | SYTOC / optimum | NMPC overshoot (deg) | solves | first solve "
        "(s) | mean, max re-solve (s) | solving per control sample (ms; the sample is "
        f"{bp.nmpc[0].sample_ms:g} ms) |"
        if bp.nmpc
        else "",
        "|---|---|---|---|---|---|---|---|",
    ]
    for n, sy in zip(bp.nmpc, bp.nmpc_sytoc_ratio, strict=True):
        out.append(
            f"| {_cell(n.volt, n.step_deg)} | {_f(n.ratio, 4)} | {_f(sy, 4)} | "
            f"{n.overshoot_deg:.3f} | {n.solves} | {_f(n.first_solve_s, 2)} | "
            f"{_f(n.mean_solve_s, 3)}, {_f(n.max_solve_s, 2)} | {n.solve_ms_per_sample:.2f} |"
        )
    if bp.montecarlo is not None:
        out += montecarlo_markdown(bp.montecarlo)
    if rr is not None:
        pair = replace(rr, table=[r for r in rr.table if r.controller in ("sptoc", "sytoc")])
        out += [
            "",
            "A real rudder (the section above), SPTOC beside SYTOC:",
            "",
            degradation_markdown(pair),
        ]
    return out + [""]


def montecarlo_markdown(mc: MonteCarloSummary) -> list[str]:
    """The Monte-Carlo study: per controller its failures and the median, 95th percentile and
    worst of its ratio to the optimum and of its overshoot; its figures.

    Parameters
    ----------
    mc : MonteCarloSummary
        The study's summary.

    Returns
    -------
    list of str
        Markdown lines.
    """
    out = [
        "",
        f"Robustness by Monte-Carlo ({mc.source}; seed {mc.seed}): b~ and T~ each uniform in "
        "+-30 %, the step on whole degrees 5-90, a random disturbance onset after the settling; "
        "the same draws for every controller. Ratio = the 2 % adjusting time over the certified "
        f"optimum of the run's own step on the nominal plant ({mc.optima} optima). A run fails "
        "when it never settles before the disturbance or overshoots beyond the 2 % band.",
        "",
        "| controller | runs | failures | ratio: median, p95, worst | overshoot (deg): median, "
        "p95, worst |",
        "|---|---|---|---|---|",
    ]
    for s in mc.stats:
        r, o = s.ratio, s.overshoot_deg
        out.append(
            f"| {registry.title(s.controller)} | {s.runs} | {s.failures} "
            f"({100 * s.failure_rate:.1f} %) | {_f(r.median, 3)}, {_f(r.p95, 3)}, "
            f"{_f(r.worst, 3)} | {_f(o.median, 3)}, {_f(o.p95, 3)}, {_f(o.worst, 3)} |"
        )
    out += [f"- FAILED check: {f}" for f in mc.failures]
    out += [""] + [f"- [{f}]({f})" for f in mc.figures if f.endswith(".png")]
    return out


def render(rep: Report) -> str:
    """``report.md``: every section of the report, from the record alone.

    Parameters
    ----------
    rep : Report
        The run.

    Returns
    -------
    str
        The Markdown text.
    """
    toc = rep.toc_nomoto
    p = toc.paper
    out = [
        "# Reproduction of Section IV",
        "",
        "Generated by `sptoc reproduce`; every number below was computed in this run "
        "(the paper's numbers are shown beside, never used to tune).",
        "",
        "## Table 8: 2 % adjusting time of a 30 deg step",
        "",
        table8_markdown(rep.table8),
        "",
        "Reproduced: the WL-3 model (3) with the readings of the register below; in brackets the "
        "difference to the paper. Optimum: the minimum achievable 2 % adjusting time on the same "
        "plant "
        "(CasADi/IPOPT, `sptoc optimum --metric adjusting`).",
        "",
        "## Section IV-A: TOC on the Nomoto model",
        "",
        "| quantity | paper | reproduced |",
        "|---|---|---|",
        f"| adjusting time (s) | {p.adjusting_time_s} | {_f(toc.adjusting_time_s, 4)} |",
        f"| rudder reversal (s) | {p.first_reversal_s} | {_f(toc.first_reversal_s, 4)} |",
        f"| psi_e at reversal (deg) | {p.psi_e_deg} | {_f(toc.psi_e_at_reversal_deg, 4)} |",
        f"| r at reversal (deg/s) | {p.r_deg_s} | {_f(toc.r_at_reversal_deg_s, 4)} |",
        "",
    ]
    if toc.optimum is not None:
        o = toc.optimum
        out += [
            f"Optimum of the same case: rest-to-rest {_f(o.rest_s, 4)} s "
            f"(switch at {_f(o.switch_s, 4)} s), minimum 2 % adjusting time "
            f"{_f(o.adjusting_s, 4)} s.",
            "",
        ]
    n = rep.nomoto
    out += [
        "## Nomoto parameters at the cruising speed",
        "",
        "| model | K (1/s) | T (s) |",
        "|---|---|---|",
        f"| simplified (38), as the controllers use (paper: 0.194, 0.695) | "
        f"{n['K_simplified']:.5f} | {n['T_simplified']:.4f} |",
        f"| sway-yaw linearisation of (3) (T = T1 + T2 - T3) | {n['K_sway_yaw']:.5f} | "
        f"{n['T_sway_yaw']:.4f} |",
        "",
        "## Tables 3, 6 and 7 as used",
        "",
        tables_markdown(rep.tables),
        "",
        "## The paper's claims, measured",
        "",
        *claims_markdown(rep.claims),
    ]
    vc = rep.verdict_counts
    out += [
        "",
        "## Errata and ambiguities found by the derivations",
        "",
        f"{vc.confirmed} equations confirmed, {vc.erratum} errata, {vc.ambiguous} ambiguous "
        "(details: `docs/derivations.md`).",
        "",
        "| eq. | verdict | what |",
        "|---|---|---|",
    ]
    for e in rep.errata:
        out.append(
            f"| ({e['equation']}) | {e['verdict']} | {e['title']}: {_first_sentence(e['note'])} |"
        )
    out += [
        "",
        "## Assumptions register",
        "",
        "Every interpretation the paper leaves open, the reading taken, the evidence, and how much "
        "Table 8 moves under each alternative (max |change| over the six cases, measured in "
        "this run).",
        "",
    ]
    for a in rep.assumptions:
        out += [f"### {a.reading}", "", f"- Paper: {a.paper}", f"- Reading: **{a.chosen}**"]
        if a.evidence:
            out.append(f"- Evidence: {a.evidence}")
        for s in a.sensitivity:
            cells = ", ".join(
                f"{x.controller} {x.volt:g} V {_f(x.adjusting_time_s, 2)} s" for x in s.table8
            )
            moved = (
                _f(s.max_abs_change_s, 2, " s")
                if s.undefined_runs == 0
                else f"{s.undefined_runs} of {len(s.table8)} runs never settle"
            )
            out.append(f"- Alternative `{s.value}`: Table 8 moves by up to {moved} ({cells})")
        out.append("")
    if rep.real_rudder is not None:
        out += real_rudder_markdown(rep.real_rudder)
    if rep.gap_map is not None:
        out += gapmap_markdown(rep.gap_map)
    if rep.beyond_paper is not None:
        out += beyond_markdown(rep.beyond_paper, rep.real_rudder)
    out += ["## Figures", ""] + [f"- [{f}]({f})" for f in rep.figures if f.endswith(".png")]
    return "\n".join(out).rstrip() + "\n"


def _json_default(o):
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def dumps(rep: Report) -> str:
    """``results.json``: the report's serialisation.

    Parameters
    ----------
    rep : Report
        The run.

    Returns
    -------
    str
        :func:`~.records.to_json` of it, indented by 2, no NaN, a final newline.
    """
    return json.dumps(to_json(rep), indent=2, allow_nan=False, default=_json_default) + "\n"


def write(rep: Report, out_dir: Path) -> None:
    """Write ``results.json`` (:func:`dumps`) and ``report.md`` (:func:`render`).

    Parameters
    ----------
    rep : Report
        The run.
    out_dir : Path
        An existing folder (the CLI gives a temporary one, moved into place when complete).
    """
    out_dir = Path(out_dir)
    (out_dir / "results.json").write_text(dumps(rep), encoding="utf-8")
    (out_dir / "report.md").write_text(render(rep), encoding="utf-8")
