"""Run a point-mass case: initial state, integration, sampling, summary."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd

from spaceflight.environment.shapes import Spheroid
from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.engine import (
    Compiled,
    Integration,
    compile_system,
    integrate,
    peak,
    sample,
)
from spaceflight.simulate.integrators import IntegratorSettings
from spaceflight.simulate.point_mass_build import PointMassSystem, build_system
from spaceflight.simulate.result import ConstraintReport, Result, make_summary

#: constraint name -> (trajectory column, case field)
_CONSTRAINTS = {
    "heat_flux": "heat_flux_W_m2",
    "dynamic_pressure": "dynamic_pressure_Pa",
    "load_factor": "load_factor_g",
}


def settings_of(case: PointMassCase) -> IntegratorSettings:
    """Integrator settings declared by the case."""
    s = case.simulation
    return IntegratorSettings(
        method=s.integrator, rtol=s.rtol, atol=s.atol, step=s.step, max_step=s.max_step
    )


def constraint_reports(
    system: PointMassSystem, run: Integration, trajectory: pd.DataFrame, compiled: Compiled
) -> list[ConstraintReport]:
    """Peak value and time of each monitored path constraint.

    Parameters
    ----------
    system : PointMassSystem
    run : Integration
        The accepted points of the run.
    trajectory : pandas.DataFrame
        The sampled trajectory (its maxima are candidates too).
    compiled : Compiled
        The run's compiled Functions.

    Returns
    -------
    list of ConstraintReport
        Peaks located by :func:`spaceflight.simulate.engine.peak`: they do not depend on
        the output step.
    """
    reports = []
    for name, column in _CONSTRAINTS.items():
        limit = getattr(system.case.constraints, name)
        if limit is None or trajectory.empty:
            continue
        sampled = (trajectory["time_s"].to_numpy(), trajectory[column].to_numpy())
        value, time = peak(system.functions, run, column, compiled, sampled)
        reports.append(ConstraintReport(name, float(limit), value, time))
    return reports


def simulate_system(
    system: PointMassSystem,
    x0: np.ndarray,
    parameters: np.ndarray | None = None,
    progress: Callable[[float], None] | None = None,
) -> tuple[Integration, pd.DataFrame, Compiled]:
    """Integrate a built system from ``x0`` and sample its outputs.

    Parameters
    ----------
    system : PointMassSystem
    x0 : numpy.ndarray
        Initial state in the formulation's layout, SI.
    parameters : numpy.ndarray, optional
        Parameter vector (``system.parameter_names``); nominal when omitted.
    progress : callable, optional
        ``progress(t)`` with the simulated time [s] after each chunk of steps.

    Returns
    -------
    run : Integration
        Accepted points, events, failure.
    trajectory : pandas.DataFrame
        Outputs every ``simulation.output_step`` plus every event time.
    compiled : Compiled
        The compiled Functions used.
    """
    case = system.case
    fns = system.functions
    settings = settings_of(case)
    compiled = compile_system(fns, settings)
    p = system.nominal_parameters() if parameters is None else np.asarray(parameters, float)
    run = integrate(
        fns, x0, p, case.events.max_time, settings, progress=progress, compiled=compiled
    )
    times, outputs = sample(fns, run, case.simulation.output_step, compiled)
    trajectory = pd.DataFrame(outputs, columns=list(fns.output_names))
    trajectory["time_s"] = times
    return run, trajectory, compiled


def run_point_mass_case(
    case: PointMassCase, progress: Callable[[float], None] | None = None
) -> Result:
    """Run a point-mass case and return its :class:`Result`.

    The trajectory holds the DESIGN.md point-mass columns; the summary adds
    ``initial_state`` (the computed interface state), ``target`` (altitude and Mach at
    the end against the targets), ``downrange_km`` and ``warnings`` (aerodynamic-table
    range reports for ``out_of_range = "clamp"``).
    """
    system = build_system(case)
    start = initial_state(case, system.model)
    x0 = start.state_vector(case.simulation.formulation)
    run, trajectory, compiled = simulate_system(system, x0, progress=progress)
    aero = system.model.aero
    report = aero.check_range(
        trajectory["mach"].to_numpy(),
        np.radians(trajectory["angle_of_attack_deg"].to_numpy()),
        time=trajectory["time_s"].to_numpy(),
    )
    final = trajectory.iloc[-1]
    extra = {
        "initial_state": start.summary(),
        "target": {
            "altitude_m": case.events.target_altitude,
            "mach": case.events.target_mach,
            "final_altitude_m": float(final["altitude_m"]),
            "final_mach": float(final["mach"]),
            "met": _target_met(case, run, final),
        },
        "downrange_km": _downrange_km(trajectory, system.model.shape),
        "integration": {
            "accepted_steps": int(len(run.times) - 1),
            "rejected_steps": run.steps_rejected,
            "method": case.simulation.integrator,
            "formulation": case.simulation.formulation,
        },
        "warnings": report.warnings + _atmosphere_warnings(system, trajectory),
    }
    summary = make_summary(
        case.name,
        trajectory,
        run.events,
        constraint_reports(system, run, trajectory, compiled),
        extra,
        run.failure,
    )
    return Result(case.name, "point-mass", trajectory, summary, run.failure)


def _atmosphere_warnings(system: PointMassSystem, trajectory: pd.DataFrame) -> list[str]:
    """Recorded warnings where the run left the atmosphere model's declared range.

    Above its top (1000 km for US76) the model continues ln p and ln rho linearly, a
    documented extrapolation (see :mod:`spaceflight.environment.us76`); it is reported,
    not hidden.
    """
    limits = getattr(system.model.atmosphere, "limits", None)
    if limits is None or trajectory.empty:
        return []
    name = type(system.model.atmosphere).__name__
    h, t = trajectory["altitude_m"].to_numpy(), trajectory["time_s"].to_numpy()
    out = []
    for mask, side, limit in (
        (h > limits[1], "above", limits[1]),
        (h < limits[0], "below", limits[0]),
    ):
        if mask.any():
            out.append(
                f"atmosphere: altitude {side} the {name} limit {limit / 1e3:.0f} km from "
                f"t = {t[mask][0]:.0f} s ({int(mask.sum())} samples); the model is extrapolated"
            )
    return out


def _target_met(case: PointMassCase, run: Integration, final: pd.Series) -> bool:
    """True when the run ended at the target altitude with the target Mach (0.005)."""
    if not run.events or run.events[-1].name != "target_reached":
        return False
    target_mach = case.events.target_mach
    return target_mach is None or abs(float(final["mach"]) - target_mach) <= 5e-3


def _downrange_km(trajectory: pd.DataFrame, shape: Spheroid) -> float:
    """Great-circle distance from the first to the last point, [km], on the sphere of the
    case's spheroid mean radius :math:`(2a + b)/3` (IUGG mean radius; Moritz, "Geodetic
    Reference System 1980", J. Geodesy 74, 2000)."""
    lat = np.radians(trajectory["latitude_deg"].to_numpy()[[0, -1]])
    lon = np.radians(trajectory["longitude_deg"].to_numpy()[[0, -1]])
    c = np.sin(lat[0]) * np.sin(lat[1]) + np.cos(lat[0]) * np.cos(lat[1]) * np.cos(lon[1] - lon[0])
    mean_radius_km = (2.0 * shape.equatorial_radius + shape.polar_radius) / 3.0 / 1e3
    return float(mean_radius_km * np.arccos(np.clip(c, -1.0, 1.0)))
