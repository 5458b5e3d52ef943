"""The vehicle loader: the bundled WL-3 against Tables 1-3, schema 2's conventions and units, and
every kind of bad entry.

Expected numbers are the paper's (Tables 1-3, Section IV) converted to SI by hand, and hand
conversions of dimensional and MSS-convention coefficients (written out in each test); each error
test checks that the message names the offending key, as the loader's contract says.
"""

import copy
import math
import tomllib
from importlib import resources

import pytest

from sptoc import limits
from sptoc.errors import InputError
from sptoc.vehicle import COEFFICIENTS, HIGHER_ORDER, bundled_vehicles, load_vehicle, parse_vehicle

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
    want = {"L", "m", "Iz", "rho"} | {k for keys in COEFFICIENTS.values() for k in keys}
    assert set(v.coeffs) == want - set(HIGHER_ORDER)  # WL-3 states no higher-order term ...
    assert all(v.coeffs[k] == 0.0 for k in HIGHER_ORDER)  # ... so they read as zero
    assert v.xG == 0.0 and v.conventions.coefficients == "hydrodynamic"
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


# --- every number in its physical range (sptoc.limits.VEHICLE_FIELDS) ---------------------------


@pytest.mark.parametrize(
    "section,key,value,shown",
    [
        ("main", "L", 1e200, "1e+200 m"),  # was an OverflowError in prime_scale (L^5)
        ("main", "L", 0.01, "0.01 m"),
        ("main", "D", 200.0, "200 m"),
        ("main", "m", 2e9, "2e+09 kg"),
        ("main", "Iz", 1e16, "1e+16 kg m^2"),
        ("main", "xG", 2.0, "0.784314 L"),  # 2 m on L = 2.55 m: 0.784 hull lengths, by hand
        ("environment", "rho", 1.225, "1.225 kg/m^3"),  # air
        ("rudder", "delta_max", 95.0, "95 deg"),
        ("speed", "u0", 60.0, "60 m/s"),
        ("speed", "cruise_volt", 300.0, "300 V"),
        ("hydrodynamics", "Y_vv", -1310.0, "-1310 (primed)"),  # REMUS's kg/m value as primed
        ("rudder", "N_delta", 1e3, "1000 (primed)"),
    ],
)
def test_a_number_outside_its_range_names_the_key_its_unit_and_the_range(
    section, key, value, shown
):
    msg = _error(_with(section, key, value))
    rng = limits.LIMITS[limits.VEHICLE_FIELDS.get(key, "coefficient_primed")]
    assert msg.startswith(f"vehicle file: [{section}] {key} = {shown} is outside {rng.text()}")
    assert rng.reason in msg


def test_primed_and_dimensional_entries_are_ranged_after_their_conversion():
    # m' = 1e12 on L = 2.55 m, rho = 1025: m = 1e12 x 512.5 x 16.581375 = 8.498e15 kg (by hand)
    data = _with("main", "m", 1e12)
    data["main"]["m"]["unit"] = "primed"
    assert "[main] m = 8.49795e+15 kg is outside [0.001, 1e+09] kg" in _error(data)
    # Y_v = 1e6 kg/m: Y'_v = 1e6 / (512.5 x 6.5025 = 3332.53) = 300.072 primed (by hand)
    data = _remus_like({("hydrodynamics", "Y_v"): (1e6, "kg/m")})
    assert "[hydrodynamics] Y_v = 300.072 (primed) is outside [-100, 100]" in _error(data)


@pytest.mark.parametrize(
    "name,values,shown",
    [("speed_m_s", [0.52, 1.04, 60.0], "60 m/s"), ("volts", [1.0, 3.0, 500.0], "500 V")],
)
def test_propeller_numbers_are_ranged(name, values, shown):
    data = copy.deepcopy(WL3_DATA)
    data["propeller"][name] = values
    assert f"vehicle file: [propeller] {name} = {shown} is outside" in _error(data)


def test_every_library_vehicle_is_inside_every_range():
    for name in bundled_vehicles():
        assert load_vehicle(name).name  # parsed: every number of the file within its range


def test_an_out_of_range_file_is_exit_2_on_the_command_line(tmp_path, capsys):
    from sptoc.cli import main

    p = tmp_path / "big.toml"
    p.write_text(WL3_TEXT.replace("L  = { value = 2.550,", "L  = { value = 1e200,"))
    assert main(["nomoto", "--vehicle", str(p)]) == 2
    err = capsys.readouterr().err
    assert "[main] L = 1e+200 m is outside [0.05, 500] m" in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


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


