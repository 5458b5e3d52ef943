"""The rudder protocol: what a rudder model decides in the minimum-time OCP.

:class:`Rudder` names every question on which the rudder models differ; a rudder module
(:mod:`~sptoc.verify.rudders.ideal`, :mod:`~sptoc.verify.rudders.rate`,
:mod:`~sptoc.verify.rudders.lag`) answers them for its rudder. The defaults here are those of a
rudder without the feature asked about (no command arcs, no bound arcs, no mixed constraint, no
other reading of the arcs, no checks of its own); the methods without a default raise
NotImplementedError. :func:`with_rudder_state` appends the rudder to a model's state, the one
construction the rudders that are a state share.

The arcs (:class:`sptoc.verify.multiphase.Arc`) and phases (:class:`sptoc.verify.phases.Phase`)
are the rudder-neutral records: a *bang* arc holds the control at sign * u_max, a *bound* arc
(``Arc.bound``, ``Phase.hold``) holds something at sign * delta_max, and the rudder says what
(:meth:`Rudder.hold_control`: the rudder angle of a rate-limited rudder, the command of a lagged
one).
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from sptoc.errors import InputError

if TYPE_CHECKING:
    import casadi as ca

    from sptoc.verify.certificate import Check, Evaluated
    from sptoc.verify.model import HeadingModel
    from sptoc.verify.multiphase import Arc
    from sptoc.verify.phases import Phase, Trajectory


class Rudder:
    """A rudder model: its states, bounds, controls, guesses, arcs, checks and error bounds.

    Subclasses are frozen dataclasses of the rudder's parameters (SI units: rad, rad/s, s);
    one is attached to a model by :meth:`attach` and held in ``HeadingModel.steering``.
    """

    #: whether the rudder angle is the model's last state (else the control is the rudder)
    has_state: bool = True
    #: on a model with command arcs: the dynamics under the command itself, f_command(x,
    #: delta_c), integrated on the intervals :meth:`commanded` marks; else None
    f_command: ca.Function | None = None
    #: why the switching-time solver (:mod:`sptoc.verify.structured`) does not pose this
    #: rudder's arcs, or None where it does
    switching_time_refusal: str | None = None

    # -- the model ----------------------------------------------------------------------------

    def attach(self, model: HeadingModel) -> HeadingModel:
        """``model`` (the ideal rudder) with this rudder; InputError on a rudder the OCP cannot
        solve with or a model that has a rudder state already."""
        raise NotImplementedError

    def u_max(self, model: HeadingModel) -> float:
        """The bound of the model's control (rad or rad/s)."""
        raise NotImplementedError

    def lag_step(self, model: HeadingModel) -> float:
        """The largest RK4 step where the rudder follows a held command (s): ``model.max_step``
        without a lag."""
        return model.max_step

    # -- the direct method (sptoc.verify.ocp) -------------------------------------------------

    def starts(self, model: HeadingModel) -> tuple:
        """The initial guesses of the direct method, as callables returning a guess (a
        :class:`~sptoc.verify.guesses.BangBang` or :class:`~sptoc.verify.guesses.RampedBangBang`),
        in order: the next is tried when the solve from one raises SolverFailed."""
        raise NotImplementedError

    def rest_arcs(self, model: HeadingModel) -> list[tuple[float, float | None, float]]:
        """The arcs of the first of :meth:`starts` for the rest metric, as the switching-time
        solver's structure (:func:`sptoc.verify.structured.from_guess`): (control, hold or None,
        duration in s) per arc. InputError where the solver does not pose the guess."""
        raise NotImplementedError

    def sweep_time(self, model: HeadingModel) -> float:
        """The time the rudder takes from one bound to the other (s): 0 when it jumps."""
        return 0.0

    def free_substeps(self, model: HeadingModel, duration: float, intervals: int) -> int:
        """RK4 substeps of a free phase of the direct method."""
        return 1

    # -- the transcription (sptoc.verify.phases) ----------------------------------------------

    def commanded(self, phases: tuple[Phase, ...], phase_of: np.ndarray) -> np.ndarray:
        """Per interval: whether it integrates :attr:`f_command`."""
        return np.zeros(len(phase_of), dtype=bool)

    def node_bounds(self, model, phases, first, lbz, ubz, scale) -> None:
        """The rudder state's node bounds (``lbz``, ``ubz``: scaled, (nx, nodes), in place;
        ``first``: the first node of each phase)."""

    def n_mixed(self, phases: tuple[Phase, ...]) -> int:
        """The number of mixed state-control constraint rows, each in [-1, 1]."""
        return 0

    def mixed_rows(self, model: HeadingModel, X, U, free: np.ndarray):
        """The :meth:`n_mixed` rows (CasADi MX) of the states X (nx, nodes), controls U
        (1, intervals) and the free intervals' mask."""
        raise NotImplementedError

    # -- the refinement (sptoc.verify.multiphase) ---------------------------------------------

    def held_signs(self, model: HeadingModel, traj: Trajectory, idx: np.ndarray, u: np.ndarray):
        """Per interval ``idx`` of a direct solution (control over u_max ``u``): the sign of the
        bound arc it lies on, or None."""
        return [None] * len(u)

    def hold_control(self, model: HeadingModel, sign: float) -> float:
        """The control of a bound arc of side ``sign``."""
        raise NotImplementedError

    def interval_step(self, model: HeadingModel, held: bool) -> float:
        """The largest RK4 step of an interval of the refinement (``held``: on a bound arc)."""
        return model.max_step

    def other_readings(self) -> tuple:
        """Other readings of a direct solution's arcs, ``reading(model, arcs) -> arcs or
        None``, tried in turn when the refinement of the first reading has no solution."""
        return ()

    # -- the certificate (sptoc.verify.certificate) -------------------------------------------

    def switch_signal(self, u: np.ndarray) -> np.ndarray:
        """What changes at a sharp switch of the control ``u`` (per interval)."""
        return u

    def switching_scope(self, ev: Evaluated) -> np.ndarray:
        """The intervals over which max |sigma| is taken (sigma vanishes on a held rudder)."""
        return ev.counted & ~ev.hold

    def checks(self, ev: Evaluated) -> dict[str, Check]:
        """The rudder's own certificate checks."""
        return {}

    # -- the optimum's report and error bounds (sptoc.verify.optimum) -------------------------

    def switch_times(self, found: list[Arc]) -> list[float]:
        """The switch times reported for the arcs of an optimum."""
        raise NotImplementedError

    def describe(self, signs: str) -> str:
        """The method text of the arcs whose labels are ``signs`` (space-separated)."""
        raise NotImplementedError

    def arc_json(self, model: HeadingModel, a: Arc) -> dict:
        """One arc's JSON keys (its times are added by the caller)."""
        raise NotImplementedError

    def closed_form(self, model: HeadingModel, metric: str) -> tuple[list[float], float] | None:
        """(switch times, optimal time) of the Nomoto plant's closed form of ``metric``
        (``rest`` or ``adjusting``), or None where there is none."""
        raise NotImplementedError

    def direct_bound(
        self, model: HeadingModel, found: list[Arc], h: float, T: float
    ) -> tuple[float, str]:
        """(bound, formula) of the direct solution's excess over the refined one: ``found`` the
        refined arcs, h = t_f / N, T the Nomoto time constant."""
        raise NotImplementedError

    # -- the simulator replay (sptoc.verify.replay) -------------------------------------------

    def check_replay(self) -> None:
        """InputError unless the simulator can be replayed with this rudder's command."""
        raise InputError("the simulator replay is for an optimum with a servo lag")

    def replay_command(self, model: HeadingModel, u: float, held: bool) -> float:
        """The command the simulator holds over an interval of control ``u`` (``held``: one
        that integrates :attr:`f_command`)."""
        raise NotImplementedError


def with_rudder_state(model: HeadingModel, f, rudder: Rudder, params: dict) -> HeadingModel:
    """``model`` with the rudder delta as its last state: right-hand side ``f`` of (x, u),
    delta = 0 at the start and among the rest states, ``params`` added to its parameters,
    ``steering`` the ``rudder``, and the smoothed twin (when ``model`` has one) the twin with
    the same rudder attached."""
    n = model.nx
    smoothed = None
    if model.smoothed is not None:

        def smoothed(widths: np.ndarray) -> HeadingModel:
            return rudder.attach(model.smoothed(np.asarray(widths)[:n]))

    return replace(
        model,
        state_names=(*model.state_names, "delta"),
        f=f,
        x0=np.append(model.x0, 0.0),
        rest=(*model.rest, n),
        params={**model.params, **params},
        smoothed=smoothed,
        f_of=None,
        steering=rudder,
    )


def check(ok: bool, message: str) -> None:
    """InputError(message) unless ``ok``."""
    if not ok:
        raise InputError(message)
