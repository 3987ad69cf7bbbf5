"""Build the models and the closed-loop system of a point-mass case.

case (validated) -> :class:`PointMassSystem`: the physical model, guidance laws, the
parameter layout, and the CasADi Functions for the right-hand side, events and outputs.
The same :class:`PointMassSystem` serves a single run, batches and the targeting NLP.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from spaceflight.dynamics import point_mass_cartesian, point_mass_spherical
from spaceflight.dynamics.point_mass_model import PARAMETER_NAMES, PointMassModel
from spaceflight.environment import gravity as gravity_models
from spaceflight.environment import shapes
from spaceflight.guidance.laws import BankLaw, BankReversal, MachSchedule
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.engine import OdeSystem
from spaceflight.simulate.events import EventSpec
from spaceflight.vehicle import heating
from spaceflight.vehicle.hermes import hermes_aero_table

G0 = 9.80665  # standard gravity, [m/s^2] (CGPM 1901)


OUTPUT_NAMES: tuple[str, ...] = (
    "time_s",
    "altitude_m",
    "latitude_deg",
    "longitude_deg",
    "velocity_mps",
    "mach",
    "flight_path_angle_deg",
    "heading_deg",
    "angle_of_attack_deg",
    "bank_angle_deg",
    "lift_N",
    "drag_N",
    "dynamic_pressure_Pa",
    "heat_flux_W_m2",
    "load_factor_g",
    "mass_kg",
    "density_kg_m3",
    "specific_energy_J_kg",
    "lift_coefficient",
    "drag_coefficient",
    "radius_m",
)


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
    """Everything needed to simulate, batch or optimise one point-mass case."""

    case: PointMassCase
    model: PointMassModel
    schedule: MachSchedule
    bank: BankLaw
    reversal: BankReversal | None

    @property
    def formulation(self):
        """The equations-of-motion module (spherical or Cartesian)."""
        if self.case.simulation.formulation == "cartesian":
            return point_mass_cartesian
        return point_mass_spherical

    def _nominal(self) -> dict[str, float]:
        values = {n: 1.0 for n in PARAMETER_NAMES}
        values |= self.schedule.parameters() | self.bank.parameters()
        values["bank_sign"] = 1.0
        return values

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Names of the parameter vector ``p``: the model's dispersion factors
        (``PARAMETER_NAMES``), the guidance laws' tunable parameters and ``bank_sign``."""
        return tuple(self._nominal())

    def nominal_parameters(self) -> np.ndarray:
        """Parameter vector in :attr:`parameter_names` order, nominal values."""
        return np.array(list(self._nominal().values()))

    def _symbolic(self):
        t = ca.SX.sym("t")
        x = ca.SX.sym("x", self.formulation.LAYOUT.size)
        names = self.parameter_names
        p = ca.SX.sym("p", len(names))
        g = {n: p[i] for i, n in enumerate(names)}
        cond = self.formulation.conditions(self.model, t, x, p)
        alpha = self.schedule.command(cond, g)
        bank = self.bank.command(cond, g)
        xdot, forces = self.formulation.derivative(self.model, cond, alpha, bank, p)
        return t, x, p, g, cond, alpha, bank, xdot, forces

    @cached_property
    def functions(self) -> OdeSystem:
        """The closed-loop right-hand side, events and outputs as CasADi Functions."""
        t, x, p, g, cond, alpha, bank, xdot, forces = self._symbolic()
        rad = 180.0 / np.pi
        heat = self.model.heat_flux(cond["density"], cond["speed"])
        aero_force = ca.sqrt(forces["lift"] ** 2 + forces["drag"] ** 2) + forces["thrust"]
        lon = ca.atan2(ca.sin(cond["longitude"]), ca.cos(cond["longitude"]))
        outputs = ca.vertcat(
            t,
            cond["altitude"],
            cond["latitude"] * rad,
            lon * rad,
            cond["speed"],
            cond["mach"],
            cond["flight_path_angle"] * rad,
            ca.atan2(ca.sin(cond["heading"]), ca.cos(cond["heading"])) * rad,
            alpha * rad,
            bank * rad,
            forces["lift"],
            forces["drag"],
            cond["dynamic_pressure"],
            heat,
            aero_force / (cond["mass"] * G0),
            cond["mass"],
            cond["density"],
            cond["specific_energy"],
            forces["lift_coefficient"],
            forces["drag_coefficient"],
            cond["radius"],
        )
        specs, exprs = self._events(cond, g)
        args = [t, x, p]
        return OdeSystem(
            rhs=ca.Function("rhs", args, [xdot], ["t", "x", "p"], ["xdot"]),
            events=ca.Function("events", args, [ca.vertcat(*exprs)], ["t", "x", "p"], ["e"]),
            outputs=ca.Function("outputs", args, [outputs], ["t", "x", "p"], ["y"]),
            output_names=OUTPUT_NAMES,
            event_specs=tuple(specs),
        )

    def _events(self, cond, g) -> tuple[list[EventSpec], list]:
        ev = self.case.events
        specs: list[EventSpec] = []
        exprs: list = []
        if ev.target_altitude is not None:
            specs.append(EventSpec("target_reached", -1, "stop"))
            exprs.append(cond["altitude"] - ev.target_altitude)
        if ev.target_mach is not None:
            specs.append(EventSpec("target_mach_reached", -1, "record"))
            exprs.append(cond["mach"] - ev.target_mach)
        specs.append(EventSpec("impact", -1, "stop"))
        exprs.append(cond["altitude"] - ev.impact_altitude)
        interface = getattr(self.case.initial, "interface_altitude", None)
        if ev.skip_out and interface is not None:
            action = "stop" if ev.stop_at_skip_out else "record"
            specs.append(EventSpec("skip_out", +1, action, arm_margin=1000.0))
            exprs.append(cond["altitude"] - interface)
        if self.reversal is not None:
            specs.append(
                EventSpec(
                    "bank_reversal", -1, "flip", flip_index=self.parameter_names.index("bank_sign")
                )
            )
            exprs.append(self.reversal.event(cond, g))
        if self.case.simulation.formulation == "spherical":
            specs.append(
                EventSpec(
                    "singular_state",
                    -1,
                    "failure",
                    message="the spherical state is singular (over a pole or in vertical flight: "
                    "heading undefined); use simulation.formulation = 'cartesian'",
                )
            )
            exprs.append(point_mass_spherical.singularity_margin(cond))
            specs.append(
                EventSpec(
                    "zero_speed",
                    -1,
                    "failure",
                    message="the Earth-relative speed is zero: the spherical state's flight-path "
                    "angle and heading are undefined; use simulation.formulation = 'cartesian'",
                )
            )
            exprs.append(cond["speed"] - 1e-3)
        if self.case.vehicle.aero_out_of_range == "error":
            aero = self.model.aero
            alpha = self.schedule.command(cond, g)
            for name, e in zip(
                aero.limit_names(), aero.limit_expressions(cond["mach"], alpha), strict=True
            ):
                specs.append(
                    EventSpec(
                        "aero_table_limit",
                        -1,
                        "failure",
                        message="aerodynamic table extrapolation beyond its declared limit "
                        f"({name})",
                    )
                )
                exprs.append(e)
        return specs, exprs


def build_system(case: PointMassCase) -> PointMassSystem:
    """Case -> models and guidance laws (no evaluation happens here)."""
    gd = case.guidance
    aoa = gd.angle_of_attack
    schedule = MachSchedule(tuple(aoa.mach), tuple(aoa.angle_of_attack), aoa.offset, aoa.scale)
    b = gd.bank
    end_value = b.start_value if b.end_value is None else b.end_value
    start, end = b.bounds()
    if end_value == b.start_value and (end is None or start == end):
        start, end = 0.0, 1.0
    bank = BankLaw(b.start_value, end_value, b.variable, start, end)
    reversal = None
    if b.reversal_deadband is not None:
        reversal = BankReversal(
            b.reversal_deadband,
            b.reversal_heading,
            b.reversal_target_latitude,
            b.reversal_target_longitude,
        )
    return PointMassSystem(case, build_model(case), schedule, bank, reversal)
