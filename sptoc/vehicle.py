"""Vehicle data files (schema 2): loading, conventions, units and validation.

A vehicle is data (``sptoc/vehicles/*.toml``): the coefficients of model (3) with a unit and a
source each, the conventions they are stated in, and the assumptions the source leaves out.
:func:`load_vehicle` accepts a bundled name (``"wl3"``, ``"mariner"``, ``"remus100"``) or a path
and converts everything, in this one place, to what the generated laws take:

- **units**: physical quantities to SI (``deg`` to rad); coefficients stated dimensionally (in
  the SI unit of their term in (3), e.g. ``Y_r`` in kg for the force ``Y_r u r``) to the prime
  system of (3), dividing by ``(rho/2)^a L^(b + 3a)`` for a unit ``kg^a m^b`` (forces on
  ``rho/2 L^2 u^2``, moments on ``rho/2 L^3 u^2``); ``m``, ``Iz`` and ``xG`` may be given primed
  (``m' = m / (rho/2 L^3)``, ``I'z = Iz / (rho/2 L^5)``, ``x'G = xG / L``) and are converted back;
- **coefficient convention** (``[conventions] coefficients``): ``"hydrodynamic"`` (the
  hydrodynamic forces only, as (3) and Prestero write them) or ``"rigid-body-included"`` (MSS's
  convention: the rigid-body Coriolis terms of (3) are inside ``X_vr``, ``X_rr``, ``Y_r``,
  ``N_r``, e.g. MSS's ``Y_r`` holds ``-m'``); :data:`RIGID_BODY` takes them out;
- **rudder sign** (``[conventions] rudder``): the model's rudder turns the vehicle to starboard
  (``r > 0``, heading increasing) for ``delta > 0``; a file whose positive rudder turns to port
  (``"positive-turns-port"``: MSS's Mariner, Prestero's REMUS) has its odd rudder terms negated;
- **the rudder servo** (optional, ``[rudder]`` ``rate_max`` in deg/s, ``servo_lag`` in s,
  :data:`SERVO`): the vehicle's own rudder, kept in the scenario's units
  (:attr:`Vehicle.rudder_rate_max_deg_s`, :attr:`Vehicle.servo_lag_s`) and checked against
  their ranges in :mod:`sptoc.limits`; a file without them has the paper's ideal rudder;
- **CG offset** ``xG`` (the centre of gravity ahead of the origin of {B}, about which ``Iz`` is
  taken): (3) with ``xG`` is (3) at ``xG = 0`` with the four coefficients of :data:`CG_FOLD`
  shifted by ``m' x'G``; ``coeffs`` holds the shifted (model) values, so the laws of (3) and the
  Nomoto forms apply unchanged, and ``xG = 0`` changes no number.

The tables :data:`DIMENSIONAL_UNIT`, :data:`RIGID_BODY` and :data:`CG_FOLD` are read off (3)
with ``xG`` by ``sptoc.derivations.wl3_model``, which checks them at every ``sptoc derive``.
Every number has a physical range (:data:`sptoc.limits.VEHICLE_FIELDS`: length, mass, inertia,
CG offset, density, rudder limit, speeds, voltages; every coefficient of (3) in the prime
system), checked before any power of L is taken. Any problem is an
:class:`~sptoc.errors.InputError` that names the key and the fix.
"""

from __future__ import annotations

import functools
import math
import re
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from sptoc import limits
from sptoc.errors import InputError

#: The schema version this loader reads; a file without ``[vehicle] schema = 2`` is refused
#: with the list of what to add (:data:`MIGRATION`).
SCHEMA = 2

#: Higher-order terms a file may give (the Mariner's cubic sway-yaw terms, after MSS); a file that
#: does not state one has it zero. (3) multiplies them by v^3/u and L v^2 r/u (the prime system's
#: v'^3 and v'^2 r' with u for the speed), see the derivation.
HIGHER_ORDER = ("Y_vvv", "Y_vvr", "N_vvv", "N_vvr")

