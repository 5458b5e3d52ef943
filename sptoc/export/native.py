"""An exported C step compiled with the system C compiler and called from Python (ctypes).

:func:`build` compiles a shared library from the exported files (and any extra C source,
e.g. ``sptoc bench``'s timing loop); :class:`NativeStep` loads it and offers the controller
interface the simulator calls (``initial_state``, ``step``, ``signal_names``), so the C step can
drive the reference closed loop (:func:`sptoc.simulation.run_reference`) in place of the Python
controller. Its state crosses as the same tuple the Python controller carries.
"""

from __future__ import annotations

import ctypes
import subprocess
from pathlib import Path

from sptoc.export.c import field_name, prefix_of
from sptoc.export.step import INPUTS, TracedStep
from sptoc.fastpath import compiler

#: The strict C99 flags the export is checked against (warning-free), and the optimisation.
STRICT = ("-std=c99", "-Wall", "-Wextra", "-pedantic")
CFLAGS = (*STRICT, "-O2", "-fPIC", "-shared")


def build(files: dict[str, str], workdir: Path, name: str = "step") -> tuple[Path, str]:
    """Write ``files`` (name -> text) into ``workdir`` and compile their C sources into the shared
    library ``workdir/<name>.so`` with :data:`CFLAGS`: (library, the compiler's diagnostics,
    empty when warning-free). RuntimeError without a compiler or when compiling fails."""
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler (cc or gcc) on PATH")
    for fname, text in files.items():
        (workdir / fname).write_text(text, encoding="utf-8")
    sources = [str(workdir / f) for f in files if f.endswith(".c")]
    lib = workdir / f"{name}.so"
    proc = subprocess.run(
        [cc, *CFLAGS, *sources, "-o", str(lib), "-lm"], capture_output=True, text=True
    )
    if proc.returncode != 0:
        raise RuntimeError(f"{cc} failed: {proc.stderr.strip()[:2000]}")
    return lib, proc.stderr


class NativeStep:
    """The compiled step of :class:`TracedStep` ``tr`` behind the controller interface."""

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
