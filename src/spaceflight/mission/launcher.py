"""Case model of a 6-DoF launcher with coupled-axes TVC control: ``kind = "launcher-6dof"``.

The launcher study (seed 004) flown as a rigid body (:mod:`spaceflight.dynamics.
rigid_body`) through phases of the one phase loop. Sections:

``[earth]``
    ``model``: ``flat``, ``round``, ``round-rotating`` or ``wgs84`` (standard check-case
    Earth models, :func:`~spaceflight.environment.earth_model.earth_model`).
``[launch]``
    pad ``latitude``, ``longitude`` (geodetic), ``altitude`` and the launch ``azimuth``
    of the pitch plane; the vehicle stands on the pad along the local vertical, its
    body axes those of the launch frame (no initial roll manoeuvre, as in the seed).
``[vehicle]``
    ``mass_properties`` (:class:`~spaceflight.mission.mass_spec.MassSpec`, every stage
    with its solid ``motor``: vacuum thrust, specific impulse, nozzle exit area);
    ``[[vehicle.configurations]]``, one per stage (bottom first): its aerodynamic
    coefficients (``aero``: a CSV table against Mach, or constants) and the nozzle
    station ``nozzle_x`` (the thrust point and the jet-damping exit); ``spent_aero``:
    the drag a jettisoned stage tumbles with; ``[vehicle.tvc]`` the nozzle's
    deflection and rate limits and servo time constant.
``[control]``
    the coupled-axes PID (seed eqs. 24-37): ``errors`` (exact or small-angle),
    ``schedule`` (the analytic gain schedule, eqs. 33-37) or fixed ``kp``, ``kd``,
    ``ki``; ``sample_rate`` (Hz; 0: continuous) of the zero-order hold; and
    ``max_attitude_error``, beyond which the run ends with the named failure
    ``attitude_diverged`` (gains that destabilise the vehicle); ``rcs``: the RCS law of
    ballistic phases (:class:`RcsSpec`).
``[reference]``
    the pitch and yaw programme to track: ``case``, a steered 3-DoF reference case whose
    run gives it (:class:`ReferenceSpec`), or ``times``, ``pitch``, ``yaw`` (2-3-1 angles
    of the body from the launch frame, linear between nodes).
``[[phases]]``
    ``name``, ``configuration`` (1-based), ``controlled`` (false: a spent stage, flown
    uncontrolled), ``control`` (``tvc``: stage k burning; ``rcs``: a ballistic coast
    under the reaction-control law, ``control.rcs``), for an uncontrolled phase the
    ``body`` flown (default stage k's structure; or a ``jettisoned`` or ``payload`` part
    by name: the fairing, the payload) and its ``drag`` (default ``vehicle.spent_aero``),
    and ``events``
    (:class:`~spaceflight.mission.phases.PhaseEventSpec`:
    ``burnout``, ``phase_time``, ``time``, ``altitude``, ``mach``, ``dynamic_pressure``;
    a ``goto`` with ``jump`` and ``spawn`` is a separation, several bodies at once with a
    list of spawns (stage 2 and the fairing); a ``stop`` with spawns ends the vehicle by
    releasing its last pieces (payload and third stage), each spawned body with its own
    optional ``jump``, e.g. the de-orbit impulse ``{ delta_v = "2.44 km/s", direction =
    "retrograde" }``). Every phase ends at ground impact (``impact``).
``[simulation]``
    integrator (and ``sampled_integrator``: the method of the phases under the sampled
    controller), tolerances, output step and time limit.

Bad input names its key (issue 8's list): inconsistent stage masses, a burn time that
is not positive, a centre of gravity outside the body (all in ``mass_properties``), a
motor whose burn does not use its propellant, an aerodynamic table that does not cover
the flight from lift-off (Mach 0) or lacks a coefficient, a configuration or stage count
that does not match.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, PrivateAttr, ValidationInfo, field_validator, model_validator

from spaceflight.mission.mass_spec import MassSpec
from spaceflight.mission.phases import PhaseEventSpec, PhaseName, check_phase_links
from spaceflight.mission.quantity import (
    Angle,
    AngleList,
    Area,
    CaseModel,
    FieldError,
    Length,
    Time,
    TimeList,
    Unit,
)
from spaceflight.mission.vehicle_spec import DataFile, resolve_data_file
from spaceflight.vehicle.coefficients import AeroCoefficients, aero_from_csv

__all__ = ["LauncherAeroSpec", "LauncherCase", "LauncherPhaseSpec"]

AXISYMMETRIC = ("CA", "CN_alpha", "x_cp", "Cmq", "Clp", "Cl_delta")
#: triggers a launcher phase can watch
LAUNCHER_TRIGGERS = frozenset(
    {"burnout", "phase_time", "time", "altitude", "mach", "dynamic_pressure"}
)
Rate = Annotated[float, Unit("rad/s")]
#: the stand-in RCS torque limit per axis [N m] (:class:`RcsSpec`)
RCS_MAX_TORQUE = 5000.0
Hertz = Annotated[float, Unit("Hz")]


class LauncherAeroSpec(CaseModel):
    """Axisymmetric coefficients (seed eqs. 14-19): a CSV table against Mach, or constants.

    ``file`` (relative to the case file) with the columns of ``coefficients`` (``x_cp``
    as ``x_cp_m``), or ``constants`` (``CA``, ``CN_alpha`` [1/rad], ``x_cp`` [m], ...).
    ``absent``: coefficients the vehicle does not have (zero), e.g. ``Cl_delta`` without
    roll control; any other missing coefficient is an error. ``out_of_range``: the
    table's mode beyond its edges (``error``: a named failure; ``clamp``: edge values
    and a warning in the summary).
    """

    file: DataFile | None = None
    constants: dict[str, float] = {}
    coefficients: list[str] = list(AXISYMMETRIC)
    absent: list[Literal["CA", "CN_alpha", "x_cp", "Cmq", "Clp", "Cl_delta"]] = []
    out_of_range: Literal["clamp", "error"] = "error"
    reference_area: Annotated[Area, Field(gt=0.0)]
    reference_length: Annotated[Length, Field(gt=0.0)]

    _file = field_validator("file")(
        lambda cls, v, info: None if v is None else resolve_data_file(v, info)
    )

    def model(self) -> AeroCoefficients:
        """The coefficients (table or constants)."""
        if self.file is not None:
            return aero_from_csv(
                self.file, self.coefficients, ["mach"], out_of_range=self.out_of_range
            )
        return AeroCoefficients.constant(**self.constants)

    @model_validator(mode="after")
    def _covers(self) -> LauncherAeroSpec:
        if (self.file is None) == (not self.constants):
            raise FieldError("file", "give a table file or constants, not both or neither")
        given = set(self.model().coefficient_names)
        missing = [c for c in AXISYMMETRIC if c not in given and c not in self.absent]
        if missing:
            raise FieldError(
                "file" if self.file else "constants",
                f"coefficients {', '.join(missing)} missing; give them or list them in "
                "'absent' (declared zero)",
            )
        limits = self.model().limits.get("mach")
        if limits is not None and limits[0] > 0.0:
            raise FieldError(
                "file",
                f"the table starts at Mach {limits[0]:g}: it does not cover the flight from "
                "lift-off (Mach 0)",
            )
        return self


class SpentAeroSpec(CaseModel):
    """Drag of a tumbling spent stage (:class:`~spaceflight.dynamics.rigid_body_terms.
    DragAero`): ``CD`` constant or a CSV table against Mach (``file``)."""

    file: DataFile | None = None
    drag_coefficient: Annotated[float, Field(gt=0.0)] | None = None
    out_of_range: Literal["clamp", "error"] = "error"
    reference_area: Annotated[Area, Field(gt=0.0)]

    _file = field_validator("file")(
        lambda cls, v, info: None if v is None else resolve_data_file(v, info)
    )

    def model(self) -> AeroCoefficients:
        """``CD`` (table or constant)."""
        if self.file is not None:
            return aero_from_csv(self.file, ["CD"], ["mach"], out_of_range=self.out_of_range)
        return AeroCoefficients.constant(CD=float(self.drag_coefficient or 0.0))

    @model_validator(mode="after")
    def _one(self) -> SpentAeroSpec:
        if (self.file is None) == (self.drag_coefficient is None):
            raise FieldError("file", "give a table file or drag_coefficient, not both or neither")
        self.model()
        return self


class ConfigurationSpec(CaseModel):
    """One flight configuration (the stack while stage k burns): aerodynamics and nozzle."""

    aero: LauncherAeroSpec
    nozzle_x: Length


class TvcSpec(CaseModel):
    """Thrust-vector control in pitch and yaw: limits and servo (``TvcActuator``)."""

    max_deflection: Annotated[Angle, Field(gt=0.0, le=math.pi / 2)] = math.radians(5.0)
    max_rate: Annotated[Rate, Field(gt=0.0)] = math.radians(20.0)
    time_constant: Annotated[Time, Field(gt=0.0)] = 0.05


class LauncherVehicleSpec(CaseModel):
    """Stages and payload, one configuration per stage, spent-stage aerodynamics, TVC."""

    mass_properties: MassSpec
    configurations: Annotated[list[ConfigurationSpec], Field(min_length=1)]
    spent_aero: SpentAeroSpec
    tvc: TvcSpec = TvcSpec()

    @model_validator(mode="after")
    def _one_per_stage(self) -> LauncherVehicleSpec:
        stages = self.mass_properties.stages
        if len(self.configurations) != len(stages):
            raise FieldError(
                "configurations",
                f"{len(self.configurations)} configurations for {len(stages)} stages; give one "
                "per stage",
            )
        for k, stage in enumerate(stages):
            if stage.motor is None:
                raise FieldError(
                    f"mass_properties.stages[{k}].motor",
                    "required: the stage's solid motor (vacuum_thrust, specific_impulse)",
                )
        length = self.mass_properties.length
        for k, c in enumerate(self.configurations):
            if not -length <= c.nozzle_x <= 0.0:
                raise FieldError(
                    f"configurations[{k}].nozzle_x",
                    f"lies outside the body: x must be in [-{length:g}, 0] m from the tip",
                    c.nozzle_x,
                )
        return self


class RcsSpec(CaseModel):
    """The reaction-control law of a ballistic phase (seed eqs. 31-32).

    The seed publishes no RCS gains; they are set from the closed loop wanted of the
    pitch (and yaw) axis, :math:`I\\ddot\\theta = k_p\\theta_e - k_d\\dot\\theta`:
    :math:`k_p = I\\omega^2`, :math:`k_d = 2\\xi\\omega I`, :math:`k_i = 0`, with
    :math:`I` the configuration's transverse inertia (default ``frequency`` and
    ``damping``: the seed's TVC poles, eqs. 33-37). ``max_torque`` [N m]: the torque
    each of the pitch and yaw axes saturates at (``"0 N*m"``: no limit). The seed gives
    no RCS sizing; the default, :data:`RCS_MAX_TORQUE` (5 kN m), is a stated stand-in: a
    1 kN hot-gas thruster pair 2.5 m from the centre of mass (the shipped case needs
    about 2.55 kN m: its configuration 3 coasts through 1.8 kPa, where aerodynamically
    unstable; see ``docs/validation/sixdof.md``).
    """

    frequency: Annotated[Rate, Field(gt=0.0)] = 3.1464
    damping: Annotated[float, Field(gt=0.0)] = 0.8645
    max_torque: Annotated[float, Unit("N*m"), Field(ge=0.0, allow_inf_nan=False)] = (
        RCS_MAX_TORQUE
    )


class ControlSpec(CaseModel):
    """Coupled-axes PID with TVC (seed eqs. 24-37), its sample rate, the RCS law."""

    errors: Literal["exact", "small_angle"] = "exact"
    schedule: bool = True
    kp: Annotated[float, Field(ge=0.0)] = 1.0
    kd: Annotated[Time, Field(ge=0.0)] = 0.5
    ki: Annotated[float, Field(ge=0.0)] = 0.1
    sample_rate: Annotated[Hertz, Field(ge=0.0)] = 100.0
    max_attitude_error: Annotated[Angle, Field(gt=0.0, le=math.pi)] = math.radians(30.0)
    rcs: RcsSpec = RcsSpec()


class ReferenceSpec(CaseModel):
    """The pitch and yaw programme to track: a 3-DoF reference case, or a table.

    ``case``: a steered point-mass case (a shipped name, or a ``.toml`` path relative
    to this case file) whose run's ``pitch_deg`` and ``yaw_deg`` (time series, in the
    pad's launch frame) become the programme, computed by the engine from that case when
    this one runs (issue 8 item 6: the 3-DoF reference written once, reused by the
    6-DoF); the case file is read and checked when this one is (it must steer its body
    axis: ``[guidance.steering]``). Otherwise ``times``, ``pitch``, ``yaw``: nodes [s],
    [rad] (2-3-1 angles of the body from the launch frame), linear between them.
    """

    case: Annotated[str, Field(min_length=1)] | None = None
    times: Annotated[TimeList, Field(min_length=2)] | None = None
    pitch: AngleList | None = None
    yaw: AngleList | None = None
    _linked: Any = PrivateAttr(default=None)

    @property
    def linked_case(self) -> Any:
        """The validated reference case model (``case``), or None for a table."""
        return self._linked

    @model_validator(mode="after")
    def _lengths(self, info: ValidationInfo) -> ReferenceSpec:
        table = [k for k in ("times", "pitch", "yaw") if getattr(self, k) is not None]
        if self.case is not None:
            if table:
                raise FieldError(table[0], "give the reference 'case' or a table, not both")
            self._linked = _load_reference(self.case, info)
            return self
        if len(table) != 3:
            raise FieldError("case", "required: a steered reference case, or times, pitch and yaw")
        assert self.times is not None
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise FieldError("times", "must increase strictly")
        for key in ("pitch", "yaw"):
            if len(getattr(self, key)) != len(self.times):
                raise FieldError(key, f"needs {len(self.times)} values, one per time")
        return self


def _load_reference(name: str, info: ValidationInfo) -> Any:
    """The reference case ``name`` read by the case-file reader of the validation context
    (``info.context["load_case"]``, given by :mod:`spaceflight.io.casefile`), checked to
    be a steered point-mass case."""
    loader = (info.context or {}).get("load_case")
    if loader is None:
        raise FieldError("case", "a reference case can only be read with its case file")
    try:
        model = loader(name)
    except ValueError as error:
        raise FieldError("case", f"cannot read the reference case: {error}") from None
    guidance = getattr(model, "guidance", None)
    if getattr(model, "kind", None) != "point-mass" or getattr(guidance, "steering", None) is None:
        raise FieldError(
            "case",
            f"{name!r} is not a steered reference: give a point-mass case with "
            "[guidance.steering] (its run's pitch_deg and yaw_deg are the programme)",
        )
    return model


class LaunchSpec(CaseModel):
    """The pad (geodetic) and the azimuth of the pitch plane."""

    latitude: Annotated[Angle, Field(ge=-math.pi / 2, le=math.pi / 2)]
    longitude: Angle
    altitude: Length = 0.0
    azimuth: Angle


class EarthSpec(CaseModel):
    """One of the check-case Earth models."""

    model: Literal["flat", "round", "round-rotating", "wgs84"] = "wgs84"


class LauncherSimulationSpec(CaseModel):
    """Integrator settings, output step [s] and time limit [s].

    ``sampled_integrator = "rk4"``: the phases under the sampled controller
    (``control.sample_rate`` > 0) take one classical Runge-Kutta step per hold interval,
    as a fixed-step simulator runs a digital controller's frame (the controls are
    constant over the interval, the right-hand side smooth); the other phases (spent
    bodies, a continuous controller) keep ``integrator``. Unset: ``integrator`` in every
    phase.
    """

    integrator: Literal["dop853", "dopri5", "rk4"] = "dop853"
    sampled_integrator: Literal["rk4"] | None = None
    rtol: Annotated[float, Field(gt=0.0)] = 1e-8
    atol: Annotated[float, Field(gt=0.0)] = 1e-8
    step: Annotated[Time, Field(gt=0.0)] = 0.01
    max_step: Annotated[Time, Field(gt=0.0)] = 1.0
    output_step: Annotated[Time, Field(gt=0.0)] = 0.5
    t_max: Annotated[Time, Field(gt=0.0)] = 2000.0


class LauncherPhaseSpec(CaseModel):
    """A phase: the configuration flown, controlled or not, and its events.

    ``control``: ``tvc``, stage k burning under thrust-vector control (eqs. 29-30), or
    ``rcs``, configuration k coasting (no thrust) under the reaction-control law
    (eqs. 31-32, ``control.rcs``); ignored with ``controlled = false``. An uncontrolled
    phase flies stage k's spent structure, or ``body``: the name of a ``jettisoned``
    part of a stage or of a ``payload`` part (``mass_properties``), with ``drag`` (a
    tumbling body's drag, default ``vehicle.spent_aero``).
    """

    name: PhaseName
    configuration: Annotated[int, Field(ge=1)]
    controlled: bool = True
    control: Literal["tvc", "rcs"] = "tvc"
    body: Annotated[str, Field(min_length=1)] | None = None
    drag: SpentAeroSpec | None = None
    events: list[PhaseEventSpec] = []

    @model_validator(mode="after")
    def _body_uncontrolled(self) -> LauncherPhaseSpec:
        for key in ("body", "drag"):
            if self.controlled and getattr(self, key) is not None:
                raise FieldError(key, "only an uncontrolled phase (controlled = false) flies "
                                 "a released body")  # fmt: skip
        return self


class LauncherCase(CaseModel):
    """A 6-DoF launcher case (``kind = "launcher-6dof"``; module docstring)."""

    kind: Literal["launcher-6dof"] = "launcher-6dof"
    name: Annotated[str, Field(min_length=1)]
    description: str = ""
    earth: EarthSpec = EarthSpec()
    launch: LaunchSpec
    vehicle: LauncherVehicleSpec
    control: ControlSpec = ControlSpec()
    reference: ReferenceSpec
    phases: Annotated[list[LauncherPhaseSpec], Field(min_length=1)]
    simulation: LauncherSimulationSpec = LauncherSimulationSpec()

    @field_validator("phases")
    @classmethod
    def _links(cls, phases: list[LauncherPhaseSpec], info: ValidationInfo) -> list:
        check_phase_links([(p.name, p.events) for p in phases], LAUNCHER_TRIGGERS, "6-DoF")
        return phases

    @model_validator(mode="after")
    def _configurations(self) -> LauncherCase:
        n = len(self.vehicle.configurations)
        for i, phase in enumerate(self.phases):
            if phase.configuration > n:
                raise FieldError(
                    f"phases[{i}].configuration",
                    f"the vehicle has {n} configurations (1 to {n})",
                    phase.configuration,
                )
            if phase.body is not None:
                self.vehicle.mass_properties.released_part(phase.body, f"phases[{i}].body")
            coasting = not phase.controlled or phase.control == "rcs"
            for j, event in enumerate(phase.events):
                if coasting and event.burnout:
                    raise FieldError(
                        f"phases[{i}].events[{j}].burnout",
                        "the phase burns no motor (uncontrolled, or control = 'rcs')",
                    )
        return self

    def phase(self, name: str) -> LauncherPhaseSpec:
        """The phase named ``name``."""
        return next(p for p in self.phases if p.name == name)
