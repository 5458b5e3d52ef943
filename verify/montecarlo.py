"""Robustness by Monte-Carlo: each controller's adjusting time over the optimum, under model error.

The runs are a sweep (:mod:`sptoc.sweep`), shipped as the spec ``montecarlo``
(``sptoc/specs/montecarlo.toml``): every registered controller meets the same draws (common
random numbers) of its model's error b~ = b_scale b0, T~ = T_scale T0 (each uniform in
+-30 %), of the heading step (whole degrees, uniform in 5..90) and of the disturbance's onset.
The plant is the nominal one in every run, so the optimum of a run is that of its heading change
on the nominal plant (:func:`sptoc.verify.optimum.solve_optimum` of
:func:`sptoc.verify.scenario.model_from_scenario` with the controller's side of the scenario at
its defaults, metric ``adjusting``, its NLPs built as MX like the gap map's,
:data:`sptoc.verify.gapmap.SETTINGS`): one certified solve per distinct change (at most 86 with
the step on whole degrees), shared by every run and controller with that change. A run whose
optimum is not certified (or not solved) has no ratio and says why; a number from an
unconverged solve is never shown.

Each run (:class:`Run`): the ratio ``adjusting_time_s / optimal_s`` (the paper's 2 % adjusting
time, measured from the step, over the minimum achievable one, as in the gap table
:mod:`sptoc.verify.gap`), the overshoot, the disturbance's peak, and ``failure``:

- ``never settles``: no adjusting time; the step's window ends at the disturbance's onset
  (:class:`sptoc.results.Result`), so the heading has not settled for good before it;
- ``overshoot beyond the 2 % band``: the overshoot exceeds 2 % of the step (the band the
  adjusting time is measured in; the paper's controllers are designed not to leave it).

Per controller (:class:`Stats`): the failure rate and its two causes, and the median, 95th
percentile (``numpy.percentile``, linear) and worst of the ratio over the runs that settle and
have a certified optimum, and of the overshoot over all runs. A ratio below 1 - RATIO_TOL is a
FAILURE of the check (the controller beats the optimum: the OCP or the simulation is wrong).
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass

import numpy as np

from sptoc.errors import InputError, SolverFailed
from sptoc.metrics import BAND
from sptoc.scenarios import Scenario
from sptoc.sweep import SweepSpec, run_sweep, spec_from_toml, tasks
from sptoc.verify.gap import RATIO_TOL
from sptoc.verify.gapmap import SETTINGS
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario

#: the bundled spec of the study
SPEC = "montecarlo"
#: scenario fields of the controller's side and of the disturbance: the optimum is that of the
#: nominal plant, without the disturbance, so these are set to their defaults in its key
CONTROLLER_SIDE = (
    "controller",
    "b_scale",
    "T_scale",
    "self_tuning",
    "disturbance",
    "dist_t",
    "dist_deg",
    "duration",
    "name",
    "label",
    "description",
)
#: at most this many distinct optima in one study (each is a certified solve of ~2-5 s): a step
#: drawn continuously would need one per run; draw it on a lattice (``integers:LO:HI``)
MAX_OPTIMA = 400
NEVER_SETTLES, OVERSHOOTS = "never settles", "overshoot beyond the 2 % band"


def optimum_key(scenario: Scenario) -> Scenario:
    """The heading change whose optimum a run is compared with: the run's scenario with the
    controller's side and the disturbance at their defaults (:data:`CONTROLLER_SIDE`)."""
    default = Scenario()
    return scenario.with_(**{f: getattr(default, f) for f in CONTROLLER_SIDE})


@dataclass(frozen=True)
class StepOptimum:
    """The certified minimum 2 % adjusting time of one heading change, or why there is none."""

    step_deg: float
    optimal_s: float | None
    certified: bool
    ipopt_status: str
    failed_checks: tuple[str, ...] = ()
    solve_s: float = 0.0
    reason: str = ""
    change: dict = dataclasses.field(default_factory=dict)  # the key's scenario (to_dict)

    @classmethod
    def from_json(cls, doc: dict) -> StepOptimum:
        return cls(**{**doc, "failed_checks": tuple(doc["failed_checks"])})


def change_text(key: Scenario) -> str:
    """A heading change as canonical JSON text (the optima of an earlier report, by change)."""
    return json.dumps(key.to_dict(), sort_keys=True)


def solve_step(key: Scenario) -> StepOptimum:
    """The optimum of one heading change (a pure function of :func:`optimum_key`'s scenario:
    the executors run it on their workers)."""
    start, change = time.perf_counter(), key.to_dict()
    try:
        opt = solve_optimum(model_from_scenario(key), "adjusting", settings=SETTINGS)
    except SolverFailed as exc:
        s = time.perf_counter() - start
        return StepOptimum(key.step_deg, None, False, exc.status, (), s, str(exc), change)
    bad = opt.failed_checks
    reason = f"certificate check(s) {', '.join(bad)} failed" if bad else ""
    return StepOptimum(
        key.step_deg,
        None if bad else opt.tf,
        not bad,
        opt.refined.status,
        bad,
        opt.elapsed_s,
        reason,
        change,
    )


