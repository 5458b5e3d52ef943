"""Controller plug-ins: a heading controller from outside ``sptoc/``, named by a spec string.

A spec names the class in one of three ways (:func:`resolve`):

- a file, ``path/to/mine.py:MyController`` (the file is imported under a module name made
  from its resolved path, so two files may hold classes of the same name);
- a module on ``sys.path``, ``mypackage.heading:MyController``;
- the name of an entry point of the group :data:`GROUP` (``sptoc.controllers``) of an installed
  distribution (:func:`importlib.metadata.entry_points`), e.g. ``mine`` for
  ``mine = mypackage.heading:MyController``.

The spec string, not the class, is what a scenario holds (``Scenario.controller``), so it
travels to the worker processes of a sweep or a gap map as it is and each worker resolves it
again. An entry point named like a shipped controller is refused (:func:`entry_points` marks
it; the shipped name keeps meaning the shipped controller). Entry points are read only when a
name is not a shipped one, and loaded only when used: a broken distribution on the path does
not break a command that does not name it.

Loading a plug-in runs the quick probe of :func:`sptoc.protocol.probe` (it is built, its state
has its declared shape, one step from rest gives a finite rudder) and asks whether its step
traces on CasADi symbols (:func:`sptoc.protocol.traces`); one that does not runs on the
reference path (a subclass with ``traceable = False``), said once per process on stderr. Every
failure is an :class:`~sptoc.errors.InputError` naming the plug-in and the cause.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path

from sptoc.errors import InputError

#: the entry-point group a distribution lists its controllers in
GROUP = "sptoc.controllers"
#: the reference path's cost over the compiled one, per sample (docs/performance.md, Plug-ins)
REFERENCE_COST = "about 130x slower per sample than the compiled path"


@dataclass(frozen=True)
class Source:
    """Where a plug-in's class is: the spec as given, the module (a dotted name, or the file
    path), the class name and how it was named (``file``, ``module`` or ``entry point of
    <distribution>``)."""

    spec: str
    module: str
    attr: str
    kind: str

    @property
    def description(self) -> str:
        """The ``--list`` line: a plug-in, and where it comes from."""
        return f"plug-in ({self.kind}): {self.module}:{self.attr}"


def is_spec(name: str) -> bool:
    """Whether ``name`` names a class directly (``FILE.py:Class`` or ``module:Class``)."""
    return ":" in name


def entry_points() -> dict[str, tuple[Source | None, str]]:
    """The controllers of the installed distributions' :data:`GROUP` entry points.

    Returns
    -------
    dict
        Entry-point name -> (its :class:`Source`, ``""``), or (``None``, why it is refused) for
        an entry point whose value is not ``module:Class``. Nothing is imported.
    """
    out: dict[str, tuple[Source | None, str]] = {}
    for ep in importlib.metadata.entry_points(group=GROUP):
        dist = getattr(ep.dist, "name", None) or "an unnamed distribution"
        module, _, attr = ep.value.partition(":")
        if not module or not attr:
            out[ep.name] = (None, f"entry point {ep.value!r} of {dist} is not module:Class")
        else:
            out[ep.name] = (
                Source(ep.name, module.strip(), attr.strip(), f"entry point of {dist}"),
                "",
            )
    return out


def resolve(spec: str, shipped) -> Source:
    """Where the class of ``spec`` is (nothing imported yet).

    Parameters
    ----------
    spec : str
        ``FILE.py:Class``, ``module:Class`` or an entry point's name.
    shipped : collection of str
        The shipped controllers' names (``spec`` is none of them; they head the list of known
        names in the error, and an entry point named like one is left out of it).

    Returns
    -------
    Source
        The spec's source.

    Raises
    ------
    InputError
        A file that does not exist, a spec without a class name, an unknown name (the message
        lists the shipped names and the plug-ins found), an entry point whose value is not
        ``module:Class``.
    """
    if is_spec(spec):
        where, _, attr = spec.rpartition(":")
        if not where or not attr.isidentifier():
            raise InputError(f"controller plug-in {spec!r}: expected FILE.py:Class or module:Class")
        if where.endswith(".py") or "/" in where or "\\" in where:
            if not Path(where).is_file():
                raise InputError(f"controller plug-in {spec!r}: no file {where!r}")
            return Source(spec, where, attr, "file")
        return Source(spec, where, attr, "module")
    found = entry_points()
    if spec in found:
        source, why = found[spec]
        if source is None:
            raise InputError(f"controller plug-in {spec!r}: {why}")
        return source
    known = [*shipped, *(n for n in found if n not in shipped)]
    raise InputError(
        f"unknown controller {spec!r} (a plug-in is FILE.py:Class or module:Class); "
        f"choose one of: {', '.join(known)}"
    )


def _import(source: Source):
    if source.kind != "file":
        return importlib.import_module(source.module)
    path = Path(source.module).resolve()
    name = "sptoc_plugin_" + hashlib.sha256(str(path).encode()).hexdigest()[:16]
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def import_class(source: Source) -> type:
    """The class of ``source``, imported, not probed.

    Parameters
    ----------
    source : Source
        From :func:`resolve`.

    Returns
    -------
    type
        The class the spec names.

    Raises
    ------
    InputError
        A module or file that does not import (its error in one line), or no class of that
        name in it.
    """
    from sptoc.protocol import error_line

    tag = f"controller plug-in {source.spec!r}"
    try:
        module = _import(source)
    except Exception as exc:  # the plug-in's own error, whatever it is
        raise InputError(f"{tag}: {source.module} does not import: {error_line(exc)}") from None
    cls = getattr(module, source.attr, None)
    if not isinstance(cls, type):
        raise InputError(f"{tag}: no class {source.attr!r} in {source.module}")
    return cls


@functools.cache
def load(source: Source) -> type:
    """The class of ``source``, probed (once per process).

    Parameters
    ----------
    source : Source
        From :func:`resolve`.

    Returns
    -------
    type
        The class; a subclass of it with ``traceable = False`` when its step does not trace on
        CasADi symbols (said once on stderr, with the cost of the reference path; its
        ``reference_path_said`` tells :func:`sptoc.simulation.simulate` not to say it again).

    Raises
    ------
    InputError
        As :func:`import_class`; a class that does not follow the protocol, a step that raises
        or returns a value that is not finite (:func:`sptoc.protocol.probe`).
    """
    from sptoc import protocol

    tag = f"controller plug-in {source.spec!r}"
    cls = import_class(source)
    problem = protocol.probe(cls)
    if problem:
        raise InputError(f"{tag}: {problem}")
    if cls.traceable:
        why = protocol.traces(cls)
        if why:
            print(
                f"sptoc: {tag} is not ops-generic ({why}): it runs on the reference path, "
                f"{REFERENCE_COST}",
                file=sys.stderr,
            )
            said = {"traceable": False, "reference_path_said": True, "__module__": cls.__module__}
            cls = type(cls.__name__, (cls,), said)
    return cls