# --- schema 2: the file states its schema, conventions and units ---------------------------------


def test_schema_1_file_is_refused_with_what_to_add():
    data = copy.deepcopy(WL3_DATA)
    del data["vehicle"]["schema"]
    msg = _error(data)
    for needle in ("schema = 2", "[conventions]", "xG", 'unit = "primed"', "Your own vehicle"):
        assert needle in msg, needle


@pytest.mark.parametrize(
    "section,key", [("rudder", "delta_max"), ("main", "L"), ("hydrodynamics", "N_r")]
)
def test_a_unit_must_be_stated(section, key):
    data = copy.deepcopy(WL3_DATA)
    del data[section][key]["unit"]  # e.g. delta_max = { value = 24.0 }: not 24 rad
    msg = _error(data)
    assert f"[{section}] {key}" in msg and "no unit" in msg


def test_a_bare_number_is_refused_with_the_form_to_use():
    data = copy.deepcopy(WL3_DATA)
    data["rudder"]["delta_max"] = 24.0
    msg = _error(data)
    assert "[rudder] delta_max" in msg and 'unit = "rad"' in msg


@pytest.mark.parametrize(
    "key,value,needle",
    [("coefficients", "mss", "coefficients"), ("rudder", "left", "rudder"), ("extra", 1, "extra")],
)
def test_conventions_are_checked(key, value, needle):
    data = copy.deepcopy(WL3_DATA)
    data["conventions"][key] = value
    assert f"[conventions] {needle}" in _error(data)
    del data["conventions"]
    assert "[conventions]" in _error(data)


def test_zero_rudder_moment_is_refused():
    msg = _error(_with("rudder", "N_delta", 0.0))
    assert "[rudder] N_delta" in msg and "authority" in msg


def test_speed_table_out_of_order_is_refused():
    data = copy.deepcopy(WL3_DATA)
    data["propeller"]["speed_m_s"] = [1.04, 0.52, 2.08]
    msg = _error(data)
    assert "[propeller] speed_m_s" in msg and "increasing" in msg


def test_u0_must_agree_with_the_propeller_table():
    msg = _error(_with("speed", "u0", 1.10))  # the table gives 1.04 m/s at cruise_volt = 3 V
    assert "[speed] u0" in msg and "cruise_volt" in msg and "1.04" in msg
    data = _with("speed", "u0", 1.10)
    del data["speed"]["cruise_volt"]  # without cruise_volt, u0 wins (inside the table's speeds)
    assert parse_vehicle(data).u0 == 1.10
    data = _with("speed", "u0", 2.5)
    del data["speed"]["cruise_volt"]
    assert "[speed] u0" in _error(data) and "2.08" in _error(data)


def _remus_like(overrides: dict):
    """WL-3 with coefficients restated dimensionally (Prestero's units), for the conversions."""
    data = copy.deepcopy(WL3_DATA)
    for (section, key), (value, unit) in overrides.items():
        data[section][key] = {"value": value, "unit": unit}
    return data


def test_dimensional_coefficients_against_a_hand_conversion():
    # L = 2.55 m, rho = 1025 kg/m^3: rho/2 = 512.5; L^2 = 6.5025, L^3 = 16.581375,
    # L^4 = 42.28250625, L^5 = 107.8203909 (by hand). Y_ur = 5.22 kg: Y'_r = 5.22/(512.5 L^3);
    # N_rr = -94 kg m^2: N'_rr = -94/(512.5 L^5); Y_uudr = 9.64 kg/(m rad):
    # Y'_delta = 9.64/(512.5 L^2).
    data = _remus_like(
        {
            ("hydrodynamics", "Y_r"): (5.22, "kg/rad"),
            ("hydrodynamics", "N_rr"): (-94.0, "kg m^2/rad^2"),
            ("rudder", "Y_delta"): (9.64, "kg/(m rad)"),
            ("main", "m"): (183.0 / (512.5 * 16.581375), "primed"),
        }
    )
    c = parse_vehicle(data).coeffs
    assert c["Y_r"] == pytest.approx(5.22 / (512.5 * 16.581375), rel=1e-12)
    assert c["N_rr"] == pytest.approx(-94.0 / (512.5 * 107.8203909), rel=1e-9)
    assert c["Y_delta"] == pytest.approx(9.64 / (512.5 * 6.5025), rel=1e-12)
    assert c["m"] == pytest.approx(183.0, rel=1e-12)  # primed mass back to kg


