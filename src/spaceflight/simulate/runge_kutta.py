"""The stage derivatives of an explicit Runge-Kutta method, shared by every tableau.

.. math:: k_i = f\\Big(t + c_i h,\\; x + h\\sum_{j<i} a_{ij} k_j,\\; p\\Big)

(Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., 1993,
sec. II.1, eq. 1.8). Used by the dopri5 and DOP853 steps; zero coefficients are skipped
so that the generated code has no dead terms.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import casadi as ca

__all__ = ["explicit_stages"]


def explicit_stages(
    f: ca.Function,
    t: Any,
    x: Any,
    p: Any,
    h: Any,
    matrix: Sequence[Sequence[float]],
    nodes: Sequence[float],
) -> list[Any]:
    """The stage derivatives :math:`k_i` of one step of an explicit Runge-Kutta method.

    Parameters
    ----------
    f : casadi.Function
        Right-hand side ``f(t, x, p)``.
    t, x, p, h
        Time [s], state, parameters and step [s] (CasADi symbols or numbers).
    matrix : sequence of sequences of float
        The lower-triangular Butcher matrix :math:`a_{ij}`, row i holding j < i.
    nodes : sequence of float
        The nodes :math:`c_i`.

    Returns
    -------
    list
        :math:`k_1 \\dots k_s`.
    """
    ks: list[Any] = []
    for ci, row in zip(nodes, matrix, strict=True):
        xi = x
        for aij, kj in zip(row, ks, strict=False):
            if aij != 0.0:
                xi = xi + h * aij * kj
        ks.append(f(t + ci * h, xi, p))
    return ks
