"""Helpers shared by the subcommands: JSON output, vehicle and speed options."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from sptoc.errors import InputError


def add_json_arg(p):
    p.add_argument(
        "--json", metavar="FILE", help="write the result as JSON to FILE ('-' for stdout)"
    )


def _finite(obj, where="result"):
    if isinstance(obj, float) and not math.isfinite(obj):
        raise InputError(f"internal: {where} is not finite ({obj}); refusing to write it")
    if isinstance(obj, dict):
        for k, v in obj.items():
            _finite(v, f"{where}.{k}")
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            _finite(v, f"{where}[{i}]")


def dumps(obj) -> str:
    _finite(obj)
    return json.dumps(obj, indent=2, allow_nan=False) + "\n"


def write_json(obj, dest: str | None) -> None:
    """Write ``obj`` as JSON to ``dest`` ('-' = stdout); NaN or infinity is refused."""
    if not dest:
        return
    text = dumps(obj)
    if dest == "-":
        sys.stdout.write(text)
    else:
        Path(dest).parent.mkdir(parents=True, exist_ok=True)
        Path(dest).write_text(text, encoding="utf-8")


def add_vehicle_arg(p):
    p.add_argument(
        "--vehicle",
        default="wl3",
        metavar="NAME|FILE",
        help="bundled vehicle name or path to a vehicle TOML file (default: wl3)",
    )


def add_speed_args(p, required=False):
    g = p.add_mutually_exclusive_group(required=required)
    g.add_argument("--speed-kn", type=float, metavar="KN", help="surge speed in the paper's knots")
    g.add_argument("--speed-m-s", type=float, metavar="M_S", help="surge speed in m/s")


def speed_m_s(args, vehicle) -> float:
    """The surge speed from --speed-kn / --speed-m-s, in m/s (the paper's knot: u0/2, wl3.toml)."""
    from sptoc.units import knots_to_m_s

    if getattr(args, "speed_m_s", None) is not None:
        u = args.speed_m_s
        where = "--speed-m-s"
    elif getattr(args, "speed_kn", None) is not None:
        u = knots_to_m_s(args.speed_kn, vehicle)
        where = "--speed-kn"
    else:
        return vehicle.u0
    if not math.isfinite(u) or u <= 0:
        raise InputError(
            f"{where} must be a positive speed (the Nomoto time constant T is infinite at u <= 0)"
        )
    return u
