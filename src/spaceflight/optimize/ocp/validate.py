"""Checks of a :class:`~spaceflight.optimize.ocp.problem.Problem` before it is built.

Each error is a :class:`~spaceflight.optimize.ocp.errors.ProblemError` naming the key path
(``phases.ascent.bounds.mass``, ``links[0].target``, ``objective.terms[0].phase``), the
value given and what is allowed. Names read inside constraint and objective functions are
checked when the functions are evaluated (:class:`~spaceflight.optimize.ocp.functions.
Point`).
"""

from __future__ import annotations

import math

from spaceflight.optimize.ocp.errors import ProblemError
from spaceflight.optimize.ocp.problem import (
    Constraint,
    Lagrange,
    Mayer,
    MultipleShooting,
    Phase,
    Problem,
    Radau,
    bound_pair,
)


def _check_bound(issues: list[tuple[str, object, str]], key: str, value: object) -> None:
    try:
        lo, hi = bound_pair(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        issues.append((key, value, "expected a number or a (lower, upper) pair"))
        return
    if math.isnan(lo) or math.isnan(hi) or lo > hi:
        issues.append((key, value, "expected lower <= upper"))


def _check_constraints(
    issues: list[tuple[str, object, str]], key: str, constraints: tuple[Constraint, ...]
) -> None:
    for c in constraints:
        if not c.lower <= c.upper:
            issues.append((f"{key}.{c.name}", (c.lower, c.upper), "expected lower <= upper"))
        if not (c.scale > 0 and math.isfinite(c.scale)):
            issues.append((f"{key}.{c.name}.scale", c.scale, "expected a finite scale > 0"))


def _check_phase(issues: list[tuple[str, object, str]], phase: Phase) -> None:
    key = f"phases.{phase.name}"
    dyn = phase.dynamics
    names = set(dyn.state.names) | set(dyn.control.names)
    before = len(issues)
    _check_bound(issues, f"{key}.duration", phase.duration)
    if len(issues) == before and bound_pair(phase.duration)[0] < 0:
        issues.append((f"{key}.duration", phase.duration, "expected durations >= 0 s"))
    _check_bound(issues, f"{key}.start_time", phase.start_time)
    for name, value in phase.scales.items():
        if name not in names or not (isinstance(value, int | float) and 0 < value < math.inf):
            issues.append(
                (f"{key}.scales.{name}", value, "a state or control name with a finite scale > 0")
            )
    for where in ("initial", "final", "bounds", "guess"):
        for name, value in getattr(phase, where).items():
            if name not in names:
                issues.append(
                    (
                        f"{key}.{where}.{name}",
                        value,
                        f"a state or control of the phase: {', '.join(sorted(names))}",
                    )
                )
            elif where != "guess":
                _check_bound(issues, f"{key}.{where}.{name}", value)
    for where in ("path", "initial_constraints", "final_constraints"):
        _check_constraints(issues, f"{key}.{where}", getattr(phase, where))
    m = phase.method
    if isinstance(m, MultipleShooting):
        if m.segments < 1 or m.nodes < 2 or m.steps < 1 or (m.step is not None and not m.step > 0):
            issues.append((f"{key}.method", m, "segments >= 1, nodes >= 2, steps >= 1, step > 0"))
    elif isinstance(m, Radau):
        if m.segments < 1 or m.degree < 1:
            issues.append((f"{key}.method", m, "segments >= 1, degree >= 1"))
    elif m.segments < 1:
        issues.append((f"{key}.method", m, "segments >= 1"))


def validate_problem(problem: Problem) -> None:
    """Raise :class:`ProblemError` listing every problem found in ``problem``."""
    issues: list[tuple[str, object, str]] = []
    names = [p.name for p in problem.phases]
    if not names:
        issues.append(("phases", (), "at least one phase"))
    for dup in sorted({n for n in names if names.count(n) > 1}):
        issues.append(("phases", dup, "unique phase names"))
    for phase in problem.phases:
        _check_phase(issues, phase)
    allowed = f"one of the phases: {', '.join(names)}"
    targets: dict[str, int] = {}
    for k, link in enumerate(problem.phase_links):
        for end in ("source", "target"):
            if getattr(link, end) not in names:
                issues.append((f"links[{k}].{end}", getattr(link, end), allowed))
        if link.source in names and link.target in names:
            if names.index(link.source) >= names.index(link.target):
                issues.append(
                    (
                        f"links[{k}].target",
                        link.target,
                        f"a phase after {link.source!r} (phases are in time order)",
                    )
                )
            common = set(problem.phase(link.source).dynamics.state.names) & set(
                problem.phase(link.target).dynamics.state.names
            )
            for state, jump in link.jumps.items():
                if state not in common:
                    issues.append(
                        (
                            f"links[{k}].jumps.{state}",
                            jump,
                            f"a state of both phases: {', '.join(sorted(common))}",
                        )
                    )
                elif jump is not None:
                    _check_bound(issues, f"links[{k}].jumps.{state}", jump)
        targets[link.target] = targets.get(link.target, 0) + 1
    for name in names[1:]:
        if targets.get(name, 0) != 1:
            issues.append(("links", name, f"exactly one link into phase {name!r}"))
    for k, limit in enumerate(problem.durations):
        key = f"durations[{k}]"
        for name in limit.phases:
            if name not in names:
                issues.append((f"{key}.phases", name, allowed))
        if not limit.phases or len(set(limit.phases)) != len(limit.phases):
            issues.append((f"{key}.phases", limit.phases, "one or more phases, each once"))
        if limit.name in [d.name for d in problem.durations[:k]]:
            issues.append((f"{key}.name", limit.name, "a name not used by another limit"))
        before = len(issues)
        _check_bound(issues, f"{key}.duration", limit.duration)
        if len(issues) == before and not any(
            math.isfinite(b) for b in bound_pair(limit.duration)
        ):
            issues.append((f"{key}.duration", limit.duration, "a finite lower or upper bound"))
    if not problem.objective.terms:
        issues.append(("objective.terms", (), "at least one Mayer or Lagrange term"))
    for k, term in enumerate(problem.objective.terms):
        if not isinstance(term, Mayer | Lagrange):
            issues.append((f"objective.terms[{k}]", term, "a Mayer or Lagrange term"))
        elif term.phase not in names:
            issues.append((f"objective.terms[{k}].phase", term.phase, allowed))
    if problem.objective.sense not in ("minimize", "maximize"):
        issues.append(("objective.sense", problem.objective.sense, "'minimize' or 'maximize'"))
    if issues:
        raise ProblemError.from_issues(issues)
