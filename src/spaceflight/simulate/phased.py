"""Fly a mission of phases, for any kind of dynamics: the one phase loop.

A body flies a phase on the engine (:func:`spaceflight.simulate.engine.integrate`) until
one of the phase's events ends it. A ``goto`` event applies the event's state jump and
continues in its target phase; with a ``spawn`` it also starts a child body (a spent
stage) from the event's state, flown the same way on its own to its own end. Every phase
is one engine integration: the engine's event semantics hold in every phase, for the
main body and its children alike.

What a kind of flight supplies is a :class:`PhasedMission`: which phase comes first,
how a phase is built into a :class:`PhaseSystem` (its closed loop, parameters, time
limit and entry checks), and where each phase event sits in the case file (for
messages). The point-mass missions (:mod:`spaceflight.simulate.mission`) and the
attitude missions (:mod:`spaceflight.simulate.attitude_mission`) are two such kinds; a
new kind of flight is one more, with no second loop.

State jumps (:class:`~spaceflight.mission.phases.JumpSpec`) act on the state by name:
``drop_mass`` and ``mass`` on the state ``mass``, ``set`` on any named state (a
controller's integral reset to zero, say), ``delta_v`` on the velocity (the Cartesian
``vx_F, vy_F, vz_F`` of a frame F, or the spherical ``speed``, ``flight_path_angle``,
``heading``). A jump naming a state the phase's dynamics do not have is a case error at
the jump's key, found before the flight starts. A spawned body's own jump (a de-orbit
impulse) is applied, the same way, to its state in its first phase.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
import pandas as pd

from spaceflight.dynamics.layout import Layout
from spaceflight.mission.phases import PhaseEventSpec, SpawnSpec
from spaceflight.simulate.closed_loop import ClosedLoop
from spaceflight.simulate.engine import (
    Compiled,
    Integration,
    OdeSystem,
    compile_system,
    integrate,
    sample,
)
from spaceflight.simulate.integrators import IntegratorSettings
from spaceflight.simulate.jumps import (
    apply_impulse,
    apply_jump,
    carry_state,
    check_jump,
    velocity_states,
)
from spaceflight.simulate.result import Event

__all__ = [
    "MAX_PHASE_CHANGES",
    "Flight",
    "PhaseRun",
    "PhaseSystem",
    "PhasedMission",
    "Spawn",
    "apply_impulse",
    "apply_jump",
    "check_jumps",
    "fly",
    "finite_or_none",
    "fly_phase",
    "phase_summaries",
    "velocity_states",
]

#: a mission longer than this many phase changes is reported as a loop
MAX_PHASE_CHANGES = 100


class PhaseSystem(Protocol):
    """One phase of one kind of flight, built for the engine.

    Attributes
    ----------
    phase_name : str
        The phase's name (the trajectory's ``phase`` column).
    state : Layout
        The dynamics' state layout.
    closed_loop : ClosedLoop
        Dynamics, laws and events composed; ``closed_loop.system`` is what the engine runs.
    declared_events : sequence of PhaseEventSpec
        The case-file events of the phase (their actions decide what follows the phase).
    refine : tuple of str
        Output columns whose peaks the engine locates between steps.
    output_step : float
        Output sampling interval, [s].
    """

    @property
    def phase_name(self) -> str: ...

    @property
    def state(self) -> Layout:
        """The phase's state layout (names, SI units): what jumps act on."""
        ...

    @property
    def closed_loop(self) -> ClosedLoop: ...

    @property
    def declared_events(self) -> Sequence[PhaseEventSpec]: ...

    @property
    def refine(self) -> tuple[str, ...]: ...

    @property
    def output_step(self) -> float: ...

    @property
    def integrator(self) -> IntegratorSettings | None:
        """The phase's own integrator settings; None: the mission's ``settings``."""
        ...

    def start(
        self, x0: np.ndarray, t0: float, values: dict[str, float]
    ) -> tuple[np.ndarray, float]:
        """The parameter vector ``P`` and the latest end time [s] of the phase begun at
        ``(t0, x0)``, with ``values`` (key path -> SI) replacing nominal parameters."""
        ...

    def entry_warnings(self, x0: np.ndarray, t0: float, first: bool) -> list[str]:
        """Warnings on the state the phase begins with (a case error where it cannot be
        flown); ``first`` is True for the mission's first phase."""
        ...

    def spawn_state(
        self, event: PhaseEventSpec, spawn: SpawnSpec, x_event: np.ndarray
    ) -> np.ndarray:
        """The state the body ``spawn`` of ``event`` starts with (in the layout of its
        first phase, ``spawn.phase``), before its own jump."""
        ...


