"""The plants and the controllers by name: the one list every user reads.

A scenario names its plant and its controller (``Scenario.plant``, ``Scenario.controller``);
the simulation builds them from here (:func:`make_plant`, :func:`make_controller`), the
scenario's check, the CLI, the optimality gap, the Monte-Carlo study and the C export list the
names from here. Adding a plant or a controller is one line below: its name, the module and the
class that implement it, and a one-line description.

Every entry names its class by (module path, class name) and imports it on first use
(:attr:`Entry.cls`), so the set of names is the same wherever it is read, whatever has been
imported before, and listing the names imports no controller: nothing registers itself by
being imported. The peers (:data:`PEERS`) live in a higher layer (the NMPC peer needs the OCP
code of :mod:`sptoc.verify`); naming them here is the one reference from this layer to a higher
one, and it is loaded only when a run builds the peer.

Every plant is built by ``cls.from_vehicle(vehicle, volt, readings, speed)``, every controller
by ``cls(design)`` (:class:`sptoc.controllers.Design`).

A controller name that is not registered here may name a plug-in (:mod:`sptoc.plugins`: a
``FILE.py:Class``, a ``module:Class`` or an entry point of the ``sptoc.controllers`` group);
:func:`controller_entry` resolves it to a :class:`PluginEntry`, whose name is the spec itself.
"""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

from sptoc import plugins
from sptoc.errors import InputError
from sptoc.readings import PAPER, Readings

if TYPE_CHECKING:
    from sptoc.controllers import Controller, Design
    from sptoc.plants import Plant


@functools.cache
def _load(module: str, attr: str) -> type:
    return getattr(importlib.import_module(module), attr)


@dataclass(frozen=True)
class Entry:
    """A registered plant or controller: its name (the class's ``name``), where its class is
    (``module``, ``attr``) and its one-line description."""

    name: str
    module: str
    attr: str
    description: str

    @property
    def cls(self) -> type:
        """The class, imported on first use (an import error propagates: never skipped)."""
        return _load(self.module, self.attr)

    @property
    def title(self) -> str:
        """How the reports name it: the name in capitals (the paper's acronyms: TOC, RTOC,
        MC-ADRC, SPTOC; SYTOC, NMPC beyond it)."""
        return self.name.upper()


@dataclass(frozen=True)
class PluginEntry(Entry):
    """A controller plug-in (:mod:`sptoc.plugins`): ``name`` is its spec, ``source`` where its
    class is; the class is imported and probed on first use."""

    source: plugins.Source | None = None

    @property
    def cls(self) -> type:
        """The class, imported and probed once per process (InputError naming the plug-in)."""
        return plugins.load(self.source)

    @property
    def title(self) -> str:
        """How the reports name it: its spec as given."""
        return self.name


def _entries(*rows: tuple[str, str, str, str]) -> dict[str, Entry]:
    return {name: Entry(name, module, attr, text) for name, module, attr, text in rows}


PLANTS: dict[str, Entry] = _entries(
    (
        "nomoto",
        "sptoc.plants",
        "NomotoPlant",
        "first-order Nomoto model (4), K and T from (38) at the run's speed",
    ),
    (
        "wl3",
        "sptoc.plants",
        "WL3Plant",
        "WL-3 3-DOF nonlinear model (3), driven by the propeller at the run's voltage",
    ),
)
#: the controllers every loop over "all the controllers" runs (the gap, the Monte-Carlo study,
#: the export, the tests), on the compiled path
CONTROLLERS: dict[str, Entry] = _entries(
    (
        "toc",
        "sptoc.controllers.toc",
        "TOC",
        "time-optimal bang-bang control (17) with the relaxed stop (39), on the true state",
    ),
    (
        "rtoc",
        "sptoc.controllers.rtoc",
        "RTOC",
        "RTOC (30), (31), (33): TOC with an unsaturated slab, on MC-RESO (22) estimates",
    ),
    (
        "mc-adrc",
        "sptoc.controllers.mcadrc",
        "MCADRC",
        "MC-ADRC (23)-(25): compensated PD on MC-RESO (22) estimates",
    ),
    (
        "sptoc",
        "sptoc.controllers.sptoc",
        "SPTOC",
        "SPTOC (34)-(37): the T-S soft switch between the PD and RTOC",
    ),
    (
        "sytoc",
        "sptoc.controllers.sytoc",
        "SYTOC",
        "beyond the paper: TOC on the braking curve of model (3), aimed inside the band",
    ),
)
#: controllers of a higher layer that run on the reference path only (``traceable = False``):
#: a scenario may name them, the loops over :data:`CONTROLLERS` leave them out
PEERS: dict[str, Entry] = _entries(
    (
        "nmpc",
        "sptoc.verify.nmpc",
        "NMPC",
        "minimum-time NMPC: the adjusting-time OCP on (3) re-solved online (reference path)",
    ),
)
#: controllers on trial: on the compiled path, named by a scenario, a map's --controllers or the
#: export, but not in the loops over :data:`CONTROLLERS` (the defaults) until they are measured
TRIALS: dict[str, Entry] = _entries(
    (
        "ratetoc",
        "sptoc.controllers.ratetoc",
        "RATETOC",
        "beyond the paper: SYTOC braking on the braking curve of the rate-limited rudder it has",
    ),
)
#: every name a scenario may give as its controller
ALL_CONTROLLERS: dict[str, Entry] = {**CONTROLLERS, **TRIALS, **PEERS}


def controller_entry(name: str) -> Entry:
    """The entry of the controller ``name``: a shipped one, or a plug-in's.

    Parameters
    ----------
    name : str
        A name of :data:`CONTROLLERS` or :data:`PEERS` (always the shipped controller), or a
        plug-in spec (:mod:`sptoc.plugins`).

    Returns
    -------
    Entry
        The shipped entry, or a :class:`PluginEntry` whose class is loaded and probed here.

    Raises
    ------
    InputError
        When no controller has that name (the message lists the known ones), or the plug-in
        cannot be loaded or fails the quick probe (the message names it and the cause).
    """
    entry = ALL_CONTROLLERS.get(name)
    if entry is not None:
        return entry
    return _plugin_entry(name)


@functools.cache
def _plugin_entry(spec: str) -> PluginEntry:
    source = plugins.resolve(spec, ALL_CONTROLLERS)
    entry = PluginEntry(spec, source.module, source.attr, source.description, source)
    entry.cls  # noqa: B018 (loaded and probed now: bad input fails before any run)
    return entry


def plugin_rows() -> dict[str, str]:
    """The installed plug-ins (entry points of :data:`sptoc.plugins.GROUP`) for ``--list``.

    Returns
    -------
    dict
        Name -> its description (where it comes from), or why it is refused (named like a
        shipped controller, or not ``module:Class``). Nothing is imported.
    """
    rows = {}
    for name, (source, why) in plugins.entry_points().items():
        if name in ALL_CONTROLLERS:
            where = "" if source is None else f" ({source.description})"
            rows[name] = f"refused: named like a shipped controller{where}"
        else:
            rows[name] = source.description if source is not None else f"refused: {why}"
    return rows


def title(name: str) -> str:
    """The display name of the controller ``name`` (:attr:`Entry.title`); a name that is not
    registered in capitals as well (an installed plug-in's), a plug-in's spec as given."""
    entry = ALL_CONTROLLERS.get(name)
    if entry is None:
        return name if plugins.is_spec(name) else name.upper()
    return entry.title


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
