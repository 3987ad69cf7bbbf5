"""The 6-DoF launcher's phases for the one phase loop (:mod:`spaceflight.simulate.phased`).

:class:`LauncherMission` is the :class:`~spaceflight.simulate.phased.PhasedMission` of a
``launcher-6dof`` case (:mod:`spaceflight.mission.launcher`); a phase is a
:class:`LauncherPhaseSystem`:

controlled (a burning configuration k)
    :class:`~spaceflight.dynamics.rigid_body.RigidBody6DoF` over the case's Earth with
    US76 air, configuration k's mass properties (the stack burning stage k), stage k's
    solid motor (:class:`~spaceflight.vehicle.thrust_curve.ThrustCurve`, nozzle-exit
    pressure correction, ignited at the phase's start) and aerodynamics, the nozzle
    servo (:class:`~spaceflight.control.tvc.TvcActuator`) and the coupled-axes PID
    (:class:`~spaceflight.control.tvc.CoupledAxesPid`, with its error integrals as state
    and, at a non-zero ``control.sample_rate``, sampled with a zero-order hold:
    :class:`~spaceflight.guidance.base.SampledLaw`);
ballistic (``control = "rcs"``)
    configuration k coasting (no thrust, no nozzle servo) under the coupled-axes law on
    the RCS torques (seed eqs. 31-32), gains from ``control.rcs`` (:func:`rcs_gains`);
uncontrolled (``controlled = false``)
    stage k's spent body (its structure's mass properties), or the released part the
    phase names (``body``: the fairing, the payload), no thrust, no control, the phase's
    ``drag`` (default the case's ``spent_aero``) along the air velocity
    (:class:`~spaceflight.dynamics.rigid_body_terms.DragAero`), flown to ground impact.

Every phase watches ``impact`` (altitude through 0 m: stop), the rigid body's failure
conditions (``propellant_exhausted``, ``aero_table_limit``;
:func:`~spaceflight.simulate.rigid_body_events.rigid_body_events`) and, controlled,
``attitude_diverged``: a failure when the pitch or yaw error exceeds
``control.max_attitude_error`` (gains that destabilise the vehicle). A motor burns its
propellant mass in :math:`m_p/\\dot m` (the declared ``burn_time`` to the schema's
tolerance), so its burnout empties the tank exactly.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.control.integral_state import WithIntegralState
from spaceflight.control.tvc import CoupledAxesPid, TvcActuator
from spaceflight.dynamics.base import ControlledDynamics
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.dynamics.rigid_body import RigidBody6DoF
from spaceflight.dynamics.rigid_body_terms import AxisymmetricAero, DragAero
from spaceflight.environment.earth_model import EarthModel, earth_model
from spaceflight.environment.us76 import US76
from spaceflight.frames.quaternion import dcm_to_q
from spaceflight.guidance.base import SampledLaw
from spaceflight.mission.launcher import LauncherAeroSpec, LauncherCase, LauncherPhaseSpec
from spaceflight.mission.phases import PhaseEventSpec, SpawnSpec
from spaceflight.mission.quantity import FieldError
from spaceflight.simulate.closed_loop import ClosedLoop, close_loop
from spaceflight.simulate.events import EventSpec
from spaceflight.simulate.integrators import IntegratorSettings
from spaceflight.simulate.launcher_reference import reference_programme
from spaceflight.simulate.rigid_body_events import rigid_body_events
from spaceflight.vehicle.thrust_curve import ThrustCurve
from spaceflight.vehicle.variable_mass import Configuration

__all__ = [
    "LauncherMission",
    "LauncherPhaseSystem",
    "initial_state",
    "launcher_earth",
    "launcher_mission",
    "rcs_gains",
]

#: the phase constant of a launcher phase: its start time [s]
CONSTANTS = Layout([Variable("phase.start_time", "s")])
_ACTIONS = {"stop": "stop", "record": "record", "fail": "failure", "goto": "goto"}


def launcher_earth(case: LauncherCase) -> EarthModel:
    """The case's Earth model."""
    return earth_model(case.earth.model)


def _aero(spec: LauncherAeroSpec) -> AxisymmetricAero:
    return AxisymmetricAero(
        spec.model(), spec.reference_area, spec.reference_length, tuple(spec.absent)
    )


