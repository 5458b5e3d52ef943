"""An exported C step compiled with the system C compiler and called from Python (ctypes).

:func:`build` compiles a shared library from the exported files (and any extra C source,
e.g. ``sptoc bench``'s timing loop); :class:`NativeStep` loads it and offers the controller
interface the simulator calls (``initial_state``, ``step``, ``signal_names``), so the C step can
drive the reference closed loop (:func:`sptoc.simulation.run_reference`) in place of the Python
controller. Its state crosses as the same tuple the Python controller carries.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

from sptoc.ccompiler import compile_shared
from sptoc.export.c import field_name, prefix_of
from sptoc.export.step import INPUTS, TracedStep


def build(files: dict[str, str], workdir: Path, name: str = "step") -> tuple[Path, str]:
    """Write files and compile their C sources into one shared library.

    The flags are the suite's one set, :data:`sptoc.ccompiler.CFLAGS` (strict C99, warnings
    on, -O2).

    Parameters
    ----------
    files : dict of str to str
        File name -> text (the exported header and source, any extra C source such as
        ``sptoc bench``'s timing loop); written into ``workdir``.
    workdir : Path
        An existing folder.
    name : str
        The library's stem: ``workdir/<name>.so``.

    Returns
    -------
    library : Path
        The compiled library.
    diagnostics : str
        The compiler's warnings, empty when warning-free.

    Raises
    ------
    RuntimeError
        Without a C compiler on PATH, or when compiling fails.
    """
    for fname, text in files.items():
        (workdir / fname).write_text(text, encoding="utf-8")
    lib = workdir / f"{name}.so"
    diagnostics = compile_shared([workdir / f for f in files if f.endswith(".c")], lib)
    return lib, diagnostics


class NativeStep:
    """The compiled step of a :class:`~sptoc.export.step.TracedStep` behind the controller
    interface.

    Parameters
    ----------
    lib_path : Path
        The library :func:`build` compiled from the export of ``tr``.
    tr : TracedStep
        The traced step (its state, signal and parameter names lay out the structs).

    ``params`` holds the parameter struct, set to the designed values; a field changed there is
    read by the next step.
    """

    def __init__(self, lib_path: Path, tr: TracedStep):
        pre = prefix_of(tr.controller.name)
        self.name = tr.controller.name
        self.state_names, self.signal_names = tr.state_names, tr.signal_names
        self.lib = ctypes.CDLL(str(lib_path))
        d = ctypes.c_double
        self.State = type(
            "State", (ctypes.Structure,), {"_fields_": [(n, d) for n in (*tr.state_names, "delta")]}
        )
        self.Params = type(
            "Params",
            (ctypes.Structure,),
            {"_fields_": [(field_name(n), d) for n in tr.param_names]},
        )
        self._default = self.lib[f"{pre}_params_default"]
        self._init = self.lib[f"{pre}_init"]
        self._step = self.lib[f"{pre}_step"]
        sp, pp = ctypes.POINTER(self.State), ctypes.POINTER(self.Params)
        self._default.argtypes, self._default.restype = [pp], None
        self._init.argtypes, self._init.restype = [sp, pp, d], None
        self._step.argtypes = [sp, pp, *([d] * len(INPUTS)), ctypes.POINTER(d)]
        self._step.restype = d
        self.params = self.Params()
        self._default(ctypes.byref(self.params))
        self._signals = (d * max(1, len(self.signal_names)))()

    def initial_state(self, psi0: float) -> tuple[float, ...]:
        """The state at heading ``psi0`` (rad), as ``Controller.initial_state``."""
        s = self.State()
        self._init(ctypes.byref(s), ctypes.byref(self.params), psi0)
        return tuple(getattr(s, n) for n in self.state_names)

    def step(self, ops, state, t, psi_meas, u_meas, psi_d, psi_s0, r_meas):
        """``(new_state, delta, signals)`` as :meth:`sptoc.controllers.Controller.step` (floats)."""
        s = self.State(*state, 0.0)
        delta = self._step(
            ctypes.byref(s),
            ctypes.byref(self.params),
            t,
            psi_meas,
            u_meas,
            psi_d,
            psi_s0,
            r_meas,
            self._signals,
        )
        n = len(self.signal_names)
        return tuple(getattr(s, k) for k in self.state_names), delta, tuple(self._signals[:n])
