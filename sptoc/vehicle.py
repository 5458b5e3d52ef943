"""Vehicle data files: loading and validation.

A vehicle is data (``sptoc/vehicles/*.toml``): Tables 1-3 of the paper with units and sources,
plus the assumptions the tables leave out. :func:`load_vehicle` accepts a bundled name
(``"wl3"``) or a path, converts to SI/radians and validates every entry; any problem is an
:class:`~sptoc.errors.InputError` that names the key.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from sptoc.errors import InputError

#: Every coefficient a vehicle file must give, by table section. These names are the argument
#: names of the generated laws (model (3), Nomoto (5)/(7)/(38)).
REQUIRED = {
    "main": ("L", "m", "Iz"),
    "hydrodynamics": (
        "X_udot",
        "X_uu",
        "X_vr",
        "X_rr",
        "Y_vdot",
        "Y_rdot",
        "Y_vv",
        "Y_rr",
        "Y_r",
        "Y_v",
        "N_rdot",
        "N_vdot",
        "N_vv",
        "N_rr",
        "N_r",
        "N_v",
        "N_vr",
    ),
    "rudder": ("X_delta", "Y_delta", "N_delta", "delta_max"),
    "environment": ("rho",),
    "speed": ("u0",),
}
OPTIONAL = {"main": ("D",)}
POSITIVE = ("L", "m", "Iz", "delta_max", "rho", "u0", "D")
#: The units a dimensional entry may be given in (factor to SI); a missing unit means SI. All
#: other entries are dimensionless (the primed coefficients) and take no unit.
UNITS = {
    "L": {"m": 1.0},
    "D": {"m": 1.0},
    "m": {"kg": 1.0},
    "Iz": {"kg m^2": 1.0},
    "rho": {"kg/m^3": 1.0},
    "u0": {"m/s": 1.0},
    "delta_max": {"rad": 1.0, "deg": math.pi / 180.0},
}
SECTIONS = ("vehicle", *REQUIRED, "propeller")


@dataclass(frozen=True)
class SpeedTable:
    """Propeller as steady straight-running surge speed versus input voltage.

    ``speed(V)`` interpolates the table piecewise-linearly; the thrust that holds that speed is
    the straight-running drag of (3), so the surge equation settles exactly at the table speed.
    """

    volts: tuple[float, ...]
    speed_m_s: tuple[float, ...]
    evidence: str = ""

    def check(self, volt: float) -> None:
        lo, hi = self.volts[0], self.volts[-1]
        if not (math.isfinite(volt) and lo <= volt <= hi):
            raise InputError(
                f"propeller voltage {volt!r} V is outside the propeller table's range "
                f"[{lo:g}, {hi:g}] V; choose a voltage in that range or extend [propeller] volts"
            )

    def speed(self, volt: float) -> float:
        """Steady surge speed (m/s) at input voltage ``volt`` (V)."""
        self.check(volt)
        import numpy as np

        return float(np.interp(volt, self.volts, self.speed_m_s))


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's coefficients in SI units and radians.

    ``coeffs`` maps the names in :data:`REQUIRED` (without ``delta_max`` and ``u0``) to floats
    and is passed as keyword arguments to the generated laws.
    """

    name: str
    coeffs: dict[str, float]
    delta_max: float
    u0: float
    propeller: SpeedTable
    sources: dict[str, str] = field(default_factory=dict)
    path: str = ""

    def __getattr__(self, key):
        try:
            return self.__dict__["coeffs"][key]
        except KeyError:
            raise AttributeError(key) from None


def _entry_value(section: str, key: str, raw) -> tuple[float, str]:
    where = f"[{section}] {key}"
    if isinstance(raw, dict):
        if "value" not in raw:
            raise InputError(f"vehicle file: {where} has no 'value'")
        value, unit = raw["value"], raw.get("unit", "")
        note = raw.get("source") or raw.get("assumption") or ""
    else:
        value, unit, note = raw, "", ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"vehicle file: {where} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"vehicle file: {where} is not finite ({value!r})")
    allowed = UNITS.get(key, {})
    if unit and unit not in allowed:
        known = ", ".join(repr(u) for u in allowed) if allowed else "none (it is dimensionless)"
        raise InputError(f"vehicle file: {where} has unit {unit!r}; allowed: {known}")
    value *= allowed.get(unit, 1.0)
    if key in POSITIVE and value <= 0.0:
        raise InputError(f"vehicle file: {where} must be positive, got {value!r}")
    return value, note


