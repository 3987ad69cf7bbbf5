"""Initial states of point-mass cases: from orbital elements with an optional de-orbit
arc to the atmospheric interface (re-entry study Tables 2-4), or a direct spherical state.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from spaceflight._numerics import bracketed_root
from spaceflight.dynamics import point_mass_cartesian, point_mass_spherical
from spaceflight.dynamics.point_mass_model import PointMassModel
from spaceflight.frames import anomaly
from spaceflight.frames.earth import inertial_to_earth_fixed
from spaceflight.frames.spherical import earth_fixed_to_spherical, spherical_to_earth_fixed
from spaceflight.frames.states import OrbitalElements
from spaceflight.mission.point_mass import OrbitInitial, PointMassCase, SphericalInitial
from spaceflight.mission.quantity import FieldError


@dataclass(frozen=True)
class InitialState:
    """Earth-relative start of a run (SI, radians).

    ``coast_time`` is the time from the de-orbit burn (or the element epoch) to the
    start of the run, [s]; ``earth_rotation_angle`` is the Earth rotation angle at the
    start, [rad]; ``deorbit_delta_v`` the impulsive burn, [m/s] (0 without one).
    """

    radius: float
    longitude: float
    latitude: float
    speed: float
    flight_path_angle: float
    heading: float
    mass: float
    altitude: float
    coast_time: float = 0.0
    earth_rotation_angle: float = 0.0
    deorbit_delta_v: float = 0.0

    def state_vector(self, formulation: str) -> np.ndarray:
        """State vector in the layout of ``formulation`` ("spherical" or "cartesian"),
        packed by component name."""
        if formulation == "spherical":
            return point_mass_spherical.LAYOUT.pack(
                {
                    "radius": self.radius,
                    "longitude": self.longitude,
                    "latitude": self.latitude,
                    "speed": self.speed,
                    "flight_path_angle": self.flight_path_angle,
                    "heading": self.heading,
                    "mass": self.mass,
                }
            )
        r_E, v_E = spherical_to_earth_fixed(
            self.radius,
            self.longitude,
            self.latitude,
            self.speed,
            self.flight_path_angle,
            self.heading,
        )
        names = ("x_E", "y_E", "z_E", "vx_E", "vy_E", "vz_E")
        values = dict(zip(names, np.concatenate((r_E, v_E)), strict=True))
        return point_mass_cartesian.LAYOUT.pack(values | {"mass": self.mass})

    def summary(self) -> dict[str, float]:
        """The start state with units in the key names, for summary.json."""
        return {
            "altitude_m": self.altitude,
            "latitude_deg": float(np.degrees(self.latitude)),
            "longitude_deg": float(np.degrees(self.longitude)),
            "velocity_mps": self.speed,
            "flight_path_angle_deg": float(np.degrees(self.flight_path_angle)),
            "heading_deg": float(np.degrees(self.heading)),
            "coast_time_s": self.coast_time,
            "deorbit_delta_v_mps": self.deorbit_delta_v,
        }


def _from_inertial(
    model: PointMassModel, r_I, v_I, t: float, era0: float, mass: float, coast: float, dv: float
) -> InitialState:
    r_E, v_E = inertial_to_earth_fixed(r_I, v_I, t, era0, model.rotation_rate)
    radius, lon, lat, speed, gamma, heading = earth_fixed_to_spherical(r_E, v_E)
    altitude = float(model.shape.altitude(radius, lat))
    return InitialState(
        radius,
        lon,
        lat,
        speed,
        gamma,
        heading,
        mass,
        altitude,
        coast,
        era0 + model.rotation_rate * t,
        dv,
    )


def _altitude_on_orbit(model: PointMassModel, elements: OrbitalElements, nu: float) -> float:
    r_I = replace(elements, true_anomaly=nu).to_cartesian(model.gravity.mu).position
    radius = float(np.linalg.norm(r_I))
    return float(model.shape.altitude(radius, float(np.arcsin(r_I[2] / radius))))


def _anomaly_at_altitude(
    model: PointMassModel, elements: OrbitalElements, altitude: float
) -> float:
    """True anomaly where the orbit passes ``altitude`` on the branch of ``elements``.

    The ascending branch is :math:`\\nu \\in (0, \\pi)`, the descending one
    :math:`(\\pi, 2\\pi)`; the geodetic altitude is monotonic on each.
    """
    nu = elements.true_anomaly % (2.0 * np.pi)
    lo, hi = (1e-9, np.pi - 1e-9) if nu < np.pi else (np.pi + 1e-9, 2.0 * np.pi - 1e-9)
    f = lambda v: _altitude_on_orbit(model, elements, v) - altitude  # noqa: E731
    if f(lo) * f(hi) > 0.0:
        raise FieldError(
            "initial.start_altitude",
            f"{altitude / 1e3:.1f} km is not crossed by the elements' orbit "
            f"(altitudes {f(lo) / 1e3 + altitude / 1e3:.1f} to "
            f"{f(hi) / 1e3 + altitude / 1e3:.1f} km on this branch)",
            altitude,
        )
    return float(bracketed_root(f, lo, hi, xtol=1e-13))


def orbit_initial_state(
    spec: OrbitInitial, model: PointMassModel, mass: float, earth_rotation_angle: float
) -> InitialState:
    """Start state from classical elements, optionally after a de-orbit burn.

    De-orbit (re-entry study Table 3): an impulsive tangential burn at the elements'
    position makes it the apoapsis of a transfer ellipse whose periapsis lies
    ``deorbit_periapsis_altitude`` above the equatorial radius. The vehicle coasts
    (Keplerian, point-mass gravity) to the first point where its geodetic altitude equals
    ``interface_altitude``; the run starts there. Without de-orbit the elements'
    position is the start.

    .. math::

        v_a = \\sqrt{\\frac{2\\mu\\,r_p}{r_a(r_a + r_p)}}, \\qquad
        r(\\nu) = \\frac{a(1-e^2)}{1 + e\\cos\\nu}

    References
    ----------
    Curtis, *Orbital Mechanics for Engineering Students*, 3rd ed., 2014, eqs. 2.45 and
    6.2-6.3 (vis-viva, Hohmann-type tangential burns); Vallado (2013), sec. 2.2.
    """
    mu = model.gravity.mu
    elements = OrbitalElements(
        spec.semi_major_axis,
        spec.eccentricity,
        spec.inclination,
        spec.raan,
        spec.argument_of_periapsis,
        spec.true_anomaly,
    )
    if spec.deorbit_periapsis_altitude is None:
        h_p = _altitude_on_orbit(model, elements, 0.0)
        if h_p < 0.0 and not spec.allow_subsurface_periapsis:
            raise FieldError(
                "initial.semi_major_axis",
                f"the elements' periapsis lies {-h_p / 1e3:.1f} km below the surface "
                f"(periapsis radius {elements.periapsis_radius / 1e3:.1f} km); set "
                "initial.allow_subsurface_periapsis = true for a suborbital start",
                spec.semi_major_axis,
            )
        if spec.start_altitude is not None:
            elements = replace(
                elements, true_anomaly=_anomaly_at_altitude(model, elements, spec.start_altitude)
            )
        cs = elements.to_cartesian(mu)
        return _from_inertial(
            model, cs.position, cs.velocity, 0.0, earth_rotation_angle, mass, 0.0, 0.0
        )
    cs = elements.to_cartesian(mu)
    r_I, v_I = cs.position, cs.velocity
    r_a = float(np.linalg.norm(r_I))
    if spec.deorbit_periapsis_altitude < 0.0 and not spec.allow_subsurface_periapsis:
        raise FieldError(
            "initial.deorbit_periapsis_altitude",
            f"{spec.deorbit_periapsis_altitude / 1e3:.1f} km puts the periapsis below the "
            "surface; allowed: >= 0 km, or set initial.allow_subsurface_periapsis = true",
            spec.deorbit_periapsis_altitude,
        )
    r_p_new = model.shape.equatorial_radius + spec.deorbit_periapsis_altitude
    burn_altitude = _altitude_on_orbit(model, elements, spec.true_anomaly)
    if burn_altitude < spec.interface_altitude:
        raise FieldError(
            "initial.semi_major_axis",
            f"the orbit puts the de-orbit burn point at {burn_altitude / 1e3:.1f} km, below the "
            f"interface altitude {spec.interface_altitude / 1e3:.1f} km: the elements (a = "
            f"{spec.semi_major_axis / 1e3:.1f} km, e = {spec.eccentricity:g}) are too low for a "
            "de-orbit",
        )
    if not r_p_new < r_a:
        raise FieldError(
            "initial.deorbit_periapsis_altitude",
            f"{spec.deorbit_periapsis_altitude / 1e3:.1f} km must put the periapsis below the "
            f"radius at the burn, {r_a / 1e3:.1f} km (the burn lowers the periapsis)",
            spec.deorbit_periapsis_altitude,
        )
    v_apo = np.sqrt(2.0 * mu * r_p_new / (r_a * (r_a + r_p_new)))
    dv = float(np.linalg.norm(v_I) - v_apo)
    # The burn point becomes the apoapsis (nu = pi) of the transfer ellipse, so its
    # argument of latitude u = omega + nu is kept: omega_t = u - pi.
    e = (r_a - r_p_new) / (r_a + r_p_new)
    transfer = OrbitalElements(
        0.5 * (r_a + r_p_new),
        e,
        spec.inclination,
        spec.raan,
        spec.argument_of_periapsis + spec.true_anomaly - np.pi,
        np.pi,
    )
    h_i = spec.interface_altitude
    f = lambda nu: _altitude_on_orbit(model, transfer, nu) - h_i  # noqa: E731
    if f(np.pi) < 0.0:
        raise FieldError(
            "initial.interface_altitude", f"{h_i / 1e3:.1f} km lies above the orbit", h_i
        )
    if f(2.0 * np.pi) > 0.0:
        raise FieldError(
            "initial.interface_altitude",
            f"the de-orbit arc never descends to {h_i / 1e3:.1f} km",
            h_i,
        )
    nu_i = bracketed_root(f, np.pi, 2.0 * np.pi, xtol=1e-13)
    n = np.sqrt(mu / transfer.semi_major_axis**3)
    coast = (anomaly.true_to_mean_anomaly(nu_i, e) % (2 * np.pi) - np.pi) / n
    arrival = replace(transfer, true_anomaly=nu_i).to_cartesian(mu)
    r_i, v_i = arrival.position, arrival.velocity
    # inertial frame fixed at the burn: Earth has turned by omega * coast since then
    return _from_inertial(model, r_i, v_i, coast, earth_rotation_angle, mass, coast, dv)


def initial_state(case: PointMassCase, model: PointMassModel) -> InitialState:
    """The run's start state for a validated case (the first phase's vehicle mass)."""
    spec = case.initial
    mass = case.vehicle_of(case.phase_specs()[0]).mass
    era0 = case.environment.earth_rotation_angle
    if isinstance(spec, OrbitInitial):
        return orbit_initial_state(spec, model, mass, era0)
    assert isinstance(spec, SphericalInitial)
    radius = _radius_at_altitude(model, spec.altitude, spec.latitude)
    return InitialState(
        radius,
        spec.longitude,
        spec.latitude,
        spec.speed,
        spec.flight_path_angle,
        spec.heading,
        mass,
        spec.altitude,
        0.0,
        era0,
        0.0,
    )


def _radius_at_altitude(model: PointMassModel, altitude: float, latitude: float) -> float:
    """Geocentric radius whose geodetic altitude at geocentric ``latitude`` is ``altitude``."""
    base = model.shape.equatorial_radius
    return bracketed_root(
        lambda r: float(model.shape.altitude(r, latitude)) - altitude,
        base + altitude - 50e3,
        base + altitude + 50e3,
        xtol=1e-6,
    )
