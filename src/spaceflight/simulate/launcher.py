"""Run a ``launcher-6dof`` case: the vehicle's phases, its spent stages, the summary.

The main body flies from the pad through the case's phases on the one phase loop
(:func:`spaceflight.simulate.phased.fly` over
:class:`~spaceflight.simulate.launcher_build.LauncherMission`); every body a separation
spawns (a spent stage) is flown the same way, uncontrolled, to ground impact. The
summary adds ``phases``, ``bodies`` (each spent body's apogee, end and impact point from
the pad, as for point-mass missions), ``loads`` (MaxQ located between steps: value, time,
altitude, Mach; the transonic window Mach 0.8-1.2; the HighQ region above 90 % of
MaxQ), ``orbit`` (the osculating orbit at the end of the last burning phase,
injection: :func:`injection`), ``mass_properties`` and ``warnings``
(aerodynamic-table range reports of tables declared ``out_of_range = "clamp"``). The
trajectory adds ``pitch_reference_deg`` and ``yaw_reference_deg``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

from spaceflight.mission.launcher import LauncherCase
from spaceflight.mission.quantity import FieldError
from spaceflight.simulate.ascent import ascent_loads, injection_orbit, located_peak
from spaceflight.simulate.launcher_build import (
    LauncherPhaseSystem,
    initial_state,
    launcher_earth,
    launcher_mission,
)
from spaceflight.simulate.launcher_reference import reference_programme
from spaceflight.simulate.phased import Flight, check_jumps, fly, phase_summaries
from spaceflight.simulate.point_mass import body_summary
from spaceflight.simulate.result import Result, make_summary

__all__ = ["check_masses", "injection", "loads", "run_launcher_case"]


def check_masses(case: LauncherCase) -> None:
    """Every separation leaves the next configuration's full mass, and spawns its spent
    stage's mass (seed 004 Table 1: configuration k+1 = configuration k at burnout minus
    stage k's structure and jettisoned parts); the bodies a ``stop`` releases (payload
    and last stage) add up to the vehicle's mass there.

    Raises
    ------
    FieldError
        At ``phases[i].events[j].jump.drop_mass`` (or ``spawn.mass``).
    """
    mission = launcher_mission(case)
    for i, phase in enumerate(case.phases):
        system = mission.build(phase.name)
        config = system.body.mass_properties
        assert config is not None
        # a burning stage ends at burnout (dry); a coast keeps its full mass
        end = config.dry_mass if system.burning else config.full_mass
        for j, event in enumerate(phase.events):
            key = f"phases[{i}].events[{j}]"
            if event.action == "goto" and event.target is not None:
                target = mission.build(event.target)
                dropped = (event.jump.drop_mass or 0.0) if event.jump else 0.0
                full = target.body.mass_properties.full_mass  # type: ignore[union-attr]
                if not math.isclose(end - dropped, full, rel_tol=1e-9):
                    raise FieldError(
                        f"{key}.jump.drop_mass",
                        f"{phase.name!r} ends at {end:g} kg and {event.target!r} begins with "
                        f"its configuration's {full:g} kg: the separation must drop "
                        f"{end - full:g} kg, not {dropped:g} kg",
                    )
            elif event.action == "stop" and event.spawned():
                released = sum(float(event.spawn_mass(b) or 0.0) for b in event.spawned())
                if not math.isclose(released, end, rel_tol=1e-9):
                    raise FieldError(
                        f"{key}.spawn",
                        f"{phase.name!r} ends at {end:g} kg; the bodies it releases weigh "
                        f"{released:g} kg together (they must add up to the vehicle)",
                    )
            for k, body in enumerate(event.spawned()):
                spawned = mission.build(body.phase).body.mass_properties
                mass = event.spawn_mass(body)
                if spawned is not None and not math.isclose(
                    float(mass or 0.0), spawned.full_mass, rel_tol=1e-9
                ):
                    raise FieldError(
                        f"{key}.{event.spawn_key(k)}",
                        f"the spawned body {body.name!r} flies {spawned.name!r} of "
                        f"{spawned.full_mass:g} kg; it is given {mass} kg",
                    )


def loads(flight: Flight) -> dict[str, Any]:
    """``summary["loads"]`` (issue 8 item 8) of the ascent: MaxQ as the engine located it
    between steps over the controlled phases (a spent stage's re-entry after injection is
    not the ascent's), the transonic and HighQ windows
    (:func:`spaceflight.simulate.ascent.ascent_loads`)."""
    ascent = [f for f in flight.phases if f.system.phase.controlled]  # type: ignore[attr-defined]
    names = {f.system.phase_name for f in ascent}
    trajectory = flight.trajectory[flight.trajectory["phase"].isin(names)]
    return ascent_loads(trajectory, located_peak(ascent, "dynamic_pressure_Pa"))


def _reference_columns(case: LauncherCase, trajectory: pd.DataFrame) -> pd.DataFrame:
    r = reference_programme(case)
    t = trajectory["time_s"].to_numpy()
    out = trajectory.copy()
    out["pitch_reference_deg"] = np.degrees(np.interp(t, r.times, r.pitch))
    out["yaw_reference_deg"] = np.degrees(np.interp(t, r.times, r.yaw))
    return out


def injection(flight: Flight, case: LauncherCase) -> dict[str, Any] | None:
    """``summary["orbit"]`` (issue 8 item 8): the osculating orbit of the main body at
    the end of its last burning phase (stage-3 burnout, the payload's separation:
    :func:`spaceflight.simulate.ascent.injection_orbit` on the Earth-fixed state), with
    ``time_s`` and ``phase``; None on a flat Earth or when no burning phase ended."""
    earth = launcher_earth(case)
    burning = [f for f in flight.phases if f.system.burning]  # type: ignore[attr-defined]
    if earth.shape == "flat" or not burning or burning[-1].run.states.size == 0:
        return None
    last = burning[-1]
    x = last.system.state.split(last.run.states[-1])
    r_E = [x["x_E"], x["y_E"], x["z_E"]]
    v_E = [x["vx_E"], x["vy_E"], x["vz_E"]]
    orbit = injection_orbit(
        r_E, v_E, earth.field.mu, earth.rotation_rate, earth.spheroid.equatorial_radius
    )
    return orbit | {"time_s": float(last.run.times[-1]), "phase": last.system.phase_name}


def _range_warnings(flight: Flight) -> list[str]:
    warnings: list[str] = []
    for flown in flight.phases:
        system: LauncherPhaseSystem = flown.system  # type: ignore[assignment]
        aero = system.body.aerodynamics
        t = flown.trajectory
        if aero is None or aero.out_of_range != "clamp" or t.empty:
            continue
        report = aero.check_range(
            t["mach"].to_numpy(), np.radians(t["total_angle_of_attack_deg"].to_numpy()),
            time=t["time_s"].to_numpy(),
        )  # fmt: skip
        warnings += report.warnings
    return warnings


def run_launcher_case(
    case: LauncherCase,
    progress: Callable[[float], None] | None = None,
    parameters: dict[str, float] | None = None,
) -> Result:
    """Run a ``launcher-6dof`` case (module docstring) and return its :class:`Result`.

    A physics failure (``attitude_diverged``, ``propellant_exhausted``,
    ``aero_table_limit``, a non-finite state) ends the main body's flight with the
    failure named; what was computed is returned all the same.
    """
    check_masses(case)
    mission = launcher_mission(case)
    check_jumps(mission)
    first = mission.build(mission.first_phase())
    x0 = initial_state(case, first)
    flight = fly(mission, x0, 0.0, progress=progress, parameters=parameters)
    children = []
    for spawn in flight.spawns:
        child = fly(mission, spawn.state, spawn.time, spawn.phase, spawn.name,
                    parameters=parameters)  # fmt: skip
        children.append((spawn, child))
    trajectory = _reference_columns(case, flight.trajectory)
    earth = launcher_earth(case)
    origin = (case.launch.latitude, case.launch.longitude)
    warnings = _range_warnings(flight) + [w for _, f in children for w in _range_warnings(f)]
    extra = {
        "phases": phase_summaries(flight),
        "bodies": [body_summary(s, f, origin, earth.spheroid) for s, f in children],
        "loads": loads(flight),
        "orbit": injection(flight, case),
        "mass_properties": case.vehicle.mass_properties.summary(),
        "control": {
            "sample_rate_Hz": case.control.sample_rate,
            "schedule": case.control.schedule,
            "errors": case.control.errors,
        },
        "warnings": warnings + flight.warnings,
    }
    summary = make_summary(case.name, trajectory, flight.events, [], extra, flight.failure)
    bodies = {s.name: _reference_columns(case, f.trajectory) for s, f in children}
    return Result(
        case.name, "launcher-6dof", trajectory, summary, flight.failure, extras={"bodies": bodies}
    )
