"""Kinematics (1)-(2): the planar rotation from the body frame {B} to the inertial frame {I}.

Convention (the standard marine one, North-East-Down): {I} has x to the north, y to the east
and z down; {B} has x forward, y to starboard and z down, with its origin at the centre of mass.
The yaw angle psi turns {B} about the common z axis (down), so psi is measured from north,
positive clockwise seen from above (a turn to starboard increases psi).

(1) states eta_dot = R(psi) nu with eta = (x, y, psi) and nu = (u, v, r); the columns of R(psi)
are the body axes expressed in {I}. The derivation builds {B} from {I} by that one rotation
(``sympy.physics.vector``) and reads off the direction cosine matrix; nothing is typed by hand.
This module generates no law: :func:`rotation` is used by ``derivations/wl3_model.py``.
"""

from __future__ import annotations

import sympy as sp
from sympy.physics.vector import ReferenceFrame

from sptoc.derivations.record import Equation, Notes, Section, is_zero

NOTES = Notes("kinematics")
psi = sp.Symbol("psi", real=True)


def rotation(angle=psi) -> sp.Matrix:
    """R(psi) of (1): components in {I} = R(psi) * components in {B} (NED, yaw about z down)."""
    inertial = ReferenceFrame("I")
    body = inertial.orientnew("B", "Axis", [angle, inertial.z])
    return inertial.dcm(body)


def printed_rotation(angle=psi) -> sp.Matrix:
    """R(psi) as printed in (2): a 2x3 matrix."""
    return sp.Matrix([[sp.sin(angle), sp.cos(angle), 0], [0, 0, 1]])


def check_rotation() -> Equation:
    """(1)-(2): the printed 2x3 matrix is rows 2-3 of the derived rotation (first row missing)."""
    R, P = rotation(), printed_rotation()
    # the note's claims: R is a rotation, and the printed rows are rows 2 and 3 of R
    assert is_zero(R.T * R - sp.eye(3)) and is_zero(R.det() - 1)
    assert is_zero(P - R[1:, :])
    same = P.shape == R.shape and is_zero(P - R)
    return Equation(
        number="1-2",
        title="rotation R(psi) from {B} to {I}",
        printed=P,
        derived=R,
        verdict="confirmed" if same else "erratum",
        corrected=None if same else R,
        note=NOTES("1-2"),
    )


def build() -> Section:
    return Section(
        module="kinematics",
        title="Kinematics (1)-(2)",
        intro=NOTES("intro"),
        equations=[check_rotation()],
    )