def _motor(case: LauncherCase, k: int) -> ThrustCurve:
    """Stage k's motor, burning its propellant mass in m_p / mdot [s]."""
    stage = case.vehicle.mass_properties.stages[k]
    assert stage.motor is not None  # required by the schema
    burn = stage.propellant.mass / stage.motor.mass_flow
    return stage.motor.thrust_curve(burn, name=f"{stage.name} motor")


@dataclass(frozen=True, eq=False)
class LauncherPhaseSystem:
    """One launcher phase built for the phase loop (module docstring)."""

    case: LauncherCase
    phase: LauncherPhaseSpec

    @property
    def index(self) -> int:
        """The 0-based configuration (stage) index."""
        return self.phase.configuration - 1

    @cached_property
    def body(self) -> RigidBody6DoF:
        """The rigid body of the phase (stack burning stage k, or stage k spent)."""
        case, k = self.case, self.index
        stages = case.vehicle.mass_properties.stages
        earth = launcher_earth(case)
        if self.phase.controlled:
            config = case.vehicle.mass_properties.configurations()[k]
            aero = _aero(case.vehicle.configurations[k].aero)
            motor = _motor(case, k) if self.burning else None
            return RigidBody6DoF(earth, "earth_fixed", config, motor, US76(), aero)
        spent: Configuration = stages[k].stage().spent()
        if self.phase.body is not None:
            i = case.phases.index(self.phase)
            spent = case.vehicle.mass_properties.released_part(self.phase.body, f"phases[{i}].body")
        drag = self.phase.drag or case.vehicle.spent_aero
        aero = DragAero(drag.model(), drag.reference_area)
        return RigidBody6DoF(earth, "earth_fixed", spent, None, US76(), aero)

    @property
    def burning(self) -> bool:
        """Stage k's motor burns in this phase (controlled with ``control = "tvc"``)."""
        return self.phase.controlled and self.phase.control == "tvc"

    @cached_property
    def law(self) -> CoupledAxesPid:
        """The coupled-axes PID: on the nozzle commands (TVC, eqs. 29-30), or on the
        RCS torques of a ballistic phase (eqs. 31-32; :func:`rcs_gains`)."""
        c = self.case.control
        reference = reference_programme(self.case)
        if not self.burning:
            kp, kd = rcs_gains(self.body, c.rcs.frequency, c.rcs.damping)
            return CoupledAxesPid(
                reference, "rcs", c.errors, kp, kd, 0.0, max_torque=c.rcs.max_torque,
                key="control",
            )  # fmt: skip
        return CoupledAxesPid(
            reference, "tvc", c.errors, c.kp, c.kd, c.ki, schedule=c.schedule,
            command_suffix="_command", key="control",
        )  # fmt: skip

    @cached_property
    def closed_loop(self) -> ClosedLoop:
        """Dynamics, law and events composed for the engine."""
        events = list(self.phase.events)
        if not self.phase.controlled:
            return close_loop(
                self.body, [], rigid_body_events(self.body, lambda c: self._events(c, events)),
                name=_name(self.phase.name), constants=CONSTANTS,
            )  # fmt: skip
        tvc = self.case.vehicle.tvc
        plant: ControlledDynamics = self.body
        if self.burning:
            plant = TvcActuator(self.body, tvc.max_deflection, tvc.max_rate, tvc.time_constant)
        dynamics: ControlledDynamics = WithIntegralState(plant, self.law)
        rate = self.case.control.sample_rate
        law = SampledLaw(self.law, 1.0 / rate) if rate > 0.0 else self.law
        return close_loop(
            dynamics, [law], rigid_body_events(self.body, lambda c: self._events(c, events)),
            name=_name(self.phase.name), constants=CONSTANTS,
        )  # fmt: skip

    def _events(self, c: Mapping[str, Any], events: list[PhaseEventSpec]) -> list:
        out = [(EventSpec("impact", -1, "stop"), c["altitude"])]
        if self.phase.controlled:
            pitch, yaw, _ = self.law.attitude_errors(c)
            limit = self.case.control.max_attitude_error
            message = (
                f"attitude_diverged: the pitch or yaw error exceeds {math.degrees(limit):g} "
                "deg (control.max_attitude_error): the gains do not stabilise the vehicle"
            )
            margin = limit - ca.fmax(ca.fabs(pitch), ca.fabs(yaw))
            out.append((EventSpec("attitude_diverged", -1, "failure", message=message), margin))
        for event in events:
            expr, direction = self._trigger(event, c), event.crossing()
            if direction > 0:
                expr, direction = -expr, -1
            spec = EventSpec(
                event.name, direction, _ACTIONS[event.action], message=event.message,
                target=event.target,
            )  # fmt: skip
            out.append((spec, expr))
        return out

    def _trigger(self, event: PhaseEventSpec, c: Mapping[str, Any]) -> Any:
        signal, threshold = event.trigger()
        if signal == "burnout":
            motor = _motor(self.case, self.index)
            return c["phase.start_time"] + float(motor.burn_time or 0.0) - c["time"]
        assert threshold is not None
        if signal == "phase_time":
            return c["time"] - c["phase.start_time"] - threshold
        return c[signal] - threshold

    # -- PhaseSystem protocol
    @property
    def phase_name(self) -> str:
        """The phase's name."""
        return self.phase.name

    @property
    def state(self) -> Layout:
        """The integrated state: the body's, then servo, integral and held commands."""
        return self.closed_loop.state

    @property
    def declared_events(self) -> tuple[PhaseEventSpec, ...]:
        """The phase's case-file events."""
        return tuple(self.phase.events)

    @property
    def refine(self) -> tuple[str, ...]:
        """The dynamic-pressure peak (MaxQ) is located between steps."""
        return ("dynamic_pressure_Pa",)

    @property
    def output_step(self) -> float:
        """``simulation.output_step`` [s]."""
        return self.case.simulation.output_step

    @property
    def integrator(self) -> IntegratorSettings | None:
        """A phase under the sampled controller with ``simulation.sampled_integrator =
        "rk4"``: the classical RK4 step over each hold interval (step = the sample period,
        steps end on the sample instants); None (the case's ``integrator``) otherwise."""
        s, rate = self.case.simulation, self.case.control.sample_rate
        if s.sampled_integrator is None or not self.phase.controlled or rate <= 0.0:
            return None
        return IntegratorSettings(s.sampled_integrator, rtol=s.rtol, atol=s.atol,
                                  step=1.0 / rate, max_step=1.0 / rate)  # fmt: skip

    def start(
        self, x0: np.ndarray, t0: float, values: dict[str, float]
    ) -> tuple[np.ndarray, float]:
        """``P`` (pad, nozzle, ignition at ``t0``) and the time limit [s]."""
        launch = self.case.launch
        nozzle = self.case.vehicle.configurations[self.index].nozzle_x
        base = {
            "phase.start_time": t0, "ignition_time": t0, "launch_latitude": launch.latitude,
            "launch_longitude": launch.longitude, "launch_azimuth": launch.azimuth,
            "nozzle_x": nozzle,
        }  # fmt: skip
        return self.closed_loop.nominal_vector(base | values), self.case.simulation.t_max

    def entry_warnings(self, x0: np.ndarray, t0: float, first: bool) -> list[str]:
        """A case error when the entering mass is not the configuration's full mass."""
        config = self.body.mass_properties
        assert config is not None
        mass = float(x0[self.state.index("mass")])
        full = config.full_mass
        # 1 g: the burnout event's location leaves the integrated mass within micrograms
        # of the configuration's; a case error is a mass in kilograms
        if not math.isclose(mass, full, rel_tol=1e-9, abs_tol=1e-3):
            raise FieldError(
                f"phases[{self.case.phases.index(self.phase)}].configuration",
                f"phase {self.phase.name!r} begins at t = {t0:.3f} s with {mass:.6f} kg; its "
                f"configuration {self.phase.configuration} ({config.name!r}) weighs "
                f"{full:g} kg: the separation's drop_mass must leave exactly that",
                self.phase.configuration,
            )
        return []

    def spawn_state(
        self, event: PhaseEventSpec, spawn: SpawnSpec, x_event: np.ndarray
    ) -> np.ndarray:
        """The spawned body's state: the parent's by name, its mass its own
        (``spawn.mass``, else the jump's ``drop_mass``)."""
        target = launcher_mission(self.case).build(spawn.phase)  # built once per mission
        named = dict(zip(self.state.names, x_event, strict=True))
        mass = event.spawn_mass(spawn)
        out = np.array([named.get(n, 0.0) for n in target.state.names], dtype=float)
        out[target.state.index("mass")] = float(mass or 0.0)
        return out