@dataclass(frozen=True)
class Run:
    """One run of the study: its draws, its metrics, its ratio to the optimum."""

    run: int
    controller: str
    step_deg: float
    b_scale: float
    T_scale: float
    dist_t: float
    adjusting_time_s: float | None
    optimal_s: float | None
    ratio: float | None
    overshoot_deg: float
    disturbance_peak_deg: float | None
    failure: str  # "" (none), NEVER_SETTLES or OVERSHOOTS
    note: str = ""  # why there is no ratio

    @property
    def failed(self) -> bool:
        return bool(self.failure)


@dataclass(frozen=True)
class Summary:
    """Median, 95th percentile and worst (largest) of a sample; None when it is empty."""

    median: float | None
    p95: float | None
    worst: float | None

    @classmethod
    def of(cls, values) -> Summary:
        x = np.asarray([v for v in values if v is not None], dtype=float)
        if x.size == 0:
            return cls(None, None, None)
        return cls(float(np.median(x)), float(np.percentile(x, 95)), float(np.max(x)))


@dataclass(frozen=True)
class Stats:
    """One controller over the study."""

    controller: str
    runs: int
    failures: int
    failure_rate: float
    never_settles: int
    overshoots: int
    ratio: Summary  # over the runs that settle and have a certified optimum
    overshoot_deg: Summary  # over all runs
    disturbance_peak_deg: Summary
    below_optimum: int  # ratios below 1 - RATIO_TOL: the check fails


@dataclass(frozen=True)
class MonteCarlo:
    """The study: its spec, its runs, the optima, the statistics per controller, the checks."""

    spec: dict
    runs: tuple[Run, ...]
    optima: tuple[StepOptimum, ...]
    stats: tuple[Stats, ...]
    failures: tuple[str, ...]  # failed checks (never a controller's failure rate)
    ratio_tolerance: float
    sweep_s: float | None  # None: the rows were given without their time
    optima_s: float  # the optima solved now (known ones are not solved again)
    workers: int

    @property
    def ok(self) -> bool:
        return not self.failures

    @classmethod
    def from_json(cls, doc: dict) -> MonteCarlo:
        """The study :meth:`as_json` wrote (``DIR/montecarlo.json``)."""
        summaries = ("ratio", "overshoot_deg", "disturbance_peak_deg")
        return cls(
            doc["spec"],
            tuple(Run(**r) for r in doc["runs"]),
            tuple(StepOptimum.from_json(o) for o in doc["optima"]),
            tuple(Stats(**{**s, **{k: Summary(**s[k]) for k in summaries}}) for s in doc["stats"]),
            tuple(doc["failures"]),
            doc["ratio_tolerance"],
            doc["sweep_s"],
            doc["optima_s"],
            doc["workers"],
        )

    def as_json(self) -> dict:
        return {
            "spec": self.spec,
            "stats": [dataclasses.asdict(s) for s in self.stats],
            "optima": [dataclasses.asdict(o) for o in self.optima],
            "runs": [dataclasses.asdict(r) for r in self.runs],
            "ratio_tolerance": self.ratio_tolerance,
            "sweep_s": self.sweep_s,
            "optima_s": self.optima_s,
            "workers": self.workers,
            "failures": list(self.failures),
            "ok": self.ok,
        }


def montecarlo_spec(n: int | None = None, seed: int | None = None, controllers=None, **fields):
    """The bundled spec, with ``n`` draws, ``seed``, the ``controllers`` of its grid, and
    ``fields`` (path, keep_trajectories) replaced when given."""
    given = {k: v for k, v in (("n", n), ("seed", seed)) if v is not None}
    spec = spec_from_toml(SPEC, **given, **fields)
    if controllers is not None:
        spec = dataclasses.replace(spec, grid=(("controller", tuple(controllers)),))
    return spec


def check(spec: SweepSpec) -> list[Scenario]:
    """The distinct heading changes of a spec's runs (InputError, before any work, when there
    are more than :data:`MAX_OPTIMA`: the step must be drawn on a lattice)."""
    keys = list(dict.fromkeys(optimum_key(t.scenario) for t in tasks(spec)))
    if len(keys) > MAX_OPTIMA:
        raise InputError(
            f"--report: the sweep's runs have {len(keys):,} distinct heading changes, each "
            f"needing its certified optimum (at most {MAX_OPTIMA}); draw the step on whole "
            "degrees (step_deg = 'integers:LO:HI') or on a grid"
        )
    return keys