@pytest.mark.parametrize(
    "key,unit", [("Y_v", "kg/s"), ("N_r", "kg"), ("N_delta", "furlong"), ("Y_rdot", "kg/m")]
)
def test_dimensional_coefficient_in_the_wrong_unit_names_the_right_one(key, unit):
    section = "rudder" if key == "N_delta" else "hydrodynamics"
    msg = _error(_remus_like({(section, key): (1.0, unit)}))
    want = {"Y_v": "kg/m", "N_r": "kg m", "N_delta": "kg", "Y_rdot": "kg m"}[key]
    assert f"[{section}] {key}" in msg and f'"{want}"' in msg


def test_rigid_body_included_convention_and_cg_offset_by_hand():
    # MSS's Mariner (primed): m' = 798e-5, x'G = -0.023, Y_r = -499e-5 (contains -m'),
    # N_r = -166e-5 (contains -m' x'G), X_vr = 798e-5 (= m'), X_rr = 18e-5 (contains m' x'G).
    # Hydrodynamic: Y_r + m' = 299e-5, N_r + m' x'G = -184.354e-5, X_vr - m' = 0, X_rr - m'x'G.
    # The CG fold then adds -m' x'G to N_r, N_vdot, Y_rdot and +m' x'G to X_rr (m' x'G =
    # -18.354e-5): N_r back to -166e-5, N_vdot 4.646e-5 + 18.354e-5 = 23.0e-5,
    # Y_rdot -9.354e-5 + 18.354e-5 = 9.0e-5, X_rr back to 18e-5.
    v = load_vehicle("mariner")
    c = v.coeffs
    assert v.xG == pytest.approx(-0.023 * 160.93, rel=1e-15)
    assert c["m"] / (1025.0 / 2 * 160.93**3) == pytest.approx(798e-5, rel=1e-12)
    assert c["Y_r"] == pytest.approx(299e-5, rel=1e-12)
    assert c["N_r"] == pytest.approx(-166e-5, rel=1e-12)
    assert c["X_vr"] == pytest.approx(0.0, abs=1e-18)
    assert c["X_rr"] == pytest.approx(18e-5, rel=1e-12)
    assert c["N_vdot"] == pytest.approx(23.0e-5, rel=1e-12)
    assert c["Y_rdot"] == pytest.approx(9.0e-5, rel=1e-12)
    # positive-turns-port: MSS's Yd = 278e-5, Nd = -139e-5 negated for the model's rudder.
    assert (c["Y_delta"], c["N_delta"]) == (-278e-5, 139e-5)


def test_wl3_is_unchanged_by_the_conversions():
    # primed, hydrodynamic, starboard rudder, xG = 0: every coefficient exactly as in the file.
    v = load_vehicle("wl3")
    for section, keys in COEFFICIENTS.items():
        for key in (k for k in keys if k not in HIGHER_ORDER):
            assert v.coeffs[key] == WL3_DATA[section][key]["value"], key


def test_speed_range_propeller_refuses_a_voltage_and_checks_speeds():
    v = load_vehicle("remus100")
    assert v.propeller.speed_range == (0.5, 2.5)
    with pytest.raises(InputError, match="--speed-m-s"):
        v.propeller.speed(3.0)
    assert v.check_speed(2.0) == 2.0
    with pytest.raises(InputError, match="0.5 to 2.5 m/s"):
        v.check_speed(3.0)


# --- the loader's conversion tables are read off (3) with x_G (derivations/wl3_model.py) --------


@pytest.mark.parametrize(
    "table,key,wrong",
    [
        ("CG_FOLD", "N_r", (1.0, 1)),
        ("RIGID_BODY", "Y_r", (1.0, 0)),
        ("DIMENSIONAL_UNIT", "N_r", "kg"),
    ],
)
def test_conversion_tables_are_those_of_3_and_a_wrong_entry_is_caught(
    monkeypatch, table, key, wrong
):
    from sptoc import vehicle
    from sptoc.derivations import wl3_model as W

    checks = {
        "CG_FOLD": W.cg_fold_holds,
        "RIGID_BODY": W.rigid_body_convention_holds,
        "DIMENSIONAL_UNIT": W.dimensional_units_hold,
    }
    assert checks[table]()
    monkeypatch.setitem(getattr(vehicle, table), key, wrong)
    assert not checks[table]()
