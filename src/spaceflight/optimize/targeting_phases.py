"""Targeting a mission of phases on the optimal-control layer.

The phases the nominal flight flew become the phases of one
:class:`~spaceflight.optimize.ocp.Problem`, each the case's closed loop of that phase
(:class:`~spaceflight.optimize.ocp.closed_loop.StartBoundDynamics`, no controls) with
the free law parameters as the problem's static parameters:

* the values a phase sets when it begins (its start time and mass, the engine's
  ignition time) are carried as constant states bound to the phase's start by initial
  constraints, so that switching times are free;
* the event that ended phase :math:`k` in the nominal flight is a final constraint
  :math:`e_k(t_k + T_k, x) = 0` of that phase, and its jump is the link to the next
  (``drop_mass`` a fixed jump, ``mass`` and ``set`` a free jump with the value as the next
  phase's initial condition);
* each phase has its own free duration (0.5 to 3 times the nominal one), multiple
  shooting with the one RK4 step, and the case's path constraints of that phase;
* the last phase ends on the target altitude and Mach.

Free keys are the case's top-level keys; a phase that replaces their section is refused.
Discrete modes (bank reversals) keep their nominal values in the NLP; the re-simulation
flies them.

References
----------
Betts, J. T., *Practical Methods for Optimal Control and Estimation Using Nonlinear
Programming*, 2nd ed., SIAM 2010, sec. 4.1 (phases and linkage), sec. 3.7 (multiple
shooting); Waechter & Biegler, Math. Program. 106 (2006) 25-57 (IPOPT).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from spaceflight.dynamics.layout import Layout
from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PhaseSpec, PointMassCase
from spaceflight.mission.quantity import FieldError
from spaceflight.optimize.ocp import (
    Constraint,
    Link,
    Mayer,
    MultipleShooting,
    Objective,
    Phase,
    PhaseSolution,
    Problem,
    Solution,
    SolverOptions,
    solve,
)
from spaceflight.optimize.ocp.closed_loop import StartBoundDynamics
from spaceflight.optimize.targeting_common import (
    CONSTRAINT_COLUMNS,
    STATE_SCALES,
    TARGETING_IPOPT,
    TargetingResult,
    finish,
    with_parameters,
)
from spaceflight.simulate.mission import PointMassMission, fly
from spaceflight.simulate.phased import PhaseRun

#: shooting segments over the whole flight, shared among the phases by duration
SEGMENTS = 20


def target_phases(
    case: PointMassCase,
    raw: dict[str, Any] | None,
    free: list[str],
    node_step: float,
    constraint_margin: float,
    max_iter: int,
) -> TargetingResult:
    """Solve for the free guidance parameters of a mission of phases.

    .. math::

        \\min_{p_f, T_k} \\sum_i \\Big(\\frac{p_{f,i} - p_{f,i}^0}{s_i}\\Big)^2
        \\quad\\text{s.t.}\\quad h(t_f) = h^*,\\; M(t_f) = M^*,\\;
        e_k(t_k + T_k) = 0,\\; g_j(t) \\le (1 - \\epsilon) g_j^{max}

    Parameters
    ----------
    case : PointMassCase
        A case with ``[[phases]]``, ``events.target_altitude`` and ``events.target_mach``.
    raw : dict or None
        The raw case-file dictionary, to return a targeted copy.
    free : list of str
        Key paths of the free parameters (top-level case keys).
    node_step : float
        Nominal RK4 step, [s].
    constraint_margin : float
        Relative margin on path constraints, [-].
    max_iter : int
        IPOPT iteration limit.

    Returns
    -------
    TargetingResult
        ``info["phases"]`` names the phases targeted through.
    """
    base = with_parameters(case, {})
    first = PointMassMission(base).build(base.phase_specs()[0].name)
    x0 = initial_state(base, first.model).state_vector(base.simulation.formulation)
    flight = fly(base, x0)
    if flight.failure is not None:
        raise ValueError(f"the nominal flight fails ({flight.failure}): nothing to target from")
    chain = flight.phases
    _check_free_keys(base, free, [run.system.phase for run in chain])
    declared = _declared(chain)
    unknown = [n for n in free if n not in declared]
    if unknown:
        raise ValueError(
            f"targeting.free names {unknown}; this case's parameters are {list(declared.names)}"
        )
    p0 = _free_values(chain, free, declared)
    spec = case.targeting
    params = Layout(
        dataclasses.replace(
            declared.variable(n),
            lower=spec.lower[i] if spec and spec.lower else declared.variable(n).lower,
            upper=spec.upper[i] if spec and spec.upper else declared.variable(n).upper,
            nominal=p0[n],
        )
        for i, n in enumerate(free)
    )
    phases, guesses, links = _phases(base, chain, x0, node_step, constraint_margin)
    scale = {v.name: v.scale for v in params.variables}
    objective = Objective(
        (Mayer(phases[-1].name, lambda q: sum(((q[n] - p0[n]) / scale[n]) ** 2 for n in free)),)
    )
    problem = Problem(tuple(phases), objective, parameters=params, links=tuple(links))
    guess = Solution("targeting", tuple(guesses), p0, 0.0, "guess", False, 0, {}, 0.0, 0.0)
    solution = solve(
        problem,
        guess,
        SolverOptions(
            max_iterations=max_iter, compile=True, expand=False, resimulate=False,
            ipopt=TARGETING_IPOPT,
        ),
    )  # fmt: skip
    values = dict(solution.parameters)
    last, dyn = solution.phases[-1], phases[-1].dynamics
    y_final = _final_outputs(dyn, last, values)
    return finish(
        case,
        raw,
        values,
        {v.name: v.unit for v in params.variables},
        solution.success,
        {
            "altitude_m": y_final["altitude_m"] - case.events.target_altitude,
            "mach": y_final["mach"] - case.events.target_mach,
            "final_time_s": last.end_time,
        },
        solution.iterations,
        solution.solve_time_s,
        solution.status,
        {
            "nodes": sum(len(p.times) - 1 for p in solution.phases),
            "node_step_s": last.end_time / sum(len(p.times) - 1 for p in solution.phases),
            "free": free,
            "phases": [run.name for run in chain],
            "build_time_s": solution.build_time_s,
            "violations": solution.violations,
        },
    )


def _phases(
    case: PointMassCase,
    chain: list[PhaseRun],
    x0: np.ndarray,
    node_step: float,
    margin: float,
) -> tuple[list[Phase], list[PhaseSolution], list[Link]]:
    """The problem's phases, their guesses (the nominal flight) and their links."""
    total = sum(float(run.run.times[-1] - run.run.times[0]) for run in chain)
    names = _unique([run.name for run in chain])
    phases: list[Phase] = []
    guesses: list[PhaseSolution] = []
    links: list[Link] = []
    arriving: dict[str, float] = dict(zip(chain[0].system.state.names, map(float, x0), strict=True))
    for k, (run, name) in enumerate(zip(chain, names, strict=True)):
        system = run.system
        layout = system.closed_loop.vector_layout
        start_values = system.start_values(0.0, {"mass": 0.0})
        bound = [n for n in start_values if n in layout]
        dyn = StartBoundDynamics(system.closed_loop, bound, name, run.run.parameters[0])
        t0, t1 = float(run.run.times[0]), float(run.run.times[-1])
        duration = t1 - t0
        starts = tuple(
            Constraint(
                f"start.{n}",
                lambda q, n=n, system=system: q[n] - system.start_values(q["time"], q)[n],
                0.0, 0.0, _scale(dyn.state.variable(n).unit),
            )
            for n in bound
        )  # fmt: skip
        limits = case.constraints_of(system.phase)
        path = tuple(
            Constraint(c, column, upper=(1.0 - margin) * limit, scale=limit)
            for c, column in CONSTRAINT_COLUMNS.items()
            if (limit := getattr(limits, c)) is not None
        )
        if k == len(chain) - 1:
            events = case.events
            final = (
                Constraint("altitude", "altitude_m", events.target_altitude,
                           events.target_altitude, 1e3),
                Constraint("mach", "mach", events.target_mach, events.target_mach, 0.1),
            )  # fmt: skip
        else:
            ended = run.run.events[-1].name
            index = [e.name for e in system.closed_loop.system.event_specs].index(ended)
            final = (
                Constraint(
                    f"event.{ended}", lambda q, dyn=dyn, index=index: dyn.event(q, index), 0.0, 0.0
                ),
            )
        segments = max(2, round(SEGMENTS * duration / total))
        phases.append(
            Phase(
                name,
                dyn,
                duration=(0.5 * duration, 3.0 * duration),
                initial=arriving,
                scales={v.name: _scale(v.unit) for v in dyn.state.variables},
                path=path,
                initial_constraints=starts,
                final_constraints=final,
                start_time=t0 if k == 0 else 0.0,
                duration_guess=duration,
                method=MultipleShooting(segments, nodes=2, step=node_step, compact=True),
            )
        )
        guesses.append(_guess(name, run, dyn))
        if k < len(chain) - 1:
            jumps, arriving = _jump(system, run, bound)
            links.append(Link(name, names[k + 1], jumps))
    return phases, guesses, links


