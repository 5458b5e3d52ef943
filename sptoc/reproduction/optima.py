"""The optima that ``sptoc reproduce`` puts beside the paper's numbers.

- each Table 8 case (a 30 deg step on the WL-3 model (3) at the paper's volts, the plant the
  controllers are simulated on): the minimum achievable 2 % adjusting time (the paper's metric)
  and the rest-to-rest minimum time, each with IPOPT's status and its certificate;
- the Section IV-A case (30 deg on the Nomoto model): rest-to-rest optimum and its trajectory
  (for Fig. 11), and the minimum adjusting time.

The solves are independent, so they run in worker processes when ``jobs`` > 1.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sptoc.executor import process_pool
from sptoc.paper import paper
from sptoc.reproduction.records import IpoptStatus, Optima, Optimum, Trajectory
from sptoc.scenarios import SCENARIOS, table8_scenario
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario

METRICS = ("adjusting", "rest")


@dataclass(frozen=True)
class Case:
    """One solve: a Table 8 case (``volt``) or the Sec. IV-A case (``volt`` None), and the
    metric minimised."""

    volt: float | None
    metric: str

    def __str__(self) -> str:
        where = "nomoto" if self.volt is None else f"wl3 {self.volt:g} V"
        return f"optimum {where} {self.metric}"


@dataclass(frozen=True)
class Solved:
    tf_s: float
    switch_times_s: list[float]
    ipopt_status: str
    certificate_ok: bool
    trajectory: Trajectory | None


def _solve(case: Case) -> tuple[Case, Solved]:
    sc = SCENARIOS["toc-nomoto"] if case.volt is None else table8_scenario("sptoc", case.volt)
    opt = solve_optimum(model_from_scenario(sc), case.metric)
    trajectory = None
    if case.volt is None and case.metric == "rest":
        tr = opt.refined
        psi_e, r = tr.x[0], tr.x[1]
        delta = np.append(tr.u, tr.u[-1])  # rudder on each interval, held to the next node
        trajectory = Trajectory(tr.t, psi_e, opt.model.step - psi_e, r, delta)
    return case, Solved(opt.tf, opt.switch_times, opt.refined.status, opt.ok, trajectory)


def _optimum(done: dict[Case, Solved], volt: float | None) -> Optimum:
    a, r = (done[Case(volt, m)] for m in METRICS)
    return Optimum(
        adjusting_s=a.tf_s,
        rest_s=r.tf_s,
        switch_s=(r.switch_times_s or [None])[0],
        ipopt_status=IpoptStatus(a.ipopt_status, r.ipopt_status),
        certificate_ok=a.certificate_ok and r.certificate_ok,
        trajectory=r.trajectory,
    )


def optima(progress=None, jobs: int = 2) -> Optima:
    """The optimum of every Table 8 case and of the Sec. IV-A case; a solve that does not
    converge raises SolverFailed (never a number).

    Parameters
    ----------
    progress : callable, optional
        Called with each solved case's name.
    jobs : int
        Processes (one solve each at a time; 1: in this process).

    Returns
    -------
    Optima
        Per Table 8 volt and for Sec. IV-A: the minimum 2 % adjusting time and rest-to-rest
        time, the first switch, the IPOPT statuses and whether both certificates hold.

    Raises
    ------
    SolverFailed
        A solve that does not converge.
    """
    volts = paper().cases.volts
    cases = [Case(v, m) for v in (*volts, None) for m in METRICS]
    done = {}
    if jobs > 1:
        with process_pool(jobs) as pool:
            for case, solved in pool.map(_solve, cases):
                done[case] = solved
                if progress:
                    progress(str(case))
    else:
        for case in cases:
            done[case] = _solve(case)[1]
            if progress:
                progress(str(case))
    return Optima({v: _optimum(done, v) for v in volts}, _optimum(done, None))
