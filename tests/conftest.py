"""The test session's shared set-up, and the expensive results several test modules use.

Each shared result is computed once per session, by the same call the tests made on their own
before, so every test still checks the numbers of that call:

- :func:`derivation_sections`: ``sptoc.derivations.build.sections()``, the full SymPy build
  (~12 s idle). ``tests/test_generated_laws.py`` needs it at collection (its parameters), so it
  is a cached function, not only a fixture; the build marks the notes it reads
  (``tests/test_derivations_notes.py`` checks that none is left unread after it).
- :func:`optimum`: ``solve_optimum`` of a Table 8-style WL-3 case, keyed by every argument that
  the call takes (the model is built from the case: the key decides it).
- :func:`wl3_cell_map`: the one-cell WL-3 gap map (30 deg at 3 V, the Table 8 case) of the
  reproduction's map controllers.

And the compiled programs of the fast path are kept from one session to the next
(:func:`pytest_sessionstart`).
"""

import atexit
import functools
import os
import shutil
import tempfile

import pytest


def pytest_sessionstart(session):
    """The compiled programs' disk cache (sptoc.jitcache.cache_dir) of the tests, not the user's
    ~/.cache; the CLI's subprocesses inherit it. Kept in pytest's cache folder
    (.pytest_cache/d/sptoc-programs, emptied by ``pytest --cache-clear``), so the next session
    loads the programs this one compiled (each under the sha256 of its C source, compiler and
    flags: a changed program is compiled again); without pytest's cache plugin, a temporary
    folder of this session. A given SPTOC_CACHE_DIR is used as it is."""
    if "SPTOC_CACHE_DIR" in os.environ:
        return
    cache = getattr(session.config, "cache", None)
    if cache is not None:
        folder = str(cache.mkdir("sptoc-programs"))
    else:
        folder = tempfile.mkdtemp(prefix="sptoc-test-cache-")
        atexit.register(shutil.rmtree, folder, True)
    os.environ["SPTOC_CACHE_DIR"] = folder


@functools.cache
def derivation_sections() -> tuple:
    """Every derivation module's Section, built once per session (read only by the tests)."""
    from sptoc.derivations import build

    return tuple(build.sections())


@functools.cache
def _optimum(plant, volt, step_deg, metric, n, bang_intervals):
    from sptoc.verify.gap import Case
    from sptoc.verify.optimum import solve_optimum
    from sptoc.verify.scenario import model_from_scenario

    model = model_from_scenario(Case(plant, volt, step_deg).scenario())
    return solve_optimum(model, metric, n=n, bang_intervals=bang_intervals)


@pytest.fixture(scope="session")
def sections():
    return derivation_sections()


@pytest.fixture(scope="session")
def optimum():
    """``optimum(plant, volt, step_deg, metric, n, bang_intervals)``: solve_optimum of
    ``Case(plant, volt, step_deg)``, solved once per session for each set of arguments."""
    return _optimum


@pytest.fixture(scope="session")
def wl3_cell_map():
    """``gap_map`` of WL-3 at 30 deg, 3 V (the Table 8 case) for the reproduction's map
    controllers (SPTOC, MC-ADRC, SYTOC; the section beyond the paper uses SPTOC and SYTOC)."""
    from sptoc.reproduction.gapmap import controllers
    from sptoc.verify.gapmap import gap_map

    return gap_map("wl3", controllers(), (30.0,), (3.0,))