#: The coefficients of (3), in the order (3) and the generated laws take them (their argument
#: names: model (3), Nomoto (5)/(7)/(38)); derivations/wl3_model.py makes its symbols from it.
COEFFICIENT_NAMES = (
    "X_udot",
    "X_uu",
    "X_vr",
    "X_rr",
    "X_delta",
    "Y_vdot",
    "Y_rdot",
    "Y_vv",
    "Y_rr",
    "Y_r",
    "Y_v",
    "Y_delta",
    "N_rdot",
    "N_vdot",
    "N_vv",
    "N_rr",
    "N_r",
    "N_v",
    "N_vr",
    "N_delta",
    *HIGHER_ORDER,
)

#: The rudder terms of (3) odd in delta (as (3) prints them): negated for a port-turning rudder.
RUDDER_ODD = ("X_delta", "Y_delta", "N_delta")

#: The coefficients by section of a vehicle file: the rudder's, and the rest.
COEFFICIENTS = {
    "hydrodynamics": tuple(n for n in COEFFICIENT_NAMES if n not in RUDDER_ODD),
    "rudder": RUDDER_ODD,
}

#: SI unit of each coefficient's dimensional form: the coefficient times the rho/2 L^k that
#: multiplies it in (3) (e.g. Y_r u r with rho/2 L^3 Y'_r: kg). Angles are in radians, so a
#: ``/rad`` in a unit is accepted and ignored.
DIMENSIONAL_UNIT = {
    "X_udot": "kg",
    "X_uu": "kg/m",
    "X_vr": "kg",
    "X_rr": "kg m",
    "X_delta": "kg/m",
    "Y_vdot": "kg",
    "Y_rdot": "kg m",
    "Y_vv": "kg/m",
    "Y_rr": "kg m",
    "Y_r": "kg",
    "Y_v": "kg/m",
    "Y_delta": "kg/m",
    "N_rdot": "kg m^2",
    "N_vdot": "kg m",
    "N_vv": "kg",
    "N_rr": "kg m^2",
    "N_r": "kg m",
    "N_v": "kg",
    "N_vr": "kg m",
    "N_delta": "kg",
    "Y_vvv": "kg/m",
    "Y_vvr": "kg",
    "N_vvv": "kg",
    "N_vvr": "kg m",
}

#: ``"rigid-body-included"`` coefficients hold the rigid-body terms of (3) moved to the
#: right-hand side: coefficient = hydrodynamic + sign m' x'G^p, as (sign, p).
RIGID_BODY = {"X_vr": (1.0, 0), "X_rr": (1.0, 1), "Y_r": (-1.0, 0), "N_r": (-1.0, 1)}

#: (3) with the CG offset equals (3) at xG = 0 with these coefficients + sign m' x'G, (sign, p).
CG_FOLD = {"X_rr": (1.0, 1), "Y_rdot": (-1.0, 1), "N_vdot": (-1.0, 1), "N_r": (-1.0, 1)}

#: Physical entries: section -> key -> {unit: factor to SI}. "primed" marks the entries that may
#: be given in the prime system instead (converted with their SI unit's powers of rho/2 and L).
PHYSICAL = {
    "main": {
        "L": {"m": 1.0},
        "D": {"m": 1.0},
        "m": {"kg": 1.0, "primed": None},
        "Iz": {"kg m^2": 1.0, "primed": None},
        "xG": {"m": 1.0, "primed": None},
    },
    "rudder": {"delta_max": {"rad": 1.0, "deg": math.pi / 180.0}},
    "environment": {"rho": {"kg/m^3": 1.0}},
    "speed": {"u0": {"m/s": 1.0}, "cruise_volt": {"V": 1.0}},
}
#: The rudder servo's optional entries of ``[rudder]``: key -> (the one unit accepted, its range
#: in :data:`sptoc.limits.VEHICLE_FIELDS`). Kept in that unit: the scenario's
#: ``rudder_rate_max_deg_s`` and ``servo_lag_s`` take them as they are (no degree round trip).
SERVO = {"rate_max": "deg/s", "servo_lag": "s"}
#: The SI unit a primed physical entry converts back to.
PRIMED_SI = {"m": "kg", "Iz": "kg m^2", "xG": "m"}
OPTIONAL = {"D", "cruise_volt", *HIGHER_ORDER, *SERVO}
POSITIVE = ("L", "m", "Iz", "delta_max", "rho", "u0", "D", "cruise_volt")
CONVENTIONS = {
    "coefficients": ("hydrodynamic", "rigid-body-included"),
    "rudder": ("positive-turns-starboard", "positive-turns-port"),
}
SECTIONS = ("vehicle", "conventions", "main", *COEFFICIENTS, "environment", "speed", "propeller")
PROPELLER_MODELS = ("speed-table", "speed-range")

