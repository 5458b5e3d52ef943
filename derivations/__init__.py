"""SymPy derivations of Sections II-III of the paper.

One module per part of the paper; each exposes ``build() -> Section`` (see
:mod:`sptoc.derivations.record`). :mod:`sptoc.derivations.build` runs them all and writes
the generated laws (``sptoc/laws/<module>.py``), ``docs/derivations.md`` and the JSON record.
Never imported by the runtime: only the ``sptoc derive`` command and the tests import it.
"""