def _jump(system: Any, run: PhaseRun, bound: list[str]) -> tuple[dict[str, Any], dict[str, float]]:
    """The link's jumps for the event that ended ``run``, and the next phase's fixed
    initial values (by state name, SI)."""
    event = next(e for e in system.declared_events if e.name == run.run.events[-1].name)
    jumps: dict[str, Any] = {n: None for n in bound}  # each phase binds its own
    fixed: dict[str, float] = {}
    jump = event.jump
    if jump is not None and jump.delta_v is not None:
        i = system.case.phases.index(system.phase)
        j = list(system.declared_events).index(event)
        raise FieldError(
            f"phases[{i}].events[{j}].jump.delta_v",
            "targeting links the phases of the targeted body by continuity with mass or "
            "state jumps; an impulsive velocity change on its chain is not modelled "
            "(target the flight up to the impulse, or fly it without targeting)",
            jump.delta_v,
        )
    if jump is not None:
        if jump.drop_mass is not None:
            jumps["mass"] = -float(jump.drop_mass)
        if jump.mass is not None:
            jumps["mass"], fixed["mass"] = None, float(jump.mass)
        for name, value in jump.set.items():
            jumps[name], fixed[name] = None, float(value)
    return jumps, fixed


def _guess(name: str, run: PhaseRun, dyn: StartBoundDynamics) -> PhaseSolution:
    """The nominal flight of one phase as the guess (bound states at their values)."""
    times = np.asarray(run.run.times, dtype=float)
    states = {n: run.run.states[:, i] for i, n in enumerate(run.system.state.names)}
    p_start = run.run.parameters[0]
    layout = dyn.parameters
    for n in dyn.bound:
        states[n] = np.full(times.size, float(p_start[layout.index(n)]))
    return PhaseSolution(name, times, states, {}, (), float(times[0]), float(times[-1]))


