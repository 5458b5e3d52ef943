"""Nomoto K and T of a vehicle at a surge speed: from the yaw-only form (38) (corrected), which
the paper's controllers use, and from the linearisation of the sway-yaw part of model (3),
r/delta = K (1 + T3 s)/((1 + T1 s)(1 + T2 s)) with T = T1 + T2 - T3.
The speed defaults to the vehicle's cruising speed u0 (on WL-3 the paper's "2 kn", 1.04 m/s);
--speed-kn is in real knots (1852/3600 m/s) on every vehicle.

JSON keys: vehicle, u_m_s, K_simplified, T_simplified, K_sway_yaw, T_sway_yaw, T1, T2, T3
(K in 1/s, times in s), poles (the sway-yaw linearisation's -1/T1, -1/T2 in 1/s; null when
complex) and straight_line_stable (both poles < 0). An unstable pole is warned about on stderr; a
rudder that turns the vehicle the wrong way, or a speed outside the vehicle's propeller table, is
refused (exit 2) with the fix."""

from __future__ import annotations

from sptoc.cli.common import add_json_arg, add_speed_args, add_vehicle_arg, speed_m_s, write_json


def add_arguments(p):
    add_vehicle_arg(p)
    add_speed_args(p)
    add_json_arg(p)


def table(vehicle, params: dict) -> str:
    """The human-readable table (SI units; the speed also in knots)."""
    from sptoc.units import m_s_to_knots

    p = params
    rows = [
        f"Nomoto parameters of {vehicle.name} at u = {p['u_m_s']:.4f} m/s "
        f"({m_s_to_knots(p['u_m_s']):.3f} kn)",
        f"{'model':<24}{'K (1/s)':>10}{'T (s)':>10}{'T1 (s)':>10}{'T2 (s)':>10}{'T3 (s)':>10}"
        f"{'K/T (1/s^2)':>13}",
        f"{'yaw only (38)':<24}{p['K_simplified']:>10.4f}{p['T_simplified']:>10.4f}"
        f"{'':>30}{p['K_simplified'] / p['T_simplified']:>13.4f}",
        f"{'sway-yaw (3) linearised':<24}{p['K_sway_yaw']:>10.4f}{p['T_sway_yaw']:>10.4f}"
        f"{p['T1']:>10.4f}{p['T2']:>10.4f}{p['T3']:>10.4f}"
        f"{p['K_sway_yaw'] / p['T_sway_yaw']:>13.4f}",
    ]
    return "\n".join(rows) + "\n"


def run(args) -> int:
    import sys

    from sptoc.nomoto import check_vehicle, nomoto_params
    from sptoc.vehicle import load_vehicle

    vehicle = load_vehicle(args.vehicle)
    u = speed_m_s(args, vehicle)
    check = check_vehicle(vehicle, u)
    params = nomoto_params(vehicle, u)
    for warning in check.warnings:
        print(f"sptoc nomoto: warning: {warning}", file=sys.stderr)
    stability = {
        "poles": None if check.poles is None else list(check.poles),
        "straight_line_stable": check.straight_line_stable,
    }
    write_json({"vehicle": vehicle.name, **params, **stability}, args.json)
    if args.json is None or not args.json.stdout:
        sys.stdout.write(table(vehicle, params))
    return 0
