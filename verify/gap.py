"""The optimality gap: each controller's time over the optimum of the same metric, same plant.

For one case (plant, propeller voltage, heading step) the two optima are solved once, on the
plant the simulator builds for the case (:func:`sptoc.verify.scenario.model_from_scenario`, the very
``Plant.rhs``, propeller and readings; disturbance off), and each controller is simulated on it
(the Table 8 set-up: step at 100 s, Ts = 1 ms, self-tuning (29), (36) away from the design
voltage of 3 V as in Sec. IV-C case 2; no disturbance, run long enough to settle). Two rows per
controller:

- ``adjusting``: the controller's 2 % adjusting time (the paper's metric, ``sptoc.metrics``)
  over the minimum achievable adjusting time (OCP metric ``adjusting``);
- ``rest``: the controller's time to come to rest, the time from which the state stays in the
  rest box |psi_e| <= 2 % of the step and |r| <= 2 % of K delta_max (an asymptotic controller
  never reaches exact rest), over the minimum time to enter and keep that box (OCP metric
  ``settle``). The exact rest-to-rest optimum is no lower bound for entering a box and is not
  used here (``sptoc optimum --metric rest``).

No controller may beat the optimum of its metric: a ratio below 1 - :data:`RATIO_TOL` is a
FAILURE of the run (the OCP or the simulation is wrong). RATIO_TOL = 1e-4 sits above the
optimum's own error (refined with the switches placed exactly: about 1e-7 relative, see the
certificate's closed-form and smoothing checks) and the controller's (a sampled run with the
band exit interpolated between 1 ms samples: O(Ts^2) in time); the OCP's path constraints hold
at its nodes only, which can only lower the optimum and so only raise the ratio. A controller
that never enters (or keeps) the band within the run has no time and no ratio (``null``).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass

import numpy as np

from sptoc import metrics as M
from sptoc import registry
from sptoc.scenarios import CASE1_VOLT, CASES, table8_scenario
from sptoc.units import deg
from sptoc.verify.optimum import Optimum, solve_optimum
from sptoc.verify.scenario import model_from_scenario

#: every registered controller and plant (sptoc.registry), in its order (the reference-path
#: peers, registry.PEERS, are measured apart)
CONTROLLERS, PLANTS = tuple(registry.CONTROLLERS), tuple(registry.PLANTS)
RATIO_TOL = 1e-4
#: row metric -> the OCP metric it is compared with
OPTIMUM_OF = {"adjusting": "adjusting", "rest": "settle"}


@dataclass(frozen=True)
class Case:
    """One heading change: plant, propeller voltage, step; by default on WL-3 (its file), at the
    voltage's speed, self-tuning away from the design voltage of 3 V. ``speed_m_s`` replaces the
    voltage's speed (the propeller table) and ``self_tuning`` the default (``sptoc design``)."""

    plant: str
    volt: float
    step_deg: float
    vehicle: str = "wl3"
    speed_m_s: float | None = None
    self_tuning: bool | None = None

    def scenario(self, controller: str = "sptoc"):
        """The Table 8 set-up of this case (step at 100 s), disturbance off."""
        base = table8_scenario(controller, CASE1_VOLT)
        where = "" if self.speed_m_s is None else f"-{self.speed_m_s:g}m_s"
        return base.with_(
            name=f"gap-{self.plant}-{controller}-{self.volt:g}v{where}-{self.step_deg:g}deg",
            plant=self.plant,
            vehicle=self.vehicle,
            volt=float(self.volt),
            speed_m_s=self.speed_m_s,
            step_deg=float(self.step_deg),
            self_tuning=self.volt != CASE1_VOLT if self.self_tuning is None else self.self_tuning,
            disturbance=False,
        )


#: the paper's cases (Table 8) and the sweeps through them
PAPER_CASES = tuple(Case(p, v, CASES.step_deg) for p in PLANTS for v in CASES.volts)
SWEEP_CASES = tuple(
    Case(p, CASE1_VOLT, s) for p in PLANTS for s in (5.0, 15.0, 60.0, 90.0, 150.0)
) + tuple(Case(p, v, CASES.step_deg) for p in PLANTS for v in (2.0, 4.0))
QUICK_CASES = tuple(Case(p, CASE1_VOLT, CASES.step_deg) for p in PLANTS)


def rest_time(res, rate_band: float) -> float | None:
    """Time (s from the step) from which |psi - psi_d| <= 2 % of the step and |r| <= rate_band."""
    w = slice(res.k_step, res.k_end)
    err = np.abs(M.heading_error(res.psi[w], res.psi_d[w])) / (M.BAND * abs(res.step))
    worst = np.maximum(err, np.abs(res.r[w]) / rate_band)
    return M.adjusting_time(res.t[w], worst, 1.0, float(res.t[res.k_step]))


@dataclass(frozen=True)
class Run:
    """One controller's run on a case (times in s from the step, ``None`` where the heading never
    keeps the band, or the state the rest box, within the run)."""

    adjusting_s: float | None
    rest_s: float | None
    overshoot_deg: float
    rudder_effort: float
    #: rudder reversals after the heading's first entry into the 2 % band (None: never enters)
    reversals_in_band: int | None
    #: the run's end (s from the step)
    horizon_s: float
    #: wall seconds of the simulation and its metrics
    elapsed_s: float


