"""The system C compiler, the one set of flags the suite compiles C with, and the compilation.

Both users compile C into a shared library loaded into this Python process with ctypes: the
compiled closed loop (:mod:`sptoc.jitcache`, the JIT of :mod:`sptoc.fastpath`) and the C export
(:mod:`sptoc.export.native`: the exported step, ``sptoc bench``'s timing loop). Both compile
with :data:`CFLAGS`.

What the flags may not do: change a bit of a result. The compiled loop must give the CasADi
VM's logs to the bit (``tests/test_fastpath.py``) and the exported step the Python step's
rudder within 1e-12 rad (``tests/test_export_c.py``), so no flag may reorder or fuse IEEE
operations (no -ffast-math, no -ffp-contract=fast, no -march: no FMA) or replace the C
library's functions by others.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

#: The flags of every compilation, in this order:
#:
#: - ``-std=c99 -Wall -Wextra -pedantic``: the standard the export is written to and checked
#:   warning-free against (:func:`sptoc.export.native.build`); the JIT's source compiles under
#:   them to the same library, byte for byte, as without them (its warnings, CasADi's unused
#:   work-array parameters, are not read). ISO C mode also turns FMA contraction off;
#: - ``-O2``;
#: - ``-fno-semantic-interposition``: the compiler may inline the library's own functions (the
#:   generated helpers casadi_fmin, casadi_sq, ...) instead of calling each through the PLT;
#: - ``-fno-math-errno``: sqrt is inlined as one instruction (correctly rounded, as the C
#:   library's); neither changes a bit of a result;
#: - ``-fPIC -shared``: a shared library for ctypes.
#:
#: No ``-lm``: the library's calls into the C library's math (pow, exp, log, ...) are left
#: unversioned and resolved when it is loaded into this process, which binds the oldest symbol
#: versions (GLIBC_2.2.5 on x86-64), the ones CasADi's library calls in its VM. ``-lm`` binds
#: exp, log, pow, exp2, log2 to their GLIBC_2.29 versions, which return another NaN for a
#: logarithm of a negative number (-NaN where the VM's log gives +NaN), so the compiled loop
#: would no longer give the VM's logs bit for bit.
CFLAGS = (
    "-std=c99",
    "-Wall",
    "-Wextra",
    "-pedantic",
    "-O2",
    "-fno-semantic-interposition",
    "-fno-math-errno",
    "-fPIC",
    "-shared",
)


def compiler() -> str | None:
    """The system C compiler.

    Returns
    -------
    str or None
        The path of ``cc``, else of ``gcc``, on PATH; None when neither is found.
    """
    return shutil.which("cc") or shutil.which("gcc")


def compile_shared(sources: list[Path], library: Path) -> str:
    """Compile C sources into one shared library with :data:`CFLAGS`.

    Parameters
    ----------
    sources : list of Path
        The C files (headers they include are found beside them).
    library : Path
        The shared library to write.

    Returns
    -------
    str
        The compiler's diagnostics (its stderr), empty when it gave no warning.

    Raises
    ------
    RuntimeError
        Without a C compiler on PATH, or when compiling fails (its first 2000 characters of
        stderr in the message).
    """
    cc = compiler()
    if cc is None:
        raise RuntimeError("no C compiler (cc or gcc) on PATH")
    cmd = [cc, *CFLAGS, *map(str, sources), "-o", str(library)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{cc} failed: {proc.stderr.strip()[:2000]}")
    return proc.stderr
