"""Halo orbits about L1/L2: Richardson's third-order first guess, differential correction.

1. First guess: Richardson's (1980) third-order Lindstedt-Poincare solution, built as a
   CasADi expression of the phase :math:`\\tau_1` (velocities are its exact derivative).
2. Single-shooting differential correction (Howell 1984, section 3): with :math:`z_0`
   held at the target, :math:`x_0` and :math:`\\dot y_0` are corrected until the orbit
   crosses the x-z plane perpendicularly (:math:`\\dot x = \\dot z = 0` at
   :math:`y = 0`) after half a period; the symmetry of the CR3BP under
   :math:`(y, t) \\to (-y, -t)` then closes the orbit.
   Every propagation runs on the simulation engine with DOP853 (rtol 1e-13, atol 1e-14,
   canonical units; :mod:`spaceflight.simulate.cr3bp`), the y = 0 crossing being an
   engine event with its direction.
3. Monodromy matrix :math:`M = \\Phi(T)`; its non-trivial eigenvalue pairs
   :math:`(\\lambda, 1/\\lambda)` give the stability indices
   :math:`\\nu = \\tfrac12(\\lambda + 1/\\lambda)` (Howell 1984, eq. 14); :math:`|\\nu| > 1`
   is unstable.

The starting point is the x-z-plane crossing with the largest :math:`|z|` (the Sun-side
crossing of an L1 halo, Richardson's :math:`\\tau_1 = 0`), so the target "largest
:math:`|z|`" is the corrected :math:`|z_0|`; the runner checks it on the dense orbit.

References
----------
Richardson, D. L., "Analytic construction of periodic orbits about the collinear points",
Celestial Mechanics 22, 241-253, 1980, eqs. (7)-(21) and the appendix coefficients.
Howell, K. C., "Three-dimensional, periodic, 'halo' orbits", Celestial Mechanics 32,
53-71, 1984.
Koon, Lo, Marsden & Ross (2011), section 6.4 (differential correction).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np
import numpy.typing as npt

from spaceflight.dynamics.cr3bp import STATE, STM_STATE, cr3bp_rhs
from spaceflight.environment.cr3bp import Cr3bpSystem, jacobi_constant, libration_point
from spaceflight.mission.cr3bp import Cr3bpHaloCase
from spaceflight.simulate.cr3bp import (
    DAY_S,
    propagate_cr3bp,
    propagate_cr3bp_with_stm,
)
from spaceflight.simulate.result import Result, make_summary

__all__ = [
    "RichardsonGuess",
    "HaloOrbit",
    "richardson_halo_guess",
    "correct_halo",
    "stm_matrix",
    "halo_orbit",
    "run_halo_case",
]

Family = Literal["northern", "southern"]


@dataclass(frozen=True)
class RichardsonGuess:
    """Richardson's third-order halo at one x-z-plane crossing (frame R, canonical units).

    Attributes
    ----------
    state : ndarray, shape (6,)
        Barycentric state at the requested phase.
    period : float
        :math:`T = 2\\pi/(\\lambda\\omega)`, canonical time.
    amplitude_x, amplitude_z : float
        :math:`A_x`, :math:`A_z` (canonical length).
    gamma : float
        Distance of the point from the smaller primary, canonical length.
    """

    state: npt.NDArray[np.float64]
    period: float
    amplitude_x: float
    amplitude_z: float
    gamma: float


def _richardson_series(mu: float, gamma: float, point: str) -> dict[str, float]:
    """Coefficients of Richardson (1980), appendix; ``c_n`` from his eq. (3)."""
    def c(n: int) -> float:
        if point == "L1":
            sun = (1 - mu) * gamma ** (n + 1) / (1 - gamma) ** (n + 1)
            return (mu + (-1) ** n * sun) / gamma**3
        sun = (1 - mu) * gamma ** (n + 1) / (1 + gamma) ** (n + 1)
        return ((-1) ** n * mu + (-1) ** n * sun) / gamma**3

    c2, c3, c4 = c(2), c(3), c(4)
    # in-plane frequency: lam^4 + (c2 - 2) lam^2 - (c2 - 1)(1 + 2 c2) = 0 (eq. 6)
    lam2 = (-(c2 - 2) + math.sqrt((c2 - 2) ** 2 + 4 * (c2 - 1) * (1 + 2 * c2))) / 2
    lam = math.sqrt(lam2)
    k = 2 * lam / (lam2 + 1 - c2)
    delta = lam2 - c2
    d1 = 3 * lam2 / k * (k * (6 * lam2 - 1) - 2 * lam)
    d2 = 8 * lam2 / k * (k * (11 * lam2 - 1) - 2 * lam)
    a21 = 3 * c3 * (k**2 - 2) / (4 * (1 + 2 * c2))
    a22 = 3 * c3 / (4 * (1 + 2 * c2))
    a23 = -3 * c3 * lam / (4 * k * d1) * (3 * k**3 * lam - 6 * k * (k - lam) + 4)
    a24 = -3 * c3 * lam / (4 * k * d1) * (2 + 3 * k * lam)
    b21 = -3 * c3 * lam / (2 * d1) * (3 * k * lam - 4)
    b22 = 3 * c3 * lam / d1
    d21 = -c3 / (2 * lam2)
    a31 = (-9 * lam / (4 * d2) * (4 * c3 * (k * a23 - b21) + k * c4 * (4 + k**2))
           + (9 * lam2 + 1 - c2) / (2 * d2) * (3 * c3 * (2 * a23 - k * b21) + c4 * (2 + 3 * k**2)))
    a32 = -1 / d2 * (9 * lam / 4 * (4 * c3 * (k * a24 - b22) + k * c4)
                     + 1.5 * (9 * lam2 + 1 - c2) * (c3 * (k * b22 + d21 - 2 * a24) - c4))
    b31 = 3 / (8 * d2) * (8 * lam * (3 * c3 * (k * b21 - 2 * a23) - c4 * (2 + 3 * k**2))
                          + (9 * lam2 + 1 + 2 * c2)
                          * (4 * c3 * (k * a23 - b21) + k * c4 * (4 + k**2)))
    b32 = 1 / d2 * (9 * lam * (c3 * (k * b22 + d21 - 2 * a24) - c4)
                    + 3 / 8 * (9 * lam2 + 1 + 2 * c2) * (4 * c3 * (k * a24 - b22) + k * c4))
    d31 = 3 / (64 * lam2) * (4 * c3 * a24 + c4)
    d32 = 3 / (64 * lam2) * (4 * c3 * (a23 - d21) + c4 * (4 + k**2))
    den = 2 * lam * (lam * (1 + k**2) - 2 * k)
    s1 = (1.5 * c3 * (2 * a21 * (k**2 - 2) - a23 * (k**2 + 2) - 2 * k * b21)
          - 3 / 8 * c4 * (3 * k**4 - 8 * k**2 + 8)) / den
    s2 = (1.5 * c3 * (2 * a22 * (k**2 - 2) + a24 * (k**2 + 2) + 2 * k * b22 + 5 * d21)
          + 3 / 8 * c4 * (12 - k**2)) / den
    a1 = -1.5 * c3 * (2 * a21 + a23 + 5 * d21) - 3 / 8 * c4 * (12 - k**2)
    a2 = 1.5 * c3 * (a24 - 2 * a22) + 9 / 8 * c4
    l1 = a1 + 2 * lam2 * s1
    l2 = a2 + 2 * lam2 * s2
    return {k_: v for k_, v in locals().items() if isinstance(v, float)}


def richardson_halo_guess(mass_parameter: float, amplitude_z: float,
                          point: Literal["L1", "L2"] = "L1",
                          family: Family = "northern", phase: float = 0.0) -> RichardsonGuess:
    """Richardson's (1980) third-order halo orbit, evaluated at :math:`\\tau_1` = ``phase``.

    .. math::

        x &= a_{21}A_x^2 + a_{22}A_z^2 - A_x\\cos\\tau_1
             + (a_{23}A_x^2 - a_{24}A_z^2)\\cos 2\\tau_1
             + (a_{31}A_x^3 - a_{32}A_xA_z^2)\\cos 3\\tau_1 \\\\
        y &= kA_x\\sin\\tau_1 + (b_{21}A_x^2 - b_{22}A_z^2)\\sin 2\\tau_1
             + (b_{31}A_x^3 - b_{32}A_xA_z^2)\\sin 3\\tau_1 \\\\
        z &= \\delta_m A_z\\cos\\tau_1 + \\delta_m d_{21}A_xA_z(\\cos 2\\tau_1 - 3)
             + \\delta_m(d_{32}A_zA_x^2 - d_{31}A_z^3)\\cos 3\\tau_1

    with :math:`\\tau_1 = \\lambda\\omega t`, :math:`\\omega = 1 + s_1A_x^2 + s_2A_z^2`,
    the amplitude constraint :math:`l_1A_x^2 + l_2A_z^2 + \\Delta = 0` and lengths in
    units of :math:`\\gamma` (point-to-smaller-primary distance), origin at the point.

    Parameters
    ----------
    mass_parameter : float
        :math:`\\mu`, [-].
    amplitude_z : float
        Richardson's :math:`A_z`, canonical length units (not :math:`\\gamma` units).
    point : {"L1", "L2"}
    family : {"northern", "southern"}
        Richardson's class I (:math:`\\delta_m = +1`, excursion at :math:`\\tau_1 = 0`
        towards +z) or class II (:math:`\\delta_m = -1`). (:func:`halo_orbit` instead
        names the family by the sign of the largest excursion, as Howell 1984.)
    phase : float
        :math:`\\tau_1`, [rad]: 0 (Sun-side x-z-plane crossing for L1) or :math:`\\pi`
        (the other crossing).

    Returns
    -------
    RichardsonGuess

    References
    ----------
    Richardson (1980), eqs. (7)-(21) and appendix; Koon et al. (2011), section 6.3.
    """
    if point not in ("L1", "L2"):
        raise ValueError(f"point must be 'L1' or 'L2', got {point!r}")
    if family not in ("northern", "southern"):
        raise ValueError(f"family must be 'northern' or 'southern', got {family!r}")
    if not amplitude_z > 0.0:
        raise ValueError(f"amplitude_z must be > 0 (canonical length), got {amplitude_z!r}")
    mu = float(mass_parameter)
    x_point = float(libration_point(mu, point)[0])
    gamma = abs(x_point - (1.0 - mu))
    c = _richardson_series(mu, gamma, point)
    az = amplitude_z / gamma
    ax2 = (-c["l2"] * az**2 - c["delta"]) / c["l1"]
    if ax2 <= 0.0:
        raise ValueError(
            f"amplitude_z = {amplitude_z!r} is below the smallest halo (A_x^2 = {ax2:.3g} < 0)")
    ax = math.sqrt(ax2)
    dm = 1.0 if family == "northern" else -1.0
    omega = 1.0 + c["s1"] * ax2 + c["s2"] * az**2
    tau = ca.SX.sym("tau1")
    pos = ca.vertcat(
        c["a21"] * ax2 + c["a22"] * az**2 - ax * ca.cos(tau)
        + (c["a23"] * ax2 - c["a24"] * az**2) * ca.cos(2 * tau)
        + (c["a31"] * ax**3 - c["a32"] * ax * az**2) * ca.cos(3 * tau),
        c["k"] * ax * ca.sin(tau) + (c["b21"] * ax2 - c["b22"] * az**2) * ca.sin(2 * tau)
        + (c["b31"] * ax**3 - c["b32"] * ax * az**2) * ca.sin(3 * tau),
        dm * az * ca.cos(tau) + dm * c["d21"] * ax * az * (ca.cos(2 * tau) - 3)
        + dm * (c["d32"] * az * ax2 - c["d31"] * az**3) * ca.cos(3 * tau),
    )
    vel = ca.jacobian(pos, tau) * c["lam"] * omega  # d/dt = lambda * omega * d/dtau1
    fun = ca.Function("richardson_halo", [tau], [ca.vertcat(pos, vel)])
    local = np.asarray(fun(float(phase))).ravel()
    state = np.concatenate([[x_point, 0.0, 0.0], np.zeros(3)]) + gamma * local
    return RichardsonGuess(state=state, period=2 * math.pi / (c["lam"] * omega),
                           amplitude_x=ax * gamma, amplitude_z=az * gamma, gamma=gamma)


@dataclass(frozen=True)
class HaloOrbit:
    """A corrected periodic halo orbit (frame R, barycentric, canonical units).

    Attributes
    ----------
    initial_state : ndarray, shape (6,)
        State at the largest-|z| x-z-plane crossing, ``[x0, 0, z0, 0, vy0, 0]``.
    period : float
        Canonical time.
    jacobi_constant : float
        :math:`C = 2\\Omega - v^2`.
    monodromy : ndarray, shape (6, 6)
        :math:`\\Phi(T)`.
    monodromy_eigenvalues : ndarray of complex, shape (6,)
    stability_indices : tuple of float
        :math:`\\nu_1` (the in-plane, unstable pair) and :math:`\\nu_2`.
    iterations : int
        Newton iterations of the corrector.
    closure_error : float
        :math:`\\|x(T) - x(0)\\|_\\infty`, canonical units.
    """

    initial_state: npt.NDArray[np.float64]
    period: float
    jacobi_constant: float
    monodromy: npt.NDArray[np.float64]
    monodromy_eigenvalues: npt.NDArray[np.complex128]
    stability_indices: tuple[float, float]
    iterations: int
    closure_error: float


RELATIVE_TOLERANCE = 1e-13
ABSOLUTE_TOLERANCE = 1e-14
_FREE = ("x", "vy")  # initial components the corrector adjusts (z is held)
_TARGETS = ("vx", "vz")  # components that vanish at the perpendicular crossing


def _index(name: str) -> int:
    return STATE.index(name)


def stm_matrix(state_and_stm: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """:math:`\\Phi` (6 x 6) from a 42-state, read by the names ``phi_ij``.

    ``Phi[i, j]`` is the derivative of final component ``STATE.names[i]`` with respect
    to initial component ``STATE.names[j]``.
    """
    named = STM_STATE.split(np.asarray(state_and_stm, dtype=float))
    return np.array([[named[f"phi_{i}{j}"] for j in range(1, 7)] for i in range(1, 7)])


def _crossing(state: npt.NDArray[np.float64], system: Cr3bpSystem,
              t_max: float) -> tuple[float, npt.NDArray[np.float64]]:
    """Half-period crossing of y = 0 with the STM (engine event); (canonical time, 42-state).

    Starting on y = 0 with velocity :math:`\\dot y_0`, the half-period crossing is the
    first one in the opposite direction (the start itself is not a crossing).
    """
    direction = -1 if state[_index("vy")] > 0 else 1
    run = propagate_cr3bp_with_stm(system, state, t_max, crossing_direction=direction,
                                   relative_tolerance=RELATIVE_TOLERANCE,
                                   absolute_tolerance=ABSOLUTE_TOLERANCE)
    t_half = run.event_time()
    if t_half is None:
        raise RuntimeError("halo corrector: no x-z-plane crossing found; bad first guess")
    return t_half, run.final_state


def correct_halo(first_guess: npt.ArrayLike, system: Cr3bpSystem, period_guess: float,
                 tolerance: float = 1e-12,
                 max_iterations: int = 30) -> tuple[npt.NDArray[np.float64], float, int]:
    """Differential correction to a symmetric periodic orbit with :math:`z_0` fixed.

    Newton's method on :math:`(\\dot x, \\dot z)(T/2) = 0` over :math:`(x_0, \\dot y_0)`:

    .. math::

        \\begin{bmatrix}\\delta\\dot x\\\\ \\delta\\dot z\\end{bmatrix} =
        \\left(\\begin{bmatrix}\\Phi_{41} & \\Phi_{45}\\\\ \\Phi_{61} & \\Phi_{65}\\end{bmatrix}
        - \\frac{1}{\\dot y}\\begin{bmatrix}\\ddot x\\\\ \\ddot z\\end{bmatrix}
        \\begin{bmatrix}\\Phi_{21} & \\Phi_{25}\\end{bmatrix}\\right)
        \\begin{bmatrix}\\delta x_0\\\\ \\delta\\dot y_0\\end{bmatrix}

    Parameters
    ----------
    first_guess : array_like, shape (6,)
        ``[x0, 0, z0, 0, vy0, 0]`` (other components are zeroed), frame R, canonical.
    system : Cr3bpSystem
        Mass parameter :math:`\\mu` and the units (the engine integrates in seconds).
    period_guess : float
        Estimated period (canonical); the crossing is sought before ``0.75 T``.
    tolerance : float
        Convergence on :math:`\\max(|\\dot x|, |\\dot z|)` at the crossing, canonical.
    max_iterations : int

    Returns
    -------
    (state, period, iterations)

    References
    ----------
    Howell (1984), section 3, eqs. (9)-(12); Koon et al. (2011), section 6.4.
    """
    guess = STATE.split(np.asarray(first_guess, dtype=float))
    x = STATE.pack({n: guess[n] if n in ("x", "z", "vy") else 0.0 for n in STATE.names})
    mu = system.mass_parameter
    for iteration in range(1, max_iterations + 1):
        t_half, ext = _crossing(x, system, 0.75 * period_guess)
        final = STM_STATE.split(ext)
        phi = stm_matrix(ext)
        residual = np.array([final[n] for n in _TARGETS])
        if np.max(np.abs(residual)) < tolerance:
            return x, 2.0 * t_half, iteration
        # derivative of the final state by name: rate["vx"] is the x acceleration
        rate = STATE.split(cr3bp_rhs([final[n] for n in STATE.names], mu))
        rows = np.array([[phi[_index(t), _index(f)] for f in _FREE] for t in _TARGETS])
        rows -= np.outer([rate[t] for t in _TARGETS],
                         [phi[_index("y"), _index(f)] for f in _FREE]) / final["vy"]
        delta = np.linalg.solve(rows, -residual)
        for name, change in zip(_FREE, delta, strict=True):
            x[_index(name)] += change
        period_guess = 2.0 * t_half
    raise RuntimeError(
        f"halo corrector did not converge in {max_iterations} iterations "
        f"(residual {np.max(np.abs(residual)):.3g} > tolerance {tolerance:.3g})")


def halo_orbit(system: Cr3bpSystem, max_abs_z: float, point: Literal["L1", "L2"] = "L1",
               family: Family = "northern",
               tolerance: float = 1e-12) -> tuple[HaloOrbit, RichardsonGuess]:
    """Periodic halo orbit whose largest :math:`|z|` is ``max_abs_z``.

    Parameters
    ----------
    system : Cr3bpSystem
    max_abs_z : float
        Largest out-of-plane excursion, [m], > 0.
    point : {"L1", "L2"}
    family : {"northern", "southern"}
    tolerance : float
        Corrector tolerance, canonical velocity.

    Returns
    -------
    (HaloOrbit, RichardsonGuess)
        The corrected orbit and the first guess it started from (Richardson's
        :math:`A_z` set to ``max_abs_z``).
    """
    if not max_abs_z > 0.0:
        raise ValueError(f"max_abs_z must be > 0 m, got {max_abs_z!r}")
    mu = system.mass_parameter
    z_target = max_abs_z / system.length_unit
    # start at the crossing of larger |z| (tau1 = 0 for L1, pi for L2: the sign of c3),
    # with the Richardson class whose largest excursion has the family's sign of z
    sign = 1.0 if family == "northern" else -1.0
    guesses = [richardson_halo_guess(mu, z_target, point, cls, phase)
               for cls in ("northern", "southern") for phase in (0.0, math.pi)]
    guess = max(guesses, key=lambda g: sign * g.state[_index("z")])
    start = guess.state.copy()
    start[_index("z")] = math.copysign(z_target, guess.state[_index("z")])
    state, period, iterations = correct_halo(start, system, guess.period, tolerance)
    run = propagate_cr3bp_with_stm(system, state, period,
                                   relative_tolerance=RELATIVE_TOLERANCE,
                                   absolute_tolerance=ABSOLUTE_TOLERANCE)
    monodromy = stm_matrix(run.final_state)
    eig = np.linalg.eigvals(monodromy)
    # the trivial pair (periodicity and energy) is the two eigenvalues nearest +1
    order = np.argsort(np.abs(eig - 1.0))
    nontrivial = eig[order[2:]]
    largest = nontrivial[np.argmax(np.abs(nontrivial))]
    nu1 = float(np.real(largest + 1.0 / largest) / 2.0)
    others = nontrivial[np.abs(nontrivial - largest) > 0.0]
    others = others[np.argsort(np.abs(others - 1.0 / largest))][1:]  # drop 1/largest
    nu2 = float(np.real(others[0] + 1.0 / others[0]) / 2.0)
    orbit = HaloOrbit(
        initial_state=state, period=period, jacobi_constant=float(jacobi_constant(state, mu)),
        monodromy=monodromy, monodromy_eigenvalues=eig, stability_indices=(nu1, nu2),
        iterations=iterations,
        closure_error=float(np.max(np.abs(run.final_state[: STATE.size] - state))),
    )
    return orbit, guess


def run_halo_case(case: Cr3bpHaloCase) -> Result:
    """Run a ``kind = "cr3bp-halo"`` case.

    Trajectory: one period sampled every ``output_step`` and at its end; columns
    ``time_s``, ``time_days``, ``x_km .. vz_mps`` relative to the libration point (frame R)
    and ``jacobi_constant``. Summary keys: ``period_days``, ``max_abs_z_km``,
    ``jacobi_constant``, ``stability_indices``, ``monodromy_eigenvalues`` (``[[re, im],
    ...]``), ``amplitude_x_km``, ``amplitude_y_km``, ``closure_error``, ``iterations``,
    ``initial_state_km_mps`` and Richardson's first-guess ``richardson_period_days`` and
    ``richardson_amplitude_x_km``.
    """
    system = case.system.build()
    spec = case.halo
    mu = system.mass_parameter
    orbit, guess = halo_orbit(system, spec.max_abs_z, spec.libration_point, spec.family,
                              spec.tolerance)
    offset = np.concatenate([libration_point(mu, spec.libration_point), np.zeros(3)])
    run = propagate_cr3bp(system, orbit.initial_state, orbit.period, origin_x=offset[0],
                          relative_tolerance=RELATIVE_TOLERANCE,
                          absolute_tolerance=ABSOLUTE_TOLERANCE)
    table = run.sample(spec.output_step)
    table.insert(1, "time_days", table["time_s"] / DAY_S)
    dense = run.sample(orbit.period * system.time_unit / 4000.0)
    extra = {
        "mass_parameter": mu,
        "libration_point": spec.libration_point,
        "family": spec.family,
        "frame": "rotating frame R, origin at the libration point",
        "integrator": "engine DOP853 (spaceflight.simulate.dop853), rtol 1e-13, atol 1e-14",
        "period_days": orbit.period * system.time_unit / DAY_S,
        "max_abs_z_km": float(dense["z_km"].abs().max()),
        "amplitude_x_km": float(np.ptp(dense["x_km"].to_numpy()) / 2.0),
        "amplitude_y_km": float(dense["y_km"].abs().max()),
        "jacobi_constant": orbit.jacobi_constant,
        "stability_indices": list(orbit.stability_indices),
        "monodromy_eigenvalues": [[float(e.real), float(e.imag)]
                                  for e in orbit.monodromy_eigenvalues],
        "closure_error": orbit.closure_error,
        "iterations": orbit.iterations,
        "initial_state_km_mps": [float(v) for v in system.state_to_si(
            orbit.initial_state - offset) / np.array([1e3, 1e3, 1e3, 1.0, 1.0, 1.0])],
        "richardson_period_days": guess.period * system.time_unit / DAY_S,
        "richardson_amplitude_x_km": guess.amplitude_x * system.length_unit / 1e3,
        "richardson_initial_state_km_mps": [float(v) for v in system.state_to_si(
            guess.state - offset) / np.array([1e3, 1e3, 1e3, 1.0, 1.0, 1.0])],
    }
    summary = make_summary(case.name, table, extra=extra)
    return Result(case_name=case.name, kind="cr3bp", trajectory=table, summary=summary,
                  extras={"model": "halo", "libration_point": spec.libration_point})
