"""The case file of an optimal-control problem: ``kind = "optimize"``, section ``[optimize]``.

A case of this kind is a multi-phase trajectory optimisation over the point-mass models
the simulator flies (:func:`spaceflight.mission.ssto.ssto_dynamics`: the SSTO study's
air-breathing, rocket and upper-stage modes), mapped onto
:mod:`spaceflight.optimize.ocp` by :mod:`spaceflight.optimize.case_problem`::

    kind = "optimize"
    name = "ssto-sizing"
    [optimize.parameters]
    initial_mass = { bounds = ["50 t", "325 t"], guess = "90 t" }
    force_scale = { bounds = [0.5, 1.0], guess = 0.95 }
    [[optimize.phases]]
    name = "air_breathing"
    model = "air-breathing"
    duration = ["120 s", "600 s"]
    initial = { altitude = "12 km", speed = "210 m/s", flight_path_angle = "0 deg" }
    bounds = { altitude = ["1 km", "50 km"], speed = ["150 m/s", "2500 m/s"] }
    path = [{ expression = "wall_temperature_K", upper = 2000, scale = 1000 }]
    transcription = { method = "multiple-shooting", segments = 2, nodes = 7, steps = 8 }
    [optimize.orbit]
    altitude = "200 km"
    [optimize.objective]
    sense = "minimize"
    expression = "initial_mass - mass"

Values of states and controls (``initial``, ``final``, ``bounds``, ``guess``) are
quantities with units, one value (fixed) or a ``[lower, upper]`` pair; ``altitude`` is
the geodetic altitude (a path or boundary row), the other keys are the model's states and
controls. Formulas (``expression``) are plain arithmetic of the names a phase declares
(:mod:`spaceflight.mission.expression`), in SI units, and so are their bounds.

Checks here name the key path (exit status 2 on the command line): lower above upper,
unknown keys, a link to a phase that does not exist, two phases of one name, a phase
name that is not an identifier, a target orbit at or below the surface, a formula that
is not arithmetic. Names read by the formulas are checked against each phase's model
when the problem is built (:mod:`spaceflight.optimize.case_problem`).
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Literal

from pydantic import ConfigDict, Field, model_validator

from spaceflight.mission.expression import ExpressionError, expression_names
from spaceflight.mission.quantity import Angle, CaseModel, FieldError, Length, Mass, Time, Unit

__all__ = [
    "Bound",
    "LinkSpec",
    "ObjectiveSpec",
    "OptimizeCase",
    "OptimizeSection",
    "OrbitSpec",
    "PhaseSpec",
    "RowSpec",
    "GuessValues",
    "VariableValues",
]

_IDENTIFIER = re.compile(r"^[A-Za-z](?:[A-Za-z0-9]|_(?!_))*$")
#: Earth's equatorial radius (WGS-84), [m]: an orbit's altitude is above it.
EQUATORIAL_RADIUS = 6378137.0


def _value(si: str) -> object:
    one = Annotated[float, Unit(si)]
    pair = Annotated[list[float], Unit(si)]
    return one | pair | None


#: a fixed value or ``[lower, upper]``, SI
Bound = float | list[float]


class _Values(CaseModel):
    """Values of a point-mass phase's states and controls, by name (SI after parsing).

    ``altitude`` [m] (geodetic), ``latitude``, ``longitude`` [rad], ``speed`` [m/s]
    (Earth-relative), ``flight_path_angle``, ``heading`` [rad], ``mass`` [kg],
    ``angle_of_attack``, ``bank_angle`` [rad], ``throttle`` [-]; ``radius`` [m] from the
    Earth's centre.
    """

    altitude: _value("m") = None  # type: ignore[valid-type]
    radius: _value("m") = None  # type: ignore[valid-type]
    latitude: _value("rad") = None  # type: ignore[valid-type]
    longitude: _value("rad") = None  # type: ignore[valid-type]
    speed: _value("m/s") = None  # type: ignore[valid-type]
    flight_path_angle: _value("rad") = None  # type: ignore[valid-type]
    heading: _value("rad") = None  # type: ignore[valid-type]
    mass: _value("kg") = None  # type: ignore[valid-type]
    angle_of_attack: _value("rad") = None  # type: ignore[valid-type]
    bank_angle: _value("rad") = None  # type: ignore[valid-type]
    throttle: _value("1") = None  # type: ignore[valid-type]

    def given(self) -> dict[str, Bound]:
        """The keys written, SI."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class GuessValues(_Values):
    """Guessed ``[start, end]`` values of states and controls (linear in between)."""

    @model_validator(mode="after")
    def _pairs(self) -> GuessValues:
        for name, value in self.given().items():
            if not isinstance(value, list) or len(value) != 2:
                raise FieldError(name, "[start, end] guessed values", value)
        return self


class VariableValues(_Values):
    """Values or ``[lower, upper]`` bounds of a point-mass phase's states and controls.

    See :class:`_Values` for the keys.
    """

    @model_validator(mode="after")
    def _ordered(self) -> VariableValues:
        for name, value in self.given().items():
            if isinstance(value, list):
                if len(value) != 2:
                    raise FieldError(name, "a value or a [lower, upper] pair", value)
                if value[0] > value[1]:
                    raise FieldError(name, "lower <= upper", value)
        return self


