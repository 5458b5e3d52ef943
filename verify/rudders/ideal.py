"""The paper's ideal rudder: the control is the rudder angle itself, |delta| <= delta_max.

The optimum is bang-bang (H is linear in delta where f is affine in it): arcs of full rudder
+-delta_max, interior arcs where it is not; the switches are the rudder reversals. The initial
guess is the one-switch bang-bang manoeuvre (:func:`sptoc.verify.guesses.bang_bang`); the closed
forms are ``toc_times`` (rest) and :func:`sptoc.verify.adjusting.adjusting` (the 2 % adjusting
time).
"""

from __future__ import annotations

from dataclasses import dataclass

from sptoc.units import deg
from sptoc.verify import adjusting as closed
from sptoc.verify.guesses import bang_bang
from sptoc.verify.multiphase import switches
from sptoc.verify.rudders.base import Rudder

#: the share of the braking arc that each further arc of :meth:`Ideal.rest_arcs` takes (WL-3:
#: the third arc the sway's end condition needs)
GUESS_ARC = 0.1


@dataclass(frozen=True)
class Ideal(Rudder):
    """The rudder as the control (no state, no parameters)."""

    has_state = False

    def u_max(self, model) -> float:
        return model.delta_max

    def starts(self, model) -> tuple:
        return (lambda: bang_bang(model),)

    def rest_arcs(self, model) -> list[tuple[float, None, float]]:
        """The one-switch bang-bang manoeuvre's two arcs and one arc per further end condition
        (psi_e, r and the other rest states: Feldbaum's n - 1 switches), each of the extra ones
        :data:`GUESS_ARC` of the braking arc before it, cut from its end, of the other sign."""
        bb = bang_bang(model)
        s = bb.sign * model.delta_max
        spans = [(s, None, bb.t_s), (-s, None, bb.t_f - bb.t_s)]
        for _ in range(len(model.rest) + 1 - len(spans)):
            cut = GUESS_ARC * spans[-1][2]
            spans[-1] = (spans[-1][0], None, spans[-1][2] - cut)
            spans.append((-spans[-1][0], None, cut))
        return spans

    def switch_times(self, found) -> list[float]:
        return switches(found)

    def describe(self, signs: str) -> str:
        signs = signs.replace(" ", "")
        return f"arcs {signs or '-'} (+/- full rudder, i interior)"

    def arc_json(self, model, a) -> dict:
        """``rudder_deg``: +-delta_max on a bang arc, None on an interior arc."""
        return {"rudder_deg": None if a.sign == 0 else deg(a.sign * model.delta_max)}

    def closed_form(self, model, metric: str):
        if metric == "rest":
            t_switch, t_f = closed.rest_to_rest(model)
            return [t_switch], t_f
        return closed.adjusting(model)

    def direct_bound(self, model, found, h: float, T: float) -> tuple[float, str]:
        """(1 + switches) h^2 / T: each switch smeared over one interval costs O(h^2)."""
        return (1 + len(switches(found))) * h * h / T, ""


#: The ideal rudder, the default of every model.
IDEAL = Ideal()
