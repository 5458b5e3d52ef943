"""SymPy derivations of Sections II-III of the paper.

One module per part of the paper, written as small named functions: per equation one that
returns its SymPy expression, per printed form a ``check_<n>()`` returning its
:class:`~sptoc.derivations.record.Equation` record, and ``laws()``, the functions handed to the
code generator; ``build() -> Section`` only assembles them. The prose is in
``derivations/notes/<module>.md`` (read by :class:`~sptoc.derivations.record.Notes`).
:mod:`sptoc.derivations.build` runs them all and writes the generated laws
(``sptoc/laws/<module>.py``), ``docs/derivations.md`` and the JSON record. Never imported by the
runtime: only the ``sptoc derive`` command and the tests import it.
"""
