"""Targeting: adjust a case's declared guidance parameters until the terminal
conditions are met together while the path constraints hold.

The re-entry study says the guidance parameters "are changed in order to achieve the
target parameters" (altitude 10 km and Mach 0.85). Here that is a nonlinear program
solved by IPOPT (inside CasADi) with exact first derivatives of the very models the
simulator runs: the trajectory is transcribed by single shooting with the simulator's own
RK4 step Function (:mod:`spaceflight.simulate.integrators`) chained by ``mapaccum``,
the final time is free, the path constraints are enforced at every RK4 node, and the
objective keeps the parameters close to the case's nominal values. The optimum is then
re-simulated with the adaptive simulator, and the miss and margins reported are those of
the re-simulation (the NLP's own values are reported too).
"""

from __future__ import annotations

import copy
import math
import time
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.integrators import IntegratorSettings, step_function
from spaceflight.simulate.point_mass import run_point_mass_case
from spaceflight.simulate.point_mass_build import build_system
from spaceflight.simulate.result import Result


def case_key(name: str) -> tuple[tuple[str, ...], int | None]:
    """Where a free parameter lives in the case file: its key path and list index.

    ``"guidance.angle_of_attack.angle_of_attack[3]"`` -> ``(("guidance",
    "angle_of_attack", "angle_of_attack"), 3)``.
    """
    keys = name.split(".")
    last, index = keys[-1], None
    if last.endswith("]") and "[" in last:
        last, _, rest = last.partition("[")
        index = int(rest[:-1])
    return (*keys[:-1], last), index


_CONSTRAINT_COLUMNS = {
    "heat_flux": "heat_flux_W_m2",
    "dynamic_pressure": "dynamic_pressure_Pa",
    "load_factor": "load_factor_g",
}


@dataclass(frozen=True)
class TargetingResult:
    """Outcome of :func:`target_case`.

    Attributes
    ----------
    converged : bool
        IPOPT converged and the re-simulated miss is within tolerance (1 m in altitude
        is automatic by the stop event; 0.005 in Mach).
    parameters : dict
        Targeted values of the free parameters, SI (rad for angles).
    miss : dict
        Re-simulated terminal miss: ``altitude_m``, ``mach`` (achieved minus target).
    margins : dict
        Limit minus re-simulated peak of each monitored constraint (SI, >= 0 holds).
    nlp_miss : dict
        The same miss as predicted by the NLP's RK4 transcription.
    result : Result
        The re-simulated run with the targeted parameters.
    targeted_raw : dict or None
        The raw case dictionary with the targeted values written in (units as strings).
    """

    converged: bool
    parameters: dict[str, float]
    miss: dict[str, float]
    margins: dict[str, float]
    nlp_miss: dict[str, float]
    result: Result
    targeted_raw: dict[str, Any] | None = None
    iterations: int = 0
    solve_time_s: float = 0.0
    status: str = ""
    info: dict[str, Any] = field(default_factory=dict)


def _with_parameters(case: PointMassCase, values: dict[str, float]) -> PointMassCase:
    d = case.model_dump()
    for name, value in values.items():
        keys, index = case_key(name)
        node = d
        for k in keys[:-1]:
            node = node[k]
        if index is None:
            node[keys[-1]] = float(value)
        else:
            node[keys[-1]][index] = float(value)
    if d["guidance"]["bank"].get("end_value") is None:
        d["guidance"]["bank"]["end_value"] = d["guidance"]["bank"]["start_value"]
    return PointMassCase.model_validate(d)


def _raw_with_parameters(
    raw: dict[str, Any], values: dict[str, float], units: dict[str, str]
) -> dict[str, Any]:
    out = copy.deepcopy(raw)
    for name, value in values.items():
        keys, index = case_key(name)
        unit = "deg" if units[name] == "rad" else ""
        node = out
        for k in keys[:-1]:
            node = node.setdefault(k, {})
        if index is None:
            node[keys[-1]] = f"{math.degrees(value):.6f} deg" if unit == "deg" else float(value)
            continue
        table = node[keys[-1]]
        if isinstance(table, dict):  # { values = [...], unit = "deg" }
            factor = {"deg": math.degrees(1.0), "rad": 1.0}.get(table.get("unit", "rad"), None)
            if factor is None:
                raise ValueError(f"cannot write angle-of-attack node in unit {table.get('unit')!r}")
            table["values"][index] = round(value * factor, 6)
        else:
            table[index] = f"{math.degrees(value):.6f} deg"
    return out


