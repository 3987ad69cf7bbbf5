"""An ``optimize`` case (:class:`~spaceflight.mission.optimize_case.OptimizeCase`) as a
:class:`~spaceflight.optimize.ocp.problem.Problem`.

Each phase flies the model its ``model`` key names (:func:`spaceflight.mission.ssto.
ssto_dynamics`, spherical point mass: the very ``rhs`` the simulator integrates). The
mapping, key by key:

* ``parameters.initial_mass`` -> static parameter ``initial_mass`` [kg] and the first
  phase's initial row ``mass - initial_mass = 0``; ``parameters.force_scale`` -> static
  parameter ``force_scale``, which the dynamics' parameter of that name takes;
* ``initial`` / ``final`` / ``bounds`` of states and controls -> the phase's fixed values
  and bounds; of ``altitude`` (geodetic, not a state) -> boundary and path rows;
* ``path`` / ``final_rows`` -> named :class:`~spaceflight.optimize.ocp.problem.Constraint`
  s over the formula (:mod:`spaceflight.mission.expression`);
* ``links`` -> :class:`~spaceflight.optimize.ocp.problem.Link` s with their jumps
  (default: continuity from each phase to the next); the switching times are free;
* ``durations`` -> :class:`~spaceflight.optimize.ocp.problem.DurationLimit` s;
* ``orbit`` -> :func:`~spaceflight.optimize.ocp.boundary.circular_orbit` of radius
  ``equatorial radius + altitude`` from the Earth-fixed state, with the inclination or
  the sun-synchronous inclination (:func:`~spaceflight.optimize.ocp.boundary.
  sun_synchronous_inclination`, J2 of the phase's gravity);
* ``objective`` -> a :class:`~spaceflight.optimize.ocp.problem.Mayer` term.

Formulas read the names a phase's point declares (states, controls, signals such as
``altitude`` and ``mach``, trajectory columns such as ``wall_temperature_K``, static
parameters, ``time``) plus ``dry_mass``: the SSTO sizing law of seed 003 sec. IV.I
(:func:`spaceflight.vehicle.ssto.dry_mass`) of ``initial_mass``. A name that is not
declared is a :class:`~spaceflight.optimize.ocp.errors.ProblemError` naming the key path.
"""

from __future__ import annotations

import math
from typing import Any

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.frames.earth import earth_fixed_to_inertial
from spaceflight.frames.spherical import spherical_to_earth_fixed
from spaceflight.mission.expression import evaluate_expression, expression_names
from spaceflight.mission.optimize_case import (
    EQUATORIAL_RADIUS,
    OptimizeCase,
    PhaseSpec,
    RowSpec,
)
from spaceflight.mission.ssto import EARTH_ROTATION_RATE, ssto_dynamics
from spaceflight.optimize.ocp.boundary import circular_orbit, sun_synchronous_inclination
from spaceflight.optimize.ocp.errors import ProblemError
from spaceflight.optimize.ocp.functions import phase_point
from spaceflight.optimize.ocp.problem import (
    Constraint,
    DurationLimit,
    HermiteSimpson,
    Link,
    Mayer,
    MultipleShooting,
    Objective,
    Phase,
    Problem,
    Radau,
)
from spaceflight.vehicle.ssto import dry_mass

__all__ = ["SCALES", "build_problem", "case_dynamics"]

#: Typical magnitudes of the spherical point-mass states and controls (NLP scaling), SI.
SCALES: dict[str, float] = {
    "radius": 1e5,
    "longitude": 0.1,
    "latitude": 0.1,
    "speed": 1e3,
    "flight_path_angle": 0.1,
    "heading": 0.1,
    "mass": 1e4,
    "angle_of_attack": 0.1,
    "bank_angle": 0.1,
    "throttle": 1.0,
}
_POLAR_RADIUS = 6356752.3142  # WGS-84 [m]: the lowest surface radius


def case_dynamics(spec: PhaseSpec) -> Any:
    """The dynamics of a phase (spherical point mass of the SSTO study's ``model``)."""
    return ssto_dynamics(spec.model)


