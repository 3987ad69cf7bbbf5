"""Attitude missions: an attitude case's ``[[phases]]`` on the one phase loop.

:class:`AttitudeMission` is the :class:`~spaceflight.simulate.phased.PhasedMission` of
an attitude case; a phase is :func:`~spaceflight.simulate.attitude_build.build_attitude`
of the case with the phase's gains, with the phase's events and its start time as a
phase constant. :func:`run_attitude_mission` flies it
(:func:`spaceflight.simulate.phased.fly`) and returns the case's :class:`Result`, with
the attitude trajectory columns, a ``phase`` column and ``summary["phases"]``.

Phase triggers (:data:`~spaceflight.mission.phases.ATTITUDE_TRIGGERS`), as engine event
functions of the closed loop's signals:

.. math::

    e_{\\text{phase\\_time}} = t - t_0 - \\tau, \\quad e_{\\text{time}} = t - \\tau, \\quad
    e_{\\text{nutation}} = \\vartheta - \\tau, \\quad
    e_{\\text{attitude\\_error}} = \\max_k |\\theta_k| - \\tau

with :math:`t_0` the phase's start, :math:`\\vartheta` the nutation angle (body 3-axis
from the reference 3-axis; seed 002 eq. 10) and :math:`\\theta_k` the 2-1-3 Euler angles
of the body from the reference frame (seed 002 eq. 18) that the PID acts on.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.mission.attitude import AttitudeCase
from spaceflight.mission.attitude_phases import AttitudePhaseSpec
from spaceflight.mission.phases import PhaseEventSpec, SpawnSpec
from spaceflight.simulate.attitude_build import AttitudeBuild, build_attitude
from spaceflight.simulate.attitude_integrators import simulation_settings
from spaceflight.simulate.closed_loop import ClosedLoop
from spaceflight.simulate.events import EventSpec
from spaceflight.simulate.integrators import IntegratorSettings
from spaceflight.simulate.phased import Flight, check_jumps, fly

__all__ = ["AttitudeMission", "AttitudePhaseSystem", "fly_attitude_mission"]

#: the phase constant of an attitude phase: its start time [s]
ATTITUDE_PHASE_CONSTANTS = Layout([Variable("phase.start_time", "s")])

_ACTIONS = {"stop": "stop", "record": "record", "fail": "failure", "goto": "goto"}


def _trigger_expression(event: PhaseEventSpec, c: Mapping[str, Any]) -> Any:
    """The event function of an attitude phase event (module docstring), falling when
    the threshold is crossed in the event's direction."""
    signal, threshold = event.trigger()
    assert threshold is not None  # attitude triggers all carry a threshold
    if signal == "phase_time":
        return c["time"] - c["phase.start_time"] - threshold
    if signal == "attitude_error":
        theta = [ca.fabs(c[f"euler_213_theta{k}"]) for k in (1, 2, 3)]
        return ca.fmax(theta[0], ca.fmax(theta[1], theta[2])) - threshold
    return c[signal] - threshold


def phase_event(event: PhaseEventSpec, c: Mapping[str, Any]) -> tuple[EventSpec, Any]:
    """Engine event of a case-file attitude phase event.

    A rising crossing is watched as the falling crossing of the negated function, as in
    point-mass phases (the engine's "already met at the start" check reads falling
    functions).
    """
    expr, direction = _trigger_expression(event, c), event.crossing()
    if direction > 0:
        expr, direction = -expr, -1
    spec = EventSpec(
        event.name, direction, _ACTIONS[event.action], message=event.message, target=event.target
    )
    return spec, expr


