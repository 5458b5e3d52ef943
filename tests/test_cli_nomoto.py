"""`sptoc nomoto`: the JSON keys and numbers, the table, and bad input (exit 2, one line).

Expected numbers: the paper's K0 = 0.194, T0 = 0.695 at WL-3's u0 (the paper's "2 kn", Section
IV), the closed form (38) at 2 real knots, the closed-form speed scaling (6), and the sway-yaw
values of the generated law (which tests/test_derivations_model.py checks against a numerical
linearisation).
"""

import json
import math
import subprocess
import sys
from importlib import resources
from pathlib import Path

import pytest

from sptoc.cli import main
from sptoc.errors import InputError
from sptoc.nomoto import nomoto_params
from sptoc.vehicle import Vehicle, load_vehicle

KEYS = {
    "u_m_s",
    "K_simplified",
    "T_simplified",
    "K_sway_yaw",
    "T_sway_yaw",
    "T1",
    "T2",
    "T3",
    "poles",
    "straight_line_stable",
}
WL3_TEXT = (resources.files("sptoc.vehicles") / "wl3.toml").read_text(encoding="utf-8")


def _run(capsys, *argv):
    code = main(["nomoto", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def closed_form_38(veh, u):
    """(38), corrected, typed here from the paper: K = -N'_delta u / (N'_r l),
    T = (I'z - N'_rdot) l / (-N'_r u), with I'z = Iz / (rho/2 l^5)."""
    c, L = veh.coeffs, veh.coeffs["L"]
    iz = c["Iz"] / (c["rho"] / 2 * L**5)
    return -c["N_delta"] * u / (c["N_r"] * L), (iz - c["N_rdot"]) * L / (-c["N_r"] * u)


def test_json_at_2_kn_is_real_knots(capsys):
    code, out, err = _run(capsys, "--vehicle", "wl3", "--speed-kn", "2", "--json", "-")
    assert code == 0
    got = json.loads(out)  # stdout is JSON only
    assert KEYS <= set(got)
    assert got["u_m_s"] == pytest.approx(2 * 1852 / 3600, rel=1e-15)  # 1.0289 m/s, every vehicle
    K, T = closed_form_38(load_vehicle("wl3"), 2 * 1852 / 3600)
    assert got["K_simplified"] == pytest.approx(K, rel=1e-12)
    assert got["T_simplified"] == pytest.approx(T, rel=1e-12)
    assert got["T_sway_yaw"] == pytest.approx(got["T1"] + got["T2"] - got["T3"], rel=1e-12)
    assert got["T1"] >= got["T2"] > 0
    # poles of the sway-yaw linearisation: -1/T1, -1/T2 (both < 0: straight-line stable)
    assert got["poles"] == [-1 / got["T1"], -1 / got["T2"]] and got["straight_line_stable"] is True
    assert err == ""


def test_default_speed_is_u0_the_papers_2_kn(capsys):
    # the paper's "2 kn" is WL-3's u0 = 1.04 m/s (vehicle file, [speed]): K0 = 0.194, T0 = 0.695
    _, out, _ = _run(capsys, "--json", "-")
    got = json.loads(out)
    assert got["u_m_s"] == 1.04
    assert abs(got["K_simplified"] - 0.194) <= 0.0005 and abs(got["T_simplified"] - 0.695) <= 0.0005


def test_speed_m_s_scales_as_6(capsys):
    _, out, _ = _run(capsys, "--json", "-")  # default speed: u0
    base = json.loads(out)
    _, out, _ = _run(capsys, "--speed-m-s", "2.08", "--json", "-")
    fast = json.loads(out)
    for k in ("K_simplified", "K_sway_yaw"):
        assert fast[k] == pytest.approx(2 * base[k], rel=1e-13)  # K ~ u
    for k in ("T_simplified", "T_sway_yaw", "T1", "T2", "T3"):
        assert fast[k] == pytest.approx(base[k] / 2, rel=1e-13)  # T ~ 1/u


def test_vehicle_path_table_and_json_file(capsys, tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text(WL3_TEXT, encoding="utf-8")
    dest = tmp_path / "out" / "nomoto.json"
    dest.parent.mkdir()
    code, out, _ = _run(capsys, "--vehicle", str(p), "--speed-m-s", "2.08", "--json", str(dest))
    assert code == 0
    got = json.loads(dest.read_text())
    assert got["u_m_s"] == 2.08
    assert "yaw only (38)" in out and "sway-yaw" in out
    assert f"{got['K_simplified']:.4f}" in out and f"{got['T1']:.4f}" in out


def _bad_file(tmp_path, old, new):
    assert old in WL3_TEXT
    p = tmp_path / "bad.toml"
    p.write_text(WL3_TEXT.replace(old, new), encoding="utf-8")
    return str(p)


#: case -> (text of wl3.toml, its replacement, what the one-line message must name)
BAD = {
    "missing coefficient": ("N_r    = {", "# N_r  = {", "N_r"),  # commented out
    "NaN coefficient": ("N_delta   = { value = 5.554e-3,", "N_delta   = { value = nan,", "N_delta"),
    "zero length": ("L  = { value = 2.550,", "L  = { value = 0.0,", "L"),
    "negative mass": ("m  = { value = 183.0,", "m  = { value = -183.0,", "m"),
    "zero inertia": ("Iz = { value = 94.55,", "Iz = { value = 0,", "Iz"),
    "zero rudder limit": ("delta_max = { value = 24.0,", "delta_max = { value = 0.0,", "delta_max"),
    # Y'_r tripled: the sway-yaw poles become complex (no real T1, T2).
    "complex poles": (
        "Y_r    = { value = 2.216e-2,",
        "Y_r    = { value = 6.648e-2,",
        "complex poles",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_vehicle_file_exits_2_naming_it(capsys, tmp_path, case):
    old, new, needle = BAD[case]
    code, out, err = _run(capsys, "--vehicle", _bad_file(tmp_path, old, new), "--json", "-")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err and "Traceback" not in err


@pytest.mark.parametrize(
    "argv,needle",
    [
        (["--speed-m-s", "0"], "--speed-m-s"),
        (["--speed-m-s", "-1"], "--speed-m-s"),
        (["--speed-m-s", "nan"], "--speed-m-s"),
        (["--speed-kn", "-2"], "--speed-kn"),
        (["--speed-kn", "1e160"], "--speed-kn"),  # overflowed the laws before
        (["--vehicle", "wl4"], "unknown vehicle 'wl4'"),
    ],
)
def test_bad_options_exit_2(capsys, argv, needle):
    code, out, err = _run(capsys, *argv, "--json", "-")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and needle in err


def test_api_refuses_bad_speed_and_missing_coefficient():
    veh = load_vehicle("wl3")
    for u in (0.0, -1.0, math.nan, math.inf, "1.04"):
        with pytest.raises(InputError, match="surge speed"):
            nomoto_params(veh, u)
    coeffs = {k: x for k, x in veh.coeffs.items() if k != "N_vdot"}
    partial = Vehicle("partial", coeffs, veh.delta_max, veh.u0, veh.propeller)
    with pytest.raises(InputError, match="N_vdot"):
        nomoto_params(partial, 1.04)


def test_real_subprocess():
    exe = Path(sys.executable).with_name("sptoc")
    ok = subprocess.run(
        [str(exe), "nomoto", "--speed-kn", "2", "--json", "-"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert ok.returncode == 0 and KEYS <= set(json.loads(ok.stdout))
    bad = subprocess.run(
        [str(exe), "nomoto", "--speed-m-s", "-1"], capture_output=True, text=True, timeout=60
    )
    assert bad.returncode == 2 and bad.stdout == ""
    assert bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr


def test_unstable_pole_is_reported_and_warned(capsys):
    # REMUS 100 with Prestero's coefficients: C_H = N'_r Y'_v + N'_v (m' - Y'_r) < 0 at u0.
    code, out, err = _run(capsys, "--vehicle", "remus100", "--json", "-")
    got = json.loads(out)
    assert code == 0 and got["straight_line_stable"] is False
    assert max(got["poles"]) > 0 and got["T2"] < 0
    assert (
        "warning" in err and "straight-line unstable" in err and f"{max(got['poles']):+.4g}" in err
    )


def test_wrong_rudder_sign_is_refused_naming_the_fix(capsys, tmp_path):
    # Table 3's N'_delta negated (as Prestero's and MSS's sign convention would give it).
    path = _bad_file(
        tmp_path, "N_delta   = { value = 5.554e-3,", "N_delta   = { value = -5.554e-3,"
    )
    code, out, err = _run(capsys, "--vehicle", path, "--json", "-")
    assert code == 2 and out == ""
    assert "turns the vehicle to port" in err and 'rudder = "positive-turns-port"' in err


def test_speed_outside_the_propeller_table_exits_2(capsys):
    code, out, err = _run(capsys, "--speed-m-s", "3.0", "--json", "-")
    assert code == 2 and out == "" and "0.52 to 2.08 m/s" in err
