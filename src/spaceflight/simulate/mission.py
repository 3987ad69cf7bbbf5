"""Fly a point-mass mission: phases in sequence, state jumps, spawned bodies.

A body flies a phase on the engine (:func:`spaceflight.simulate.engine.integrate`) until
one of the phase's events ends it. A ``goto`` event applies the event's state jump and
continues in its target phase; with a ``spawn`` it also starts a child body (a spent
stage) from the event's state with the dropped mass, flown the same way on its own to
its own end. Every phase is one engine integration: the engine's event semantics hold in
every phase, for the main body and its children alike.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from spaceflight.mission.phases import PhaseEventSpec
from spaceflight.mission.point_mass import PhaseSpec, PointMassCase
from spaceflight.mission.quantity import FieldError
from spaceflight.simulate.engine import Compiled, Integration, compile_system, integrate, sample
from spaceflight.simulate.integrators import IntegratorSettings
from spaceflight.simulate.point_mass_build import PointMassSystem, build_system
from spaceflight.simulate.result import Event

#: a mission longer than this many phase changes is reported as a loop
MAX_PHASE_CHANGES = 100

#: monitored path constraint (``[constraints]`` key) -> trajectory column
CONSTRAINT_COLUMNS = {
    "heat_flux": "heat_flux_W_m2",
    "dynamic_pressure": "dynamic_pressure_Pa",
    "load_factor": "load_factor_g",
}


def settings_of(case: PointMassCase) -> IntegratorSettings:
    """Integrator settings declared by the case's ``[simulation]`` section."""
    s = case.simulation
    return IntegratorSettings(
        method=s.integrator, rtol=s.rtol, atol=s.atol, step=s.step, max_step=s.max_step
    )


@dataclass(frozen=True)
class PhaseRun:
    """One phase flown by one body: the system, the engine's run and its samples."""

    system: PointMassSystem
    run: Integration
    compiled: Compiled
    trajectory: pd.DataFrame

    @property
    def name(self) -> str:
        """The phase name."""
        return self.system.phase.name


@dataclass(frozen=True)
class Spawn:
    """A child body started by a ``goto`` event: when, from what state, into which phase."""

    name: str
    parent_phase: str
    time: float
    state: np.ndarray
    phase: str


@dataclass(frozen=True)
class Flight:
    """A body's flight through its phases.

    Attributes
    ----------
    name : str
        Body name (``"main"`` for the mission's own vehicle).
    phases : list of PhaseRun
    events : list of Event
        Every event, in order (phase changes included, by their event names).
    failure : str or None
        A physics failure: time and cause.
    spawns : list of Spawn
        Children started during the flight.
    """

    name: str
    phases: list[PhaseRun]
    events: list[Event]
    failure: str | None
    spawns: list[Spawn] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def trajectory(self) -> pd.DataFrame:
        """All phases' samples, in time order, with a ``phase`` column."""
        return pd.concat([p.trajectory for p in self.phases], ignore_index=True)


def _jump(
    case: PointMassCase, system: PointMassSystem, event: PhaseEventSpec, x: np.ndarray, t: float
) -> np.ndarray:
    """The state after ``event``'s jump.

    Raises
    ------
    FieldError
        The jump would leave no mass (a case error at the jump's key).
    """
    out = x.copy()
    jump = event.jump
    if jump is None:
        return out
    k = system.dynamics.state.index("mass")
    if jump.drop_mass is not None:
        out[k] = x[k] - jump.drop_mass
        if not out[k] > 0.0:
            raise FieldError(
                f"{_event_key(case, system.phase, event)}.jump.drop_mass",
                f"at t = {t:.3f} s dropping {jump.drop_mass:g} kg from {x[k]:g} kg leaves "
                f"{out[k]:g} kg (must stay > 0 kg)",
                jump.drop_mass,
            )
    if jump.mass is not None:
        out[k] = jump.mass
    return out


def _check_entry(case: PointMassCase, spec: PhaseSpec, mass: float, t: float) -> list[str]:
    """Warnings on the mass a phase starts with; a case error if its engine has nothing to
    burn."""
    i = next(i for i, p in enumerate(case.phase_specs()) if p.name == spec.name)
    vehicle = case.vehicle_of(spec)
    if vehicle.propulsion is not None and not mass - vehicle.propellant_mass > 0.0:
        raise FieldError(
            f"phases[{i}].vehicle.propellant_mass",
            f"phase {spec.name!r} begins at t = {t:.3f} s with {mass:g} kg, not more than its "
            f"{vehicle.propellant_mass:g} kg of propellant",
            vehicle.propellant_mass,
        )
    if spec.vehicle is not None and abs(mass - vehicle.mass) > 1e-6 * vehicle.mass + 1e-6:
        return [
            f"phases[{i}].vehicle.mass: phase {spec.name!r} declares {vehicle.mass:g} kg but "
            f"begins at t = {t:.3f} s with {mass:g} kg; it is flown with {mass:g} kg"
        ]
    return []


