"""Figures of the Scott launcher's optimised ascent and its programme for the 6-DoF.

The optimum of :func:`spaceflight.optimize.launcher_ascent.solve_ascent` read back through
the phases' own dynamics (their trajectory columns, :func:`trajectory`), summarised
(:func:`milestones`, :func:`summary`) and turned into the pitch and yaw programme a
``launcher-6dof`` case tracks (:func:`programme`, its ``[reference]`` table).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from spaceflight.optimize.launcher_ascent import PHASES, REFERENCE_ISP, STATES
from spaceflight.optimize.ocp import Problem, Solution
from spaceflight.simulate.launcher_reference import simplify

__all__ = ["milestones", "programme", "summary", "trajectory"]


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

    The vertical rise (pitch and yaw 0 from lift-off to the optimum's start,
    :data:`~spaceflight.optimize.launcher_ascent.START_TIME`: the reference's hold), then
    the optimal controls at the solution's output points; at a phase boundary the later
    phase's value (the step becomes a ramp over one output interval, as
    :func:`~spaceflight.simulate.launcher_reference.reference_programme` does), thinned
    to the polyline within ``tolerance_deg`` of every point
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
    r = np.array([ps.states[n][-1] for n in STATES[:3]])
    v = np.array([ps.states[n][-1] for n in STATES[3:6]])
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