class PhasedMission(Protocol):
    """A kind of flight's phases: settings, the first phase, and how to build one."""

    @property
    def settings(self) -> IntegratorSettings: ...

    def first_phase(self) -> str:
        """Name of the phase the mission begins with."""
        ...

    def phase_names(self) -> tuple[str, ...]:
        """Every declared phase name."""
        ...

    def build(self, phase: str) -> PhaseSystem:
        """The phase ``phase`` built for the engine (no evaluation)."""
        ...

    def event_key(self, phase: str, event: PhaseEventSpec) -> str:
        """Key path of ``event`` of phase ``phase`` in the case file (``phases[i].events[j]``)."""
        ...


@dataclass(frozen=True)
class PhaseRun:
    """One phase flown by one body: the system, the engine's run and its samples."""

    system: PhaseSystem
    run: Integration
    compiled: Compiled
    trajectory: pd.DataFrame

    @property
    def name(self) -> str:
        """The phase name."""
        return self.system.phase_name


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
    warnings : list of str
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


def check_jumps(mission: PhasedMission) -> None:
    """Check every declared jump against its phase's state names before the flight.

    Raises
    ------
    FieldError
        At the first jump naming an undeclared state (``phases[i].events[j].jump...``).
    """
    for name in mission.phase_names():
        system = mission.build(name)
        state = system.state
        for event in system.declared_events:
            if event.jump is None:
                continue
            key = mission.event_key(name, event)
            check_jump(event.jump, state, f"{key}.jump")
        for event in system.declared_events:
            for k, spawn in enumerate(event.spawned()):
                if spawn.jump is not None:
                    key = f"{mission.event_key(name, event)}.{event.spawn_key(k)}.jump"
                    check_jump(spawn.jump, mission.build(spawn.phase).state, key)


#: compiled systems by the identity of their (immutable) OdeSystem and settings
_COMPILED: dict[tuple[int, IntegratorSettings], tuple[OdeSystem, Compiled]] = {}


def _compiled(fns: OdeSystem, settings: IntegratorSettings) -> Compiled:
    """:func:`compile_system` once per system object and settings (a phase flown again,
    by a mission that keeps its built phases, reuses its loaded library)."""
    key = (id(fns), settings)
    hit = _COMPILED.get(key)
    if hit is not None and hit[0] is fns:
        return hit[1]
    if len(_COMPILED) > 64:
        _COMPILED.clear()
    compiled = compile_system(fns, settings)
    _COMPILED[key] = (fns, compiled)
    return compiled


def fly_phase(
    system: PhaseSystem,
    x0: np.ndarray,
    t0: float,
    settings: IntegratorSettings,
    progress: Callable[[float], None] | None = None,
    parameters: dict[str, float] | None = None,
) -> PhaseRun:
    """Fly one phase from ``(t0, x0)`` to its first terminal event.

    Parameters
    ----------
    system : PhaseSystem
        The phase's closed-loop system.
    x0 : numpy.ndarray
        State at the phase's start, in the dynamics' layout, SI.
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
    p, t_max = system.start(x0, t0, dict(parameters or {}))
    fns: OdeSystem = system.closed_loop.system
    compiled = _compiled(fns, settings)
    run = integrate(
        fns,
        x0,
        p,
        t_max,
        settings,
        t0=t0,
        progress=progress,
        compiled=compiled,
        refine=system.refine,
    )
    times, outputs = sample(fns, run, system.output_step, compiled)
    trajectory = pd.DataFrame(outputs, columns=list(fns.output_names))
    trajectory["time_s"] = times
    trajectory["phase"] = system.phase_name
    return PhaseRun(system, run, compiled, trajectory)


def _spawn_name(spawns: list[Spawn], body: str) -> str:
    """A spawn's name, suffixed ``-2``, ``-3``... when a loop spawns it again."""
    count = sum(1 for s in spawns if s.name == body or s.name.startswith(body + "-"))
    return body if count == 0 else f"{body}-{count + 1}"


