"""Transcribe a problem into one NLP and solve it with IPOPT.

:func:`transcribe` builds the NLP: the static parameters, each phase's start time (the
first phase) and duration (and the rows bounding summed durations), the phase's own
transcription
(:class:`~spaceflight.optimize.ocp.problem.MultipleShooting`, ``Radau`` or
``HermiteSimpson``), its path and boundary rows, the linkage rows and the objective, all
as CasADi expressions of the very Functions the simulator integrates. :func:`solve` hands
it to IPOPT (inside the CasADi wheel) with exact first and second derivatives by
algorithmic differentiation and sparse Jacobians, warm-started from any earlier
:class:`~spaceflight.optimize.ocp.solution.Solution`, and returns plain data: the optimum
(or, when IPOPT fails, its best point with IPOPT's status and the constraint violations
by name), re-simulated by the engine.

References
----------
Wachter, A. & Biegler, L. T., "On the implementation of an interior-point filter
line-search algorithm for large-scale nonlinear programming", Math. Program. 106, 2006,
25-57; Andersson, J. A. E. et al., "CasADi: a software framework for nonlinear
optimization and optimal control", Math. Prog. Comp. 11, 2019, 1-36.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.optimize.ocp.compiled import compiled_library
from spaceflight.optimize.ocp.functions import PhaseFunctions, phase_functions
from spaceflight.optimize.ocp.guess import linear_guess, solution_guess
from spaceflight.optimize.ocp.hermite_simpson import HermiteSimpsonTranscription
from spaceflight.optimize.ocp.multiple_shooting import MultipleShootingTranscription
from spaceflight.optimize.ocp.problem import (
    HermiteSimpson,
    MultipleShooting,
    Problem,
    Radau,
    bound_pair,
)
from spaceflight.optimize.ocp.radau import RadauTranscription
from spaceflight.optimize.ocp.resimulate import resimulate
from spaceflight.optimize.ocp.solution import NlpPoint, PhaseSolution, Solution
from spaceflight.optimize.ocp.transcription import (
    NLP,
    PhaseContext,
    PhaseGrid,
    Transcription,
    rows_constraint,
)
from spaceflight.optimize.ocp.validate import validate_problem

_TRANSCRIPTIONS = {
    MultipleShooting: MultipleShootingTranscription,
    Radau: RadauTranscription,
    HermiteSimpson: HermiteSimpsonTranscription,
}


@dataclass(frozen=True)
class SolverOptions:
    """IPOPT settings of :func:`solve`.

    Parameters
    ----------
    tolerance : float
        IPOPT's overall convergence tolerance ``tol`` (scaled NLP).
    constraint_tolerance : float
        ``constr_viol_tol``, on the scaled constraint rows.
    max_iterations : int
    print_level : int
        IPOPT's ``print_level`` (0: silent).
    expand : bool
        Expand the NLP to CasADi's scalar graph (faster evaluation, longer build).
    resimulate : bool
        Re-simulate the optimum by the engine.
    compile : bool
        Compile the NLP's Functions to C, cached on disk
        (:mod:`spaceflight.optimize.ocp.compiled`); for large models.
    ipopt : dict
        Further IPOPT options.
    """

    tolerance: float = 1e-8
    constraint_tolerance: float = 1e-8
    max_iterations: int = 3000
    print_level: int = 0
    expand: bool = True
    resimulate: bool = True
    compile: bool = False
    ipopt: dict[str, Any] = field(default_factory=dict)


@dataclass
class Transcribed:
    """The NLP of a problem, with what is needed to read a solution back."""

    problem: Problem
    functions: list[PhaseFunctions]
    grids: list[PhaseGrid]
    vectors: dict[str, Any]
    g_names: list[str]
    f: Any
    extract: ca.Function
    signature: tuple


def _duration_guess(phase: Any) -> float:
    if phase.duration_guess is not None:
        return float(phase.duration_guess)
    lo, hi = bound_pair(phase.duration)
    if math.isfinite(hi):
        return 0.5 * (lo + hi) if lo != hi else hi
    return max(lo, 1.0)


def _previous(guess: Solution | None, name: str) -> PhaseSolution | None:
    """The phase ``name`` of an earlier solution, if it has one."""
    if guess is None:
        return None
    return next((p for p in guess.phases if p.name == name), None)


def _extract_outputs(grids: list[PhaseGrid], s: Any, t0s: list, durations: list) -> list[Any]:
    out: list[Any] = [s]
    for grid, t0, d in zip(grids, t0s, durations, strict=True):
        out += [grid.times, grid.states, grid.controls, t0, t0 + d]
        for times, values in grid.pieces:
            out += [times, values]
    return out


def transcribe(problem: Problem, guess: Solution | None = None) -> Transcribed:
    """Build the NLP of ``problem`` (validated first), guessed from ``guess`` if given.

    Raises
    ------
    ProblemError
        The problem is malformed (bounds, links, names), naming the key.
    """
    validate_problem(problem)
    nlp = NLP()
    params = problem.parameters
    s_guess = params.nominal.copy()
    if guess is not None:
        for i, n in enumerate(params.names):
            s_guess[i] = guess.parameters.get(n, s_guess[i])
    lower, upper = params.bounds
    s = (
        nlp.variable(
            "parameters",
            lower.reshape(-1, 1),
            upper.reshape(-1, 1),
            params.scales,
            s_guess.reshape(-1, 1),
        )
        if params.size
        else ca.MX(0, 1)
    )
    sources = {link.target: (k, link) for k, link in enumerate(problem.phase_links)}
    fns_list: list[PhaseFunctions] = []
    grids: list[PhaseGrid] = []
    t0s, durations = [], []
    objective = 0
    by_name: dict[str, int] = {}
    for i, phase in enumerate(problem.phases):
        fns = phase_functions(phase, problem)
        previous = _previous(guess, phase.name)
        d_guess = (previous.end_time - previous.start_time) if previous else _duration_guess(phase)
        d_lo, d_hi = bound_pair(phase.duration)
        duration = nlp.variable(
            f"{phase.name}.duration", [[d_lo]], [[d_hi]], [max(d_guess, 1e-9)], [[d_guess]]
        )
        if i == 0:
            lo, hi = bound_pair(phase.start_time)
            t_guess = previous.start_time if previous else (lo if math.isfinite(lo) else 0.0)
            t0 = nlp.variable(
                f"{phase.name}.start_time",
                [[lo]],
                [[hi]],
                [max(abs(t_guess), d_guess, 1e-9)],
                [[t_guess]],
            )
        else:
            j = by_name[sources[phase.name][1].source]
            t0 = t0s[j] + durations[j]
        xg, ug = solution_guess(phase, previous) if previous else linear_guess(phase)
        ctx = PhaseContext(t0, duration, s, d_guess, xg, ug)
        method: Transcription = _TRANSCRIPTIONS[type(phase.method)](fns)
        grid = method.build(nlp, ctx)
        nx = fns.nx
        for times, states, controls in grid.path_points:
            n = times.shape[1]
            rows_constraint(nlp, fns.path_rows, fns.path.map(n)(times, states[:nx, :], controls, s))
        tf = t0 + duration
        x0, xf = grid.start_state[:nx], grid.end_state[:nx]
        rows_constraint(nlp, fns.initial_rows, fns.initial(t0, x0, grid.start_control, s))
        rows_constraint(nlp, fns.final_rows, fns.final(tf, xf, grid.end_control, s))
        objective = objective + fns.mayer_initial(t0, x0, grid.start_control, s)
        objective = objective + fns.mayer_final(tf, xf, grid.end_control, s)
        if fns.nq:
            objective = objective + fns.lagrange_sign * grid.end_state[nx]
        by_name[phase.name] = i
        fns_list.append(fns)
        grids.append(grid)
        t0s.append(t0)
        durations.append(duration)
    for k, link in enumerate(problem.phase_links):
        a, b = problem.phase(link.source), problem.phase(link.target)
        ga, gb = grids[by_name[link.source]], grids[by_name[link.target]]
        for name in b.dynamics.state.names:
            if name not in a.dynamics.state or (name in link.jumps and link.jumps[name] is None):
                continue
            lo, hi = bound_pair(link.jumps.get(name, 0.0))
            ia, ib = a.dynamics.state.index(name), b.dynamics.state.index(name)
            nlp.constrain(
                f"links[{k}].{link.source}->{link.target}.{name}",
                gb.start_state[ib] - ga.end_state[ia],
                lo,
                hi,
                b.scales.get(name, b.dynamics.state.variable(name).scale),
            )
    for limit in problem.durations:
        lo, hi = bound_pair(limit.duration)
        total = sum(durations[by_name[name]] for name in limit.phases)
        finite = [abs(b) for b in (hi, lo) if math.isfinite(b) and b != 0.0]
        scale = finite[0] if finite else 1.0
        nlp.constrain(f"durations.{limit.name}", total, lo, hi, scale)
    vectors = nlp.vectors()
    f = objective / problem.objective.scale
    extract = ca.Function("extract", [vectors["w"]], _extract_outputs(grids, s, t0s, durations))
    signature = (
        tuple((p.name, repr(p.method)) for p in problem.phases),
        int(vectors["w"].numel()),
        int(vectors["g"].numel()),
    )
    return Transcribed(problem, fns_list, grids, vectors, nlp.g_names, f, extract, signature)


def _violations(t: Transcribed, g: np.ndarray) -> dict[str, float]:
    v = t.vectors
    sigma = v["g_scale"]
    excess = np.maximum(np.maximum(v["lbg"] - g, g - v["ubg"]), 0.0) * sigma
    excess = np.where(np.isfinite(excess), excess, np.inf)
    out: dict[str, float] = {}
    for name, e in zip(t.g_names, excess, strict=True):
        out[name] = max(out.get(name, 0.0), float(e))
    return out


def _read(t: Transcribed, w: np.ndarray) -> tuple[dict[str, float], tuple[PhaseSolution, ...]]:
    values = [np.asarray(v) for v in t.extract(w)]
    problem = t.problem
    s = values[0].ravel()
    parameters = {n: float(s[i]) for i, n in enumerate(problem.parameters.names)}
    k, phases = 1, []
    for phase, grid in zip(problem.phases, t.grids, strict=True):
        times, states, controls, t0, tf = values[k : k + 5]
        k += 5
        pieces = []
        for _ in grid.pieces:
            pieces.append((values[k].ravel(), values[k + 1]))
            k += 2
        dyn = phase.dynamics
        phases.append(
            PhaseSolution(
                name=phase.name,
                times=times.ravel(),
                states={n: states[i].ravel() for i, n in enumerate(dyn.state.names)},
                controls={n: controls[i].ravel() for i, n in enumerate(dyn.control.names)},
                pieces=tuple(pieces),
                start_time=float(t0.ravel()[0]),
                end_time=float(tf.ravel()[0]),
            )
        )
    return parameters, tuple(phases)


def solve(
    problem: Problem, guess: Solution | None = None, options: SolverOptions | None = None
) -> Solution:
    """Solve ``problem`` by IPOPT; an unsolved problem returns its best point, not an error.

    Parameters
    ----------
    problem : Problem
    guess : Solution, optional
        Warm start: states, controls, durations and parameters interpolated from it, and
        its primal-dual point when the transcription is the same.
    options : SolverOptions, optional

    Returns
    -------
    Solution
        With IPOPT's status, iterations, violations by name and the re-simulation.
    """
    opts = options or SolverOptions()
    start = time.perf_counter()
    t = transcribe(problem, guess)
    v = t.vectors
    ipopt = {
        "tol": opts.tolerance,
        "constr_viol_tol": opts.constraint_tolerance,
        "max_iter": opts.max_iterations,
        "print_level": opts.print_level,
        "sb": "yes",
        "hessian_approximation": "exact",
    } | dict(opts.ipopt)
    args: dict[str, Any] = {
        "x0": v["w0"],
        "lbx": v["lbw"],
        "ubx": v["ubw"],
        "lbg": v["lbg"],
        "ubg": v["ubg"],
    }
    if guess is not None and guess.nlp is not None and guess.nlp.signature == t.signature:
        args |= {"x0": guess.nlp.w, "lam_x0": guess.nlp.lam_w, "lam_g0": guess.nlp.lam_g}
        ipopt |= {
            "warm_start_init_point": "yes",
            "mu_init": 1e-6,
            "warm_start_bound_push": 1e-9,
            "warm_start_mult_bound_push": 1e-9,
        }
    nlp = {"x": v["w"], "f": t.f, "g": v["g"]}
    settings = {"expand": opts.expand, "ipopt": ipopt, "print_time": False, "error_on_fail": False}
    library = compiled_library(nlp, ipopt["hessian_approximation"]) if opts.compile else None
    solver = ca.nlpsol("ocp", "ipopt", str(library) if library else nlp, settings)
    built = time.perf_counter()
    try:
        result = solver(**args)
        stats = solver.stats()
        status, success = str(stats["return_status"]), bool(stats["success"])
        iterations = int(stats.get("iter_count", 0))
        w, g = np.asarray(result["x"]).ravel(), np.asarray(result["g"]).ravel()
        lam_w, lam_g = np.asarray(result["lam_x"]).ravel(), np.asarray(result["lam_g"]).ravel()
        f = float(result["f"])
    except RuntimeError as error:  # evaluation failure before IPOPT could report
        status, success, iterations = f"Error: {error}", False, 0
        w = v["w0"]
        g = np.asarray(ca.Function("g", [v["w"]], [v["g"]])(w)).ravel()
        f = float(ca.Function("f", [v["w"]], [t.f])(w))
        lam_w, lam_g = np.zeros_like(w), np.zeros_like(g)
    solved = time.perf_counter()
    parameters, phases = _read(t, w)
    sign = -1.0 if problem.objective.sense == "maximize" else 1.0
    solution = Solution(
        problem=problem.name,
        phases=phases,
        parameters=parameters,
        objective=sign * f * problem.objective.scale,
        status=status,
        success=success,
        iterations=iterations,
        violations=_violations(t, g),
        build_time_s=built - start,
        solve_time_s=solved - built,
        nlp=NlpPoint(t.signature, w, lam_w, lam_g),
    )
    if opts.resimulate and all(np.all(np.isfinite(ps.times)) for ps in phases):
        solution = dataclasses.replace(solution, resimulation=resimulate(problem, solution))
    return solution
