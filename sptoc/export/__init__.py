"""A controller's sample step exported as C99 (``sptoc export --lang c``).

Why CasADi's code generator and not SymPy's C printer: the laws are written once in SymPy and
reach the runtime as generated, ops-generic Python (:mod:`sptoc.laws`); a controller's step
composes them (the observer, the soft switch, the units, the wrap of the heading error) in
ops-generic Python too, and that composition exists nowhere in SymPy. Tracing the runtime step
on CasADi SX, as the compiled closed loop already does (:mod:`sptoc.tracing`, with the same
lifting of the numbers, :mod:`sptoc.lifting`), keeps the laws and their composition the single
source, and prints C with the one C printer the project uses, CasADi's ``CodeGenerator``. SymPy's
printer would need the composition re-typed in SymPy (a second source) and would be a second C
printer.

- :mod:`sptoc.export.step`: the traced init and step (:func:`trace_step`);
- :mod:`sptoc.export.c`: the header and source text;
- :mod:`sptoc.export.native`: compile (:mod:`sptoc.ccompiler`, the flags of the compiled
  closed loop), call through ctypes.

:func:`design_controller` builds a controller for a vehicle as a simulation would (its Nomoto
K0, T0 (38) at the vehicle's u0, its rudder limit, Ts); :func:`export_c` gives its files' texts.
"""

from __future__ import annotations

from dataclasses import dataclass

from sptoc.controllers import Controller
from sptoc.errors import InputError
from sptoc.export.c import c_sources, prefix_of
from sptoc.export.step import TracedStep, trace_step
from sptoc.registry import ALL_CONTROLLERS, PEERS
from sptoc.runsetup import build
from sptoc.scenarios import Scenario
from sptoc.units import deg
from sptoc.vehicle import Vehicle, load_vehicle

LANGUAGES = ("c",)


def design_controller(
    name: str, vehicle: str, ts: float = 1e-3, self_tuning: bool = False
) -> tuple[Controller, Vehicle]:
    """A controller designed for a vehicle at its cruising speed, as a simulation designs it.

    Parameters
    ----------
    name : str
        A registered controller name.
    vehicle : str
        A bundled vehicle name or the path of a vehicle TOML file.
    ts : float
        The sample time (s).
    self_tuning : bool
        Schedule b~, T~, kp, kd (29) and r_max (36) on the measured surge speed.

    Returns
    -------
    controller : Controller
        Designed with the vehicle's Nomoto K0, T0 (38) at its u0, its rudder limit and ``ts``.
    vehicle : Vehicle
        The loaded vehicle.

    Raises
    ------
    InputError
        For an unknown controller or vehicle, a sample time out of range, or a peer of
        :data:`sptoc.registry.PEERS` (the NMPC calls an optimiser from Python each sample: it has
        no step to export), before any work.
    """
    if name in PEERS:
        raise InputError(
            f"controller {name!r} runs on the reference path only (an optimiser called from "
            f"Python): it has no step to export; choose one of: "
            + ", ".join(n for n in ALL_CONTROLLERS if n not in PEERS)
        )
    veh = load_vehicle(vehicle)
    sc = Scenario(
        name=f"export-{name}",
        plant="nomoto",
        controller=name,
        vehicle=vehicle,
        speed_m_s=veh.u0,
        ts=ts,
        self_tuning=self_tuning,
    )
    su = build(sc)
    return su.controller, su.vehicle


def about(controller: Controller, vehicle: Vehicle) -> list[str]:
    """The lines of the exported files' head comment: what the step was designed for.

    Parameters
    ----------
    controller : Controller
        The designed controller (its ``design``).
    vehicle : Vehicle
        The vehicle it was designed for.

    Returns
    -------
    list of str
        The vehicle, u0, K0, T0 (38), delta_max, Ts, self-tuning and the controller's units.
    """
    d = controller.design
    where = f" ({vehicle.path})" if vehicle.path else ""
    return [
        f"Designed for the vehicle {vehicle.name}{where} at u0 = {d.u0!r} m/s:",
        f"K0 = {d.K0!r} 1/s, T0 = {d.T0!r} s (Nomoto (38)), delta_max = "
        f"{deg(d.delta_max):.12g} deg,",
        f"Ts = {d.ts!r} s, self-tuning {'on' if d.self_tuning else 'off'}, controller units "
        f"{d.readings.controller_units}.",
    ]


@dataclass(frozen=True)
class CExport:
    """The C export of one controller: its traced step and the files' texts by name."""

    traced: TracedStep
    files: dict[str, str]


def export_c(controller: Controller, vehicle: Vehicle) -> CExport:
    """The C export of a controller's step.

    Parameters
    ----------
    controller : Controller
        The designed controller (:func:`design_controller`).
    vehicle : Vehicle
        The vehicle it was designed for (named in the head comment).

    Returns
    -------
    CExport
        The traced step and the texts of ``<prefix>.h`` and ``<prefix>.c`` (the caller writes
        them).
    """
    tr = trace_step(controller)
    return CExport(tr, c_sources(tr, about(controller, vehicle)))


__all__ = [
    "LANGUAGES",
    "CExport",
    "TracedStep",
    "about",
    "design_controller",
    "export_c",
    "prefix_of",
    "trace_step",
]
