"""The Scott launcher's optimal ascent to a 300 km circular orbit (seed 004, issue 8 item 6).

The second reference of the 6-DoF launcher: the 3-DoF point mass of the vehicle that the
reference case ``scott-launcher-reference`` flies (the :class:`~spaceflight.dynamics.
point_mass.PointMassDynamics` its phases build, :func:`~spaceflight.simulate.
point_mass_build.build_system`, steered by the body axis's pitch and yaw in the pad's
launch frame), posed as a four-phase problem of :mod:`spaceflight.optimize.ocp`:

``stage_1``
    from the end of the reference's vertical rise (its state at :data:`START_TIME`) to
    stage-1 burnout (Table 1: 80 s after lift-off);
``stage_2``
    the second-stage burn (73 s), after the 1,500 kg first-stage drop;
``coast``
    configuration 3 unpowered, after the 1,000 kg second-stage drop; duration free;
``stage_3``
    the third-stage burn (100 s), ending on the 300 km circular orbit (radius
    :math:`R_e` + 300 km, zero radial speed, circular speed;
    :func:`~spaceflight.optimize.ocp.boundary.circular_orbit`) in the plane of the
    launch azimuth (:func:`target_inclination`).

The controls are the pitch and the yaw; the solid motors burn at full throttle, their
Table 1 propellant in their Table 1 burn time (each burn phase's fixed duration is the
motor's burn window, so the motor is built without its burn-time switch). Table 1's
masses with the stand-in vacuum specific impulse of 270 s cannot reach the orbit
(``docs/validation/launcher-reference.md``), so the static parameter
``specific_impulse_scale`` :math:`k_I` (the model parameter of :func:`~spaceflight.
dynamics.point_mass_model.propulsive_force`: every stage's thrust at unchanged mass flow)
is minimised subject to reaching it: :math:`I_{sp} = 270\\,k_I` s is the smallest
specific impulse, the same on every stage, with which Table 1 reaches the orbit.

The angle of attack is bounded in the two atmospheric burns (:data:`MAX_ANGLE_OF_ATTACK`,
a stand-in of the load limit a launcher's trajectory design holds; the seed gives none).

Its figures and the 6-DoF programme: :mod:`spaceflight.optimize.launcher_ascent_report`.
Run ``python tools/launcher_ascent.py [--json PATH]`` (it reads the reference case
file and calls :func:`solve_ascent`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.dynamics.point_mass import PointMassDynamics
from spaceflight.frames.spherical import spherical_to_earth_fixed
from spaceflight.optimize.ocp import (
    Constraint,
    Link,
    Mayer,
    Objective,
    Phase,
    PhaseSolution,
    Problem,
    Radau,
    Solution,
    SolverOptions,
    solve,
)
from spaceflight.optimize.ocp.boundary import circular_orbit, inertial_state
from spaceflight.simulate.point_mass import run_point_mass_case
from spaceflight.simulate.point_mass_build import build_system
from spaceflight.simulate.point_mass_models import build_model

__all__ = [
    "ALTITUDE",
    "MAX_ANGLE_OF_ATTACK",
    "PHASES",
    "REFERENCE_CASE",
    "REFERENCE_ISP",
    "STATES",
    "START_TIME",
    "AscentSetup",
    "ascent_problem",
    "reference_guess",
    "setup",
    "solve_ascent",
    "target_inclination",
]

#: the 3-DoF reference case whose vehicle is flown
REFERENCE_CASE = "scott-launcher-reference"
#: the target orbit's altitude above the equatorial radius [m] (seed 004: 300 km)
ALTITUDE = 300e3
#: start of the optimised flight [s]: inside the reference's vertical rise (0-4.3 s), at
#: 20 m/s (the pad's state at rest has no direction of flight to differentiate)
START_TIME = 4.0
#: bound of the angle of attack in the stage-1 and stage-2 burns [rad] (a stand-in)
MAX_ANGLE_OF_ATTACK = math.radians(5.0)
#: the vacuum specific impulse of every stand-in motor of the reference case [s]
REFERENCE_ISP = 270.0
#: the Cartesian point-mass state, Earth-fixed
STATES = ("x_E", "y_E", "z_E", "vx_E", "vy_E", "vz_E", "mass")
_SCALES = {
    "x_E": 1e5, "y_E": 1e5, "z_E": 1e5, "vx_E": 1e3, "vy_E": 1e3, "vz_E": 1e3, "mass": 1e4,
    "pitch": 1.0, "yaw": 0.1, "throttle": 1.0,
}  # fmt: skip
#: (optimisation phase, reference-case phase)
PHASES = (("stage_1", "stage-1"), ("stage_2", "stage-2"), ("coast", "pointing"),
          ("stage_3", "stage-3"))  # fmt: skip


@dataclass(frozen=True)
class AscentSetup:
    """The reference case, its phases' dynamics and the reference run (the first guess).

    Attributes
    ----------
    case : PointMassCase
        ``scott-launcher-reference``, validated.
    dynamics : dict of str to PointMassDynamics
        By optimisation phase name; burns without their motor's burn-time switch.
    trajectory : pandas.DataFrame
        The reference run's trajectory (Table 2 laws).
    """

    case: Any
    dynamics: dict[str, PointMassDynamics]
    trajectory: Any


def _dynamics(case: Any, phase_name: str) -> PointMassDynamics:
    """The phase's dynamics as the reference builds them, the motor without its switch."""
    spec = next(p for p in case.phases if p.name == phase_name)
    system = build_system(case, spec)
    vehicle = case.vehicle_of(spec)
    if vehicle.propulsion is not None and vehicle.propulsion.burn_time is not None:
        propulsion = vehicle.propulsion.model_copy(update={"burn_time": None})
        model = build_model(case, vehicle.model_copy(update={"propulsion": propulsion}))
    else:
        model = system.model
    d = system.dynamics
    return PointMassDynamics(model, d.formulation, steering=d.steering, pad=d.pad)