@dataclass(frozen=True, eq=False)
class AttitudePhaseSystem:
    """One attitude phase built for the phase loop
    (:class:`~spaceflight.simulate.phased.PhaseSystem`)."""

    case: AttitudeCase
    phase: AttitudePhaseSpec

    @cached_property
    def built(self) -> AttitudeBuild:
        """The case built with the phase's gains, events and start-time constant."""
        case = self.case
        if self.phase.control is not None and case.control is not None:
            gains = self.phase.control.model_dump()
            case = case.model_copy(update={"control": case.control.model_copy(update=gains)})
        events = self.phase.events
        return build_attitude(
            case,
            phase_events=lambda c: [phase_event(e, c) for e in events],
            constants=ATTITUDE_PHASE_CONSTANTS,
        )

    @property
    def phase_name(self) -> str:
        """The phase's name."""
        return self.phase.name

    @property
    def state(self) -> Layout:
        """The attitude state layout (quaternion, body rates, PID integral)."""
        return self.built.loop.dynamics.state

    @property
    def closed_loop(self) -> ClosedLoop:
        """The phase's closed loop."""
        return self.built.loop

    @property
    def declared_events(self) -> tuple[PhaseEventSpec, ...]:
        """The phase's case-file events."""
        return tuple(self.phase.events)

    @property
    def refine(self) -> tuple[str, ...]:
        """No peaks are located in attitude phases."""
        return ()

    @property
    def output_step(self) -> float:
        """``simulation.output_interval``, [s]."""
        return self.case.simulation.output_interval

    @property
    def integrator(self) -> None:
        """None: the mission's integrator settings in every phase."""
        return None

    def start(
        self, x0: np.ndarray, t0: float, values: dict[str, float]
    ) -> tuple[np.ndarray, float]:
        """``P`` with the phase's start time, and its end-time limit: the case's
        ``simulation.duration``, or ``max_duration`` after ``t0`` when sooner, [s]."""
        layout = self.built.loop.vector_layout
        p = np.array(self.built.p0, dtype=float, copy=True)
        for name, value in ({"phase.start_time": t0} | values).items():
            p[layout.index(name)] = value
        t_max = self.case.simulation.duration
        if self.phase.max_duration is not None:
            t_max = min(t_max, t0 + self.phase.max_duration)
        return p, t_max

    def entry_warnings(self, x0: np.ndarray, t0: float, first: bool) -> list[str]:
        """None: an attitude state enters any phase."""
        return []

    def spawn_state(
        self, event: PhaseEventSpec, spawn: SpawnSpec, x_event: np.ndarray
    ) -> np.ndarray:
        """Attitude missions spawn no bodies (refused when the case is validated)."""
        raise NotImplementedError("attitude missions do not spawn bodies")


@dataclass(frozen=True)
class AttitudeMission:
    """An attitude case's phases (:class:`~spaceflight.simulate.phased.PhasedMission`)."""

    case: AttitudeCase

    @property
    def settings(self) -> IntegratorSettings:
        """The engine settings of the case's ``[simulation]`` section."""
        return simulation_settings(self.case.simulation)

    def first_phase(self) -> str:
        """The first declared phase."""
        return self.case.phase_specs()[0].name

    def phase_names(self) -> tuple[str, ...]:
        """Every phase name, in declaration order."""
        return tuple(p.name for p in self.case.phase_specs())

    def build(self, phase: str) -> AttitudePhaseSystem:
        """The phase built (no evaluation until the loop flies it)."""
        return AttitudePhaseSystem(self.case, self.case.phase(phase))

    def event_key(self, phase: str, event: PhaseEventSpec) -> str:
        """``phases[i].events[j]`` of ``event`` in phase ``phase``."""
        specs = self.case.phase_specs()
        i = next(i for i, p in enumerate(specs) if p.name == phase)
        j = next(j for j, e in enumerate(specs[i].events) if e is event)
        return f"phases[{i}].events[{j}]"


def fly_attitude_mission(case: AttitudeCase) -> Flight:
    """Fly an attitude case's phases from its initial state.

    Parameters
    ----------
    case : AttitudeCase
        A validated ``mode = "simulate"`` case with ``[[phases]]``.

    Returns
    -------
    Flight
        The main body's phases, events and failure.
    """
    mission = AttitudeMission(case)
    check_jumps(mission)
    first = mission.build(mission.first_phase())
    return fly(mission, first.built.x0, 0.0)
