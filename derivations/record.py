"""What a derivation module records: equations with verdicts, laws to generate, prose.

Each module of ``derivations/`` exposes ``build() -> Section``. For every equation of the paper
it checks, it records the equation *as printed* (transcribed with the paper's symbols), the
equation *as derived* from first principles, and a verdict:

- ``confirmed``: printed - derived simplifies to zero (or an equivalent exact check holds);
- ``erratum``: it does not; ``corrected`` holds the right form and ``note`` says what is wrong;
- ``ambiguous``: the print admits more than one reading; ``note`` says which was chosen and why.

The prose (notes, intros, the Markdown after the equations) is not in the code: it is in
``derivations/notes/<module>.md``, one ``## key`` section each, read by :class:`Notes`. A
section may hold ``{{name}}`` or ``{{name:spec}}`` (a format spec, e.g. ``{{t1:.4f}}``), filled
with the values the derivation passes: the numbers it computed, LaTeX of a derived expression.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import sympy as sp

from sptoc.derivations.codegen import Law

VERDICTS = ("confirmed", "erratum", "ambiguous")


def is_zero(expr) -> bool:
    """Exact check that a SymPy expression (or each entry of a matrix) is identically zero."""
    if isinstance(expr, sp.MatrixBase):
        return all(is_zero(e) for e in expr)
    return sp.simplify(sp.expand(expr)) == 0


def verdict_of(printed, derived) -> str:
    """``confirmed`` when printed - derived is identically zero, else ``erratum``."""
    return "confirmed" if is_zero(sp.sympify(printed) - sp.sympify(derived)) else "erratum"


def tex(obj) -> str:
    """LaTeX for a SymPy object; strings are taken as LaTeX already."""
    if isinstance(obj, str):
        return obj
    return sp.latex(obj)


@dataclass
class Equation:
    """One checked equation of the paper."""

    number: str  # the paper's number, e.g. "15" (a range such as "6" or "26-28" is fine)
    title: str
    printed: object  # SymPy object or LaTeX string: the equation as printed
    derived: object  # SymPy object or LaTeX string: the equation as derived here
    verdict: str
    note: str
    corrected: object = None  # for an erratum: the corrected form (SymPy object or LaTeX)

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"eq. ({self.number}): verdict {self.verdict!r} not in {VERDICTS}")

    def as_json(self, section: str) -> dict:
        out = {
            "equation": self.number,
            "section": section,
            "title": self.title,
            "verdict": self.verdict,
            "printed": tex(self.printed),
            "derived": tex(self.derived),
            "note": self.note.strip(),
        }
        if self.corrected is not None:
            out["corrected"] = tex(self.corrected)
        return out


@dataclass
class Section:
    """What one derivation module contributes: equations, generated laws and prose."""

    module: str  # the module's name in derivations/, also the generated sptoc/laws/<module>.py
    title: str
    intro: str  # Markdown (may hold LaTeX) for docs/derivations.md
    equations: list[Equation] = field(default_factory=list)
    laws: list[Law] = field(default_factory=list)
    extra_md: str = ""  # Markdown appended after the equations (tables of numbers, remarks)
    #: a section beyond the paper (a new controller's derivation): its equations restate the
    #: paper's in a new setting and are kept out of the paper's verdict counts
    beyond_paper: bool = False


NOTES_DIR = Path(__file__).resolve().parent / "notes"
_SLOT = re.compile(r"\{\{(\w+)(?::([^{}]*))?\}\}")


class Notes:
    """The Markdown prose of one derivation module: ``notes/<module>.md``.

    The file is a sequence of sections, each opened by a line ``## <key>`` (text before the first
    one is a comment for the reader). ``notes(key, **values)`` returns the section's text,
    stripped, with every ``{{name}}`` / ``{{name:spec}}`` replaced by ``format(values[name],
    spec)``. A slot without a value, a value without a slot and an unknown key are errors, so
    the prose and the derivation cannot drift apart silently.
    """

    def __init__(self, module: str):
        self.module = module
        self.path = NOTES_DIR / f"{module}.md"
        self.used: set[str] = set()

    @cached_property
    def sections(self) -> dict[str, str]:
        out: dict[str, list[str]] = {}
        key = None
        for line in self.path.read_text(encoding="utf-8").splitlines():
            if line.startswith("## "):
                key = line[3:].strip()
                if key in out:
                    raise ValueError(f"{self.path.name}: section {key!r} twice")
                out[key] = []
            elif key is not None:
                out[key].append(line)
        return {k: "\n".join(v).strip() for k, v in out.items()}

    def __call__(self, key: str, **values) -> str:
        where = f"derivations/notes/{self.path.name}, section {key!r}"
        if key not in self.sections:
            raise KeyError(f"{where}: no such section")
        self.used.add(key)
        text = self.sections[key]
        slots = {m.group(1) for m in _SLOT.finditer(text)}
        if slots != set(values):
            raise ValueError(
                f"{where}: slots without a value {sorted(slots - set(values))}, "
                f"values without a slot {sorted(set(values) - slots)}"
            )
        return _SLOT.sub(lambda m: format(values[m.group(1)], m.group(2) or ""), text)

    def unused(self) -> set[str]:
        """Sections not read since the module was loaded (after a build: dead prose)."""
        return set(self.sections) - self.used
