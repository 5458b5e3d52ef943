"""``sptoc design``: one vehicle from its coefficients to its controllers' gap to the optimum.

For a vehicle (bundled or a file) at a surge speed U (default its u0):

1. Nomoto K and T in both forms (:func:`sptoc.nomoto.nomoto_params`): the yaw-only (38), on
   which the controllers are designed, and the sway-yaw linearisation of (3);
2. the controllers scaled to U, each by its own schedule: (b~, T~, kp, kd) by (29) for the
   observer controllers (Tables 6, 7 gains), r_max by (36) for SPTOC, K~, T~ by (6) for TOC. At
   U = u0 the scaling is the identity and the controllers are run without self-tuning;
   elsewhere they are self-tuning on the measured speed (as Sec. IV-C case 2);
3. the gap (:func:`sptoc.verify.gap.run_case`, the ``adjusting`` metric): each controller's
   30 deg step on the vehicle's model (3) at U (compiled path, Table 8 set-up, no disturbance)
   against the certified minimum 2 % adjusting time of the same plant. The runs last
   :data:`HORIZON_T` times the slowest of |T0|, |T1|, |T2| after the step (at least 30 s and 3
   times the optimum): WL-3's 30 s of Table 8, but 1180 s on the Mariner (T1 = 118 s), whose
   RTOC settles after 109 s.

A row is ``controller, adjusting_time_s, optimal_s, ratio, overshoot_deg``, or ``controller,
refused`` with the reason: the design is refused when the simulation's checks reject the
controller on this vehicle (the message of the check: the controllers' assumptions on the vehicle,
:func:`sptoc.nomoto.check_vehicle`), or when its step never keeps the 2 % band within the run (no
adjusting time). Input errors (the vehicle file, the speed, the step) are raised, not refused.
A controller faster than the optimum (ratio below 1 - RATIO_TOL) or a certificate that does not
hold is a failure, as in ``sptoc verify``.

4. the vehicle's own rudder, when its file gives one (``[rudder] rate_max``, ``servo_lag``:
   :func:`own_rudder`): the same step of every accepted controller on that servo against the
   certified optimum of the same servo (the real-rudder map's cell, :mod:`sptoc.verify.realmap`),
   with the rudder's reversals per second and RMS rate after band entry. A cell whose optimum is
   not solved or not certified has no ratio and says why; a controller faster than a certified
   optimum, or a failed certificate, is a failure. WL-3 and the REMUS 100 have none.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

from sptoc import ops as O
from sptoc.controllers import RTOC, SPTOC, TOC
from sptoc.errors import InputError
from sptoc.laws import fuzzy as fuzzy_laws
from sptoc.laws import nomoto as nomoto_laws
from sptoc.nomoto import nomoto_params
from sptoc.scenarios import CASE1_VOLT
from sptoc.units import deg
from sptoc.vehicle import load_vehicle
from sptoc.verify.gap import CONTROLLERS, RATIO_TOL, Case, run_case
from sptoc.verify.optimum import Optimum

#: Each run lasts at least this many times the vehicle's slowest Nomoto time constant after the
#: step (and 30 s, and 3 times the optimum, as in the gap table).
HORIZON_T = 10.0


@dataclass(frozen=True)
class Row:
    """One controller's line of the gap table: its times, or why it was refused."""

    controller: str
    adjusting_time_s: float | None = None
    optimal_s: float | None = None
    ratio: float | None = None
    overshoot_deg: float | None = None
    refused: str | None = None

    def as_json(self) -> dict:
        if self.refused is not None:
            return {"controller": self.controller, "refused": self.refused}
        return {k: v for k, v in asdict(self).items() if k != "refused"}