def _event_key(case: PointMassCase, phase: PhaseSpec, event: PhaseEventSpec) -> str:
    i = next(i for i, p in enumerate(case.phase_specs()) if p.name == phase.name)
    j = next(j for j, e in enumerate(phase.events) if e is event)
    return f"phases[{i}].events[{j}]"


def fly_phase(
    system: PointMassSystem,
    x0: np.ndarray,
    t0: float,
    settings: IntegratorSettings,
    progress: Callable[[float], None] | None = None,
    parameters: dict[str, float] | None = None,
) -> PhaseRun:
    """Fly one phase from ``(t0, x0)`` to its first terminal event.

    Parameters
    ----------
    system : PointMassSystem
        The phase's closed-loop system.
    x0 : numpy.ndarray
        State at the phase's start, in the formulation's layout, SI.
    t0 : float
        Mission time at the start, [s].
    settings : IntegratorSettings
    progress : callable, optional
        ``progress(t)`` with the mission time [s].
    parameters : dict, optional
        Parameter values by key path (SI) replacing the nominal ones.

    Returns
    -------
    PhaseRun
    """
    case, phase = system.case, system.phase
    mass = float(x0[system.dynamics.state.index("mass")])
    values = {"ignition_time": t0, "phase.start_time": t0, "phase.start_mass": mass}
    p = system.nominal_parameters(values | dict(parameters or {}))
    t_max = case.events.max_time
    if phase.max_duration is not None:
        t_max = min(t_max, t0 + phase.max_duration)
    fns = system.functions
    compiled = compile_system(fns, settings)
    limits = case.constraints_of(phase)
    refine = tuple(
        column for key, column in CONSTRAINT_COLUMNS.items() if getattr(limits, key) is not None
    )
    run = integrate(
        fns, x0, p, t_max, settings, t0=t0, progress=progress, compiled=compiled, refine=refine
    )
    times, outputs = sample(fns, run, case.simulation.output_step, compiled)
    trajectory = pd.DataFrame(outputs, columns=list(fns.output_names))
    trajectory["time_s"] = times
    trajectory["phase"] = phase.name
    return PhaseRun(system, run, compiled, trajectory)


def fly(
    case: PointMassCase,
    x0: np.ndarray,
    t0: float = 0.0,
    phase: str | None = None,
    name: str = "main",
    progress: Callable[[float], None] | None = None,
    parameters: dict[str, float] | None = None,
) -> Flight:
    """Fly a body from ``(t0, x0)`` through ``phase`` and the phases its events go to.

    Parameters
    ----------
    case : PointMassCase
    x0 : numpy.ndarray
        Initial state, formulation layout, SI.
    t0 : float
        Mission time at the start, [s].
    phase : str, optional
        The first phase (default: the case's first).
    name : str
        Body name, for messages.
    progress : callable, optional
        ``progress(t)`` with the mission time [s].
    parameters : dict, optional
        Parameter values by key path (SI) for every phase.

    Returns
    -------
    Flight
    """
    settings = settings_of(case)
    spec = case.phase(phase) if phase else case.phase_specs()[0]
    runs: list[PhaseRun] = []
    events: list[Event] = []
    spawns: list[Spawn] = []
    warnings: list[str] = []
    failure: str | None = None
    x, t = np.asarray(x0, dtype=float), float(t0)
    modes: dict[str, float] = {}
    for _ in range(MAX_PHASE_CHANGES):
        system = build_system(case, spec)
        k_mass = system.dynamics.state.index("mass")
        if runs:  # the first phase's mass is the case's own
            warnings += _check_entry(case, spec, float(x[k_mass]), t)
        else:
            _check_entry(case, spec, float(x[k_mass]), t)
        # discrete modes (the bank sign) carry over a phase change
        carried = {m: v for m, v in modes.items() if m in system.closed_loop.modes}
        flown = fly_phase(system, x, t, settings, progress, carried | dict(parameters or {}))
        layout = system.closed_loop.vector_layout
        final = flown.run.parameters[-1]
        modes = {m: float(final[layout.index(m)]) for m in system.closed_loop.modes.names}
        runs.append(flown)
        events.extend(flown.run.events)
        failure = flown.run.failure
        last = flown.run.events[-1] if flown.run.events else None
        event = next((e for e in spec.events if last and e.name == last.name), None)
        if failure is not None or event is None or event.action != "goto":
            break
        t, x_event = float(flown.run.times[-1]), flown.run.states[-1]
        x = _jump(case, system, event, x_event, t)
        if event.spawn is not None:
            child = x_event.copy()
            child[k_mass] = event.spawn.mass or (
                event.jump.drop_mass if event.jump else child[k_mass]
            )
            body = event.spawn.name
            count = sum(1 for s in spawns if s.name == body or s.name.startswith(body + "-"))
            name_k = body if count == 0 else f"{body}-{count + 1}"  # a spawn inside a loop
            spawns.append(Spawn(name_k, spec.name, t, child, event.spawn.phase))
        spec = case.phase(event.target)
    else:
        failure = (
            f"t = {t:.3f} s: more than {MAX_PHASE_CHANGES} phase changes (a loop of goto events)"
        )
    return Flight(name, runs, events, failure, spawns, warnings)
