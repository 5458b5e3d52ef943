"""The reproduction's report: ``results.json`` (every number) and ``report.md`` (readable).

:func:`collect` turns the run's results into one JSON-ready dict; :func:`write` renders it.
The Markdown is written only from that dict, so ``report.md`` and ``results.json`` cannot
disagree, and nothing in either is typed by hand except the paper's own numbers (data in
:mod:`sptoc.scenarios`) and the text of the readings register (:mod:`sptoc.readings`).
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from sptoc import readings as RD
from sptoc.units import deg

TABLE8_ORDER = [(c, v) for c in ("mc-adrc", "sptoc") for v in (1.0, 3.0, 5.0)]
T8_RUN = {1.0: "sptoc-1v", 3.0: "sptoc-3v", 5.0: "sptoc-5v"}


def _t8_key(controller: str, volt: float) -> str:
    return f"{T8_RUN[volt]}/{'nominal' if controller == 'sptoc' else 'controller=mc-adrc'}"


def _r(x, nd=4):
    return None if x is None else round(float(x), nd)


def _ratio(a, b):
    return None if a is None or b in (None, 0) else a / b


def collect(
    *,
    results,
    optimum,
    sensitivity,
    vehicle,
    nomoto,
    derivations,
    claims,
    vehicle_alternatives,
    readings,
    paper_table8,
    paper_toc,
) -> dict:
    """Every number of the report, JSON-ready."""
    metrics = {k: r.metrics() for k, r in results.items()}
    table8 = []
    for c, v in TABLE8_ORDER:
        m = metrics[_t8_key(c, v)]
        opt = None if optimum is None else optimum["table8"][v]
        optimal = None if opt is None else opt["adjusting_s"]
        table8.append(
            {
                "volt": v,
                "controller": c,
                "paper_s": paper_table8[(c, v)],
                "reproduced_s": m["adjusting_time_s"],
                "optimal_s": optimal,
                "ratio_to_optimal": _ratio(m["adjusting_time_s"], optimal),
                "paper_ratio_to_optimal": _ratio(paper_table8[(c, v)], optimal),
                "rel_diff_to_paper": _ratio(
                    None
                    if m["adjusting_time_s"] is None
                    else m["adjusting_time_s"] - paper_table8[(c, v)],
                    paper_table8[(c, v)],
                ),
                "overshoot_deg": m["overshoot_deg"],
                "rudder_effort": m["rudder_effort"],
                "optimal_rest_to_rest_s": None if opt is None else opt["rest_s"],
            }
        )
    toc = metrics["toc-nomoto/nominal"]
    toc_row = {
        "adjusting_time_s": toc["adjusting_time_s"],
        "first_reversal_s": toc["first_reversal_s"],
        "psi_e_at_reversal_deg": toc["first_reversal_psi_e_deg"],
        "r_at_reversal_deg_s": toc["first_reversal_r_deg_s"],
        "paper": paper_toc,
    }
    if optimum is not None and optimum.get("nomoto"):
        toc_row["optimum"] = {k: v for k, v in optimum["nomoto"].items() if k != "trajectory"}
    base = {(r["controller"], r["volt"]): r["reproduced_s"] for r in table8}
    sens = {}
    for key, res in sensitivity.items():
        kind, field, value, c, v = key
        entry = sens.setdefault(
            f"{kind}:{field}={value}", {"kind": kind, "field": field, "value": value, "table8": []}
        )
        t = res.metrics()["adjusting_time_s"]
        entry["table8"].append(
            {
                "controller": c,
                "volt": v,
                "adjusting_time_s": t,
                "change_s": None if t is None or base[(c, v)] is None else t - base[(c, v)],
                "overshoot_deg": res.metrics()["overshoot_deg"],
            }
        )
    for entry in sens.values():
        changes = [abs(x["change_s"]) for x in entry["table8"] if x["change_s"] is not None]
        entry["max_abs_change_s"] = max(changes) if len(changes) == len(entry["table8"]) else None
        entry["undefined_runs"] = sum(x["adjusting_time_s"] is None for x in entry["table8"])
    register = []
    for f, info in RD.REGISTER.items():
        register.append(
            {
                "reading": f,
                "paper": info["paper"],
                "chosen": readings[f],
                "alternatives": [x for x in RD.CHOICES[f] if x != readings[f]],
                "evidence": info["evidence"],
                "sensitivity": [
                    e for e in sens.values() if e["kind"] == "readings" and e["field"] == f
                ],
            }
        )
    for f, info in vehicle_alternatives.items():
        register.append(
            {
                "reading": f"vehicle:{f}",
                "paper": info["paper"],
                "chosen": info["chosen"],
                "alternatives": [info["alternative"]],
                "evidence": "sptoc/vehicles/wl3.toml",
                "sensitivity": [
                    e for e in sens.values() if e["kind"] == "vehicle" and e["field"] == f
                ],
            }
        )
    runs = {
        k: {kk: vv for kk, vv in m.items() if kk != "undefined"} | {"undefined": m["undefined"]}
        for k, m in metrics.items()
    }
    return {
        "table8": table8,
        "tables": parameter_tables(vehicle),
        "toc_nomoto": toc_row,
        "nomoto": nomoto,
        "vehicle": {
            "name": vehicle.name,
            "coefficients": vehicle.coeffs,
            "delta_max_deg": deg(vehicle.delta_max),
            "u0_m_s": vehicle.u0,
            "propeller": {
                "volts": list(vehicle.propeller.volts),
                "speed_m_s": list(vehicle.propeller.speed_m_s),
            },
        },
        "runs": runs,
        "claims": claims,
        "assumptions": register,
        "errata": [e for e in derivations["equations"] if e["verdict"] != "confirmed"],
        "verdict_counts": {
            v: sum(e["verdict"] == v for e in derivations["equations"])
            for v in ("confirmed", "erratum", "ambiguous")
        },
        "optimum": None
        if optimum is None
        else {
            str(v): {k: x for k, x in o.items() if k != "trajectory"}
            for v, o in optimum["table8"].items()
        },
    }


def parameter_tables(vehicle) -> dict:
    """Table 3 (rudder coefficients) and Tables 6-7 as used, with the gains (29) and r_max (36)
    each controller actually runs with at 1, 3 and 5 V (from the generated laws)."""
    from sptoc.controllers.observer import TABLE6
    from sptoc.controllers.sptoc import TABLE7
    from sptoc.laws import fuzzy, scaling
    from sptoc.ops import FLOAT
    from sptoc.plants import nominal_nomoto

    K0, T0 = nominal_nomoto(vehicle)
    b0, u0 = K0 / T0, vehicle.u0
    scaled = []
    for v in (1.0, 3.0, 5.0):
        u = vehicle.propeller.speed(v)
        row = {"volt": v, "u_m_s": u}
        for name, table in (("mc-adrc", TABLE6), ("sptoc", TABLE7)):
            b, T, kp, kd = scaling.self_tuning(
                FLOAT, b0, T0, u0, u, table["kp_bar"], table["kd_bar"]
            )
            row[name] = {"b": b, "T_s": T, "kp": kp, "kd": kd}
        row["sptoc"]["r_max_deg_s"] = fuzzy.rmax_scaled(FLOAT, TABLE7["r_max0_deg_s"], u0, u)
        scaled.append(row)
    c = vehicle.coeffs
    return {
        "table3": {
            "X_delta": c["X_delta"],
            "Y_delta": c["Y_delta"],
            "N_delta": c["N_delta"],
            "delta_max_deg": deg(vehicle.delta_max),
        },
        "table6": dict(TABLE6),
        "table7": dict(TABLE7),
        "b0": b0,
        "T0_s": T0,
        "scaled": scaled,
    }


def tables_markdown(t: dict) -> str:
    t3, t6, t7 = t["table3"], t["table6"], t["table7"]
    out = [
        "| Table 3 | X'_delta | Y'_delta | N'_delta | delta_max |",
        "|---|---|---|---|---|",
        f"| WL-3 | {t3['X_delta']:.4g} | {t3['Y_delta']:.4g} | {t3['N_delta']:.4g} | "
        f"{t3['delta_max_deg']:g} deg |",
        "",
        "Table 6 (MC-ADRC, and the MC-RESO of SPTOC): "
        + ", ".join(f"{k} = {v:g}" for k, v in t6.items())
        + ".",
        "Table 7 (SPTOC): " + ", ".join(f"{k} = {v:g}" for k, v in t7.items()) + ".",
        f"b0 = K0/T0 = {t['b0']:.4f} 1/s^2, T0 = {t['T0_s']:.4f} s (38).",
        "",
        "Scaled as used (29), (36) (the 3 V runs use u0; 1 V and 5 V self-tune on the "
        "measured speed):",
        "",
        "| volt | u (m/s) | b~ | T~ (s) | MC-ADRC kp | kd | SPTOC kp | kd | r_max (deg/s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in t["scaled"]:
        a, s = r["mc-adrc"], r["sptoc"]
        out.append(
            f"| {r['volt']:g} V | {r['u_m_s']:.3f} | {a['b']:.4f} | {a['T_s']:.4f} | "
            f"{a['kp']:.3f} | "
            f"{a['kd']:.3f} | {s['kp']:.3f} | {s['kd']:.3f} | {s['r_max_deg_s']:.3f} |"
        )
    return "\n".join(out)


# --- figures ---------------------------------------------------------------------------------


def _pick(results, prefix, rename=None):
    out = {}
    for k, r in results.items():
        if k.startswith(prefix + "/"):
            label = k.split("/", 1)[1]
            out[(rename or {}).get(label, label)] = r
    return out


def figures(results, optimum, vehicle, out_dir: Path) -> list[Path]:
    """Every figure of the paper that shows data, written as PNG + SVG."""
    from sptoc import figures as F
    from sptoc.controllers.sptoc import TABLE7
    from sptoc.fuzzy import PSI_PEAKS, R_PEAKS
    from sptoc.plants import nominal_nomoto

    K0, T0 = nominal_nomoto(vehicle)
    dmax = vehicle.delta_max
    beside = {"nominal": "sptoc", "controller=mc-adrc": "mc-adrc"}
    toc = results["toc-nomoto/nominal"]
    m = toc.t >= toc.scenario.t_step
    nomoto_opt = None if optimum is None else optimum.get("nomoto", {}).get("trajectory")
    paths = []
    traj = {"TOC run": (toc.psi_d[m] - toc.psi[m], toc.r[m])}
    paths += F.save(F.fig04_switching_curve(K0, T0, dmax, traj), out_dir, "fig04_switching_curve")
    scale = 180.0 / math.pi if RD.PAPER.controller_units == "deg" else 1.0
    paths += F.save(
        F.fig07_rtoc_regions(K0 / T0, T0, dmax, TABLE7["gamma"], scale),
        out_dir,
        "fig07_rtoc_regions",
    )
    paths += F.save(
        F.fig08_phase_loci(_pick(results, "sptoc-3v", beside)), out_dir, "fig08_phase_loci"
    )
    paths += F.save(
        F.fig09_10_memberships(PSI_PEAKS, R_PEAKS, RD.PAPER.outer_mf == "shoulder"),
        out_dir,
        "fig09_10_memberships",
    )
    paths += F.save(F.fig11_toc(toc, nomoto_opt, K0, T0, dmax), out_dir, "fig11_toc_nomoto")
    pert = {
        "nominal": "$\\tilde b=b_0$, $\\tilde T=T_0$",
        "b_scale=0.7, T_scale=0.7": "0.7 $b_0$, 0.7 $T_0$",
        "b_scale=1.3, T_scale=1.3": "1.3 $b_0$, 1.3 $T_0$",
    }
    runs12 = _pick(results, "mcadrc-perturbed", pert)
    runs12 = {("nominal" if k == pert["nominal"] else k): v for k, v in runs12.items()}
    paths += F.save(F.fig12_mcadrc_perturbed(runs12), out_dir, "fig12_mcadrc_perturbed")
    paths += F.save(
        F.fig_heading_rudder(
            _pick(results, "mcadrc-selftuning", {"volt=1.0": "1 V", "volt=5.0": "5 V"}),
            "Fig. 13  Self-tuning MC-ADRC (3 deg step)",
        ),
        out_dir,
        "fig13_mcadrc_selftuning",
    )
    paths += F.save(
        F.fig_heading_rudder(
            _pick(results, "sptoc-3v", beside),
            "Fig. 14  SPTOC and MC-ADRC (3 V)",
            weights=True,
            rate=True,
        ),
        out_dir,
        "fig14_sptoc_3v",
    )
    paths += F.save(
        F.fig_heading_rudder(
            _pick(results, "sptoc-perturbed"), "Fig. 15  SPTOC with parameter perturbation (3 V)"
        ),
        out_dir,
        "fig15_sptoc_perturbed",
    )
    for v, n in ((1, 16), (5, 17)):
        paths += F.save(
            F.fig_heading_rudder(
                _pick(results, f"sptoc-{v}v", beside),
                f"Fig. {n}  SPTOC and MC-ADRC ({v} V)",
                weights=True,
            ),
            out_dir,
            f"fig{n}_sptoc_{v}v",
        )
    return paths


# --- report.md -------------------------------------------------------------------------------


def _first_sentence(text: str, limit: int = 240) -> str:
    """The note's first sentence (a table cell; the whole note is in docs/derivations.md)."""
    flat = " ".join(text.split())
    cut = flat.find(". ")
    flat = flat if cut < 0 else flat[: cut + 1]
    return flat if len(flat) <= limit else flat[:limit].rsplit(" ", 1)[0] + " ..."


