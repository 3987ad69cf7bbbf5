"""Case models of the three-body and attitude-stability studies (seed 002, ISEE-3).

Three case kinds (TOML top-level ``kind``):

``kind = "cr3bp"`` -> :class:`Cr3bpPropagationCase`
    Propagate an initial state given relative to a collinear libration point in the
    linear model (seed eq. 1), the full CR3BP, or both (``[propagation] model``).
    Runner: :func:`spaceflight.simulate.cr3bp.run_cr3bp_case`.
``kind = "cr3bp-halo"`` -> :class:`Cr3bpHaloCase`
    Periodic halo orbit of a given largest out-of-plane excursion.
    Runner: :func:`spaceflight.analysis.halo.run_halo_case` (it needs the differential
    corrector of the analysis layer, so it cannot live in ``simulate``).
``kind = "attitude-stability"`` -> :class:`AttitudeStabilityCase`
    Linear attitude-stability chart at a collinear point, ``[chart] body =
    "non-spinning"`` (seed eqs. 2-7, Fig. 2) or ``"spinning"`` (eqs. 8-9, Fig. 3).
    Runner: :func:`spaceflight.analysis.attitude_stability.run_attitude_stability_case`.

All dimensional fields are SI floats annotated with their unit (see
:mod:`spaceflight.mission.quantity`).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from spaceflight.environment.cr3bp import (
    SUN_EARTH_MOON_DISTANCE,
    SUN_EARTH_MOON_MASS_PARAMETER,
    SUN_EARTH_MOON_MEAN_MOTION,
    Cr3bpSystem,
    system_from_gm,
)
from spaceflight.mission.quantity import (
    AngularRate,
    CaseModel,
    FieldError,
    Length,
    Speed,
    Time,
    Unit,
)

__all__ = [
    "Cr3bpSystemSection",
    "RelativeStateSection",
    "PropagationSection",
    "Cr3bpPropagationCase",
    "Cr3bpCase",
    "HaloSection",
    "Cr3bpHaloCase",
    "ChartAxisSection",
    "StabilityChartSection",
    "AttitudeStabilityCase",
]

GravitationalParameter = Annotated[float, Unit("m**3/s**2")]
CollinearPoint = Literal["L1", "L2", "L3"]


class Cr3bpSystemSection(CaseModel):
    """The two primaries. Either ``mass_parameter`` with ``distance`` and ``mean_motion``
    (default: Sun-(Earth+Moon), Richardson 1980), or ``gm_primary`` and
    ``gm_secondary`` with ``distance``."""

    name: str = "Sun-(Earth+Moon)"
    mass_parameter: float | None = Field(default=None, gt=0.0, le=0.5)
    gm_primary: GravitationalParameter | None = Field(default=None, gt=0.0)
    gm_secondary: GravitationalParameter | None = Field(default=None, gt=0.0)
    distance: Length = Field(default=SUN_EARTH_MOON_DISTANCE, gt=0.0)
    mean_motion: AngularRate | None = Field(default=None, gt=0.0)

    @model_validator(mode="after")
    def _one_definition(self) -> Cr3bpSystemSection:
        by_gm = self.gm_primary is not None or self.gm_secondary is not None
        if by_gm and (self.gm_primary is None or self.gm_secondary is None):
            missing = "gm_secondary" if self.gm_secondary is None else "gm_primary"
            raise FieldError(missing, "give both gm_primary and gm_secondary, or neither")
        if by_gm and (self.mass_parameter is not None or self.mean_motion is not None):
            given = "mass_parameter" if self.mass_parameter is not None else "mean_motion"
            raise FieldError(
                given,
                "give either gm_primary/gm_secondary or mass_parameter/mean_motion, not both",
            )
        if by_gm and self.gm_secondary > self.gm_primary:  # type: ignore[operator]
            raise FieldError(
                "gm_secondary", "must not exceed gm_primary (the primary is the larger body)"
            )
        return self

    def build(self) -> Cr3bpSystem:
        """The :class:`~spaceflight.environment.cr3bp.Cr3bpSystem` this section defines."""
        if self.gm_primary is not None and self.gm_secondary is not None:
            return system_from_gm(self.gm_primary, self.gm_secondary, self.distance, self.name)
        mu = SUN_EARTH_MOON_MASS_PARAMETER if self.mass_parameter is None else self.mass_parameter
        n = SUN_EARTH_MOON_MEAN_MOTION if self.mean_motion is None else self.mean_motion
        return Cr3bpSystem(
            mass_parameter=mu, length_unit=self.distance, time_unit=1.0 / n, name=self.name
        )


class RelativeStateSection(CaseModel):
    """Initial state in the rotating frame R, relative to the libration point."""

    x: Length
    y: Length
    z: Length
    vx: Speed
    vy: Speed
    vz: Speed


class PropagationSection(CaseModel):
    """What to propagate and how."""

    model: Literal["linear", "nonlinear", "both"] = "both"
    libration_point: CollinearPoint = "L1"
    duration: Time = Field(gt=0.0)
    output_step: Time = Field(gt=0.0)
    b_coefficient: float | None = Field(
        default=None,
        gt=1.0,
        description="Override of B in the linear model; default: computed from mu.",
    )
    relative_tolerance: float = Field(default=1e-12, gt=0.0, lt=1e-3)
    absolute_tolerance: float = Field(default=1e-14, gt=0.0, lt=1e-3)

    @model_validator(mode="after")
    def _sampling(self) -> PropagationSection:
        if self.output_step > self.duration:
            raise FieldError(
                "output_step",
                f"must not exceed duration ({self.duration:g} s), got {self.output_step:g} s",
            )
        return self


class Cr3bpPropagationCase(CaseModel):
    """``kind = "cr3bp"``: linear and/or nonlinear propagation near a collinear point."""

    kind: Literal["cr3bp"] = "cr3bp"
    name: str
    description: str = ""
    system: Cr3bpSystemSection = Cr3bpSystemSection()
    propagation: PropagationSection
    initial_state: RelativeStateSection


class HaloSection(CaseModel):
    """Target halo orbit."""

    libration_point: Literal["L1", "L2"] = "L1"
    max_abs_z: Length = Field(gt=0.0, description="largest |z| over the orbit")
    family: Literal["northern", "southern"] = "northern"
    output_step: Time = Field(default=86400.0, gt=0.0)
    tolerance: float = Field(
        default=1e-12, gt=0.0, lt=1e-6, description="crossing-velocity tolerance, canonical units"
    )


class Cr3bpHaloCase(CaseModel):
    """``kind = "cr3bp-halo"``: a periodic halo orbit (Richardson guess + correction)."""

    kind: Literal["cr3bp-halo"] = "cr3bp-halo"
    name: str
    description: str = ""
    system: Cr3bpSystemSection = Cr3bpSystemSection()
    halo: HaloSection


class ChartAxisSection(CaseModel):
    """A uniform grid ``start..stop`` with ``points`` samples (dimensionless)."""

    start: float
    stop: float
    points: int = Field(ge=2, le=2001)

    @model_validator(mode="after")
    def _ordered(self) -> ChartAxisSection:
        if not self.stop > self.start:
            raise FieldError("stop", f"must exceed start ({self.start:g}), got {self.stop:g}")
        return self


class StabilityChartSection(CaseModel):
    """Chart definition.

    ``body = "non-spinning"``: axes ``x`` = :math:`J_1 = (I_2-I_3)/I_1` and ``y`` =
    :math:`J_2 = (I_3-I_1)/I_2`, each within (-1, 1).
    ``body = "spinning"``: axes ``x`` = inertia ratio :math:`I = I_3/I_1` in (0, 2] and
    ``y`` = spin ratio :math:`r = \\eta/\\Omega`.
    """

    body: Literal["non-spinning", "spinning"]
    libration_point: CollinearPoint = "L1"
    x: ChartAxisSection
    y: ChartAxisSection
    k_coefficient: float | None = Field(
        default=None, gt=0.0, description="override of k = 3B; default computed from mu"
    )

    @model_validator(mode="after")
    def _physical_axes(self) -> StabilityChartSection:
        if self.body == "non-spinning":
            limits = {"x": "J1", "y": "J2"}
            for axis, name in limits.items():
                grid = getattr(self, axis)
                for end in ("start", "stop"):
                    value = getattr(grid, end)
                    if not -1.0 < value < 1.0:
                        raise FieldError(
                            f"{axis}.{end}",
                            f"the inertia ratio {name} of a body = 'non-spinning' chart lies "
                            f"in (-1, 1), got {value:g}",
                        )
        else:
            for end in ("start", "stop"):
                value = getattr(self.x, end)
                if not 0.0 < value <= 2.0:
                    raise FieldError(
                        f"x.{end}",
                        f"the inertia ratio I3/I1 of a body = 'spinning' chart lies in (0, 2], "
                        f"got {value:g}",
                    )
        return self


class AttitudeStabilityCase(CaseModel):
    """``kind = "attitude-stability"``: linear attitude-stability chart at L1."""

    kind: Literal["attitude-stability"] = "attitude-stability"
    name: str
    description: str = ""
    system: Cr3bpSystemSection = Cr3bpSystemSection()
    chart: StabilityChartSection


Cr3bpCase = Cr3bpPropagationCase  # older name of the kind = "cr3bp" model
