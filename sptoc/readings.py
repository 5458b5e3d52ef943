"""The one place where every interpretation the paper leaves open is decided.

The paper (see ``shared/paper/READING-NOTES.md``) does not say, among other things, which unit
the controllers compute in, which variable indexes the rows of Tables 4-5, what an empty cell
means, or how the sea disturbance enters model (3). Each such choice is a field of
:class:`Readings` with its default (the reading this suite takes), and an entry of
:data:`REGISTER` that states what the paper says, the alternatives and the evidence. Code that
depends on a choice takes a ``Readings`` and never decides on its own; the reproduction report
re-runs Table 8 under each alternative and prints how much it moves.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace


@dataclass(frozen=True)
class Readings:
    #: Unit of angles inside the controllers: fal (21), the sat of (30)/(33) and gamma, the
    #: observer's error. "rad" or "deg". Linear parts (PD, Nomoto) do not depend on it.
    controller_units: str = "rad"
    #: Which variable indexes the ROWS of Tables 4-5 ("r_hat" or "psi_e"; the other indexes columns).
    fuzzy_rows: str = "r_hat"
    #: An empty cell of Tables 4-5: "absent" (no rule fires there) or "zero" (a rule with output 0).
    empty_cells: str = "absent"
    #: The fuzzy AND of the two antecedents: "min" or "product".
    fuzzy_and: str = "min"
    #: Outer membership functions NB/PB: "shoulder" (1 beyond the outer peak) or "triangle"
    #: (falling to 0 at the end of the domain +-1).
    outer_mf: str = "shoulder"
    #: Observer error sign of the MC-RESO (22): "stable" (e = r_hat - r_tilde, as in (20)) or
    #: "printed" (e = r_tilde - r_hat, as printed in (22)).
    reso_error_sign: str = "stable"
    #: r_tilde = d psi_s / dt in (20)/(22): "difference" (backward difference of the sampled
    #: heading) or "gyro" (the yaw rate measured directly).
    rate_measurement: str = "difference"
    #: How tau_rd = b~ (-5 deg) enters model (3): "yaw-acceleration" (an extra yaw acceleration
    #: b~ * (-5 deg) in the r equation) or "rudder-offset" (an extra -5 deg on the rudder in all of (3)).
    disturbance: str = "yaw-acceleration"
    #: The rudder term of the surge equation of (3): "delta-squared" (X'_delta u^2 delta^2, drag
    #: even in delta) or "printed" (X'_delta u^2 delta, odd in delta as printed).
    rudder_surge: str = "delta-squared"

    def with_(self, **kw) -> Readings:
        return replace(self, **kw)


CHOICES = {
    "controller_units": ("rad", "deg"),
    "fuzzy_rows": ("r_hat", "psi_e"),
    "empty_cells": ("absent", "zero"),
    "fuzzy_and": ("min", "product"),
    "outer_mf": ("shoulder", "triangle"),
    "reso_error_sign": ("stable", "printed"),
    "rate_measurement": ("difference", "gyro"),
    "disturbance": ("yaw-acceleration", "rudder-offset"),
    "rudder_surge": ("delta-squared", "printed"),
}

PAPER = Readings()


def validate(r: Readings) -> Readings:
    for f in fields(r):
        if getattr(r, f.name) not in CHOICES[f.name]:
            raise ValueError(f"reading {f.name}={getattr(r, f.name)!r} not in {CHOICES[f.name]}")
    return r


def alternatives(base: Readings = PAPER):
    """Yield (field, value, Readings) for every single-field alternative to ``base``."""
    for f in fields(base):
        for value in CHOICES[f.name]:
            if value != getattr(base, f.name):
                yield f.name, value, replace(base, **{f.name: value})


#: What the paper says, the reading taken and why. Filled in with the evidence as it is measured;
#: the reproduction report prints it with the measured sensitivity of Table 8.
REGISTER = {
    "controller_units": {
        "paper": "No unit is given for beta, alpha, sigma (Table 6), gamma (Table 7) or inside fal/sat.",
        "evidence": "",
    },
    "fuzzy_rows": {
        "paper": "The corner cell of Tables 4-5 reads 'omega = psi_e r^' (OCR): which variable indexes the rows is not said.",
        "evidence": "",
    },
    "empty_cells": {
        "paper": "Tables 4-5 have cells with no value ('-', '_').",
        "evidence": "",
    },
    "fuzzy_and": {"paper": "The AND operator of the rules is not stated.", "evidence": ""},
    "outer_mf": {
        "paper": "Fig. 9 (missing) shows the membership functions; the text gives only the peaks "
        "(-0.3,-0.15,0,0.15,0.3) for psi_e and (-0.5,-0.25,0,0.25,0.5) for r^, triangular.",
        "evidence": "",
    },
    "reso_error_sign": {
        "paper": "(20) uses e = r^ - r~ but (22) prints e = r~ - r^ with the same -beta fal(e) terms.",
        "evidence": "",
    },
    "rate_measurement": {
        "paper": "(20)/(22): r~ = d psi_s / dt.",
        "evidence": "",
    },
    "disturbance": {
        "paper": "tau_rd = b~ (-5 deg) for t >= 150 s, in the units of the Nomoto-form yaw acceleration; "
        "how it enters (3) is not stated.",
        "evidence": "Section IV states tau_rd as b~ * (-5 deg), i.e. as the yaw acceleration "
        "of the Nomoto form r_dot = -r/T + b delta + tau_rd. 'yaw-acceleration' enters (3) as "
        "the yaw moment (Iz - rho/2 l^5 N'_rdot) dist_r, exactly the acceleration dist_r in the "
        "yaw-only model (38) the paper's K0, T0 come from (derivations/wl3_model.py, '(3) sea "
        "disturbance'). 'rudder-offset' reads b~ * (-5 deg) as a -5 deg rudder offset, which in "
        "(3) also drives sway and surge.",
    },
    "rudder_surge": {
        "paper": "The surge equation of (3) prints X'_delta u^2 delta, odd in delta.",
        "evidence": "X'_delta = -5.962e-3 < 0 (Table 3): as printed, a rudder angle to one "
        "side brakes and to the other pushes the vehicle forward (+-9.0 N at delta_max, "
        "u0 = 1.04 m/s: half the 18.0 N hull drag), which a passive rudder cannot do; its induced "
        "drag is even in delta. 'delta-squared' gives -3.8 N at either delta_max "
        "(derivations/wl3_model.py, '(3) surge rudder term'). It acts on the surge speed in turns.",
    },
}
