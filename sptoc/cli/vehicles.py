"""The bundled vehicle library, each vehicle with its conventions, its Nomoto parameters at u0 and
the source of every coefficient. A vehicle's name here is what --vehicle takes.

JSON (--json FILE): {"vehicles": [...]}, one object per vehicle: key (the --vehicle name), name,
file, source, conventions (coefficients, rudder), L_m, m_kg, Iz_kg_m2, xG_m, rho_kg_m3, u0_m_s,
delta_max_deg, speed_range_m_s, nomoto (the `sptoc nomoto` keys at u0, with poles and
straight_line_stable), warnings, coefficients: name -> {value (as the laws take it: primed,
hydrodynamic only, starboard-turning rudder, CG offset folded in), given, unit, source}, and servo
(the vehicle's own rudder: rudder_rate_max_deg_s, servo_lag_s, null and 0 when the file gives
none, and the sources of those it gives)."""

from __future__ import annotations

import sys

from sptoc.cli.common import add_json_arg, write_json

PHYSICAL = ("L", "D", "m", "Iz", "xG", "rho", "u0", "delta_max", "cruise_volt")
#: the rudder servo's entries (sptoc.vehicle.SERVO): listed under "servo", not "coefficients"
SERVO = ("rate_max", "servo_lag")


def add_arguments(p):
    add_json_arg(p)


def describe(key: str) -> dict:
    """One library vehicle as a JSON-ready dict (see the module doc)."""
    from sptoc.nomoto import check_vehicle, nomoto_params
    from sptoc.units import deg
    from sptoc.vehicle import load_vehicle

    v = load_vehicle(key)
    check = check_vehicle(v)
    nomoto = nomoto_params(v, v.u0)
    c = v.coeffs
    return {
        "key": key,
        "name": v.name,
        "file": v.path,
        "source": v.description,
        "conventions": {"coefficients": v.conventions.coefficients, "rudder": v.conventions.rudder},
        "L_m": c["L"],
        "m_kg": c["m"],
        "Iz_kg_m2": c["Iz"],
        "xG_m": v.xG,
        "rho_kg_m3": c["rho"],
        "u0_m_s": v.u0,
        "delta_max_deg": deg(v.delta_max),
        "speed_range_m_s": list(v.propeller.speed_range),
        "nomoto": {
            **nomoto,
            "poles": None if check.poles is None else list(check.poles),
            "straight_line_stable": check.straight_line_stable,
        },
        "warnings": list(check.warnings),
        "coefficients": {
            k: {
                "value": c[k],
                "given": e.value,
                "unit": e.unit,
                "source": e.source,
            }
            for k, e in v.entries.items()
            if k not in PHYSICAL and k not in SERVO
        },
        "servo": {
            "rudder_rate_max_deg_s": v.rudder_rate_max_deg_s,
            "servo_lag_s": v.servo_lag_s,
            "sources": {k: v.entries[k].source for k in SERVO if k in v.entries},
        },
    }


def table(rows: list[dict]) -> str:
    head = (
        f"{'vehicle':<11}{'name':<11}{'L (m)':>8}{'u0 (m/s)':>10}{'dmax':>6}{'K0':>8}{'T0':>8}"
        f"{'K':>8}{'T1':>9}{'T2':>8}{'T3':>8}  stable  conventions"
    )
    lines = [head]
    for r in rows:
        n = r["nomoto"]
        stable = {True: "yes", False: "NO", None: "n/a"}[n["straight_line_stable"]]
        lines.append(
            f"{r['key']:<11}{r['name']:<11}{r['L_m']:>8.2f}{r['u0_m_s']:>10.4g}"
            f"{r['delta_max_deg']:>6.0f}{n['K_simplified']:>8.4f}{n['T_simplified']:>8.3f}"
            f"{n['K_sway_yaw']:>8.4f}{n['T1']:>9.3f}{n['T2']:>8.3f}{n['T3']:>8.3f}  {stable:<6}  "
            f"{r['conventions']['coefficients']}, {r['conventions']['rudder']}"
        )
    lines.append(
        "K0, T0: yaw-only (38), what the controllers use; K, T1, T2, T3: the sway-yaw "
        "linearisation of (3) (K in 1/s, times in s, at u0; rudder limit dmax in deg)."
    )
    return "\n".join(lines) + "\n"


def run(args) -> int:
    from sptoc.vehicle import bundled_vehicles

    rows = [describe(key) for key in bundled_vehicles()]
    for r in rows:
        for w in r["warnings"]:
            print(f"sptoc vehicles: warning: {w}", file=sys.stderr)
    write_json({"vehicles": rows}, args.json)
    if args.json is None or not args.json.stdout:
        sys.stdout.write(table(rows))
    return 0
