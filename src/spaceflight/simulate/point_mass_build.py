"""Build the closed-loop system of one phase of a point-mass case.

case (validated) + phase -> :class:`PointMassSystem`: the physical model
(:mod:`~spaceflight.simulate.point_mass_models`), the guidance laws, the phase's events,
the parameter layout, and the CasADi Functions for the right-hand side, events and
outputs. The same :class:`PointMassSystem` serves a single run, batches and the
targeting NLP.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.dynamics import point_mass_spherical
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.dynamics.point_mass import OUTPUT_NAMES as POINT_MASS_OUTPUTS
from spaceflight.dynamics.point_mass import PointMassDynamics
from spaceflight.dynamics.point_mass_model import PointMassModel
from spaceflight.guidance.base import Law
from spaceflight.guidance.laws import BankLaw, BankReversal, MachSchedule
from spaceflight.mission.phases import PhaseEventSpec, SpawnSpec
from spaceflight.mission.point_mass import GuidanceSpec, PhaseSpec, PointMassCase
from spaceflight.mission.quantity import FieldError
from spaceflight.mission.vehicle_spec import VehicleSpec
from spaceflight.simulate.closed_loop import ClosedLoop, close_loop
from spaceflight.simulate.engine import OdeSystem
from spaceflight.simulate.events import EventSpec
from spaceflight.simulate.point_mass_models import build_model

#: Phase constants, set when a phase begins: its start time [s] and mass [kg].
PHASE_CONSTANTS = Layout([Variable("phase.start_time", "s"), Variable("phase.start_mass", "kg")])

#: event actions of the case file -> engine actions
_ACTIONS = {"stop": "stop", "record": "record", "fail": "failure", "goto": "goto"}

#: The trajectory columns of a point-mass run (DESIGN.md contract plus extras).
OUTPUT_NAMES = POINT_MASS_OUTPUTS

#: monitored path constraint (``[constraints]`` key) -> trajectory column
CONSTRAINT_COLUMNS = {
    "heat_flux": "heat_flux_W_m2",
    "dynamic_pressure": "dynamic_pressure_Pa",
    "load_factor": "load_factor_g",
}


@dataclass(frozen=True)
class PointMassSystem:
    """Everything needed to simulate, batch or optimise one point-mass case (one phase).

    Attributes
    ----------
    case : PointMassCase
    model : PointMassModel
    laws : tuple of Law
        Angle-of-attack law, bank law (with its reversals), throttle.
    phase : PhaseSpec
        The phase built (the case's one implicit phase by default).
    """

    case: PointMassCase
    model: PointMassModel
    laws: tuple[Law, ...]
    phase: PhaseSpec = PhaseSpec(name="flight")

    @property
    def vehicle(self) -> VehicleSpec:
        """The vehicle of the phase."""
        return self.case.vehicle_of(self.phase)

    @property
    def dynamics(self) -> PointMassDynamics:
        """The controlled equations of motion in the case's formulation (steered by the
        body axis when the phase's guidance has a steering programme)."""
        steering = self.case.guidance_of(self.phase).steering
        if steering is None:
            return PointMassDynamics(self.model, self.case.simulation.formulation)
        return PointMassDynamics(
            self.model, self.case.simulation.formulation, steering="attitude", pad=steering.pad
        )

    @property
    def formulation(self):
        """The equations-of-motion module (spherical or Cartesian)."""
        return self.dynamics.equations

    def _law(self, kind: type) -> Any:
        return next((law for law in self.laws if isinstance(law, kind)), None)

    @property
    def schedule(self) -> MachSchedule | None:
        """The angle-of-attack schedule, if the case has one."""
        return self._law(MachSchedule)

    @property
    def bank(self) -> BankLaw | None:
        """The bank law, if the case has one."""
        return self._law(BankLaw)

    @property
    def reversal(self) -> BankReversal | None:
        """The bank law's reversal logic, if any."""
        return None if self.bank is None else self.bank.reversal

    @cached_property
    def closed_loop(self) -> ClosedLoop:
        """Dynamics, laws and the phase's events composed for the engine."""
        return close_loop(
            self.dynamics, self.laws, self._events, name="point_mass", constants=PHASE_CONSTANTS
        )

    @property
    def functions(self) -> OdeSystem:
        """The closed-loop right-hand side, events and outputs as CasADi Functions."""
        return self.closed_loop.system

    @property
    def parameters(self) -> Layout:
        """The continuous parameters: model factors, then the laws' key paths."""
        return self.closed_loop.parameters

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Names of the engine's parameter vector: :attr:`parameters`, then the modes."""
        return self.closed_loop.vector_layout.names

    def nominal_parameters(self, values: dict[str, float] | None = None) -> np.ndarray:
        """Parameter vector in :attr:`parameter_names` order, nominal values, with
        ``values`` (key path -> SI) substituted. The phase constants default to a start
        at t = 0 with the vehicle's declared mass."""
        start = {"phase.start_mass": self.vehicle.mass} | dict(values or {})
        return self.closed_loop.nominal_vector(start)

    # ------------------------------------------------ the phase loop's PhaseSystem
    @property
    def phase_name(self) -> str:
        """The phase's name."""
        return self.phase.name

    @property
    def state(self) -> Layout:
        """The state layout of the case's formulation."""
        return self.dynamics.state

    @property
    def declared_events(self) -> tuple[PhaseEventSpec, ...]:
        """The phase's case-file events."""
        return tuple(self.phase.events)

    @property
    def refine(self) -> tuple[str, ...]:
        """The monitored path constraints' columns (peaks located between steps)."""
        limits = self.case.constraints_of(self.phase)
        return tuple(c for k, c in CONSTRAINT_COLUMNS.items() if getattr(limits, k) is not None)

    @property
    def output_step(self) -> float:
        """``simulation.output_step``, [s]."""
        return self.case.simulation.output_step

    @property
    def integrator(self) -> None:
        """None: the mission's integrator settings in every phase."""
        return None

    def start(
        self, x0: np.ndarray, t0: float, values: dict[str, float]
    ) -> tuple[np.ndarray, float]:
        """``P`` for a phase begun at ``(t0, x0)`` (ignition time, phase start time and
        mass set), and its end-time limit: ``events.max_time``, or ``max_duration`` after
        ``t0`` when sooner, [s]."""
        named = self.state.split(np.asarray(x0, dtype=float))
        start = self.start_values(t0, {n: float(v) for n, v in named.items()})
        t_max = self.case.events.max_time
        if self.phase.max_duration is not None:
            t_max = min(t_max, t0 + self.phase.max_duration)
        return self.nominal_parameters(start | values), t_max

    @staticmethod
    def start_values(t0: Any, x0: Mapping[str, Any]) -> dict[str, Any]:
        """The components of ``P`` a phase sets when it begins at ``(t0, x0)``: the
        engine's ignition time and the phase's start time [s], its start mass [kg].
        Numbers or CasADi expressions alike (the optimal-control layer binds them)."""
        return {"ignition_time": t0, "phase.start_time": t0, "phase.start_mass": x0["mass"]}

    def entry_warnings(self, x0: np.ndarray, t0: float, first: bool) -> list[str]:
        """A case error when the phase's engine has nothing to burn; a warning when a
        phase vehicle's declared mass differs from the mass it begins with."""
        mass = float(x0[self.state.index("mass")])
        i = next(i for i, p in enumerate(self.case.phase_specs()) if p.name == self.phase.name)
        vehicle = self.vehicle
        if vehicle.propulsion is not None and not mass - vehicle.propellant_mass > 0.0:
            raise FieldError(
                f"phases[{i}].vehicle.propellant_mass",
                f"phase {self.phase.name!r} begins at t = {t0:.3f} s with {mass:g} kg, not "
                f"more than its {vehicle.propellant_mass:g} kg of propellant",
                vehicle.propellant_mass,
            )
        declared = self.phase.vehicle is not None
        if declared and abs(mass - vehicle.mass) > 1e-6 * vehicle.mass + 1e-6:
            return [
                f"phases[{i}].vehicle.mass: phase {self.phase.name!r} declares "
                f"{vehicle.mass:g} kg but begins at t = {t0:.3f} s with {mass:g} kg; it is "
                f"flown with {mass:g} kg"
            ]
        return []

    def spawn_state(
        self, event: PhaseEventSpec, spawn: SpawnSpec, x_event: np.ndarray
    ) -> np.ndarray:
        """The event's state with the spawned body's mass: ``spawn.mass``, else the
        jump's ``drop_mass``."""
        child = np.array(x_event, dtype=float, copy=True)
        mass = event.spawn_mass(spawn)
        if mass is not None:
            child[self.state.index("mass")] = mass
        return child

    # ------------------------------------------------ events
    def _phase_event(self, ev: PhaseEventSpec, c: dict[str, Any]) -> tuple[EventSpec, Any]:
        """Engine event of a case-file phase event (threshold crossing of one signal)."""
        signal, threshold = ev.trigger()
        if signal == "burnout":
            expr = self._burnout_margin(c)
        elif signal == "apogee":
            expr = c["flight_path_angle"]
        elif signal == "phase_time":
            expr = c["time"] - c["phase.start_time"] - threshold
        else:
            expr = c[signal] - threshold
        direction = ev.crossing()
        if direction > 0:  # a rising crossing of e is a falling one of -e: the engine's
            # "already met at the start" check of failure events reads falling functions
            expr, direction = -expr, -1
        spec = EventSpec(
            ev.name, direction, _ACTIONS[ev.action], message=ev.message, target=ev.target
        )
        return spec, expr

    def _burnout_margin(self, c: dict[str, Any]) -> Any:
        """Positive while the engine burns: propellant left [kg], and, for an engine with
        a burn time, that time left [s] (the smaller of the two, each normalised)."""
        left = (c["mass"] - (c["phase.start_mass"] - self.vehicle.propellant_mass)) / max(
            self.vehicle.propellant_mass, 1.0
        )
        engine = self.model.propulsion
        end = (
            None if engine is None else engine.burnout_expression(c["time"] - c["phase.start_time"])
        )
        return left if end is None else ca.fmin(left, end / max(engine.end_time, 1.0))

    def _events(self, c: dict[str, Any]) -> list[tuple[EventSpec, Any]]:
        ev = self.case.events
        out: list[tuple[EventSpec, Any]] = [self._phase_event(e, c) for e in self.phase.events]
        if ev.target_altitude is not None:
            out.append(
                (EventSpec("target_reached", -1, "stop"), c["altitude"] - ev.target_altitude)
            )
        if ev.target_mach is not None:
            out.append((EventSpec("target_mach_reached", -1, "record"), c["mach"] - ev.target_mach))
        out.append((EventSpec("impact", -1, "stop"), c["altitude"] - ev.impact_altitude))
        if self.model.propulsion is not None:
            # burning past the declared propellant is a failure, just after any burnout
            # event the phase declares (a margin of 1e-6 of the propellant plus 0.1 g)
            prop = self.vehicle.propellant_mass
            left = c["mass"] - (c["phase.start_mass"] - prop) + (1e-6 * prop + 1e-4)
            message = (
                f"phase {self.phase.name!r} has used its propellant_mass ({prop:g} kg) while "
                "its engine still burns; end the burn with a burnout event (burnout = true) "
                "or give the propellant on board"
            )
            out.append((EventSpec("propellant_exhausted", -1, "failure", message=message), left))
        interface = getattr(self.case.initial, "interface_altitude", None)
        if ev.skip_out and interface is not None:
            action = "stop" if ev.stop_at_skip_out else "record"
            out.append(
                (EventSpec("skip_out", +1, action, arm_margin=1000.0), c["altitude"] - interface)
            )
        if self.case.simulation.formulation == "spherical":
            out.append(
                (
                    EventSpec(
                        "singular_state",
                        -1,
                        "failure",
                        message="the spherical state is singular (over a pole or in vertical "
                        "flight: heading undefined); use simulation.formulation = 'cartesian'",
                    ),
                    point_mass_spherical.singularity_margin(c),
                )
            )
            out.append(
                (
                    EventSpec(
                        "zero_speed",
                        -1,
                        "failure",
                        message="the Earth-relative speed is zero: the spherical state's "
                        "flight-path angle and heading are undefined; use "
                        "simulation.formulation = 'cartesian'",
                    ),
                    c["speed"] - 1e-3,
                )
            )
        aero = self.model.aero
        if self.vehicle.aero_out_of_range == "error":
            for name, e in zip(
                aero.limit_names(),
                aero.limit_expressions(c["mach"], _angle_of_attack(c)),
                strict=True,
            ):
                spec = EventSpec(
                    "aero_table_limit",
                    -1,
                    "failure",
                    message=f"aerodynamic table extrapolation beyond its declared limit ({name})",
                )
                out.append((spec, e))
        return out


def _angle_of_attack(c: dict[str, Any]) -> Any:
    """The angle of attack [rad]: the control, or the one attitude steering derives."""
    if "angle_of_attack" in c:
        return c["angle_of_attack"]
    return c["angle_of_attack_deg"] * (math.pi / 180.0)


def build_laws(guidance: GuidanceSpec, vehicle: VehicleSpec) -> tuple[Law, ...]:
    """The laws of a phase, as its case sections declare them (each section's ``law()``):
    the angle-of-attack and bank laws, and the throttle of its engine."""
    laws: list[Law] = (
        [guidance.steering.law()]
        if guidance.steering is not None
        else [guidance.angle_of_attack.law(), guidance.bank.law()]
    )
    if vehicle.propulsion is not None:
        laws.append(vehicle.propulsion.law())
    return tuple(laws)


def build_system(case: PointMassCase, phase: PhaseSpec | None = None) -> PointMassSystem:
    """Case (and one of its phases; the first by default) -> models and laws.

    No evaluation happens here.
    """
    phase = phase or case.phase_specs()[0]
    vehicle = case.vehicle_of(phase)
    laws = build_laws(case.guidance_of(phase), vehicle)
    return PointMassSystem(case, build_model(case, vehicle), laws, phase)
