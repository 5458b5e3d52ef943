"""The optima that ``sptoc reproduce`` puts beside the paper's numbers.

- each Table 8 case (a 30 deg step on the WL-3 model (3) at 1, 3, 5 V, the plant the
  controllers are simulated on): the minimum achievable 2 % adjusting time (the paper's metric)
  and the rest-to-rest minimum time, each with IPOPT's status and its certificate;
- the Section IV-A case (30 deg on the Nomoto model): rest-to-rest optimum and its trajectory
  (for Fig. 11), and the minimum adjusting time.

The solves are independent, so they run in worker processes when ``jobs`` > 1.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor

import numpy as np
from sptoc.verify.optimum import model_from_scenario, solve_optimum

from sptoc.scenarios import SCENARIOS, table8_scenario

VOLTS = (1.0, 3.0, 5.0)


def _case(key):
    kind, volt, metric = key
    sc = SCENARIOS["toc-nomoto"] if kind == "nomoto" else table8_scenario("sptoc", volt)
    opt = solve_optimum(model_from_scenario(sc), metric)
    out = {
        "tf_s": opt.tf,
        "switch_times_s": opt.switch_times,
        "ipopt_status": opt.refined.status,
        "certificate_ok": opt.ok,
    }
    if kind == "nomoto" and metric == "rest":
        tr = opt.refined
        psi_e, r = tr.x[0], tr.x[1]
        delta = np.append(tr.u, tr.u[-1])  # rudder on each interval, held to the next node
        out["trajectory"] = {
            "t": tr.t,
            "psi_e": psi_e,
            "psi": opt.model.step - psi_e,
            "r": r,
            "delta": delta,
        }
    return key, out


def optima(progress=None, jobs: int = 2) -> dict:
    """{"table8": {volt: {adjusting_s, rest_s, ...}}, "nomoto": {rest_s, switch_s, adjusting_s,
    trajectory}}; a solve that does not converge raises SolverFailed (never a number)."""
    keys = [("wl3", v, m) for v in VOLTS for m in ("adjusting", "rest")]
    keys += [("nomoto", 3.0, "rest"), ("nomoto", 3.0, "adjusting")]
    done = {}
    if jobs > 1:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            for key, out in pool.map(_case, keys):
                done[key] = out
                if progress:
                    progress(f"optimum {key[0]} {key[1]:g} V {key[2]}")
    else:
        for key in keys:
            done[key] = _case(key)[1]
            if progress:
                progress(f"optimum {key[0]} {key[1]:g} V {key[2]}")

    def pair(kind, v):
        a, r = done[(kind, v, "adjusting")], done[(kind, v, "rest")]
        return {
            "adjusting_s": a["tf_s"],
            "rest_s": r["tf_s"],
            "switch_s": (r["switch_times_s"] or [None])[0],
            "ipopt_status": {"adjusting": a["ipopt_status"], "rest": r["ipopt_status"]},
            "certificate_ok": a["certificate_ok"] and r["certificate_ok"],
            **({"trajectory": r["trajectory"]} if "trajectory" in r else {}),
        }

    return {"table8": {v: pair("wl3", v) for v in VOLTS}, "nomoto": pair("nomoto", 3.0)}
