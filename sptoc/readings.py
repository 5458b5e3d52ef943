"""The one place where every interpretation the paper leaves open is decided.

The paper (its OCR readings are in ``docs/reproduction.md``) does not say, among other things, which unit
the controllers compute in, which variable indexes the rows of Tables 4-5, what an empty cell
means, or how the sea disturbance enters model (3). Each such choice is a field of
:class:`Readings` with its default (the reading this suite takes), and an entry of
:data:`REGISTER` that states what the paper says, the alternatives and the evidence. Code that
depends on a choice takes a ``Readings`` and never decides on its own; the reproduction report
re-runs Table 8 under each alternative and prints how much it moves.

A few readings cannot be chosen per run because each one changes the code `sptoc derive`
generates: they are fields of :class:`FixedReadings` (:data:`FIXED`), with the same discipline
(:data:`FIXED_CHOICES`, :data:`FIXED_REGISTER`). The derivations read them when they build the
laws; choosing another value means regenerating ``sptoc/laws/`` (``sptoc derive``), and
``sptoc derive --check`` fails until that is done.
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
    #: The rudder term of the surge equation of (3): "printed" (X'_delta u^2 delta, odd in delta,
    #: as the paper prints and simulated it) or "delta-squared" (X'_delta u^2 delta^2, the
    #: physical form: drag for either sign). The printed form reproduces Table 8 more closely.
    rudder_surge: str = "printed"

    def with_(self, **kw) -> Readings:
        """These readings with some fields replaced.

        Parameters
        ----------
        **kw
            Field -> value (not validated: :func:`validate`).

        Returns
        -------
        Readings
            A new record.
        """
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
    "rudder_surge": ("printed", "delta-squared"),
}

PAPER = Readings()


def validate(r: Readings) -> Readings:
    """``r`` itself when every field holds one of its :data:`CHOICES`.

    Parameters
    ----------
    r : Readings
        The readings of a run.

    Returns
    -------
    Readings
        ``r``, unchanged.

    Raises
    ------
    ValueError
        A field whose value is not among its choices (the message names both).
    """
    for f in fields(r):
        if getattr(r, f.name) not in CHOICES[f.name]:
            raise ValueError(f"reading {f.name}={getattr(r, f.name)!r} not in {CHOICES[f.name]}")
    return r


def alternatives(base: Readings = PAPER):
    """Yield (field, value, Readings) for every single-field alternative to ``base``.

    Parameters
    ----------
    base : Readings
        The readings the alternatives depart from (default the paper's reading, :data:`PAPER`).

    Yields
    ------
    tuple of (str, str, Readings)
        The field's name, its other value, and ``base`` with that one field changed, in the
        order of the fields and of their :data:`CHOICES`.
    """
    for f in fields(base):
        for value in CHOICES[f.name]:
            if value != getattr(base, f.name):
                yield f.name, value, replace(base, **{f.name: value})


#: What the paper says, the reading taken and why. The numbers inside the evidence were measured
#: when each reading was decided, before the surge rudder term was switched to the printed form
#: (they say so); `sptoc reproduce` re-measures Table 8 under every alternative in the current
#: readings and prints those live numbers beside this text.
REGISTER = {
    "controller_units": {
        "paper": "No unit is given for beta, alpha, sigma (Table 6), gamma (Table 7) or inside fal/sat.",
        "evidence": "From the derivations (more may come from the simulations): the RTOC slab "
        "2/gamma is 0.1 rad = 5.7 deg in 'rad' but 0.1 deg in 'deg', and with y_s = "
        "delta_max/gamma the slab sits at sigma in [-0.029, 0.071] rad (straddling l_T) or "
        "[1.15, 1.25] deg (wholly before l_T) (derivations/rtoc.py, eq. (30)). The linear "
        "observer gains and poles are the same in both units, and the Sec. IV-B disturbance "
        "keeps the observer error inside fal's linear region in both (peak 8.2e-4 rad/s vs "
        "0.047 deg/s against sigma1 = 0.05), so 'about 3 s' does not discriminate "
        "(derivations/observer.py). Simulation with rudder_surge = 'delta-squared' (Table 8: 30 deg steps, 20 s after the step, "
        "1/3/5 V): 'rad' gives MC-ADRC 17.06/8.14/4.19 s and SPTOC 15.72/7.45/3.84 s, 'deg' "
        "17.06/8.14/4.18 s and 15.59/7.37/3.81 s (paper 17.96/8.84/4.57 and 15.98/7.7/4.03): "
        "both within 15 %, 'rad' a little closer for SPTOC; MC-ADRC hardly depends on the unit "
        "because its observer error stays in fal's linear band. What discriminates is the rudder: "
        "in 'deg' the 0.1 deg slab makes the RTOC nearly bang-bang and the SPTOC rudder jumps by "
        "up to 1.0/2.2/4.0 deg within one 1 ms sample at 1/3/5 V, against 0.10/0.05/0.12 deg in "
        "'rad' (tests/test_simulation.py::test_controller_units_reading_evidence); PTOC exists "
        "to remove TOC's chattering and the paper calls the control signals smooth. "
        "Reading: 'rad'.",
    },
    "fuzzy_rows": {
        "paper": "The corner cell of Tables 4-5 reads 'omega = psi_e r^' (OCR): which variable indexes the rows is not said.",
        "evidence": "Simulation with rudder_surge = 'delta-squared' (SPTOC, the 30 deg steps of Table 8): with rows = r_hat a "
        "positive step starts in the cell (r_hat Z, psi_e PB) = (PD 0, RT 1), pure RTOC far "
        "from the target, and every sample of the 1/3/5 V step responses fires only cells that "
        "both tables define ((Z,PB) -> (PS,PB), (PB,PB) -> (PB,PS) -> (PS,PS), (PS,Z) -> "
        "(Z,PS), (Z,Z)); with rows = psi_e the start cell (PB, Z) is empty in both tables, so no "
        "rule defines the first sample (the guard of sptoc/fuzzy.py takes RTOC). Table 8 barely "
        "moves: SPTOC 15.74/7.44/3.84 s with rows = psi_e against 15.72/7.45/3.84 s (the blend "
        "only acts within the last degree of the approach). The tables are not point-symmetric: "
        "with rows = r_hat, Table 4 has PD 1 at (NB, Z) while (PB, Z) is empty, so a -30 deg "
        "step is not the mirror of +30 deg (7.33 s against 7.45 s at 3 V), the trajectories "
        "separating exactly when (NB, Z) first fires (tests/test_simulation.py); with rows = "
        "psi_e SPTOC is mirror-symmetric on these steps. Reading: 'r_hat' (a defined start; "
        "the paper shows positive steps only).",
    },
    "empty_cells": {
        "paper": "Tables 4-5 have cells with no value ('-', '_').",
        "evidence": "Simulation with rudder_surge = 'delta-squared': with rows = r_hat no empty cell fires on any step response of "
        "Sec. IV (0 of 20001 samples of the 3 V step), so 'absent' and 'zero' give the same "
        "Table 8 (SPTOC 15.72/7.45/3.84 s). 'absent' keeps wtaver over the rules the tables "
        "define; where no rule fires at all (0/0) the runtime takes RTOC alone, (omega_PD, "
        "omega_RT) = (0, 1): the empty cells lie where the state moves away from the target or "
        "races through it, RTOC's far field (sptoc/fuzzy.py).",
    },
    "fuzzy_and": {
        "paper": "The AND operator of the rules is not stated.",
        "evidence": "Simulation with rudder_surge = 'delta-squared': 'product' leaves Table 8 unchanged to 0.01 s (SPTOC "
        "15.72/7.45/3.84 s): at most two neighbouring terms of each input are nonzero and in the "
        "cells visited omega_PD + omega_RT = 1, so the AND only reshapes the blend near the "
        "target (largest change of omega_PD 0.07 at 3 V). Reading: 'min', the Mamdani "
        "antecedent the paper says its T-S rules share (Sec. III-C).",
    },
    "outer_mf": {
        "paper": "Fig. 9 (missing) shows the membership functions; the text gives only the peaks "
        "(-0.3,-0.15,0,0.15,0.3) for psi_e and (-0.5,-0.25,0,0.25,0.5) for r^, triangular.",
        "evidence": "Simulation with rudder_surge = 'delta-squared': 'triangle' gives the same Table 8 (SPTOC 15.72/7.45/3.84 s): the "
        "outer region is reached only far from the target, where every firing rule has "
        "omega_RT = 1. With 'triangle' NB and PB vanish at -1 and +1, so at the start of every "
        "step (psi_e/psi_e0 = 1) no psi_e term fires and only the 0/0 guard decides; "
        "'shoulder' keeps a defined rule there. Reading: 'shoulder'.",
    },
    "reso_error_sign": {
        "paper": "(20) uses e = r^ - r~ but (22) prints e = r~ - r^ with the same -beta fal(e) terms.",
        "evidence": "derivations/observer.py, eq. (22): in fal's linear region the estimation "
        "error of the printed (22) has the characteristic polynomial s^2 - (l1 - 1/T~)s - l2, "
        "l_i = beta_i sigma_i^(alpha_i-1): a real positive root for every beta2 > 0 (Table 6 gains: "
        "poles -0.547 and +25.94 1/s). With e = r^ - r~ (as in (20)): s^2 + (l1 + 1/T~)s + l2, "
        "poles -27.76 and -0.511 1/s, whose slow pole makes f^ reach 80 % of a disturbance step in "
        "3.2 s, matching 'about 3 s' (Sec. IV-B). 'printed' diverges. Simulation with rudder_surge = 'delta-squared': with "
        "'printed' no Table 8 run settles (the estimates diverge; at 5 V the heading runs away "
        "by 180 deg).",
    },
    "rate_measurement": {
        "paper": "(20)/(22): r~ = d psi_s / dt.",
        "evidence": "Simulation with rudder_surge = 'delta-squared': the backward difference of the heading sampled at Ts = 1 ms "
        "and the plant's yaw rate give Table 8 within 0.001 s (MC-ADRC 17.064 vs 17.063 s at "
        "1 V); "
        "the difference lags the rate by Ts/2. Reading: 'difference', as (20)/(22) write it.",
    },
    "disturbance": {
        "paper": "tau_rd = b~ (-5 deg) for t >= 150 s, in the units of the Nomoto-form yaw acceleration; "
        "how it enters (3) is not stated.",
        "evidence": "Section IV states tau_rd as b~ * (-5 deg), i.e. as the yaw acceleration "
        "of the Nomoto form r_dot = -r/T + b delta + tau_rd. 'yaw-acceleration' enters (3) as "
        "the yaw moment (Iz - rho/2 l^5 N'_rdot) dist_r, exactly the acceleration dist_r in the "
        "yaw-only model (38) the paper's K0, T0 come from (derivations/wl3_model.py, '(3) sea "
        "disturbance'). 'rudder-offset' reads b~ * (-5 deg) as a -5 deg rudder offset, which in "
        "(3) also drives sway and surge. Simulation with rudder_surge = 'delta-squared' (3 V, onset at 150 s): with "
        "'yaw-acceleration' f^ reaches 90 % of its new level 2.5 s after the onset (MC-ADRC and "
        "SPTOC), matching 'about 3 s' (Sec. IV-B); with 'rudder-offset' 4.5 s. Peak heading "
        "deviation 0.124 vs 0.138 deg (MC-ADRC), 0.036 vs 0.038 deg (SPTOC). Table 8 (steps "
        "measured before the onset) does not depend on it.",
    },
    "rudder_surge": {
        "paper": "The surge equation of (3) prints X'_delta u^2 delta, odd in delta.",
        "evidence": "X'_delta = -5.962e-3 < 0 (Table 3): as printed, a rudder angle to one "
        "side brakes and to the other pushes the vehicle forward (+-9.0 N at delta_max, "
        "u0 = 1.04 m/s: half the 18.0 N hull drag), which a passive rudder cannot do; its induced "
        "drag is even in delta. 'delta-squared' gives -3.8 N at either delta_max "
        "(derivations/wl3_model.py, '(3) surge rudder term'). It acts on the surge speed in "
        "turns. Simulation with rudder_surge = 'delta-squared': with 'printed' Table 8 moves toward the paper (MC-ADRC "
        "17.96/8.33/4.42 s, SPTOC 16.57/7.73/4.04 s, against 17.06/8.14/4.19 and "
        "15.72/7.45/3.84 s with 'delta-squared'; paper 17.96/8.84/4.57 and 15.98/7.7/4.03): the "
        "odd term brakes a positive turn harder. Both readings are within 15 % case by case; the sum "
        "of the six relative differences is 13 % printed against 31 % with delta-squared, so the "
        "reproduction takes the model as printed (the one the paper simulated). 'printed' makes a "
        "negative step differ from a positive one; choose 'delta-squared' for physical studies.",
    },
}


@dataclass(frozen=True)
class FixedReadings:
    """Readings fixed when the laws are derived (``sptoc derive``), not per run."""

    #: What X'_uu multiplies in the surge equation of (3): "u|u|" (the X'_{u|u|} of Table 2,
    #: drag against the motion either way) or "u^2" (as (3) prints).
    surge_drag: str = "u|u|"
    #: b0 in the self-tuning law (29): "K0/T0" (Sec. IV: b0 = K0/T0 = 0.28) or "K0/(T0 u0^2)"
    #: (the definition printed after (19)).
    b0: str = "K0/T0"
    #: The heading offset y_s of RTOC (30)-(31): "printed" (y_s = delta_max/gamma, so the law
    #: jumps at r = 0) or "unit" (y_s = 1/gamma, the slab's inner edge on l_T).
    rtoc_offset: str = "printed"
    #: The stop box of the relaxed TOC (39): "absolute" (|psi_e| <= psi_tol and |r| <= r_tol) or
    #: "printed" (psi_e <= psi_tol and r <= r_tol).
    stop_box: str = "absolute"
    #: The limit of the outer sat of the compensation (23), (33), (34): "delta_max" (the rudder
    #: limit) or "unit" (1, as the sat of (30)).
    compensation_limit: str = "delta_max"


FIXED = FixedReadings()

FIXED_CHOICES = {
    "surge_drag": ("u|u|", "u^2"),
    "b0": ("K0/T0", "K0/(T0 u0^2)"),
    "rtoc_offset": ("printed", "unit"),
    "stop_box": ("absolute", "printed"),
    "compensation_limit": ("delta_max", "unit"),
}

#: What the paper says, the reading taken, the evidence, and why it is fixed at derivation time
#: (``fixed``: what in the generated code would differ).
FIXED_REGISTER = {
    "surge_drag": {
        "paper": "(3) prints X'_uu u^2; Table 2 names the coefficient X'_{u|u|}.",
        "evidence": "The two are identical for u >= 0, every case of the paper, so the choice "
        "changes no result; u|u| keeps the drag opposing the motion if the model is ever run "
        "astern (derivations/wl3_model.py, '(3) surge drag').",
        "fixed": "The drag term is inside the generated wl3_rhs and straight_thrust (u*|u| or "
        "u**2); no argument carries it.",
    },
    "b0": {
        "paper": "(19) defines b0 = K0/(T0 u0^2); (29) uses b~ = b0 (u/u0)^2 and Sec. IV states "
        "b0 = K0/T0 = 0.28.",
        "evidence": "(29) equals (19) only with b0 = K0/T0; with the b0 printed after (19) it is "
        "wrong by the factor u0^2 (K0/T0 = 0.2791, K0/(T0 u0^2) = 0.2581 at u0 = 1.04 m/s), and "
        "Sec. IV's own number is K0/T0 = 0.28 (derivations/scaling.py, eq. (29)).",
        "fixed": "The generated self_tuning writes b~ = b0 (u/u0)^2 and kp = kp_bar/(b0 T0^2); "
        "with the other b0 they would be b0 u^2 and kp_bar/(b0 u0^2 T0^2).",
    },
    "rtoc_offset": {
        "paper": "(31): y_s = delta_max/gamma, inside delta_max sat[gamma (f_s(r) + psi_e)] (30).",
        "evidence": "As printed, gamma y_s = delta_max compares an angle with the limit 1 of sat: "
        "the argument of sat jumps by 2 delta_max at r = 0 and the slab's inner edge lies on the "
        "time-optimal curve only if y_s = 1/gamma. The paper prints delta_max/gamma twice and "
        "gives no other hint, so the law is taken as printed; Readings.controller_units then "
        "decides where the slab sits (derivations/rtoc.py, eq. (30)).",
        "fixed": "y_s is inside the generated f_s and the (30)/(33) laws (delta_max/gamma or "
        "1/gamma).",
    },
    "stop_box": {
        "paper": "(39): delta_TC = 0 if psi_e <= 5e-3 deg & r <= 5e-9 deg/s.",
        "evidence": "Without absolute values every state with psi_e <= 5e-3 deg and r <= 5e-9 "
        "deg/s stops the rudder, the whole half-plane of negative errors at rest included, so a "
        "negative step would never start; the box around the origin needs |psi_e|, |r| "
        "(derivations/toc.py, eq. (39)).",
        "fixed": "The condition is inside the generated toc_rudder (ops.fabs or not).",
    },
    "compensation_limit": {
        "paper": "(23), (33), (34): delta = sat(u - f^/b~), sat not defined there; the sat of (30) "
        "is the unit one, scaled by delta_max.",
        "evidence": "The output is the rudder angle, bounded by delta_max = 24 deg (Sec. IV); a "
        "unit sat would allow 1 rad = 57 deg in radians and 1 deg in degrees "
        "(derivations/scaling.py, derivations/rtoc.py, eq. (33)).",
        "fixed": "The limit is inside the generated compensated_rudder and the (33) law.",
    },
}
