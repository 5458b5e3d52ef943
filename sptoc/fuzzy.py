"""The Takagi-Sugeno soft switch of SPTOC (35)-(37): Tables 4-5 as data and the rule evaluation.

Inputs are the normalised heading error psi_e/psi_e0 and rate r^/r_max, clipped to [-1, 1], each
with five triangular terms NB NS Z PS PB peaking at (-p2, -p1, 0, p1, p2) (generated
``fuzzy.memberships``; peaks (0.15, 0.3) for psi_e and (0.25, 0.5) for r^, Sec. III-C). A rule
per cell of a table fires with strength AND(mu_row, mu_col) and outputs the cell's constant; the
strength coefficient is the weighted average (wtaver) of the rules that are defined:

    omega = sum_cells w_cell v_cell / sum_cells w_cell.

Every open choice is ``Readings``: which input indexes the rows (``fuzzy_rows``), what an empty
cell is (``empty_cells``: "absent" = no rule, "zero" = a rule with output 0), the AND
(``fuzzy_and``: min or product) and the outer terms (``outer_mf``: "shoulder" = NB/PB stay 1
beyond the outer peak, "triangle" = they fall to 0 at -1/+1).

No rule fires (the 0/0 of wtaver) where every cell with nonzero strength is empty: then that
table's omega is 0, and if both are 0 the soft switch takes the RTOC alone (omega_RT = 1). The
empty cells all lie where the state moves away from the target or races through it (the far
field of the phase plane), which is RTOC's domain ("RTOC far from the origin", Sec. III-C).
"""

from __future__ import annotations

from operator import mul

from sptoc.laws import fuzzy as fuzzy_laws
from sptoc.laws import scaling
from sptoc.paper import paper
from sptoc.readings import PAPER, Readings, validate

TERMS = ("NB", "NS", "Z", "PS", "PB")
#: Membership peaks (X1, X2) of the normalised inputs (Sec. III-C, Fig. 9; sptoc/paper.toml).
PSI_PEAKS = paper().fuzzy.psi_peaks
R_PEAKS = paper().fuzzy.r_peaks
#: Table 4, omega_PD, rows as printed (first index) NB..PB, columns NB..PB; None: an empty cell.
TABLE4_PD = paper().table4_pd
#: Table 5, omega_RT, same layout.
TABLE5_RT = paper().table5_rt

#: Guard of the wtaver division (the denominator is a sum of strengths in [0, 25]).
_TINY = 1e-300


class SoftSwitch:
    """The T-S soft switch: ``weights(ops, x_psi, x_r) -> (omega_PD, omega_RT)``.

    ``x_psi``, ``x_r`` are the normalised inputs, already clipped to [-1, 1].
    """

    def __init__(self, readings: Readings = PAPER):
        validate(readings)
        self.readings = readings
        self.rows_are_r = readings.fuzzy_rows == "r_hat"
        self.product = readings.fuzzy_and == "product"
        self.shoulder = 1.0 if readings.outer_mf == "shoulder" else 0.0
        # Each table as two vectors over the 25 cells k = 5 row + column: the rule outputs (0
        # where there is none) and the rule indicator, so that wtaver is two dot products.
        self._tables = [_vectors(table, readings.empty_cells) for table in (TABLE4_PD, TABLE5_RT)]

    def memberships(self, ops, x_psi, x_r):
        """(mu_psi, mu_r): the five term memberships of each input (NB..PB)."""
        mu_psi = fuzzy_laws.memberships(ops, x_psi, PSI_PEAKS[0], PSI_PEAKS[1], self.shoulder)
        mu_r = fuzzy_laws.memberships(ops, x_r, R_PEAKS[0], R_PEAKS[1], self.shoulder)
        return mu_psi, mu_r

    def strengths(self, ops, x_psi, x_r) -> list:
        """Firing strength AND(mu_row, mu_col) of the 25 cells, cell k = 5 row + column."""
        mu_psi, mu_r = self.memberships(ops, x_psi, x_r)
        rows, cols = (mu_r, mu_psi) if self.rows_are_r else (mu_psi, mu_r)
        if self.product:
            return [a * b for a in rows for b in cols]
        fmin = ops.fmin
        return [fmin(a, b) for a in rows for b in cols]

    def firing(self, ops, x_psi, x_r) -> dict:
        """{(row term, column term): strength} of every cell (for logging which cells fire)."""
        s = self.strengths(ops, x_psi, x_r)
        return {(TERMS[k // 5], TERMS[k % 5]): s[k] for k in range(25)}

    def weights(self, ops, x_psi, x_r):
        """(omega_PD, omega_RT) by wtaver over Tables 4-5 (guarded, see the module doc)."""
        s = self.strengths(ops, x_psi, x_r)
        out = []
        for values, rules in self._tables:
            num, den = sum(map(mul, s, values)), sum(map(mul, s, rules))
            out.append(ops.if_else(den > 0, num / ops.fmax(den, _TINY), 0.0))
        w_pd, w_rt = out
        return w_pd, ops.if_else(w_pd + w_rt > 0, w_rt, 1.0)


def _vectors(table, empty_cells: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(outputs, rule indicator) of a table over the 25 cells, per the empty-cell reading:
    "absent" = an empty cell holds no rule, "zero" = a rule with output 0."""
    cells = [v for row in table for v in row]
    values = tuple(0.0 if v is None else float(v) for v in cells)
    rules = tuple(0.0 if v is None and empty_cells == "absent" else 1.0 for v in cells)
    return values, rules


def normalised(ops, x, x0):
    """x/x0 clipped to [-1, 1] (the quantisation factor 1/x0 of Sec. III-C); 0 when x0 is 0."""
    return ops.if_else(x0 > 0, scaling.sat(ops, x / ops.fmax(x0, _TINY), 1.0), 0.0)
