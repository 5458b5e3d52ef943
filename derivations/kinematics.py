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
from sptoc.derivations.record import Equation, Section, is_zero
from sympy.physics.vector import ReferenceFrame

psi = sp.Symbol("psi", real=True)


def rotation(angle=psi) -> sp.Matrix:
    """R(psi) of (1): components in {I} = R(psi) * components in {B} (NED, yaw about z down)."""
    inertial = ReferenceFrame("I")
    body = inertial.orientnew("B", "Axis", [angle, inertial.z])
    return inertial.dcm(body)


def printed_rotation(angle=psi) -> sp.Matrix:
    """R(psi) as printed in (2): a 2x3 matrix."""
    return sp.Matrix([[sp.sin(angle), sp.cos(angle), 0], [0, 0, 1]])


def build() -> Section:
    R = rotation()
    P = printed_rotation()
    # R is a rotation: orthogonal with determinant 1 (checked exactly).
    assert is_zero(R.T * R - sp.eye(3)) and is_zero(R.det() - 1)
    # The printed rows are rows 2 and 3 of R: its first row (the north rate) is missing.
    assert is_zero(P - R[1:, :])
    eq = Equation(
        number="1-2",
        title="rotation R(psi) from {B} to {I}",
        printed=P,
        derived=R,
        verdict="erratum",
        corrected=R,
        note=r"""
(2) prints a $2\times 3$ matrix, which cannot map $\nu = (u, v, r)$ to
$\dot\eta = (\dot x, \dot y, \dot\psi)$ in (1). Its two rows are exactly rows 2 and 3 of the
derived $R(\psi)$ (checked): the first row $(\cos\psi, -\sin\psi, 0)$, which gives
$\dot x = u\cos\psi - v\sin\psi$, is missing. Derived with the standard marine (NED) convention:
$x$ north, $y$ east, $z$ down, $\psi$ from north, positive clockwise seen from above, so that
$\dot x = u\cos\psi - v\sin\psi$, $\dot y = u\sin\psi + v\cos\psi$, $\dot\psi = r$.
$R(\psi)$ is orthogonal with $\det R = 1$ (checked exactly).
""",
    )
    return Section(
        module="kinematics",
        title="Kinematics (1)-(2)",
        intro=r"""
The body frame $\{B\}$ (origin at the centre of mass, $x$ forward, $y$ starboard, $z$ down) is
obtained from the inertial frame $\{I\}$ ($x$ north, $y$ east, $z$ down) by one rotation
$\psi$ about $z$. The columns of $R(\psi)$ are the body axes expressed in $\{I\}$, read off as the
direction cosine matrix of that rotation (`sympy.physics.vector`). The corrected $R(\psi)$ is
the kinematics inside the generated `wl3_rhs` (model (3)).
""",
        equations=[eq],
    )
