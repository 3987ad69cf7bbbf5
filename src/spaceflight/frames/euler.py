"""All twelve Euler-angle sequences: DCMs, extraction from DCMs and angle kinematics.

A sequence ``"i-j-k"`` (or ``"ijk"``) means: rotate the frame by ``theta1`` about axis
``i``, then by ``theta2`` about the new axis ``j``, then by ``theta3`` about the newest
axis ``k``.  The passive DCM is

.. math:: A_{BI} = R_k(\\theta_3)\\, R_j(\\theta_2)\\, R_i(\\theta_1)

with :func:`rot1`, :func:`rot2`, :func:`rot3` the passive elementary rotations.
Asymmetric sequences (``i, j, k`` all different: 1-2-3, 1-3-2, 2-1-3, 2-3-1, 3-1-2,
3-2-1) are singular at ``theta2 = +-pi/2``; symmetric ones (``k == i``: 1-2-1, 1-3-1,
2-1-2, 2-3-2, 3-1-3, 3-2-3) at ``theta2 = 0`` or ``pi``.

At a singularity :func:`dcm_to_euler` raises :class:`EulerSingularityError` unless
``allow_singular=True``, in which case it returns the standard convention
``theta1 = 0`` with the whole rotation about the (then parallel) first and third axes
put into ``theta3`` (the convention of the ISEE-3 study, seed 002, Sec. 6.2, which plots
precession + spin as the spin angle).  :func:`euler_rates_matrix_inverse` and
:func:`euler_angle_rates` raise :class:`EulerSingularityError` for numeric input;
symbolic input returns the expression (which divides by ``cos theta2`` or
``sin theta2``).

:func:`euler_to_dcm`, :func:`euler_rates_matrix`, :func:`euler_rates_matrix_inverse` and
:func:`euler_angle_rates` accept CasADi ``SX``/``MX`` angles (returning expressions) or
numbers (returning NumPy arrays): one implementation written with CasADi operations.
Numeric inputs may be stacked (``(N, 3)`` angles give ``(N, 3, 3)`` DCMs).
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np
from numpy.typing import ArrayLike

from spaceflight.frames._dispatch import evaluate, is_symbolic
from spaceflight.frames.dcm import _elementary, check_dcm, rot1, rot2, rot3

__all__ = [
    "EULER_SEQUENCES",
    "EulerSingularityError",
    "dcm_to_euler",
    "euler_angle_rates",
    "euler_rates_matrix",
    "euler_rates_matrix_inverse",
    "euler_to_dcm",
    "parse_sequence",
    "rot1",
    "rot2",
    "rot3",
]

EULER_SEQUENCES: tuple[str, ...] = (
    "1-2-1", "1-2-3", "1-3-1", "1-3-2",
    "2-1-2", "2-1-3", "2-3-1", "2-3-2",
    "3-1-2", "3-1-3", "3-2-1", "3-2-3",
)  # fmt: skip

_DEFAULT_SINGULARITY_TOLERANCE = 1e-8


class EulerSingularityError(ValueError):
    """An Euler-angle representation is singular (gimbal lock) at the given attitude."""


def parse_sequence(sequence: str | tuple[int, int, int]) -> tuple[int, int, int]:
    """Parse an Euler sequence such as ``"213"``, ``"2-1-3"`` or ``(2, 1, 3)``.

    Parameters
    ----------
    sequence : str or tuple of int
        Three axis numbers from {1, 2, 3}, consecutive ones different.

    Returns
    -------
    tuple of int
        ``(i, j, k)``, 1-based axis numbers.

    Raises
    ------
    ValueError
        Naming the sequence given and listing the 12 valid ones.
    """
    if isinstance(sequence, str):
        digits = sequence.replace("-", "").strip()
        axes = tuple(int(c) for c in digits) if digits.isdigit() else ()
    else:
        try:
            axes = tuple(int(a) for a in sequence)
        except (TypeError, ValueError):
            axes = ()
    valid = (
        len(axes) == 3
        and all(a in (1, 2, 3) for a in axes)
        and axes[0] != axes[1]
        and axes[1] != axes[2]
    )
    if not valid:
        raise ValueError(
            f"sequence must be one of the 12 Euler sequences {', '.join(EULER_SEQUENCES)} "
            f"(written '213' or '2-1-3'); got {sequence!r}"
        )
    return axes  # type: ignore[return-value]


def _is_symmetric(axes: tuple[int, int, int]) -> bool:
    return axes[0] == axes[2]


def _parity(axes: tuple[int, int, int]) -> int:
    """+1 when (i, j, third axis) is a cyclic permutation of (1, 2, 3), else -1."""
    i, j = axes[0], axes[1]
    return 1 if (j - i) % 3 == 1 else -1


def _unit(axis: int) -> ca.DM:
    e = ca.DM.zeros(3, 1)
    e[axis - 1] = 1.0
    return e


# ----------------------------------------------------------------- expression builders
def _euler_to_dcm(angles: Any, axes: tuple[int, int, int]) -> Any:
    i, j, k = axes
    return _elementary(angles[2], k) @ _elementary(angles[1], j) @ _elementary(angles[0], i)


def _euler_rates_matrix(angles: Any, axes: tuple[int, int, int]) -> Any:
    i, j, k = axes
    r3 = _elementary(angles[2], k)
    r2 = _elementary(angles[1], j)
    column1 = r3 @ r2 @ _unit(i)
    column2 = r3 @ _unit(j)
    column3 = _unit(k) + 0 * angles[0]
    return ca.horzcat(column1, column2, column3)


def _inverse_3x3(m: Any) -> Any:
    cofactor = ca.vertcat(
        ca.horzcat(
            m[1, 1] * m[2, 2] - m[1, 2] * m[2, 1],
            m[0, 2] * m[2, 1] - m[0, 1] * m[2, 2],
            m[0, 1] * m[1, 2] - m[0, 2] * m[1, 1],
        ),
        ca.horzcat(
            m[1, 2] * m[2, 0] - m[1, 0] * m[2, 2],
            m[0, 0] * m[2, 2] - m[0, 2] * m[2, 0],
            m[0, 2] * m[1, 0] - m[0, 0] * m[1, 2],
        ),
        ca.horzcat(
            m[1, 0] * m[2, 1] - m[1, 1] * m[2, 0],
            m[0, 1] * m[2, 0] - m[0, 0] * m[2, 1],
            m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0],
        ),
    )
    determinant = m[0, 0] * cofactor[0, 0] + m[0, 1] * cofactor[1, 0] + m[0, 2] * cofactor[2, 0]
    return cofactor / determinant


def _euler_rates_matrix_inverse(angles: Any, axes: tuple[int, int, int]) -> Any:
    return _inverse_3x3(_euler_rates_matrix(angles, axes))


def _euler_angle_rates(angles: Any, omega: Any, axes: tuple[int, int, int]) -> Any:
    return _euler_rates_matrix_inverse(angles, axes) @ omega


# ----------------------------------------------------------------------- public API
def euler_to_dcm(angles: Any, sequence: str | tuple[int, int, int]) -> Any:
    """Passive DCM ``dcm_BI`` of Euler angles in any of the 12 sequences.

    Parameters
    ----------
    angles : array_like (3,) or casadi.SX/MX (3x1)
        ``[theta1, theta2, theta3]`` [rad], in the order the rotations are applied.
    sequence : str or tuple of int
        For example ``"3-1-3"``, ``"321"``, ``(2, 1, 3)``.

    Returns
    -------
    numpy.ndarray (3, 3) or casadi expression (3x3)
        ``dcm_BI`` with ``x_B = dcm_BI @ x_I``.

    Notes
    -----
    .. math:: A_{BI} = R_k(\\theta_3) R_j(\\theta_2) R_i(\\theta_1)

    For 3-1-3 this is eq. 10 and for 2-1-3 eq. 18 of the ISEE-3 study (seed 002);
    the extracted text of both lost their minus signs (for example ``A_32 = -c1 s2``
    for 3-1-3 and ``A_32 = -s2`` for 2-1-3).

    References
    ----------
    Wertz (1978), App. E (all 12 sequences); Schaub & Junkins, *Analytical Mechanics of
    Space Systems*, 4th ed., Sec. 3.2 and App. B; Diebel, J., "Representing Attitude:
    Euler Angles, Unit Quaternions, and Rotation Vectors", Stanford, 2006.
    """
    axes = parse_sequence(sequence)
    return evaluate(_euler_to_dcm, [(angles, (3, 1), "angles")], static=(axes,))


def _check_rates_singularity(angles: Any, axes: tuple[int, int, int], tolerance: float) -> None:
    if is_symbolic(angles):
        return
    values = np.asarray(angles, dtype=float)
    if values.shape == (3, 1):
        values = values.reshape(3)
    if values.shape[-1:] != (3,) or values.ndim > 2:
        raise ValueError(f"angles must have shape (3,) or (N, 3); got shape {values.shape}")
    theta2 = values.reshape(-1, 3)[:, 1]
    measure = np.abs(np.sin(theta2)) if _is_symmetric(axes) else np.abs(np.cos(theta2))
    if np.any(measure < tolerance):
        worst = int(np.argmin(measure))
        kind = "sin" if _is_symmetric(axes) else "cos"
        raise EulerSingularityError(
            f"Euler sequence {'-'.join(map(str, axes))} is singular at theta2 = "
            f"{theta2[worst]!r} rad (|{kind}(theta2)| = {measure[worst]:.3e} < {tolerance:.1e}); "
            "the angle rates are undefined there (use quaternions)"
        )


def euler_rates_matrix(angles: Any, sequence: str | tuple[int, int, int]) -> Any:
    """Matrix ``B(theta)`` of the Euler kinematics ``omega_BI_B = B(theta) theta_dot``.

    Parameters
    ----------
    angles : array_like (3,) or casadi.SX/MX (3x1)
        Euler angles [rad].
    sequence : str or tuple of int
        Euler sequence, for example ``"2-1-3"``.

    Returns
    -------
    numpy.ndarray (3, 3) or casadi expression (3x3)
        ``B`` [-]; always defined (it is the inverse that is singular).

    Notes
    -----
    Each rate contributes about its own axis, carried into B by the later rotations:

    .. math::
        \\omega_{BI,B} = R_k(\\theta_3)R_j(\\theta_2)\\,e_i\\,\\dot\\theta_1
        + R_k(\\theta_3)\\,e_j\\,\\dot\\theta_2 + e_k\\,\\dot\\theta_3

    References
    ----------
    Schaub & Junkins, 4th ed., Sec. 3.2.4 and App. B; Wertz (1978), Sec. 16.1 and
    App. E.
    """
    axes = parse_sequence(sequence)
    return evaluate(_euler_rates_matrix, [(angles, (3, 1), "angles")], static=(axes,))


def euler_rates_matrix_inverse(
    angles: Any,
    sequence: str | tuple[int, int, int],
    singularity_tolerance: float = _DEFAULT_SINGULARITY_TOLERANCE,
) -> Any:
    """Inverse ``B^-1(theta)`` with ``theta_dot = B^-1(theta) omega_BI_B``.

    Parameters
    ----------
    angles : array_like (3,) or casadi.SX/MX (3x1)
        Euler angles [rad].
    sequence : str or tuple of int
        Euler sequence.
    singularity_tolerance : float
        Numeric input with ``|cos theta2|`` (asymmetric) or ``|sin theta2|`` (symmetric)
        below this raises :class:`EulerSingularityError` [-].

    Returns
    -------
    numpy.ndarray (3, 3) or casadi expression (3x3)

    Notes
    -----
    For 2-1-3 (ISEE-3 study, seed 002, eq. 19; its extracted text lost the sign of
    the (2,2) entry):

    .. math::
        B^{-1} = \\begin{bmatrix} s_3/c_2 & c_3/c_2 & 0 \\\\ c_3 & -s_3 & 0 \\\\
        s_3 s_2/c_2 & c_3 s_2/c_2 & 1 \\end{bmatrix}

    References
    ----------
    Schaub & Junkins, 4th ed., App. B; Wertz (1978), App. E.
    """
    axes = parse_sequence(sequence)
    _check_rates_singularity(angles, axes, singularity_tolerance)
    return evaluate(_euler_rates_matrix_inverse, [(angles, (3, 1), "angles")], static=(axes,))


def euler_angle_rates(
    angles: Any,
    omega_BI_B: Any,
    sequence: str | tuple[int, int, int],
    singularity_tolerance: float = _DEFAULT_SINGULARITY_TOLERANCE,
) -> Any:
    """Euler angle rates ``theta_dot = B^-1(theta) omega_BI_B``.

    Parameters
    ----------
    angles : array_like (3,) or casadi.SX/MX (3x1)
        Euler angles of ``dcm_BI`` [rad].
    omega_BI_B : array_like (3,) or casadi.SX/MX (3x1)
        Angular velocity of B relative to I in B [rad/s].
    sequence : str or tuple of int
        Euler sequence.
    singularity_tolerance : float
        See :func:`euler_rates_matrix_inverse`.

    Returns
    -------
    numpy.ndarray (3,) or casadi expression (3x1)
        ``[theta1_dot, theta2_dot, theta3_dot]`` [rad/s].

    References
    ----------
    Schaub & Junkins, 4th ed., App. B; ISEE-3 study (seed 002) eq. 19.
    """
    axes = parse_sequence(sequence)
    _check_rates_singularity(angles, axes, singularity_tolerance)
    return evaluate(
        _euler_angle_rates,
        [(angles, (3, 1), "angles"), (omega_BI_B, (3, 1), "omega_BI_B")],
        static=(axes,),
    )


def _dcm_to_euler_expr(a: Any, axes: tuple[int, int, int], tolerance: float) -> tuple[Any, Any]:
    """Euler angles and the singularity margin of a DCM, as CasADi expressions.

    The one formula of :func:`dcm_to_euler` and :func:`dcm_to_euler_expression`; see the
    former's Notes. ``margin`` is :math:`|\\cos\\theta_2|` (asymmetric) or
    :math:`\\sin\\theta_2` (symmetric), computed from the matrix entries so that it keeps
    full precision next to the singularity. Where it is below ``tolerance``,
    :math:`\\theta_1 = 0` and the whole rotation about the (then parallel) first and
    third axes is in :math:`\\theta_3`.
    """
    i, j = axes[0] - 1, axes[1] - 1
    k = 3 - i - j
    eps = _parity(axes)
    if _is_symmetric(axes):
        margin = ca.sqrt(a[i, j] ** 2 + a[i, k] ** 2)
        theta2 = ca.atan2(margin, a[i, i])
        theta1 = ca.atan2(a[i, j], -eps * a[i, k])
        theta3 = ca.atan2(a[j, i], eps * a[k, i])
    else:
        margin = ca.sqrt(a[k, j] ** 2 + a[k, k] ** 2)
        theta2 = ca.atan2(eps * a[k, i], margin)
        theta1 = ca.atan2(-eps * a[k, j], a[k, k])
        theta3 = ca.atan2(-eps * a[j, i], a[i, i])
    # theta1 = 0: A = R_k3(theta3) R_j(theta2)  ->  R_k3(theta3) = A R_j(theta2)^T
    third = axes[2] - 1
    m = ca.mtimes(a, _elementary(theta2, axes[1]).T)
    b, c = (third + 1) % 3, (third + 2) % 3
    singular = margin < tolerance
    theta1 = ca.if_else(singular, 0.0, theta1)
    theta3 = ca.if_else(singular, ca.atan2(m[b, c], m[b, b]), theta3)
    return ca.vertcat(theta1, theta2, theta3), margin


def dcm_to_euler_expression(
    dcm_BI: Any,
    sequence: str | tuple[int, int, int],
    singularity_tolerance: float = _DEFAULT_SINGULARITY_TOLERANCE,
) -> tuple[Any, Any]:
    """Euler angles [rad] and singularity margin [-] of a DCM, symbolic or numeric.

    The formulas of :func:`dcm_to_euler` without its checks, for dynamics and optimal
    control: at the singularity (margin below ``singularity_tolerance``) the angles
    follow the convention ``theta1 = 0`` instead of raising.

    Parameters
    ----------
    dcm_BI : casadi 3x3 or array_like (3, 3)
        Passive rotation matrix.
    sequence : str or tuple of int
        Euler sequence.
    singularity_tolerance : float
        Width of the singular band of the margin [-].

    Returns
    -------
    angles : casadi 3x1 or numpy.ndarray (3,)
        ``[theta1, theta2, theta3]`` [rad].
    margin : casadi scalar or float
        :math:`|\\cos\\theta_2|` (asymmetric) or :math:`\\sin\\theta_2` (symmetric).
    """
    axes = parse_sequence(sequence)
    return evaluate(
        _dcm_to_euler_expr, [(dcm_BI, (3, 3), "dcm_BI")], (axes, float(singularity_tolerance))
    )


def dcm_to_euler(
    dcm_BI: ArrayLike,
    sequence: str | tuple[int, int, int],
    singularity_tolerance: float = _DEFAULT_SINGULARITY_TOLERANCE,
    allow_singular: bool = False,
    dcm_tolerance: float = 1e-6,
) -> np.ndarray:
    """Euler angles of a DCM in any of the 12 sequences, with quadrant-correct atan2.

    Parameters
    ----------
    dcm_BI : array_like, shape (3, 3) or (N, 3, 3)
        Passive rotation matrix [-] (or a stack of N, giving an (N, 3) result).
    sequence : str or tuple of int
        Euler sequence.
    singularity_tolerance : float
        The attitude is treated as singular when ``|cos theta2|`` (asymmetric) or
        ``|sin theta2|`` (symmetric) is below this [-].
    allow_singular : bool
        False (default): raise :class:`EulerSingularityError` at a singularity.
        True: return ``theta1 = 0`` and the combined first/third-axis rotation in
        ``theta3``.
    dcm_tolerance : float
        Orthonormality tolerance for ``dcm_BI`` (:func:`check_dcm`).

    Returns
    -------
    numpy.ndarray, shape (3,)
        ``[theta1, theta2, theta3]`` [rad]; ``theta1, theta3`` in ``(-pi, pi]``;
        ``theta2`` in ``[-pi/2, pi/2]`` (asymmetric) or ``[0, pi]`` (symmetric).

    Notes
    -----
    With ``(i, j, k)`` the axes (0-based indices below, ``k`` the third distinct axis
    for symmetric sequences) and :math:`\\epsilon = +1` for cyclic ``(i, j, k)``:

    asymmetric
        :math:`\\theta_2 = \\mathrm{atan2}(\\epsilon A_{ki}, \\mu)`,
        :math:`\\mu = |\\cos\\theta_2| = \\sqrt{A_{kj}^2 + A_{kk}^2}`,
        :math:`\\theta_1 = \\mathrm{atan2}(-\\epsilon A_{kj}, A_{kk})`,
        :math:`\\theta_3 = \\mathrm{atan2}(-\\epsilon A_{ji}, A_{ii})`
    symmetric
        :math:`\\theta_2 = \\mathrm{atan2}(\\mu, A_{ii})`,
        :math:`\\mu = \\sin\\theta_2 = \\sqrt{A_{ij}^2 + A_{ik}^2}`,
        :math:`\\theta_1 = \\mathrm{atan2}(A_{ij}, -\\epsilon A_{ik})`,
        :math:`\\theta_3 = \\mathrm{atan2}(A_{ji}, \\epsilon A_{ki})`

    The atan2 form of :math:`\\theta_2` keeps full precision next to the singularity,
    where an arccos of :math:`A_{ii} \\approx 1` would be quantised to steps of 1.5e-8
    rad. The formulas are those of :func:`dcm_to_euler_expression` (one implementation).

    References
    ----------
    Wertz (1978), App. E; Schaub & Junkins, 4th ed., App. B; Diebel (2006), Sec. 5.
    """
    axes = parse_sequence(sequence)
    stack = np.asarray(dcm_BI, dtype=float)
    if stack.ndim == 3:
        options = (singularity_tolerance, allow_singular, dcm_tolerance)
        return np.array([dcm_to_euler(matrix, axes, *options) for matrix in stack])
    a = check_dcm(dcm_BI, dcm_tolerance, "dcm_BI")
    angles, margin = dcm_to_euler_expression(a, axes, singularity_tolerance)
    if margin < singularity_tolerance and not allow_singular:
        raise EulerSingularityError(
            f"Euler sequence {'-'.join(map(str, axes))} is singular for this DCM "
            f"(theta2 = {float(angles[1])!r} rad): theta1 and theta3 are not separable; pass "
            "allow_singular=True to put the whole rotation into theta3"
        )
    return np.asarray(angles, dtype=float).reshape(3)
