"""The certified gap map: every controller's 2 % adjusting time over the optimum, cell by cell.

A cell is one heading step at one propeller voltage on one plant (:data:`STEPS_DEG` x
:data:`VOLTS`, the Table 8 set-up of :class:`sptoc.verify.gap.Case`). Its optimum is the minimum
2 % adjusting time on the very plant the controllers run on (:func:`solve_optimum` of
``model_from_scenario``, metric ``adjusting``: direct method, switch-time refinement,
Pontryagin certificate); each controller's run and measures are
:func:`sptoc.verify.gap.run_controller`'s, for :func:`sptoc.verify.gap.horizon_s` of the optimum
(the gap table's run length). A cell has a number only when it has one honestly:

- the optimum's IPOPT solves all converged (else ``reason`` names the status) and every
  certificate check holds (else ``reason`` names the failed checks; ``certified`` is false and
  the cell has no ``optimal_s`` nor ``ratio``: an uncertified optimum is not a lower bound);
- the controller keeps the 2 % band within the run (else ``reason`` says so; the run then lasts
  ``sptoc.runsetup.settle_window_s`` when there is no optimum to size it).

No controller may beat a certified optimum: a ratio below 1 - ``RATIO_TOL`` is a failure.

Warm start, along the voltage axis (:class:`Chain`: one step, the voltages in increasing order,
solved one after the other): the direct solve of a cell starts from the previous voltage's
direct solution, its control interval by interval on its counted phase stretched by the ratio
of the Nomoto time constants T (model (3) is similar in speed: at a fixed step the manoeuvre's
times scale with T), with the states this cell's plant reaches under that control. It replaces
the shooting of the bang-bang guess; the refinement and the certificate's twin start from the
direct solution as always. The map's NLPs are built as MX
(:class:`sptoc.verify.phases.Settings`): the build, not IPOPT, dominates an SX-expanded solve.

With ``method`` ``auto`` a cell whose previous voltage has a certified
optimum is solved from that optimum's arcs by the switching-time solver
(:mod:`sptoc.verify.structured`: no direct solve), the direct method otherwise or when the
structure does not hold; each optimum's record says which (``method``, ``fallback_reason``).

The chains are the tasks of :mod:`sptoc.executor` (local processes or Dask), one per step.
"""

from __future__ import annotations

import sys
import time
from dataclasses import asdict, dataclass, field

from sptoc.errors import InputError, SolverFailed
from sptoc.verify import structured
from sptoc.verify.gap import (
    CONTROLLERS,
    NEVER_KEEPS_BAND,
    RATIO_TOL,
    Case,
    horizon_s,
    ratio_ok,
    run_controller,
)
from sptoc.verify.optimum import Optimum, solve_optimum
from sptoc.verify.phases import Settings
from sptoc.verify.scenario import model_from_scenario

STEPS_DEG = (2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 90.0, 120.0, 150.0, 180.0)
VOLTS = (1.0, 2.0, 3.0, 4.0, 5.0)
#: how the map's NLPs are built and solved (MX: fast to build; IPOPT's iteration cap)
SETTINGS = Settings(expand=False)


@dataclass(frozen=True)
class CellOptimum:
    """The optimum of one cell, or why there is none."""

    plant: str
    volt: float
    step_deg: float
    #: the minimum 2 % adjusting time (s), only when solved and certified
    optimal_s: float | None
    certified: bool
    reason: str | None
    #: every IPOPT solve converged (then ``tf_s`` is the refined optimum, certified or not)
    converged: bool
    tf_s: float | None = None
    switch_times_s: tuple[float, ...] = ()
    ipopt_status: str | None = None
    failed_checks: tuple[str, ...] = ()
    solve_s: float = 0.0
    #: CPU seconds of this process in the solve (the wall time above includes waiting for a
    #: core on a loaded machine)
    cpu_s: float = 0.0
    #: IPOPT iterations of the direct, refined and certificate solves
    iterations: dict = field(default_factory=dict)
    #: wall seconds of IPOPT alone in the direct solve (where the warm start acts)
    direct_solve_s: float | None = None
    warm_started: bool = False
    #: how the optimum was solved (sptoc.verify.structured): ``direct`` or ``structured``, and
    #: why the direct method ran where a structured solve was tried (None otherwise)
    method: str = "direct"
    fallback_reason: str | None = None


