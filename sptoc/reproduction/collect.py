"""The run's results collected into one :class:`~sptoc.reproduction.records.Report`.

Nothing in the report is typed by hand except the paper's own numbers (``sptoc/paper.toml``,
:func:`sptoc.paper.paper`) and the text of the readings register (:mod:`sptoc.readings`) and of
the vehicle file's alternatives (:mod:`sptoc.reproduction.variants`).
"""

from __future__ import annotations

from dataclasses import asdict, fields

from sptoc import readings as RD
from sptoc.paper import paper
from sptoc.reproduction.records import (
    Alternative,
    Assumption,
    BeyondPaper,
    DrawnFigure,
    Gains,
    GapMapSection,
    LagOptimum,
    Optima,
    PaperToc,
    ParameterTables,
    Propeller,
    RealRudder,
    Report,
    RunKey,
    ScaledRow,
    Sensitivity,
    SensitivityCell,
    Table3,
    Table8Row,
    TocRow,
    VehicleSummary,
    VerdictCounts,
)
from sptoc.reproduction.runs import table8_key
from sptoc.reproduction.variants import VehicleAlternative
from sptoc.units import deg


def _ratio(a, b):
    return None if a is None or b in (None, 0) else a / b


def table8(metrics: dict[RunKey, dict], optima: Optima | None) -> list[Table8Row]:
    """Table 8 cell by cell (the paper's order): the paper, this run, the optimum.

    Parameters
    ----------
    metrics : dict of RunKey to dict
        Each paper run's metrics.
    optima : Optima or None
        The optima (None: no ratios, no optimum).

    Returns
    -------
    list of Table8Row
        One per cell of ``paper.toml``'s Table 8, in its order.
    """
    rows = []
    for (c, v), paper_s in paper().table8.items():
        m = metrics[table8_key(c, v)]
        opt = None if optima is None else optima.table8[v]
        t = m["adjusting_time_s"]
        optimal = None if opt is None else opt.adjusting_s
        rows.append(
            Table8Row(
                volt=v,
                controller=c,
                paper_s=paper_s,
                reproduced_s=t,
                optimal_s=optimal,
                ratio_to_optimal=_ratio(t, optimal),
                paper_ratio_to_optimal=_ratio(paper_s, optimal),
                rel_diff_to_paper=_ratio(None if t is None else t - paper_s, paper_s),
                overshoot_deg=m["overshoot_deg"],
                rudder_effort=m["rudder_effort"],
                optimal_rest_to_rest_s=None if opt is None else opt.rest_s,
            )
        )
    return rows


def toc_row(metrics: dict[RunKey, dict], optima: Optima | None) -> TocRow:
    """Sec. IV-A: the TOC run beside the paper's numbers and the optimum.

    Parameters
    ----------
    metrics : dict of RunKey to dict
        Each paper run's metrics (one of the case ``toc-nomoto``).
    optima : Optima or None
        The optima (None: without the Nomoto optimum).

    Returns
    -------
    TocRow
        Adjusting time, first reversal with the heading error and yaw rate there, the paper's
        numbers, the optimum.
    """
    (toc,) = (m for k, m in metrics.items() if k.scenario == "toc-nomoto")
    p = paper().toc_nomoto
    return TocRow(
        adjusting_time_s=toc["adjusting_time_s"],
        first_reversal_s=toc["first_reversal_s"],
        psi_e_at_reversal_deg=toc["first_reversal_psi_e_deg"],
        r_at_reversal_deg_s=toc["first_reversal_r_deg_s"],
        paper=PaperToc(**{f.name: getattr(p, f.name) for f in fields(PaperToc)}),
        optimum=None if optima is None else optima.nomoto,
    )