def _pair(value: Any) -> tuple[float, float]:
    return (value[0], value[1]) if isinstance(value, list) else (value, value)


def _method(spec: PhaseSpec) -> Any:
    t = spec.transcription
    if t.method == "multiple-shooting":
        return MultipleShooting(
            t.segments, t.nodes, steps=t.steps, free_segments=t.free_segments, compact=t.compact
        )
    if t.method == "radau":
        return Radau(t.segments, t.degree)
    return HermiteSimpson(t.segments)


def _namespace(point: Any) -> Any:
    if "initial_mass" in point:
        point = dict(point, dry_mass=dry_mass(point["initial_mass"]))
    return point


def _row(row: RowSpec) -> Constraint:
    lower = -math.inf if row.lower is None else row.lower
    upper = math.inf if row.upper is None else row.upper
    text = row.expression
    return Constraint(
        row.label, lambda q: evaluate_expression(text, _namespace(q)), lower, upper, row.scale
    )


def _altitude_row(name: str, bound: tuple[float, float]) -> Constraint:
    return Constraint(name, "altitude", bound[0], bound[1], 1e4)


def _state(point: Any) -> tuple[Any, Any]:
    r_E, v_E = spherical_to_earth_fixed(
        point["radius"], point["longitude"], point["latitude"], point["speed"],
        point["flight_path_angle"], point["heading"],
    )  # fmt: skip
    return earth_fixed_to_inertial(r_E, v_E, point["time"], 0.0, EARTH_ROTATION_RATE)


def _guess(spec: PhaseSpec) -> dict[str, tuple[float, float]]:
    """The phase's guess; the radius from the altitude (guessed, fixed at the start, or
    the middle of its bounds) when the radius is not guessed."""
    given = spec.guess.given()
    guess = {k: (v[0], v[1]) for k, v in given.items() if k != "altitude"}
    if "radius" in given:
        return guess
    initial, bounds = spec.initial.given(), spec.bounds.given()
    if "altitude" in given:
        heights = tuple(given["altitude"])
    elif "altitude" in initial:
        heights = (_pair(initial["altitude"])[0],) * 2
    elif "altitude" in bounds:
        heights = (0.5 * sum(_pair(bounds["altitude"])),) * 2
    else:
        return guess
    lat = guess.get("latitude")
    if lat is None and "latitude" in initial:
        lat = (float(sum(_pair(initial["latitude"]))) / 2,) * 2
    lat = lat or (math.radians(45.0),) * 2
    guess["radius"] = (_surface(lat[0]) + heights[0], _surface(lat[1]) + heights[1])
    return guess


def _surface(latitude: float) -> float:
    a, b = EQUATORIAL_RADIUS, _POLAR_RADIUS
    return a * b / math.hypot(b * math.cos(latitude), a * math.sin(latitude))


def _orbit_rows(case: OptimizeCase, dynamics: Any) -> tuple[Constraint, ...]:
    orbit = case.optimize.orbit
    if orbit is None:
        return ()
    gravity = dynamics.model.gravity
    radius = EQUATORIAL_RADIUS + orbit.altitude
    inclination = orbit.inclination
    if inclination == "sun-synchronous":
        inclination = sun_synchronous_inclination(
            radius, 0.0, gravity.mu, gravity.j2, gravity.equatorial_radius,
            key="optimize.orbit",
        )  # fmt: skip
    return circular_orbit(_state, gravity.mu, EQUATORIAL_RADIUS, radius, inclination, key="orbit")


