"""The prose of the derivations (derivations/notes/<module>.md, read by record.Notes).

Checked: a slot needs a value and a value needs a slot (the prose cannot drift from the numbers
the derivation computes), unknown sections are errors, and after a full build no section of any
notes file is left unread (no dead prose).
"""

import importlib

import pytest

from sptoc.derivations import build
from sptoc.derivations.record import NOTES_DIR, Notes


@pytest.fixture
def notes(tmp_path):
    path = tmp_path / "demo.md"
    path.write_text(
        "# comment before the first section\n\n## a\n\nt = {{t:.2f}} s, $\\delta_{max}$\n\n"
        "## b\n\nplain $x_{1}$ {{name}}\n",
        encoding="utf-8",
    )
    n = Notes("demo")
    n.path = path
    return n


def test_slots_are_filled_with_their_format(notes):
    assert notes("a", t=6.92712) == "t = 6.93 s, $\\delta_{max}$"
    assert notes("b", name="K") == "plain $x_{1}$ K"
    assert notes.unused() == set()


def test_missing_or_extra_values_and_unknown_sections_fail(notes):
    with pytest.raises(ValueError, match="slots without a value \\['t'\\]"):
        notes("a")
    with pytest.raises(ValueError, match="values without a slot \\['u'\\]"):
        notes("a", t=1.0, u=2.0)
    with pytest.raises(KeyError, match="no such section"):
        notes("c")


@pytest.mark.slow
def test_every_note_is_read_by_the_build(sections):
    # `sections`: the session's full build.sections() ran in this process (tests/conftest.py)
    assert [s.module for s in sections] == list(build.MODULES)
    for name in build.MODULES:
        mod = importlib.import_module(f"sptoc.derivations.{name}")
        assert mod.NOTES.path == NOTES_DIR / f"{name}.md"
        assert mod.NOTES.unused() == set(), name