def rcs_gains(body: RigidBody6DoF, frequency: float, damping: float) -> tuple[float, float]:
    """RCS gains ``(kp [N m/rad], kd [N m s/rad])`` of a coasting configuration.

    The pitch axis under seed eqs. 31-32 without integral action is
    :math:`I_{yy}\\ddot\\theta = k_p\\theta_e - k_d\\dot\\theta`, so
    :math:`k_p = I_{yy}\\omega^2` and :math:`k_d = 2\\xi\\omega I_{yy}` place its poles at
    natural frequency :math:`\\omega` [rad/s] and damping :math:`\\xi` (the yaw axis is
    the same: the vehicle is axisymmetric). :math:`I_{yy}` [kg m^2] is the
    configuration's at its full mass (it does not change: nothing burns).
    """
    config = body.mass_properties
    assert config is not None
    inertia = float(config.numeric(config.full_mass).inertia_cm_B[1, 1])
    return inertia * frequency**2, 2.0 * damping * frequency * inertia


def _name(phase: str) -> str:
    """A C identifier from a phase name."""
    return "launcher_" + "".join(ch if ch.isalnum() else "_" for ch in phase)


@dataclass(frozen=True)
class LauncherMission:
    """A launcher case's phases (:class:`~spaceflight.simulate.phased.PhasedMission`).

    Each phase is built once per mission (:meth:`build` memoises it: the symbolic
    closed loop and its compiled Functions are the costly part of a run);
    :func:`launcher_mission` keeps one mission per case model.
    """

    case: LauncherCase
    _systems: dict[str, LauncherPhaseSystem] = field(
        default_factory=dict, compare=False, repr=False
    )

    @property
    def settings(self) -> IntegratorSettings:
        """The case's ``[simulation]`` integrator settings."""
        s = self.case.simulation
        return IntegratorSettings(s.integrator, rtol=s.rtol, atol=s.atol, step=s.step,
                                  max_step=s.max_step)  # fmt: skip

    def first_phase(self) -> str:
        """The first declared phase."""
        return self.case.phases[0].name

    def phase_names(self) -> tuple[str, ...]:
        """Every phase name, in declaration order."""
        return tuple(p.name for p in self.case.phases)

    def build(self, phase: str) -> LauncherPhaseSystem:
        """The phase built (no evaluation until the loop flies it), once per mission."""
        if phase not in self._systems:
            self._systems[phase] = LauncherPhaseSystem(self.case, self.case.phase(phase))
        return self._systems[phase]

    def event_key(self, phase: str, event: PhaseEventSpec) -> str:
        """``phases[i].events[j]`` of ``event`` in phase ``phase``."""
        i = next(i for i, p in enumerate(self.case.phases) if p.name == phase)
        j = next(j for j, e in enumerate(self.case.phases[i].events) if e is event)
        return f"phases[{i}].events[{j}]"


