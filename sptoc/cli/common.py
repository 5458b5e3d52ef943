"""Helpers shared by the subcommands: JSON output, numeric options in their ranges, vehicle and
speed options.

A numeric option is declared with its range of :data:`sptoc.limits.LIMITS`, so that a value out
of range is refused when the options are parsed, naming the option, its unit and its range::

    p.add_argument("--step", type=ranged("step_deg"), metavar="DEG", help="...")
"""

from __future__ import annotations

import argparse
import json
import math

from sptoc.cli import outputs
from sptoc.errors import InputError


def add_json_arg(p):
    outputs.add_argument(p, "--json", "json", "write the result as JSON to FILE")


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


def write_json(obj, out: outputs.Output | None) -> None:
    """Write ``obj`` as JSON to ``out`` (stdout or atomically to its file); NaN or infinity is
    refused."""
    if out is not None:
        outputs.write_text(out, dumps(obj))


def ranged(key: str, integer: bool = False):
    """An argparse type: a number (an integer if ``integer`` or the range is one) checked
    against ``sptoc.limits.LIMITS[key]`` when the options are parsed."""
    from sptoc import limits

    as_int = integer or limits.LIMITS[key].integer

    def parse(text: str):
        try:
            value = int(text) if as_int else float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if as_int else 'a number'}, got {text!r}"
            ) from None
        try:
            return limits.check(key, value)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = key  # argparse names the type in some of its own messages
    return parse


def add_vehicle_arg(p):
    p.add_argument(
        "--vehicle",
        default="wl3",
        metavar="NAME|FILE",
        help="bundled vehicle name or path to a vehicle TOML file (default: wl3)",
    )


def add_speed_args(p, required=False):
    g = p.add_mutually_exclusive_group(required=required)
    g.add_argument(
        "--speed-kn",
        type=ranged("speed_kn"),
        metavar="KN",
        help="surge speed in knots (1 kn = 1852/3600 m/s, on every vehicle)",
    )
    g.add_argument(
        "--speed-m-s", type=ranged("speed_m_s"), metavar="M_S", help="surge speed in m/s"
    )


def speed_m_s(args, vehicle) -> float:
    """The surge speed from --speed-kn / --speed-m-s in m/s (checked when parsed), else the
    vehicle's cruising speed u0."""
    from sptoc.units import knots_to_m_s

    if getattr(args, "speed_m_s", None) is not None:
        return args.speed_m_s
    if getattr(args, "speed_kn", None) is not None:
        return knots_to_m_s(args.speed_kn)
    return vehicle.u0
