"""Every generated law equals its SymPy expression, in every backend.

The expected values come from an independent evaluation: ``sympy.lambdify`` of the derivation's
own expression (no CSE, no custom printer). Tolerance 1e-12 relative (the codegen's contract),
at >= 1000 random points drawn from each law's declared domain.
"""

import importlib

import numpy as np
import pytest
from conftest import derivation_sections

from sptoc import ops as O

SECTIONS = derivation_sections()  # the session's build (tests/conftest.py)
LAWS = [(s.module, law) for s in SECTIONS for law in s.laws]
N = 1000


def _points(law, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(lo, hi, N) for lo, hi in law.sample_box()]


def _as_list(v):
    return list(v) if isinstance(v, tuple) else [v]


@pytest.mark.parametrize("module,law", LAWS, ids=[f"{m}.{law.name}" for m, law in LAWS])
def test_generated_matches_sympy(module, law):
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


@pytest.mark.parametrize("module,law", LAWS, ids=[f"{m}.{law.name}" for m, law in LAWS])
def test_generated_runs_on_casadi(module, law):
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