@dataclass(frozen=True)
class Cell:
    """One controller on one cell: a row of ``map.json``'s ``cells``."""

    plant: str
    controller: str
    volt: float
    step_deg: float
    controller_s: float | None
    optimal_s: float | None
    ratio: float | None
    overshoot_deg: float
    rudder_reversals_in_band: int | None
    certified: bool
    reason: str | None
    #: wall and CPU seconds of the controller's simulation and its metrics
    simulate_s: float
    simulate_cpu_s: float

    @property
    def ok(self) -> bool:
        return ratio_ok(self.ratio)


def solve_cell(
    case: Case,
    n: int = 100,
    settings: Settings = SETTINGS,
    warm: Optimum | None = None,
    method: str = "direct",
    start_from: Optimum | None = None,
) -> tuple[CellOptimum, Optimum | None]:
    """The certified optimum of ``case`` (adjusting metric), warm-started from ``warm``, the
    optimum of a neighbouring cell with a direct solution (see the module docstring), or with
    ``method`` ``structured``/``auto`` solved from the arcs of ``start_from``, a certified
    neighbour (:func:`sptoc.verify.structured.solve`); the record and the optimum (None when a
    solve failed)."""
    model = model_from_scenario(case.scenario())
    start, cpu = time.perf_counter(), time.process_time()
    guess = None if warm is None else (warm.direct, model.nomoto_KT[1] / warm.model.nomoto_KT[1])
    where = {"plant": case.plant, "volt": case.volt, "step_deg": case.step_deg}
    try:
        solved = structured.solve(
            model,
            "adjusting",
            method,
            start_from,
            n,
            settings,
            direct=lambda: solve_optimum(model, "adjusting", n, settings=settings, warm=guess),
        )
        opt = solved.optimum
    except SolverFailed as exc:
        detail = "" if exc.status in str(exc) else f": {exc}"
        reason = f"optimum not solved: IPOPT status {exc.status}{detail}"
        failed = CellOptimum(
            **where,
            optimal_s=None,
            certified=False,
            reason=reason,
            converged=False,
            ipopt_status=exc.status,
            solve_s=time.perf_counter() - start,
            warm_started=warm is not None,
        )
        return failed, None
    bad = opt.failed_checks
    solves = {"direct": opt.direct, "refined": opt.refined, "certified": opt.certified}
    if opt.direct is None:
        del solves["direct"]
    record = CellOptimum(
        **where,
        optimal_s=None if bad else opt.tf,
        certified=not bad,
        reason=f"optimum not certified: check(s) {', '.join(bad)} failed" if bad else None,
        converged=True,
        tf_s=opt.tf,
        switch_times_s=tuple(opt.switch_times),
        ipopt_status=opt.refined.status,
        failed_checks=bad,
        solve_s=opt.elapsed_s,
        cpu_s=time.process_time() - cpu,
        iterations={
            k: t.iterations
            for k, t in solves.items()
            if k != "certified" or opt.certified is not opt.refined
        },
        direct_solve_s=None if opt.direct is None else opt.direct.solve_s,
        warm_started=warm is not None,
        method=solved.method,
        fallback_reason=solved.reason,
    )
    return record, opt


def run_cell(case: Case, optimum: CellOptimum, controllers=CONTROLLERS) -> list[Cell]:
    """The row of each of ``controllers`` on ``case`` against its optimum's record."""
    from sptoc.runsetup import build, settle_window_s

    if optimum.converged:
        horizon = horizon_s(optimum.tf_s)
    else:
        horizon = settle_window_s(build(case.scenario(controllers[0])))
    cells = []
    for ctrl in controllers:
        cpu = time.process_time()
        run = run_controller(case, ctrl, horizon)
        cpu = time.process_time() - cpu
        t, t_opt = run.adjusting_s, optimum.optimal_s
        reason = optimum.reason
        if t is None:
            reason = f"the controller {NEVER_KEEPS_BAND} ({horizon:g} s after the step)" + (
                f"; {reason}" if reason else ""
            )
        cells.append(
            Cell(
                plant=case.plant,
                controller=ctrl,
                volt=case.volt,
                step_deg=case.step_deg,
                controller_s=t,
                optimal_s=t_opt,
                ratio=None if t is None or t_opt is None else t / t_opt,
                overshoot_deg=run.overshoot_deg,
                rudder_reversals_in_band=run.reversals_in_band,
                certified=optimum.certified,
                reason=reason,
                simulate_s=run.elapsed_s,
                simulate_cpu_s=cpu,
            )
        )
    return cells


