"""The section "beyond the paper": SYTOC beside SPTOC on the targets, and the NMPC peer.

Measured against the certified minimum 2 % adjusting time of the very plant (WL-3, model (3),
disturbance off, the Table 8 set-up), on the gap map the reproduction shows
(:mod:`sptoc.reproduction.gapmap`: the coarse map solved in the run, or the full map of
``--map DIR``):

- each controller's summary against the targets (:func:`controller_map`): the ratio over every
  cell and over the steps 5-150 deg, the worst of those cells, the largest overshoot, the rudder
  reversals inside the band;
- the four corners of the model error (b~ and T~ each off by 30 %, Sec. IV-B) at the Table 8
  cases, SPTOC beside SYTOC, over the map's optimum of the case;
- the NMPC peer (:mod:`sptoc.verify.nmpc`, the reference path) on cells of the map
  (:data:`NMPC_CELLS`: the Table 8 cases and 5 deg at 3 V): its ratio to the same optimum beside
  SYTOC's, and its computing time per solve and per control sample.

The rate-limit and noise table with SYTOC in it is the section "a real rudder"
(:mod:`sptoc.reproduction.rudder`, every registered controller); the report shows its SPTOC and
SYTOC rows beside each other here.
"""

from __future__ import annotations

import numpy as np

from sptoc.reproduction.records import BeyondPaper, ControllerMap, CornerRow, NmpcRow
from sptoc.scenarios import CASES

#: the controllers of the map, the paper's first
MAP_CONTROLLERS = ("sptoc", "sytoc")
#: the model errors (b_scale, T_scale): the four corners of +-30 % (Sec. IV-B's perturbation)
CORNERS = tuple((b, t) for b in CASES.perturbation for t in CASES.perturbation)
#: the NMPC's cells (volt, step deg): the Table 8 cases, and the short step of 5 deg at 3 V
NMPC_CELLS = tuple((v, CASES.step_deg) for v in CASES.volts) + ((3.0, 5.0),)
#: the steps of the targets (deg): the map's 2 and 180 deg lie outside them
TARGET_STEPS = (5.0, 150.0)


def controller_map(m, controller: str) -> ControllerMap:
    """One controller's summary of the map: ratio range (all cells and the targets' steps), the
    worst cell, the largest overshoot, the rudder reversals inside the band.

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map.
    controller : str
        One of its controllers.

    Returns
    -------
    ControllerMap
        The summary (the worst cell over the targets' steps :data:`TARGET_STEPS` when any has
        a ratio, else over all).
    """
    cells = [c for c in m.cells if c.controller == controller]
    rated = [c for c in cells if c.ratio is not None]
    target = [c for c in rated if TARGET_STEPS[0] <= c.step_deg <= TARGET_STEPS[1]]
    worst = max(target or rated, key=lambda c: c.ratio, default=None)
    reversals = [
        c.rudder_reversals_in_band for c in cells if c.rudder_reversals_in_band is not None
    ]
    return ControllerMap(
        controller=controller,
        ratio_min=min((c.ratio for c in rated), default=None),
        ratio_max=max((c.ratio for c in rated), default=None),
        target_ratio_min=min((c.ratio for c in target), default=None),
        target_ratio_max=None if worst is None or not target else worst.ratio,
        worst_volt=None if worst is None else worst.volt,
        worst_step_deg=None if worst is None else worst.step_deg,
        overshoot_max_deg=max(c.overshoot_deg for c in cells),
        reversals_in_band=sum(reversals),
        cells_without_ratio=len(cells) - len(rated),
    )


def optimum_of(m, volt: float, step_deg: float) -> float | None:
    """The certified optimum (s) of the map's cell, None when the cell has none.

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map.
    volt, step_deg : float
        The cell.

    Returns
    -------
    float or None
        The cell's ``optimal_s``.
    """
    return next((o.optimal_s for o in m.optima if (o.volt, o.step_deg) == (volt, step_deg)), None)


def _ratio(t, opt):
    return None if t is None or opt is None else t / opt