MIGRATION = (
    "to migrate a schema-1 file, add: [vehicle] schema = 2; a [conventions] section with "
    'coefficients = "hydrodynamic" (or "rigid-body-included", the MSS convention) and '
    'rudder = "positive-turns-starboard" (or "positive-turns-port"); [main] xG = { value = 0.0, '
    'unit = "m" }; and a unit on every entry (unit = "primed" for the dimensionless '
    'coefficients of (3)). README, "Your own vehicle", has the schema'
)


# --- units ------------------------------------------------------------------------------------

_BASE = {"kg": (1, 0, 0), "m": (0, 1, 0), "s": (0, 0, 1), "N": (1, 1, -2), "rad": (0, 0, 0)}
_TOKEN = re.compile(r"^([A-Za-z]+)(?:\^(-?\d+))?$")


def dimension(unit: str) -> tuple[int, int, int] | None:
    """(mass, length, time) exponents of an SI unit such as ``"kg m^2"``, ``"kg/(m rad)"``;
    None if it does not parse. ``rad`` is dimensionless."""
    num, _, den = unit.replace("*", " ").partition("/")
    den = den.strip()
    if den.startswith("(") and den.endswith(")"):
        den = den[1:-1]
    out = [0, 0, 0]
    for part, sign in ((num, 1), (den, -1)):
        for tok in part.split():
            match = _TOKEN.match(tok)
            if not match or match.group(1) not in _BASE:
                return None
            power = sign * int(match.group(2) or 1)
            for i, e in enumerate(_BASE[match.group(1)]):
                out[i] += power * e
    return (out[0], out[1], out[2])


def prime_scale(unit: str, L: float, rho: float) -> float:
    """The prime system's unit of a quantity in SI unit ``kg^a m^b``: (rho/2)^a L^(b + 3a)."""
    a, b, _ = dimension(unit)
    return (rho / 2.0) ** a * L ** (b + 3 * a)


# --- records ----------------------------------------------------------------------------------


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

    @property
    def speed_range(self) -> tuple[float, float]:
        return (self.speed_m_s[0], self.speed_m_s[-1])


@dataclass(frozen=True)
class SpeedRange:
    """Propulsion given only as the range of steady surge speeds it holds (no voltage table):
    the speed is chosen directly (``--speed-m-s``); the thrust is the straight-running drag."""

    speed_m_s: tuple[float, float]
    evidence: str = ""
    volts: tuple[float, ...] = ()

    def speed(self, volt: float) -> float:
        lo, hi = self.speed_range
        raise InputError(
            f"this vehicle's propulsion is a speed range [{lo:g}, {hi:g}] m/s, not a voltage "
            f"table, so a voltage ({volt!r} V) does not apply; give the speed instead "
            "(--speed-m-s, or the scenario's speed_m_s)"
        )

    @property
    def speed_range(self) -> tuple[float, float]:
        return (self.speed_m_s[0], self.speed_m_s[-1])


@dataclass(frozen=True)
class Conventions:
    """How the file states its coefficients (see the module doc)."""

    coefficients: str = "hydrodynamic"
    rudder: str = "positive-turns-starboard"


class Coefficients(dict):
    """The coefficients by name; a higher-order term (:data:`HIGHER_ORDER`) the file does not
    state reads as 0.0 (and is not listed: iteration shows what the file gives)."""

    def __missing__(self, key):
        if key in HIGHER_ORDER:
            return 0.0
        raise KeyError(key)


@dataclass(frozen=True)
class Entry:
    """One entry as the file states it: value, unit and source."""

    value: float
    unit: str
    source: str = ""


