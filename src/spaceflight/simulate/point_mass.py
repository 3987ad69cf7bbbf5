"""Run a point-mass case: initial state, integration, sampling, summary."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd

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
        },
        "downrange_km": _downrange_km(trajectory),
        "integration": {
            "accepted_steps": int(len(run.times) - 1),
            "rejected_steps": run.steps_rejected,
            "method": case.simulation.integrator,
            "formulation": case.simulation.formulation,
        },
        "warnings": report.warnings,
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


def _downrange_km(trajectory: pd.DataFrame) -> float:
    """Great-circle distance from the first to the last point on a 6371 km sphere, [km]."""
    lat = np.radians(trajectory["latitude_deg"].to_numpy()[[0, -1]])
    lon = np.radians(trajectory["longitude_deg"].to_numpy()[[0, -1]])
    c = np.sin(lat[0]) * np.sin(lat[1]) + np.cos(lat[0]) * np.cos(lat[1]) * np.cos(lon[1] - lon[0])
    return float(6371.0088 * np.arccos(np.clip(c, -1.0, 1.0)))
