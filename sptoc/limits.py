"""The physical range of every numeric input, in one table: value, unit and reason.

Every number a user can give (a command-line option, a scenario field) is checked here before
any work starts, so that the laws never see a value that makes them overflow and no run is
started that cannot finish. The CLI checks its options against :data:`LIMITS` when it parses
them (the message names the option), :meth:`sptoc.scenarios.Scenario.check` checks a scenario's
fields through :data:`SCENARIO_FIELDS` (the message names the field), and :func:`check_samples`
bounds the work of one run. A vehicle file's numbers are checked by its loader
(:mod:`sptoc.vehicle`) against the ranges named by :data:`VEHICLE_FIELDS` (the message names the
file's section and key).

Use::

    from sptoc import limits
    u = limits.check("speed_m_s", u, "--speed-m-s")   # InputError naming the input, unit, range

A message reads ``--speed-m-s = 1e+160 m/s is outside [0.01, 50] m/s (surge speed of an
underwater vehicle: ...)``. The CLI declares its numeric options with
``sptoc.cli.common.ranged(KEY)``, which runs :func:`check` when the options are parsed.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from sptoc.errors import InputError
from sptoc.units import KNOT_EXACT_M_S


@dataclass(frozen=True)
class Range:
    """An admissible interval ``lo .. hi`` in ``unit`` (``lo_open``: lo itself excluded)."""

    lo: float
    hi: float
    unit: str
    reason: str
    lo_open: bool = False
    integer: bool = False

    def text(self) -> str:
        """The interval as ``[lo, hi] unit`` (``(lo, hi]`` when lo is excluded)."""
        unit = f" {self.unit}" if self.unit else ""
        return f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}]{unit}"

    def contains(self, x: float) -> bool:
        return (self.lo < x if self.lo_open else self.lo <= x) and x <= self.hi


_SPEED = Range(
    0.01,
    50.0,
    "m/s",
    "surge speed of an underwater vehicle: below 0.01 m/s its Nomoto time constant T ~ 1/u "
    "is hours long, above 50 m/s (97 kn) model (3) is far outside its data",
)

#: name -> admissible range. Names are what a value means, not where it is given.
LIMITS: dict[str, Range] = {
    "speed_m_s": _SPEED,
    "speed_kn": Range(
        _SPEED.lo / KNOT_EXACT_M_S,
        _SPEED.hi / KNOT_EXACT_M_S,
        "kn",
        "the surge-speed range 0.01 .. 50 m/s in real knots, 1 kn = 1852/3600 m/s",
    ),
    "heading_deg": Range(
        -360.0,
        360.0,
        "deg",
        "a heading within one turn: beyond it is the same heading, and at large magnitudes the "
        "float no longer resolves a degree",
    ),
    "step_deg": Range(
        -360.0,
        360.0,
        "deg",
        "a heading change within one turn; it is wrapped to the turn actually made, "
        "in (-180, 180] deg",
    ),
    "yaw_rate_deg_s": Range(-360.0, 360.0, "deg/s", "an initial yaw rate within a turn per second"),
    "volt": Range(
        0.0,
        100.0,
        "V",
        "propeller input voltage; the vehicle's propeller table narrows it to its own range",
        lo_open=True,
    ),
    "ts": Range(
        0.0,
        10.0,
        "s",
        "controller sample time; the run also needs Ts below the plant's time constant T, "
        "and its sample count within the bound on samples",
        lo_open=True,
    ),
    "duration": Range(0.0, 86400.0, "s", "the end of a run of at most one day", lo_open=True),
    "time_s": Range(
        0.0, 86400.0, "s", "an instant of a run of at most one day (the step, a disturbance onset)"
    ),
    "dist_deg": Range(
        -90.0, 90.0, "deg", "a sea disturbance stated as the rudder angle that would cause it"
    ),
    "model_scale": Range(
        0.01,
        100.0,
        "",
        "a factor on the controller's model b0 or T0: wrong by up to two orders of magnitude",
    ),
    "rudder_rate_deg_s": Range(
        0.0, 10000.0, "deg/s", "a rudder rate limit (servo speed)", lo_open=True
    ),
    "servo_lag_s": Range(
        0.0,
        100.0,
        "s",
        "a rudder servo's first-order lag T_s (0: none); the run also needs it within 10 "
        "time constants T of the plant and at least one integration step Ts / substeps",
    ),
    "noise_deg": Range(
        0.0, 90.0, "deg", "a heading sensor's noise (standard deviation) or resolution"
    ),
    "noise_deg_s": Range(0.0, 360.0, "deg/s", "a yaw-rate sensor's noise (standard deviation)"),
    "delay_samples": Range(
        0,
        10_000_000,
        "samples",
        "a measurement delay in samples; the run also needs it shorter than the run after the step",
        integer=True,
    ),
    "seed": Range(0, 2**63 - 1, "", "a seed of numpy's random generator", integer=True),
    "noise_seeds": Range(
        1,
        1000,
        "seeds",
        "sensor-noise seeds of a real-rudder map: each seed is one more run of every controller "
        "on every cell",
        integer=True,
    ),
    "substeps": Range(1, 1000, "", "RK4 steps of the plant per controller sample", integer=True),
    "samples": Range(
        1,
        10_000_000,
        "samples",
        "one run keeps every sample (about 10 float64 signals: 0.8 GB at 1e7 on the compiled "
        "path, several GB and an hour on the reference path); lengthen --ts or shorten "
        "--duration",
        integer=True,
    ),
    "bench_samples": Range(
        1000,
        10_000_000,
        "samples",
        "a timed run: fewer samples time the overhead rather than the loop; more exceed the "
        "bound on one run's samples",
        integer=True,
    ),
    "plant_steps": Range(
        1,
        100_000_000,
        "RK4 steps",
        "samples x substeps of one run (the plant's work; about a minute on the compiled path "
        "at 1e8); lower --substeps or the sample count",
        integer=True,
    ),
    "intervals": Range(
        10,
        10_000,
        "intervals",
        "intervals N of the direct method: fewer cannot place the switches, more make IPOPT's "
        "problem too large to solve in minutes",
        integer=True,
    ),
    "jobs": Range(1, 64, "processes", "worker processes", integer=True),
    "repeats": Range(1, 100, "runs", "repetitions of a timed run", integer=True),
    "runs": Range(
        1,
        100_000_000,
        "runs",
        "random draws of a sweep (more than 1e6 runs need --yes: about 4 h on 2 cores)",
        integer=True,
    ),
    # --- a vehicle file's numbers (VEHICLE_FIELDS): wide enough for every vehicle that swims
    "hull_length": Range(
        0.05,
        500.0,
        "m",
        "hull length L, from micro-AUVs of 5 cm to the largest submarines and ships (the "
        "Mariner 161 m); beyond, L^5 of the prime system leaves the float's range",
    ),
    "hull_diameter": Range(0.005, 100.0, "m", "hull diameter D, micro-AUVs to ships' beams"),
    "vehicle_mass": Range(
        1e-3,
        1e9,
        "kg",
        "mass m, from a gram-scale micro-AUV to above the largest ship (the Mariner 1.7e7 kg)",
    ),
    "yaw_inertia": Range(
        1e-9,
        1e15,
        "kg m^2",
        "yaw inertia Iz, m L^2 / 12 of the lightest to the largest hull (the Mariner 2.2e10)",
    ),
    "cg_offset": Range(
        -0.5,
        0.5,
        "L",
        "CG offset xG in hull lengths: the centre of gravity lies within the hull",
    ),
    "water_density": Range(
        900.0,
        1300.0,
        "kg/m^3",
        "density rho of the water: fresh 1000, sea 1025, the densest brines 1240",
    ),
    "rudder_limit_deg": Range(
        0.0,
        90.0,
        "deg",
        "rudder limit delta_max: a rudder deflects less than a quarter turn (real ones 20-40 deg)",
        lo_open=True,
    ),
    "coefficient_primed": Range(
        -100.0,
        100.0,
        "(primed)",
        "a coefficient of (3) in the prime system; the library's largest is REMUS's "
        "Y'_vv = -1.44: beyond 100 a unit is wrong (a dimensional value given as primed)",
    ),
}

#: Scenario field -> its range in :data:`LIMITS` (used by ``Scenario.check``; ``None`` allowed
#: for the optional fields ``speed_m_s`` and ``rudder_rate_max_deg_s``).
SCENARIO_FIELDS: dict[str, str] = {
    "volt": "volt",
    "speed_m_s": "speed_m_s",
    "step_deg": "step_deg",
    "t_step": "time_s",
    "psi0_deg": "heading_deg",
    "r0_deg_s": "yaw_rate_deg_s",
    "duration": "duration",
    "ts": "ts",
    "substeps": "substeps",
    "dist_t": "time_s",
    "dist_deg": "dist_deg",
    "b_scale": "model_scale",
    "T_scale": "model_scale",
    "rudder_rate_max_deg_s": "rudder_rate_deg_s",
    "servo_lag_s": "servo_lag_s",
    "heading_noise_deg": "noise_deg",
    "rate_noise_deg_s": "noise_deg_s",
    "quantisation_deg": "noise_deg",
    "delay_samples": "delay_samples",
    "sensor_seed": "seed",
}

#: Vehicle-file key -> its range in :data:`LIMITS`, checked by :func:`sptoc.vehicle.parse_vehicle`
#: in SI units (``delta_max`` in deg, ``xG`` in hull lengths: the units of their ranges; every
#: coefficient of (3) in the prime system, ``coefficient_primed``). The rudder servo's entries
#: (``[rudder]`` rate_max, servo_lag: :data:`sptoc.vehicle.SERVO`) have the ranges of the
#: command line's --rudder-rate-max and --servo-lag.
VEHICLE_FIELDS: dict[str, str] = {
    "L": "hull_length",
    "D": "hull_diameter",
    "m": "vehicle_mass",
    "Iz": "yaw_inertia",
    "xG": "cg_offset",
    "rho": "water_density",
    "delta_max": "rudder_limit_deg",
    "u0": "speed_m_s",
    "cruise_volt": "volt",
    "speed_m_s": "speed_m_s",
    "volts": "volt",
    "rate_max": "rudder_rate_deg_s",
    "servo_lag": "servo_lag_s",
}


def check(key: str, value, name: str = ""):
    """``value`` if it lies in ``LIMITS[key]``, else InputError naming ``name`` (the option or
    field; argparse names the option itself, so the CLI leaves it empty), the unit, the range
    and its reason. Integer ranges refuse non-integers."""
    rng = LIMITS[key]
    unit = f" {rng.unit}" if rng.unit else ""
    who = f"{name} " if name else ""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(f"{who}must be a number ({rng.text()}), got {value!r}")
    if rng.integer and not isinstance(value, numbers.Integral):
        raise InputError(f"{who}must be an integer ({rng.text()}), got {value!r}")
    if not math.isfinite(value):
        raise InputError(f"{who}must be a finite number ({rng.text()}), got {value!r}")
    if not rng.contains(value):
        raise InputError(
            f"{name + ' = ' if name else ''}{value:g}{unit} is outside {rng.text()} ({rng.reason})"
        )
    return value


def check_samples(duration: float, ts: float, substeps: int = 1) -> int:
    """The sample count of a run, round(duration / Ts) + 1, refused (with the count) above the
    bounds ``samples`` and ``plant_steps`` of :data:`LIMITS`, before any array is allocated."""
    count = duration / ts + 1.0
    for key, n in (("samples", count), ("plant_steps", count * substeps)):
        rng = LIMITS[key]
        if not n <= rng.hi:
            raise InputError(
                f"the run has {n:.3g} {rng.unit} (duration {duration:g} s / Ts {ts:g} s"
                + (f" x {substeps} substeps" if key == "plant_steps" else "")
                + f"), above the bound of {rng.hi:.0e}: {rng.reason}"
            )
    return int(round(duration / ts)) + 1


__all__ = ["LIMITS", "SCENARIO_FIELDS", "VEHICLE_FIELDS", "Range", "check", "check_samples"]
