"""Propagation in the CR3BP and its linearisation, and the ``kind = "cr3bp"`` runner.

Integrator: :func:`scipy.integrate.solve_ivp` with the 8(5,3) Dormand-Prince method
(``DOP853``) and tight tolerances (default rtol 1e-12, atol 1e-14, canonical units);
the right-hand side is the cached ``casadi.Function`` of
:mod:`spaceflight.dynamics.cr3bp`. DOP853 was chosen over CVODES because SciPy's event
location is needed for the plane crossings of the halo corrector, and because an
explicit high-order method is efficient on this smooth, non-stiff problem.

Output frame: the rotating frame R, origin at the libration point (columns ``x_km`` ...
``vz_mps`` are relative to that point, not to the barycentre).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import casadi as ca
import numpy as np
import numpy.typing as npt
import pandas as pd
from scipy.integrate import solve_ivp

from spaceflight.dynamics.cr3bp import (
    collinear_coefficient,
    cr3bp_rhs_function,
    cr3bp_stm_rhs_function,
    linear_collinear_eigenvalues,
    linear_collinear_rhs_function,
)
from spaceflight.environment.cr3bp import Cr3bpSystem, jacobi_constant, libration_point
from spaceflight.mission.cr3bp import Cr3bpPropagationCase
from spaceflight.simulate.result import Result, make_summary

__all__ = [
    "integrate_casadi",
    "propagate_cr3bp",
    "propagate_cr3bp_with_stm",
    "propagate_linear",
    "relative_state_table",
    "run_cr3bp_case",
]

DAY_S = 86400.0


def integrate_casadi(
    rhs: ca.Function,
    initial_state: npt.ArrayLike,
    parameter: float,
    duration: float,
    t_eval: npt.ArrayLike | None = None,
    relative_tolerance: float = 1e-12,
    absolute_tolerance: float = 1e-14,
    events: Sequence[Callable[..., float]] | Callable[..., float] | None = None,
    dense_output: bool = False,
) -> Any:
    """Integrate ``x' = rhs(x, parameter)`` with SciPy's DOP853.

    Parameters
    ----------
    rhs : casadi.Function
        ``(state[n], parameter) -> state_dot[n]``.
    initial_state : array_like, shape (n,)
        Initial state, units of ``rhs``.
    parameter : float
        Second input of ``rhs`` (for example :math:`\\mu` or :math:`B`).
    duration : float
        Integration time, time units of ``rhs``, > 0.
    t_eval : array_like, optional
        Output times in [0, duration].
    relative_tolerance, absolute_tolerance : float
        DOP853 tolerances.
    events : callable or sequence of callables, optional
        SciPy event functions ``g(t, x)``.
    dense_output : bool
        Keep the continuous extension.

    Returns
    -------
    scipy.integrate.OdeResult

    References
    ----------
    Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
    1993, section II.10 (DOP853).
    """
    if not duration > 0.0:
        raise ValueError(f"duration must be > 0, got {duration!r}")
    x0 = np.asarray(initial_state, dtype=float).ravel()
    p = float(parameter)

    def fun(_t: float, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return np.asarray(rhs(x, p)).ravel()

    sol = solve_ivp(fun, (0.0, float(duration)), x0, method="DOP853", t_eval=t_eval,
                    rtol=relative_tolerance, atol=absolute_tolerance, events=events,
                    dense_output=dense_output)
    if sol.status < 0:
        raise RuntimeError(f"CR3BP integration failed at t = {sol.t[-1]!r}: {sol.message}")
    return sol


def propagate_cr3bp(state: npt.ArrayLike, mass_parameter: float, duration: float,
                    t_eval: npt.ArrayLike | None = None, **kwargs: Any) -> Any:
    """Propagate the full CR3BP (barycentric frame R, canonical units).

    See :func:`integrate_casadi` for the keyword arguments.
    """
    return integrate_casadi(cr3bp_rhs_function(), state, mass_parameter, duration,
                            t_eval, **kwargs)


def propagate_cr3bp_with_stm(state: npt.ArrayLike, mass_parameter: float, duration: float,
                             **kwargs: Any) -> Any:
    """Propagate the CR3BP with its variational equations from :math:`\\Phi(0)=I`.

    The solution holds ``[x(6), vec(Phi)(36)]`` (column-major); see
    :func:`integrate_casadi` for the keyword arguments.
    """
    ext = np.concatenate([np.asarray(state, float).ravel(), np.eye(6).ravel(order="F")])
    return integrate_casadi(cr3bp_stm_rhs_function(), ext, mass_parameter, duration,
                            **kwargs)


def propagate_linear(relative_state: npt.ArrayLike, b_coefficient: float, duration: float,
                     t_eval: npt.ArrayLike | None = None, **kwargs: Any) -> Any:
    """Propagate the linear model about a collinear point (state relative to it)."""
    return integrate_casadi(linear_collinear_rhs_function(), relative_state, b_coefficient,
                            duration, t_eval, **kwargs)


def relative_state_table(system: Cr3bpSystem, time: npt.ArrayLike,
                         relative_states: npt.ArrayLike, prefix: str = "") -> pd.DataFrame:
    """Table of canonical states relative to a libration point, in km and m/s.

    Parameters
    ----------
    system : Cr3bpSystem
        Units.
    time : array_like, shape (N,)
        Canonical times.
    relative_states : array_like, shape (6, N)
        ``[x, y, z, vx, vy, vz]`` relative to the point, frame R, canonical units.
    prefix : str
        Column prefix (``"nonlinear_"``).

    Returns
    -------
    pandas.DataFrame
        ``time_s`` and ``{prefix}x_km, y_km, z_km, vx_mps, vy_mps, vz_mps``.
    """
    t = np.asarray(time, float)
    s = system.state_to_si(np.asarray(relative_states, float).T)
    data = {"time_s": t * system.time_unit}
    for i, axis in enumerate("xyz"):
        data[f"{prefix}{axis}_km"] = s[:, i] / 1e3
    for i, axis in enumerate("xyz"):
        data[f"{prefix}v{axis}_mps"] = s[:, 3 + i]
    return pd.DataFrame(data)


def run_cr3bp_case(case: Cr3bpPropagationCase) -> Result:
    """Run a ``kind = "cr3bp"`` case: linear and/or nonlinear propagation.

    Trajectory columns (frame R, origin at the libration point): ``time_s``,
    ``time_days`` and, for the linear model, ``x_km, y_km, z_km, vx_mps, vy_mps,
    vz_mps``; for the nonlinear model the same with prefix ``nonlinear_`` (without prefix
    when only the nonlinear model runs), plus ``nonlinear_jacobi_constant``.

    Summary keys: ``B_<point>``, ``eigenvalues`` (``[[re, im], ...]``, 1/canonical time),
    ``eigenvalues_per_day``, ``mass_parameter``, ``libration_point_x``, ``time_unit_s``,
    ``length_unit_km`` and, for the nonlinear run, ``jacobi_constant_initial`` and
    ``jacobi_constant_relative_drift``.
    """
    system = case.system.build()
    prop = case.propagation
    mu = system.mass_parameter
    point = prop.libration_point
    r_point = libration_point(mu, point)
    b_from_mu = collinear_coefficient(mu, point)
    b_used = b_from_mu if prop.b_coefficient is None else prop.b_coefficient
    ic = case.initial_state
    rel0 = system.state_to_canonical([ic.x, ic.y, ic.z, ic.vx, ic.vy, ic.vz])
    duration = prop.duration / system.time_unit
    n_out = int(np.floor(prop.duration / prop.output_step + 1e-9)) + 1
    t_eval = np.linspace(0.0, (n_out - 1) * prop.output_step / system.time_unit, n_out)
    tol = {"relative_tolerance": prop.relative_tolerance,
           "absolute_tolerance": prop.absolute_tolerance}

    frames = []
    extra: dict[str, Any] = {
        "mass_parameter": mu,
        "system": system.name,
        "libration_point": point,
        "libration_point_x": float(r_point[0]),
        "length_unit_km": system.length_unit / 1e3,
        "time_unit_s": system.time_unit,
        "frame": "rotating frame R, origin at the libration point",
        f"B_{point}": b_used,
        f"B_{point}_from_mass_parameter": b_from_mu,
    }
    eig = linear_collinear_eigenvalues(b_used)
    extra["eigenvalues"] = [[float(e.real), float(e.imag)] for e in eig]
    extra["eigenvalues_per_day"] = [[float(e.real) * DAY_S / system.time_unit,
                                     float(e.imag) * DAY_S / system.time_unit] for e in eig]
    failure = None
    if prop.model in ("linear", "both"):
        sol = propagate_linear(rel0, b_used, duration, t_eval, **tol)
        frames.append(relative_state_table(system, sol.t, sol.y))
    if prop.model in ("nonlinear", "both"):
        prefix = "nonlinear_" if prop.model == "both" else ""
        x0 = rel0 + np.concatenate([r_point, np.zeros(3)])
        sol = propagate_cr3bp(x0, mu, duration, t_eval, **tol)
        rel = sol.y - np.concatenate([r_point, np.zeros(3)])[:, None]
        table = relative_state_table(system, sol.t, rel, prefix)
        jac = jacobi_constant(sol.y.T, mu)
        table[f"{prefix}jacobi_constant"] = jac
        frames.append(table)
        extra["jacobi_constant_initial"] = float(jac[0])
        extra["jacobi_constant_relative_drift"] = float(np.max(np.abs(jac / jac[0] - 1.0)))
    trajectory = frames[0]
    for table in frames[1:]:
        trajectory = trajectory.merge(table, on="time_s", how="left")
    trajectory.insert(1, "time_days", trajectory["time_s"] / DAY_S)
    summary = make_summary(case.name, trajectory, extra=extra, failure=failure)
    return Result(case_name=case.name, kind="cr3bp", trajectory=trajectory,
                  summary=summary, failure=failure,
                  extras={"model": prop.model, "libration_point": point})