def _f(x, nd=3, unit=""):
    if x is None:
        return "n/a"
    return f"{x:.{nd}f}{unit}"


def _pct(x):
    return "n/a" if x is None else f"{100 * x:+.1f} %"


def table8_markdown(table8: list[dict]) -> str:
    """Table 8 with three rows per controller: the paper, this reproduction, the optimum."""
    lines = ["| adjusting time (s) | 1 V | 3 V | 5 V |", "|---|---|---|---|"]
    for c, name in (("mc-adrc", "MC-ADRC"), ("sptoc", "SPTOC")):
        rows = {r["volt"]: r for r in table8 if r["controller"] == c}
        lines.append(
            f"| {name}, paper | "
            + " | ".join(_f(rows[v]["paper_s"], 2) for v in (1.0, 3.0, 5.0))
            + " |"
        )
        lines.append(
            f"| {name}, reproduced | "
            + " | ".join(
                f"{_f(rows[v]['reproduced_s'], 2)} ({_pct(rows[v]['rel_diff_to_paper'])})"
                for v in (1.0, 3.0, 5.0)
            )
            + " |"
        )
        lines.append(
            f"| {name} / optimum | "
            + " | ".join(_f(rows[v]["ratio_to_optimal"], 3) for v in (1.0, 3.0, 5.0))
            + " |"
        )
    opt = {r["volt"]: r["optimal_s"] for r in table8 if r["controller"] == "sptoc"}
    lines.append(
        "| minimum achievable (optimum) | "
        + " | ".join(_f(opt[v], 2) for v in (1.0, 3.0, 5.0))
        + " |"
    )
    return "\n".join(lines)


