"""What a derivation module records: equations with verdicts, laws to generate, prose.

Each module of ``derivations/`` exposes ``build() -> Section``. For every equation of the paper
it checks, it records the equation *as printed* (transcribed with the paper's symbols), the
equation *as derived* from first principles, and a verdict:

- ``confirmed``: printed - derived simplifies to zero (or an equivalent exact check holds);
- ``erratum``: it does not; ``corrected`` holds the right form and ``note`` says what is wrong;
- ``ambiguous``: the print admits more than one reading; ``note`` says which was chosen and why.
"""

from __future__ import annotations

from dataclasses import dataclass, field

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