def corners(m, progress=None) -> list[CornerRow]:
    """SPTOC and SYTOC at the Table 8 cases (those of the map's volts) with the model error of
    each corner.

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map whose optima of the Table 8 cells are the references.
    progress : callable, optional
        Called once per controller and volt.

    Returns
    -------
    list of CornerRow
        One per controller, volt and corner of :data:`CORNERS` (b~, T~ scales).
    """
    from sptoc.simulation import simulate
    from sptoc.verify.gap import Case, horizon_s

    rows = []
    for ctrl in MAP_CONTROLLERS:
        for volt in (v for v in CASES.volts if v in m.volts):
            opt = optimum_of(m, volt, CASES.step_deg)
            for b_scale, T_scale in CORNERS:
                sc = Case("wl3", volt, CASES.step_deg).scenario(ctrl)
                sc = sc.with_(b_scale=b_scale, T_scale=T_scale)
                after = horizon_s(opt or 0.0)
                met = simulate(sc.with_(duration=sc.t_step + after), path="fast").metrics()
                t = met["adjusting_time_s"]
                rows.append(
                    CornerRow(
                        ctrl, volt, b_scale, T_scale, t, opt, _ratio(t, opt), met["overshoot_deg"]
                    )
                )
            if progress is not None:
                progress(f"corners: {ctrl} {volt:g} V")
    return rows


def nmpc_row(m, volt: float, step_deg: float) -> NmpcRow:
    """The NMPC on one cell (reference path): its ratio to the map's optimum, its solves.

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map whose optimum of the cell is the reference.
    volt : float
        The cell's voltage.
    step_deg : float
        The cell's step (deg).

    Returns
    -------
    NmpcRow
        Adjusting time, optimum, ratio, overshoot, the solves' count and first, mean and max
        wall seconds, and the solving time per control sample over the manoeuvre.
    """
    import warnings

    from sptoc.simulation import simulate
    from sptoc.verify.gap import Case, horizon_s

    opt = optimum_of(m, volt, step_deg)
    sc = Case("wl3", volt, step_deg).scenario("nmpc")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the reference path is its only path
        res = simulate(sc.with_(duration=sc.t_step + horizon_s(opt or 0.0)), path="reference")
    met = res.metrics()
    t = met["adjusting_time_s"]
    solves = np.asarray(res.signals["solve_s"])
    made = solves[solves > 0]
    # the manoeuvre: the samples from the step to the band entry it keeps (or to the end)
    n_samples = int(round((t if t is not None else res.t[-1] - res.t[res.k_step]) / sc.ts)) + 1
    return NmpcRow(
        volt=volt,
        step_deg=step_deg,
        adjusting_time_s=t,
        optimal_s=opt,
        ratio=_ratio(t, opt),
        overshoot_deg=met["overshoot_deg"],
        solves=int(made.size),
        first_solve_s=float(made[0]) if made.size else None,
        mean_solve_s=float(made.mean()) if made.size else None,
        max_solve_s=float(made.max()) if made.size else None,
        solve_ms_per_sample=1e3 * float(made.sum()) / n_samples,
        sample_ms=1e3 * sc.ts,
    )


def beyond_paper(m, source: str, progress=None, nmpc_cells=NMPC_CELLS) -> BeyondPaper:
    """The section on the gap map ``m`` (:class:`sptoc.verify.gapmap.GapMap` with SPTOC and
    SYTOC; ``source`` says where it comes from): the summaries, the corners, the NMPC on
    ``nmpc_cells`` (volt, step deg).

    Parameters
    ----------
    m : sptoc.verify.gapmap.GapMap
        The map the section reads (its optima are the corners' and the NMPC's).
    source : str
        Where the map comes from.
    progress : callable, optional
        Called with each piece of work (:func:`work` of them).
    nmpc_cells : sequence of (float, float)
        The NMPC's cells (volt, step deg).

    Returns
    -------
    BeyondPaper
        The controllers' map summaries, the corners, the NMPC rows and SYTOC's ratio on the
        NMPC's cells (its Monte-Carlo study is added by the caller).
    """
    nmpc = []
    for volt, step in nmpc_cells:
        nmpc.append(nmpc_row(m, volt, step))
        if progress is not None:
            progress(f"nmpc {volt:g} V {step:g} deg")
    sytoc = {(c.volt, c.step_deg): c.ratio for c in m.cells if c.controller == "sytoc"}
    return BeyondPaper(
        plant="WL-3 model (3), disturbance off, the Table 8 set-up (self-tuning away from 3 V)",
        map_source=source,
        steps_deg=list(m.steps_deg),
        volts=list(m.volts),
        maps=[controller_map(m, c) for c in MAP_CONTROLLERS],
        corners=corners(m, progress),
        nmpc=nmpc,
        nmpc_sytoc_ratio=[sytoc.get(cell) for cell in nmpc_cells],
    )


def work() -> int:
    """The pieces of work :func:`beyond_paper` reports to ``progress``: a progress bar's total.

    Returns
    -------
    int
        The NMPC's cells and the corners' (controller, volt) pairs.
    """
    return len(NMPC_CELLS) + len(MAP_CONTROLLERS) * len(CASES.volts)


__all__ = ["CORNERS", "MAP_CONTROLLERS", "NMPC_CELLS", "beyond_paper", "controller_map", "work"]
