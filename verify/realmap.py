"""The certified gap map on a real rudder: a rate-limited, lagging servo and noisy sensors.

The map of :mod:`sptoc.verify.gapmap` (steps x voltages on one plant) with one more axis, the rudder
rate limit R (deg/s), at one servo lag T_s (s) and one sensor noise (heading and yaw-rate standard
deviations). Each cell's optimum is the certified minimum 2 % adjusting time of the cell's own
rudder: :func:`sptoc.verify.gapmap.solve_cell` of the scenario with ``rudder_rate_max_deg_s = R``
and ``servo_lag_s = T_s``, i.e. the rate-limited / lagged OCP of ``model_from_scenario``
(:func:`sptoc.verify.model.rate_limited`, :func:`~sptoc.verify.model.lagged`) that ``sptoc optimum
--rudder-rate-max R --servo-lag T_s`` solves. The noise does not change the optimum (the plant and
its rudder are the same; only the measurements are noisy), so the optimum is solved once per cell,
without it. A cell whose optimum IPOPT cannot solve, or whose certificate fails, has no ratio and
says why (``reason``), as in the ideal map: never a number from a neighbour.

Each controller runs on the cell's rudder for :func:`sptoc.verify.gap.horizon_s` of the optimum
after the step (the ideal map's run length); its row adds to the ideal map's keys the rudder and
noise it ran with and, after the heading first enters the 2 % band (to the end of the run), the
rudder's reversals per second (:func:`sptoc.metrics.reversals_per_s`) and its RMS rate
(:func:`sptoc.metrics.rudder_rate_rms`, deg/s) of the logged rudder (the servo's state). With
noise each controller runs once per seed (``sensor_seed`` 0 .. seeds - 1): the row's numbers
are the medians over the seeds (a seed that never keeps the band counts as infinitely slow: no
median when half or more never settle) and ``noise`` holds the worst (the largest adjusting
time and ratio; None when a seed never settles), the count of seeds that settled and every
seed's numbers. No seed of any controller may beat the certified optimum (a ratio below
1 - ``RATIO_TOL`` is a failure, as in the ideal map: the noise moves the measurements, not the
plant). With noise the step is at t = 0 (:data:`NOISY_T_STEP`), so that every run starts where
the optimum does, at rest on psi0.

Warm start and tasks as in the ideal map: one chain per step and rate, the voltages in
increasing order, each optimum warm-started from the previous voltage's (same rudder).
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from dataclasses import asdict, dataclass, field

import numpy as np

from sptoc import metrics as M
from sptoc.errors import InputError
from sptoc.units import deg
from sptoc.verify.gap import NEVER_KEEPS_BAND, RATIO_TOL, Case, horizon_s, ratio_ok
from sptoc.verify.gapmap import SETTINGS, Cell, CellOptimum, GapMap, check_axes, solve_cell
from sptoc.verify.phases import Settings

#: seeds of the sensor noise per controller and cell, by default
SEEDS = 5
#: With noise the step is at the run's start: the optimum starts from rest at psi0, and so does
#: the run only before the noise has moved the vehicle. With the ideal map's step at 100 s, 100 s
#: of noisy heading-keeping left the vehicle off rest at the step and TOC at 1 V, 90 deg, 30 deg/s
#: (exactly optimal with exact sensors: ratio 1.00000001) beat the optimum from rest by 2.4 %
#: (measured 2026-12-22, 5 seeds).
NOISY_T_STEP = 0.0


@dataclass(frozen=True)
class Rudder:
    """The map's rudder and sensors: rate limit (deg/s; None: none), servo lag T_s (s), sensor
    noise (standard deviations, deg and deg/s) and the seed count (used only with noise)."""

    rate_deg_s: float | None
    lag_s: float = 0.0
    heading_noise_deg: float = 0.0
    rate_noise_deg_s: float = 0.0
    seeds: int = SEEDS

    @property
    def noisy(self) -> bool:
        return self.heading_noise_deg > 0.0 or self.rate_noise_deg_s > 0.0

    def seed_list(self) -> tuple[int, ...]:
        """The sensor seeds each controller runs with: 0 .. seeds - 1 with noise, else (0,)."""
        return tuple(range(self.seeds)) if self.noisy else (0,)

    def as_json(self) -> dict:
        return {
            "rudder_rate_max_deg_s": self.rate_deg_s,
            "servo_lag_s": self.lag_s,
            "heading_noise_deg": self.heading_noise_deg,
            "rate_noise_deg_s": self.rate_noise_deg_s,
            "seeds": len(self.seed_list()),
        }


@dataclass(frozen=True)
class RudderCase:
    """One cell, a :class:`sptoc.verify.gap.Case` (plant, voltage, step; its vehicle and speed),
    on ``rudder``, its sensors seeded by ``seed``: the case interface :func:`solve_cell` and the
    runs use (``plant``, ``volt``, ``step_deg``, ``scenario``)."""

    case: Case
    rudder: Rudder
    seed: int = 0

    @property
    def plant(self) -> str:
        return self.case.plant

    @property
    def volt(self) -> float:
        return self.case.volt

    @property
    def step_deg(self) -> float:
        return self.case.step_deg

    def scenario(self, controller: str = "sptoc"):
        """The case's scenario (:meth:`Case.scenario`) with this rudder, noise and seed; with
        noise the step is at t = 0 (:data:`NOISY_T_STEP`)."""
        r = self.rudder
        sc = self.case.scenario(controller).with_(
            rudder_rate_max_deg_s=r.rate_deg_s,
            servo_lag_s=r.lag_s,
            heading_noise_deg=r.heading_noise_deg,
            rate_noise_deg_s=r.rate_noise_deg_s,
            sensor_seed=self.seed,
        )
        return sc.with_(t_step=NOISY_T_STEP) if r.noisy else sc

    def seeded(self, seed: int) -> RudderCase:
        """The cell with the sensors seeded by ``seed``."""
        return RudderCase(self.case, self.rudder, seed)

    def exact(self) -> RudderCase:
        """The cell with exact sensors (the optimum's: noise does not change it)."""
        r = self.rudder
        return RudderCase(self.case, Rudder(r.rate_deg_s, r.lag_s, seeds=r.seeds))


@dataclass(frozen=True)
class SeedRun:
    """One controller's run with one seed: the ideal map's numbers and the rudder's activity
    after band entry (None when the heading never enters the band)."""

    seed: int
    controller_s: float | None
    overshoot_deg: float
    rudder_reversals_in_band: int | None
    reversals_per_s: float | None
    rudder_rate_rms_deg_s: float | None
    simulate_s: float


def after_band_entry(res) -> tuple[float | None, float | None]:
    """(reversals per second, RMS rudder rate in deg/s) of the logged rudder from the first
    sample with the heading in the 2 % band to the end of the step window; (None, None) when it
    never enters the band (or enters at the window's last sample)."""
    w = slice(res.k_step, res.k_end)
    err = M.heading_error(res.psi[w], res.psi_d[w])
    inside = np.flatnonzero(np.abs(err) <= M.BAND * abs(res.step))
    if not inside.size or res.delta[w][int(inside[0]) :].size < 2:
        return None, None
    d, ts = res.delta[w][int(inside[0]) :], res.scenario.ts
    return M.reversals_per_s(d, ts), deg(M.rudder_rate_rms(d, ts))


def run_seed(case: RudderCase, controller: str, horizon: float) -> SeedRun:
    """``controller`` on ``case`` (compiled path) for ``horizon`` s after the step."""
    from sptoc.simulation import simulate

    start = time.perf_counter()
    sc = case.scenario(controller)
    res = simulate(sc.with_(duration=sc.t_step + horizon), path="fast")
    met = res.metrics()
    w = slice(res.k_step, res.k_end)
    err = M.heading_error(res.psi[w], res.psi_d[w])
    per_s, rms = after_band_entry(res)
    return SeedRun(
        case.seed,
        met["adjusting_time_s"],
        met["overshoot_deg"],
        M.reversals_in_band(err, res.delta[w], M.BAND * abs(res.step)),
        per_s,
        rms,
        time.perf_counter() - start,
    )


def _median(values) -> float | None:
    """The median with None as +infinity (a run that never settles); None if it is infinite."""
    m = statistics.median(math.inf if v is None else v for v in values)
    return None if math.isinf(m) else m


def _worst(values) -> float | None:
    """The largest value, None when any is None (a seed that never settles)."""
    return None if any(v is None for v in values) else max(values)


@dataclass(frozen=True)
class RudderCell:
    """One controller on one cell of the real-rudder map: a row of ``map.json``'s ``cells``.

    The ideal map's keys (medians over the seeds with noise), the rudder and noise, the
    activity after band entry and, with noise, ``noise``: the worst over the seeds, the seeds
    that settled and each seed's numbers."""

    plant: str
    controller: str
    volt: float
    step_deg: float
    rudder_rate_max_deg_s: float | None
    servo_lag_s: float
    heading_noise_deg: float
    rate_noise_deg_s: float
    controller_s: float | None
    optimal_s: float | None
    ratio: float | None
    overshoot_deg: float
    rudder_reversals_in_band: float | None
    reversals_per_s: float | None
    rudder_rate_rms_deg_s: float | None
    certified: bool
    reason: str | None
    simulate_s: float
    simulate_cpu_s: float
    noise: dict | None = None
    #: the fastest seed's ratio (the one a certified optimum bounds)
    best_ratio: float | None = field(default=None, repr=False)

    @property
    def ok(self) -> bool:
        return ratio_ok(self.best_ratio)

    def as_json(self) -> dict:
        d = asdict(self)
        del d["best_ratio"]
        if d["noise"] is None:
            del d["noise"]
        return d

    def as_cell(self) -> Cell:
        """The row as an ideal map's :class:`Cell` (its medians): the heat maps draw it."""
        keep = {f: getattr(self, f) for f in Cell.__dataclass_fields__}
        return Cell(**keep)


def rudder_cell(
    case: RudderCase, controller: str, optimum: CellOptimum, horizon: float
) -> RudderCell:
    """The row of ``controller`` on ``case`` against the cell's optimum record: one run per seed
    of ``case.rudder`` (see the module docstring)."""
    cpu = time.process_time()
    seeds = [run_seed(case.seeded(s), controller, horizon) for s in case.rudder.seed_list()]
    cpu = time.process_time() - cpu
    t_opt = optimum.optimal_s
    ratios = [
        None if r.controller_s is None or t_opt is None else r.controller_s / t_opt for r in seeds
    ]
    t = _median(r.controller_s for r in seeds)
    reason = optimum.reason
    if t is None:
        never = sum(r.controller_s is None for r in seeds)
        of = f" ({never} of {len(seeds)} seeds)" if len(seeds) > 1 else ""
        reason = f"the controller {NEVER_KEEPS_BAND}{of} ({horizon:g} s after the step)" + (
            f"; {reason}" if reason else ""
        )
    rudder = case.rudder
    noise = None
    if rudder.noisy:
        noise = {
            "seeds": len(seeds),
            "settled_seeds": sum(r.controller_s is not None for r in seeds),
            "controller_s_median": t,
            "controller_s_worst": _worst([r.controller_s for r in seeds]),
            "ratio_median": None if t is None or t_opt is None else t / t_opt,
            "ratio_worst": None if t_opt is None else _worst(ratios),
            "per_seed": [asdict(r) for r in seeds],
        }
    settled = [x for x in ratios if x is not None]
    return RudderCell(
        plant=case.plant,
        controller=controller,
        volt=case.volt,
        step_deg=case.step_deg,
        rudder_rate_max_deg_s=rudder.rate_deg_s,
        servo_lag_s=rudder.lag_s,
        heading_noise_deg=rudder.heading_noise_deg,
        rate_noise_deg_s=rudder.rate_noise_deg_s,
        controller_s=t,
        optimal_s=t_opt,
        ratio=None if t is None or t_opt is None else t / t_opt,
        overshoot_deg=statistics.median(r.overshoot_deg for r in seeds),
        rudder_reversals_in_band=_median(r.rudder_reversals_in_band for r in seeds),
        reversals_per_s=_median(r.reversals_per_s for r in seeds),
        rudder_rate_rms_deg_s=_median(r.rudder_rate_rms_deg_s for r in seeds),
        certified=optimum.certified,
        reason=reason,
        simulate_s=sum(r.simulate_s for r in seeds),
        simulate_cpu_s=cpu,
        noise=noise,
        best_ratio=min(settled) if settled else None,
    )


@dataclass(frozen=True)
class RudderChain:
    """A task of the map: one step at one rate, the voltages in increasing order."""

    plant: str
    step_deg: float
    volts: tuple[float, ...]
    controllers: tuple[str, ...]
    rudder: Rudder
    n: int = 100
    settings: Settings = SETTINGS
    warm: bool = True
    progress: bool = False


def run_rudder_chain(chain: RudderChain) -> tuple[list[dict], list[RudderCell]]:
    """The optima (as JSON rows, with the rudder) and the rows of one chain (a pure function
    of it: an executor's task)."""
    from sptoc.runsetup import build, settle_window_s

    optima, cells, prev = [], [], None
    for volt in chain.volts:
        case = RudderCase(Case(chain.plant, volt, chain.step_deg), chain.rudder)
        record, opt = solve_cell(
            case.exact(), chain.n, chain.settings, prev if chain.warm else None
        )
        if record.converged:
            horizon = horizon_s(record.tf_s)
        else:
            horizon = settle_window_s(build(case.scenario(chain.controllers[0])))
        cells += [rudder_cell(case, c, record, horizon) for c in chain.controllers]
        optima.append({**asdict(record), "rudder_rate_max_deg_s": chain.rudder.rate_deg_s,
                       "servo_lag_s": chain.rudder.lag_s})  # fmt: skip
        prev = opt if opt is not None else prev
        if chain.progress:
            what = "certified" if record.certified else record.reason
            rate = chain.rudder.rate_deg_s
            print(
                f"sptoc verify --map: {chain.plant} {rate if rate is not None else 'no'} deg/s "
                f"{volt:g} V {chain.step_deg:g} deg: optimum {what} ({record.solve_s:.1f} s)",
                file=sys.stderr,
                flush=True,
            )
    return optima, cells


@dataclass(frozen=True)
class RudderMap:
    """The real-rudder map: one ideal-map layer per rate (cells and optima carry their rate)."""

    plant: str
    steps_deg: tuple[float, ...]
    volts: tuple[float, ...]
    rates_deg_s: tuple[float | None, ...]
    rudder: Rudder  # the lag and the noise (its rate: the first of rates_deg_s)
    controllers: tuple[str, ...]
    optima: tuple[dict, ...]
    cells: tuple[RudderCell, ...]
    wall_s: float
    workers: int
    warm: bool

    @property
    def failures(self) -> list[str]:
        return [
            f"{c.plant} {c.rudder_rate_max_deg_s} deg/s {c.volt:g} V {c.step_deg:g} deg "
            f"{c.controller}: ratio {c.best_ratio:.6f} < 1 - {RATIO_TOL:g}: the controller beats "
            "the certified optimum of its rudder, so the OCP or the simulation is wrong"
            for c in self.cells
            if not c.ok
        ]

    @property
    def ok(self) -> bool:
        return not self.failures

    def layer(self, rate: float | None) -> GapMap:
        """The map at one rate as an ideal :class:`GapMap` of its medians (the heat maps; its
        plant names the rudder and the noise, for the figures' titles)."""
        r = self.rudder
        said = ", ideal rudder" if rate is None else f", {rate:g} deg/s"
        said += f", lag {r.lag_s:g} s" if r.lag_s else ""
        if r.noisy:
            said += (
                f", noise {r.heading_noise_deg:g} deg, {r.rate_noise_deg_s:g} deg/s "
                f"(median of {r.seeds} seeds)"
            )
        return GapMap(
            self.plant + said,
            self.steps_deg,
            self.volts,
            self.controllers,
            tuple(
                CellOptimum(**{k: v for k, v in o.items() if k in CellOptimum.__dataclass_fields__})
                for o in self.optima
                if o["rudder_rate_max_deg_s"] == rate
            ),
            tuple(c.as_cell() for c in self.cells if c.rudder_rate_max_deg_s == rate),
            self.wall_s,
            self.workers,
            self.warm,
        )

    def summary(self, rate: float | None) -> dict:
        """Per controller at ``rate``: the worst (largest) ratio and how many cells settle."""
        out = {}
        for ctrl in self.controllers:
            rows = [
                c for c in self.cells if c.controller == ctrl and c.rudder_rate_max_deg_s == rate
            ]
            ratios = [c.ratio for c in rows if c.ratio is not None]
            out[ctrl] = {
                "cells": len(rows),
                "settled": sum(c.controller_s is not None for c in rows),
                "worst_ratio": max(ratios) if ratios else None,
            }
        return out

    def as_json(self) -> dict:
        return {
            "plant": self.plant,
            "metric": "adjusting",
            "steps_deg": list(self.steps_deg),
            "volts": list(self.volts),
            "rates_deg_s": list(self.rates_deg_s),
            "rudder": {
                k: v for k, v in self.rudder.as_json().items() if k != "rudder_rate_max_deg_s"
            },
            "controllers": list(self.controllers),
            "cells": [c.as_json() for c in self.cells],
            "optima": list(self.optima),
            "summary": {
                "ideal" if r is None else f"{r:g}": self.summary(r) for r in self.rates_deg_s
            },
            "ratio_tolerance": RATIO_TOL,
            "warm_start": self.warm,
            "certified": sum(o["certified"] for o in self.optima),
            "uncertified": [
                {k: o[k] for k in ("rudder_rate_max_deg_s", "volt", "step_deg", "reason")}
                for o in self.optima
                if not o["certified"]
            ],
            "optimum_solve_s_total": sum(o["solve_s"] for o in self.optima),
            "simulate_s_total": sum(c.simulate_s for c in self.cells),
            "wall_s": self.wall_s,
            "workers": self.workers,
            "failures": self.failures,
            "ok": self.ok,
        }


def check_rudder(rates, lag: float, heading_noise: float, rate_noise: float, seeds: int) -> None:
    """InputError on a map rudder no run can have: an empty rate list, a rate or lag or noise
    outside its range of :mod:`sptoc.limits`, a seed count that is not a positive integer."""
    from sptoc import limits

    if not rates:
        raise InputError("the real-rudder map needs at least one rudder rate limit")
    for r in rates:
        if r is not None:
            limits.check("rudder_rate_deg_s", r, "--rudder-rate-max")
    limits.check("servo_lag_s", lag, "--servo-lag")
    limits.check("noise_deg", heading_noise, "--heading-noise-deg")
    limits.check("noise_deg_s", rate_noise, "--rate-noise-deg-s")
    if isinstance(seeds, bool) or not isinstance(seeds, int) or seeds < 1:
        raise InputError(f"--seeds must be a positive integer, got {seeds!r}")
    limits.check("noise_seeds", seeds, "--seeds")


def rudder_map(
    plant: str,
    controllers,
    steps,
    volts,
    rates,
    rudder: Rudder,
    executor=None,
    n: int = 100,
    settings: Settings = SETTINGS,
    warm: bool = True,
    progress: bool = False,
) -> RudderMap:
    """The map of ``plant`` over ``steps`` x ``volts`` x ``rates`` (deg/s) with ``rudder``'s lag
    and noise, for ``controllers``, its chains on ``executor`` (None: this process)."""
    from sptoc.executor import LocalExecutor

    check_axes(steps, volts)
    check_rudder(
        rates, rudder.lag_s, rudder.heading_noise_deg, rudder.rate_noise_deg_s, rudder.seeds
    )
    start = time.perf_counter()
    ex = LocalExecutor(1) if executor is None else executor
    chains = [
        RudderChain(
            plant,
            float(s),
            tuple(sorted(float(v) for v in volts)),
            tuple(controllers),
            Rudder(
                None if r is None else float(r),
                rudder.lag_s,
                rudder.heading_noise_deg,
                rudder.rate_noise_deg_s,
                rudder.seeds,
            ),
            n,
            settings,
            warm,
            progress,
        )
        for r in rates
        for s in steps
    ]
    optima, cells = [], []
    for o, c in ex.map(run_rudder_chain, chains):
        optima += o
        cells += c
    rate_order = {None if r is None else float(r): i for i, r in enumerate(rates)}
    optima.sort(key=lambda o: (rate_order[o["rudder_rate_max_deg_s"]], o["step_deg"], o["volt"]))
    order = {c: i for i, c in enumerate(controllers)}
    cells.sort(
        key=lambda c: (rate_order[c.rudder_rate_max_deg_s], order[c.controller], c.step_deg, c.volt)
    )
    return RudderMap(
        plant,
        tuple(float(s) for s in steps),
        tuple(float(v) for v in volts),
        tuple(None if r is None else float(r) for r in rates),
        rudder,
        tuple(controllers),
        tuple(optima),
        tuple(cells),
        time.perf_counter() - start,
        ex.workers,
        warm,
    )