def render(data: dict) -> str:
    t8 = data["table8"]
    toc = data["toc_nomoto"]
    p = toc["paper"]
    out = [
        "# Reproduction of Section IV",
        "",
        "Generated by `sptoc reproduce`; every number below was computed in this run "
        "(the paper's numbers are shown beside, never used to tune).",
        "",
    ]
    out += [
        "## Table 8: 2 % adjusting time of a 30 deg step",
        "",
        table8_markdown(t8),
        "",
        "Reproduced: the WL-3 model (3) with the readings of the register below; in brackets the "
        "difference to the paper. Optimum: the minimum achievable 2 % adjusting time on the same "
        "plant "
        "(CasADi/IPOPT, `sptoc optimum --metric adjusting`).",
        "",
    ]
    out += [
        "## Section IV-A: TOC on the Nomoto model",
        "",
        "| quantity | paper | reproduced |",
        "|---|---|---|",
        f"| adjusting time (s) | {p['adjusting_time_s']} | {_f(toc['adjusting_time_s'], 4)} |",
        f"| rudder reversal (s) | {p['first_reversal_s']} | {_f(toc['first_reversal_s'], 4)} |",
        f"| psi_e at reversal (deg) | {p['psi_e_deg']} | {_f(toc['psi_e_at_reversal_deg'], 4)} |",
        f"| r at reversal (deg/s) | {p['r_deg_s']} | {_f(toc['r_at_reversal_deg_s'], 4)} |",
        "",
    ]
    if "optimum" in toc:
        o = toc["optimum"]
        out += [
            f"Optimum of the same case: rest-to-rest {_f(o.get('rest_s'), 4)} s "
            f"(switch at {_f(o.get('switch_s'), 4)} s), minimum 2 % adjusting time "
            f"{_f(o.get('adjusting_s'), 4)} s.",
            "",
        ]
    n = data["nomoto"]
    out += [
        "## Nomoto parameters at the cruising speed",
        "",
        "| model | K (1/s) | T (s) |",
        "|---|---|---|",
        f"| simplified (38), as the controllers use (paper: 0.194, 0.695) | "
        f"{n['K_simplified']:.5f} | {n['T_simplified']:.4f} |",
        f"| sway-yaw linearisation of (3) (T = T1 + T2 - T3) | {n['K_sway_yaw']:.5f} | "
        f"{n['T_sway_yaw']:.4f} |",
        "",
    ]
    out += ["## Tables 3, 6 and 7 as used", "", tables_markdown(data["tables"]), ""]
    out += [
        "## The paper's claims, measured",
        "",
        "| claim | holds | criterion | measured |",
        "|---|---|---|---|",
    ]
    for c in data["claims"]:
        meas = "; ".join(
            f"{k}: {_f(v, 3) if isinstance(v, (int, float)) else v}"
            for k, v in c["measured"].items()
        )
        out.append(
            f"| {c['claim']} | {'yes' if c['holds'] else 'NO'} | {c['criterion']} | {meas} |"
        )
    out += [
        "",
        "## Errata and ambiguities found by the derivations",
        "",
        f"{data['verdict_counts']['confirmed']} equations confirmed, "
        f"{data['verdict_counts']['erratum']} errata, "
        f"{data['verdict_counts']['ambiguous']} ambiguous (details: `docs/derivations.md`).",
        "",
        "| eq. | verdict | what |",
        "|---|---|---|",
    ]
    for e in data["errata"]:
        out.append(
            f"| ({e['equation']}) | {e['verdict']} | {e['title']}: {_first_sentence(e['note'])} |"
        )
    out += [
        "",
        "## Assumptions register",
        "",
        "Every interpretation the paper leaves open, the reading taken, the evidence, and how much "
        "Table 8 moves under each alternative (max |change| over the six cases, measured in "
        "this run).",
        "",
    ]
    for a in data["assumptions"]:
        out += [
            f"### {a['reading']}",
            "",
            f"- Paper: {a['paper']}",
            f"- Reading: **{a['chosen']}**",
        ]
        if a["evidence"]:
            out.append(f"- Evidence: {a['evidence']}")
        for s in a["sensitivity"]:
            cells = ", ".join(
                f"{x['controller']} {x['volt']:g} V {_f(x['adjusting_time_s'], 2)} s"
                for x in s["table8"]
            )
            moved = (
                _f(s["max_abs_change_s"], 2, " s")
                if s["undefined_runs"] == 0
                else f"{s['undefined_runs']} of 6 runs never settle"
            )
            out.append(f"- Alternative `{s['value']}`: Table 8 moves by up to {moved} ({cells})")
        out.append("")
    out += ["## Figures", ""] + [
        f"- [{f}]({f})" for f in data.get("figures", []) if f.endswith(".png")
    ]
    return "\n".join(out).rstrip() + "\n"


