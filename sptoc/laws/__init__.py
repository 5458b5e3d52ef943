"""Generated control laws and models: written by ``sptoc derive``, never edited by hand.

Each module here is generated from the derivation module of the same name in ``derivations/``
(``sptoc/laws/toc.py`` from ``derivations/toc.py``, ...). Every function takes an ``ops``
namespace first (see :mod:`sptoc.ops`) so that it runs on floats, NumPy arrays and CasADi
symbols alike, and its docstring cites the paper's equation.
"""
