"""Validation of the 3-DoF point-mass equations of motion (spherical and Cartesian).

Checks against analytic solutions and classical integrals, never against a stored run:

* the spherical and the Cartesian formulations integrate the same physics, so they agree
  over the whole ``hermes-aoa-bank`` re-entry (issue 2, sec. 5: 1e-6 relative);
* with the vehicle made aerodynamically inert (density scale ``p[0] = 0``):
  a circular orbit stays circular with Kepler's period, the two-body energy and angular
  momentum are conserved, the rotating-frame (Jacobi) energy integral and the inertial
  polar angular momentum are conserved with J2 and rotation, and a body at rest at
  geostationary radius stays at rest in the Earth-fixed frame;
* the spherical state's singularity over a pole ends the run with a clear failure (no
  NaN) while the Cartesian state flies through;
* results do not depend on the output step;
* fixed-step RK4 and adaptive Dormand-Prince agree within RK4's truncation error.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from spaceflight.dynamics.point_mass_model import PARAMETER_NAMES
from spaceflight.environment.gravity import GravityField
from spaceflight.frames.spherical import spherical_to_earth_fixed
from spaceflight.io.casefile import load_case
from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.engine import Integration, integrate
from spaceflight.simulate.integrators import single_step_function
from spaceflight.simulate.point_mass import run_point_mass_case, settings_of
from spaceflight.simulate.point_mass_build import build_system

DENSITY_SCALE = PARAMETER_NAMES.index("density_scale")
MU_WGS84 = 3.986004418e14  # m^3/s^2, NIMA TR8350.2 (2000), Table 3.1 (body = "sphere"/"wgs84")
R_WGS84 = 6378137.0  # m, equatorial radius, ibid.


# ----------------------------------------------------------------------------- helpers
def _shipped() -> PointMassCase:
    return load_case("hermes-aoa-bank")


def _modified(case: PointMassCase, **sections: dict) -> PointMassCase:
    """The case with the given sections updated (``initial`` is replaced whole)."""
    data = copy.deepcopy(case.model_dump())
    for name, changes in sections.items():
        if name == "initial" or not isinstance(data.get(name), dict):
            data[name] = changes
        else:
            data[name].update(changes)
    return PointMassCase.model_validate(data)


def _vacuum_case(initial: dict, environment: dict, formulation: str, max_time: float,
                 tol: float = 1e-12) -> PointMassCase:
    """A case whose only purpose is free flight (aerodynamics switched off by p[0] = 0)."""
    return _modified(
        _shipped(),
        initial=dict(type="spherical", **initial),
        environment=environment,
        simulation=dict(formulation=formulation, integrator="dopri5", rtol=tol, atol=tol,
                        max_step=50.0),
        events=dict(target_altitude=None, target_mach=None, max_time=max_time),
    )


def _fly_inert(case: PointMassCase):
    """Integrate with the density scaled to zero: no lift, no drag."""
    system = build_system(case)
    form = case.simulation.formulation
    x0 = initial_state(case, system.model).state_vector(form)
    p = system.nominal_parameters()
    p[DENSITY_SCALE] = 0.0
    run = integrate(system.functions, x0, p, case.events.max_time, settings_of(case))
    return system, run


def _state_at(system, run: Integration, t: float) -> np.ndarray:
    """State at ``t`` from the preceding accepted point (the engine's own dense output)."""
    single = single_step_function(system.functions.rhs)
    k = int(np.clip(np.searchsorted(run.times, t, side="right") - 1, 0, len(run.times) - 1))
    p = run.parameters[run.segment[k]]
    return np.asarray(single(run.times[k], run.states[k], p, t - run.times[k])).ravel()


def _cartesian_states(form: str, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Earth-fixed r_E [m] and v_E [m/s] of every state row of either formulation."""
    if form == "cartesian":
        return states[:, 0:3], states[:, 3:6]
    rs, vs = [], []
    for row in states:
        r_E, v_E = spherical_to_earth_fixed(*row[:6])
        rs.append(np.ravel(r_E))
        vs.append(np.ravel(v_E))
    return np.array(rs), np.array(vs)


def _wrap_deg(angle: np.ndarray) -> np.ndarray:
    return (np.asarray(angle) + 180.0) % 360.0 - 180.0


# -------------------------------------------------- spherical vs Cartesian formulations
def test_spherical_and_cartesian_agree_over_the_hermes_reentry() -> None:
    """Issue 2 sec. 5: both formulations agree to 1e-6 relative over a full re-entry.

    Both integrate at rtol = atol = 1e-11, so the integration error (~1e-9 relative, the
    lead measured ~1e-8) is far below the 1e-6 required. Relative differences are taken
    against the local value for altitude (>= 10 km) and speed (>= 100 m/s), and against
    the largest magnitude reached in the flight for the angles that cross zero (latitude,
    longitude, flight-path angle); heading is compared absolutely: 1e-4 deg.
    """
    results = {
        form: run_point_mass_case(_modified(_shipped(), simulation=dict(
            formulation=form, rtol=1e-11, atol=1e-11)))
        for form in ("spherical", "cartesian")
    }
    for result in results.values():
        assert result.failure is None
    sph, cart = (results[f].trajectory for f in ("spherical", "cartesian"))
    # the same events, at the same times within 1 ms
    ev_s, ev_c = (results[f].summary["events"] for f in ("spherical", "cartesian"))
    assert [e["name"] for e in ev_s] == [e["name"] for e in ev_c]
    for a, b in zip(ev_s, ev_c, strict=True):
        assert abs(a["time_s"] - b["time_s"]) < 1e-3
    # common regular sample times (exclude the event samples, whose times differ slightly)
    common = np.intersect1d(np.round(sph.time_s, 9), np.round(cart.time_s, 9))
    common = common[common == np.round(common)]
    assert common.size > 500
    a = sph.set_index(np.round(sph.time_s, 9)).loc[common]
    b = cart.set_index(np.round(cart.time_s, 9)).loc[common]
    for column in ("altitude_m", "velocity_mps"):
        rel = np.abs(a[column] - b[column]) / np.abs(a[column])
        assert rel.max() < 1e-6, (column, rel.max())
    for column in ("latitude_deg", "longitude_deg", "flight_path_angle_deg"):
        diff = np.abs(_wrap_deg(a[column] - b[column]))
        assert diff.max() < 1e-6 * np.abs(a[column]).max(), (column, diff.max())
    heading = np.abs(_wrap_deg(a["heading_deg"] - b["heading_deg"]))
    assert heading.max() < 1e-4, heading.max()


# ----------------------------------------------------------------- vacuum: Kepler orbit
@pytest.mark.parametrize("formulation", ["spherical", "cartesian"])
def test_circular_equatorial_orbit_stays_circular_with_kepler_period(formulation: str) -> None:
    """Point-mass gravity, no rotation, no aerodynamics: a circular orbit at 500 km.

    Analytic solution (Curtis, *Orbital Mechanics for Engineering Students*, 3rd ed.,
    2014, ch. 2, "Circular orbits"): :math:`V = \\sqrt{\\mu/r}`,
    :math:`T = 2\\pi\\sqrt{r^3/\\mu}` = 5676.98 s. The radius
    stays within 1 mm of r over one period and the vehicle is back at its start longitude
    at T within 1 ms.
    """
    r = R_WGS84 + 500e3
    period = 2.0 * math.pi * math.sqrt(r**3 / MU_WGS84)
    case = _vacuum_case(
        dict(altitude=500e3, longitude=0.0, latitude=0.0, speed=math.sqrt(MU_WGS84 / r),
             flight_path_angle=0.0, heading=math.pi / 2),
        dict(body="sphere", gravity="point-mass", rotation_rate=0.0),
        formulation, 1.01 * period)
    system, run = _fly_inert(case)
    assert run.failure is None
    r_E, _ = _cartesian_states(formulation, run.states)
    radius = np.linalg.norm(r_E, axis=1)
    assert np.abs(radius - r).max() < 1e-3  # 1 mm

    def angle_past_start(t: float) -> float:
        x = _state_at(system, run, t)
        if formulation == "spherical":
            return x[1] - 2.0 * math.pi  # unwrapped longitude
        return math.atan2(x[1], x[0])  # crosses 0 upwards at one revolution

    t_rev = brentq(angle_past_start, 0.99 * period, 1.005 * period, xtol=1e-9)
    assert abs(t_rev - period) < 1e-3, (t_rev, period)


def _eccentric_inclined_start() -> dict:
    # altitude 300 km, 8.0 km/s, 2 deg up: an ellipse with apogee ~ 1800 km, inclined ~ 40 deg
    return dict(altitude=300e3, longitude=0.4, latitude=math.radians(20.0), speed=8000.0,
                flight_path_angle=math.radians(2.0), heading=math.radians(50.0))


@pytest.mark.parametrize("formulation", ["spherical", "cartesian"])
def test_two_body_energy_and_polar_angular_momentum_are_conserved(formulation: str) -> None:
    """Point-mass gravity, no rotation: :math:`V^2/2 - \\mu/r` and :math:`h_z` constant.

    Both are integrals of the two-body problem (Curtis 2014, ch. 2, "Angular momentum
    and the orbit formulas" and "The energy law"). Over
    one revolution of an inclined ellipse, at rtol = atol = 1e-12 the relative drift is
    ~1e-11; required: 1e-10 relative.
    """
    case = _vacuum_case(_eccentric_inclined_start(),
                        dict(body="sphere", gravity="point-mass", rotation_rate=0.0),
                        formulation, 7000.0)
    _, run = _fly_inert(case)
    assert run.failure is None
    r_E, v_E = _cartesian_states(formulation, run.states)
    radius = np.linalg.norm(r_E, axis=1)
    assert radius.max() - radius.min() > 1000e3  # really eccentric
    energy = 0.5 * np.sum(v_E**2, axis=1) - MU_WGS84 / radius
    h_z = r_E[:, 0] * v_E[:, 1] - r_E[:, 1] * v_E[:, 0]
    assert np.abs(energy / energy[0] - 1.0).max() < 1e-10
    assert np.abs(h_z / h_z[0] - 1.0).max() < 1e-10


@pytest.mark.parametrize("formulation", ["spherical", "cartesian"])
def test_jacobi_integral_and_inertial_h_z_conserved_with_j2_and_rotation(formulation: str) -> None:
    """J2 gravity, rotating Earth, no aerodynamics, Earth-fixed state.

    A time-independent potential seen from a uniformly rotating frame has the energy
    integral (Landau & Lifshitz, *Mechanics*, 3rd ed., 1976, sec. 39, eq. 39.13; the
    Jacobi integral of the restricted three-body problem is the same construction)

    .. math:: C = \\tfrac12 |\\mathbf v_E|^2 - U(r, \\delta) - \\tfrac12\\Omega^2(x^2 + y^2)

    and, the zonal field being axially symmetric, the inertial angular momentum about the
    polar axis :math:`h_z = x v_{E,y} - y v_{E,x} + \\Omega (x^2 + y^2)` is conserved too
    (zonal terms do not depend on longitude: no torque about z; Montenbruck & Gill,
    *Satellite Orbits*, 2000, sec. 3.2). Required: 1e-10 relative.
    """
    case = _vacuum_case(_eccentric_inclined_start(),
                        dict(body="wgs84", gravity="j2", rotation_rate=7.292115e-5),
                        formulation, 7000.0)
    system, run = _fly_inert(case)
    assert run.failure is None
    field: GravityField = system.model.gravity
    assert field.j2 > 1e-3 and system.model.rotation_rate > 0
    omega = system.model.rotation_rate
    r_E, v_E = _cartesian_states(formulation, run.states)
    radius = np.linalg.norm(r_E, axis=1)
    lat = np.arcsin(r_E[:, 2] / radius)
    potential = np.array([float(field.potential(r, d)) for r, d in zip(radius, lat, strict=True)])
    rho2 = r_E[:, 0] ** 2 + r_E[:, 1] ** 2
    jacobi = 0.5 * np.sum(v_E**2, axis=1) - potential - 0.5 * omega**2 * rho2
    h_z = r_E[:, 0] * v_E[:, 1] - r_E[:, 1] * v_E[:, 0] + omega * rho2
    assert np.abs(jacobi / jacobi[0] - 1.0).max() < 1e-10
    assert np.abs(h_z / h_z[0] - 1.0).max() < 1e-10
    # and J2 really acts: the two-body energy is NOT conserved in this flight
    v_I2 = np.sum(v_E**2, axis=1) + 2 * omega * (r_E[:, 0] * v_E[:, 1] - r_E[:, 1] * v_E[:, 0]) \
        + omega**2 * rho2
    kepler = 0.5 * v_I2 - MU_WGS84 / radius
    assert np.ptp(kepler) / abs(kepler[0]) > 1e-5


# ------------------------------------------------------------ geostationary equilibrium
GEO_OMEGA = 7.2921159e-5  # rad/s, = 2 pi / 86164.0905 s, the mean sidereal day


def _geostationary_case(formulation: str) -> tuple[PointMassCase, float]:
    r_geo = (MU_WGS84 / GEO_OMEGA**2) ** (1.0 / 3.0)
    case = _vacuum_case(
        dict(altitude=r_geo - R_WGS84, longitude=0.0, latitude=0.0, speed=0.0,
             flight_path_angle=0.0, heading=0.0),
        dict(body="sphere", gravity="point-mass", rotation_rate=GEO_OMEGA),
        formulation, 86164.1)
    return case, r_geo


def test_geostationary_radius_matches_the_published_value() -> None:
    """r_GEO = (mu/Omega^2)^(1/3) = 42,164.17 km for mu = 398600.4418 km^3/s^2 and
    Omega = 7.2921159e-5 rad/s (within 10 m); Curtis (2014), ch. 2, "Circular orbits",
    geostationary example: 42,164 km."""
    _, r_geo = _geostationary_case("cartesian")
    assert abs(r_geo - 42164.17e3) < 10.0
    assert abs(r_geo - 42164e3) < 500.0


def test_body_at_rest_at_geostationary_radius_stays_put_cartesian() -> None:
    """In the rotating frame gravity balances the centrifugal term exactly at r_GEO
    (Curtis 2014, ch. 2, "Circular orbits"): over one sidereal day (86164.1 s) the body
    stays within 1 m of its start and its Earth-relative speed below 1e-6 m/s."""
    case, r_geo = _geostationary_case("cartesian")
    _, run = _fly_inert(case)
    assert run.failure is None
    assert run.times[-1] == pytest.approx(86164.1)
    drift = np.linalg.norm(run.states[:, 0:3] - np.array([r_geo, 0.0, 0.0]), axis=1)
    assert drift.max() < 1.0
    assert np.linalg.norm(run.states[:, 3:6], axis=1).max() < 1e-6


def _spherical_at_rest() -> PointMassCase:
    """The geostationary rest case in the spherical form, built past the schema (which
    refuses a spherical start at rest) to exercise the engine's own guard."""
    case, _ = _geostationary_case("cartesian")
    simulation = case.simulation.model_copy(update={"formulation": "spherical"})
    return case.model_copy(update={"simulation": simulation})


def test_spherical_start_at_rest_is_a_case_error() -> None:
    """A spherical state at rest has no flight-path angle or heading: the case is refused
    at ``initial.speed`` (the key the case-file reader reports) before any run."""
    case, _ = _geostationary_case("cartesian")
    data = case.model_dump()
    data["simulation"]["formulation"] = "spherical"
    with pytest.raises(ValueError, match="undefined at rest"):
        PointMassCase.model_validate(data)


def test_spherical_state_at_zero_speed_fails_with_a_clear_message() -> None:
    """The spherical equations divide by V: at rest they must stop with a message that
    names the cause (speed / singular state), never produce NaN."""
    _, run = _fly_inert(_spherical_at_rest())
    assert run.failure is not None
    assert np.all(np.isfinite(run.states))
    assert "speed" in run.failure or "singular" in run.failure, run.failure


def test_spherical_state_at_zero_speed_stops_without_nan() -> None:
    """Weaker, already true: the run at zero speed stops as a failure without NaN."""
    _, run = _fly_inert(_spherical_at_rest())
    assert run.failure is not None and run.failure.startswith("t = ")
    assert np.all(np.isfinite(run.states))


# ---------------------------------------------------------------- polar singularity
def _polar_case(formulation: str) -> PointMassCase:
    # 120 km, 7.5 km/s, 1 deg down, heading due north from 89.9 deg latitude: over the pole
    # within 1.5 s.
    return _modified(
        _shipped(),
        initial=dict(type="spherical", altitude=120e3, longitude=0.3,
                     latitude=math.radians(89.9), speed=7500.0,
                     flight_path_angle=math.radians(-1.0), heading=0.0),
        simulation=dict(formulation=formulation),
        events=dict(max_time=200.0),
    )


def test_spherical_formulation_stops_over_the_pole_with_a_named_cause() -> None:
    """Seed 001 sec. 2: the spherical state is undetermined above the poles. The run
    must end as a failure naming the singularity, with no NaN anywhere."""
    result = run_point_mass_case(_polar_case("spherical"))
    assert result.failure is not None
    assert "singular" in result.failure and "pole" in result.failure
    assert result.failure.startswith("t = ")
    assert result.trajectory.notna().all().all()
    assert result.trajectory["latitude_deg"].max() <= 90.0
    # it stopped at the pole: about 0.1 deg of latitude = 11 km flown at 7.5 km/s
    t_fail = result.trajectory["time_s"].iloc[-1]
    assert 1.0 < t_fail < 2.0
    assert "failure" in result.summary


def test_cartesian_formulation_flies_over_the_pole() -> None:
    """The Cartesian state has no polar singularity: the run reaches its time limit,
    passes within 0.1 deg of the pole and comes down on the far side (longitude + 180
    deg, heading ~ 180 deg), with no NaN."""
    result = run_point_mass_case(_polar_case("cartesian"))
    assert result.failure is None
    tr = result.trajectory
    assert [e["name"] for e in result.summary["events"]] == ["time_limit"]
    assert tr.notna().all().all()
    assert tr["latitude_deg"].max() > 89.9
    lon0 = tr["longitude_deg"].iloc[0]
    assert abs(_wrap_deg(tr["longitude_deg"].iloc[-1] - lon0 - 180.0)) < 5.0
    assert abs(_wrap_deg(tr["heading_deg"].iloc[-1] - 180.0)) < 5.0
    assert tr["latitude_deg"].iloc[-1] < 85.0


# ------------------------------------------------------ sampling and integrator choice
def test_results_do_not_depend_on_the_output_step() -> None:
    """Issue 2 sec. 6: output step 1 s vs 0.37 s: identical values at the common times
    (every 37 s) to 1e-9 relative and identical event times (1e-9 s)."""
    runs = [run_point_mass_case(_modified(_shipped(), simulation=dict(output_step=step)))
            for step in (1.0, 0.37)]
    a, b = (r.trajectory for r in runs)
    ta, tb = a["time_s"].to_numpy(), b["time_s"].to_numpy()
    ia = np.clip(np.searchsorted(ta, tb - 1e-7), 0, ta.size - 1)
    same = np.abs(ta[ia] - tb) < 1e-9
    assert same.sum() >= 25
    cols = [c for c in a.select_dtypes("number").columns if c != "time_s"]
    va, vb = a[cols].to_numpy()[ia[same]], b[cols].to_numpy()[same]
    scale = np.maximum(np.abs(va), 1e-12)
    assert (np.abs(va - vb) / scale).max() < 1e-9
    ev_a, ev_b = (r.summary["events"] for r in runs)
    assert [e["name"] for e in ev_a] == [e["name"] for e in ev_b]
    for x, y in zip(ev_a, ev_b, strict=True):
        assert abs(x["time_s"] - y["time_s"]) < 1e-9


def test_rk4_agrees_with_dopri5_within_its_truncation_error() -> None:
    """Fixed-step RK4 (h = 0.5 s) against dopri5 at rtol 1e-11 (reference error ~1e-4 m).

    RK4's global error is O(h^4) for a smooth right-hand side, but the tables (angle of
    attack vs Mach, the aerodynamic grid, atmosphere layers) are piecewise linear, so each
    kink crossed adds an O(h^2) local error. The error bound used is the step-halving
    estimate: for any convergence order p >= 1, |y_h - y| <= 2^p/(2^p - 1)|y_h - y_{h/2}|
    <= 2|y_h - y_{h/2}| asymptotically; the check allows 3x that plus the reference's own
    1e-3 relative-to-tolerance floor. Physical bounds as well: altitude within 5 cm,
    speed 5 mm/s, angles 1e-3 deg and the target event within 1 ms.
    """
    def run(**sim):
        return run_point_mass_case(_modified(_shipped(), simulation=sim))

    ref = run(integrator="dopri5", rtol=1e-11, atol=1e-11)
    rk_h = run(integrator="rk4", step=0.5)
    rk_h2 = run(integrator="rk4", step=0.25)
    for r in (ref, rk_h, rk_h2):
        assert r.failure is None
    t_ref = {e["name"]: e["time_s"] for e in ref.summary["events"]}
    t_rk = {e["name"]: e["time_s"] for e in rk_h.summary["events"]}
    assert t_ref.keys() == t_rk.keys()
    for name in t_ref:
        assert abs(t_ref[name] - t_rk[name]) < 1e-3, name
    n = int(min(t_ref.values())) - 1  # common 1-s samples before the first event
    bounds = {"altitude_m": 0.05, "velocity_mps": 0.005, "latitude_deg": 1e-3,
              "longitude_deg": 1e-3, "flight_path_angle_deg": 1e-3, "heading_deg": 1e-3}
    for column, bound in bounds.items():
        y, yh, yh2 = (r.trajectory[column].to_numpy()[:n] for r in (ref, rk_h, rk_h2))
        if column.endswith("_deg"):
            err, halving = np.abs(_wrap_deg(yh - y)), np.abs(_wrap_deg(yh - yh2))
        else:
            err, halving = np.abs(yh - y), np.abs(yh - yh2)
        assert err.max() < bound, (column, err.max())
        assert err.max() <= 3.0 * halving.max() + 1e-3 * bound, (column, err.max(), halving.max())


# ------------------------------------------------------------ vertical flight
def _vertical_dive_case(formulation: str, max_time: float) -> PointMassCase:
    # 20 km, 600 m/s, 85 deg dive, bank 180 deg: the lift (about 0.06 rad/s of turn rate)
    # pushes the flight-path angle through -90 deg within 2 s.
    shipped = _shipped()
    return _modified(
        shipped,
        initial=dict(type="spherical", altitude=20e3, longitude=0.3, latitude=math.radians(10.0),
                     speed=600.0, flight_path_angle=math.radians(-85.0), heading=0.0),
        guidance=dict(angle_of_attack=shipped.guidance.angle_of_attack.model_dump(),
                      bank=dict(start_value=math.pi, end_value=math.pi)),
        simulation=dict(formulation=formulation),
        events=dict(target_altitude=None, max_time=max_time),
    )


def test_spherical_formulation_stops_in_vertical_flight_with_a_named_cause() -> None:
    """Seed 001 sec. 2: the spherical state is undetermined in vertical flight; the run
    must stop as a failure naming it (cos(gamma) -> 0), without NaN."""
    result = run_point_mass_case(_vertical_dive_case("spherical", 100.0))
    assert result.failure is not None and "vertical" in result.failure
    assert result.trajectory.notna().all().all()
    assert result.trajectory["flight_path_angle_deg"].min() >= -90.0


def test_cartesian_vertical_dive_ends_in_bounded_work() -> None:
    """The Cartesian state has no singularity, but its lift direction (built from v x r)
    flips sign through exactly vertical flight; with the lift pushing towards the
    vertical from both sides the right-hand side is discontinuous there. The run must
    still end in bounded work: 8 s of flight in fewer than 20,000 accepted steps (the
    dopri5 step is ~1 s elsewhere), either flying on or stopping with a named cause,
    never NaN."""
    system = build_system(_vertical_dive_case("cartesian", 8.0))
    case = system.case
    x0 = initial_state(case, system.model).state_vector("cartesian")
    steps: list[float] = []

    def budget(t: float) -> None:
        steps.append(t)
        if len(steps) > 20_000 // 64 + 10:  # progress is reported once per 64-step chunk
            raise RuntimeError(f"integration stuck near t = {t:.4f} s "
                               f"({len(steps)} chunks of 64 steps)")

    run = integrate(system.functions, x0, system.nominal_parameters(), case.events.max_time,
                    settings_of(case), progress=budget)
    assert len(run.times) < 20_000
    assert np.all(np.isfinite(run.states))
    if run.failure is not None:
        assert run.failure.startswith("t = ")