def fly(
    mission: PhasedMission,
    x0: np.ndarray,
    t0: float = 0.0,
    phase: str | None = None,
    name: str = "main",
    progress: Callable[[float], None] | None = None,
    parameters: dict[str, float] | None = None,
) -> Flight:
    """Fly a body from ``(t0, x0)`` through ``phase`` and the phases its events go to.

    Discrete modes (the bank sign) carry over a phase change; a ``goto`` event's jump is
    applied by state name (:func:`apply_jump`); its ``spawn`` starts a child body, listed
    in :attr:`Flight.spawns` and flown by the caller.

    Parameters
    ----------
    mission : PhasedMission
    x0 : numpy.ndarray
        Initial state, SI, in the first phase's state layout.
    t0 : float
        Mission time at the start, [s].
    phase : str, optional
        The first phase (default: the mission's first).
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
    current = phase or mission.first_phase()
    runs: list[PhaseRun] = []
    events: list[Event] = []
    spawns: list[Spawn] = []
    warnings: list[str] = []
    failure: str | None = None
    x, t = np.asarray(x0, dtype=float), float(t0)
    modes: dict[str, float] = {}
    for _ in range(MAX_PHASE_CHANGES):
        system = mission.build(current)
        entry = system.entry_warnings(x, t, first=not runs)
        warnings += entry if runs else []  # the first phase's state is the case's own
        carried = {m: v for m, v in modes.items() if m in system.closed_loop.modes}
        settings = system.integrator or mission.settings
        flown = fly_phase(system, x, t, settings, progress, carried | dict(parameters or {}))
        layout = system.closed_loop.vector_layout
        final = flown.run.parameters[-1]
        modes = {m: float(final[layout.index(m)]) for m in system.closed_loop.modes.names}
        runs.append(flown)
        events.extend(flown.run.events)
        failure = flown.run.failure
        last = flown.run.events[-1] if flown.run.events else None
        event = next((e for e in system.declared_events if last and e.name == last.name), None)
        if failure is not None or event is None or event.action not in ("goto", "stop"):
            break
        t, x_event = float(flown.run.times[-1]), flown.run.states[-1]
        key = mission.event_key(current, event)
        for k, body in enumerate(event.spawned()):
            child = system.spawn_state(event, body, x_event)
            child_state = mission.build(body.phase).state
            child = apply_jump(body.jump, child_state, child, t, f"{key}.{event.spawn_key(k)}")
            spawns.append(Spawn(_spawn_name(spawns, body.name), current, t, child, body.phase))
        if event.action == "stop":
            break
        assert event.target is not None  # a goto event names its target (validated)
        x = apply_jump(event.jump, system.state, x_event, t, key)
        current = event.target
        x = carry_state(system.state, x, mission.build(current).state)
    else:
        failure = (
            f"t = {t:.3f} s: more than {MAX_PHASE_CHANGES} phase changes (a loop of goto events)"
        )
    return Flight(name, runs, events, failure, spawns, warnings)


def phase_summaries(flight: Flight) -> list[dict[str, Any]]:
    """``summary["phases"]``: ``{name, start_time_s, end_time_s, end_event, final}`` of
    each phase flown (``final``: the last sample's numeric columns, NaN as None)."""
    out = []
    for flown in flight.phases:
        numeric = flown.trajectory.select_dtypes("number")
        events = flown.run.events
        out.append(
            {
                "name": flown.name,
                "start_time_s": float(flown.run.times[0]),
                "end_time_s": float(flown.run.times[-1]),
                "end_event": events[-1].name if events else None,
                "final": {c: finite_or_none(v) for c, v in numeric.iloc[-1].items()},
            }
        )
    return out


def finite_or_none(value: Any) -> float | None:
    """``float(value)``, or None where it is not finite (JSON has no NaN)."""
    f = float(value)
    return f if np.isfinite(f) else None
