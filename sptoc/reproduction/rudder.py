"""A real rudder, beyond the paper: how each controller degrades with a rate-limited steering
servo and noisy sensors, against the optimum with the same rudder.

The case is Table 8's at 3 V (a 30 deg step on the WL-3 model (3), MC-ADRC, SPTOC and every
other controller of :data:`sptoc.registry.CONTROLLERS`), here without the sea disturbance. Each
run has the rudder rate-limited at each rate of the :class:`Study` (:data:`STUDY`: None, the
paper's ideal rudder, then 60, 30, 10, 2.5 deg/s) and each of its sensor noise levels; the
rate-limited rudder is a plant state (:class:`sptoc.actuator.ServoPlant`),
the same model as the rate-limited minimum-time OCP (:func:`sptoc.verify.model.rate_limited`)
that gives each rate's optimum (the 2 % adjusting time, certified; the ideal rudder's is
today's optimum of the Table 8 case).

:func:`real_rudder` returns the section as a typed :class:`~sptoc.reproduction.records.RealRudder`
(the degradation table, the optima, the paper's claims measured again under noise, the figures):
``sptoc reproduce`` writes it under ``real_rudder`` in results.json, and other reports can
include its table.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from sptoc import metrics as M
from sptoc.executor import process_pool
from sptoc.paper import paper
from sptoc.registry import CONTROLLERS
from sptoc.reproduction import drawing as D
from sptoc.reproduction.claims import estimate_settling
from sptoc.reproduction.records import (
    Claim,
    DegradationRow,
    LagOptimum,
    Noise,
    RateOptimum,
    RealRudder,
    Trajectory,
)
from sptoc.reproduction.runs import run_many, table8_runs
from sptoc.scenarios import CASE1_VOLT, SCENARIOS, table8_scenario
from sptoc.units import deg

#: The overshoot the paper's claim of "no overshoot" allows (deg), as in the ideal claim.
NO_OVERSHOOT_DEG = 0.3
#: The window of the moving mean of f^ in the claim under noise (s).
F_HAT_MEAN_S = 1.0


@dataclass(frozen=True)
class Study:
    """What the section runs: the rudder rate limits (deg/s; None: the paper's ideal rudder),
    the sensor noise levels (the last one is the claims' noise), the controllers, and the
    step's time and how long the run lasts after it (s)."""

    rates: tuple[float | None, ...] = (None, 60.0, 30.0, 10.0, 2.5)
    noise: tuple[Noise, ...] = (Noise("none", 0.0, 0.0), Noise("0.1 deg, 0.1 deg/s", 0.1, 0.1))
    controllers: tuple[str, ...] = tuple(CONTROLLERS)
    t_step: float = 5.0
    #: the slowest optimum (2.5 deg/s) takes about 15 s, the slowest controller several times
    after: float = 60.0


#: The section as ``sptoc reproduce`` runs it: fast AUV servos to ship steering gear.
STUDY = Study()


@dataclass(frozen=True)
class RudderKey:
    """One run of the table: a controller, a rate limit (None: ideal) and a noise level."""

    controller: str
    rate_deg_s: float | None
    noise: str

    def __str__(self) -> str:
        rate = "ideal rudder" if self.rate_deg_s is None else f"{self.rate_deg_s:g} deg/s"
        return f"real rudder {self.controller}, {rate}, noise {self.noise}"


def scenario(controller: str, rate: float | None, noise: Noise, study: Study = STUDY):
    """The run of ``controller`` with the rudder rate-limited at ``rate`` and ``noise``.

    Parameters
    ----------
    controller : str
        A registered controller.
    rate : float or None
        Rudder rate limit (deg/s); None for the ideal rudder.
    noise : Noise
        The sensors' noise.
    study : Study
        The section's set-up (step time, run length).

    Returns
    -------
    Scenario
        Table 8's 3 V case without the disturbance, labelled by its :class:`RudderKey`.
    """
    return table8_scenario(controller, CASE1_VOLT).with_(
        name="real-rudder",
        label=str(RudderKey(controller, rate, noise.name)),
        t_step=study.t_step,
        duration=study.t_step + study.after,
        disturbance=False,
        rudder_rate_max_deg_s=rate,
        heading_noise_deg=noise.heading_deg,
        rate_noise_deg_s=noise.rate_deg_s,
    )


def runs(study: Study = STUDY) -> dict:
    """Every run of the table, by :class:`RudderKey`: controllers, then rates, then noise.

    Parameters
    ----------
    study : Study
        The section's set-up.

    Returns
    -------
    dict of RudderKey to Scenario
        One run per controller, rate and noise level, in that order.
    """
    return {
        RudderKey(c, rate, n.name): scenario(c, rate, n, study)
        for c in study.controllers
        for rate in study.rates
        for n in study.noise
    }


def _solve(rate: float | None) -> RateOptimum:
    from sptoc.verify.optimum import solve_optimum
    from sptoc.verify.scenario import model_from_scenario

    opt = solve_optimum(model_from_scenario(scenario("sptoc", rate, STUDY.noise[0])), "adjusting")
    tr, model = opt.refined, opt.model
    trajectory = Trajectory(
        tr.t,
        model.psi_e(tr.x),
        tr.x[model.heading],
        tr.x[model.rate],
        model.rudder_at_nodes(tr.x, tr.u),
    )
    return RateOptimum(rate, opt.tf, tr.status, opt.ok, opt.elapsed_s, trajectory)


def rate_optima(rates, progress=None, jobs: int = 1) -> list[RateOptimum]:
    """The optimum of the case at each of ``rates`` (deg/s; None: the ideal rudder; a solve
    that does not converge raises SolverFailed: never a number).

    Parameters
    ----------
    rates : sequence of float or None
        Rudder rate limits (deg/s).
    progress : callable, optional
        Called once per optimum, after all are solved.
    jobs : int
        Processes (1: in this process).

    Returns
    -------
    list of RateOptimum
        One per rate, in order: the minimum 2 % adjusting time, status, certificate, solve
        time and trajectory.

    Raises
    ------
    SolverFailed
        A solve that does not converge.
    """
    if jobs > 1:
        with process_pool(jobs) as pool:
            done = list(pool.map(_solve, rates))
    else:
        done = [_solve(rate) for rate in rates]
    for o in done:
        if progress:
            progress(f"optimum wl3 3 V adjusting, rudder {o.rate_deg_s or 'ideal'} deg/s")
    return done


def degradation_row(key: RudderKey, res, optimum_s: float | None) -> DegradationRow:
    """The table's numbers of one run (``optimum_s``: the optimum with the same rudder).

    Parameters
    ----------
    key : RudderKey
        The run's controller, rate and noise.
    res : Result
        The run.
    optimum_s : float or None
        The optimum with the same rudder (None: not solved in this run).

    Returns
    -------
    DegradationRow
        Adjusting time, its ratio to ``optimum_s``, overshoot, reversals per second and the
        rudder's RMS rate in the step window (None when the run diverged), with the reason of
        each missing number under ``undefined``.
    """
    m = res.metrics()
    why = dict(m["undefined"])
    adj = m["adjusting_time_s"]
    busy = {"reversals_per_s": None, "rudder_rate_rms_deg_s": None}
    if res.diverged_at() is None:
        d, ts = res.delta[res.k_step : res.k_end], res.scenario.ts
        busy = {
            "reversals_per_s": M.reversals_per_s(d, ts),
            "rudder_rate_rms_deg_s": deg(M.rudder_rate_rms(d, ts)),
        }
    ratio = None if adj is None or optimum_s is None else adj / optimum_s
    if optimum_s is None:
        why["ratio_to_optimum"] = "no optimum in this run (reproduce --no-optimum)"
    elif adj is None:
        why["ratio_to_optimum"] = why["adjusting_time_s"]
    return DegradationRow(
        controller=key.controller,
        rate_deg_s=key.rate_deg_s,
        noise=key.noise,
        adjusting_time_s=adj,
        optimum_s=optimum_s,
        ratio_to_optimum=ratio,
        overshoot_deg=m["overshoot_deg"],
        undefined={k: v for k, v in why.items() if k in _ROW_METRICS},
        **busy,
    )


#: the metrics of a row whose reasons the row keeps
_ROW_METRICS = ("adjusting_time_s", "overshoot_deg", "ratio_to_optimum")


def claims_under_noise(noise: Noise, progress=None, jobs: int = 1, path: str = "fast"):
    """The paper's claims measured again with the sensors' ``noise`` (ideal rudder): SPTOC and
    MC-ADRC without overshoot in the Table 8 runs, MC-RESO's estimate of the disturbance within
    10 % of its change in about 3 s (the criteria of the ideal claims).

    Parameters
    ----------
    noise : Noise
        The sensors' noise.
    progress : callable, optional
        Passed to :func:`~sptoc.reproduction.runs.run_many`.
    jobs : int
        Processes.
    path : str
        Simulation path.

    Returns
    -------
    list of Claim
        The no-overshoot claim (Table 8 runs) and MC-RESO's settling claim, under ``noise``.
    """
    sensors = {"heading_noise_deg": noise.heading_deg, "rate_noise_deg_s": noise.rate_deg_s}
    cases = {k: sc.with_(**sensors) for k, sc in table8_runs().items()}
    reso_key = "mcadrc-3v"
    cases[reso_key] = SCENARIOS[reso_key].with_(**sensors)
    done = run_many(cases, jobs, path, progress)
    reso = done.pop(reso_key)
    ov = {f"{k.controller} {k.volt:g} V": r.metrics()["overshoot_deg"] for k, r in done.items()}
    est = estimate_settling(reso)
    f = reso.signals["f_hat"]
    tail = f[-int(2.0 / reso.scenario.ts) :]
    change = float(np.mean(tail) - f[reso.k_dist - 1])
    width = int(round(F_HAT_MEAN_S / reso.scenario.ts))
    mean = np.convolve(f, np.ones(width) / width, mode="full")[: f.size]  # trailing mean
    est_mean = estimate_settling(replace(reso, signals={**reso.signals, "f_hat": mean}))
    return [
        Claim(
            claim=f"MC-ADRC and SPTOC have no overshoot (Table 8 runs), sensor noise {noise.name}",
            measured={k: None if v is None else round(v, 4) for k, v in ov.items()},
            holds=all(v is not None and v < NO_OVERSHOOT_DEG for v in ov.values()),
            criterion=f"overshoot < {NO_OVERSHOOT_DEG:g} deg",
        ),
        Claim(
            claim="MC-RESO takes about 3 s to estimate the disturbance (Fig. 12(d)), sensor "
            f"noise {noise.name}",
            measured={
                "f_hat_within_10pct_s": est,
                f"f_hat_{F_HAT_MEAN_S:g}s_mean_within_10pct_s": est_mean,
                "f_hat_change_deg_s2": deg(change),
                "f_hat_noise_sd_over_change": float(np.std(tail) / abs(change)),
            },
            holds=est is not None and 1.0 <= est <= 6.0,
            criterion="f^ within 10 % of its final change in 1-6 s after the onset",
        ),
    ]


def real_rudder(
    out_dir: Path,
    progress=None,
    jobs: int = 1,
    path: str = "fast",
    optimum: bool = True,
    study: Study = STUDY,
) -> RealRudder:
    """The section: every run of :func:`runs`, the optima (``optimum``), the claims under the
    last noise level of the study, and the figures written into ``out_dir``.

    Parameters
    ----------
    out_dir : Path
        The reproduction's folder (one figure per noise level, PNG and SVG).
    progress : callable, optional
        Called with each piece of work (:func:`work` of them).
    jobs : int
        Processes.
    path : str
        Simulation path.
    optimum : bool
        Solve the optima at each rate (without them no ratio to the optimum).
    study : Study
        The section's set-up.

    Returns
    -------
    RealRudder
        The case, rates, noise levels, optima, the degradation table, the claims under noise
        and the figures.
    """
    results = run_many(runs(study), jobs, path, progress)
    optima = rate_optima(study.rates, progress, jobs) if optimum else None
    best = {o.rate_deg_s: o.adjusting_s for o in optima or ()}
    table = [degradation_row(k, res, best.get(k.rate_deg_s)) for k, res in results.items()]
    claims = claims_under_noise(study.noise[-1], progress, jobs, path)
    figures, panels = [], {}
    for i, n in enumerate(study.noise):
        stem = f"real_rudder_noise_{i}"
        rows = [
            (
                "ideal rudder" if rate is None else f"rudder rate <= {rate:g} deg/s",
                next((o.trajectory for o in optima or () if o.rate_deg_s == rate), None),
                {
                    k.controller: r
                    for k, r in results.items()
                    if (k.rate_deg_s, k.noise) == (rate, n.name)
                },
            )
            for rate in study.rates
        ]
        with D.styled():
            fig = D.fig_real_rudder(
                rows, f"A real rudder: WL-3, 30 deg at 3 V, sensor noise {n.name}"
            )
            files = D.save(fig, Path(out_dir), stem)
        figures += [p.name for p in files]
        panels[stem] = D.describe(fig)
    if progress:
        progress("real rudder figures")
    return RealRudder(
        case="WL-3 model (3), 30 deg step at 3 V, no disturbance (Table 8's case)",
        rates_deg_s=list(study.rates),
        noise=list(study.noise),
        optima=optima,
        table=table,
        claims=claims,
        figures=figures,
        figure_panels=panels,
    )


#: The lagged optimum beside the section (``real_rudder_lag``): (rate limit deg/s, servo lag s).
LAG_CASE = (30.0, 0.05)


def lag_optimum(real: RealRudder | None, case: tuple[float, float] = LAG_CASE) -> LagOptimum:
    """The section's case with the rudder rate-limited and lagged (``case``), its optimum
    (:func:`sptoc.verify.model.lagged`: the simulator's servo in the OCP), against the section's
    lagless optimum at that rate (solved here when the section has none), and the simulator
    driven open loop with its command (:func:`sptoc.verify.replay.simulator_replay`). One WL-3
    solve; a solve that does not converge raises SolverFailed: never a number.

    Parameters
    ----------
    real : RealRudder or None
        The section, whose optimum at the case's rate is reused (None: solved here).
    case : tuple of (float, float)
        Rate limit (deg/s) and servo lag (s).

    Returns
    -------
    LagOptimum
        The lagged optimum's 2 % adjusting time, the lagless one's, the excess, the arcs, the
        status, the certificate, the simulator's replay error and the solve time.

    Raises
    ------
    SolverFailed
        A solve that does not converge.
    """
    from sptoc.verify.optimum import arc_label, solve_optimum
    from sptoc.verify.replay import simulator_replay
    from sptoc.verify.scenario import model_from_scenario

    rate, lag = case
    sc = scenario("sptoc", rate, STUDY.noise[0]).with_(servo_lag_s=lag)
    opt = solve_optimum(model_from_scenario(sc), "adjusting")
    known = [o for o in (real.optima or []) if o.rate_deg_s == rate] if real is not None else []
    lagless = known[0].adjusting_s if known else _solve(rate).adjusting_s
    return LagOptimum(
        rate_deg_s=rate,
        servo_lag_s=lag,
        adjusting_s=opt.tf,
        lagless_adjusting_s=lagless,
        excess_s=opt.tf - lagless,
        arcs=" ".join(arc_label(a) for a in opt.arcs),
        ipopt_status=opt.refined.status,
        certificate_ok=opt.ok,
        simulator_replay=simulator_replay(opt, sc),
        solve_s=opt.elapsed_s,
    )


def work(optimum: bool = True, study: Study = STUDY) -> int:
    """The pieces of work :func:`real_rudder` reports to ``progress`` (runs, optima, the claims'
    runs, the figures): a progress bar's total.

    Parameters
    ----------
    optimum : bool
        Whether the optima are solved.
    study : Study
        The section's set-up.

    Returns
    -------
    int
        The count.
    """
    return len(runs(study)) + (len(study.rates) if optimum else 0) + len(paper().table8) + 2
