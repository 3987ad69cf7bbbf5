"""Linear attitude stability of a rigid body at a collinear libration point (seed 002, §5).

Frames and symbols (seed 002 eqs. 2-9; derived here from Euler's equations in the
rotating frame R, which turns at :math:`\\Omega` about the ecliptic normal, with the
gravity-gradient torque of both primaries, which lie on the x-axis on either side of
L1, so their torques add with coefficient :math:`k\\Omega^2`):

.. math::

    k = 3\\left(\\frac{1-\\mu}{r_1^3} + \\frac{\\mu}{r_2^3}\\right) = 3B

Non-spinning body, principal axes 1, 2, 3 nominally along x (Sun line), y, z (ecliptic
normal); :math:`J_1 = (I_2-I_3)/I_1`, :math:`J_2 = (I_3-I_1)/I_2`,
:math:`J_3 = (I_1-I_2)/I_3`; the seed's :math:`\\theta_1` is the small rotation about
axis 3, :math:`\\theta_2` about axis 1 and :math:`\\theta_3` about axis 2; primes are
derivatives in :math:`\\tau = \\Omega t`:

.. math::

    \\theta_1'' - kJ_3\\theta_1 = 0 \\qquad (2)

    \\theta_2'' - J_1\\theta_2 - (J_1+1)\\theta_3' = 0, \\quad
    \\theta_3'' + J_2(1+k)\\theta_3 - (J_2-1)\\theta_2' = 0 \\qquad (3)

    \\lambda^4 + a\\lambda^2 + b = 0, \\quad a = 1 + kJ_2 - J_1J_2, \\quad
    b = -(1+k)J_1J_2 \\qquad (6)

Axisymmetric spinner (:math:`I_1 = I_2`, ratio :math:`I = I_3/I_1`, spin rate
:math:`\\eta` about axis 3 relative to R, :math:`r = \\eta/\\Omega`,
:math:`\\sigma = r + 1` the inertial spin ratio); :math:`\\theta_1, \\theta_2` tilt the
symmetry axis about x and y:

.. math::

    \\theta_1'' + (I\\sigma - 2)\\theta_2' + (I\\sigma - 1)\\theta_1 = 0 \\qquad (8a)

    \\theta_2'' - (I\\sigma - 2)\\theta_1' + [I\\sigma - 1 + k(I-1)]\\theta_2 = 0 \\qquad (8b)

    a = I^2\\sigma^2 - 2I\\sigma + 2 - k(1-I), \\quad
    b = I^2\\sigma^2 - I[2 + k(1-I)]\\sigma + 1 + k(1-I) \\qquad (9)

The linear systems are conservative (Hamiltonian): their best case is marginal stability,
all roots on the imaginary axis and distinct. For the biquadratic this holds exactly when
:math:`\\lambda^2` has two distinct negative real roots, the seed's eq. (7):
:math:`a > 0,\\; b > 0,\\; a^2 > 4b` (with :math:`kJ_3 < 0` for eq. 2). These
"Routh" conditions are checked against the eigenvalues of the system matrices, which are
written once as CasADi expressions.

References
----------
Robinson, W. J., Celestial Mechanics 10, 17-33, 1974 (non-spinning body at L1-L5).
Kane, T. R. and Marsh, E. L., Celestial Mechanics 4, 78-90, 1971 (symmetric spinner).
Hughes, P. C., *Spacecraft Attitude Dynamics*, Wiley, 1986, sections 9.2-9.3 (the
two-body analogue, k = 3) and 3.3 (stability of conservative linear systems).
Langone, K., seed 002, sections 5.2-5.3, eqs. 2-9 (signs restored by derivation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt
import pandas as pd

from spaceflight.dynamics.cr3bp import collinear_coefficient
from spaceflight.mission.cr3bp import AttitudeStabilityCase
from spaceflight.simulate.result import Result, make_summary

__all__ = [
    "gravity_gradient_coefficient",
    "nonspinning_matrices_expr",
    "nonspinning_characteristic_expr",
    "spinning_matrix_expr",
    "spinning_characteristic_expr",
    "stability_functions",
    "StabilityChart",
    "nonspinning_chart",
    "spinning_chart",
    "run_attitude_stability_case",
]

Expression = Any
EIGEN_TOLERANCE = 1e-7  # |Re(lambda)|, root separation: 1e-9 x (1 + |A|_F), [1/tau]


def gravity_gradient_coefficient(mass_parameter: float,
                                 point: Literal["L1", "L2", "L3"] = "L1") -> float:
    """:math:`k = 3B = 3[(1-\\mu)/r_1^3 + \\mu/r_2^3]` at a collinear point, [-].

    The seed's 12.092 is this formula with the rounded :math:`\\rho = 0.99`,
    :math:`m = 3\\times10^{-6}`; with :math:`\\mu = 3.040357143\\times10^{-6}` at the
    exact L1 it is 12.1832.

    References
    ----------
    Seed 002, eq. (8) definitions; Robinson (1974).
    """
    return 3.0 * collinear_coefficient(mass_parameter, point)


def nonspinning_matrices_expr(j1: Expression, j2: Expression, j3: Expression,
                              k: Expression) -> tuple[Expression, Expression]:
    """System matrices of eqs. (2) and (3).

    Returns
    -------
    (A_decoupled 2x2, A_coupled 4x4)
        States ``[theta1, theta1']`` and ``[theta2, theta2', theta3, theta3']``,
        derivatives in :math:`\\tau = \\Omega t`.
    """
    a_axis3 = ca.vertcat(ca.horzcat(0, 1), ca.horzcat(k * j3, 0))
    a_coupled = ca.vertcat(
        ca.horzcat(0, 1, 0, 0),
        ca.horzcat(j1, 0, 0, j1 + 1),
        ca.horzcat(0, 0, 0, 1),
        ca.horzcat(0, j2 - 1, -j2 * (1 + k), 0),
    )
    return a_axis3, a_coupled


def nonspinning_characteristic_expr(j1: Expression, j2: Expression,
                                    k: Expression) -> tuple[Expression, Expression]:
    """Coefficients ``(a, b)`` of eq. (6).

    :math:`a = 1 + kJ_2 - J_1J_2`, :math:`b = -(1+k)J_1J_2`.
    """
    return 1 + k * j2 - j1 * j2, -(1 + k) * j1 * j2


def spinning_matrix_expr(inertia_ratio: Expression, spin_ratio: Expression,
                         k: Expression) -> Expression:
    """System matrix of eqs. (8), state ``[theta1, theta1', theta2, theta2']``."""
    i_sigma = inertia_ratio * (spin_ratio + 1)
    gyro = i_sigma - 2
    stiff = i_sigma - 1
    return ca.vertcat(
        ca.horzcat(0, 1, 0, 0),
        ca.horzcat(-stiff, 0, 0, -gyro),
        ca.horzcat(0, 0, 0, 1),
        ca.horzcat(0, gyro, -(stiff + k * (inertia_ratio - 1)), 0),
    )


def spinning_characteristic_expr(inertia_ratio: Expression, spin_ratio: Expression,
                                 k: Expression) -> tuple[Expression, Expression]:
    """Coefficients ``(a, b)`` of eq. (9)."""
    i_, s = inertia_ratio, spin_ratio + 1
    a = i_**2 * s**2 - 2 * i_ * s + 2 - k * (1 - i_)
    b = i_**2 * s**2 - i_ * (2 + k * (1 - i_)) * s + 1 + k * (1 - i_)
    return a, b


@lru_cache(maxsize=2)
def stability_functions(body: Literal["non-spinning", "spinning"]) -> ca.Function:
    """Cached ``casadi.Function`` ``(x, y, k) -> (matrix, a, b, axis3_stiffness)``.

    ``non-spinning``: ``x`` = :math:`J_1`, ``y`` = :math:`J_2` (:math:`J_3` from the
    identity :math:`J_3 = -(J_1+J_2)/(1+J_1J_2)`), ``matrix`` = the coupled 4x4 of
    eq. (3) and ``axis3_stiffness`` = :math:`-kJ_3` (eq. 2 is stable when > 0).
    ``spinning``: ``x`` = :math:`I`, ``y`` = :math:`r`, ``matrix`` = eq. (8) and
    ``axis3_stiffness`` = 1 (no condition).
    """
    x, y, k = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("k")
    if body == "non-spinning":
        j3 = -(x + y) / (1 + x * y)
        _, mat = nonspinning_matrices_expr(x, y, j3, k)
        a, b = nonspinning_characteristic_expr(x, y, k)
        stiff = -k * j3
    elif body == "spinning":
        mat = spinning_matrix_expr(x, y, k)
        a, b = spinning_characteristic_expr(x, y, k)
        stiff = ca.SX(1.0)
    else:
        raise ValueError(f"body must be 'non-spinning' or 'spinning', got {body!r}")
    return ca.Function(f"attitude_stability_{body.replace('-', '_')}", [x, y, k],
                       [ca.vec(mat), a, b, stiff], ["x", "y", "k"],
                       ["matrix", "a", "b", "axis3_stiffness"])


@dataclass(frozen=True)
class StabilityChart:
    """A stability chart on a grid (arrays have shape ``(len(y), len(x))``).

    Attributes
    ----------
    body : str
    x, y : ndarray
        Axis values (see :func:`stability_functions`).
    k : float
        Gravity-gradient coefficient used.
    routh_stable : ndarray of bool
        Eq. (7) (and :math:`kJ_3 < 0`).
    eigen_stable : ndarray of bool
        All eigenvalues on the imaginary axis (:math:`|\\mathrm{Re}\\lambda| <` tol) and
        pairwise distinct (separation > tol).
    max_real_part : ndarray
        Largest :math:`\\mathrm{Re}\\,\\lambda` of the coupled system (1/tau).
    region : ndarray of int
        0 unstable; non-spinning: 1 region I (:math:`I_3>I_2>I_1`), 2 region II
        (:math:`I_2>I_1>I_3`), 3 other stable; spinning: 1 stable.
    """

    body: str
    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    k: float
    routh_stable: npt.NDArray[np.bool_]
    eigen_stable: npt.NDArray[np.bool_]
    max_real_part: npt.NDArray[np.float64]
    region: npt.NDArray[np.int64]

    @property
    def agreement(self) -> float:
        """Fraction of grid points where the Routh and eigenvalue verdicts agree."""
        return float(np.mean(self.routh_stable == self.eigen_stable))


def _eigen_verdict(
    matrices: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64]]:
    lam = np.linalg.eigvals(matrices)
    # eigenvalue resolution scales with the matrix norm (Golub & Van Loan 2013, 7.2.2)
    scale = 1e-2 * (1.0 + np.linalg.norm(matrices, axis=(-2, -1)))
    max_re = np.max(lam.real, axis=-1)
    on_axis = np.max(np.abs(lam.real), axis=-1) < EIGEN_TOLERANCE * scale
    gaps = np.abs(lam[..., :, None] - lam[..., None, :]) + np.eye(lam.shape[-1]) * 1e300
    distinct = np.min(gaps, axis=(-2, -1)) > EIGEN_TOLERANCE * scale
    return on_axis & distinct, max_re


def _chart(body: Literal["non-spinning", "spinning"], x: npt.ArrayLike, y: npt.ArrayLike,
           k: float) -> StabilityChart:
    xv = np.asarray(x, float)
    yv = np.asarray(y, float)
    gx, gy = np.meshgrid(xv, yv)
    n = gx.size
    f = stability_functions(body).map(n)
    mat, a, b, stiff = (np.asarray(v) for v in f(gx.ravel(), gy.ravel(), float(k)))
    a, b, stiff = a.ravel(), b.ravel(), stiff.ravel()
    routh = (a > 0) & (b > 0) & (a * a > 4 * b) & (stiff > 0)
    matrices = mat.T.reshape(n, 4, 4).transpose(0, 2, 1)  # casadi vec is column-major
    eig_ok, max_re = _eigen_verdict(matrices)
    if body == "non-spinning":
        j3 = -(gx.ravel() + gy.ravel()) / (1 + gx.ravel() * gy.ravel())
        axis3_lam = np.sqrt((k * j3).astype(complex))
        axis3_ok = ((np.abs(axis3_lam.real) < EIGEN_TOLERANCE)
                    & (np.abs(axis3_lam) > EIGEN_TOLERANCE))
        eig_ok &= axis3_ok
        max_re = np.maximum(max_re, axis3_lam.real)
        region_one = (gx.ravel() < 0) & (gy.ravel() > 0)
        region_two = (gx.ravel() > 0) & (gy.ravel() < 0)
        region = np.where(routh, np.where(region_one, 1, np.where(region_two, 2, 3)), 0)
    else:
        region = routh.astype(int)
    shape = gx.shape
    return StabilityChart(body=body, x=xv, y=yv, k=float(k),
                          routh_stable=routh.reshape(shape), eigen_stable=eig_ok.reshape(shape),
                          max_real_part=max_re.reshape(shape), region=region.reshape(shape))


def nonspinning_chart(j1: npt.ArrayLike, j2: npt.ArrayLike, k: float) -> StabilityChart:
    """Stability chart of a non-spinning body over :math:`(J_1, J_2)` (seed Fig. 2).

    Parameters
    ----------
    j1, j2 : array_like
        Grid values of :math:`J_1 = (I_2-I_3)/I_1` and :math:`J_2 = (I_3-I_1)/I_2`,
        each in (-1, 1) (the triangle inequality of the inertias).
    k : float
        Gravity-gradient coefficient, [-], > 0 (12.18 at Sun-Earth L1, 3 in a circular
        two-body orbit).
    """
    for name, values in (("j1", j1), ("j2", j2)):
        v = np.asarray(values, float)
        if np.any(np.abs(v) >= 1.0):
            raise ValueError(f"{name} values must lie in (-1, 1) (physical inertias), got "
                             f"range [{v.min()}, {v.max()}]")
    if not k > 0.0:
        raise ValueError(f"k must be > 0, got {k!r}")
    return _chart("non-spinning", j1, j2, k)


def spinning_chart(inertia_ratio: npt.ArrayLike, spin_ratio: npt.ArrayLike,
                   k: float) -> StabilityChart:
    """Stability chart of an axisymmetric spinner over :math:`(I, r)` (seed Fig. 3).

    Parameters
    ----------
    inertia_ratio : array_like
        :math:`I = I_3/I_1` in (0, 2] (axisymmetric triangle inequality).
    spin_ratio : array_like
        :math:`r = \\eta/\\Omega`, spin relative to frame R over the frame's rate.
    k : float
        Gravity-gradient coefficient, [-], > 0.
    """
    v = np.asarray(inertia_ratio, float)
    if np.any((v <= 0.0) | (v > 2.0)):
        raise ValueError(f"inertia_ratio values must lie in (0, 2], got range "
                         f"[{v.min()}, {v.max()}]")
    if not k > 0.0:
        raise ValueError(f"k must be > 0, got {k!r}")
    return _chart("spinning", inertia_ratio, spin_ratio, k)


def run_attitude_stability_case(case: AttitudeStabilityCase) -> Result:
    """Run a ``kind = "attitude-stability"`` case.

    Trajectory: one row per grid point, columns ``x``, ``y`` (``j1``, ``j2`` or
    ``inertia_ratio``, ``spin_ratio``), ``routh_stable``, ``eigen_stable``,
    ``max_real_part``, ``region``. Summary keys: ``k``, ``grid_points``,
    ``stable_points``, ``agreement`` (fraction, 1.0 expected),
    ``disagreeing_points`` and, for the spinner, ``isee3_stable`` at
    :math:`I = 13500/7000`, 20 rpm.
    """
    system = case.system.build()
    chart_spec = case.chart
    k = (gravity_gradient_coefficient(system.mass_parameter, chart_spec.libration_point)
         if chart_spec.k_coefficient is None else chart_spec.k_coefficient)
    xs = np.linspace(chart_spec.x.start, chart_spec.x.stop, chart_spec.x.points)
    ys = np.linspace(chart_spec.y.start, chart_spec.y.stop, chart_spec.y.points)
    if chart_spec.body == "non-spinning":
        chart = nonspinning_chart(xs, ys, k)
        names = ("j1", "j2")
    else:
        chart = spinning_chart(xs, ys, k)
        names = ("inertia_ratio", "spin_ratio")
    gx, gy = np.meshgrid(chart.x, chart.y)
    table = pd.DataFrame({
        names[0]: gx.ravel(), names[1]: gy.ravel(),
        "routh_stable": chart.routh_stable.ravel().astype(int),
        "eigen_stable": chart.eigen_stable.ravel().astype(int),
        "max_real_part": chart.max_real_part.ravel(),
        "region": chart.region.ravel(),
    })
    extra: dict[str, Any] = {
        "body": chart_spec.body,
        "k": k,
        "mass_parameter": system.mass_parameter,
        "axes": list(names),
        "grid_points": int(chart.routh_stable.size),
        "stable_points": int(chart.routh_stable.sum()),
        "agreement": chart.agreement,
        "disagreeing_points": int(np.sum(chart.routh_stable != chart.eigen_stable)),
    }
    if chart_spec.body == "non-spinning":
        extra["region_I_points"] = int(np.sum(chart.region == 1))
        extra["region_II_points"] = int(np.sum(chart.region == 2))
        extra["other_stable_points"] = int(np.sum(chart.region == 3))
    else:
        # ISEE-3: I3/I1 = 13500/7000, spin 20 rpm relative to R (seed 4.3, 6.2)
        spin_ratio = 20.0 * 2.0 * math.pi / 60.0 * system.time_unit
        isee3 = spinning_chart([13500.0 / 7000.0], [spin_ratio], k)
        extra["isee3_inertia_ratio"] = 13500.0 / 7000.0
        extra["isee3_spin_ratio"] = spin_ratio
        extra["isee3_stable"] = bool(isee3.routh_stable[0, 0] and isee3.eigen_stable[0, 0])
    summary = make_summary(case.name, table, extra=extra)
    return Result(case_name=case.name, kind="attitude-stability", trajectory=table,
                  summary=summary, extras={"chart": chart})
