"""Scenarios: a closed-loop run as data, and the paper's cases of Section IV by name.

A :class:`Scenario` fixes the plant, the controller, the propeller voltage, the setpoint change
(``psi_d = psi0 + step`` from ``t_step``), the sea disturbance, the parameter perturbation of the
controller's model and the readings. Angles are in degrees here (as the paper states them; the
simulator converts them once), times in seconds.

A paper case that compares several runs (Fig. 12's +-30 %, Fig. 15's 10/20/30 %, the 1 V and 5 V
of Fig. 13, MC-ADRC beside SPTOC in Figs. 14, 16, 17) is ONE scenario plus a ``sweep``: a tuple of
override dicts, one per run (``{}`` = the scenario itself). :meth:`Scenario.runs` expands it;
``simulate`` runs a single scenario (the sweep is ignored there).

Durations: the step is at 100 s (50 s for TOC) as in the paper, and a run with the disturbance
ends 50 s after its onset at 150 s (MC-RESO settles its estimate in a few seconds); the TOC run
ends 10 s after the step. Ts = 1 ms everywhere: the paper states it for the TOC run only, and at
1 ms the slowest case (5 V: T = 0.35 s) still has T/Ts = 350 samples per time constant.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

from sptoc import limits
from sptoc.errors import InputError
from sptoc.paper import paper
from sptoc.readings import PAPER, Readings
from sptoc.registry import PLANTS, controller_entry, lookup
from sptoc.vehicle import Vehicle, load_vehicle

#: The cases of Section IV and the TOC run of Sec. IV-A (sptoc/paper.toml).
CASES, TOC_RUN = paper().cases, paper().toc_nomoto
#: Sec. IV: case 1 runs at the middle voltage (3 V), case 2 at the two outer ones (1 V, 5 V).
LOW_VOLT, CASE1_VOLT, HIGH_VOLT = sorted(CASES.volts)
#: fields that may be None (not given); the others are checked against sptoc.limits always
_OPTIONAL = ("speed_m_s", "rudder_rate_max_deg_s")


@dataclass(frozen=True)
class Scenario:
    name: str = "custom"
    plant: str = "wl3"  # a name of sptoc.registry.PLANTS
    controller: str = "sptoc"  # a name of sptoc.registry.CONTROLLERS (or PEERS)
    vehicle: str | Vehicle = "wl3"  # bundled vehicle name, path to a vehicle TOML file, or record
    volt: float = CASE1_VOLT  # propeller input voltage (V)
    speed_m_s: float | None = None  # overrides the propeller: steady surge speed (m/s)
    step_deg: float = CASES.step_deg  # setpoint change psi_d - psi0 (deg), wrapped to (-180, 180]
    t_step: float = 0.0  # time of the setpoint change (s)
    psi0_deg: float = 0.0  # initial heading (deg)
    r0_deg_s: float = 0.0  # initial yaw rate (deg/s); the paper's runs start at rest
    duration: float = 30.0  # end of the run (s)
    ts: float = TOC_RUN.ts  # controller sample time (s), Sec. IV-A's; the rudder is held over it
    substeps: int = 1  # RK4 steps of the plant per sample
    disturbance: bool = False  # tau_rd = b (dist_deg) for t >= dist_t (Sec. IV)
    dist_t: float = CASES.dist_t_s
    dist_deg: float = CASES.dist_deg
    b_scale: float = 1.0  # controller's b~ = b_scale b0 (perturbation, Sec. IV-B)
    T_scale: float = 1.0  # controller's T~ = T_scale T0
    self_tuning: bool = False  # schedule the controller on the measured speed (29), (36)
    readings: Readings = PAPER
    rudder_rate_max_deg_s: float | None = None  # rudder rate limit (deg/s); None = none (paper)
    servo_lag_s: float = 0.0  # rudder servo lag T_s (s); 0 = none (paper)
    heading_noise_deg: float = 0.0  # heading noise, standard deviation (deg); 0 = exact
    rate_noise_deg_s: float = 0.0  # yaw-rate noise, standard deviation (deg/s); 0 = exact
    quantisation_deg: float = 0.0  # heading resolution (deg); 0 = exact
    delay_samples: int = 0  # measurement delay (samples)
    sensor_seed: int = 0  # seed of the sensor noise
    sweep: tuple[dict, ...] = ()  # overrides, one dict per run of a multi-run case
    label: str = ""  # what distinguishes this run within its sweep
    description: str = ""

    def with_(self, **overrides) -> Scenario:
        """This scenario with some fields replaced.

        Parameters
        ----------
        **overrides
            Field -> value (not checked: :meth:`check`).

        Returns
        -------
        Scenario
            A new scenario.

        Raises
        ------
        InputError
            A name that is not a field of :class:`Scenario`.
        """
        unknown = sorted(set(overrides) - {f.name for f in fields(self)})
        if unknown:
            raise InputError(f"unknown scenario field {unknown[0]!r}")
        return replace(self, **overrides)

    def runs(self) -> list[Scenario]:
        """The runs of this case: one per sweep entry (``{}`` = this scenario), or just itself.

        Returns
        -------
        list of Scenario
            Each sweep entry's overrides applied, without the sweep, labelled by them
            (``nominal`` for ``{}``); ``[self]`` without a sweep.
        """
        if not self.sweep:
            return [self]
        return [self.with_(sweep=(), label=_label(o), **o) for o in self.sweep]

    def check(self) -> Scenario:
        """Raise InputError on values no run can have: every number outside its range of
        :mod:`sptoc.limits`, a run longer than the bound on samples (the plant-dependent checks
        are in :func:`sptoc.runsetup.build`: the propeller's range and Ts against the plant's
        T).

        Returns
        -------
        Scenario
            ``self``, unchanged.

        Raises
        ------
        InputError
            The first value out of range (the message names the field, the range and its
            reason).
        """
        lookup(PLANTS, "plant", self.plant)
        controller_entry(self.controller)
        for name, key in limits.SCENARIO_FIELDS.items():
            if getattr(self, name) is not None or name not in _OPTIONAL:
                limits.check(key, getattr(self, name), f"scenario {name}")
        step = math.remainder(self.step_deg, 360.0)
        if step == 0.0:
            raise InputError(
                f"the heading step must not be 0 deg (modulo 360), got {self.step_deg!r}"
            )
        if self.duration <= self.t_step:
            raise InputError(
                f"need t_step < duration, got t_step={self.t_step!r} s, "
                f"duration={self.duration!r} s"
            )
        if self.ts > self.duration - self.t_step:
            raise InputError(f"Ts = {self.ts!r} s is longer than the run after the step")
        limits.check_samples(self.duration, self.ts, self.substeps)
        after = int(round(self.duration / self.ts)) - int(round(self.t_step / self.ts))
        if self.delay_samples >= after:
            raise InputError(
                f"delay_samples = {self.delay_samples} is as long as the run after the step "
                f"({after} samples): the controller would never see the response; give a "
                "shorter delay or a longer run"
            )
        return self

    def to_dict(self) -> dict:
        """The run's inputs, JSON-ready (readings as a dict, no sweep).

        Returns
        -------
        dict
            Every field but ``sweep``; ``readings`` as a dict of its fields.
        """
        d = {k: v for k, v in asdict(self).items() if k not in ("sweep", "readings")}
        d["readings"] = asdict(self.readings)
        return d


#: The servo fields of a scenario and the vehicle file's keys that give them.
SERVO_FIELDS = {"rudder_rate_max_deg_s": "rate_max", "servo_lag_s": "servo_lag"}


def with_vehicle_rudder(
    sc: Scenario, given: frozenset[str] = frozenset(), ideal: bool = False
) -> tuple[Scenario, dict]:
    """``sc`` with the vehicle's own rudder servo, and the record of which rudder it runs.

    Each servo field (:data:`SERVO_FIELDS`) keeps the value the command line gave (``given``)
    or the scenario set (a named scenario's non-ideal servo); otherwise it takes the vehicle
    file's ``[rudder]`` entry (:attr:`sptoc.vehicle.Vehicle.rudder_rate_max_deg_s`,
    :attr:`~sptoc.vehicle.Vehicle.servo_lag_s`) unless ``ideal`` asks for the paper's ideal
    rudder; a vehicle without the entry runs the ideal rudder (WL-3: the paper gives none).

    Parameters
    ----------
    sc : Scenario
        The run as the options describe it.
    given : frozenset of str
        The servo fields the command line set (they win over the vehicle file).
    ideal : bool
        The ideal rudder for the fields not given (``--ideal-rudder``).

    Returns
    -------
    tuple of (Scenario, dict)
        The scenario, and ``{"rudder_rate_max_deg_s", "servo_lag_s", "from": {field: "command
        line" | "scenario" | "vehicle file" | "ideal"}}`` (the ``rudder`` record of the JSON).

    Raises
    ------
    InputError
        The vehicle cannot be loaded (unknown name, a bad file, a servo entry out of range).
    """
    ideal_values = {"rudder_rate_max_deg_s": None, "servo_lag_s": 0.0}
    vehicle = load_vehicle(sc.vehicle)
    over, origin = {}, {}
    for name in SERVO_FIELDS:
        own = getattr(vehicle, name)
        if name in given:
            origin[name] = "command line"
        elif getattr(sc, name) != ideal_values[name]:
            origin[name] = "scenario"
        elif not ideal and own != ideal_values[name]:
            over[name], origin[name] = own, "vehicle file"
        else:
            origin[name] = "ideal"
    out = sc.with_(**over) if over else sc
    return out, {**{n: getattr(out, n) for n in SERVO_FIELDS}, "from": origin}


def _label(overrides: dict) -> str:
    if not overrides:
        return "nominal"
    return ", ".join(f"{k}={v}" for k, v in overrides.items())


def _perturbations(*fractions: float) -> tuple[dict, ...]:
    out: list[dict] = [{}]
    for sign in (-1.0, 1.0):
        out += [
            {"b_scale": round(1 + sign * f, 6), "T_scale": round(1 + sign * f, 6)}
            for f in fractions
        ]
    return tuple(out)


#: A run with the disturbance ends this long after its onset; the TOC run this long after its step.
_AFTER_DIST_S, _AFTER_TOC_STEP_S = 50.0, 10.0
_WL3 = Scenario(
    plant="wl3",
    t_step=CASES.step_t_s,
    duration=CASES.dist_t_s + _AFTER_DIST_S,
    disturbance=True,
)
_BESIDE_MCADRC = ({}, {"controller": "mc-adrc"})
_LOW, _HIGH = CASES.perturbation

SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            name="toc-nomoto",
            plant="nomoto",
            controller="toc",
            step_deg=TOC_RUN.step_deg,
            t_step=TOC_RUN.step_t_s,
            duration=TOC_RUN.step_t_s + _AFTER_TOC_STEP_S,
            description="Sec. IV-A, Fig. 11: TOC (17)+(39) on the Nomoto model "
            "(K0, T0 from (38)), 0 -> 30 deg at 50 s, Ts = 1 ms",
        ),
        _WL3.with_(
            name="mcadrc-3v",
            controller="mc-adrc",
            step_deg=CASES.mcadrc_step_deg,
            description="Sec. IV-B case 1, Fig. 12: MC-ADRC on WL-3 at 3 V, 3 deg at 100 s, "
            "disturbance from 150 s, b~ = b0, T~ = T0",
        ),
        _WL3.with_(
            name="mcadrc-perturbed",
            controller="mc-adrc",
            step_deg=CASES.mcadrc_step_deg,
            sweep=({}, {"b_scale": _LOW, "T_scale": _LOW}, {"b_scale": _HIGH, "T_scale": _HIGH}),
            description="Sec. IV-B case 1, Fig. 12: as mcadrc-3v with b~, T~ scaled by 0.7 and 1.3",
        ),
        _WL3.with_(
            name="mcadrc-selftuning",
            controller="mc-adrc",
            step_deg=CASES.mcadrc_step_deg,
            volt=LOW_VOLT,
            self_tuning=True,
            sweep=({"volt": LOW_VOLT}, {"volt": HIGH_VOLT}),
            description="Sec. IV-B case 2, Fig. 13: self-tuning MC-ADRC (29) at 1 V and "
            "5 V, 3 deg step",
        ),
        _WL3.with_(
            name="sptoc-3v",
            controller="sptoc",
            sweep=_BESIDE_MCADRC,
            description="Sec. IV-C case 1, Fig. 14: SPTOC (MC-ADRC beside it) at 3 V, "
            "30 deg at 100 s, disturbance from 150 s",
        ),
        _WL3.with_(
            name="sptoc-perturbed",
            controller="sptoc",
            sweep=_perturbations(0.1, 0.2, 0.3),
            description="Sec. IV-C, Fig. 15: SPTOC at 3 V with b~, T~ perturbed by "
            "+-10/20/30 % (the paper does not give the sign: both are run)",
        ),
        _WL3.with_(
            name="sptoc-1v",
            controller="sptoc",
            volt=LOW_VOLT,
            self_tuning=True,
            sweep=_BESIDE_MCADRC,
            description="Sec. IV-C case 2, Fig. 16: self-tuning SPTOC and MC-ADRC at 1 V, 30 deg",
        ),
        _WL3.with_(
            name="sptoc-5v",
            controller="sptoc",
            volt=HIGH_VOLT,
            self_tuning=True,
            sweep=_BESIDE_MCADRC,
            description="Sec. IV-C case 2, Fig. 17: self-tuning SPTOC and MC-ADRC at 5 V, 30 deg",
        ),
    )
}


#: The Table 8 run at each of its volts (Figs. 14, 16, 17).
_TABLE8_BASE = {SCENARIOS[n].volt: SCENARIOS[n] for n in ("sptoc-1v", "sptoc-3v", "sptoc-5v")}


def table8_scenario(controller: str, volt: float) -> Scenario:
    """The Table 8 run: Fig. 14 (3 V, b~ = b0) or Figs. 16-17 (1 V, 5 V, self-tuning).

    Parameters
    ----------
    controller : str
        A registered controller name (``sptoc.registry``).
    volt : float
        One of Table 8's voltages (1, 3, 5 V).

    Returns
    -------
    Scenario
        The volt's scenario (``sptoc-1v``, ``sptoc-3v``, ``sptoc-5v``) with ``controller``, no
        sweep, named ``table8-<controller>-<volt>v``.

    Raises
    ------
    InputError
        A voltage Table 8 does not have.
    """
    base = _TABLE8_BASE.get(float(volt))
    if base is None:
        have = ", ".join(f"{v:g}" for v in sorted(_TABLE8_BASE))
        raise InputError(f"Table 8 has {have} V, not {volt!r} V")
    return base.with_(
        name=f"table8-{controller}-{volt:g}v",
        controller=controller,
        sweep=(),
        label=f"{controller} {volt:g} V",
    )


def get_scenario(name: str) -> Scenario:
    """A named scenario of Section IV.

    Parameters
    ----------
    name : str
        A key of :data:`SCENARIOS` (``sptoc simulate --list`` names them).

    Returns
    -------
    Scenario
        The scenario, with its sweep.

    Raises
    ------
    InputError
        An unknown name (the message lists the known ones).
    """
    try:
        return SCENARIOS[name]
    except KeyError:
        raise InputError(
            f"unknown scenario {name!r}; choose one of: {', '.join(SCENARIOS)}"
        ) from None


__all__ = [
    "SCENARIOS",
    "Scenario",
    "get_scenario",
    "table8_scenario",
    "with_vehicle_rudder",
]
