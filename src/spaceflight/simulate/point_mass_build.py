"""Build the models and the closed-loop system of a point-mass case.

case (validated) -> :class:`PointMassSystem`: the physical model, guidance laws, the
parameter layout, and the CasADi Functions for the right-hand side, events and outputs.
The same :class:`PointMassSystem` serves a single run, batches and the targeting NLP.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from spaceflight.dynamics import point_mass_spherical
from spaceflight.dynamics.layout import Layout
from spaceflight.dynamics.point_mass import OUTPUT_NAMES as POINT_MASS_OUTPUTS
from spaceflight.dynamics.point_mass import PointMassDynamics
from spaceflight.dynamics.point_mass_model import PointMassModel
from spaceflight.environment import gravity as gravity_models
from spaceflight.environment import shapes
from spaceflight.guidance.base import Law
from spaceflight.guidance.laws import BankLaw, BankReversal, MachSchedule
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.closed_loop import ClosedLoop, close_loop
from spaceflight.simulate.engine import OdeSystem
from spaceflight.simulate.events import EventSpec
from spaceflight.vehicle import heating
from spaceflight.vehicle.hermes import hermes_aero_table

#: The trajectory columns of a point-mass run (DESIGN.md contract plus extras).
OUTPUT_NAMES = POINT_MASS_OUTPUTS


def _environment(case: PointMassCase) -> tuple[shapes.Spheroid, gravity_models.GravityField]:
    env = case.environment
    if env.body == "reentry-study":
        shape, field = shapes.EARTH_REENTRY_TABLE1, gravity_models.EARTH_REENTRY_TABLE1
    elif env.body == "wgs84":
        shape, field = shapes.WGS84, gravity_models.EARTH_WGS84_J2
    else:
        shape = shapes.sphere(shapes.WGS84.equatorial_radius)
        field = gravity_models.EARTH_WGS84_J2
    if env.gravity == "point-mass":
        field = gravity_models.GravityField(field.mu, field.equatorial_radius)
    elif env.gravity == "j2":
        field = gravity_models.GravityField(field.mu, field.equatorial_radius, field.j2)
    elif env.gravity == "j2-j4":
        # EGM96/WGS-84 unnormalised J3, J4 (NIMA TR8350.2, 3rd ed., 2000, Table 5.3)
        field = gravity_models.GravityField(
            field.mu, field.equatorial_radius, field.j2, -2.5327e-6, -1.6196e-6
        )
    return shape, field


def _atmosphere(case: PointMassCase):
    name = case.environment.atmosphere
    if name == "us76":
        from spaceflight.environment.us76 import US76

        return US76()
    if name == "isa":
        from spaceflight.environment.isa import ISA

        return ISA()
    from spaceflight.environment.exponential import ExponentialAtmosphere

    return ExponentialAtmosphere()


def _heat_flux(case: PointMassCase):
    spec = case.vehicle.heating
    if spec.law == "power":
        return lambda rho, v: heating.power_law_heat_flux(
            rho, v, spec.coefficient, spec.density_exponent, spec.velocity_exponent
        )
    if spec.nose_radius is None:
        raise ValueError("vehicle.heating.nose_radius is required for law = 'sutton-graves'")
    return lambda rho, v: heating.sutton_graves_heat_flux(rho, v, spec.nose_radius)


def build_model(case: PointMassCase) -> PointMassModel:
    """The physical model of a point-mass case."""
    shape, field = _environment(case)
    v = case.vehicle
    return PointMassModel(
        gravity=field,
        shape=shape,
        rotation_rate=case.environment.rotation_rate,
        atmosphere=_atmosphere(case),
        aero=hermes_aero_table(
            interpolation=v.aero_interpolation, out_of_range=v.aero_out_of_range
        ),
        reference_area=v.reference_area,
        heat_flux=_heat_flux(case),
    )


@dataclass(frozen=True)
class PointMassSystem:
    """Everything needed to simulate, batch or optimise one point-mass case (one phase).

    Attributes
    ----------
    case : PointMassCase
    model : PointMassModel
    laws : tuple of Law
        Angle-of-attack schedule, bank law (with its reversals), constant commands.
    """

    case: PointMassCase
    model: PointMassModel
    laws: tuple[Law, ...]

    @property
    def dynamics(self) -> PointMassDynamics:
        """The controlled equations of motion in the case's formulation."""
        return PointMassDynamics(self.model, self.case.simulation.formulation)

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
        return close_loop(self.dynamics, self.laws, self._events, name="point_mass")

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
        ``values`` (key path -> SI) substituted."""
        return self.closed_loop.nominal_vector(values)

    def _events(self, c: dict[str, Any]) -> list[tuple[EventSpec, Any]]:
        ev = self.case.events
        out: list[tuple[EventSpec, Any]] = []
        if ev.target_altitude is not None:
            out.append(
                (EventSpec("target_reached", -1, "stop"), c["altitude"] - ev.target_altitude)
            )
        if ev.target_mach is not None:
            out.append((EventSpec("target_mach_reached", -1, "record"), c["mach"] - ev.target_mach))
        out.append((EventSpec("impact", -1, "stop"), c["altitude"] - ev.impact_altitude))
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
        if getattr(aero, "out_of_range", "clamp") == "error" or (
            self.case.vehicle.aero_out_of_range == "error"
        ):
            for name, e in zip(
                aero.limit_names(),
                aero.limit_expressions(c["mach"], c["angle_of_attack"]),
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


def build_laws(case: PointMassCase) -> tuple[Law, ...]:
    """The guidance laws a point-mass case declares (its ``[guidance]`` section)."""
    gd = case.guidance
    aoa = gd.angle_of_attack
    schedule = MachSchedule(tuple(aoa.mach), tuple(aoa.angle_of_attack), aoa.offset, aoa.scale)
    b = gd.bank
    end_value = b.start_value if b.end_value is None else b.end_value
    start, end = b.bounds()
    if end_value == b.start_value and (end is None or start == end):
        start, end = 0.0, 1.0
    reversal = None
    if b.reversal_deadband is not None:
        reversal = BankReversal(
            b.reversal_deadband,
            b.reversal_heading,
            b.reversal_target_latitude,
            b.reversal_target_longitude,
        )
    bank = BankLaw(b.start_value, end_value, b.variable, start, end, reversal)
    return (schedule, bank)


def build_system(case: PointMassCase) -> PointMassSystem:
    """Case -> models and guidance laws (no evaluation happens here)."""
    return PointMassSystem(case, build_model(case), build_laws(case))