class ParameterSpec(CaseModel):
    """A static parameter: ``bounds = [lower, upper]`` and ``guess`` (SI after parsing)."""

    bounds: list[float]
    guess: float | None = None

    @model_validator(mode="after")
    def _ordered(self) -> ParameterSpec:
        if len(self.bounds) != 2 or self.bounds[0] > self.bounds[1]:
            raise FieldError("bounds", "[lower, upper] with lower <= upper", self.bounds)
        if self.guess is not None and not self.bounds[0] <= self.guess <= self.bounds[1]:
            raise FieldError("guess", f"within bounds {self.bounds}", self.guess)
        return self


class MassParameter(ParameterSpec):
    """A mass parameter [kg]."""

    bounds: Annotated[list[float], Unit("kg")]
    guess: Mass | None = None


class ScaleParameter(ParameterSpec):
    """A dimensionless factor."""


class Parameters(CaseModel):
    """Static parameters shared by all phases.

    ``initial_mass`` [kg]: the first phase starts with this mass (seed 003 sec. IV.I);
    ``force_scale`` [-]: scales wings and engines alike (the model parameter).
    """

    initial_mass: MassParameter | None = None
    force_scale: ScaleParameter | None = None


class RowSpec(CaseModel):
    """A constraint row ``lower <= expression <= upper`` (SI), named ``name``."""

    expression: str
    name: str | None = None
    lower: float | None = None
    upper: float | None = None
    scale: Annotated[float, Field(gt=0.0)] = 1.0

    @model_validator(mode="after")
    def _check(self) -> RowSpec:
        try:
            expression_names(self.expression)
        except ExpressionError as error:
            raise FieldError("expression", str(error), self.expression) from None
        if self.lower is None and self.upper is None:
            raise FieldError("upper", "a lower or an upper bound (or both)")
        if self.lower is not None and self.upper is not None and self.lower > self.upper:
            raise FieldError("lower", f"lower <= upper ({self.upper:g})", self.lower)
        return self

    @property
    def label(self) -> str:
        """The row's name (its expression when no name is given)."""
        return self.name or self.expression


class MultipleShootingSpec(CaseModel):
    """Direct multiple shooting (seed 003 sec. III.I): ``segments``, ``nodes`` (Chebyshev,
    PCHIP), ``steps`` RK4 steps per segment, ``free_segments``, ``compact`` (chain the
    steps by one step Function: a smaller graph, a faster build)."""

    method: Literal["multiple-shooting"]
    segments: Annotated[int, Field(ge=1)] = 2
    nodes: Annotated[int, Field(ge=2)] = 7
    steps: Annotated[int, Field(ge=1)] = 8
    free_segments: bool = False
    compact: bool = False


class RadauSpec(CaseModel):
    """Legendre-Gauss-Radau collocation: ``segments`` of ``degree`` points."""

    method: Literal["radau"]
    segments: Annotated[int, Field(ge=1)] = 20
    degree: Annotated[int, Field(ge=1)] = 3


class HermiteSimpsonSpec(CaseModel):
    """Hermite-Simpson collocation on ``segments`` intervals."""

    method: Literal["hermite-simpson"]
    segments: Annotated[int, Field(ge=1)] = 30


Transcription = Annotated[
    MultipleShootingSpec | RadauSpec | HermiteSimpsonSpec, Field(discriminator="method")
]


class PhaseSpec(CaseModel):
    """One phase: its model, duration, conditions, bounds, path rows and transcription.

    ``name`` is an identifier (letters, digits, single underscores); ``model`` one of
    the SSTO study's modes; ``duration`` a value or ``[lower, upper]``; ``guess`` gives
    each state's or control's ``[start, end]`` guessed values (linear between).
    """

    name: str
    model: Literal["air-breathing", "rocket", "upper-stage"]
    duration: Annotated[float, Unit("s")] | Annotated[list[float], Unit("s")]
    duration_guess: Time | None = None
    initial: VariableValues = VariableValues()
    final: VariableValues = VariableValues()
    bounds: VariableValues = VariableValues()
    guess: GuessValues = GuessValues()
    path: list[RowSpec] = []
    final_rows: list[RowSpec] = []
    transcription: Transcription = RadauSpec(method="radau")

    @model_validator(mode="after")
    def _check(self) -> PhaseSpec:
        if not _IDENTIFIER.match(self.name):
            raise FieldError(
                "name", "an identifier: a letter, then letters, digits or single underscores"
            )
        d = self.duration if isinstance(self.duration, list) else [self.duration] * 2
        if len(d) != 2 or d[0] > d[1] or d[0] < 0:
            raise FieldError("duration", "a value or [lower, upper], 0 <= lower <= upper", d)
        return self


class LinkSpec(CaseModel):
    """From the end of phase ``source`` to the start of phase ``target``: continuity of
    every state but those in ``jumps`` (a value or bounds, SI; the target starts when
    the source ends, so the switching time is free)."""

    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, populate_by_name=True
    )

    source: str = Field(alias="from")
    target: str = Field(alias="to")
    jumps: VariableValues = VariableValues()