def horizon_s(t_opt: float, min_horizon_s: float = 30.0) -> float:
    """How long a controller runs after the step: max(``min_horizon_s``, 3 t_opt)."""
    return max(min_horizon_s, 3.0 * t_opt)


def run_controller(
    case: Case, controller: str, horizon: float, rate_band: float | None = None
) -> Run:
    """Simulate ``controller`` on ``case`` (compiled path) for ``horizon`` s after the step; the
    rest box's yaw-rate band is ``rate_band`` (rad/s, :attr:`HeadingModel.rate_band`; None: no
    time to rest)."""
    from sptoc.simulation import simulate

    start = time.perf_counter()
    sc = case.scenario(controller)
    res = simulate(sc.with_(duration=sc.t_step + horizon), path="fast")
    met = res.metrics()
    w = slice(res.k_step, res.k_end)
    err = M.heading_error(res.psi[w], res.psi_d[w])
    return Run(
        met["adjusting_time_s"],
        None if rate_band is None else rest_time(res, rate_band),
        met["overshoot_deg"],
        met["rudder_effort"],
        M.reversals_in_band(err, res.delta[w], M.BAND * abs(res.step)),
        horizon,
        time.perf_counter() - start,
    )


def run_case(
    case: Case,
    controllers=CONTROLLERS,
    n: int = 100,
    progress=None,
    metrics=tuple(OPTIMUM_OF),
    min_horizon_s: float = 30.0,
):
    """(rows, optima) of one case: the optima of ``metrics`` (default both) and one row per
    controller and metric. Each run lasts :func:`horizon_s` of the longest optimum."""
    model = model_from_scenario(case.scenario(controllers[0]))
    optima = {m: solve_optimum(model, OPTIMUM_OF[m], n) for m in metrics}
    horizon = horizon_s(max(o.tf for o in optima.values()), min_horizon_s)
    rows = []
    for ctrl in controllers:
        run = run_controller(case, ctrl, horizon, model.rate_band)
        times = {"adjusting": run.adjusting_s, "rest": run.rest_s}
        for metric, opt in optima.items():
            t = times[metric]
            ratio = None if t is None else t / opt.tf
            rows.append(
                {
                    "plant": case.plant,
                    "controller": ctrl,
                    "volt": case.volt,
                    "step_deg": case.step_deg,
                    "metric": metric,
                    "controller_s": t,
                    "optimal_s": opt.tf,
                    "ratio": ratio,
                    "ok": ratio_ok(ratio),
                    "overshoot_deg": run.overshoot_deg,
                    "rudder_effort": run.rudder_effort,
                    "optimal_rudder_effort": rudder_effort(opt),
                    "note": "" if t is not None else NEVER_KEEPS_BAND,
                }
            )
        if progress is not None:
            progress(f"{case.plant} {case.volt:g} V {case.step_deg:g} deg {ctrl}")
    return rows, optima


NEVER_KEEPS_BAND = "never keeps the band within the run"


def ratio_ok(ratio: float | None) -> bool:
    """No controller beats the optimum: ratio >= 1 - :data:`RATIO_TOL` (None: no ratio, ok)."""
    return ratio is None or ratio >= 1.0 - RATIO_TOL


def rudder_effort(opt: Optimum) -> float:
    """Integral of |delta| dt of the optimum's counted phases (deg s, as the controllers')."""
    tr = opt.refined
    counted = np.array([tr.phases[p].counted for p in tr.phase_of])
    return float(deg(np.sum(np.abs(tr.u[counted]) * tr.h[counted])))


def gap(cases, controllers=CONTROLLERS, n: int = 100, progress=None) -> dict:
    """The gap table over ``cases``: rows, the optima solved, the failures, and ``ok``."""
    rows, optima, failures = [], [], []
    for case in cases:
        case_rows, case_optima = run_case(case, controllers, n, progress)
        rows += case_rows
        for metric, opt in case_optima.items():
            bad = list(opt.failed_checks)
            optima.append(
                {
                    "plant": case.plant,
                    "volt": case.volt,
                    "step_deg": case.step_deg,
                    "metric": OPTIMUM_OF[metric],
                    "tf_s": opt.tf,
                    "switch_times_s": opt.switch_times,
                    "ipopt_status": opt.refined.status,
                    "solve_s": opt.elapsed_s,
                    "certificate_ok": not bad,
                    "failed_checks": bad,
                }
            )
            if bad:
                failures.append(
                    f"{case.plant} {case.volt:g} V {case.step_deg:g} deg "
                    f"{OPTIMUM_OF[metric]}: certificate check(s) "
                    f"{', '.join(bad)} failed"
                )
    for r in rows:
        if not r["ok"]:
            failures.append(
                f"{r['plant']} {r['volt']:g} V {r['step_deg']:g} deg "
                f"{r['controller']} {r['metric']}: ratio {r['ratio']:.6f} < "
                f"1 - {RATIO_TOL:g}: the controller beats the optimum, so the OCP "
                "or the simulation is wrong"
            )
    return {
        "rows": rows,
        "optima": optima,
        "ratio_tolerance": RATIO_TOL,
        "failures": failures,
        "ok": not failures,
    }


def stderr_progress(prefix: str):
    def report(what: str) -> None:
        print(f"{prefix}: {what}", file=sys.stderr, flush=True)

    return report