def _phase(case: OptimizeCase, index: int, spec: PhaseSpec) -> Phase:
    dynamics = case_dynamics(spec)
    initial, final = spec.initial.given(), spec.final.given()
    bounds = {k: _pair(v) for k, v in spec.bounds.given().items() if k != "altitude"}
    path = [_row(r) for r in spec.path]
    starts, ends = [], [_row(r) for r in spec.final_rows]
    if "altitude" in spec.bounds.given():
        lo, hi = _pair(spec.bounds.altitude)
        path.append(_altitude_row("altitude", (lo, hi)))
        bounds.setdefault("radius", (_POLAR_RADIUS + lo - 1e3, EQUATORIAL_RADIUS + hi + 1e3))
    if "altitude" in initial:
        starts.append(_altitude_row("altitude", _pair(initial.pop("altitude"))))
    if "altitude" in final:
        ends.append(_altitude_row("altitude", _pair(final.pop("altitude"))))
    if index == 0 and case.optimize.parameters.initial_mass is not None:
        starts.append(
            Constraint("initial_mass", lambda q: q["mass"] - q["initial_mass"], 0, 0, 1e4)
        )
    if spec is case.optimize.phase_named(case.optimize.orbit and case.optimize.orbit.phase):
        ends.extend(_orbit_rows(case, dynamics))
    lo, hi = _pair(spec.duration)
    return Phase(
        spec.name,
        dynamics,
        duration=(lo, hi),
        initial={k: _pair(v) for k, v in initial.items()},
        final={k: _pair(v) for k, v in final.items()},
        bounds=bounds,
        scales={k: v for k, v in SCALES.items()
                if k in dynamics.state.names or k in dynamics.control.names},
        path=tuple(path),
        initial_constraints=tuple(starts),
        final_constraints=tuple(ends),
        method=_method(spec),
        guess=_guess(spec),
        duration_guess=spec.duration_guess,
    )  # fmt: skip


def _parameters(case: OptimizeCase) -> Layout:
    spec = case.optimize.parameters
    variables = []
    if spec.initial_mass is not None:
        lo, hi = spec.initial_mass.bounds
        guess = spec.initial_mass.guess if spec.initial_mass.guess is not None else 0.5 * (lo + hi)
        variables.append(Variable("initial_mass", "kg", max(abs(guess), 1.0), lo, hi, guess))
    if spec.force_scale is not None:
        lo, hi = spec.force_scale.bounds
        guess = spec.force_scale.guess if spec.force_scale.guess is not None else 0.5 * (lo + hi)
        variables.append(Variable("force_scale", "1", 1.0, lo, hi, guess))
    return Layout(variables)


def _check_names(problem: Problem, case: OptimizeCase) -> None:
    """Every formula reads only names its phase declares (key path in the error)."""
    issues = []
    section = case.optimize
    for i, (phase, spec) in enumerate(zip(problem.phases, section.phases, strict=True)):
        _, point = phase_point(phase, problem)
        names = set(_namespace(point)) - {"_xdot"}
        rows = [(f"optimize.phases[{i}].path[{k}].expression", r) for k, r in enumerate(spec.path)]
        rows += [
            (f"optimize.phases[{i}].final_rows[{k}].expression", r)
            for k, r in enumerate(spec.final_rows)
        ]
        if section.phase_named(section.objective.phase) is spec:
            rows.append(("optimize.objective.expression", section.objective))
        for key, row in rows:
            for name in sorted(expression_names(row.expression) - names):
                allowed = ", ".join(sorted(n for n in names if not n.endswith("_deg")))
                issues.append((key, name, f"a name the phase declares: {allowed}"))
    if issues:
        raise ProblemError.from_issues(issues)


def build_problem(case: OptimizeCase) -> Problem:
    """The :class:`Problem` of an ``optimize`` case.

    Raises
    ------
    ProblemError
        A formula reads an undeclared name, or the target orbit cannot be reached
        (no sun-synchronous inclination), naming the key path.
    """
    section = case.optimize
    phases = tuple(_phase(case, i, spec) for i, spec in enumerate(section.phases))
    links = None
    if section.links is not None:
        links = tuple(
            Link(link.source, link.target, {k: _pair(v) for k, v in link.jumps.given().items()})
            for link in section.links
        )
    objective = section.objective
    phase = section.phase_named(objective.phase).name
    text = objective.expression
    problem = Problem(
        phases,
        Objective(
            (Mayer(phase, lambda q: evaluate_expression(text, _namespace(q)), objective.at),),
            objective.sense,
            objective.scale,
        ),
        _parameters(case),
        links,
        case.name.replace("-", "_"),
        tuple(
            DurationLimit(d.name, tuple(d.phases), _pair(d.duration)) for d in section.durations
        ),
    )
    _check_names(problem, case)
    return problem
