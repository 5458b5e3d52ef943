"""The vehicle loader: the bundled WL-3 against Tables 1-3, and every kind of bad entry.

Expected numbers are the paper's (Tables 1-3, Section IV) converted to SI by hand; each error
test checks that the message names the offending key, as the loader's contract says.
"""

import copy
import math
import tomllib
from importlib import resources

import pytest

from sptoc.errors import InputError
from sptoc.vehicle import REQUIRED, load_vehicle, parse_vehicle

WL3_TEXT = (resources.files("sptoc.vehicles") / "wl3.toml").read_text(encoding="utf-8")
WL3_DATA = tomllib.loads(WL3_TEXT)


def _with(section, key, value):
    """The WL-3 document with [section] key's value replaced (or the key removed if None)."""
    data = copy.deepcopy(WL3_DATA)
    if value is None:
        del data[section][key]
    elif isinstance(data[section].get(key), dict):
        data[section][key]["value"] = value
    else:
        data[section][key] = value
    return data


def _error(data) -> str:
    with pytest.raises(InputError) as exc:
        parse_vehicle(data)
    return str(exc.value)


def test_bundled_wl3_matches_tables_1_to_3():
    v = load_vehicle("wl3")
    # Table 1: l = 2550 mm, m = 183 kg, I_z = 94.55 kg m^2; Section IV: delta_max = 24 deg.
    assert v.coeffs["L"] == 2.55 and v.coeffs["m"] == 183.0 and v.coeffs["Iz"] == 94.55
    assert v.delta_max == pytest.approx(24.0 * math.pi / 180.0, rel=1e-15)
    # Table 2 and 3 (a few entries, including the OCR readings).
    assert v.coeffs["X_udot"] == -1.578e-3 and v.coeffs["N_vdot"] == 1.060e-3
    assert v.coeffs["N_vv"] == 6.91e-3 and v.coeffs["N_delta"] == 5.554e-3
    # The file's readings: rho = 1025 kg/m^3, u0 = 2 x 0.52 m/s.
    assert v.coeffs["rho"] == 1025.0 and v.u0 == 1.04
    want = {k for keys in REQUIRED.values() for k in keys} - {"delta_max", "u0"}
    assert set(v.coeffs) == want
    assert v.N_r == v.coeffs["N_r"]  # attribute access to coefficients


def test_load_by_path_equals_bundled(tmp_path):
    p = tmp_path / "copy.toml"
    p.write_text(WL3_TEXT, encoding="utf-8")
    assert load_vehicle(p).coeffs == load_vehicle("wl3").coeffs


@pytest.mark.parametrize(
    "section,key",
    [
        ("main", "L"),
        ("main", "Iz"),
        ("hydrodynamics", "N_r"),
        ("hydrodynamics", "Y_vdot"),
        ("rudder", "N_delta"),
        ("rudder", "delta_max"),
        ("environment", "rho"),
        ("speed", "u0"),
    ],
)
def test_missing_coefficient_names_it(section, key):
    msg = _error(_with(section, key, None))
    assert "missing" in msg and f"[{section}] {key}" in msg


def test_missing_section_names_it():
    data = copy.deepcopy(WL3_DATA)
    del data["hydrodynamics"]
    assert "[hydrodynamics]" in _error(data)


def test_unknown_key_and_section_are_named():
    data = copy.deepcopy(WL3_DATA)
    data["hydrodynamics"]["N_rrr"] = 1.0
    assert "N_rrr" in _error(data)
    data = copy.deepcopy(WL3_DATA)
    data["hydrodynamic"] = {}
    assert "[hydrodynamic]" in _error(data)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize(
    "section,key", [("hydrodynamics", "Y_v"), ("main", "Iz"), ("rudder", "X_delta")]
)
def test_non_finite_names_it(section, key, value):
    msg = _error(_with(section, key, value))
    assert f"[{section}] {key}" in msg and "not finite" in msg


def test_nan_in_a_toml_file_is_named(tmp_path):
    # TOML has a nan literal: the path through the file parser must catch it too.
    line = "N_r    = { value = -1.168e-2,"
    assert line in WL3_TEXT
    p = tmp_path / "nan.toml"
    p.write_text(WL3_TEXT.replace(line, "N_r    = { value = nan,"), encoding="utf-8")
    with pytest.raises(InputError, match=r"\[hydrodynamics\] N_r is not finite"):
        load_vehicle(p)


@pytest.mark.parametrize(
    "section,key,value",
    [
        ("main", "L", 0.0),
        ("main", "m", -183.0),
        ("main", "Iz", 0.0),
        ("main", "D", -0.34),
        ("rudder", "delta_max", 0.0),
        ("environment", "rho", -1025.0),
        ("speed", "u0", 0.0),
    ],
)
def test_non_positive_names_it(section, key, value):
    msg = _error(_with(section, key, value))
    assert f"[{section}] {key}" in msg and "positive" in msg


@pytest.mark.parametrize("value", ["-1.168e-2", True, [1.0]])
def test_non_number_names_it(value):
    msg = _error(_with("hydrodynamics", "N_r", value))
    assert "[hydrodynamics] N_r" in msg and "number" in msg


def test_units_are_converted_or_refused():
    data = _with("rudder", "delta_max", 0.5)
    data["rudder"]["delta_max"]["unit"] = "rad"
    assert parse_vehicle(data).delta_max == 0.5
    data["main"]["L"]["unit"] = "mm"  # would silently be 2.55 km otherwise
    msg = _error(data)
    assert "[main] L" in msg and "'mm'" in msg
    data = copy.deepcopy(WL3_DATA)
    data["hydrodynamics"]["N_r"]["unit"] = "m"
    assert "[hydrodynamics] N_r" in _error(data)


@pytest.mark.parametrize(
    "change,needle",
    [
        (lambda p: p.pop("volts"), "volts"),
        (lambda p: p.update(volts=[3.0, 1.0, 5.0]), "increasing"),
        (lambda p: p.update(speed_m_s=[0.0, 1.04, 2.08]), "positive"),
        (lambda p: p.update(speed_m_s=[0.52, math.nan, 2.08]), "non-finite"),
        (lambda p: p.update(model="thrust-curve"), "thrust-curve"),
    ],
)
def test_propeller_errors(change, needle):
    data = copy.deepcopy(WL3_DATA)
    change(data["propeller"])
    msg = _error(data)
    assert "[propeller]" in msg and needle in msg


def test_unknown_vehicle_bad_toml_and_bad_meta(tmp_path):
    with pytest.raises(InputError, match="unknown vehicle 'wl4'"):
        load_vehicle("wl4")
    p = tmp_path / "bad.toml"
    p.write_text("[main\nL = 1", encoding="utf-8")
    with pytest.raises(InputError, match="not valid TOML"):
        load_vehicle(p)
    data = copy.deepcopy(WL3_DATA)
    data["vehicle"] = "WL-3"
    assert "[vehicle]" in _error(data)


def test_propeller_speed_table():
    prop = load_vehicle("wl3").propeller
    # The file's table: 3 V -> 1.04 m/s, 5 V -> 2.08 m/s; linear in between (4 V -> 1.56 m/s).
    assert prop.speed(3.0) == 1.04 and prop.speed(4.0) == pytest.approx(1.56, rel=1e-15)
    with pytest.raises(InputError, match="outside"):
        prop.speed(6.0)