def montecarlo(
    spec: SweepSpec, executor=None, rows=None, progress=None, known=None, sweep_s=None
) -> MonteCarlo:
    """The study of ``spec``: its runs (``rows`` of :func:`sptoc.sweep.run_sweep` of the same
    spec that took ``sweep_s``, or run now) and its optima (on ``executor``, one task per heading
    change; those of ``known``, by :func:`change_text`, are not solved again), joined."""
    from sptoc.executor import LocalExecutor

    ex = executor if executor is not None else LocalExecutor(1)
    keys = check(spec)
    if rows is None:
        start = time.perf_counter()
        rows = run_sweep(spec, ex)
        sweep_s = time.perf_counter() - start
    known = dict(known or {})
    todo = [k for k in keys if change_text(k) not in known]
    if progress is not None:
        progress(f"{len(rows)} runs; solving {len(todo)} optima ({len(keys) - len(todo)} known)")
    start = time.perf_counter()
    for key, opt in zip(todo, ex.map(solve_step, todo), strict=True):
        known[change_text(key)] = opt
    optima_s = time.perf_counter() - start
    solved = [known[change_text(k)] for k in keys]
    optimum_of = dict(zip(keys, solved, strict=True))
    runs = tuple(
        _run(row, t.scenario, optimum_of[optimum_key(t.scenario)])
        for row, t in zip(rows, tasks(spec), strict=True)
    )
    names = list(dict.fromkeys(r.controller for r in runs))
    stats = tuple(_stats(c, [r for r in runs if r.controller == c]) for c in names)
    failures = [
        f"{o.step_deg:g} deg: the optimum is not certified ({o.reason})"
        for o in solved
        if not o.certified
    ]
    failures += [
        f"run {r.run} ({r.controller}, {r.step_deg:g} deg, b_scale {r.b_scale:.3f}, T_scale "
        f"{r.T_scale:.3f}): ratio {r.ratio:.6f} < 1 - {RATIO_TOL:g}: the controller beats the "
        "optimum, so the OCP or the simulation is wrong"
        for r in runs
        if r.ratio is not None and r.ratio < 1.0 - RATIO_TOL
    ]
    return MonteCarlo(
        spec.to_dict(),
        runs,
        tuple(solved),
        stats,
        tuple(failures),
        RATIO_TOL,
        sweep_s,
        optima_s,
        ex.workers,
    )


def known_optima(path, spec: SweepSpec) -> dict[str, StepOptimum]:
    """The optima of an earlier report of the same ``spec`` in ``path`` (montecarlo.json), by
    :func:`change_text`; {} if there is none or it is of another spec."""
    from pathlib import Path

    path = Path(path)
    if not path.exists():
        return {}
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if doc.get("spec") != spec.to_dict():
        return {}
    out = {}
    for o in doc.get("optima", []):
        opt = StepOptimum.from_json(o)
        out[json.dumps(opt.change, sort_keys=True)] = opt
    return out


def _run(row: dict, sc: Scenario, opt: StepOptimum) -> Run:
    adj = row["adjusting_time_s"]
    failure = ""
    if adj is None:
        failure = NEVER_SETTLES
    elif row["overshoot_deg"] > BAND * abs(sc.step_deg):
        failure = OVERSHOOTS
    ratio, note = None, ""
    if adj is None:
        note = row["undefined"].get("adjusting_time_s", NEVER_SETTLES)
    elif opt.optimal_s is None:
        note = f"no certified optimum for {sc.step_deg:g} deg: {opt.reason}"
    else:
        ratio = adj / opt.optimal_s
    return Run(
        row["run"],
        sc.controller,
        sc.step_deg,
        sc.b_scale,
        sc.T_scale,
        sc.dist_t,
        adj,
        opt.optimal_s,
        ratio,
        row["overshoot_deg"],
        row["disturbance_peak_deg"],
        failure,
        note,
    )


def _stats(controller: str, runs: list[Run]) -> Stats:
    never = sum(r.failure == NEVER_SETTLES for r in runs)
    over = sum(r.failure == OVERSHOOTS for r in runs)
    return Stats(
        controller,
        len(runs),
        never + over,
        (never + over) / len(runs),
        never,
        over,
        Summary.of(r.ratio for r in runs),
        Summary.of(r.overshoot_deg for r in runs),
        Summary.of(r.disturbance_peak_deg for r in runs),
        sum(r.ratio is not None and r.ratio < 1.0 - RATIO_TOL for r in runs),
    )


__all__ = [
    "MAX_OPTIMA",
    "SPEC",
    "MonteCarlo",
    "Run",
    "Stats",
    "StepOptimum",
    "Summary",
    "change_text",
    "check",
    "known_optima",
    "montecarlo",
    "montecarlo_spec",
    "optimum_key",
    "solve_step",
]