def write(data: dict, out_dir: Path) -> None:
    out_dir = Path(out_dir)
    (out_dir / "results.json").write_text(
        json.dumps(data, indent=2, allow_nan=False, default=_json_default) + "\n", encoding="utf-8"
    )
    (out_dir / "report.md").write_text(render(data), encoding="utf-8")


def _json_default(o):
    if hasattr(o, "item"):
        return o.item()
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


# --- the README's front-page block -------------------------------------------------------------

README_BEGIN = "<!-- sptoc reproduce --readme: begin (generated, do not edit) -->"
README_END = "<!-- sptoc reproduce --readme: end -->"


def readme_block(data: dict) -> str:
    """Table 8 beside the paper's and the headline gap to the optimum, for README.md."""
    t8 = data["table8"]
    sp = [r for r in t8 if r["controller"] == "sptoc" and r["ratio_to_optimal"] is not None]
    lines = [README_BEGIN, "", table8_markdown(t8), ""]
    if sp:
        worst = max(sp, key=lambda r: r["ratio_to_optimal"])
        best = min(sp, key=lambda r: r["ratio_to_optimal"])
        lines.append(
            f"**Headline gap.** SPTOC's 2 % adjusting time is {best['ratio_to_optimal']:.3f}x to "
            f"{worst['ratio_to_optimal']:.3f}x the minimum achievable on the same WL-3 model "
            f"({best['volt']:g} V and {worst['volt']:g} V); MC-ADRC's is "
            + ", ".join(
                f"{r['ratio_to_optimal']:.3f}x"
                for r in t8
                if r["controller"] == "mc-adrc" and r["ratio_to_optimal"] is not None
            )
            + " at 1, 3, 5 V."
        )
        lines.append("")
    lines.append(README_END)
    return "\n".join(lines)


def update_readme(path: Path, data: dict) -> None:
    """Replace the generated block of README.md (between the markers) with this run's numbers."""
    text = Path(path).read_text(encoding="utf-8")
    i, j = text.find(README_BEGIN), text.find(README_END)
    if i < 0 or j < i:
        from sptoc.errors import InputError

        raise InputError(
            f"{path}: no generated block (markers {README_BEGIN!r} ... {README_END!r})"
        )
    Path(path).write_text(
        text[:i] + readme_block(data) + text[j + len(README_END) :], encoding="utf-8"
    )
