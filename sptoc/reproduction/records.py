"""The reproduction's typed records, and their serialisation (``results.json``).

Every number of the report travels in one of these dataclasses, from the runs to the Markdown,
the README block and the JSON. :func:`to_json` turns a record into JSON-ready data: fields in
declaration order (that is the order of the keys in ``results.json``), a field's metadata may
rename its key (``key``) or leave it out (``json=False``; ``omit_none``: left out when None),
and mapping keys that are records (run keys) or numbers (volts) are written as ``str(key)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path

from sptoc.paper import Table6, Table7


def to_json(x):
    """JSON-ready data of a record (recursively); other values pass through.

    Parameters
    ----------
    x : object
        A record (a dataclass instance), a dict, a list or tuple, or a plain value.

    Returns
    -------
    object
        Records as dicts of their fields (a field's ``key`` metadata renames it, ``json=False``
        leaves it out, ``omit_none`` leaves it out when None), mapping keys as ``str(key)``,
        tuples as lists; anything else as it is.
    """
    if is_dataclass(x) and not isinstance(x, type):
        out = {}
        for f in fields(x):
            value = getattr(x, f.name)
            if f.metadata.get("json", True) and not (value is None and f.metadata.get("omit_none")):
                out[f.metadata.get("key", f.name)] = to_json(value)
        return out
    if isinstance(x, dict):
        return {(k if isinstance(k, str) else str(k)): to_json(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [to_json(v) for v in x]
    return x


def _key(name: str) -> dict:
    return {"key": name}


OMIT_NONE = {"omit_none": True}


# --- runs -------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Alternative:
    """One alternative of the assumptions register: a reading of ``sptoc.readings``
    (``kind="readings"``, ``value`` its value) or of the vehicle file (``kind="vehicle"``,
    ``value`` the alternative in words)."""

    kind: str
    field: str
    value: str

    def __str__(self) -> str:
        return f"{self.kind}:{self.field}={self.value}"


@dataclass(frozen=True)
class RunKey:
    """One simulation of the reproduction: the paper's case (a named scenario of
    :mod:`sptoc.scenarios`, or ``"table8"`` for the register's re-runs of Table 8) and what
    distinguishes the run within it. ``label`` is the case's own name of the run (its sweep
    entry, e.g. ``"b_scale=0.7, T_scale=0.7"``): it is how the run is written in
    ``results.json`` (:attr:`id`), not part of the key's identity."""

    scenario: str
    controller: str
    volt: float
    b_scale: float = 1.0
    T_scale: float = 1.0
    alternative: Alternative | None = None
    label: str = field(default="nominal", compare=False)

    @property
    def id(self) -> str:
        """``scenario/label``: the run's name in results.json."""
        return f"{self.scenario}/{self.label}"

    @property
    def nominal(self) -> bool:
        """The controller's model is the nominal one (b~ = b0, T~ = T0)."""
        return self.b_scale == 1.0 and self.T_scale == 1.0

    def __str__(self) -> str:
        return self.id if self.alternative is None else f"{self.id} ({self.alternative})"


# --- the optimum --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Trajectory:
    """A minimum-time trajectory (SI): t from the step, heading error, heading from psi0, yaw
    rate, and the rudder on each interval (held to the next node)."""

    t: object
    psi_e: object
    psi: object
    r: object
    delta: object


@dataclass(frozen=True)
class IpoptStatus:
    adjusting: str
    rest: str


@dataclass(frozen=True)
class Optimum:
    """The optima of one case: the minimum 2 % adjusting time and the rest-to-rest minimum time
    (with its first switch), IPOPT's status of each and whether both certificates hold."""

    adjusting_s: float
    rest_s: float
    switch_s: float | None
    ipopt_status: IpoptStatus
    certificate_ok: bool
    trajectory: Trajectory | None = field(default=None, metadata={"json": False})


@dataclass(frozen=True)
class Optima:
    """Each Table 8 case by volt (the WL-3 model (3)), and the Sec. IV-A case (Nomoto)."""

    table8: dict[float, Optimum]
    nomoto: Optimum


# --- the report -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Table8Row:
    volt: float
    controller: str
    paper_s: float
    reproduced_s: float | None
    optimal_s: float | None
    ratio_to_optimal: float | None
    paper_ratio_to_optimal: float | None
    rel_diff_to_paper: float | None
    overshoot_deg: float
    rudder_effort: float
    optimal_rest_to_rest_s: float | None


@dataclass(frozen=True)
class Table3:
    X_delta: float
    Y_delta: float
    N_delta: float
    delta_max_deg: float


@dataclass(frozen=True)
class Gains:
    """A controller's model and gains as scaled by (29) (and r_max of (36) for SPTOC)."""

    b: float
    T_s: float
    kp: float
    kd: float
    r_max_deg_s: float | None = field(default=None, metadata=OMIT_NONE)


@dataclass(frozen=True)
class ScaledRow:
    volt: float
    u_m_s: float
    mcadrc: Gains = field(metadata=_key("mc-adrc"))
    sptoc: Gains = field(metadata=_key("sptoc"))


