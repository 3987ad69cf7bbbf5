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
from spaceflight.simulate.launcher_reference import simplify
from spaceflight.simulate.point_mass import run_point_mass_case
from spaceflight.simulate.point_mass_build import build_system
from spaceflight.simulate.point_mass_models import build_model

__all__ = [
    "ALTITUDE",
    "MAX_ANGLE_OF_ATTACK",
    "REFERENCE_CASE",
    "START_TIME",
    "AscentSetup",
    "milestones",
    "programme",
    "target_inclination",
    "trajectory",
    "ascent_problem",
    "reference_guess",
    "solve_ascent",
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
_STATES = ("x_E", "y_E", "z_E", "vx_E", "vy_E", "vz_E", "mass")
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
    names = dict(zip(_STATES[:3], r, strict=True)) | dict(zip(_STATES[3:6], v, strict=True))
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
    radius = case_equatorial_radius(dyn["stage_3"]) + ALTITUDE
    orbit = circular_orbit(
        inertial_state(_STATES[:3], _STATES[3:6], 0.0, omega),
        gravity.mu, case_equatorial_radius(dyn["stage_3"]), radius,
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


def case_equatorial_radius(dynamics: PointMassDynamics) -> float:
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


def trajectory(problem: Problem, solution: Solution) -> Any:
    """The optimum's trajectory columns (the dynamics' outputs) at its output points.

    Returns
    -------
    pandas.DataFrame
        The point-mass trajectory columns (``time_s``, ``altitude_m``, ``mach``,
        ``dynamic_pressure_Pa``, ``pitch_deg``, ``yaw_deg``, ...) and ``phase``.
    """
    import pandas as pd

    frames = []
    for ps in solution.phases:
        dyn = problem.phase(ps.name).dynamics
        p = dyn.parameters.nominal.copy()
        for name, value in solution.parameters.items():
            if name in dyn.parameters.names:
                p[dyn.parameters.index(name)] = value
        x = np.array([ps.states[n] for n in dyn.state.names])
        u = np.array([ps.controls[n] for n in dyn.control.names])
        y = dyn.outputs_function().map(ps.times.size)(ps.times.reshape(1, -1), x, u, p)
        frame = pd.DataFrame(np.asarray(y).T, columns=dyn.output_names)
        frames.append(frame.assign(phase=ps.name))
    return pd.concat(frames, ignore_index=True)


def programme(
    solution: Solution, tolerance_deg: float = 0.01
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The optimum as a pitch and yaw programme for the 6-DoF: ``(times [s], pitch [rad],
    yaw [rad])``.

    The vertical rise (pitch and yaw 0 from lift-off to :data:`START_TIME`, the
    reference's hold) and then the optimal controls at the solution's output points; at a
    phase boundary the later phase's value (the step becomes a ramp over one output
    interval, as :func:`~spaceflight.simulate.launcher_reference.reference_programme`
    does), thinned to the polyline within ``tolerance_deg`` of every point
    (:func:`~spaceflight.simulate.launcher_reference.simplify`).
    """
    t = [np.array([0.0])]
    pitch, yaw = [np.array([0.0])], [np.array([0.0])]
    for ps in solution.phases:
        t.append(ps.times)
        pitch.append(ps.controls["pitch"])
        yaw.append(ps.controls["yaw"])
    times, pitches, yaws = np.concatenate(t), np.concatenate(pitch), np.concatenate(yaw)
    keep = np.append(np.diff(times) > 1e-9, True)  # equal times: the later value
    times, pitches, yaws = times[keep], pitches[keep], yaws[keep]
    nodes = simplify(times, np.degrees(np.column_stack([pitches, yaws])), tolerance_deg)
    return times[nodes], pitches[nodes], yaws[nodes]


def _inertial_speed(problem: Problem, solution: Solution) -> float:
    ps = solution.phase("stage_3")
    omega = problem.phase("stage_3").dynamics.model.rotation_rate
    r = np.array([ps.states[n][-1] for n in _STATES[:3]])
    v = np.array([ps.states[n][-1] for n in _STATES[3:6]])
    return float(np.linalg.norm(v + np.cross([0.0, 0.0, omega], r)))


def milestones(problem: Problem, solution: Solution) -> dict[str, Any]:
    """MaxQ, each phase's end (time, altitude, speed, Mach, pitch) and the injection.

    Figures at the transcription's output points (MaxQ: the largest sample).
    """
    tr = trajectory(problem, solution)
    i = int(tr["dynamic_pressure_Pa"].idxmax())
    out: dict[str, Any] = {
        "max_q_Pa": float(tr["dynamic_pressure_Pa"][i]),
        "max_q_time_s": float(tr["time_s"][i]),
        "max_q_altitude_m": float(tr["altitude_m"][i]),
        "max_q_mach": float(tr["mach"][i]),
        "max_angle_of_attack_burns_1_2_deg": float(
            tr[tr["phase"].isin(("stage_1", "stage_2"))]["angle_of_attack_deg"].abs().max()
        ),
        "max_abs_yaw_deg": float(tr["yaw_deg"].abs().max()),
    }
    for name, _ in PHASES:
        end = tr[tr["phase"] == name].iloc[-1]
        out[f"{name}_end"] = {
            "time_s": float(end["time_s"]),
            "altitude_m": float(end["altitude_m"]),
            "velocity_mps": float(end["velocity_mps"]),
            "mach": float(end["mach"]),
            "flight_path_angle_deg": float(end["flight_path_angle_deg"]),
            "pitch_deg": float(end["pitch_deg"]),
        }
    coast = tr[tr["phase"] == "coast"]
    out["coast_peak_altitude_m"] = float(coast["altitude_m"].max())
    out["injection_inertial_speed_mps"] = _inertial_speed(problem, solution)
    return out


def summary(problem: Problem, solution: Solution) -> dict[str, Any]:
    """The optimum's figures: the specific impulse, the phases' ends, the mismatch."""
    k = solution.parameters["specific_impulse_scale"]
    resim = solution.resimulation
    return {
        "status": solution.status,
        "success": solution.success,
        "iterations": solution.iterations,
        "specific_impulse_scale": k,
        "specific_impulse_s": REFERENCE_ISP * k,
        "coast_duration_s": solution.phase("coast").end_time - solution.phase("coast").start_time,
        "injection_time_s": solution.phase("stage_3").end_time,
        "max_violation": solution.max_violation,
        "resimulation": None if resim is None else {
            "failure": resim.failure,
            "max_position_error_m": resim.max_position_error_m,
            "max_velocity_error_mps": resim.max_velocity_error_mps,
        },
        "build_time_s": solution.build_time_s,
        "solve_time_s": solution.solve_time_s,
        "milestones": milestones(problem, solution),
    }  # fmt: skip