@dataclass(frozen=True)
class VehicleDesign:
    """What ``sptoc design`` found for one vehicle at one speed (see the module doc)."""

    vehicle: str
    speed_m_s: float
    u0_m_s: float
    step_deg: float
    case: Case
    nomoto: dict[str, float]
    scaling: dict[str, dict[str, float]]
    rows: tuple[Row, ...]
    optimum: Optimum | None  # the adjusting optimum; None when every controller is refused
    failures: tuple[str, ...]
    #: the gap on the vehicle's own rudder (:func:`own_rudder`); None: the file gives none
    own_rudder: dict | None = None

    @property
    def ok(self) -> bool:
        return not self.failures

    @property
    def accepted(self) -> list[str]:
        return [r.controller for r in self.rows if r.refused is None]

    def as_json(self) -> dict:
        opt = self.optimum
        bad = [] if opt is None else list(opt.failed_checks)
        return {
            "vehicle": self.vehicle,
            "speed_m_s": self.speed_m_s,
            "u0_m_s": self.u0_m_s,
            "self_tuning": self.case.self_tuning,
            "step_deg": self.step_deg,
            "nomoto": self.nomoto,
            "scaling": self.scaling,
            "optimum": None
            if opt is None
            else {
                "metric": "adjusting",
                "tf_s": opt.tf,
                "switch_times_s": opt.switch_times,
                "ipopt_status": opt.refined.status,
                "certificate_ok": not bad,
                "failed_checks": bad,
                "solve_s": opt.elapsed_s,
            },
            "rows": [r.as_json() for r in self.rows],
            "ratio_tolerance": RATIO_TOL,
            "failures": list(self.failures),
            "ok": self.ok,
        } | ({} if self.own_rudder is None else {"own_rudder": self.own_rudder})


def scaled(controller, u: float) -> dict[str, float]:
    """The controller's scheduled numbers at speed ``u``: TOC's K~, T~ (6); b~, T~ (29) and, with
    a PD part, kp, kd (29) (controller units) of the observer controllers; SPTOC's r_max (36);
    none for a plug-in without a ``schedule``."""
    d = controller.design
    if not hasattr(controller, "schedule") and not isinstance(controller, TOC):
        return {}  # a plug-in without the paper's schedules: nothing to report
    if isinstance(controller, TOC):
        K, T = nomoto_laws.nomoto_scaled(O.FLOAT, d.K0, d.T0, d.u0, u)
        return {"K": K, "T": T}
    out = dict(controller.schedule(O.FLOAT, u)._asdict())
    if isinstance(controller, RTOC):  # no PD part: its kp_bar, kd_bar are 0
        return {"b": out["b"], "T": out["T"]}
    if isinstance(controller, SPTOC):
        r_max = fuzzy_laws.rmax_scaled(O.FLOAT, controller.r_max0, d.u0, u)
        out["r_max_deg_s"] = deg(r_max / controller.scale)
    return out


def own_rudder(
    case: Case, rate_deg_s: float | None, lag_s: float, controllers, n: int, min_horizon_s: float
) -> tuple[dict, list[str]]:
    """The gap of ``controllers`` on ``case`` with the vehicle's own rudder servo.

    Parameters
    ----------
    case : Case
        The design's case (vehicle, speed, step).
    rate_deg_s : float or None
        The vehicle file's rudder rate limit (deg/s); None: none.
    lag_s : float
        The vehicle file's servo lag T_s (s); 0: none.
    controllers : sequence of str
        The accepted controllers.
    n : int
        Intervals of the direct method.
    min_horizon_s : float
        The shortest run after the step (s): the design's; longer when 3 times the optimum is.

    Returns
    -------
    tuple of (dict, list of str)
        The JSON record (the rudder, its optimum with its verdict, one real-rudder map row per
        controller) and the failures (a ratio below 1 - RATIO_TOL, a failed certificate).
    """
    from sptoc.verify.gap import horizon_s
    from sptoc.verify.gapmap import SETTINGS, solve_cell
    from sptoc.verify.realmap import Rudder, RudderCase, rudder_cell

    rcase = RudderCase(case, Rudder(rate_deg_s, lag_s))
    record, _ = solve_cell(rcase, n, SETTINGS)
    horizon = horizon_s(record.tf_s, min_horizon_s) if record.converged else min_horizon_s
    rows = [rudder_cell(rcase, c, record, horizon) for c in controllers]
    failures = [
        f"own rudder: {r.controller}: ratio {r.best_ratio:.6f} < 1 - {RATIO_TOL:g}: the "
        "controller beats the optimum of the same rudder, so the OCP or the simulation is wrong"
        for r in rows
        if not r.ok
    ] + [f"own rudder: the optimum's certificate check {k} failed" for k in record.failed_checks]
    doc = {
        "rudder_rate_max_deg_s": rate_deg_s,
        "servo_lag_s": lag_s,
        "from": "vehicle file",
        "optimum": {
            k: getattr(record, k)
            for k in ("tf_s", "optimal_s", "certified", "reason", "ipopt_status", "solve_s")
        },
        "rows": [r.as_json() for r in rows],
    }
    return doc, failures