class DurationSpec(CaseModel):
    """The summed duration of ``phases`` bounded by ``duration`` (a value or
    ``[lower, upper]``, s): a flight mode split into burn and coast phases that together
    last at most as long as the mode's one phase would (seed 003 Table 1)."""

    name: str
    phases: Annotated[list[str], Field(min_length=1)]
    duration: Annotated[float, Unit("s")] | Annotated[list[float], Unit("s")]

    @model_validator(mode="after")
    def _check(self) -> DurationSpec:
        if not _IDENTIFIER.match(self.name):
            raise FieldError(
                "name", "an identifier: a letter, then letters, digits or single underscores"
            )
        for i, name in enumerate(self.phases):
            if name in self.phases[:i]:
                raise FieldError(f"phases[{i}]", "each phase once", name)
        d = self.duration if isinstance(self.duration, list) else [self.duration] * 2
        if len(d) != 2 or d[0] > d[1] or d[0] < 0:
            raise FieldError(
                "duration", "a value or [lower, upper], 0 <= lower <= upper", self.duration
            )
        return self


class OrbitSpec(CaseModel):
    """Target orbit at the end of phase ``phase`` (default: the last).

    ``altitude`` [m] above the equatorial radius (a circular orbit: radius, zero radial
    speed and circular speed), ``inclination`` [rad] or ``"sun-synchronous"``, omitted:
    free (the lowest reachable from the launch latitude follows).
    """

    phase: str | None = None
    altitude: Length
    inclination: Angle | Literal["sun-synchronous"] | None = None

    @model_validator(mode="after")
    def _check(self) -> OrbitSpec:
        if not self.altitude > 0.0:
            raise FieldError(
                "altitude", "a target orbit above the surface (altitude > 0 km)", self.altitude
            )
        if isinstance(self.inclination, float) and not 0.0 <= self.inclination <= math.pi + 1e-12:
            raise FieldError("inclination", "in [0, 180] deg", self.inclination)
        return self


class ObjectiveSpec(CaseModel):
    """``expression`` (SI) at the ``at`` end of phase ``phase`` (default: the last),
    minimised or maximised; ``scale`` its typical magnitude."""

    expression: str
    sense: Literal["minimize", "maximize"] = "minimize"
    phase: str | None = None
    at: Literal["initial", "final"] = "final"
    scale: Annotated[float, Field(gt=0.0)] = 1.0

    @model_validator(mode="after")
    def _check(self) -> ObjectiveSpec:
        try:
            expression_names(self.expression)
        except ExpressionError as error:
            raise FieldError("expression", str(error), self.expression) from None
        return self


class SolverSpec(CaseModel):
    """IPOPT settings: ``tolerance``, ``max_iterations``."""

    tolerance: Annotated[float, Field(gt=0.0)] = 1e-7
    max_iterations: Annotated[int, Field(ge=1)] = 3000


class OptimizeSection(CaseModel):
    """The ``[optimize]`` section: parameters, phases, links, summed-duration limits,
    orbit, objective, solver."""

    parameters: Parameters = Parameters()
    phases: Annotated[list[PhaseSpec], Field(min_length=1)]
    links: list[LinkSpec] | None = None
    durations: list[DurationSpec] = []
    orbit: OrbitSpec | None = None
    objective: ObjectiveSpec
    solver: SolverSpec = SolverSpec()

    @model_validator(mode="after")
    def _references(self) -> OptimizeSection:
        names = [p.name for p in self.phases]
        for i, name in enumerate(names):
            if name in names[:i]:
                raise FieldError(f"phases[{i}].name", f"a name not used before: {names[:i]}")
        known = ", ".join(names)
        for i, link in enumerate(self.links or []):
            for key, value in (("from", link.source), ("to", link.target)):
                if value not in names:
                    raise FieldError(f"links[{i}].{key}", f"a phase of this case: {known}", value)
        for i, limit in enumerate(self.durations):
            for name in limit.phases:
                if name not in names:
                    raise FieldError(
                        f"durations[{i}].phases", f"phases of this case: {known}", name
                    )
            if limit.name in [d.name for d in self.durations[:i]]:
                raise FieldError(f"durations[{i}].name", "a name not used before", limit.name)
        for key, spec in (("orbit", self.orbit), ("objective", self.objective)):
            if spec is not None and spec.phase is not None and spec.phase not in names:
                raise FieldError(f"{key}.phase", f"a phase of this case: {known}", spec.phase)
        return self

    def phase_named(self, name: str | None) -> PhaseSpec:
        """The phase called ``name`` (None: the last)."""
        if name is None:
            return self.phases[-1]
        return next(p for p in self.phases if p.name == name)


class OptimizeCase(CaseModel):
    """A case of kind ``"optimize"``: a trajectory optimisation (``spaceflight optimize``)."""

    kind: Literal["optimize"] = "optimize"
    name: str
    description: str = ""
    optimize: OptimizeSection