@dataclass(frozen=True)
class Vehicle:
    """A vehicle's coefficients in SI units and radians, in the form the laws take.

    ``coeffs`` maps the model's names (L, m, Iz, rho and the primed coefficients of (3)) to
    floats and is passed as keyword arguments to the generated laws: primed, hydrodynamic only,
    with the model's rudder sign and the CG offset folded in (:data:`CG_FOLD`). ``entries`` keeps
    what the file states (value, unit, source) for every key.
    """

    name: str
    coeffs: dict[str, float]
    delta_max: float
    u0: float
    propeller: SpeedTable | SpeedRange
    sources: dict[str, str] = field(default_factory=dict)
    path: str = ""
    xG: float = 0.0
    conventions: Conventions = Conventions()
    entries: dict[str, Entry] = field(default_factory=dict)
    description: str = ""
    #: the vehicle's rudder rate limit (deg/s, ``[rudder] rate_max``); None: none given
    rudder_rate_max_deg_s: float | None = None
    #: the vehicle's rudder servo lag T_s (s, ``[rudder] servo_lag``); 0: none given
    servo_lag_s: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "coeffs", Coefficients(self.coeffs))

    def __getattr__(self, key):
        try:
            return self.__dict__["coeffs"][key]
        except KeyError:
            raise AttributeError(key) from None

    def check_speed(self, u: float, where: str = "surge speed") -> float:
        """``u`` (m/s) if the propulsion can hold it (within the propeller's speeds), else
        InputError naming the range."""
        lo, hi = self.propeller.speed_range
        if not (math.isfinite(u) and lo <= u <= hi):
            raise InputError(
                f"{where} {u!r} m/s is outside the speeds vehicle {self.name!r} is given for "
                f"([propeller] speed_m_s: {lo:g} to {hi:g} m/s); choose a speed in that range "
                "or extend the vehicle file's propeller table"
            )
        return float(u)


# --- parsing ----------------------------------------------------------------------------------