def setup(case: Any) -> AscentSetup:
    """Build the reference case's phases' dynamics and run it once.

    Parameters
    ----------
    case : PointMassCase
        :data:`REFERENCE_CASE`, validated (read by :func:`spaceflight.api.load_case`).

    Raises
    ------
    RuntimeError
        When the reference run fails.
    """
    dynamics = {name: _dynamics(case, ref) for name, ref in PHASES}
    result = run_point_mass_case(case)
    if result.failure is not None:
        raise RuntimeError(f"the reference case {case.name!r} failed: {result.failure}")
    return AscentSetup(case, dynamics, result.trajectory)


def _earth_fixed(rows: Any) -> dict[str, np.ndarray]:
    """Cartesian Earth-fixed states of trajectory rows (geocentric columns)."""
    d = math.pi / 180.0
    columns = ("radius_m", "longitude_deg", "latitude_deg", "velocity_mps",
               "flight_path_angle_deg", "heading_deg")  # fmt: skip
    factors = (1.0, d, d, 1.0, d, d)
    values = rows[list(columns)].to_numpy(dtype=float) * np.array(factors)
    pairs = [spherical_to_earth_fixed(*row) for row in values]
    r = np.array([np.asarray(p[0], dtype=float).ravel() for p in pairs]).T
    v = np.array([np.asarray(p[1], dtype=float).ravel() for p in pairs]).T
    names = dict(zip(STATES[:3], r, strict=True)) | dict(zip(STATES[3:6], v, strict=True))
    return names | {"mass": rows["mass_kg"].to_numpy(dtype=float)}


def reference_guess(setup: AscentSetup, scale: float) -> Solution:
    """The reference run (Table 2 laws) cut into the four phases, as a first guess."""
    tr = setup.trajectory
    phases = []
    for name, ref in PHASES:
        rows = tr[(tr["phase"] == ref) & (tr["time_s"] >= START_TIME)].drop_duplicates("time_s")
        t = rows["time_s"].to_numpy(dtype=float)
        controls = {
            "pitch": np.radians(rows["pitch_deg"].to_numpy(dtype=float)),
            "yaw": np.radians(rows["yaw_deg"].to_numpy(dtype=float)),
            "throttle": np.ones_like(t),
        }
        phases.append(PhaseSolution(name, t, _earth_fixed(rows), controls, (), t[0], t[-1]))
    return Solution("reference", tuple(phases), {"specific_impulse_scale": scale}, 0.0,
                    "guess", False, 0, {}, 0.0, 0.0)  # fmt: skip


def _burn_time(case: Any, ref: str) -> float:
    spec = next(p for p in case.phases if p.name == ref)
    return float(case.vehicle_of(spec).propulsion.burn_time)


def _alpha_row() -> Constraint:
    return Constraint(
        "angle_of_attack",
        lambda q: q["angle_of_attack_deg"] * (math.pi / 180.0),
        -MAX_ANGLE_OF_ATTACK,
        MAX_ANGLE_OF_ATTACK,
        0.1,
    )


