"""State types: one frozen dataclass per physical meaning, conversions as methods.

* :class:`OrbitalElements` -- a two-body conic orbit with a position on it (needs ``mu``
  to become a state);
* :class:`CartesianState` -- position and velocity in frame ``"I"`` (inertial velocity)
  or ``"E"`` (Earth-relative velocity);
* :class:`SphericalState` -- the Earth-relative spherical state of flight mechanics.

Conversions between I and E need the Earth rotation at the epoch: time since the epoch
``t`` [s], the Earth rotation angle at the epoch ``era0`` [rad] and ``omega_E`` [rad/s]
(see :mod:`spaceflight.frames.earth`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from spaceflight.frames.anomaly import apoapsis_radius, periapsis_radius
from spaceflight.frames.earth import earth_fixed_to_inertial, inertial_to_earth_fixed
from spaceflight.frames.elements import (
    cartesian_to_elements,
    elements_to_cartesian,
    validate_elements,
)
from spaceflight.frames.spherical import earth_fixed_to_spherical, spherical_to_earth_fixed

__all__ = ["CartesianState", "OrbitalElements", "SphericalState"]


@dataclass(frozen=True)
class OrbitalElements:
    """Classical (Keplerian) orbital elements.

    Attributes
    ----------
    semi_major_axis : float
        ``a`` [m]; negative for hyperbolic orbits.
    eccentricity : float
        ``e`` [-]; ``e != 1``.
    inclination : float
        ``i`` [rad] in [0, pi]; ``i > pi/2`` is retrograde.
    raan : float
        Right ascension of the ascending node [rad] (0 by convention if equatorial).
    argument_of_periapsis : float
        [rad] (0 by convention if circular).
    true_anomaly : float
        [rad].

    References
    ----------
    Vallado (2013), 4th ed., Sec. 2.4-2.5; Curtis, Sec. 4.4.
    """

    semi_major_axis: float
    eccentricity: float
    inclination: float
    raan: float
    argument_of_periapsis: float
    true_anomaly: float

    def __post_init__(self) -> None:
        for name in ("semi_major_axis", "eccentricity", "inclination", "raan",
                     "argument_of_periapsis", "true_anomaly"):  # fmt: skip
            object.__setattr__(self, name, float(getattr(self, name)))
        validate_elements(
            self.semi_major_axis, self.eccentricity, self.inclination, self.raan,
            self.argument_of_periapsis, self.true_anomaly,
        )  # fmt: skip

    @property
    def semi_latus_rectum(self) -> float:
        """``p = a (1 - e^2)`` [m]."""
        return self.semi_major_axis * (1.0 - self.eccentricity**2)

    @property
    def periapsis_radius(self) -> float:
        """``a (1 - e)`` [m]."""
        return periapsis_radius(self.semi_major_axis, self.eccentricity)

    @property
    def apoapsis_radius(self) -> float:
        """``a (1 + e)`` [m]; ValueError for open orbits."""
        return apoapsis_radius(self.semi_major_axis, self.eccentricity)

    def specific_angular_momentum(self, mu: float) -> float:
        """``h = sqrt(mu p)`` [m^2/s] for ``mu`` [m^3/s^2]."""
        return math.sqrt(mu * self.semi_latus_rectum)

    def to_cartesian(self, mu: float) -> CartesianState:
        """Inertial state (frame ``"I"``) for the gravitational parameter ``mu`` [m^3/s^2].

        See :func:`spaceflight.frames.elements.elements_to_cartesian`.
        """
        r_I, v_I = elements_to_cartesian(
            self.semi_major_axis, self.eccentricity, self.inclination, self.raan,
            self.argument_of_periapsis, self.true_anomaly, mu,
        )  # fmt: skip
        return CartesianState(r_I, v_I, "I")

    @classmethod
    def from_cartesian(
        cls, state: CartesianState, mu: float, strict: bool = False, **tolerances: float
    ) -> OrbitalElements:
        """Elements of an inertial :class:`CartesianState` (RV2COE).

        ``strict`` and ``tolerances`` (``eccentricity_tolerance``,
        ``inclination_tolerance``, ``parabolic_tolerance``) are passed to
        :func:`spaceflight.frames.elements.cartesian_to_elements`, which documents the
        convention for undefined angles.
        """
        if state.frame != "I":
            raise ValueError(
                f"orbital elements need an inertial state (frame 'I'); got frame "
                f"{state.frame!r}: convert with CartesianState.to_inertial first"
            )
        return cls(*cartesian_to_elements(state.position, state.velocity, mu, strict,
                                          **tolerances))  # fmt: skip


@dataclass(frozen=True)
class CartesianState:
    """Position and velocity in one frame.

    Attributes
    ----------
    position : numpy.ndarray (3,)
        ``r_I`` or ``r_E`` [m].
    velocity : numpy.ndarray (3,)
        Inertial velocity in I (frame ``"I"``) or Earth-relative velocity in E
        (frame ``"E"``) [m/s].
    frame : {"I", "E"}
        See the convention in :mod:`spaceflight.frames`.
    """

    position: np.ndarray
    velocity: np.ndarray
    frame: Literal["I", "E"] = "I"

    def __post_init__(self) -> None:
        if self.frame not in ("I", "E"):
            raise ValueError(f"frame must be 'I' or 'E'; got {self.frame!r}")
        for name in ("position", "velocity"):
            array = np.array(getattr(self, name), dtype=float)
            if array.shape != (3,) or not np.all(np.isfinite(array)):
                raise ValueError(f"{name} must be a finite 3-vector; got {getattr(self, name)!r}")
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    def to_earth_fixed(self, t: float, era0: float, omega_E: float) -> CartesianState:
        """Earth-fixed state (frame ``"E"``) at ``t`` [s] after the epoch.

        ``era0`` [rad] and ``omega_E`` [rad/s] as in
        :func:`spaceflight.frames.earth.inertial_to_earth_fixed`.
        """
        if self.frame == "E":
            return self
        r_E, v_E = inertial_to_earth_fixed(self.position, self.velocity, t, era0, omega_E)
        return CartesianState(r_E, v_E, "E")

    def to_inertial(self, t: float, era0: float, omega_E: float) -> CartesianState:
        """Inertial state (frame ``"I"``); see :meth:`to_earth_fixed`."""
        if self.frame == "I":
            return self
        r_I, v_I = earth_fixed_to_inertial(self.position, self.velocity, t, era0, omega_E)
        return CartesianState(r_I, v_I, "I")

    def to_spherical(
        self, t: float = 0.0, era0: float = 0.0, omega_E: float | None = None,
        **options: float,
    ) -> SphericalState:  # fmt: skip
        """Earth-relative spherical state.

        For an inertial state ``t`` [s], ``era0`` [rad] and ``omega_E`` [rad/s] are
        required to remove the Earth's rotation; ``options`` go to
        :func:`spaceflight.frames.spherical.earth_fixed_to_spherical`.
        """
        state = self
        if self.frame == "I":
            if omega_E is None:
                raise ValueError(
                    "omega_E [rad/s] is required to convert an inertial state to the "
                    "Earth-relative spherical state"
                )
            state = self.to_earth_fixed(t, era0, omega_E)
        return SphericalState(*earth_fixed_to_spherical(state.position, state.velocity,
                                                        **options))  # fmt: skip

    def to_elements(self, mu: float, strict: bool = False, **tolerances: float) -> OrbitalElements:
        """Classical elements (inertial states only); see :meth:`OrbitalElements.from_cartesian`."""
        return OrbitalElements.from_cartesian(self, mu, strict, **tolerances)


@dataclass(frozen=True)
class SphericalState:
    """Earth-relative spherical state of a point mass.

    Attributes
    ----------
    radius : float
        Distance from the Earth's centre [m], > 0.
    longitude : float
        East longitude [rad].
    latitude : float
        Geocentric latitude [rad], in [-pi/2, pi/2].
    speed : float
        Earth-relative speed [m/s], >= 0.
    flight_path_angle : float
        Elevation of the Earth-relative velocity above the local horizontal [rad], in
        [-pi/2, pi/2].
    heading : float
        Azimuth of the Earth-relative velocity from north towards east [rad].

    References
    ----------
    Vinh, Busemann & Culp (1980), Ch. 2.
    """

    radius: float
    longitude: float
    latitude: float
    speed: float
    flight_path_angle: float
    heading: float

    def __post_init__(self) -> None:
        for name in ("radius", "longitude", "latitude", "speed", "flight_path_angle",
                     "heading"):  # fmt: skip
            value = float(getattr(self, name))
            if not math.isfinite(value):
                raise ValueError(f"{name} must be finite; got {value!r}")
            object.__setattr__(self, name, value)
        if not self.radius > 0:
            raise ValueError(f"radius must be > 0 m; got {self.radius!r}")
        if self.speed < 0:
            raise ValueError(f"speed must be >= 0 m/s; got {self.speed!r}")
        half_pi = 0.5 * math.pi
        for name in ("latitude", "flight_path_angle"):
            if not -half_pi <= getattr(self, name) <= half_pi:
                raise ValueError(
                    f"{name} must be in [-pi/2, pi/2] rad; got {getattr(self, name)!r}"
                )

    def to_earth_fixed(self) -> CartesianState:
        """Earth-fixed state (frame ``"E"``); see
        :func:`spaceflight.frames.spherical.spherical_to_earth_fixed`."""
        r_E, v_E = spherical_to_earth_fixed(
            self.radius, self.longitude, self.latitude, self.speed,
            self.flight_path_angle, self.heading,
        )  # fmt: skip
        return CartesianState(r_E, v_E, "E")

    def to_inertial(self, t: float, era0: float, omega_E: float) -> CartesianState:
        """Inertial state (frame ``"I"``) at ``t`` [s] after the epoch (``era0`` [rad],
        ``omega_E`` [rad/s])."""
        return self.to_earth_fixed().to_inertial(t, era0, omega_E)

    @classmethod
    def from_cartesian(
        cls, state: CartesianState, t: float = 0.0, era0: float = 0.0,
        omega_E: float | None = None, **options: float,
    ) -> SphericalState:  # fmt: skip
        """Spherical state of a Cartesian state; see :meth:`CartesianState.to_spherical`."""
        return state.to_spherical(t, era0, omega_E, **options)
