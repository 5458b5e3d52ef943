"""The paper's qualitative claims about Section IV, each measured on this run's results.

Every claim is a :class:`~sptoc.reproduction.records.Claim`: the numbers measured (by run), the
criterion they are held to and the verdict. The runs are found by their keys (the paper's case
and what the run varies), never by their names.
"""

from __future__ import annotations

import numpy as np

from sptoc.paper import paper
from sptoc.reproduction.records import Claim, RunKey
from sptoc.reproduction.runs import table8_key


def estimate_settling(res, frac=0.1) -> float | None:
    """Time after the disturbance's onset for f^ to come within ``frac`` of its final change.

    The final value is the mean of f^ over the run's last 2 s; the change is from the sample
    before the onset.

    Parameters
    ----------
    res : Result
        A run with a disturbance and the observer's ``f_hat`` signal.
    frac : float
        The tolerance, a fraction of the change.

    Returns
    -------
    float or None
        Seconds from the onset after which f^ stays within ``frac`` of the change of its final
        value; 0.0 when it never leaves; None without a disturbance, without ``f_hat``, for a
        change below 1e-12, or when f^ is outside at the last sample.
    """
    if res.k_dist is None or "f_hat" not in res.signals:
        return None
    f = res.signals["f_hat"]
    k0 = res.k_dist
    before = f[k0 - 1]
    tail = f[-int(max(1, 2.0 / res.scenario.ts)) :]
    final = float(np.mean(tail))
    change = final - before
    if abs(change) < 1e-12:
        return None
    off = np.abs(f[k0:] - final) > frac * abs(change)
    idx = np.flatnonzero(off)
    if idx.size == 0:
        return 0.0
    return float(res.t[k0 + idx[-1] + 1] - res.t[k0]) if k0 + idx[-1] + 1 < f.size else None


def _fmt(x) -> str:
    return "n/a" if x is None else f"{x:.3f}"


def _case(runs: dict, scenario: str) -> dict[RunKey, dict]:
    """The metrics of the runs of one case, in run order."""
    return {k: r.metrics() for k, r in runs.items() if k.scenario == scenario}


def no_overshoot(runs: dict) -> Claim:
    """MC-ADRC and SPTOC have no overshoot in the Table 8 runs (overshoot < 0.3 deg).

    Parameters
    ----------
    runs : dict
        RunKey -> Result of the paper's runs.

    Returns
    -------
    Claim
        The claim, its measured numbers, whether it holds, its criterion.
    """
    t8 = {table8_key(c, v) for c, v in paper().table8}
    ov = {k: r.metrics()["overshoot_deg"] for k, r in runs.items() if k in t8}
    return Claim(
        claim="MC-ADRC and SPTOC have no overshoot (Table 8 runs)",
        measured={k: round(v, 4) for k, v in ov.items()},
        holds=all(v < 0.3 for v in ov.values()),
        criterion="overshoot < 0.3 deg",
    )


def mcadrc_robust(runs: dict) -> Claim:
    """MC-ADRC is scarcely influenced by +-30 % error in b~ and T~ (Fig. 12): adjusting times
    within 15 % of each other.

    Parameters
    ----------
    runs : dict
        RunKey -> Result of the paper's runs.

    Returns
    -------
    Claim
        The claim, its measured numbers, whether it holds, its criterion.
    """
    mp = {k: m["adjusting_time_s"] for k, m in _case(runs, "mcadrc-perturbed").items()}
    vals = [v for v in mp.values() if v is not None]
    spread = (max(vals) - min(vals)) / min(vals) if len(vals) == len(mp) and vals else None
    return Claim(
        claim="MC-ADRC is scarcely influenced by +-30 % error in b~ and T~ (Fig. 12, 3 deg step)",
        measured=mp,
        spread=spread,
        holds=spread is not None and spread < 0.15,
        criterion="adjusting times within 15 % of each other",
    )


def sptoc_sensitive(runs: dict) -> Claim:
    """SPTOC worsens with parameter error (Fig. 15): every perturbed run slower or with more
    overshoot than the nominal.

    Parameters
    ----------
    runs : dict
        RunKey -> Result of the paper's runs.

    Returns
    -------
    Claim
        The claim, its measured numbers, whether it holds, its criterion.
    """
    sp = _case(runs, "sptoc-perturbed")
    nominal = next(m for k, m in sp.items() if k.nominal)

    def worse(m):  # slower, or more overshoot, than the nominal run
        t, t0 = m["adjusting_time_s"], nominal["adjusting_time_s"]
        return (t is None or t > t0 * 1.001) or m["overshoot_deg"] > nominal["overshoot_deg"] + 1e-3

    return Claim(
        claim="SPTOC worsens with parameter error (Fig. 15)",
        measured={
            k: f"{_fmt(m['adjusting_time_s'])} s, overshoot {m['overshoot_deg']:.3f} deg"
            for k, m in sp.items()
        },
        holds=all(worse(m) for k, m in sp.items() if not k.nominal),
        criterion="every perturbed run is slower or overshoots more than the nominal",
    )


def reso_settles(runs: dict) -> Claim:
    """MC-RESO estimates the disturbance in about 3 s (Fig. 12(d)): f^ within 10 % of its
    final change 1-6 s after the onset (:func:`estimate_settling`).

    Parameters
    ----------
    runs : dict
        RunKey -> Result of the paper's runs.

    Returns
    -------
    Claim
        The claim, its measured numbers, whether it holds, its criterion.
    """
    nominal = next(k for k in runs if k.scenario == "mcadrc-perturbed" and k.nominal)
    est = estimate_settling(runs[nominal])
    return Claim(
        claim="MC-RESO takes about 3 s to estimate the disturbance (Fig. 12(d))",
        measured={"f_hat_within_10pct_s": est},
        holds=est is not None and 1.0 <= est <= 6.0,
        criterion="f^ within 10 % of its final change in 1-6 s after the onset",
    )


def claims(runs: dict) -> list[Claim]:
    """The paper's qualitative claims, each with the measured numbers and a verdict.

    Parameters
    ----------
    runs : dict
        RunKey -> Result of the paper's runs.

    Returns
    -------
    list of Claim
        No overshoot, MC-ADRC's robustness, SPTOC's sensitivity, MC-RESO's settling.
    """
    return [no_overshoot(runs), mcadrc_robust(runs), sptoc_sensitive(runs), reso_settles(runs)]