def _final_outputs(
    dyn: StartBoundDynamics, phase: PhaseSolution, values: dict[str, float]
) -> dict[str, float]:
    """The closed loop's outputs at the end of a solved phase."""
    import casadi as ca

    end = phase.final()
    system = dyn.loop.system
    x = dyn.loop.dynamics.state.join({n: end[n] for n in dyn.loop.dynamics.state.names})
    p = {v.name: values.get(v.name, v.nominal) for v in dyn.parameters.variables}
    big_p = dyn.parameter_vector(end, p)
    y = np.asarray(ca.DM(system.outputs(phase.end_time, ca.DM(x), ca.DM(big_p)))).ravel()
    return {n: float(y[i]) for i, n in enumerate(system.output_names)}


def _scale(unit: str) -> float:
    """Typical magnitude of a state by its unit, for the NLP's scaling."""
    return STATE_SCALES.get(unit, 1.0)


def _unique(names: list[str]) -> list[str]:
    """Phase names made unique (a phase flown twice gets ``-2``, ``-3``...)."""
    out: list[str] = []
    for n in names:
        count = out.count(n) + sum(1 for o in out if o.startswith(n + "-"))
        out.append(n if count == 0 else f"{n}-{count + 1}")
    return out


def _declared(chain: list[PhaseRun]) -> Layout:
    """The union of the phases' declared parameters, first declaration first."""
    declared = chain[0].system.parameters
    for run in chain[1:]:
        declared = declared + Layout(
            v for v in run.system.parameters.variables if v.name not in declared.names
        )
    return declared


def _check_free_keys(case: PointMassCase, free: list[str], phases: list[PhaseSpec]) -> None:
    """A free key path is a top-level case key: refuse one that a flown phase replaces
    with its own section (the re-simulation would not see the targeted value there)."""
    for name in free:
        section = name.split(".")[0]
        for phase in phases:
            if section in ("guidance", "vehicle") and getattr(phase, section) is not None:
                i = next(i for i, p in enumerate(case.phase_specs()) if p.name == phase.name)
                raise ValueError(
                    f"targeting.free names {name!r}, but phases[{i}] ({phase.name!r}) declares "
                    f"its own {section}: targeting frees the case's top-level keys, which "
                    "that phase does not read"
                )


def _free_values(chain: list[PhaseRun], free: list[str], declared: Layout) -> dict[str, float]:
    """Nominal values of the free parameters: the case's own, from the first phase that
    declares each (a declared variable's nominal otherwise)."""
    values = {n: declared.variable(n).nominal for n in free}
    for name in free:
        for run in chain:
            if name in run.system.parameter_names:
                p = run.system.nominal_parameters()
                values[name] = float(p[run.system.parameter_names.index(name)])
                break
    return values