def ascent_problem(setup: AscentSetup, segments: int = 8, degree: int = 3) -> Problem:
    """The four-phase problem: minimise ``specific_impulse_scale``, reach the orbit.

    Parameters
    ----------
    setup : AscentSetup
    segments, degree : int
        Legendre-Gauss-Radau collocation of each phase.

    Returns
    -------
    Problem
    """
    case, dyn, tr = setup.case, setup.dynamics, setup.trajectory
    start = tr[tr["time_s"] >= START_TIME - 1e-9].iloc[[0]]
    x0 = {k: float(v[0]) for k, v in _earth_fixed(start).items()}
    t0 = float(start["time_s"].iloc[0])
    stage1_end = _burn_time(case, "stage-1")
    gravity = dyn["stage_3"].model.gravity
    omega = dyn["stage_3"].model.rotation_rate
    radius = _equatorial_radius(dyn["stage_3"]) + ALTITUDE
    orbit = circular_orbit(
        inertial_state(STATES[:3], STATES[3:6], 0.0, omega),
        gravity.mu, _equatorial_radius(dyn["stage_3"]), radius,
        target_inclination(dyn["stage_3"].pad), key="orbit",
    )  # fmt: skip
    steering = {"pitch": (-math.pi, 0.2), "yaw": (-0.5, 0.5)}
    burn = steering | {"throttle": (1.0, 1.0)}
    method = Radau(segments, degree)
    common = {"scales": {k: v for k, v in _SCALES.items()}, "method": method}
    phases = (
        Phase("stage_1", dyn["stage_1"], stage1_end - t0, initial=x0, start_time=t0,
              bounds=burn, path=(_alpha_row(),), **common),
        Phase("stage_2", dyn["stage_2"], _burn_time(case, "stage-2"), bounds=burn,
              path=(_alpha_row(),), **common),
        Phase("coast", dyn["coast"], (1.0, 600.0), bounds=steering | {"throttle": (0.0, 0.0)},
              **common),
        Phase("stage_3", dyn["stage_3"], _burn_time(case, "stage-3"), bounds=burn,
              final_constraints=orbit, **common),
    )  # fmt: skip
    drops = _drops(case)
    links = (
        Link("stage_1", "stage_2", {"mass": -drops["stage-1"]}),
        Link("stage_2", "coast", {"mass": -drops["stage-2"]}),
        Link("coast", "stage_3"),
    )
    parameters = Layout([Variable("specific_impulse_scale", "1", 0.1, 0.5, 3.0, 1.2)])
    objective = Objective((Mayer("stage_3", "specific_impulse_scale"),), "minimize", 1.0)
    return Problem(phases, objective, parameters, links, "scott_launcher_ascent")


def target_inclination(pad: tuple[float, float, float]) -> float:
    """Inclination [rad] of the orbit plane through the pad at the launch azimuth.

    .. math:: \\cos i = \\cos\\varphi \\sin A

    (Napier's rule on the right spherical triangle of the ground track, the equator and
    the pad's meridian, with the pad's geodetic latitude :math:`\\varphi` and the azimuth
    :math:`A` taken as the inertial one): the seed's 28 deg from Alcantara gives 62.0 deg.
    """
    latitude, _, azimuth = pad
    return math.acos(math.cos(latitude) * math.sin(azimuth))


def _equatorial_radius(dynamics: PointMassDynamics) -> float:
    """The equatorial radius [m] of the dynamics' spheroid (the orbit's altitude datum)."""
    return float(dynamics.model.shape.equatorial_radius)


def _drops(case: Any) -> dict[str, float]:
    """The mass dropped at each stage separation [kg] (the case's ``jump.drop_mass``)."""
    drops = {}
    for phase in case.phases:
        for event in phase.events:
            if event.jump is not None and event.jump.drop_mass and event.spawn is not None:
                drops[phase.name] = float(event.jump.drop_mass)
    return drops


def solve_ascent(
    case: Any, segments: int = 8, degree: int = 3, options: SolverOptions | None = None
) -> tuple[Problem, Solution]:
    """Build, guess from the reference run and solve the ascent (re-simulated by the engine).

    Parameters
    ----------
    case : PointMassCase
        The reference case (:data:`REFERENCE_CASE`), validated.
    segments, degree : int
        Radau collocation of each phase.
    options : SolverOptions, optional
        Default: tolerance 1e-7, 500 iterations, re-simulation on.
    """
    s = setup(case)
    problem = ascent_problem(s, segments, degree)
    opts = options or SolverOptions(tolerance=1e-7, constraint_tolerance=1e-7, max_iterations=500)
    return problem, solve(problem, reference_guess(s, 1.2), opts)
