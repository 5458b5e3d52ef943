"""``sptoc reproduce``: Section IV of the paper regenerated beside the paper's numbers.

One call runs every simulation the paper's figures and tables need (the named scenarios of
:mod:`sptoc.scenarios`), the optimum of each Table 8 case (``verify/``), the sensitivity of
Table 8 to every reading of :mod:`sptoc.readings` and to the vehicle file's assumptions, and
writes the figures, ``report.md`` and ``results.json``. Every number in the report comes from
this run: nothing is pasted. The paper's own numbers are data in :mod:`sptoc.scenarios`
(``PAPER_TABLE8``, ``PAPER_TOC``) and are shown beside, never used to tune.
"""

from __future__ import annotations

import math
import re
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict
from importlib import resources
from pathlib import Path

import numpy as np

from sptoc import readings as RD
from sptoc.scenarios import PAPER_TABLE8, PAPER_TOC, SCENARIOS, table8_scenario

VOLTS = (1.0, 3.0, 5.0)
CONTROLLERS = ("mc-adrc", "sptoc")


class Progress:
    """One line per finished piece of work on stderr: '[ 3/40  12.1 s] what'."""

    def __init__(self, total: int, stream=sys.stderr, quiet=False):
        self.total, self.done, self.t0, self.stream, self.quiet = (
            total,
            0,
            time.perf_counter(),
            stream,
            quiet,
        )

    def __call__(self, what: str):
        self.done += 1
        if not self.quiet:
            print(
                f"[{self.done:3d}/{self.total}  {time.perf_counter() - self.t0:6.1f} s] {what}",
                file=self.stream,
                flush=True,
            )


# --- the runs -------------------------------------------------------------------------------


def paper_runs() -> dict[str, object]:
    """Every simulation of Section IV, by id 'scenario/label'."""
    runs = {}
    for name in (
        "toc-nomoto",
        "mcadrc-perturbed",
        "mcadrc-selftuning",
        "sptoc-3v",
        "sptoc-perturbed",
        "sptoc-1v",
        "sptoc-5v",
    ):
        for sc in SCENARIOS[name].runs():
            runs[f"{name}/{sc.label or 'nominal'}"] = sc
    return runs


def table8_runs(readings=RD.PAPER, vehicle="wl3", window_only=False) -> dict[tuple, object]:
    """The six Table 8 runs; ``window_only`` ends them at the disturbance's onset (for sweeps:
    the step-response window, and so the adjusting time, is the same)."""
    out = {}
    for c in CONTROLLERS:
        for v in VOLTS:
            sc = table8_scenario(c, v).with_(readings=readings, vehicle=vehicle)
            if window_only:
                sc = sc.with_(disturbance=False, duration=sc.dist_t)
            out[(c, v)] = sc
    return out


def _simulate(args):
    from sptoc.simulation import simulate

    sc, path = args
    return simulate(sc, path=path)


def run_many(scenarios: dict, jobs: int, path: str, progress=None) -> dict:
    """Simulate a dict of scenarios (in ``jobs`` processes when > 1); same keys, Results."""
    keys = list(scenarios)
    out = {}
    if jobs > 1 and len(keys) > 1:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            done = pool.map(_simulate, [(scenarios[k], path) for k in keys])
            for k, res in zip(keys, done, strict=True):
                out[k] = res
                if progress:
                    progress(f"simulated {k}")
    else:
        for k in keys:
            out[k] = _simulate((scenarios[k], path))
            if progress:
                progress(f"simulated {k}")
    return out


# --- vehicle-file assumptions ----------------------------------------------------------------


def _vehicle_variant(tmp: Path, name: str, *subs: tuple[str, str]) -> str:
    """A copy of wl3.toml with values replaced (each pattern matching exactly once), as a path."""
    text = (resources.files("sptoc.vehicles") / "wl3.toml").read_text(encoding="utf-8")
    for pattern, replacement in subs:
        text, count = re.subn(pattern, replacement, text, flags=re.M)
        if count != 1:
            raise RuntimeError(f"vehicle variant {name}: {pattern!r} matched {count} times")
    path = tmp / f"wl3-{name}.toml"
    path.write_text(text, encoding="utf-8")
    return str(path)


