"""Simulate a scenario: the path dispatcher on top of the run set-up and the two paths.

    simulation (simulate, simulate_runs)
        -> reference (run_reference: the readable per-sample loop on floats)
        -> fastpath (run_fast: the same sample traced in CasADi, compiled, rolled out)
            -> runsetup (Setup, build: the scenario checked and made concrete)
            -> sampling (the per-sample semantics both paths run)

``simulate(scenario, path)`` builds the scenario's :class:`~sptoc.runsetup.Setup` once and runs
it on the path named (``PATHS``); both paths return the same :class:`~sptoc.results.Result`
(to rounding: ``tests/test_fastpath.py``). ``build``, ``Setup`` and ``run_reference`` are
re-exported here, where the Python API finds them.
"""

from __future__ import annotations

import warnings

from sptoc.errors import InputError
from sptoc.fastpath import run_fast
from sptoc.reference import run_reference
from sptoc.results import Result
from sptoc.runsetup import Setup, build
from sptoc.scenarios import Scenario

#: path name -> its runner ``run(setup, progress) -> Result``
PATHS = {"reference": run_reference, "fast": run_fast}


def simulate(scenario: Scenario, path: str = "reference", progress=None) -> Result:
    """Run one scenario (its sweep is ignored: see :func:`simulate_runs`).

    A controller that cannot be traced into the compiled loop (it calls an optimiser from
    Python, the NMPC peer) runs on the reference path, with a warning.

    Parameters
    ----------
    scenario : Scenario
        The run; checked and made concrete by :func:`sptoc.runsetup.build`.
    path : str
        A key of :data:`PATHS`: ``"reference"`` (the Python loop) or ``"fast"`` (compiled).
    progress : callable, optional
        Called with the fraction done (0..1).

    Returns
    -------
    Result
        The run's signals and metrics (the same on both paths, to rounding).

    Raises
    ------
    InputError
        An unknown ``path``, or a scenario :func:`~sptoc.runsetup.build` refuses.
    """
    if path not in PATHS:
        raise InputError(f"unknown simulation path {path!r}; choose one of: {', '.join(PATHS)}")
    su = build(scenario)
    if path == "fast" and not su.controller.traceable:
        path = "reference"
        if not getattr(su.controller, "reference_path_said", False):  # a plug-in said it
            warnings.warn(
                f"the {su.controller.name} controller cannot be traced into the compiled loop "
                "(it calls an optimiser from Python): running it on the reference path",
                stacklevel=2,
            )
    return PATHS[path](su, progress)


def simulate_runs(scenario: Scenario, path: str = "reference", progress=None) -> list[Result]:
    """Every run of a scenario's sweep (or the scenario alone), in order.

    Parameters
    ----------
    scenario : Scenario
        The scenario; :meth:`Scenario.runs` gives its runs.
    path : str
        As :func:`simulate`.
    progress : callable, optional
        Called with the fraction of all the runs done (0..1).

    Returns
    -------
    list of Result
        One per run, in the order of :meth:`Scenario.runs`.
    """
    runs = scenario.runs()
    out = []
    for i, sc in enumerate(runs):
        sub = None if progress is None else (lambda f, i=i: progress((i + f) / len(runs)))
        out.append(simulate(sc, path, sub))
    return out


__all__ = ["PATHS", "Setup", "build", "run_reference", "simulate", "simulate_runs"]
