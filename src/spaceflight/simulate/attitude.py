"""Run the ISEE-3 attitude cases (seed 002, Sec. 6.2-6.4) and return a :class:`Result`.

:func:`simulate_attitude_case` runs one ``mode = "simulate"`` case: a free rigid body
(Figs. 5-6), a PID-controlled body (Sec. 6.3) or a body with a spring-mass-damper
(Fig. 12). The sweeps (Figs. 7-10, 13) are in :mod:`spaceflight.analysis.attitude_sweeps`,
whose :func:`~spaceflight.analysis.attitude_sweeps.run_attitude_case` dispatches every
mode. All models are the CasADi Functions of :mod:`spaceflight.dynamics` and
:mod:`spaceflight.control`, integrated by :mod:`spaceflight.simulate.attitude_integrators`.

Trajectory columns: ``time_s``, ``nutation_angle_deg``, ``precession_angle_deg``,
``spin_angle_deg`` (3-1-3 angles of B relative to R, seed eq. 10; at zero nutation the
precession is 0 and the sum is the spin angle, as in the seed's Fig. 5), the 2-1-3
angles ``theta1_deg``, ``theta2_deg``, ``theta3_deg`` (seed eq. 18), ``omega_x_radps``,
``omega_y_radps``, ``omega_z_radps`` (omega_BI_B), ``q1`` .. ``q4`` (q_BR, scalar last),
``kinetic_energy_J``, ``angular_momentum_Nms``; PID runs add ``control_x_Nm`` ..
``control_z_Nm``; damper runs add ``damper_displacement_m`` and ``total_energy_J``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd

from spaceflight.control.pid import (
    largest_stable_integral_gain,
    pid_closed_loop_function,
    pid_control_function,
)
from spaceflight.dynamics.attitude import (
    PARAMETER_SIZE,
    PARAMETER_SLICES,
    rigid_body_function,
    rigid_body_outputs_function,
)
from spaceflight.dynamics.damper import (
    DAMPER_PARAMETER_SIZE,
    DAMPER_PARAMETER_SLICES,
    damper_function,
    damper_mass_matrix,
    damper_outputs_function,
)
from spaceflight.environment.cr3bp import libration_point, sun_earth_moon_system
from spaceflight.frames.euler import dcm_to_euler, euler_to_dcm
from spaceflight.frames.quaternion import dcm_to_q
from spaceflight.mission.attitude import AttitudeCase, DamperSection
from spaceflight.simulate.attitude_integrators import cvodes_propagate, rk4_propagator
from spaceflight.simulate.result import Result, make_summary
from spaceflight.vehicle.mass_properties import (
    check_inertia,
    composite,
    isee3_components,
    point_mass,
)

__all__ = [
    "AttitudeRun",
    "attitude_columns",
    "damper_parameters",
    "inertia_matrix",
    "initial_damper_state",
    "initial_rigid_state",
    "propagate",
    "rigid_body_parameters",
    "settling_metrics",
    "simulate_attitude_case",
]


@dataclass(frozen=True)
class AttitudeRun:
    """Raw output of one propagation: sample times [s] and states (n x nx)."""

    times: np.ndarray
    states: np.ndarray
    failure: str | None = None


# ------------------------------------------------------------------ case -> numbers
def inertia_matrix(case: AttitudeCase) -> np.ndarray:
    """Inertia tensor about the centre of mass in B [kg m^2] (ISEE-3 from Table 1)."""
    if case.spacecraft.model == "principal":
        return check_inertia(np.diag(case.spacecraft.inertia), "spacecraft.inertia")
    return composite(isee3_components()).inertia_cm_B


def _environment(case: AttitudeCase) -> dict[str, np.ndarray | float]:
    """Rotating-frame rate and the primaries seen from the spacecraft (frame R, SI)."""
    system = sun_earth_moon_system()
    mu = system.mass_parameter
    a = system.length_unit
    n = system.mean_motion
    gm_total = a**3 * n**2
    l1 = libration_point(mu, "L1") * a
    r_sc = l1 + np.asarray(case.environment.position_from_L1_R, dtype=float)
    sun = np.array([-mu * a, 0.0, 0.0])
    earth = np.array([(1.0 - mu) * a, 0.0, 0.0])
    env = case.environment
    gg = 1.0 if env.gravity_gradient else 0.0
    axis = np.asarray(env.solar_pressure_axis_R, dtype=float)
    return {
        "rlp_rate": n if env.rotating_frame else 0.0,
        "mu_sun": gg * (1.0 - mu) * gm_total,
        "mu_earth": gg * mu * gm_total,
        "r_to_sun_R": sun - r_sc,
        "r_to_earth_R": earth - r_sc,
        "srp_torque_R": env.solar_pressure_torque * axis / np.linalg.norm(axis),
        "body_torque_B": np.asarray(env.body_torque_B, dtype=float),
    }


def rigid_body_parameters(case: AttitudeCase, inertia_B: np.ndarray | None = None) -> np.ndarray:
    """The 24-vector ``p`` of :func:`spaceflight.dynamics.attitude.rigid_body_rhs`."""
    p = np.zeros(PARAMETER_SIZE)
    inertia = inertia_matrix(case) if inertia_B is None else inertia_B
    p[PARAMETER_SLICES["inertia_B"]] = np.asarray(inertia).ravel(order="F")
    for key, value in _environment(case).items():
        p[PARAMETER_SLICES[key]] = value
    return p


def _initial_dcm(case: AttitudeCase) -> np.ndarray:
    if case.initial.quaternion is not None:
        from spaceflight.frames.quaternion import q_to_dcm

        return np.asarray(q_to_dcm(np.asarray(case.initial.quaternion)))
    return np.asarray(euler_to_dcm(np.asarray(case.initial.euler_313), "3-1-3"))


def _initial_omega(case: AttitudeCase, dcm_BR: np.ndarray, inertia: np.ndarray) -> np.ndarray:
    """omega_BI_B at t = 0 from the [initial] section."""
    init = case.initial
    if init.omega_BI_B is not None:
        return np.asarray(init.omega_BI_B, dtype=float)
    if init.spin_reference == "body":
        return np.array([0.0, 0.0, init.spin_rate])
    # angular momentum along the ecliptic normal, magnitude I3 * spin_rate
    h_B = dcm_BR @ np.array([0.0, 0.0, inertia[2, 2] * init.spin_rate])
    return np.linalg.solve(inertia, h_B)


def initial_rigid_state(case: AttitudeCase, inertia_B: np.ndarray | None = None) -> np.ndarray:
    """``[q_BR, omega_BI_B]`` at t = 0."""
    inertia = inertia_matrix(case) if inertia_B is None else inertia_B
    dcm = _initial_dcm(case)
    q = (
        np.asarray(case.initial.quaternion, dtype=float)
        if case.initial.quaternion
        else dcm_to_q(dcm)
    )
    return np.concatenate([q, _initial_omega(case, dcm, inertia)])


def _grid(duration: float, output_interval: float, step: float) -> tuple[int, int]:
    n_samples = round(duration / output_interval)
    steps = round(output_interval / step)
    if not math.isclose(n_samples * output_interval, duration, rel_tol=1e-9) or not math.isclose(
        steps * step, output_interval, rel_tol=1e-9
    ):
        raise ValueError(
            f"simulation: duration ({duration} s) must be a whole number of output "
            f"intervals ({output_interval} s), each a whole number of steps ({step} s)"
        )
    return steps, n_samples


def propagate(
    f: ca.Function,
    x0: np.ndarray,
    p: np.ndarray,
    duration: float,
    output_interval: float,
    step: float,
    integrator: str = "rk4",
    tolerance: float = 1e-11,
    quaternion_slice: tuple[int, int] | None = (0, 4),
) -> AttitudeRun:
    """Propagate ``f(t, x, u=0, p)`` and sample every ``output_interval`` [s].

    ``integrator = "rk4"``: compiled fixed-step RK4 of step ``step`` [s] (one call);
    ``"cvodes"``: CVODES with relative and absolute tolerance ``tolerance``.
    A non-finite state ends the run with a ``failure`` naming the time.
    """
    steps, n_samples = _grid(duration, output_interval, step)
    times = np.arange(n_samples + 1) * output_interval
    u = np.zeros(f.size1_in(2))
    if integrator == "rk4":
        prop = rk4_propagator(f, steps, n_samples, quaternion_slice)
        states = np.asarray(prop(x0, u, p, step))
    elif integrator == "cvodes":
        states = cvodes_propagate(f, x0, u, p, times, rtol=tolerance, atol=tolerance)
    else:
        raise ValueError(f"integrator must be 'rk4' or 'cvodes', got {integrator!r}")
    states = np.vstack([np.asarray(x0, dtype=float)[None, :], states.T])
    bad = ~np.all(np.isfinite(states), axis=1)
    failure = None
    if bad.any():
        k = int(np.argmax(bad))
        failure = f"non-finite state at t = {times[k]:.6g} s (the motion diverged)"
        times, states = times[:k], states[:k]
    return AttitudeRun(times, states, failure)


# ------------------------------------------------------------------ outputs
def nutation_angle(dcm_BR: np.ndarray) -> np.ndarray:
    """Angle between the body 3-axis and the R 3-axis (ecliptic normal) [rad], for an
    (n, 3, 3) stack; ``atan2`` keeps full precision near zero (3-1-3 theta2)."""
    return np.arctan2(np.hypot(dcm_BR[:, 0, 2], dcm_BR[:, 1, 2]), dcm_BR[:, 2, 2])


def attitude_columns(
    times: np.ndarray,
    dcm_BR: np.ndarray,
    q_BR: np.ndarray,
    omega_BI_B: np.ndarray,
    euler_angles: bool = True,
) -> pd.DataFrame:
    """The common attitude trajectory columns (see the module docstring)."""
    cols: dict[str, np.ndarray] = {"time_s": times}
    cols["nutation_angle_deg"] = np.degrees(nutation_angle(dcm_BR))
    if euler_angles:
        e313 = np.array(
            [dcm_to_euler(a, "3-1-3", allow_singular=True, dcm_tolerance=1e-5) for a in dcm_BR]
        )
        e213 = np.array(
            [dcm_to_euler(a, "2-1-3", allow_singular=True, dcm_tolerance=1e-5) for a in dcm_BR]
        )
        cols["precession_angle_deg"] = np.degrees(e313[:, 0])
        cols["spin_angle_deg"] = np.degrees(e313[:, 2])
        for k in range(3):
            cols[f"theta{k + 1}_deg"] = np.degrees(e213[:, k])
    for k, axis in enumerate("xyz"):
        cols[f"omega_{axis}_radps"] = omega_BI_B[:, k]
    for k in range(4):
        cols[f"q{k + 1}"] = q_BR[:, k]
    return pd.DataFrame(cols)


def settling_metrics(times: np.ndarray, amplitude: np.ndarray, fraction: float = 0.1) -> float:
    """Time after which ``amplitude`` stays below ``fraction`` of its initial value [s]
    (NaN when it has not settled by the end of the run)."""
    limit = fraction * amplitude[0]
    above = np.nonzero(amplitude > limit)[0]
    if above.size == 0:
        return 0.0
    last = above[-1]
    if last >= len(times) - 1:
        return float("nan")
    # linear interpolation of the last downward crossing
    a0, a1 = amplitude[last], amplitude[last + 1]
    t0, t1 = times[last], times[last + 1]
    return float(t0 + (a0 - limit) / (a0 - a1) * (t1 - t0))


# ------------------------------------------------------------------ runners
def _rigid_result(case: AttitudeCase) -> Result:
    inertia = inertia_matrix(case)
    p = rigid_body_parameters(case, inertia)
    x0 = initial_rigid_state(case, inertia)
    sim = case.simulation
    run = propagate(
        rigid_body_function(),
        x0,
        p,
        sim.duration,
        sim.output_interval,
        sim.step,
        sim.integrator,
        sim.tolerance,
    )
    out = rigid_body_outputs_function().map(len(run.times))
    dcm, _, energy, h_B, _, _ = out(run.states.T, np.zeros(3), p)
    dcm = np.asarray(dcm).T.reshape(-1, 3, 3).transpose(0, 2, 1)
    traj = attitude_columns(run.times, dcm, run.states[:, 0:4], run.states[:, 4:7])
    traj["kinetic_energy_J"] = np.asarray(energy).ravel()
    traj["angular_momentum_Nms"] = np.linalg.norm(np.asarray(h_B).T, axis=1)
    extra = {"inertia_kg_m2": np.diag(inertia).tolist(), "integrator": sim.integrator}
    return Result(
        case.name,
        "attitude",
        traj,
        make_summary(case.name, traj, extra=extra, failure=run.failure),
        run.failure,
    )


def _pid_result(case: AttitudeCase) -> Result:
    ctrl = case.control
    assert ctrl is not None
    inertia = inertia_matrix(case)
    p_rb = rigid_body_parameters(case, inertia)
    gains = np.array([ctrl.kp, ctrl.ki, ctrl.kd, ctrl.max_torque or 0.0])
    p = np.concatenate([p_rb, gains])
    x0 = np.concatenate([np.asarray(ctrl.initial_euler_213), [0.0, 0.0, 0.0], np.zeros(3)])
    sim = case.simulation
    run = propagate(
        pid_closed_loop_function(),
        x0,
        p,
        sim.duration,
        sim.output_interval,
        sim.step,
        sim.integrator,
        sim.tolerance,
        quaternion_slice=None,
    )
    failure = run.failure
    # Euler angles near the 2-1-3 singularity: the run is meaningless beyond it
    near = np.nonzero(np.abs(run.states[:, 1]) > math.radians(85.0))[0]
    states, times = run.states, run.times
    if near.size:
        k = int(near[0])
        failure = (
            f"2-1-3 Euler angles reached the singularity |theta2| > 85 deg at "
            f"t = {times[k]:.6g} s (the loop diverged)"
        )
        states, times = states[: k + 1], times[: k + 1]
    ctrl_f = pid_control_function().map(len(times))
    torque, dcm = ctrl_f(states.T, p)
    torque = np.asarray(torque).T
    dcm = np.asarray(dcm).T.reshape(-1, 3, 3).transpose(0, 2, 1)
    q = np.array([dcm_to_q(a) for a in dcm])
    traj = attitude_columns(times, dcm, q, states[:, 3:6], euler_angles=False)
    for k in range(3):
        traj[f"theta{k + 1}_deg"] = np.degrees(states[:, k])
    for k, axis in enumerate("xyz"):
        traj[f"control_{axis}_Nm"] = torque[:, k]
    amplitude = np.max(np.abs(states[:, 0:3]), axis=1)
    t_tenth = settling_metrics(times, amplitude) if failure is None else float("nan")
    effort = float(np.trapezoid(np.sum(np.abs(torque), axis=1), times)) if len(times) > 1 else 0.0
    if not math.isnan(t_tenth):
        mask = times <= t_tenth
        effort_tenth = float(np.trapezoid(np.sum(np.abs(torque[mask]), axis=1), times[mask]))
    else:
        effort_tenth = float("nan")
    routh = (
        largest_stable_integral_gain(ctrl.kp, ctrl.kd, float(np.max(np.diag(inertia))))
        if ctrl.kp > 0 and ctrl.kd > 0
        else 0.0
    )
    routh_stable = bool(ctrl.kp > 0 and ctrl.kd > 0 and ctrl.ki < routh)
    growing = bool(amplitude[-1] > amplitude[0]) if len(amplitude) else True
    stable = failure is None and not growing and routh_stable
    extra = {
        "time_to_tenth_amplitude_s": None if math.isnan(t_tenth) else t_tenth,
        "control_effort_Nms": effort,
        "control_effort_to_tenth_Nms": None if math.isnan(effort_tenth) else effort_tenth,
        "stable": stable,
        "routh_largest_stable_ki": routh,
        "gains": {"kp": ctrl.kp, "ki": ctrl.ki, "kd": ctrl.kd},
    }
    if not stable and failure is None:
        extra["warning"] = (
            f"gains kp={ctrl.kp:g}, ki={ctrl.ki:g}, kd={ctrl.kd:g} destabilise the loop "
            f"(Routh: stable only for 0 < ki < kp*kd/I = {routh:g})"
        )
    return Result(
        case.name,
        "attitude",
        traj,
        make_summary(case.name, traj, extra=extra, failure=failure),
        failure,
    )


def damper_parameters(case: AttitudeCase, damper: DamperSection | None = None) -> np.ndarray:
    """The 37-vector ``p`` of :func:`spaceflight.dynamics.damper.damper_rhs`.

    The body frame origin is the composite centre of mass with the particle at its
    neutral point (seed Sec. 6.4); the rigid part's first moment about it is then
    :math:`-m_d \\mathbf s_{cm}`.
    """
    d = damper or case.damper
    assert d is not None
    parts = isee3_components() if case.spacecraft.model == "isee3" else None
    particle = point_mass("damper", d.mass, d.position_B)
    if parts is None:
        # principal inertia given for the rigid part about its own centre of mass
        rigid_inertia = np.diag(case.spacecraft.inertia)
        rigid_mass = 504.0
        rigid_cm = np.zeros(3)
    else:
        rigid = composite(parts)
        rigid_inertia, rigid_mass, rigid_cm = rigid.inertia_cm_B, rigid.mass, rigid.r_cm_B
    total = rigid_mass + d.mass
    origin = (rigid_mass * rigid_cm + d.mass * np.asarray(particle.r_cm_B)) / total
    rel = rigid_cm - origin
    body_inertia_O = rigid_inertia + rigid_mass * (rel @ rel * np.eye(3) - np.outer(rel, rel))
    s = np.asarray(particle.r_cm_B) - origin
    alpha = d.angle_from_2_axis
    n = np.array([math.sin(alpha), math.cos(alpha), 0.0])
    # body axes = principal axes of the composite with the particle at rest at its
    # neutral point (seed Sec. 6.4); the eigenvectors are ordered and signed to stay
    # closest to the geometric axes (the tilt is ~0.06 deg for the default damper)
    neutral = body_inertia_O + d.mass * (s @ s * np.eye(3) - np.outer(s, s))
    _, vectors = np.linalg.eigh(neutral)
    order = [int(np.argmax(np.abs(vectors[k, :]))) for k in range(3)]
    if sorted(order) == [0, 1, 2]:
        rot = vectors[:, order]
        rot = rot * np.sign(np.diag(rot))
    else:  # degenerate (axisymmetric) case: keep the geometric axes
        rot = np.eye(3)
    body_inertia_O = rot.T @ body_inertia_O @ rot
    rel = rot.T @ rel
    s = rot.T @ s
    p = np.zeros(DAMPER_PARAMETER_SIZE)
    sl = DAMPER_PARAMETER_SLICES
    p[sl["body_inertia_O"]] = body_inertia_O.ravel(order="F")
    p[sl["body_first_moment"]] = rigid_mass * rel
    p[sl["total_mass"]] = total
    p[sl["damper_mass"]] = d.mass
    p[sl["damper_position"]] = s
    p[sl["damper_axis"]] = n
    p[sl["damping"]] = d.damping
    p[sl["stiffness"]] = d.stiffness
    for key, value in _environment(case).items():
        p[sl[key]] = value
    return p


def initial_damper_state(
    case: AttitudeCase, p: np.ndarray, damper: DamperSection | None = None
) -> np.ndarray:
    """``[q_BR, p, h, p_n, xi]`` at t = 0: system centre of mass at rest (p from v chosen
    so), ``omega`` from [initial] with the neutral-position inertia, and the damper's
    initial displacement and rate."""
    d = damper or case.damper
    assert d is not None
    sl = DAMPER_PARAMETER_SLICES
    inertia_neutral = np.reshape(p[sl["body_inertia_O"]], (3, 3), order="F")
    s = p[sl["damper_position"]]
    inertia_neutral = inertia_neutral + d.mass * (s @ s * np.eye(3) - np.outer(s, s))
    dcm = _initial_dcm(case)
    q = np.asarray(case.initial.quaternion) if case.initial.quaternion else dcm_to_q(dcm)
    omega = _initial_omega(case, dcm, inertia_neutral)
    xi, xi_dot = d.initial_displacement, d.initial_rate
    mass_matrix = np.asarray(
        ca.Function("M", [], [damper_mass_matrix(ca.DM(xi), ca.DM(p))])()["o0"]
    )
    # choose v so that the linear momentum is zero (system centre of mass at rest)
    if case.initial.spin_reference == "momentum" and case.initial.omega_BI_B is None:
        # p = 0 and h (about the system centre of mass) along the ecliptic normal
        h_B = dcm @ np.array([0.0, 0.0, inertia_neutral[2, 2] * case.initial.spin_rate])
        rhs = np.concatenate([np.zeros(3), h_B]) - mass_matrix[0:6, 6] * xi_dot
        v_omega = np.linalg.solve(mass_matrix[0:6, 0:6], rhs)
        momenta = mass_matrix @ np.concatenate([v_omega, [xi_dot]])
    else:
        a = mass_matrix[0:3, 0:3]
        rhs = -(mass_matrix[0:3, 3:6] @ omega + mass_matrix[0:3, 6] * xi_dot)
        v = np.linalg.solve(a, rhs)
        momenta = mass_matrix @ np.concatenate([v, omega, [xi_dot]])
    return np.concatenate([q, momenta, [xi]])


def _damper_result(case: AttitudeCase) -> Result:
    p = damper_parameters(case)
    x0 = initial_damper_state(case, p)
    sim = case.simulation
    run = propagate(
        damper_function(),
        x0,
        p,
        sim.duration,
        sim.output_interval,
        sim.step,
        sim.integrator,
        sim.tolerance,
    )
    out = damper_outputs_function().map(len(run.times))
    dcm, omega, _, _, energy, h_R = out(run.states.T, p)
    dcm = np.asarray(dcm).T.reshape(-1, 3, 3).transpose(0, 2, 1)
    traj = attitude_columns(
        run.times,
        dcm,
        run.states[:, 0:4],
        np.asarray(omega).T,
        euler_angles=len(run.times) <= 20_001,
    )
    traj["damper_displacement_m"] = run.states[:, 11]
    traj["total_energy_J"] = np.asarray(energy).ravel()
    traj["angular_momentum_Nms"] = np.linalg.norm(run.states[:, 7:10], axis=1)
    extra = {
        "final_nutation_deg": float(traj["nutation_angle_deg"].iloc[-1]),
        "initial_nutation_deg": float(traj["nutation_angle_deg"].iloc[0]),
    }
    return Result(
        case.name,
        "attitude",
        traj,
        make_summary(case.name, traj, extra=extra, failure=run.failure),
        run.failure,
    )


def simulate_attitude_case(case: AttitudeCase) -> Result:
    """Run a ``mode = "simulate"`` attitude case (rigid, PID or damper) -> Result."""
    if case.mode != "simulate":
        raise ValueError(
            f"simulate_attitude_case runs mode = 'simulate', got {case.mode!r}; use "
            "spaceflight.analysis.attitude_sweeps.run_attitude_case for sweeps"
        )
    if case.control is not None:
        return _pid_result(case)
    if case.damper is not None:
        return _damper_result(case)
    return _rigid_result(case)
