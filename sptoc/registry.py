"""The plants and the controllers by name: the one list every user reads.

A scenario names its plant and its controller (``Scenario.plant``, ``Scenario.controller``);
the simulation builds them from here (:func:`make_plant`, :func:`make_controller`), the
scenario's check, the CLI and the optimality gap list the names from here. Adding a plant or a
controller is one line below: its class (with its ``name``) and a one-line description.

Every plant is built by ``cls.from_vehicle(vehicle, volt, readings, speed)``, every controller
by ``cls(design)`` (:class:`sptoc.controllers.Design`).
"""

from __future__ import annotations

from dataclasses import dataclass

from sptoc.controllers import MCADRC, RTOC, SPTOC, SYTOC, TOC, Controller, Design
from sptoc.errors import InputError
from sptoc.plants import NomotoPlant, Plant, WL3Plant
from sptoc.readings import PAPER, Readings


@dataclass(frozen=True)
class Entry:
    """A registered plant or controller: its name (the class's ``name``), class, description."""

    name: str
    cls: type
    description: str

    @property
    def title(self) -> str:
        """How the reports name it: the class's ``title`` if it has one, else the name in
        capitals (the paper's acronyms: TOC, RTOC, MC-ADRC, SPTOC; SYTOC, NMPC beyond it)."""
        return getattr(self.cls, "title", self.name.upper())


def _entries(*pairs: tuple[type, str]) -> dict[str, Entry]:
    return {cls.name: Entry(cls.name, cls, text) for cls, text in pairs}


PLANTS: dict[str, Entry] = _entries(
    (NomotoPlant, "first-order Nomoto model (4), K and T from (38) at the run's speed"),
    (WL3Plant, "WL-3 3-DOF nonlinear model (3), driven by the propeller at the run's voltage"),
)
CONTROLLERS: dict[str, Entry] = _entries(
    (TOC, "time-optimal bang-bang control (17) with the relaxed stop (39), on the true state"),
    (RTOC, "RTOC (30), (31), (33): TOC with an unsaturated slab, on MC-RESO (22) estimates"),
    (MCADRC, "MC-ADRC (23)-(25): compensated PD on MC-RESO (22) estimates"),
    (SPTOC, "SPTOC (34)-(37): the T-S soft switch between the PD and RTOC"),
    (SYTOC, "beyond the paper: TOC on the braking curve of model (3), aimed inside the band"),
)


#: controllers of a higher layer that run on the reference path only (the NMPC peer of
#: :mod:`sptoc.verify.nmpc`, which needs the OCP code): they register themselves when their
#: module is imported, and are kept apart from CONTROLLERS, the ones every loop over "all the
#: controllers" (the gap, the export, the tests) runs on the compiled path
PEERS: dict[str, Entry] = {}


def register(cls: type, description: str) -> None:
    """Add a reference-path-only controller to :data:`PEERS`."""
    PEERS[cls.name] = Entry(cls.name, cls, description)


def controller_entry(name: str) -> Entry:
    """The entry of the controller ``name``: registered here or a registered peer."""
    if name in PEERS and name not in CONTROLLERS:
        return PEERS[name]
    return lookup({**CONTROLLERS, **PEERS}, "controller", name)


def title(name: str) -> str:
    """The display name of the controller ``name`` (:attr:`Entry.title`); a name that is not
    registered (a peer whose module is not loaded) in capitals as well."""
    entry = {**CONTROLLERS, **PEERS}.get(name)
    return name.upper() if entry is None else entry.title


def lookup(registry: dict[str, Entry], kind: str, name: str) -> Entry:
    """The entry of ``name`` (InputError naming the known ones when there is none)."""
    try:
        return registry[name]
    except KeyError:
        raise InputError(f"unknown {kind} {name!r}; choose one of: {', '.join(registry)}") from None


def make_plant(
    name: str, vehicle, volt: float, readings: Readings = PAPER, speed: float | None = None
) -> Plant:
    """The plant ``name`` of ``vehicle`` at propeller voltage ``volt`` (or the steady ``speed``)."""
    return lookup(PLANTS, "plant", name).cls.from_vehicle(vehicle, volt, readings, speed)


def make_controller(name: str, design: Design) -> Controller:
    """The controller ``name`` built on ``design``."""
    return controller_entry(name).cls(design)