def design(
    vehicle: str = "wl3",
    speed_m_s: float | None = None,
    step_deg: float = 30.0,
    n: int = 100,
    progress=None,
    controllers=CONTROLLERS,
) -> VehicleDesign:
    """Each of ``controllers`` (default: every registered one; names or plug-in specs) designed
    for ``vehicle`` at ``speed_m_s`` (default u0) and its gap."""
    from sptoc.runsetup import build

    veh = load_vehicle(vehicle)
    u = veh.u0 if speed_m_s is None else veh.check_speed(speed_m_s, "the design speed")
    nomoto = nomoto_params(veh, u)
    case = Case("wl3", CASE1_VOLT, step_deg, vehicle=vehicle, speed_m_s=u, self_tuning=u != veh.u0)
    case.scenario().check()  # the run's own inputs (the step...): bad input, not a refusal
    refused, scaling = {}, {}
    for name in controllers:
        try:
            scaling[name] = scaled(build(case.scenario(name)).controller, u)
        except InputError as exc:
            refused[name] = str(exc)
    accepted = [c for c in controllers if c not in refused]
    gap, optimum, own, own_failures = {}, None, None, []
    if accepted:
        slowest = max(abs(nomoto[k]) for k in ("T_simplified", "T1", "T2"))
        min_horizon = max(30.0, HORIZON_T * slowest)
        rows, optima = run_case(case, accepted, n, progress, ("adjusting",), min_horizon)
        gap, optimum = {r["controller"]: r for r in rows}, optima["adjusting"]
        if veh.rudder_rate_max_deg_s is not None or veh.servo_lag_s > 0.0:
            own, own_failures = own_rudder(
                case, veh.rudder_rate_max_deg_s, veh.servo_lag_s, accepted, n, min_horizon
            )
    out, failures = [], []
    for name in controllers:
        r = gap.get(name)
        if r is not None and r["controller_s"] is None:
            refused[name] = (
                f"its {step_deg:g} deg step never keeps the 2 % band within the run "
                "(no adjusting time)"
            )
        if name in refused:
            out.append(Row(name, refused=refused[name]))
            continue
        out.append(Row(name, r["controller_s"], r["optimal_s"], r["ratio"], r["overshoot_deg"]))
        if not r["ok"]:
            failures.append(
                f"{name}: ratio {r['ratio']:.6f} < 1 - {RATIO_TOL:g}: the controller beats the "
                "optimum, so the OCP or the simulation is wrong"
            )
    if optimum is not None:
        failures += [f"the optimum's certificate check {k} failed" for k in optimum.failed_checks]
    failures += own_failures
    return VehicleDesign(
        veh.name,
        u,
        veh.u0,
        step_deg,
        case,
        nomoto,
        scaling,
        tuple(out),
        optimum,
        tuple(failures),
        own,
    )