def target_case(
    case: PointMassCase,
    raw: dict[str, Any] | None = None,
    node_step: float = 2.0,
    constraint_margin: float = 0.01,
    max_iter: int = 400,
) -> TargetingResult:
    """Solve for the free guidance parameters that meet altitude and Mach together.

    Decision variables: the free parameters :math:`p_f` (``case.targeting.free``) and
    the final time :math:`t_f`. With :math:`x(t)` the RK4 solution of the closed-loop
    equations on :math:`N = \\lceil t_{f,0}/\\Delta t\\rceil` equal steps,

    .. math::

        \\min_{p_f, t_f} \\sum_i \\Big(\\frac{p_{f,i} - p_{f,i}^0}{s_i}\\Big)^2
        \\quad\\text{s.t.}\\quad h(t_f) = h^*,\\; M(t_f) = M^*,\\;
        g_j(t_k) \\le (1 - \\epsilon) g_j^{max}\\; \\forall k, j

    with the case's monitored constraints :math:`g_j` (heat flux, dynamic pressure,
    load factor) and a margin :math:`\\epsilon` (``constraint_margin``) that covers the
    node sampling.

    Parameters
    ----------
    case : PointMassCase
        Case with a ``[targeting]`` section (defaults: free bank start and end values).
    raw : dict, optional
        The raw case-file dictionary, to return a targeted copy.
    node_step : float
        Nominal RK4 step of the transcription, [s].
    constraint_margin : float
        Relative margin on path constraints, [-].
    max_iter : int
        IPOPT iteration limit.

    Returns
    -------
    TargetingResult

    References
    ----------
    Betts, J. T., *Practical Methods for Optimal Control and Estimation Using Nonlinear
    Programming*, 2nd ed., SIAM 2010, sec. 4.2 (shooting); Waechter & Biegler, Math.
    Program. 106 (2006) 25-57 (IPOPT).
    """
    if not isinstance(case, PointMassCase):
        kind = getattr(case, "kind", type(case).__name__)
        raise TypeError(
            f"targeting applies to point-mass cases, not {kind!r} (spaceflight.target"
            " checks the kind and raises spaceflight.CaseError)"
        )
    if case.phases:
        raise ValueError(
            f"case {case.name!r} has {len(case.phases)} phases: targeting adjusts single-phase "
            "cases only (multi-phase problems are the optimal-control layer's)"
        )
    spec = case.targeting
    free = (
        list(spec.free)
        if spec is not None
        else ["guidance.bank.start_value", "guidance.bank.end_value"]
    )
    if case.events.target_altitude is None or case.events.target_mach is None:
        raise ValueError("targeting needs events.target_altitude and events.target_mach")
    base = _with_parameters(case, {})
    nominal_run = run_point_mass_case(base)
    reached = [e for e in nominal_run.summary["events"] if e["name"] == "target_reached"]
    t_f0 = reached[0]["time_s"] if reached else float(nominal_run.trajectory["time_s"].iloc[-1])

    system = build_system(base)
    fns = system.functions
    x0 = initial_state(base, system.model).state_vector(base.simulation.formulation)
    p_nominal = system.nominal_parameters()
    names = system.parameter_names
    declared = system.parameters
    unknown = [n for n in free if n not in declared]
    if unknown:
        raise ValueError(
            f"targeting.free names {unknown}; this case's parameters are {list(declared.names)}"
        )
    index = [names.index(n) for n in free]
    p0 = p_nominal[index]
    variables = [declared.variable(n) for n in free]
    lower = [(spec.lower[i] if spec and spec.lower else v.lower) for i, v in enumerate(variables)]
    upper = [(spec.upper[i] if spec and spec.upper else v.upper) for i, v in enumerate(variables)]
    scale = np.array([v.scale for v in variables])

    n_steps = max(50, int(math.ceil(t_f0 / node_step)))
    step = step_function(fns.rhs, IntegratorSettings(method="rk4"))
    chunk = step.mapaccum("shoot", n_steps, 1)
    w = ca.MX.sym("w", len(free) + 1)
    p_sym = ca.MX(ca.DM(p_nominal))
    for k, i in enumerate(index):
        p_sym[i] = w[k]
    t_f = w[-1] * t_f0
    _, records = chunk(ca.vertcat(0.0, t_f / n_steps, ca.DM(x0)), p_sym, t_f, ca.DM([1.0, 1.0]))
    nx = x0.size
    t_nodes = records[0, :]
    x_nodes = records[1 : 1 + nx, :]
    y_nodes = fns.outputs.map(n_steps)(t_nodes, x_nodes, ca.repmat(p_sym, 1, n_steps))
    y_final = y_nodes[:, -1]
    col = {n: i for i, n in enumerate(fns.output_names)}
    g = [
        (y_final[col["altitude_m"]] - case.events.target_altitude) / 1000.0,
        y_final[col["mach"]] - case.events.target_mach,
    ]
    lbg, ubg = [0.0, 0.0], [0.0, 0.0]
    for name, column in _CONSTRAINT_COLUMNS.items():
        limit = getattr(case.constraints, name)
        if limit is None:
            continue
        g.append((y_nodes[col[column], :] / limit).T)
        lbg += [-ca.inf] * n_steps
        ubg += [1.0 - constraint_margin] * n_steps
    objective = ca.sumsqr((w[:-1] - ca.DM(p0)) / ca.DM(scale))
    nlp = {"x": w, "f": objective, "g": ca.vertcat(*g)}
    solver = ca.nlpsol(
        "targeting",
        "ipopt",
        nlp,
        {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.sb": "yes",
            "ipopt.max_iter": max_iter,
            "ipopt.tol": 1e-8,
            "ipopt.acceptable_tol": 1e-5,
            "ipopt.acceptable_iter": 5,
            "ipopt.hessian_approximation": "limited-memory",
        },
    )
    started = time.perf_counter()
    sol = solver(
        x0=np.concatenate((p0, [1.0])),
        lbx=lower + [0.5],
        ubx=upper + [3.0],
        lbg=lbg,
        ubg=ubg,
    )
    solve_time = time.perf_counter() - started
    stats = solver.stats()
    w_opt = np.asarray(sol["x"]).ravel()
    g_opt = np.asarray(sol["g"]).ravel()
    values = {n: float(v) for n, v in zip(free, w_opt[:-1], strict=True)}

    targeted = _with_parameters(case, values)
    result = run_point_mass_case(targeted)
    final = result.trajectory.iloc[-1]
    miss = {
        "altitude_m": float(final["altitude_m"] - case.events.target_altitude),
        "mach": float(final["mach"] - case.events.target_mach),
    }
    margins = {c["name"]: c["limit"] - c["max"] for c in result.summary["constraints"]}
    hit = any(e["name"] == "target_reached" for e in result.summary["events"])
    converged = (
        bool(stats["success"])
        and hit
        and abs(miss["mach"]) < 5e-3
        and all(m >= 0 for m in margins.values())
    )
    return TargetingResult(
        converged=converged,
        parameters=values,
        miss=miss,
        margins=margins,
        nlp_miss={
            "altitude_m": float(g_opt[0] * 1000.0),
            "mach": float(g_opt[1]),
            "final_time_s": float(w_opt[-1] * t_f0),
        },
        result=result,
        targeted_raw=None
        if raw is None
        else _raw_with_parameters(raw, values, {v.name: v.unit for v in variables}),
        iterations=int(stats.get("iter_count", 0)),
        solve_time_s=solve_time,
        status=str(stats.get("return_status", "")),
        info={"nodes": n_steps, "node_step_s": float(w_opt[-1] * t_f0) / n_steps, "free": free},
    )