def vehicle_alternatives(tmp: Path) -> dict[str, dict]:
    """The vehicle file's assumptions and their alternatives (see sptoc/vehicles/wl3.toml)."""
    knot = 1852.0 / 3600.0
    power = math.log(2.0) / math.log(5.0 / 3.0)  # u ~ V^p through (3 V, 2 kn) and (5 V, 4 kn)
    u1 = 1.04 * (1.0 / 3.0) ** power
    return {
        "rho": {
            "paper": "Water density not stated.",
            "chosen": "1025 kg/m^3 (sea water)",
            "alternative": "1000 kg/m^3 (fresh water)",
            "vehicle": _vehicle_variant(
                tmp, "rho1000", (r"^rho = \{ value = 1025\.0", "rho = { value = 1000.0")
            ),
        },
        "knot": {
            "paper": "'2 kn' cruising speed at 3 V.",
            "chosen": "2 kn = 1.04 m/s (1 kn = 0.52 m/s)",
            "alternative": f"the exact knot: 2 kn = {2 * knot:.4f} m/s, and the propeller "
            "table in exact knots (1, 2, 4 kn)",
            "vehicle": _vehicle_variant(
                tmp,
                "exact-knot",
                (r"^u0 = \{ value = 1\.04,(.*)$", rf"u0 = {{ value = {2 * knot!r},\1"),
                (
                    r"^speed_m_s = \[0\.52, 1\.04, 2\.08\]",
                    f"speed_m_s = [{knot!r}, {2 * knot!r}, {4 * knot!r}]",
                ),
            ),
        },
        "propeller_1v": {
            "paper": "Speed at 1 V not stated.",
            "chosen": "1 V -> 1 kn = 0.52 m/s (from Table 8's time ratios)",
            "alternative": f"power law through the stated points, u ~ V^{power:.3f}: "
            f"1 V -> {u1:.3f} m/s",
            "vehicle": _vehicle_variant(
                tmp, "power-law-1v", (r"^speed_m_s = \[0\.52,", f"speed_m_s = [{u1!r},")
            ),
        },
    }


# --- measurements of the paper's claims ----------------------------------------------------------


def estimate_settling(res, frac=0.1) -> float | None:
    """Time after the disturbance's onset for f^ to come within ``frac`` of its final change."""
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


def claims(results: dict) -> list[dict]:
    """The paper's qualitative claims, each with the measured numbers and a verdict."""
    out = []
    t8 = {k: v for k, v in results.items() if k.startswith(("sptoc-3v", "sptoc-1v", "sptoc-5v"))}
    ov = {k: r.metrics()["overshoot_deg"] for k, r in t8.items()}
    out.append(
        {
            "claim": "MC-ADRC and SPTOC have no overshoot (Table 8 runs)",
            "measured": {k: round(v, 4) for k, v in ov.items()},
            "holds": all(v < 0.3 for v in ov.values()),
            "criterion": "overshoot < 0.3 deg",
        }
    )
    mp = {
        k: results[k].metrics()["adjusting_time_s"]
        for k in results
        if k.startswith("mcadrc-perturbed/")
    }
    vals = [v for v in mp.values() if v is not None]
    spread = (max(vals) - min(vals)) / min(vals) if len(vals) == len(mp) and vals else None
    out.append(
        {
            "claim": "MC-ADRC is scarcely influenced by +-30 % error in b~ and T~ "
            "(Fig. 12, 3 deg step)",
            "measured": {k: v for k, v in mp.items()},
            "spread": spread,
            "holds": spread is not None and spread < 0.15,
            "criterion": "adjusting times within 15 % of each other",
        }
    )
    sp = {k: results[k].metrics() for k in results if k.startswith("sptoc-perturbed/")}
    nominal = sp["sptoc-perturbed/nominal"]

    def worse(m):  # slower, or more overshoot, than the nominal run
        t, t0 = m["adjusting_time_s"], nominal["adjusting_time_s"]
        return (t is None or t > t0 * 1.001) or m["overshoot_deg"] > nominal["overshoot_deg"] + 1e-3

    out.append(
        {
            "claim": "SPTOC worsens with parameter error (Fig. 15)",
            "measured": {
                k: f"{_fmt(m['adjusting_time_s'])} s, overshoot {m['overshoot_deg']:.3f} deg"
                for k, m in sp.items()
            },
            "holds": all(worse(m) for k, m in sp.items() if k != "sptoc-perturbed/nominal"),
            "criterion": "every perturbed run is slower or overshoots more than the nominal",
        }
    )
    est = estimate_settling(results["mcadrc-perturbed/nominal"])
    out.append(
        {
            "claim": "MC-RESO takes about 3 s to estimate the disturbance (Fig. 12(d))",
            "measured": {"f_hat_within_10pct_s": est},
            "holds": est is not None and 1.0 <= est <= 6.0,
            "criterion": "f^ within 10 % of its final change in 1-6 s after the onset",
        }
    )
    return out