def map_cell(
    case: Case,
    controllers=CONTROLLERS,
    n: int = 100,
    settings: Settings = SETTINGS,
    warm: Optimum | None = None,
    method: str = "direct",
    start_from: Optimum | None = None,
) -> tuple[CellOptimum, list[Cell], Optimum | None]:
    """One cell: its optimum (:func:`solve_cell`) and the rows of ``controllers``
    (:func:`run_cell`); any controller of the registry or a registered peer."""
    record, opt = solve_cell(case, n, settings, warm, method, start_from)
    return record, run_cell(case, record, controllers), opt


@dataclass(frozen=True)
class Chain:
    """A task of the map: one step on one plant at ``volts`` (increasing), solved in order, each
    optimum warm-started from the previous voltage's (``warm``)."""

    plant: str
    step_deg: float
    volts: tuple[float, ...]
    controllers: tuple[str, ...]
    n: int = 100
    settings: Settings = SETTINGS
    warm: bool = True
    #: say each cell on stderr when it is done (from the worker)
    progress: bool = False
    #: how each optimum is solved (:func:`check_method`): with ``auto`` from the previous
    #: voltage's certified optimum
    method: str = "direct"


def run_chain(chain: Chain) -> tuple[list[CellOptimum], list[Cell]]:
    """The optima and the rows of one chain (a pure function of it: an executor's task). The
    direct method's warm start is the last optimum with a direct solution, a structured solve's
    start the last certified optimum."""
    optima, cells, prev, certified = [], [], None, None
    for volt in chain.volts:
        case = Case(chain.plant, volt, chain.step_deg)
        record, rows, opt = map_cell(
            case,
            chain.controllers,
            chain.n,
            chain.settings,
            prev if chain.warm else None,
            chain.method,
            certified,
        )
        optima.append(record)
        cells += rows
        if opt is not None and opt.direct is not None:
            prev = opt
        if record.certified:
            certified = opt
        if chain.progress:
            what = "certified" if record.certified else record.reason
            print(
                f"sptoc verify --map: {case.plant} {volt:g} V {case.step_deg:g} deg: optimum "
                f"{what} ({record.method}, {record.solve_s:.1f} s)",
                file=sys.stderr,
                flush=True,
            )
    return optima, cells


@dataclass(frozen=True)
class GapMap:
    """The map: its cells (one per controller and cell), the optima, the failures."""

    plant: str
    steps_deg: tuple[float, ...]
    volts: tuple[float, ...]
    controllers: tuple[str, ...]
    optima: tuple[CellOptimum, ...]
    cells: tuple[Cell, ...]
    wall_s: float
    workers: int
    warm: bool

    @property
    def failures(self) -> list[str]:
        return [
            f"{c.plant} {c.volt:g} V {c.step_deg:g} deg {c.controller}: ratio {c.ratio:.6f} < "
            f"1 - {RATIO_TOL:g}: the controller beats the certified optimum, so the OCP or the "
            "simulation is wrong"
            for c in self.cells
            if not c.ok
        ]

    @property
    def ok(self) -> bool:
        return not self.failures

    def ratio_range(self, controller: str) -> tuple[float, float] | None:
        r = [c.ratio for c in self.cells if c.controller == controller and c.ratio is not None]
        return (min(r), max(r)) if r else None

    @classmethod
    def from_json(cls, doc: dict) -> GapMap:
        """The map of a ``map.json`` (:meth:`as_json`)."""

        def record(kind, row):
            return kind(**{k: tuple(v) if isinstance(v, list) else v for k, v in row.items()})

        return cls(
            doc["plant"],
            tuple(doc["steps_deg"]),
            tuple(doc["volts"]),
            tuple(doc["controllers"]),
            tuple(record(CellOptimum, o) for o in doc["optima"]),
            tuple(record(Cell, c) for c in doc["cells"]),
            doc["wall_s"],
            doc["workers"],
            doc["warm_start"],
        )

    def as_json(self) -> dict:
        solve = [o.solve_s for o in self.optima]
        return {
            "plant": self.plant,
            "metric": "adjusting",
            "steps_deg": list(self.steps_deg),
            "volts": list(self.volts),
            "controllers": list(self.controllers),
            "cells": [asdict(c) for c in self.cells],
            "optima": [asdict(o) for o in self.optima],
            "ratio_tolerance": RATIO_TOL,
            "warm_start": self.warm,
            "certified": sum(o.certified for o in self.optima),
            "uncertified": [
                {"volt": o.volt, "step_deg": o.step_deg, "reason": o.reason}
                for o in self.optima
                if not o.certified
            ],
            "optimum_solve_s_total": sum(solve),
            "optimum_cpu_s_total": sum(o.cpu_s for o in self.optima),
            "simulate_s_total": sum(c.simulate_s for c in self.cells),
            "simulate_cpu_s_total": sum(c.simulate_cpu_s for c in self.cells),
            "ipopt_iterations_total": sum(sum(o.iterations.values()) for o in self.optima),
            "wall_s": self.wall_s,
            "workers": self.workers,
            "failures": self.failures,
            "ok": self.ok,
        }