def _parse_propeller(raw) -> SpeedTable:
    if not isinstance(raw, dict):
        raise InputError("vehicle file: missing [propeller] section")
    if raw.get("model") != "speed-table":
        raise InputError(
            f"vehicle file: [propeller] model {raw.get('model')!r} is unknown; "
            "the supported model is 'speed-table'"
        )
    volts, speeds = raw.get("volts"), raw.get("speed_m_s")
    if not (
        isinstance(volts, list)
        and isinstance(speeds, list)
        and len(volts) == len(speeds)
        and len(volts) >= 1
    ):
        raise InputError(
            "vehicle file: [propeller] needs lists 'volts' and 'speed_m_s' of equal length"
        )
    for name, seq in (("volts", volts), ("speed_m_s", speeds)):
        for x in seq:
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise InputError(
                    f"vehicle file: [propeller] {name} has a non-finite or non-number entry {x!r}"
                )
    if any(b <= a for a, b in zip(volts, volts[1:], strict=False)):
        raise InputError("vehicle file: [propeller] volts must be strictly increasing")
    if any(s <= 0 for s in speeds):
        raise InputError(
            "vehicle file: [propeller] speed_m_s must be positive (Nomoto T is infinite at u = 0)"
        )
    return SpeedTable(
        tuple(map(float, volts)), tuple(map(float, speeds)), str(raw.get("evidence", ""))
    )


def parse_vehicle(data: dict, name: str = "", path: str = "") -> Vehicle:
    """Validate a parsed vehicle TOML document and convert it to a :class:`Vehicle`."""
    coeffs: dict[str, float] = {}
    sources: dict[str, str] = {}
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise InputError(
            f"vehicle file: unknown section [{unknown[0]}]; known: {', '.join(SECTIONS)}"
        )
    for section, keys in REQUIRED.items():
        table = data.get(section)
        if not isinstance(table, dict):
            raise InputError(f"vehicle file: missing section [{section}] (needs {', '.join(keys)})")
        allowed = set(keys) | set(OPTIONAL.get(section, ()))
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise InputError(
                f"vehicle file: unknown key [{section}] {unknown[0]}; "
                f"known: {', '.join(sorted(allowed))}"
            )
        for key in keys:
            if key not in table:
                raise InputError(f"vehicle file: missing coefficient [{section}] {key}")
        for key, raw in table.items():
            coeffs[key], sources[key] = _entry_value(section, key, raw)
    delta_max = coeffs.pop("delta_max")
    u0 = coeffs.pop("u0")
    coeffs.pop("D", None)
    meta = data.get("vehicle", {})
    if not isinstance(meta, dict):
        raise InputError('vehicle file: [vehicle] must be a table (with name = "...")')
    vname = str(meta.get("name", name or "vehicle"))
    propeller = _parse_propeller(data.get("propeller"))
    return Vehicle(vname, coeffs, delta_max, u0, propeller, sources, path)


def bundled_vehicles() -> list[str]:
    files = resources.files("sptoc.vehicles").iterdir()
    return sorted(p.name[:-5] for p in files if p.name.endswith(".toml"))


def load_vehicle(name_or_path: str | Path = "wl3") -> Vehicle:
    """Load a bundled vehicle by name (``"wl3"``) or a vehicle TOML file by path."""
    text_name = str(name_or_path)
    if text_name in bundled_vehicles():
        res = resources.files("sptoc.vehicles") / f"{text_name}.toml"
        text, path = res.read_text(encoding="utf-8"), f"sptoc/vehicles/{text_name}.toml"
    else:
        p = Path(text_name)
        if not p.is_file():
            raise InputError(
                f"unknown vehicle {text_name!r}: not a bundled vehicle "
                f"({', '.join(bundled_vehicles())}) and no such file"
            )
        try:
            text, path = p.read_text(encoding="utf-8"), str(p)
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"vehicle file {p}: cannot be read ({exc})") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"vehicle file {path}: not valid TOML ({exc})") from None
    return parse_vehicle(data, text_name, path)