def sensitivities(results: dict, base: list[Table8Row]) -> dict[Alternative, Sensitivity]:
    """Table 8 under each alternative (the keys' ``alternative``), and how far it moved from
    this run's Table 8 (``base``).

    Parameters
    ----------
    results : dict
        RunKey -> Result of Table 8 under the alternatives.
    base : list of Table8Row
        This run's Table 8.

    Returns
    -------
    dict of Alternative to Sensitivity
        Each alternative's cells with their change, the largest |change| (None when a cell has
        no time) and the count of runs without an adjusting time.
    """
    base_s = {(r.controller, r.volt): r.reproduced_s for r in base}
    cells: dict[Alternative, list[SensitivityCell]] = {}
    for key, res in results.items():
        m = res.metrics()
        t, t0 = m["adjusting_time_s"], base_s[(key.controller, key.volt)]
        cells.setdefault(key.alternative, []).append(
            SensitivityCell(
                controller=key.controller,
                volt=key.volt,
                adjusting_time_s=t,
                change_s=None if t is None or t0 is None else t - t0,
                overshoot_deg=m["overshoot_deg"],
            )
        )
    out = {}
    for alt, row in cells.items():
        changes = [abs(x.change_s) for x in row if x.change_s is not None]
        out[alt] = Sensitivity(
            kind=alt.kind,
            field=alt.field,
            value=alt.value,
            table8=row,
            max_abs_change_s=max(changes) if len(changes) == len(row) else None,
            undefined_runs=sum(x.adjusting_time_s is None for x in row),
        )
    return out


def register(
    sens: dict[Alternative, Sensitivity],
    vehicle_alternatives: list[VehicleAlternative],
    vehicle_file: str,
) -> list[Assumption]:
    """The assumptions register: every reading of :mod:`sptoc.readings` and every assumption
    of the vehicle file, each with Table 8 under its alternatives (when measured).

    Parameters
    ----------
    sens : dict of Alternative to Sensitivity
        The measured alternatives (:func:`sensitivities`).
    vehicle_alternatives : list of VehicleAlternative
        The vehicle file's assumptions.
    vehicle_file : str
        The vehicle file, the evidence of its assumptions.

    Returns
    -------
    list of Assumption
        The readings of :data:`sptoc.readings.REGISTER` in order, then the vehicle's.
    """

    def measured(kind, field):
        return [s for s in sens.values() if s.kind == kind and s.field == field]

    chosen = asdict(RD.PAPER)
    out = [
        Assumption(
            reading=f,
            paper=info["paper"],
            chosen=chosen[f],
            alternatives=[x for x in RD.CHOICES[f] if x != chosen[f]],
            evidence=info["evidence"],
            sensitivity=measured("readings", f),
        )
        for f, info in RD.REGISTER.items()
    ]
    out += [
        Assumption(
            reading=f"vehicle:{a.field}",
            paper=a.paper,
            chosen=a.chosen,
            alternatives=[a.alternative],
            evidence=vehicle_file,
            sensitivity=measured("vehicle", a.field),
        )
        for a in vehicle_alternatives
    ]
    return out


def parameter_tables(vehicle) -> ParameterTables:
    """Table 3 (rudder coefficients) and Tables 6-7 (the paper's), with the gains (29) and
    r_max (36) each controller actually runs with at the paper's volts (from the generated
    laws).

    Parameters
    ----------
    vehicle : sptoc.vehicle.Vehicle
        The vehicle (WL-3).

    Returns
    -------
    ParameterTables
        Table 3 as used, Tables 6-7, b0 and T0 of (38), and per volt the scaled gains.
    """
    from sptoc.laws import fuzzy, scaling
    from sptoc.ops import FLOAT
    from sptoc.plants import nominal_nomoto

    t6, t7 = paper().table6, paper().table7
    K0, T0 = nominal_nomoto(vehicle)
    b0, u0 = K0 / T0, vehicle.u0

    def gains(u, table, **extra):
        b, T, kp, kd = scaling.self_tuning(FLOAT, b0, T0, u0, u, table.kp_bar, table.kd_bar)
        return Gains(b, T, kp, kd, **extra)

    scaled = []
    for v in paper().cases.volts:
        u = vehicle.propeller.speed(v)
        r_max = fuzzy.rmax_scaled(FLOAT, t7.r_max0_deg_s, u0, u)
        scaled.append(ScaledRow(v, u, gains(u, t6), gains(u, t7, r_max_deg_s=r_max)))
    c = vehicle.coeffs
    return ParameterTables(
        table3=Table3(c["X_delta"], c["Y_delta"], c["N_delta"], deg(vehicle.delta_max)),
        table6=t6,
        table7=t7,
        b0=b0,
        T0_s=T0,
        scaled=scaled,
    )