def check_axes(steps, volts) -> None:
    """Refuse an empty axis or a step outside (0, 180] deg (InputError, naming the value)."""
    if not steps or not volts:
        raise InputError("the map needs at least one step and one voltage")
    for s in steps:
        if not 0.0 < s <= 180.0:
            raise InputError(f"map step {s:g} deg: give steps in (0, 180] deg")


def check_method(method: str) -> None:
    """InputError unless ``method`` can solve a map's optima: ``direct`` or ``auto``
    (:func:`sptoc.verify.structured.check_method`; ``structured`` has no arc sequence for a
    chain's first cell: the guess gives one for the rest metric only)."""
    structured.check_method(method)
    if method == "structured":
        raise InputError(
            "--method structured: a map's first cell of each chain has no arc sequence to start "
            "from (the adjusting metric); use --method auto"
        )


def gap_map(
    plant: str = "wl3",
    controllers=CONTROLLERS,
    steps=STEPS_DEG,
    volts=VOLTS,
    executor=None,
    n: int = 100,
    settings: Settings = SETTINGS,
    warm: bool = True,
    progress: bool = False,
    method: str = "direct",
) -> GapMap:
    """The map of ``plant`` over ``steps`` x ``volts`` for ``controllers``, the chains run on
    ``executor`` (:func:`sptoc.executor.open_executor`; None: this process); ``progress``: each
    cell said on stderr as it is done; ``method``: how each optimum is solved (:class:`Chain`).

    Parameters
    ----------
    plant : str
        A plant of :data:`sptoc.registry.PLANTS`.
    controllers : sequence of str
        Controller names or plug-in specs (:mod:`sptoc.plugins`), sent as strings to the workers.
    steps, volts : sequence of float
        The grid's heading steps (deg) and propeller voltages (V).
    executor : LocalExecutor or DaskExecutor, optional
        Runs one chain of cells per step.
    n, settings, warm
        The optimum's intervals, the solver settings, warm starts along a chain.
    progress : bool
        Each cell said on stderr.
    method : str
        ``direct`` or ``auto`` (:func:`check_method`).

    Returns
    -------
    GapMap
        Its optima, its cells (one per controller and cell) and the wall time.
    """
    from sptoc.executor import LocalExecutor

    check_axes(steps, volts)
    check_method(method)
    start = time.perf_counter()
    ex = LocalExecutor(1) if executor is None else executor
    chains = [
        Chain(
            plant,
            float(s),
            tuple(sorted(float(v) for v in volts)),
            tuple(controllers),
            n,
            settings,
            warm,
            progress,
            method,
        )
        for s in steps
    ]
    optima, cells = [], []
    for o, c in ex.map(run_chain, chains):
        optima += o
        cells += c
    optima.sort(key=lambda o: (o.step_deg, o.volt))
    order = {c: i for i, c in enumerate(controllers)}
    cells.sort(key=lambda c: (order[c.controller], c.step_deg, c.volt))
    return GapMap(
        plant,
        tuple(float(s) for s in steps),
        tuple(float(v) for v in volts),
        tuple(controllers),
        tuple(optima),
        tuple(cells),
        time.perf_counter() - start,
        ex.workers,
        warm,
    )
