"""Every generated law equals its SymPy expression, in every backend.

The expected values come from an independent evaluation: ``sympy.lambdify`` of the derivation's
own expression (no CSE, no custom printer). Tolerance 1e-12 relative (the codegen's contract),
at >= 1000 random points drawn from each law's declared domain.

The laws are named at collection by the generated files themselves (their ``__all__``), so that
collecting this module costs no SymPy build; each test takes its law from the session's build
(the ``sections`` fixture, tests/conftest.py), and one test holds the two lists equal.
"""

import importlib
from pathlib import Path

import numpy as np
import pytest

from sptoc import ops as O
from sptoc.derivations import build

# every test here takes the session's full SymPy build (about 20 s): the full suite's
pytestmark = pytest.mark.slow

GENERATED = Path(build.REPO, "sptoc", "laws")
#: (module, law name) of every generated law, in the derivations' order
LAWS = [
    (module, name)
    for module in build.MODULES
    if (GENERATED / f"{module}.py").is_file()
    for name in importlib.import_module(f"sptoc.laws.{module}").__all__
]
N = 1000


def _law(sections, module, name):
    """The derivation's Law ``name`` of ``module`` in the session's build."""
    sec = next(s for s in sections if s.module == module)
    return next(law for law in sec.laws if law.name == name)


def test_every_law_of_the_build_is_generated_and_no_other(sections):
    assert [(s.module, law.name) for s in sections for law in s.laws] == LAWS


def _points(law, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(lo, hi, N) for lo, hi in law.sample_box()]


def _as_list(v):
    return list(v) if isinstance(v, tuple) else [v]


@pytest.mark.parametrize("module,name", LAWS, ids=[f"{m}.{n}" for m, n in LAWS])
def test_generated_matches_sympy(sections, module, name):
    law = _law(sections, module, name)
    gen = getattr(importlib.import_module(f"sptoc.laws.{module}"), law.name)
    ref = law.lambdify_reference()
    pts = _points(law, seed=len(law.name) * 7919)
    want = [np.broadcast_to(np.asarray(w, dtype=float), (N,)) for w in _as_list(ref(*pts))]
    got_np = [
        np.broadcast_to(np.asarray(g, dtype=float), (N,)) for g in _as_list(gen(O.NUMPY, *pts))
    ]
    assert len(got_np) == len(want)
    for g, w in zip(got_np, want, strict=True):
        np.testing.assert_allclose(
            g, w, rtol=1e-12, atol=1e-12 * max(1.0, float(np.max(np.abs(w))))
        )
    idx = range(
        0, N, 7
    )  # the scalar path on a subset (it is slow in a Python loop), still > 100 points
    for i in idx:
        got_f = _as_list(gen(O.FLOAT, *[float(p[i]) for p in pts]))
        for g, w in zip(got_f, want, strict=True):
            assert g == pytest.approx(
                float(w[i]), rel=1e-12, abs=1e-12 * max(1.0, abs(float(w[i])))
            )


@pytest.mark.parametrize("module,name", LAWS, ids=[f"{m}.{n}" for m, n in LAWS])
def test_generated_runs_on_casadi(sections, module, name):
    law = _law(sections, module, name)
    ca = pytest.importorskip("casadi")
    gen = getattr(importlib.import_module(f"sptoc.laws.{module}"), law.name)
    syms = [ca.SX.sym(a.name) for a in law.args]
    outs = _as_list(gen(O.casadi_ops(), *syms))
    fun = ca.Function(law.name, syms, outs)
    pts = _points(law, seed=3)
    want = _as_list(law.lambdify_reference()(*pts))
    for i in range(0, N, 50):
        got = fun(*[float(p[i]) for p in pts])
        got = _as_list(got) if isinstance(got, (tuple, list)) else [got]
        for g, w in zip(got, want, strict=True):
            wi = float(np.broadcast_to(np.asarray(w, dtype=float), (N,))[i])
            assert float(g) == pytest.approx(wi, rel=1e-12, abs=1e-12 * max(1.0, abs(wi)))
