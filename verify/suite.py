"""``sptoc verify``: the gap table plus the checks on the optimum itself.

- the gap (:mod:`sptoc.verify.gap`) over the given cases, with every optimum's certificate;
- ``closed_form_rest``: on every Nomoto case, the rest-to-rest optimum (refined) against the
  closed form ``toc_times``, relative tolerance 1e-8;
- ``convergence``: the direct method on the Nomoto plant, 30 deg at 3 V, for N = 25 ... 400
  (25, 50, 100 with ``quick``): its t_f approaches the closed form from above (a uniform grid
  restricts the rudder, so it cannot beat the optimum; tolerance 1e-7 relative below it, the
  direct solve's own accuracy) and the error at the largest N is below the one at the smallest.
  The decay is slow and irregular: the error depends on where the switch falls in its interval.
"""

from __future__ import annotations

from sptoc.verify.gap import Case, gap
from sptoc.verify.optimum import solve_optimum
from sptoc.verify.scenario import model_from_scenario
from sptoc.verify.studies import convergence


def verify(cases, n: int = 100, quick: bool = False, progress=None) -> dict:
    out = gap(cases, n=n, progress=progress)
    checks = {}
    for case in cases:
        if case.plant != "nomoto":
            continue
        opt = solve_optimum(model_from_scenario(case.scenario()), "rest", n)
        c = opt.certificate["closed_form_tf"]
        checks[f"closed_form_rest_{case.volt:g}v_{case.step_deg:g}deg"] = c.as_json()
        if not c.ok:
            out["failures"].append(
                f"nomoto {case.volt:g} V {case.step_deg:g} deg: rest-to-rest "
                f"optimum {opt.tf!r} s differs from the closed form by "
                f"{c.value:.2e}"
            )
    if progress is not None:
        progress("convergence study (Nomoto, 30 deg, 3 V)")
    model = model_from_scenario(Case("nomoto", 3.0, 30.0).scenario())
    rows = convergence(model, (25, 50, 100) if quick else (25, 50, 100, 200, 400), "rest")
    above = min(r["error_rel"] for r in rows)
    ok = above >= -1e-7 and abs(rows[-1]["error_rel"]) < abs(rows[0]["error_rel"])
    checks["convergence"] = {
        "value": rows[-1]["error_rel"],
        "tolerance": abs(rows[0]["error_rel"]),
        "ok": ok,
        "note": "direct t_f error at the largest N (>= -1e-7, below the error at the smallest N)",
    }
    if not ok:
        out["failures"].append("the direct method does not approach the closed form in N")
    out["checks"] = checks
    out["convergence"] = rows
    out["quick"] = quick
    out["ok"] = not out["failures"]
    return out
