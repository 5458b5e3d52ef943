"""What the reproduction simulates: the runs of Section IV and Table 8, each under a
:class:`~sptoc.reproduction.records.RunKey`, and how they are run (in worker processes).

The paper's cases are named scenarios of :mod:`sptoc.scenarios`; a case that compares several
runs (Fig. 12's +-30 %, MC-ADRC beside SPTOC in Figs. 14, 16, 17, ...) expands into one run per
sweep entry. Table 8 reports the runs of Figs. 14, 16 and 17 (:func:`table8_key`).
"""

from __future__ import annotations

from dataclasses import replace

from sptoc import readings as RD
from sptoc.executor import process_pool
from sptoc.paper import paper
from sptoc.reproduction.records import Alternative, RunKey
from sptoc.scenarios import SCENARIOS, Scenario, table8_scenario

#: The cases of Section IV the figures and tables need (mcadrc-3v is mcadrc-perturbed's first
#: run), in the paper's order.
PAPER_CASES = (
    "toc-nomoto",
    "mcadrc-perturbed",
    "mcadrc-selftuning",
    "sptoc-3v",
    "sptoc-perturbed",
    "sptoc-1v",
    "sptoc-5v",
)

#: The register's re-runs of Table 8 (RunKey.scenario of a sensitivity run).
TABLE8 = "table8"


def run_key(case: str, sc: Scenario, alternative: Alternative | None = None) -> RunKey:
    """The key of run ``sc`` of the paper's case ``case``.

    Parameters
    ----------
    case : str
        The paper's case (a scenario name of :data:`PAPER_CASES`, or :data:`TABLE8`).
    sc : Scenario
        One run of it.
    alternative : optional
        The register's alternative the run varies (None: the paper's reading).

    Returns
    -------
    RunKey
        Case, controller, volt, b_scale, T_scale, alternative and label (``nominal`` when the
        run has none).
    """
    return RunKey(
        case, sc.controller, sc.volt, sc.b_scale, sc.T_scale, alternative, sc.label or "nominal"
    )


def paper_runs() -> dict[RunKey, Scenario]:
    """Every simulation of Section IV, in the paper's order.

    Returns
    -------
    dict of RunKey to Scenario
        Each run of each case of :data:`PAPER_CASES` (their sweeps expanded).
    """
    return {run_key(name, sc): sc for name in PAPER_CASES for sc in SCENARIOS[name].runs()}


def _inputs(sc: Scenario) -> Scenario:
    return replace(sc, name="", label="", description="")


def table8_key(controller: str, volt: float) -> RunKey:
    """The paper run whose adjusting time Table 8 reports for (controller, volt): the run with
    the inputs of :func:`sptoc.scenarios.table8_scenario` (Fig. 14 at 3 V, Figs. 16-17).

    Parameters
    ----------
    controller : str
        A Table 8 controller (``mc-adrc``, ``sptoc``).
    volt : float
        A Table 8 voltage.

    Returns
    -------
    RunKey
        The key in :func:`paper_runs` of that run.
    """
    t8 = _inputs(table8_scenario(controller, volt))
    return next(k for k, sc in paper_runs().items() if _inputs(sc) == t8)


def table8_runs(
    readings=RD.PAPER, vehicle="wl3", window_only=False, alternative: Alternative | None = None
) -> dict[RunKey, Scenario]:
    """The six Table 8 runs (the paper's cells, in its order) under ``readings`` on
    ``vehicle`` (a name, a path or a :class:`~sptoc.vehicle.Vehicle` record); ``window_only``
    ends them at the disturbance's onset (for sweeps: the step-response window, and so the
    adjusting time, is the same). ``alternative`` names what the runs vary, in their keys.

    Parameters
    ----------
    readings : Readings
        The readings of the runs (default the paper's).
    vehicle : str, Path or Vehicle
        The vehicle (default ``wl3``).
    window_only : bool
        End each run at the disturbance's onset, without the disturbance.
    alternative : optional
        What the runs vary (None: the paper's reading).

    Returns
    -------
    dict of RunKey to Scenario
        One run per Table 8 cell, keyed under :data:`TABLE8`.
    """
    out = {}
    for controller, volt in paper().table8:
        sc = table8_scenario(controller, volt).with_(readings=readings, vehicle=vehicle)
        if window_only:
            sc = sc.with_(disturbance=False, duration=sc.dist_t)
        out[RunKey(TABLE8, controller, volt, alternative=alternative, label=sc.label)] = sc
    return out


def _simulate(args):
    from sptoc.simulation import simulate

    sc, path = args
    return simulate(sc, path=path)


def run_many(scenarios: dict, jobs: int, path: str, progress=None) -> dict:
    """Simulate a dict of scenarios (in ``jobs`` processes when > 1); same keys, Results.

    Parameters
    ----------
    scenarios : dict
        Key -> Scenario.
    jobs : int
        Processes (1, or a single scenario: in this process).
    path : str
        Simulation path of every run.
    progress : callable, optional
        Called with ``simulated KEY`` after each run.

    Returns
    -------
    dict
        Key -> Result, in the order of ``scenarios``.
    """
    keys = list(scenarios)
    out = {}
    if jobs > 1 and len(keys) > 1:
        with process_pool(jobs) as pool:
            done = pool.map(_simulate, [(scenarios[k], path) for k in keys])
            for k, res in zip(keys, done, strict=True):
                out[k] = res
                if progress:
                    progress(f"simulated {k}")
    else:
        for k in keys:
            out[k] = _simulate((scenarios[k], path))
            if progress:
                progress(f"simulated {k}")
    return out