@dataclass(frozen=True)
class ParameterTables:
    """Table 3, Tables 6-7 (the paper's), b0 and T0 of (38), and the gains as used."""

    table3: Table3
    table6: Table6
    table7: Table7
    b0: float
    T0_s: float
    scaled: list[ScaledRow]


@dataclass(frozen=True)
class PaperToc:
    """The Sec. IV-A results the paper prints."""

    adjusting_time_s: float
    first_reversal_s: float
    psi_e_deg: float
    r_deg_s: float


@dataclass(frozen=True)
class TocRow:
    """Sec. IV-A: the TOC run on the Nomoto model beside the paper's numbers and the optimum."""

    adjusting_time_s: float | None
    first_reversal_s: float | None
    psi_e_at_reversal_deg: float | None
    r_at_reversal_deg_s: float | None
    paper: PaperToc
    optimum: Optimum | None = field(default=None, metadata=OMIT_NONE)


@dataclass(frozen=True)
class Propeller:
    volts: list[float]
    speed_m_s: list[float]


@dataclass(frozen=True)
class VehicleSummary:
    name: str
    coefficients: dict[str, float]
    delta_max_deg: float
    u0_m_s: float
    propeller: Propeller


@dataclass(frozen=True, kw_only=True)
class Claim:
    """A claim of the paper, the measured numbers (by run or by quantity) and the verdict."""

    claim: str
    measured: dict
    spread: float | None = field(default=None, metadata=OMIT_NONE)
    holds: bool
    criterion: str


@dataclass(frozen=True)
class SensitivityCell:
    controller: str
    volt: float
    adjusting_time_s: float | None
    change_s: float | None
    overshoot_deg: float


@dataclass(frozen=True)
class Sensitivity:
    """Table 8 re-run under one alternative, and how far it moved."""

    kind: str
    field: str
    value: str
    table8: list[SensitivityCell]
    max_abs_change_s: float | None
    undefined_runs: int


@dataclass(frozen=True)
class Assumption:
    """An entry of the assumptions register: what the paper says, the reading taken, the
    alternatives, the evidence, and Table 8 under each alternative (when measured)."""

    reading: str
    paper: str
    chosen: str
    alternatives: list[str]
    evidence: str
    sensitivity: list[Sensitivity]


@dataclass(frozen=True)
class VerdictCounts:
    confirmed: int
    erratum: int
    ambiguous: int


@dataclass(frozen=True)
class Panel:
    title: str
    xlabel: str
    ylabel: str


@dataclass(frozen=True)
class FigureDescription:
    """What a figure shows: its title and each visible panel's title and axis labels."""

    title: str
    panels: list[Panel]


@dataclass(frozen=True)
class DrawnFigure:
    """A figure written by the reproduction: its files (PNG, SVG) and what it shows."""

    stem: str
    files: list[Path]
    description: FigureDescription


# --- a real rudder (beyond the paper) -----------------------------------------------------


@dataclass(frozen=True)
class Noise:
    """A level of sensor noise: standard deviations of the heading and the yaw rate."""

    name: str
    heading_deg: float
    rate_deg_s: float


@dataclass(frozen=True)
class RateOptimum:
    """The minimum 2 % adjusting time with the rudder rate-limited at ``rate_deg_s`` (None: the
    ideal rudder), IPOPT's status, its certificate and the trajectory (for the figure)."""

    rate_deg_s: float | None
    adjusting_s: float
    ipopt_status: str
    certificate_ok: bool
    solve_s: float
    trajectory: Trajectory | None = field(default=None, metadata={"json": False})


@dataclass(frozen=True)
class DegradationRow:
    """One controller with one rudder and one noise level: its adjusting time over the optimum
    with the same rudder, overshoot, rudder reversals per second and rudder rate RMS over the
    step-response window (``undefined``: why a number is missing)."""

    controller: str
    rate_deg_s: float | None
    noise: str
    adjusting_time_s: float | None
    optimum_s: float | None
    ratio_to_optimum: float | None
    overshoot_deg: float | None
    reversals_per_s: float | None
    rudder_rate_rms_deg_s: float | None
    undefined: dict


@dataclass(frozen=True)
class RealRudder:
    """The section "a real rudder": the degradation table over rudder rate limits x sensor
    noise, the rate-limited optima it is measured against, the paper's claims under noise and
    the figures."""

    case: str
    rates_deg_s: list[float | None]
    noise: list[Noise]
    optima: list[RateOptimum] | None
    table: list[DegradationRow]
    claims: list[Claim]
    figures: list[str]
    figure_panels: dict[str, FigureDescription]


@dataclass(frozen=True)
class LagOptimum:
    """Beside the section "a real rudder" (its own key, ``real_rudder_lag``): the minimum 2 %
    adjusting time of its case with the rudder rate-limited at ``rate_deg_s`` and the
    simulator's servo lag ``servo_lag_s`` (the OCP sees the same rudder), the lagless optimum at
    that rate (the section's), the lag's excess, the arcs, IPOPT's status, the certificate and
    the largest deviation of the simulator driven open loop with the optimum's command
    (relative)."""

    rate_deg_s: float
    servo_lag_s: float
    adjusting_s: float
    lagless_adjusting_s: float
    excess_s: float
    arcs: str
    ipopt_status: str
    certificate_ok: bool
    simulator_replay: float
    solve_s: float


