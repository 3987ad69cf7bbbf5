"""Scalar-last attitude quaternions ``q = [q1, q2, q3, q4]``, ``q4 = cos(theta/2)``.

``q_BI`` is the quaternion of the passive DCM ``dcm_BI`` (``x_B = dcm_BI @ x_I``).

Composition convention (Shuster 1993; Markley & Crassidis 2014, Sec. 2.9.3)::

    q_CA = q_multiply(q_CB, q_BA)   <=>   dcm_CA = dcm_CB @ dcm_BA

i.e. the product is written in the same order as the DCMs.  With scalar-last
quaternions this is the "natural order" product

.. math::
    p \\otimes q = \\begin{bmatrix} p_4 \\mathbf{q} + q_4 \\mathbf{p} - \\mathbf{p}\\times
    \\mathbf{q} \\\\ p_4 q_4 - \\mathbf{p}\\cdot\\mathbf{q} \\end{bmatrix},

which equals the Hamilton product taken in the reverse order.

:func:`q_multiply`, :func:`q_conjugate`, :func:`q_normalize`, :func:`q_to_dcm`,
:func:`q_kinematics_matrix`, :func:`q_dot` and :func:`q_rotate_vector` accept CasADi
``SX``/``MX`` (returning expressions) or numbers (returning NumPy arrays); each is one
implementation written with CasADi operations.  Numeric inputs may be stacked
(``(N, 4)`` quaternions give ``(N, 3, 3)`` DCMs): the cached Function is mapped.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from spaceflight.frames._dispatch import evaluate, is_symbolic, skew
from spaceflight.frames.dcm import check_dcm

__all__ = [
    "check_unit_quaternion",
    "dcm_to_q",
    "q_conjugate",
    "q_dot",
    "q_from_axis_angle",
    "q_kinematics_matrix",
    "q_multiply",
    "q_normalize",
    "q_rotate_vector",
    "q_to_axis_angle",
    "q_to_dcm",
]

_Q = (4, 1)
_V = (3, 1)


# ----------------------------------------------------------------- expression builders
def _q_multiply(p: Any, q: Any) -> Any:
    pv, p4 = p[0:3], p[3]
    qv, q4 = q[0:3], q[3]
    vector = p4 * qv + q4 * pv - ca.cross(pv, qv)
    return ca.vertcat(vector, p4 * q4 - ca.dot(pv, qv))


def _q_conjugate(q: Any) -> Any:
    return ca.vertcat(-q[0:3], q[3])


def _q_normalize(q: Any) -> Any:
    return q / ca.norm_2(q)


def _q_to_dcm(q: Any) -> Any:
    qv, q4 = q[0:3], q[3]
    return (q4**2 - ca.dot(qv, qv)) * ca.DM.eye(3) + 2 * (qv @ qv.T) - 2 * q4 * skew(qv)


def _q_kinematics_matrix(q: Any) -> Any:
    qv, q4 = q[0:3], q[3]
    return ca.vertcat(q4 * ca.DM.eye(3) + skew(qv), -qv.T)


def _q_dot(q: Any, omega: Any) -> Any:
    return 0.5 * (_q_kinematics_matrix(q) @ omega)


def _q_rotate_vector(q: Any, vector: Any) -> Any:
    return _q_to_dcm(q) @ vector


# ----------------------------------------------------------------------- public API
def check_unit_quaternion(q: ArrayLike, tolerance: float = 1e-6, name: str = "q") -> np.ndarray:
    """Validate a numeric unit quaternion and return it as a float array.

    Parameters
    ----------
    q : array_like, shape (4,)
        Scalar-last quaternion [-].
    tolerance : float
        Allowed ``| ||q|| - 1 |`` [-].
    name : str
        Parameter name used in the error message.

    Returns
    -------
    numpy.ndarray, shape (4,)
        ``q`` unchanged (not renormalised).

    Raises
    ------
    ValueError
        Wrong shape, non-finite entries, or norm farther than ``tolerance`` from 1.

    References
    ----------
    Markley & Crassidis (2014), *Fundamentals of Spacecraft Attitude Determination
    and Control*, Sec. 2.9.
    """
    array = np.asarray(q, dtype=float)
    if array.shape != (4,):
        raise ValueError(f"{name} must be a quaternion of shape (4,); got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite; got {array.tolist()}")
    norm = float(np.linalg.norm(array))
    if abs(norm - 1.0) > tolerance:
        raise ValueError(
            f"{name} must be a unit quaternion (| |q| - 1 | <= {tolerance}); "
            f"got {array.tolist()} with norm {norm:.12g}"
        )
    return array


def q_multiply(q_CB: Any, q_BA: Any) -> Any:
    """Compose two rotations: ``q_CA = q_CB (x) q_BA``, matching ``dcm_CA = dcm_CB @ dcm_BA``.

    Parameters
    ----------
    q_CB : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion of the second rotation (B to C) [-].
    q_BA : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion of the first rotation (A to B) [-].

    Returns
    -------
    numpy.ndarray (4,) or casadi expression (4x1)
        ``q_CA``.

    Notes
    -----
    .. math::
        p \\otimes q = \\begin{bmatrix} p_4 \\mathbf{q} + q_4 \\mathbf{p}
        - \\mathbf{p}\\times\\mathbf{q} \\\\ p_4 q_4 - \\mathbf{p}\\cdot\\mathbf{q}
        \\end{bmatrix}, \\qquad A(p\\otimes q) = A(p)\\,A(q)

    References
    ----------
    Shuster, M. D., "A Survey of Attitude Representations", J. Astronaut. Sci. 41(4),
    1993, Sec. 5 (quaternion composition in natural order); Markley & Crassidis (2014),
    Sec. 2.9.3.
    """
    return evaluate(_q_multiply, [(q_CB, _Q, "q_CB"), (q_BA, _Q, "q_BA")])


def q_conjugate(q: Any) -> Any:
    """Conjugate ``[-q1, -q2, -q3, q4]``: the inverse rotation for a unit quaternion.

    Parameters
    ----------
    q : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion ``q_BA`` [-].

    Returns
    -------
    numpy.ndarray (4,) or casadi expression
        ``q_AB``.

    References
    ----------
    Markley & Crassidis (2014), Sec. 2.9.
    """
    return evaluate(_q_conjugate, [(q, _Q, "q")])


def q_normalize(q: Any) -> Any:
    """Divide a quaternion by its Euclidean norm.

    Parameters
    ----------
    q : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion with non-zero norm [-].

    Returns
    -------
    numpy.ndarray (4,) or casadi expression

    Raises
    ------
    ValueError
        For numeric input of (near) zero norm (< 1e-300), where no direction exists.

    References
    ----------
    Markley & Crassidis (2014), Sec. 2.9.
    """
    if not is_symbolic(q):
        norms = np.linalg.norm(np.asarray(q, dtype=float), axis=-1)
        if not np.all(norms > 1e-300):
            raise ValueError(f"q must have a non-zero norm to be normalised; got {q!r}")
    return evaluate(_q_normalize, [(q, _Q, "q")])


def q_to_dcm(q_BI: Any) -> Any:
    """Passive DCM ``dcm_BI`` of the scalar-last quaternion ``q_BI``.

    Parameters
    ----------
    q_BI : array_like (4,) or casadi.SX/MX (4x1)
        Unit quaternion [-] (not renormalised here: a non-unit input gives a
        non-orthogonal matrix; validate with :func:`check_unit_quaternion`).

    Returns
    -------
    numpy.ndarray (3, 3) or casadi expression (3x3)
        ``dcm_BI`` with ``x_B = dcm_BI @ x_I``.

    Notes
    -----
    .. math::
        A(q) = (q_4^2 - \\mathbf{q}^T\\mathbf{q}) I_3 + 2\\mathbf{q}\\mathbf{q}^T
        - 2 q_4 [\\mathbf{q}\\times]

    ISEE-3 study (seed 002) eq. 17 (its minus signs are lost in the text extraction).

    References
    ----------
    Wertz (1978), *Spacecraft Attitude Determination and Control*, eq. 12-13a;
    Markley & Crassidis (2014), Sec. 2.9.3.
    """
    return evaluate(_q_to_dcm, [(q_BI, _Q, "q_BI")])


def q_kinematics_matrix(q_BI: Any) -> Any:
    """The 4x3 matrix :math:`\\Xi(q)` of the quaternion kinematics.

    Parameters
    ----------
    q_BI : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion [-].

    Returns
    -------
    numpy.ndarray (4, 3) or casadi expression (4x3)

    Notes
    -----
    .. math::
        \\Xi(q) = \\begin{bmatrix} q_4 I_3 + [\\mathbf{q}\\times] \\\\ -\\mathbf{q}^T
        \\end{bmatrix}, \\qquad \\dot q = \\tfrac12 \\Xi(q)\\,\\omega_{BI,B}

    Derivation: with the passive DCM, :math:`\\dot A = -[\\omega\\times] A`; a small
    rotation over ``dt`` is ``dq = [omega dt / 2, 1]`` composed on the left,
    ``q(t+dt) = dq (x) q(t)``; expanding the product above gives
    :math:`\\dot q = \\tfrac12 [\\omega; 0] \\otimes q = \\tfrac12\\Xi(q)\\omega`.
    The ISEE-3 study (seed 002) eq. 15 writes ``Q = 1/2 [[q x] + q4 I; -q^T]`` with the
    minus sign of the last row lost in extraction; this is that matrix without 1/2.

    References
    ----------
    Markley & Crassidis (2014), Sec. 3.1 (quaternion kinematics, ``Xi(q)``);
    Wertz (1978), Sec. 17.1; Shuster (1993), Sec. 8 (kinematics).
    """
    return evaluate(_q_kinematics_matrix, [(q_BI, _Q, "q_BI")])


def q_dot(q_BI: Any, omega_BI_B: Any) -> Any:
    """Quaternion time derivative ``q_dot = 1/2 Xi(q) omega_BI_B``.

    Parameters
    ----------
    q_BI : array_like (4,) or casadi.SX/MX (4x1)
        Scalar-last quaternion of ``dcm_BI`` [-].
    omega_BI_B : array_like (3,) or casadi.SX/MX (3x1)
        Angular velocity of B relative to I, expressed in B [rad/s].

    Returns
    -------
    numpy.ndarray (4,) or casadi expression (4x1)
        Time derivative of ``q_BI`` [1/s].

    Notes
    -----
    .. math:: \\dot q = \\tfrac12 \\Xi(q)\\,\\omega_{BI,B}

    See :func:`q_kinematics_matrix` for the derivation and the seed's eq. 15.

    References
    ----------
    Markley & Crassidis (2014), Sec. 3.1; ISEE-3 study (seed 002) eq. 15.
    """
    return evaluate(_q_dot, [(q_BI, _Q, "q_BI"), (omega_BI_B, _V, "omega_BI_B")])


def q_rotate_vector(q_BI: Any, x_I: Any) -> Any:
    """Components in B of a vector given in I: ``x_B = dcm_BI(q_BI) @ x_I``.

    Parameters
    ----------
    q_BI : array_like (4,) or casadi.SX/MX (4x1)
        Unit scalar-last quaternion [-].
    x_I : array_like (3,) or casadi.SX/MX (3x1)
        Vector expressed in I [any unit].

    Returns
    -------
    numpy.ndarray (3,) or casadi expression (3x1)
        ``x_B`` [same unit as ``x_I``].

    References
    ----------
    Markley & Crassidis (2014), Sec. 2.9.3.
    """
    return evaluate(_q_rotate_vector, [(q_BI, _Q, "q_BI"), (x_I, _V, "x_I")])


def dcm_to_q(dcm_BI: ArrayLike, tolerance: float = 1e-6) -> np.ndarray:
    """Quaternion of a DCM, robust for every rotation angle including 180 deg.

    Uses Shepperd's method as given by Markley: of the four candidate vectors
    :math:`4 q_k\\, q` (k = 1..4), the one built on the largest of
    ``trace(A), A11, A22, A33`` is normalised, so no division by a small number occurs.
    The ISEE-3 study's eq. 14 (``q4 = 1/2 sqrt(1 + trace)``,
    ``q = (r23 - r32, r31 - r13, r12 - r21) / (4 q4)``) is the trace branch only and
    fails as ``q4 -> 0`` (rotations near 180 deg).

    Parameters
    ----------
    dcm_BI : array_like, shape (3, 3) or (N, 3, 3)
        Passive rotation matrix [-] (or a stack of N, giving an (N, 4) result).
    tolerance : float
        Orthonormality tolerance passed to :func:`spaceflight.frames.dcm.check_dcm`.

    Returns
    -------
    numpy.ndarray, shape (4,)
        Unit scalar-last ``q_BI`` with ``q4 >= 0`` (the sign is chosen; ``q`` and ``-q``
        are the same rotation).

    Raises
    ------
    ValueError
        If ``dcm_BI`` is not a rotation matrix within ``tolerance``.

    Notes
    -----
    .. math::
        4 q_4 \\mathbf{q} = \\begin{bmatrix} A_{23}-A_{32} \\\\ A_{31}-A_{13} \\\\
        A_{12}-A_{21}\\end{bmatrix},\\quad 4 q_4^2 = 1 + \\mathrm{tr} A, \\quad
        4 q_1^2 = 1 + 2A_{11} - \\mathrm{tr} A, \\ldots

    References
    ----------
    Shepperd, S. W., "Quaternion from Rotation Matrix", J. Guidance Control 1(3), 1978;
    Markley, F. L., "Unit Quaternion from Rotation Matrix", J. Guidance Control Dyn.
    31(2), 2008; Markley & Crassidis (2014), Sec. 2.9.3.
    """
    stack = np.asarray(dcm_BI, dtype=float)
    if stack.ndim == 3:
        return np.array([dcm_to_q(matrix, tolerance) for matrix in stack])
    a = check_dcm(dcm_BI, tolerance, "dcm_BI")
    trace = a[0, 0] + a[1, 1] + a[2, 2]
    candidates = (
        [1 + 2 * a[0, 0] - trace, a[0, 1] + a[1, 0], a[0, 2] + a[2, 0], a[1, 2] - a[2, 1]],
        [a[1, 0] + a[0, 1], 1 + 2 * a[1, 1] - trace, a[1, 2] + a[2, 1], a[2, 0] - a[0, 2]],
        [a[2, 0] + a[0, 2], a[2, 1] + a[1, 2], 1 + 2 * a[2, 2] - trace, a[0, 1] - a[1, 0]],
        [a[1, 2] - a[2, 1], a[2, 0] - a[0, 2], a[0, 1] - a[1, 0], 1 + trace],
    )
    choice = int(np.argmax([a[0, 0], a[1, 1], a[2, 2], trace]))
    q = np.array(candidates[choice], dtype=float)
    q /= np.linalg.norm(q)
    return -q if q[3] < 0 else q


def q_from_axis_angle(axis: ArrayLike, angle: float) -> np.ndarray:
    """Quaternion of a frame rotation by ``angle`` about the unit ``axis``.

    Parameters
    ----------
    axis : array_like, shape (3,)
        Rotation axis (Euler axis) [-]; any non-zero length, it is normalised.
    angle : float
        Right-handed rotation angle of the frame [rad].

    Returns
    -------
    numpy.ndarray, shape (4,)
        :math:`q = [\\mathbf{e}\\sin(\\theta/2),\\ \\cos(\\theta/2)]`, whose DCM is
        :math:`\\cos\\theta I + (1-\\cos\\theta)\\mathbf{e}\\mathbf{e}^T
        - \\sin\\theta[\\mathbf{e}\\times]`.

    Raises
    ------
    ValueError
        If ``axis`` is not a finite non-zero 3-vector or ``angle`` is not finite.

    References
    ----------
    Markley & Crassidis (2014), Sec. 2.7-2.9 (Euler axis/angle).
    """
    e = np.asarray(axis, dtype=float)
    if e.shape != (3,) or not np.all(np.isfinite(e)) or not np.linalg.norm(e) > 0:
        raise ValueError(f"axis must be a finite non-zero 3-vector; got {axis!r}")
    if not np.isfinite(angle):
        raise ValueError(f"angle must be finite [rad]; got {angle!r}")
    e = e / np.linalg.norm(e)
    return np.concatenate([e * np.sin(0.5 * angle), [np.cos(0.5 * angle)]])


def q_to_axis_angle(q: ArrayLike, tolerance: float = 1e-6) -> tuple[np.ndarray, float]:
    """Euler axis and angle of a unit quaternion.

    Parameters
    ----------
    q : array_like, shape (4,)
        Unit scalar-last quaternion [-].
    tolerance : float
        Unit-norm tolerance (:func:`check_unit_quaternion`).

    Returns
    -------
    axis : numpy.ndarray, shape (3,)
        Unit rotation axis [-]; for the identity rotation (angle 0) the axis is
        undefined and ``[1, 0, 0]`` is returned by convention.
    angle : float
        Rotation angle in ``[0, pi]`` [rad] (``q`` is sign-flipped to ``q4 >= 0``).

    Notes
    -----
    .. math:: \\theta = 2\\,\\mathrm{atan2}(\\lVert\\mathbf{q}\\rVert, q_4)

    References
    ----------
    Markley & Crassidis (2014), Sec. 2.9.
    """
    array = check_unit_quaternion(q, tolerance)
    if array[3] < 0:
        array = -array
    vector_norm = float(np.linalg.norm(array[:3]))
    angle = 2.0 * float(np.arctan2(vector_norm, array[3]))
    if vector_norm == 0.0:
        return np.array([1.0, 0.0, 0.0]), 0.0
    return array[:3] / vector_norm, angle