def vehicle_summary(vehicle) -> VehicleSummary:
    """The vehicle as the report states it.

    Parameters
    ----------
    vehicle : sptoc.vehicle.Vehicle
        The vehicle of the runs.

    Returns
    -------
    VehicleSummary
        Name, coefficients as the laws take them, delta_max (deg), u0 and the propeller table.
    """
    return VehicleSummary(
        name=vehicle.name,
        coefficients=vehicle.coeffs,
        delta_max_deg=deg(vehicle.delta_max),
        u0_m_s=vehicle.u0,
        propeller=Propeller(list(vehicle.propeller.volts), list(vehicle.propeller.speed_m_s)),
    )


def _metrics(results: dict) -> dict[RunKey, dict]:
    """Each run's metrics, the reasons of its undefined ones last."""
    out = {}
    for k, r in results.items():
        m = r.metrics()
        out[k] = {kk: vv for kk, vv in m.items() if kk != "undefined"} | {
            "undefined": m["undefined"]
        }
    return out


def collect(
    *,
    results: dict,
    optima: Optima | None,
    sensitivity: dict,
    vehicle,
    vehicle_alternatives: list[VehicleAlternative],
    nomoto: dict,
    derivations: dict,
    claims: list,
    figures: list[DrawnFigure],
    real_rudder: RealRudder | None = None,
    real_rudder_lag: LagOptimum | None = None,
    gap_map: GapMapSection | None = None,
    beyond_paper: BeyondPaper | None = None,
) -> Report:
    """Every number of the report.

    ``results`` and ``sensitivity``: Results by RunKey (the paper's runs; Table 8 under each
    alternative), ``derivations`` the derivations' record (``sptoc derive --json``),
    ``figures`` the figures written.

    Parameters
    ----------
    results : dict
        RunKey -> Result of every paper run (:func:`~sptoc.reproduction.runs.paper_runs`).
    optima : Optima or None
        The optima (None: ``--no-optimum``).
    sensitivity : dict
        RunKey -> Result of Table 8 under each alternative (empty: not measured).
    vehicle : sptoc.vehicle.Vehicle
        The vehicle of the runs.
    vehicle_alternatives : list of VehicleAlternative
        The vehicle file's assumptions and their alternatives.
    nomoto : dict
        The vehicle's Nomoto parameters at u0 (the ``sptoc nomoto`` keys).
    derivations : dict
        The derivations' record.
    claims : list of Claim
        The paper's claims, measured.
    figures : list of DrawnFigure
        The figures written.
    real_rudder, real_rudder_lag, gap_map, beyond_paper : optional
        The sections beyond the paper (None: not run).

    Returns
    -------
    Report
        Every number of ``report.md`` and ``results.json``.
    """
    metrics = _metrics(results)
    t8 = table8(metrics, optima)
    equations = derivations["equations"]
    return Report(
        table8=t8,
        tables=parameter_tables(vehicle),
        toc_nomoto=toc_row(metrics, optima),
        nomoto=nomoto,
        vehicle=vehicle_summary(vehicle),
        runs=metrics,
        claims=claims,
        assumptions=register(sensitivities(sensitivity, t8), vehicle_alternatives, vehicle.path),
        errata=[e for e in equations if e["verdict"] != "confirmed"],
        verdict_counts=VerdictCounts(
            *(
                sum(e["verdict"] == v for e in equations)
                for v in ("confirmed", "erratum", "ambiguous")
            )
        ),
        optimum=None if optima is None else optima.table8,
        figures=[p.name for f in figures for p in f.files],
        figure_panels={f.stem: f.description for f in figures},
        real_rudder=real_rudder,
        real_rudder_lag=real_rudder_lag,
        gap_map=gap_map,
        beyond_paper=beyond_paper,
    )
