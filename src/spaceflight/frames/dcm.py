"""Direction-cosine matrices: elementary passive rotations and validation.

All matrices are *passive* (frame rotations): ``x_B = dcm_BI @ x_I``.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from spaceflight.frames._dispatch import evaluate

__all__ = ["check_dcm", "rot1", "rot2", "rot3", "rotation_about_axis"]


def _elementary(angle: Any, axis: int) -> Any:
    """Passive rotation by ``angle`` about body axis ``axis`` (1, 2 or 3), CasADi ops."""
    c = ca.cos(angle)
    s = ca.sin(angle)
    one = 1 + 0 * angle
    zero = 0 * angle
    if axis == 1:
        rows = ((one, zero, zero), (zero, c, s), (zero, -s, c))
    elif axis == 2:
        rows = ((c, zero, -s), (zero, one, zero), (s, zero, c))
    else:
        rows = ((c, s, zero), (-s, c, zero), (zero, zero, one))
    return ca.vertcat(*(ca.horzcat(*row) for row in rows))


def rotation_about_axis(angle: Any, axis: int) -> Any:
    """Passive elementary rotation about coordinate axis 1, 2 or 3.

    Parameters
    ----------
    angle : float or casadi.SX or casadi.MX
        Rotation angle [rad], right-handed about ``axis``.
    axis : int
        1, 2 or 3.

    Returns
    -------
    numpy.ndarray or casadi.SX or casadi.MX
        3x3 DCM ``dcm_BA`` with ``x_B = dcm_BA @ x_A``, where B is A rotated by ``angle``.
        For axis 3:

        .. math::
            R_3(\\theta) = \\begin{bmatrix} c & s & 0\\\\ -s & c & 0\\\\ 0 & 0 & 1\\end{bmatrix}

    References
    ----------
    Wertz, J. R. (ed.), *Spacecraft Attitude Determination and Control*, Reidel, 1978,
    App. E; Schaub & Junkins, *Analytical Mechanics of Space Systems*, 4th ed., Sec. 3.3.
    """
    if axis not in (1, 2, 3) or isinstance(axis, bool):
        raise ValueError(f"axis must be 1, 2 or 3; got {axis!r}")
    return evaluate(_elementary, [(angle, (1, 1), "angle")], static=(axis,))


def rot1(angle: Any) -> Any:
    """Passive rotation by ``angle`` [rad] about axis 1 (see :func:`rotation_about_axis`)."""
    return rotation_about_axis(angle, 1)


def rot2(angle: Any) -> Any:
    """Passive rotation by ``angle`` [rad] about axis 2 (see :func:`rotation_about_axis`)."""
    return rotation_about_axis(angle, 2)


def rot3(angle: Any) -> Any:
    """Passive rotation by ``angle`` [rad] about axis 3 (see :func:`rotation_about_axis`)."""
    return rotation_about_axis(angle, 3)


def check_dcm(dcm: ArrayLike, tolerance: float = 1e-6, name: str = "dcm") -> np.ndarray:
    """Validate a proper orthogonal 3x3 matrix and return it as a float array.

    Parameters
    ----------
    dcm : array_like, shape (3, 3)
        Candidate direction-cosine matrix [-].
    tolerance : float
        Allowed max-abs deviation of ``dcm @ dcm.T`` from identity and of the
        determinant from +1 [-].
    name : str
        Parameter name used in the error message.

    Returns
    -------
    numpy.ndarray, shape (3, 3)

    Raises
    ------
    ValueError
        If the shape is wrong, an entry is not finite, the matrix is not orthonormal
        within ``tolerance`` or it is a reflection (determinant -1).

    References
    ----------
    Markley & Crassidis, *Fundamentals of Spacecraft Attitude Determination and
    Control*, Springer, 2014, Sec. 2.6 (proper orthogonal matrices).
    """
    matrix = np.asarray(dcm, dtype=float)
    if matrix.shape != (3, 3):
        raise ValueError(f"{name} must have shape (3, 3); got shape {matrix.shape}")
    if not np.all(np.isfinite(matrix)):
        raise ValueError(f"{name} must be finite; got {matrix.tolist()}")
    deviation = float(np.max(np.abs(matrix @ matrix.T - np.eye(3))))
    determinant = float(np.linalg.det(matrix))
    if deviation > tolerance or abs(determinant - 1.0) > tolerance:
        raise ValueError(
            f"{name} must be a rotation matrix (orthonormal, det +1) within {tolerance}; "
            f"got max|M M^T - I| = {deviation:.3e}, det = {determinant:.12g}"
        )
    return matrix