# --- the whole job -------------------------------------------------------------------------------


def reproduce(
    out_dir: Path,
    derivation_record: dict,
    optimum=None,
    jobs: int = 1,
    path: str = "fast",
    quiet: bool = False,
    sensitivity: bool = True,
) -> dict:
    """Run everything and write the figures, report.md and results.json into ``out_dir``.

    ``derivation_record`` is ``derivations.build.record()`` (the errata list) and ``optimum`` a
    callable ``optimum(progress) -> dict`` from ``verify`` (or None to skip it): the CLI passes
    them in, so that ``sptoc`` itself never imports ``derivations`` or ``verify``.
    """
    from sptoc import report
    from sptoc.nomoto import nomoto_params
    from sptoc.vehicle import load_vehicle

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = paper_runs()
    tmp = Path(tempfile.mkdtemp(prefix="sptoc-variants-"))
    alt_readings = list(RD.alternatives()) if sensitivity else []
    alt_vehicles = vehicle_alternatives(tmp) if sensitivity else {}
    n_sens = 6 * (len(alt_readings) + len(alt_vehicles))
    prog = Progress(len(runs) + n_sens + (8 if optimum else 0) + 2, quiet=quiet)

    results = run_many(runs, jobs, path, prog)
    opt = optimum(prog) if optimum else None

    sens_runs = {}
    for field, value, rd in alt_readings:
        for key, sc in table8_runs(rd, window_only=True).items():
            sens_runs[("readings", field, value) + key] = sc
    for name, alt in alt_vehicles.items():
        for key, sc in table8_runs(vehicle=alt["vehicle"], window_only=True).items():
            sens_runs[("vehicle", name, alt["alternative"]) + key] = sc
    sens = run_many(sens_runs, jobs, path, prog)

    vehicle = load_vehicle("wl3")
    data = report.collect(
        results=results,
        optimum=opt,
        sensitivity=sens,
        vehicle=vehicle,
        nomoto=nomoto_params(vehicle, vehicle.u0),
        derivations=derivation_record,
        claims=claims(results),
        vehicle_alternatives={
            k: {kk: vv for kk, vv in v.items() if kk != "vehicle"} for k, v in alt_vehicles.items()
        },
        readings=asdict(RD.PAPER),
        paper_table8=PAPER_TABLE8,
        paper_toc=PAPER_TOC,
    )
    figs = report.figures(results, opt, vehicle, out_dir)
    prog("figures")
    data["figures"] = [p.name for p in figs]
    from sptoc.figures import MANIFEST

    data["figure_panels"] = {p.stem: MANIFEST[p.stem] for p in figs if p.suffix == ".png"}
    report.write(data, out_dir)
    prog("report.md and results.json")
    return data


__all__ = ["claims", "paper_runs", "reproduce", "run_many", "table8_runs"]
