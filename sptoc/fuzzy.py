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

from operator import itemgetter

from sptoc.laws import fuzzy as fuzzy_laws
from sptoc.laws import scaling
from sptoc.readings import PAPER, Readings, validate

TERMS = ("NB", "NS", "Z", "PS", "PB")
#: Membership peaks (X1, X2) of the normalised inputs (Sec. III-C, Fig. 9).
PSI_PEAKS = (0.15, 0.3)
R_PEAKS = (0.25, 0.5)

_ = None  # an empty cell
#: Table 4, omega_PD, rows as printed (first index) NB..PB, columns NB..PB (OCR: I, l = 1).
TABLE4_PD = (
    (0, 0, 1, 1, _),
    (0, 0.5, 0.5, 1, _),
    (0, 0.5, 1, 0.5, 0),
    (_, _, 0.5, 0.5, 0),
    (_, _, _, 0, 0),
)
#: Table 5, omega_RT, same layout.
TABLE5_RT = (
    (1, 1, _, 1, 1),
    (1, 0.5, 0.5, 1, 1),
    (1, 0.5, 0, 0.5, 1),
    (_, _, 0.5, 0.5, 1),
    (_, _, _, 1, 1),
)
del _

#: Guard of the wtaver division (the denominator is a sum of strengths in [0, 25]).
_TINY = 1e-300


def _cells(table, empty_cells: str):
    """[(row, col, value)] of the rules a table defines under the empty-cell reading."""
    out = []
    for i, row in enumerate(table):
        for j, v in enumerate(row):
            if v is None and empty_cells == "absent":
                continue
            out.append((i, j, 0.0 if v is None else float(v)))
    return out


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
        self.pd_cells = _cells(TABLE4_PD, readings.empty_cells)
        self.rt_cells = _cells(TABLE5_RT, readings.empty_cells)
        #: the cells that hold a rule in either table, (row, column) indices into TERMS
        self.cells = sorted({(i, j) for i, j, _ in self.pd_cells + self.rt_cells})
        index = {c: k for k, c in enumerate(self.cells)}
        # Each table's rules grouped by output value: wtaver = sum_v v S_v / sum_v S_v, where S_v
        # is the summed strength of the rules with output v (fewer operations per sample).
        self._groups = []
        for cells in (self.pd_cells, self.rt_cells):
            by_value: dict[float, list[int]] = {}
            for i, j, v in cells:
                by_value.setdefault(v, []).append(index[i, j])
            self._groups.append([(v, _picker(ks)) for v, ks in sorted(by_value.items())])

    def memberships(self, ops, x_psi, x_r):
        """(mu_psi, mu_r): the five term memberships of each input (NB..PB)."""
        mu_psi = fuzzy_laws.memberships(ops, x_psi, PSI_PEAKS[0], PSI_PEAKS[1], self.shoulder)
        mu_r = fuzzy_laws.memberships(ops, x_r, R_PEAKS[0], R_PEAKS[1], self.shoulder)
        return mu_psi, mu_r

    def strengths(self, ops, x_psi, x_r) -> list:
        """Firing strength AND(mu_row, mu_col) of each cell of :attr:`cells`, in that order."""
        mu_psi, mu_r = self.memberships(ops, x_psi, x_r)
        rows, cols = (mu_r, mu_psi) if self.rows_are_r else (mu_psi, mu_r)
        if self.product:
            return [rows[i] * cols[j] for i, j in self.cells]
        fmin = ops.fmin
        return [fmin(rows[i], cols[j]) for i, j in self.cells]

    def firing(self, ops, x_psi, x_r) -> dict:
        """{(row term, column term): strength} for every cell that holds a rule in either table."""
        s = self.strengths(ops, x_psi, x_r)
        return {(TERMS[i], TERMS[j]): s[k] for k, (i, j) in enumerate(self.cells)}

    def weights(self, ops, x_psi, x_r):
        """(omega_PD, omega_RT) by wtaver over Tables 4-5 (guarded, see the module doc)."""
        s = self.strengths(ops, x_psi, x_r)
        out = []
        for groups in self._groups:
            num = den = 0.0
            for v, pick in groups:
                g = sum(pick(s))
                den = den + g
                if v != 0.0:
                    num = num + (g if v == 1.0 else v * g)
            out.append(ops.if_else(den > 0, num / ops.fmax(den, _TINY), 0.0))
        w_pd, w_rt = out
        return w_pd, ops.if_else(w_pd + w_rt > 0, w_rt, 1.0)


def _picker(indices: list[int]):
    """A function returning the tuple of a list's items at ``indices``."""
    if len(indices) == 1:
        (k,) = indices
        return lambda s: (s[k],)
    return itemgetter(*indices)


def normalised(ops, x, x0):
    """x/x0 clipped to [-1, 1] (the quantisation factor 1/x0 of Sec. III-C); 0 when x0 is 0."""
    return ops.if_else(x0 > 0, scaling.sat(ops, x / ops.fmax(x0, _TINY), 1.0), 0.0)