_MISSIONS: dict[int, LauncherMission] = {}


def launcher_mission(case: LauncherCase) -> LauncherMission:
    """The :class:`LauncherMission` of ``case``, one per case model (the case models are
    immutable): a case run again reuses its built and compiled phases."""
    mission = _MISSIONS.get(id(case))
    if mission is None or mission.case is not case:
        if len(_MISSIONS) > 16:
            _MISSIONS.clear()
        mission = _MISSIONS[id(case)] = LauncherMission(case)
    return mission


def initial_state(case: LauncherCase, system: LauncherPhaseSystem) -> np.ndarray:
    """On the pad at rest (Earth-relative), body axes those of the launch frame, full mass.

    Position: the geodetic pad on the case's Earth (:meth:`Spheroid.geodetic_to_ecef`;
    flat Earth: the origin at the pad's altitude). Attitude: :math:`A_{BE} = A_{PE}`
    (body x along the launch frame's up, z downrange along the azimuth).
    """
    launch, earth = case.launch, launcher_earth(case)
    if earth.shape == "flat":
        r_E = np.array([0.0, 0.0, launch.altitude])
    else:
        r_E = np.array(
            [float(v) for v in earth.spheroid.geodetic_to_ecef(
                launch.latitude, launch.longitude, launch.altitude)]
        )  # fmt: skip
    dcm_PE = np.asarray(ca.DM(earth.dcm_PE(launch.latitude, launch.longitude, launch.azimuth)))
    q = dcm_to_q(dcm_PE)
    assert system.body.mass_properties is not None
    values = {f"{a}_E": r_E[k] for k, a in enumerate("xyz")}
    values |= {f"q{k + 1}": q[k] for k in range(4)}
    values["mass"] = system.body.mass_properties.full_mass
    return np.array([values.get(n, 0.0) for n in system.state.names], dtype=float)
