"""sptoc: the SPTOC heading-control paper, derived, simulated and verified.

Layers (see README.md and docs/architecture.md):

- ``derivations/`` (SymPy) re-derives every equation of Sections II-III and writes the
  generated, ops-generic laws in :mod:`sptoc.laws`.
- ``sptoc`` (NumPy/SciPy) holds the vehicle data, plants, controllers, simulator and metrics.
- ``verify/`` (CasADi) solves the true minimum-time problem and certifies it.
- ``sptoc.reproduction`` regenerates Section IV (runs, optima, the register's re-runs, the
  report, the README block and the figures) on top of them.

Internally every angle is in radians and every speed in m/s; the CLI and the reports speak
degrees and knots, converted in :mod:`sptoc.units` only.
"""

__version__ = "0.1.0"
