"""The C source of the compiled closed loop: CasADi's generated sample, patched, and the loop.

:func:`loop_source` is the whole program the JIT compiles (:mod:`sptoc.jitcache`): the sample
function ``(z, q[, w]) -> (z_next, log)`` as CasADi's ``CodeGenerator`` prints it, with two
textual patches that leave every operation of the sample as it is,

- the bodies of the min/max helpers written as comparisons (:func:`inline_minmax`, bit for bit
  the C library's fmin and fmax, which the compiler cannot inline);
- the tests for null argument and result pointers dropped (:func:`without_null_tests`: the
  loop passes every pointer),

and :data:`LOOP`, a plain C loop calling the sample once per sample of the run. :class:`Loop`
is that loop loaded with ctypes. A generated text the patches do not recognise is an error (a
CasADi version they were not checked with), never a silent fallback.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from string import Template

#: CasADi's min/max helpers call the C library's fmin/fmax, which the compiler cannot inline
#: (their NaN rule is not that of one SSE instruction). The JIT replaces their bodies with the
#: same functions written as comparisons, bit for bit those of the C library (glibc, as the VM
#: calls them): the other argument when one is NaN, the second when the two compare equal
#: (fmin(+0, -0) = -0). A direct call compiled by GCC may swap the arguments (it treats fmin as
#: commutative), so the comparison is also the one form that does not depend on the compiler.
#: The comparisons are C99's quiet ones (``isless``, ``isgreater``: the value of ``<``, ``>``,
#: without the invalid-operation flag on a NaN), which GCC may merge with the NaN test, where
#: ``x < y`` must stay a signalling comparison of its own.
EXACT_MINMAX = {
    "fmin": "return (isless(x, y) || isnan(y)) ? x : y;",
    "fmax": "return (isgreater(x, y) || isnan(y)) ? x : y;",
}
_HELPER = r"(casadi_real casadi_{name}\(casadi_real x, casadi_real y\) \{{)\n.*?\n\}}"

#: The JIT's rollout: ``n`` samples of the generated sample function, called from C (no
#: mapaccum). Its state alternates between two buffers, its parameters q are passed once (not
#: repeated per sample), the noise and the log are read and written in place: the log row by
#: row, ``stride`` apart (the (rows, n + 1) array of the run). ``z`` is the state at the first
#: sample on entry and after the last on return; the samples done are returned (fewer than
#: ``n`` only when the sample function failed, which an SX function does not).
LOOP = Template("""
CASADI_SYMBOL_EXPORT long long sptoc_rollout(const casadi_real* q, const casadi_real* w,
    casadi_real* z, casadi_real* logs, long long stride, long long n) {
  casadi_real buf[2][${nz}], out[${nlog}];
  const casadi_real* arg[${sz_arg}];
  casadi_real* res[${sz_res}];
  casadi_int iw[${sz_iw} + 1];
  casadi_real work[${sz_w} + 1];
  long long k;
  casadi_int i;
  for (i = 0; i < ${nz}; ++i) buf[0][i] = z[i];
  arg[1] = q;
  res[1] = out;
  for (k = 0; k < n; ++k) {
    arg[0] = buf[k & 1];
    ${noise}
    res[0] = buf[(k + 1) & 1];
    if (${name}(arg, res, iw, work, 0)) break;
    for (i = 0; i < ${nlog}; ++i) logs[i * stride + k] = out[i];
  }
  for (i = 0; i < ${nz}; ++i) z[i] = buf[k & 1][i];
  return k;
}
""")
#: CasADi's sample reads each input through ``arg[i] ? arg[i][j] : 0`` and writes each output
#: through ``if (res[i]!=0)``: tests for a null argument, which :data:`LOOP` never passes.
_NULL_READ = re.compile(r"arg\[(\d+)\]\? arg\[\1\]\[(\d+)\] : 0")
_NULL_WRITE = re.compile(r"if \(res\[(\d+)\]!=0\) res\[\1\]\[")


def inline_minmax(source: str) -> str:
    """Write CasADi's min/max helpers as comparisons.

    Parameters
    ----------
    source : str
        CasADi's generated C.

    Returns
    -------
    str
        ``source`` with the bodies of casadi_fmin and casadi_fmax (those it holds) replaced by
        :data:`EXACT_MINMAX`.

    Raises
    ------
    RuntimeError
        When a helper is there in another form than the one this was checked with.
    """
    for name, body in EXACT_MINMAX.items():
        if f"casadi_real casadi_{name}(" not in source:
            continue
        source, n = re.subn(_HELPER.format(name=name), rf"\1 {body} }}", source, flags=re.S)
        if n != 1:
            raise RuntimeError(f"casadi_{name} in an unexpected form in CasADi's generated C")
    return source


def without_null_tests(source: str) -> tuple[str, int]:
    """Drop the sample's tests for null input and output pointers.

    Parameters
    ----------
    source : str
        CasADi's generated C of a function called by :data:`LOOP` only (every pointer set).

    Returns
    -------
    source : str
        The text without the tests.
    dropped : int
        How many tests were dropped.
    """
    source, reads = _NULL_READ.subn(r"arg[\1][\2]", source)
    source, writes = _NULL_WRITE.subn(r"res[\1][", source)
    return source, reads + writes


def generated_c(fn) -> str:
    """CasADi's generated C of a function, its min/max helpers inlined.

    Parameters
    ----------
    fn : casadi.Function
        The function to print (``CodeGenerator``, without a header).

    Returns
    -------
    str
        The C text, passed through :func:`inline_minmax`.
    """
    import casadi as ca

    cg = ca.CodeGenerator("sptoc_roll.c", {"with_header": False})
    cg.add(fn)
    return inline_minmax(cg.dump())


def loop_source(sample) -> str:
    """The whole C program of the JIT.

    Parameters
    ----------
    sample : casadi.Function
        The sample ``(z, q[, w]) -> (z_next, log)``, SX.

    Returns
    -------
    str
        :func:`generated_c` of ``sample`` without its null tests, followed by :data:`LOOP`
        sized for it (``sptoc_rollout``).
    """
    source, _ = without_null_tests(generated_c(sample))
    noisy = sample.n_in() == 3
    return source + LOOP.substitute(
        name=sample.name(),
        nz=sample.nnz_in(0),
        nlog=sample.nnz_out(1),
        sz_arg=sample.sz_arg(),
        sz_res=sample.sz_res(),
        sz_iw=sample.sz_iw(),
        sz_w=sample.sz_w(),
        noise=f"arg[2] = w + {sample.nnz_in(2)} * k;" if noisy else "",
    )


@dataclass(frozen=True)
class Loop:
    """The compiled :data:`LOOP` of one sample program, loaded with ctypes."""

    lib: object  # ctypes.CDLL (kept: the library stays loaded while the function is used)
    fn: object  # its sptoc_rollout
    states: int  # z's size
    params: int  # q's size
    noise: int  # the noise's numbers per sample (0: the sample takes none)
    rows: int  # the log's rows

    @classmethod
    def load(cls, path: Path, sample) -> Loop:
        """Load a compiled :func:`loop_source`.

        Parameters
        ----------
        path : Path
            The shared library compiled from :func:`loop_source` of ``sample``.
        sample : casadi.Function
            That sample (its sizes are the loop's).

        Returns
        -------
        Loop
            The library and its ``sptoc_rollout``, typed for ctypes.
        """
        import ctypes

        lib = ctypes.CDLL(str(path))
        fn = lib.sptoc_rollout
        fn.restype = ctypes.c_longlong
        fn.argtypes = [ctypes.c_void_p] * 4 + [ctypes.c_longlong] * 2
        noise = sample.nnz_in(2) if sample.n_in() == 3 else 0
        return cls(lib, fn, sample.nnz_in(0), sample.nnz_in(1), noise, sample.nnz_out(1))