def _number(where: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"vehicle file: {where} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"vehicle file: {where} is not finite ({value!r})")
    return value


def _entry(section: str, key: str, raw, units: list[str]) -> Entry:
    """The entry's value, unit and source; the unit must be stated and one of ``units``."""
    where = f"[{section}] {key}"
    if not isinstance(raw, dict):
        raise InputError(
            f"vehicle file: {where} must be a table with a value and its unit, e.g. "
            f'{key} = {{ value = {raw!r}, unit = "{units[0]}" }}'
        )
    if "value" not in raw:
        raise InputError(f"vehicle file: {where} has no 'value'")
    value = _number(where, raw["value"])
    unit = raw.get("unit")
    if unit is None:
        raise InputError(
            f"vehicle file: {where} has no unit; state it: unit = "
            + " or ".join(f'"{u}"' for u in units)
        )
    if not isinstance(unit, str):
        raise InputError(f"vehicle file: {where} unit must be a string, got {unit!r}")
    unknown = sorted(set(raw) - {"value", "unit", "source", "assumption"})
    if unknown:
        raise InputError(
            f"vehicle file: {where} has an unknown field {unknown[0]!r}; "
            "an entry has value, unit and source (or assumption)"
        )
    note = raw.get("source") or raw.get("assumption") or ""
    return Entry(value, unit, str(note))


def _in_range(section: str, key: str, value: float, limit: str = "") -> float:
    """``value`` if it lies in the range of ``key`` (:data:`sptoc.limits.VEHICLE_FIELDS`, or
    the range ``limit``), else InputError naming the file's section and key."""
    limits.check(limit or limits.VEHICLE_FIELDS[key], value, f"vehicle file: [{section}] {key}")
    return value


def _coefficient(section: str, key: str, entry: Entry, L: float, rho: float) -> float:
    """A coefficient in the prime system of (3), from its primed or dimensional form, in its
    range (``coefficient_primed``)."""
    if entry.unit == "primed":
        return _in_range(section, key, entry.value, "coefficient_primed")
    want = DIMENSIONAL_UNIT[key]
    if dimension(entry.unit) is None or dimension(entry.unit) != dimension(want):
        raise InputError(
            f"vehicle file: [{section}] {key} has unit {entry.unit!r}; give it primed "
            f'(unit = "primed") or in the SI unit of its term in (3), "{want}" '
            "(per rad allowed); a derivative taken at a speed (e.g. in kg/s) must be divided "
            "by that speed first"
        )
    return _in_range(section, key, entry.value / prime_scale(want, L, rho), "coefficient_primed")


def _physical(section: str, key: str, entry: Entry) -> float:
    allowed = PHYSICAL[section][key]
    if entry.unit not in allowed:
        known = ", ".join(repr(u) for u in allowed)
        raise InputError(
            f"vehicle file: [{section}] {key} has unit {entry.unit!r}; allowed: {known}"
        )
    factor = allowed[entry.unit]
    value = entry.value if factor is None else entry.value * factor
    if key in POSITIVE and value <= 0.0:
        raise InputError(f"vehicle file: [{section}] {key} must be positive, got {value!r}")
    return value


def _conventions(raw) -> Conventions:
    if raw is None:
        raise InputError(
            "vehicle file: missing section [conventions] (coefficients = ..., rudder = ...); "
            + MIGRATION
        )
    if not isinstance(raw, dict):
        raise InputError("vehicle file: [conventions] must be a table")
    unknown = sorted(set(raw) - set(CONVENTIONS))
    if unknown:
        raise InputError(
            f"vehicle file: unknown key [conventions] {unknown[0]}; known: {', '.join(CONVENTIONS)}"
        )
    out = {}
    for key, choices in CONVENTIONS.items():
        value = raw.get(key)
        if value not in choices:
            raise InputError(
                f"vehicle file: [conventions] {key} = {value!r}; choose one of: "
                + ", ".join(f'"{c}"' for c in choices)
            )
        out[key] = value
    return Conventions(**out)


def _float_list(name: str, seq) -> tuple[float, ...]:
    if not isinstance(seq, list) or not seq:
        raise InputError(f"vehicle file: [propeller] needs a non-empty list '{name}'")
    for x in seq:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise InputError(
                f"vehicle file: [propeller] {name} has a non-finite or non-number entry {x!r}"
            )
    return tuple(map(float, seq))


def _increasing(name: str, seq: tuple[float, ...], strict: bool = True) -> None:
    bad = [(a, b) for a, b in zip(seq, seq[1:], strict=False) if (b <= a if strict else b < a)]
    if bad:
        raise InputError(
            f"vehicle file: [propeller] {name} must be {'strictly ' if strict else ''}"
            f"increasing ({bad[0][0]!r} then {bad[0][1]!r})"
        )


def _parse_propeller(raw) -> SpeedTable | SpeedRange:
    if not isinstance(raw, dict):
        raise InputError("vehicle file: missing [propeller] section")
    model = raw.get("model")
    if model not in PROPELLER_MODELS:
        raise InputError(
            f"vehicle file: [propeller] model {model!r} is unknown; the supported models are "
            + ", ".join(f"'{m}'" for m in PROPELLER_MODELS)
        )
    speeds = _float_list("speed_m_s", raw.get("speed_m_s"))
    if any(s <= 0 for s in speeds):
        raise InputError(
            "vehicle file: [propeller] speed_m_s must be positive (Nomoto T is infinite at u = 0)"
        )
    for x in speeds:
        _in_range("propeller", "speed_m_s", x)
    evidence = str(raw.get("evidence", ""))
    if model == "speed-range":
        if len(speeds) != 2:
            raise InputError(
                "vehicle file: [propeller] speed_m_s of a 'speed-range' is [lowest, highest]"
            )
        _increasing("speed_m_s", speeds, strict=False)
        return SpeedRange((speeds[0], speeds[1]), evidence)
    volts = tuple(
        _in_range("propeller", "volts", x) for x in _float_list("volts", raw.get("volts"))
    )
    if len(volts) != len(speeds):
        raise InputError(
            "vehicle file: [propeller] needs lists 'volts' and 'speed_m_s' of equal length"
        )
    _increasing("volts", volts)
    _increasing("speed_m_s", speeds)
    return SpeedTable(volts, speeds, evidence)


def _check_u0(u0: float, cruise_volt: float | None, propeller) -> None:
    """u0 within the propeller's speeds; equal to the table's speed at cruise_volt if given."""
    lo, hi = propeller.speed_range
    if not lo <= u0 <= hi:
        raise InputError(
            f"vehicle file: [speed] u0 = {u0!r} m/s is outside the propeller's speeds "
            f"([propeller] speed_m_s: {lo:g} to {hi:g} m/s); make them agree"
        )
    if cruise_volt is None:
        return
    if not isinstance(propeller, SpeedTable):
        raise InputError(
            "vehicle file: [speed] cruise_volt needs a voltage table ([propeller] model = "
            "'speed-table'); remove it for a 'speed-range' propeller"
        )
    at = propeller.speed(cruise_volt)
    if not math.isclose(at, u0, rel_tol=1e-12):
        raise InputError(
            f"vehicle file: [speed] u0 = {u0!r} m/s contradicts the propeller table, which "
            f"gives {at!r} m/s at [speed] cruise_volt = {cruise_volt:g} V; make them agree, or "
            "remove cruise_volt to let u0 stand alone (it must still lie in the table's speeds)"
        )


def _table(data: dict, section: str) -> dict:
    table = data.get(section)
    if not isinstance(table, dict):
        keys = [*PHYSICAL.get(section, {}), *COEFFICIENTS.get(section, ())]
        raise InputError(f"vehicle file: missing section [{section}] (needs {', '.join(keys)})")
    allowed = set(PHYSICAL.get(section, {})) | set(COEFFICIENTS.get(section, ()))
    if section == "rudder":
        allowed |= set(SERVO)
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise InputError(
            f"vehicle file: unknown key [{section}] {unknown[0]}; known: "
            f"{', '.join(sorted(allowed))}"
        )
    for key in sorted(allowed - OPTIONAL):
        if key not in table:
            raise InputError(f"vehicle file: missing coefficient [{section}] {key}")
    return table


def _meta(data: dict, name: str) -> tuple[str, str]:
    meta = data.get("vehicle", {})
    if not isinstance(meta, dict):
        raise InputError('vehicle file: [vehicle] must be a table (with name = "...")')
    schema = meta.get("schema")
    if schema != SCHEMA:
        found = "no schema" if schema is None else f"schema = {schema!r}"
        raise InputError(
            f"vehicle file: [vehicle] has {found}; this is schema {SCHEMA}: {MIGRATION}"
        )
    return str(meta.get("name", name or "vehicle")), str(meta.get("source", ""))


def parse_vehicle(data: dict, name: str = "", path: str = "") -> Vehicle:
    """Validate a parsed vehicle TOML document and convert it to a :class:`Vehicle`."""
    unknown = sorted(set(data) - set(SECTIONS))
    if unknown:
        raise InputError(
            f"vehicle file: unknown section [{unknown[0]}]; known: {', '.join(SECTIONS)}"
        )
    vname, description = _meta(data, name)
    conv = _conventions(data.get("conventions"))
    entries: dict[str, Entry] = {}
    phys: dict[str, float] = {}
    for section in ("main", *COEFFICIENTS, "environment", "speed"):
        table = _table(data, section)
        for key, raw in table.items():
            units = list(
                PHYSICAL.get(section, {}).get(key, {})
                or ((SERVO[key],) if key in SERVO else ("primed", DIMENSIONAL_UNIT[key]))
            )
            entries[key] = _entry(section, key, raw, units)
            if key in PHYSICAL.get(section, {}):
                phys[key] = _physical(section, key, entries[key])
    L, rho = _in_range("main", "L", phys["L"]), _in_range("environment", "rho", phys["rho"])
    for key, si in PRIMED_SI.items():  # m, Iz, xG given primed -> SI
        if entries[key].unit == "primed":
            phys[key] = entries[key].value * prime_scale(si, L, rho)
    shown = {"delta_max": math.degrees(phys["delta_max"]), "xG": phys["xG"] / L}
    for section, keys in PHYSICAL.items():  # every number in its range, in its range's unit
        for key in (k for k in keys if k in phys and k not in ("L", "rho")):
            _in_range(section, key, shown.get(key, phys[key]))
    coeffs = {"L": L, "m": phys["m"], "Iz": phys["Iz"]}
    for section, keys in COEFFICIENTS.items():
        for key in (k for k in keys if k in entries):
            coeffs[key] = _coefficient(section, key, entries[key], L, rho)
    coeffs["rho"] = rho
    _convert(coeffs, conv, phys["xG"])
    if coeffs["N_delta"] == 0.0:
        raise InputError(
            "vehicle file: [rudder] N_delta = 0 leaves the controllers without rudder authority "
            "(K0 = -N'_delta u/(N'_r l) = 0 in (38)); give the rudder's yaw moment coefficient"
        )
    servo = _servo(entries)
    propeller = _parse_propeller(data.get("propeller"))
    u0 = phys["u0"]
    _check_u0(u0, phys.get("cruise_volt"), propeller)
    return Vehicle(
        name=vname,
        coeffs=coeffs,
        delta_max=phys["delta_max"],
        u0=u0,
        propeller=propeller,
        sources={k: e.source for k, e in entries.items()},
        path=path,
        xG=phys["xG"],
        conventions=conv,
        entries=entries,
        description=description,
        **servo,
    )


def _servo(entries: dict[str, Entry]) -> dict:
    """The ``[rudder]`` servo entries (:data:`SERVO`) as :class:`Vehicle` fields, each in its
    one unit and its range of :data:`sptoc.limits.VEHICLE_FIELDS` (InputError naming the key)."""
    from sptoc import limits

    out = {}
    for key, field_name in (("rate_max", "rudder_rate_max_deg_s"), ("servo_lag", "servo_lag_s")):
        entry = entries.get(key)
        if entry is None:
            continue
        if entry.unit != SERVO[key]:
            raise InputError(
                f'vehicle file: [rudder] {key} has unit {entry.unit!r}; give it in "{SERVO[key]}"'
            )
        out[field_name] = limits.check(
            limits.VEHICLE_FIELDS[key], entry.value, f"vehicle file: [rudder] {key}"
        )
    return out


def _convert(coeffs: dict[str, float], conv: Conventions, xG: float) -> None:
    """The file's conventions to the model's, in place: hydrodynamic only (:data:`RIGID_BODY`),
    starboard-turning rudder (:data:`RUDDER_ODD`), CG offset folded in (:data:`CG_FOLD`)."""
    mp = coeffs["m"] / prime_scale("kg", coeffs["L"], coeffs["rho"])  # m'
    xGp = xG / coeffs["L"]  # x'G
    if conv.coefficients == "rigid-body-included":
        for key, (sign, p) in RIGID_BODY.items():
            coeffs[key] -= sign * mp * xGp**p
    if conv.rudder == "positive-turns-port":
        for key in RUDDER_ODD:
            coeffs[key] = 0.0 - coeffs[key]  # -x exactly, and 0.0 (not -0.0) for a zero term
    for key, (sign, p) in CG_FOLD.items():
        coeffs[key] += sign * mp * xGp**p


def bundled_vehicles() -> list[str]:
    return list(_bundled())


@functools.cache
def _bundled() -> tuple[str, ...]:
    """The bundled vehicle files' names (the package's files do not change while it runs)."""
    files = resources.files("sptoc.vehicles").iterdir()
    return tuple(sorted(p.name[:-5] for p in files if p.name.endswith(".toml")))


#: (name or path as given, path shown, file text) -> its parsed Vehicle: a process parses each
#: file once (a sweep sets up thousands of runs on one vehicle; parsing costs ~7 ms a run), and a
#: file whose text changed is parsed again. A Vehicle is frozen; callers never write to it.
_LOADED: dict[tuple[str, str, str], Vehicle] = {}


def load_vehicle(name_or_path: str | Path | Vehicle = "wl3") -> Vehicle:
    """Load a bundled vehicle by name (``"wl3"``) or a vehicle TOML file by path; a
    :class:`Vehicle` record (e.g. a variant made by ``dataclasses.replace``) is returned as is.

    Parameters
    ----------
    name_or_path : str, Path or Vehicle
        A bundled vehicle's name (:func:`bundled_vehicles`), a vehicle TOML file
        (docs/vehicles.md) or a record.

    Returns
    -------
    Vehicle
        The parsed and checked vehicle (the same object for the same file text).

    Raises
    ------
    InputError
        No such bundled vehicle or file, a file that cannot be read, or a vehicle its checks
        refuse.
    """
    if isinstance(name_or_path, Vehicle):
        return name_or_path
    text_name = str(name_or_path)
    if text_name in _bundled():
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
    key = (text_name, path, text)
    hit = _LOADED.get(key)
    if hit is None:
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"vehicle file {path}: not valid TOML ({exc})") from None
        hit = _LOADED[key] = parse_vehicle(data, text_name, path)
    return hit
