"""Case-file schema of a multistage vehicle's mass properties, per flight configuration.

``[vehicle.mass_properties]`` (the lead hooks it into the vehicle section) describes the
body (``length``, ``diameter``), the stages bottom first (each with its structure,
propellant, burn time and, optionally, the configuration's declared total mass and centre
of mass, as in seed 004 Table 1) and the payload. :meth:`MassSpec.configurations` builds
the flight configurations of :mod:`spaceflight.vehicle.variable_mass`, whose centre of
mass and inertia tensor follow the propellant burnt.

Stations are body x coordinates from the nose tip, forward positive: a point of the body
has :math:`-L \\le x \\le 0` and :math:`\\sqrt{y^2 + z^2} \\le D/2`.

Bad input names its key: a declared ``total_mass`` that is not structure + propellant +
jettisoned parts + everything above (``stages[k].total_mass``), a burn time that is not
positive (``stages[k].burn_time``), a part or a declared centre of mass outside the body
(``...position``, ``stages[k].center_of_mass``), structure parts that do not add up to
``structural_mass``, a motor (``stages[k].motor``) whose burn time times mass flow
:math:`\\dot m = T_{vac}/(g_0 I_{sp,vac})` is not the stage's propellant mass.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from spaceflight.mission.quantity import (
    Area,
    CaseModel,
    FieldError,
    Force,
    Length,
    LengthList,
    Mass,
    Time,
    Unit,
)
from spaceflight.vehicle.mass_properties import (
    Component,
    hollow_cylinder,
    point_mass,
    solid_cylinder,
)
from spaceflight.vehicle.propulsion import STANDARD_GRAVITY
from spaceflight.vehicle.thrust_curve import ThrustCurve
from spaceflight.vehicle.variable_mass import (
    Configuration,
    DrainingTank,
    Propellant,
    RadialGrain,
    Stage,
    stack,
)

__all__ = ["ComponentSpec", "MassSpec", "MotorSpec", "PropellantSpec", "StageSpec"]

Position = Annotated[LengthList, Field(min_length=3, max_length=3)]
Positive = Annotated[Mass, Field(gt=0.0)]
PositiveLength = Annotated[Length, Field(gt=0.0)]
_X = (1.0, 0.0, 0.0)


class ComponentSpec(CaseModel):
    """A part that does not burn: structure, payload, fairing, an interstage.

    ``shape``: ``point`` (a particle), ``solid_cylinder`` or ``hollow_cylinder`` along
    body x (``radius``, ``inner_radius``, ``length``), or ``tensor`` (``inertia`` =
    ``[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`` about the part's centre of mass, body axes).
    ``position``: the part's centre of mass in body axes [m].
    """

    name: str = "part"
    mass: Positive
    position: Position
    shape: Literal["point", "solid_cylinder", "hollow_cylinder", "tensor"] = "point"
    radius: PositiveLength | None = None
    inner_radius: Annotated[Length, Field(ge=0.0)] = 0.0
    length: PositiveLength | None = None
    inertia: Annotated[list[float], Unit("kg*m**2"), Field(min_length=6, max_length=6)] | None = (
        None
    )

    @model_validator(mode="after")
    def _geometry(self) -> ComponentSpec:
        if self.shape in ("solid_cylinder", "hollow_cylinder"):
            for key in ("radius", "length"):
                if getattr(self, key) is None:
                    raise FieldError(key, f"required for shape = {self.shape!r}")
            if self.shape == "hollow_cylinder" and not self.inner_radius < self.radius:
                raise FieldError("inner_radius", f"must be below radius ({self.radius} m)")
        if (self.shape == "tensor") != (self.inertia is not None):
            raise FieldError("inertia", "give inertia exactly when shape = 'tensor'")
        return self

    def extent(self) -> tuple[float, float, float] | None:
        """Axial span and outer radius of a cylindrical part, ``(x_aft, x_fore, radius)``
        [m] (None for a point or a tensor part: its position is checked alone)."""
        if self.radius is None or self.length is None:
            return None
        x = self.position[0]
        return x - 0.5 * self.length, x + 0.5 * self.length, self.radius

    def component(self) -> Component:
        """The :class:`~spaceflight.vehicle.mass_properties.Component` of this part."""
        r = tuple(self.position)
        if self.shape == "solid_cylinder":
            return solid_cylinder(self.name, self.mass, self.radius, self.length, _X, r)
        if self.shape == "hollow_cylinder":
            return hollow_cylinder(
                self.name, self.mass, self.radius, self.inner_radius, self.length, _X, r
            )
        if self.shape == "tensor":
            xx, yy, zz, xy, xz, yz = self.inertia  # type: ignore[misc]
            tensor = ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))
            return Component(self.name, self.mass, r, tensor)  # type: ignore[arg-type]
        return point_mass(self.name, self.mass, r)


class PropellantSpec(CaseModel):
    """A stage's propellant: a radially burning solid grain or a draining liquid tank.

    ``radial_grain``: ``outer_radius``, bore ``inner_radius`` when full, ``length``,
    ``position`` = the grain's centre. ``draining_tank``: ``outer_radius`` (the tank's),
    ``length`` of the full column, ``position`` = the centre of its aft end.
    """

    kind: Literal["radial_grain", "draining_tank"] = "radial_grain"
    mass: Positive
    outer_radius: PositiveLength
    inner_radius: Annotated[Length, Field(ge=0.0)] = 0.0
    length: PositiveLength
    position: Position

    @model_validator(mode="after")
    def _bore(self) -> PropellantSpec:
        if self.kind == "radial_grain" and not self.inner_radius < self.outer_radius:
            raise FieldError("inner_radius", f"must be below outer_radius ({self.outer_radius} m)")
        return self

    def extent(self) -> tuple[float, float, float]:
        """Axial span and outer radius, ``(x_aft, x_fore, radius)`` [m]: a grain centred
        on ``position``, a tank's full column forward of its aft end."""
        x = self.position[0]
        if self.kind == "draining_tank":
            return x, x + self.length, self.outer_radius
        return x - 0.5 * self.length, x + 0.5 * self.length, self.outer_radius

    def element(self, name: str) -> Propellant:
        """The :mod:`~spaceflight.vehicle.variable_mass` propellant element."""
        r = tuple(self.position)
        if self.kind == "draining_tank":
            return DrainingTank(name, self.mass, self.outer_radius, self.length, r)  # type: ignore[arg-type]
        return RadialGrain(name, self.mass, self.outer_radius, self.inner_radius, self.length, r)  # type: ignore[arg-type]


class MotorSpec(CaseModel):
    """A stage's solid motor at constant vacuum thrust and specific impulse (Table 1).

    Thrust and mass flow follow :class:`~spaceflight.vehicle.thrust_curve.ThrustCurve`
    (Sutton & Biblarz 2017, sec. 2.3): :math:`\\dot m = T_{vac}/(g_0 I_{sp,vac})`,
    :math:`T = T_{vac} - p_a A_e` (the nozzle-exit pressure correction). The stage's
    ``burn_time`` is the motor's; :math:`\\dot m\\,t_b` must equal the propellant mass
    to ``burn_tolerance`` (relative).
    """

    vacuum_thrust: Annotated[Force, Field(gt=0.0)]
    specific_impulse: Annotated[Time, Field(gt=0.0)]
    nozzle_exit_area: Annotated[Area, Field(ge=0.0)] = 0.0
    burn_tolerance: Annotated[float, Field(gt=0.0, lt=1.0)] = 1e-3

    @property
    def mass_flow(self) -> float:
        """:math:`T_{vac}/(g_0 I_{sp,vac})` [kg/s]."""
        return self.vacuum_thrust / (STANDARD_GRAVITY * self.specific_impulse)

    def thrust_curve(self, burn_time: float, name: str = "motor") -> ThrustCurve:
        """The :class:`~spaceflight.vehicle.thrust_curve.ThrustCurve`, burning ``burn_time`` [s]."""
        return ThrustCurve(
            self.vacuum_thrust, self.specific_impulse, self.nozzle_exit_area,
            burn_time=burn_time, name=name,
        )  # fmt: skip


class StageSpec(CaseModel):
    """One stage and the flight configuration it propels (a column of seed Table 1).

    ``structural_mass`` leaves at separation with ``jettisoned`` (e.g. the fairing);
    ``structure`` gives its parts (default: a thin-walled cylinder of ``structural_mass``
    around the propellant). ``total_mass`` and ``center_of_mass`` are the configuration's
    declared values at ignition, checked against the parts (centre of mass to
    ``center_of_mass_tolerance``).
    """

    name: str = "stage"
    burn_time: Annotated[Time, Field(gt=0.0)]
    structural_mass: Positive
    propellant: PropellantSpec
    structure: list[ComponentSpec] = []
    jettisoned: list[ComponentSpec] = []
    total_mass: Positive | None = None
    center_of_mass: Position | None = None
    center_of_mass_tolerance: Annotated[Length, Field(gt=0.0)] = 0.05
    motor: MotorSpec | None = None

    @model_validator(mode="after")
    def _burn(self) -> StageSpec:
        motor = self.motor
        if motor is None:
            return self
        burnt = motor.mass_flow * self.burn_time
        loaded = self.propellant.mass
        if abs(burnt - loaded) > motor.burn_tolerance * loaded:
            agreeing = loaded / self.burn_time * STANDARD_GRAVITY * motor.specific_impulse
            raise FieldError(
                "motor.vacuum_thrust",
                f"burn_time {self.burn_time:g} s x mass flow {motor.mass_flow:.6g} kg/s "
                f"(vacuum_thrust / (g0 specific_impulse)) = {burnt:.6g} kg, but the "
                f"propellant mass is {loaded:g} kg (allowed within burn_tolerance "
                f"{motor.burn_tolerance:g}); vacuum_thrust = {agreeing:.6g} N would agree",
                motor.vacuum_thrust,
            )
        return self

    @model_validator(mode="after")
    def _structure(self) -> StageSpec:
        if self.structure:
            total = sum(c.mass for c in self.structure)
            if not math.isclose(total, self.structural_mass, rel_tol=1e-9):
                raise FieldError(
                    "structure",
                    f"the parts add up to {total:g} kg; structural_mass is "
                    f"{self.structural_mass:g} kg",
                )
        return self

    def stage(self) -> Stage:
        """The :class:`~spaceflight.vehicle.variable_mass.Stage`."""
        p = self.propellant
        parts = [c.component() for c in self.structure] or [
            hollow_cylinder(
                f"{self.name} structure",
                self.structural_mass,
                p.outer_radius,
                0.98 * p.outer_radius,
                p.length,
                _X,
                tuple(p.position),
            )  # fmt: skip
        ]
        jettisoned = tuple(c.component() for c in self.jettisoned)
        return Stage(self.name, tuple(parts), p.element(f"{self.name} propellant"), jettisoned)


class MassSpec(CaseModel):
    """Mass properties of a multistage vehicle: body size, stages (bottom first), payload."""

    length: PositiveLength
    diameter: PositiveLength
    stages: Annotated[list[StageSpec], Field(min_length=1)]
    payload: Annotated[list[ComponentSpec], Field(min_length=1)]

    def _inside(self, position: list[float]) -> bool:
        x, y, z = position
        return -self.length <= x <= 0.0 and math.hypot(y, z) <= 0.5 * self.diameter

    def _check_inside(self, key: str, position: list[float] | None) -> None:
        if position is not None and not self._inside(position):
            raise FieldError(
                key,
                f"lies outside the body: x must be in [-{self.length:g}, 0] m from the tip "
                f"and the distance from the axis at most {0.5 * self.diameter:g} m",
                position,
            )

    def _check_extent(
        self, key: str, position: list[float], extent: tuple[float, float, float] | None
    ) -> None:
        """A cylindrical part lies inside the body: its span within [-L, 0] and its
        outer radius, offset by its distance from the axis, within D/2."""
        if extent is None:
            return
        aft, fore, radius = extent
        off_axis = math.hypot(position[1], position[2])
        if aft < -self.length or fore > 0.0:
            raise FieldError(
                f"{key}.length",
                f"the part spans x = {aft:g} .. {fore:g} m: outside the body, whose x runs "
                f"from -{self.length:g} m to 0 m at the tip",
            )
        if off_axis + radius > 0.5 * self.diameter * (1.0 + 1e-12):
            name = "outer_radius" if key.endswith("propellant") else "radius"
            raise FieldError(
                f"{key}.{name}",
                f"radius {radius:g} m at {off_axis:g} m from the axis does not fit in the "
                f"body's radius {0.5 * self.diameter:g} m",
                radius,
            )

    @model_validator(mode="after")
    def _consistent(self) -> MassSpec:
        for k, stage in enumerate(self.stages):
            key = f"stages[{k}]"
            self._check_inside(f"{key}.propellant.position", stage.propellant.position)
            self._check_extent(
                f"{key}.propellant", stage.propellant.position, stage.propellant.extent()
            )
            self._check_inside(f"{key}.center_of_mass", stage.center_of_mass)
            for group in ("structure", "jettisoned"):
                for j, part in enumerate(getattr(stage, group)):
                    self._check_inside(f"{key}.{group}[{j}].position", part.position)
                    self._check_extent(f"{key}.{group}[{j}]", part.position, part.extent())
        for j, part in enumerate(self.payload):
            self._check_inside(f"payload[{j}].position", part.position)
            self._check_extent(f"payload[{j}]", part.position, part.extent())
        configurations = self.configurations()
        for k, (stage, config) in enumerate(zip(self.stages, configurations, strict=True)):
            self._check_declared(k, stage, config)
        return self

    def _check_declared(self, k: int, stage: StageSpec, config: Configuration) -> None:
        above = config.full_mass - stage.structural_mass - stage.propellant.mass
        above -= sum(c.mass for c in stage.jettisoned)
        if stage.total_mass is not None and not math.isclose(
            stage.total_mass, config.full_mass, rel_tol=1e-9
        ):
            raise FieldError(
                f"stages[{k}].total_mass",
                f"must equal structure {stage.structural_mass:g} kg + propellant "
                f"{stage.propellant.mass:g} kg + jettisoned "
                f"{sum(c.mass for c in stage.jettisoned):g} kg + upper stages and payload "
                f"{above:g} kg = {config.full_mass:g} kg",
            )
        if stage.center_of_mass is not None:
            computed = config.numeric(config.full_mass).r_cm_B
            miss = math.dist(stage.center_of_mass, computed)
            if miss > stage.center_of_mass_tolerance:
                raise FieldError(
                    f"stages[{k}].center_of_mass",
                    f"the parts put the centre of mass at {[round(v, 4) for v in computed]} m, "
                    f"{miss:.3g} m away (tolerance {stage.center_of_mass_tolerance:g} m)",
                )

    def released_part(self, name: str, key: str) -> Configuration:
        """The body of a part released in flight (a stage's ``jettisoned`` part or a
        ``payload`` part) named ``name``, flown on its own: its mass, centre of mass and
        inertia (it needs a shape with a positive-definite inertia).

        Raises
        ------
        FieldError
            At ``key``: no such part, or a part with no inertia (``shape = "point"``).
        """
        parts = [c for s in self.stages for c in s.jettisoned] + list(self.payload)
        part = next((c for c in parts if c.name == name), None)
        if part is None:
            raise FieldError(
                key,
                f"no jettisoned or payload part named {name!r}; parts are "
                f"{', '.join(repr(c.name) for c in parts) or 'none'}",
                name,
            )
        component = part.component()
        if not bool(np.all(np.linalg.eigvalsh(component.inertia_matrix()) > 0.0)):
            raise FieldError(
                key,
                f"part {name!r} has no inertia to fly as a rigid body (shape "
                f"{part.shape!r}): give it a solid_cylinder, hollow_cylinder or tensor shape",
                name,
            )
        return Configuration(name, (component,))

    def configurations(self) -> tuple[Configuration, ...]:
        """The flight configurations, one per stage (:func:`~spaceflight.vehicle.
        variable_mass.stack`)."""
        payload = [c.component() for c in self.payload]
        return stack([s.stage() for s in self.stages], payload)

    def summary(self) -> list[dict[str, object]]:
        """Each configuration's masses [kg], centre of mass [m] and inertia tensor about
        it [kg m^2] (body axes, from the nose tip), full and at burnout: the
        ``summary["mass_properties"]`` of a run."""
        out: list[dict[str, object]] = []
        for config in self.configurations():
            entry: dict[str, object] = {
                "name": config.name,
                "full_mass_kg": config.full_mass,
                "burnout_mass_kg": config.dry_mass,
            }
            for label, mass in (("full", config.full_mass), ("burnout", config.dry_mass)):
                props = config.numeric(mass)
                entry[f"{label}_center_of_mass_m"] = [float(v) for v in props.r_cm_B]
                entry[f"{label}_inertia_kg_m2"] = [
                    [float(v) for v in row] for row in props.inertia_cm_B
                ]
            out.append(entry)
        return out
