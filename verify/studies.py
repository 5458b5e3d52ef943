"""Convergence studies of the optimum (:func:`sptoc.verify.optimum.solve_optimum`).

- :func:`convergence`: the direct method's t_f against the number of intervals N;
- :func:`rate_convergence`: the rate-limited rudder's optimum against the ideal one as the rate
  grows (:data:`RATES`);
- :func:`lag_convergence`: the lagged rudder's optimum against the lagless one as the lag
  shrinks (:data:`LAGS`).
"""

from __future__ import annotations

import time

from sptoc.units import rad
from sptoc.verify.model import HeadingModel, lagged, rate_limited
from sptoc.verify.ocp import solve_direct
from sptoc.verify.optimum import arc_label, certificate_twin, closed_form, solve_optimum
from sptoc.verify.rudders.rate import hold_entry_densities


def convergence(
    model: HeadingModel,
    ns=(25, 50, 100, 200, 400),
    metric: str = "rest",
    reference: float | None = None,
) -> list[dict]:
    """t_f of the direct method against N, and its error against ``reference`` (default: the
    closed form on the Nomoto plant, else the refined optimum at the largest N)."""
    rows = []
    for n in ns:
        t0 = time.perf_counter()
        d = solve_direct(model, n, metric)
        rows.append(
            {
                "n": n,
                "tf_s": float(d.cost),
                "ipopt_status": d.status,
                "solve_s": time.perf_counter() - t0,
            }
        )
    if reference is None:
        cf = closed_form(model, metric)
        reference = cf[1] if cf is not None else solve_optimum(model, metric, max(ns)).tf
    for row in rows:
        row["error_rel"] = (row["tf_s"] - reference) / reference
    return rows


#: The rudder rates (deg/s) of the convergence study, slow ship steering gear to fast servos.
RATES = (2.5, 10.0, 30.0, 60.0, 200.0, 1000.0)


def rate_convergence(model: HeadingModel, rates=RATES, metric: str = "rest", n: int = 100) -> dict:
    """The optimum of ``metric`` with the rudder rate-limited at each of ``rates`` (deg/s)
    against the ideal rudder's: t_f, its excess over the ideal one, that excess in units of
    tau = delta_max / R (the time from amidships to full rudder), and the first-order excess
    derived on the Nomoto plant (generated ``rate_limit_cost``: tau rest-to-rest, tau / 2 for
    the adjusting time entered under full rudder; for other metrics and plants only a
    comparison)."""
    from sptoc.laws.rudder_rate import rate_limit_cost
    from sptoc.ops import FLOAT

    ideal = solve_optimum(model, metric, n)
    rows = []
    for rate in rates:
        opt = solve_optimum(rate_limited(model, rad(rate)), metric, n)
        tau = model.delta_max / rad(rate)
        first_order = rate_limit_cost(FLOAT, model.delta_max, rad(rate))
        excess = opt.tf - ideal.tf
        rows.append(
            {
                "rate_deg_s": float(rate),
                "tf_s": opt.tf,
                "excess_s": excess,
                "excess_over_tau": excess / tau,
                "first_order_s": float(first_order[0 if metric == "rest" else 1]),
                "arcs": " ".join(arc_label(a) for a in opt.arcs),
                "certificate_ok": opt.ok,
                "solve_s": opt.elapsed_s,
            }
        )
    return {"metric": metric, "ideal_tf_s": ideal.tf, "rows": rows}


#: The servo lags (s) of the lag's convergence study (:func:`lag_convergence`).
LAGS = (0.1, 0.05, 0.025, 0.0125)


def lag_convergence(
    model: HeadingModel,
    lags=LAGS,
    rate: float | None = None,
    metric: str = "rest",
    n: int = 100,
) -> dict:
    """The optimum of ``metric`` with the servo lag T_s at each of ``lags`` (s) against the
    lagless one's (``model``, the ideal rudder, or with ``rate`` (deg/s) rate-limited): t_f,
    the excess over the lagless t_f, that excess over T_s and over T_s^2. Without a rate limit
    the excess is first order, c T_s with the constant derived on the Nomoto plant (generated
    ``lag_cost``: 2 ln 2 rest-to-rest, 1 for the adjusting time entered under full command;
    ``first_order_s``); with a rate limit the lag only changes how the rudder meets the bound
    and the excess is O(T_s^2) (``derivations/rudder_rate.py``, ``lag_rate_order``): to
    leading order the rudder area lost at each hold's entry (generated ``lag_rate_area``, R
    T_s^2 / 2) times the lagless optimum's multiplier density there
    (:func:`sptoc.verify.rudders.rate.hold_entry_densities`; ``second_order_s``)."""
    from sptoc.laws.rudder_rate import lag_cost, lag_rate_area
    from sptoc.ops import FLOAT

    R = None if rate is None else rad(rate)
    base = model if R is None else rate_limited(model, R)
    lagless = solve_optimum(base, metric, n)
    if R is not None:
        twin = (
            base
            if lagless.certified is lagless.refined
            else certificate_twin(base, lagless.refined)
        )
        density = sum(hold_entry_densities(twin, lagless.certified))
    rows = []
    for lag in lags:
        opt = solve_optimum(lagged(model, lag, R), metric, n)
        excess = opt.tf - lagless.tf
        row = {
            "lag_s": float(lag),
            "tf_s": opt.tf,
            "excess_s": excess,
            "excess_over_lag": excess / lag,
            "excess_over_lag2": excess / lag**2,
            "arcs": " ".join(arc_label(a) for a in opt.arcs),
            "certificate_ok": opt.ok,
            "solve_s": opt.elapsed_s,
        }
        if R is None:
            row["first_order_s"] = float(lag_cost(FLOAT, lag)[0 if metric == "rest" else 1])
        else:
            row["second_order_s"] = density * float(lag_rate_area(FLOAT, R, lag))
        rows.append(row)
    return {
        "metric": metric,
        "rudder_rate_max_deg_s": rate,
        "lagless_tf_s": lagless.tf,
        "order": 1 if R is None else 2,
        "rows": rows,
    }