@dataclass(frozen=True)
class GapMapSection:
    """The certified gap map of the paper's controllers (and SYTOC's, ``beyond_paper``): where
    it comes from, its axes, each controller's ratio range and worst cell, its cells (the rows
    of ``map.json`` of these controllers) and its heat maps."""

    source: str
    plant: str
    steps_deg: list[float]
    volts: list[float]
    controllers: list[str]
    beyond_paper: list[str]
    certified: int
    cells_total: int
    #: controller -> [min, max] of its time over the optimum (None: no cell with a ratio)
    ratio_range: dict[str, list[float] | None]
    #: controller -> its worst cell (the largest ratio)
    worst: dict[str, dict | None]
    #: controller -> the cells without a ratio
    no_number: dict[str, int]
    cells: list[dict]
    figures: list[str]
    wall_s: float


# --- beyond the paper: SYTOC beside SPTOC on the targets, the NMPC peer -------------------


@dataclass(frozen=True)
class ControllerMap:
    """One controller on the gap map against the targets: its ratio range (every cell, and the
    steps 5-150 deg), the worst cell of those, the largest overshoot, the rudder reversals
    inside the band (summed over the cells), the cells without a ratio."""

    controller: str
    ratio_min: float | None
    ratio_max: float | None
    target_ratio_min: float | None
    target_ratio_max: float | None
    worst_volt: float | None
    worst_step_deg: float | None
    overshoot_max_deg: float
    reversals_in_band: int
    cells_without_ratio: int


@dataclass(frozen=True)
class CornerRow:
    """A controller at a Table 8 case with the model error b~ = b_scale b0, T~ = T_scale T0."""

    controller: str
    volt: float
    b_scale: float
    T_scale: float
    adjusting_time_s: float | None
    optimal_s: float | None
    ratio: float | None
    overshoot_deg: float


@dataclass(frozen=True)
class NmpcRow:
    """The NMPC peer on one cell: its ratio to the cell's certified optimum, its solves (wall
    seconds: the first, at the setpoint change, then the warm re-solves) and the solving time
    per control sample of the manoeuvre (from the step to its adjusting time)."""

    volt: float
    step_deg: float
    adjusting_time_s: float | None
    optimal_s: float | None
    ratio: float | None
    overshoot_deg: float
    solves: int
    first_solve_s: float | None
    mean_solve_s: float | None
    max_solve_s: float | None
    solve_ms_per_sample: float
    sample_ms: float


@dataclass(frozen=True)
class MonteCarloSummary:
    """The Monte-Carlo robustness study (:mod:`sptoc.verify.montecarlo`): where it comes from,
    its draws per controller and seed, each controller's statistics (the ratio to the certified
    optimum of the run's own step, the overshoot, the failures), its failed checks, its
    figures."""

    source: str
    draws: int
    seed: int
    optima: int
    stats: list  # sptoc.verify.montecarlo.Stats, one per controller
    failures: list[str]
    figures: list[str]


@dataclass(frozen=True)
class BeyondPaper:
    """The section "beyond the paper": SPTOC's and SYTOC's summaries on the gap map (its
    ``map_source``), the model-error corners, the NMPC's cells with SYTOC's ratio beside."""

    plant: str
    map_source: str
    steps_deg: list[float]
    volts: list[float]
    maps: list[ControllerMap]
    corners: list[CornerRow]
    nmpc: list[NmpcRow]
    nmpc_sytoc_ratio: list[float | None]
    montecarlo: MonteCarloSummary | None = None


@dataclass(frozen=True)
class Report:
    """Every number of the reproduction (``results.json`` is :func:`to_json` of it).

    ``nomoto`` is :func:`sptoc.nomoto.nomoto_params`, ``runs`` each run's
    :meth:`sptoc.results.Result.metrics`, ``errata`` the derivations' equation records whose
    verdict is not "confirmed" (as ``sptoc derive --json`` writes them).
    """

    table8: list[Table8Row]
    tables: ParameterTables
    toc_nomoto: TocRow
    nomoto: dict[str, float]
    vehicle: VehicleSummary
    runs: dict[RunKey, dict]
    claims: list[Claim]
    assumptions: list[Assumption]
    errata: list[dict]
    verdict_counts: VerdictCounts
    optimum: dict[float, Optimum] | None
    figures: list[str]
    figure_panels: dict[str, FigureDescription]
    real_rudder: RealRudder | None = field(default=None, metadata=OMIT_NONE)
    #: the lagged optimum beside the real rudder's section, None without it
    real_rudder_lag: LagOptimum | None = field(default=None, metadata=OMIT_NONE)
    #: the certified gap map's section (:mod:`sptoc.reproduction.gapmap`), None without one
    gap_map: GapMapSection | None = field(default=None, metadata=OMIT_NONE)
    beyond_paper: BeyondPaper | None = field(default=None, metadata=OMIT_NONE)
