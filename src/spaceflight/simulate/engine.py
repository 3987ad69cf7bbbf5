"""The simulation loop: chunks of compiled steps, event location, output sampling."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from spaceflight._numerics import bracketed_maximum
from spaceflight.simulate.codegen import compile_function
from spaceflight.simulate.events import EventSpec, locate
from spaceflight.simulate.integrators import (
    IntegratorSettings,
    chunk_function,
    single_step_function,
    step_function,
)
from spaceflight.simulate.result import Event


@dataclass(frozen=True)
class OdeSystem:
    """A closed-loop system ready to integrate.

    Parameters
    ----------
    rhs : casadi.Function
        ``rhs(t, x, p) -> xdot``.
    events : casadi.Function
        ``events(t, x, p) -> e`` (one row per entry of ``event_specs``).
    outputs : casadi.Function
        ``outputs(t, x, p) -> y`` (one row per entry of ``output_names``).
    output_names : tuple of str
        Output column names, with units (``altitude_m``).
    event_specs : tuple of EventSpec
    """

    rhs: ca.Function
    events: ca.Function
    outputs: ca.Function
    output_names: tuple[str, ...]
    event_specs: tuple[EventSpec, ...]


@dataclass(frozen=True)
class Integration:
    """Raw outcome of :func:`integrate`: accepted points and what happened.

    ``times`` (n,), ``states`` (n, nx) and ``segment`` (n,) give every accepted point;
    ``parameters[k]`` is the parameter vector in force on segment k (a ``flip`` event
    starts a new segment). ``failure`` is None or "t = ... s: cause".
    """

    times: np.ndarray
    states: np.ndarray
    segment: np.ndarray
    parameters: list[np.ndarray]
    events: list[Event]
    failure: str | None
    steps_rejected: int = 0
    extras: dict = field(default_factory=dict)


@dataclass
class Compiled:
    """The Functions the loop calls, built once per (system, settings).

    ``step``, ``single``, ``events`` and ``outputs`` are compiled to C where a compiler
    exists (:mod:`spaceflight.simulate.codegen`); ``backend`` says how they run.
    """

    step: ca.Function
    chunk: ca.Function
    single: ca.Function
    events: ca.Function
    outputs: ca.Function
    events_map: ca.Function
    backend: str


_CHUNK = 64


def compile_system(
    system: OdeSystem, settings: IntegratorSettings, codegen: bool = True
) -> Compiled:
    """Build (and, where a C compiler exists, compile) the Functions of ``system``.

    The chunk of ``_CHUNK`` steps chains the compiled step with ``mapaccum``.

    Parameters
    ----------
    system : OdeSystem
    settings : IntegratorSettings
        The integrator whose step is built.
    codegen : bool
        Compile to C when a compiler exists (otherwise CasADi's virtual machine runs).

    Returns
    -------
    Compiled
    """
    step, backend = compile_function(step_function(system.rhs, settings), codegen)
    single, _ = compile_function(single_step_function(system.rhs), codegen)
    events, _ = compile_function(system.events, codegen)
    outputs, _ = compile_function(system.outputs, codegen)
    return Compiled(
        step=step,
        chunk=chunk_function(step, _CHUNK),
        single=single,
        events=events,
        outputs=outputs,
        events_map=events.map(_CHUNK),
        backend=backend,
    )


def _first_crossing(
    specs: tuple[EventSpec, ...], column: np.ndarray, armed: list[bool]
) -> tuple[int, list[int]] | None:
    """First step with an event crossing, vectorised over the chunk.

    ``column[:, 0]`` holds the event values before the chunk, ``column[:, k + 1]`` those
    after step k. Events with an ``arm_margin`` count only after the step at which they
    are armed; ``armed`` is updated in place up to the returned step.
    """
    before, after = column[:, :-1], column[:, 1:]
    direction = np.array([s.direction for s in specs])[:, None]
    with np.errstate(invalid="ignore"):
        down = (before > 0.0) & (after <= 0.0) & (direction <= 0)
        up = (before < 0.0) & (after >= 0.0) & (direction >= 0)
    cross = down | up
    n = after.shape[1]
    arm_step = np.full(len(specs), -1)
    for j, spec in enumerate(specs):
        if not armed[j]:
            below = np.flatnonzero(after[j] < -spec.arm_margin)
            arm_step[j] = below[0] if below.size else n
            cross[j, : arm_step[j] + 1] = False
    steps = np.flatnonzero(cross.any(axis=0))
    last = steps[0] if steps.size else n - 1
    for j in range(len(specs)):
        if not armed[j] and arm_step[j] <= last:
            armed[j] = True
    if not steps.size:
        return None
    return int(steps[0]), [int(j) for j in np.flatnonzero(cross[:, steps[0]])]


def integrate(
    system: OdeSystem,
    x0: np.ndarray,
    p0: np.ndarray,
    t_max: float,
    settings: IntegratorSettings,
    t0: float = 0.0,
    progress: Callable[[float], None] | None = None,
    compiled: Compiled | None = None,
) -> Integration:
    """Integrate ``system`` from ``(t0, x0)`` until a stop event, a failure or ``t_max``.

    Events are checked at every accepted step and located inside it by root finding
    (:func:`spaceflight.simulate.events.locate`), never by the output step; when several
    cross in one step the earliest is handled. A non-finite state stops the run as a
    failure at the last finite point, and a failure condition already met at ``t0``
    stops it at once.

    Parameters
    ----------
    system : OdeSystem
        Right-hand side, events and outputs.
    x0 : numpy.ndarray
        Initial state in the system's layout, SI.
    p0 : numpy.ndarray
        Parameter vector (flip events change it segment by segment).
    t_max : float
        Time limit, [s]; reaching it records a ``time_limit`` event.
    settings : IntegratorSettings
        Method and tolerances.
    t0 : float
        Initial time, [s].
    progress : callable, optional
        ``progress(t)`` after each chunk of steps, t in [s].
    compiled : Compiled, optional
        Pre-built Functions (:func:`compile_system`); built here when omitted.

    Returns
    -------
    Integration
        Accepted points, parameter segments, events and the failure message (or None).
    """
    c = compiled or compile_system(system, settings)
    tol = np.array([settings.rtol, settings.atol])
    p = np.asarray(p0, dtype=float).copy()
    params = [p.copy()]
    x = np.asarray(x0, dtype=float).copy()
    t = float(t0)
    times, states, segs = [t], [x.copy()], [0]
    specs = system.event_specs
    e_prev = np.asarray(c.events(t, x, p)).ravel()
    armed = [s.arm_margin is None for s in specs]
    events: list[Event] = []
    failure: str | None = None
    rejected = 0
    h = settings.step
    if not np.all(np.isfinite(x)):
        failure = f"t = {t:.3f} s: initial state is not finite ({x})"
    for j, spec in enumerate(specs):  # a failure condition already met at the start
        if failure is None and spec.action == "failure" and not e_prev[j] > 0.0:
            failure = f"t = {t:.3f} s: {spec.message or spec.name}"
            events.append(Event(spec.name, t))
    while failure is None:
        z_all, rec = c.chunk(np.concatenate(([t, h], x)), p, t_max, tol)
        rec = np.asarray(rec)
        z_last = np.asarray(z_all[:, -1]).ravel()
        acc = (rec[-2] > 0.5) & (rec[-1] > 0.0)
        rejected += int(np.sum(rec[-2] < 0.5))
        rt, rx = rec[0, acc], rec[1:-2, acc]
        bad = ~np.all(np.isfinite(rx), axis=0)
        if bad.any():
            k_bad = int(np.argmax(bad))
            rt, rx = rt[:k_bad], rx[:, :k_bad]
            failure = (
                f"t = {rt[-1] if rt.size else t:.3f} s: the state became NaN/inf "
                "(non-finite right-hand side)"
            )
        stop_here = None
        if rt.size:
            ev = np.asarray(
                c.events_map(
                    np.pad(rt, (0, _CHUNK - rt.size), mode="edge"),
                    np.pad(rx, ((0, 0), (0, _CHUNK - rt.size)), mode="edge"),
                    p,
                )
            )[:, : rt.size]
            column = np.concatenate((e_prev[:, None], ev), axis=1)
            stop_here = _first_crossing(specs, column, armed)
        if stop_here is None and rt.size == 0 and failure is None:
            h_next = float(z_last[1])
            if not np.isfinite(h_next) or h_next < 1e-10:
                failure = (
                    f"t = {t:.3f} s: the step size collapsed to {h_next:.3g} s "
                    "(non-finite or stiff right-hand side)"
                )
                break
        attempted = len(times) + rejected
        if (
            failure is None
            and stop_here is None
            and rt.size == _CHUNK
            and (np.all(np.diff(np.concatenate(([t], rt))) < settings.min_step))
        ):
            failure = (
                f"t = {rt[-1]:.6f} s: the step size stays below {settings.min_step:g} s "
                "(a discontinuous or stiff right-hand side; in the Cartesian form, lift in "
                "exactly vertical flight, where the bank angle is undefined)"
            )
        elif failure is None and attempted > settings.max_steps:
            failure = f"t = {t:.3f} s: step budget of {settings.max_steps} steps exceeded"
        if stop_here is None:
            times.extend(rt.tolist())
            states.extend(rx.T.copy())
            segs.extend([len(params) - 1] * rt.size)
            if rt.size:
                e_prev = ev[:, -1]
                t, x = float(rt[-1]), rx[:, -1].copy()
            h = float(z_last[1])
            if progress is not None:
                progress(t)
            if failure is None and t >= t_max - 1e-12:
                events.append(Event("time_limit", t))
                break
            continue
        k, hits = stop_here
        times.extend(rt[:k].tolist())
        states.extend(rx[:, :k].T.copy())
        segs.extend([len(params) - 1] * k)
        t_a, x_a = (float(rt[k - 1]), rx[:, k - 1]) if k > 0 else (t, x)
        # several events may cross inside one step: the earliest one is handled
        located = [
            (*locate(c.single, c.events, j, t_a, x_a, p, float(rt[k]) - t_a), j) for j in hits
        ]
        t_e, x_e, j = min(located, key=lambda item: item[0])
        times.append(t_e)
        states.append(x_e)
        segs.append(len(params) - 1)
        spec = specs[j]
        events.append(Event(spec.name, t_e))
        t, x = t_e, x_e.copy()
        h = max(float(rt[k]) - t_a, 1e-6)
        if spec.action in ("stop", "goto"):
            break
        if spec.action == "failure":
            failure = f"t = {t_e:.3f} s: {spec.message or spec.name}"
            break
        if spec.action == "flip":
            p = p.copy()
            p[spec.flip_index] = -p[spec.flip_index]
            params.append(p.copy())
            # the flipped point starts the new segment as well
            times.append(t_e)
            states.append(x_e.copy())
            segs.append(len(params) - 1)
        e_prev = np.asarray(c.events(t, x, p)).ravel()
        if spec.action != "flip":
            # the located crossing must not trigger again from its own root; after a flip
            # the event function has jumped away from zero and keeps its true value
            e_prev[j] = 0.0
        if progress is not None:
            progress(t)
    return Integration(
        times=np.asarray(times),
        states=np.asarray(states),
        segment=np.asarray(segs),
        parameters=params,
        events=events,
        failure=failure,
        steps_rejected=rejected,
    )


def sample(
    system: OdeSystem,
    run: Integration,
    output_step: float,
    compiled: Compiled | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Outputs on a regular grid plus every event time and the final time.

    Each sample is taken by one integrator step from the preceding accepted point, so
    it carries the integration's own accuracy and the trajectory does not depend on the
    output grid.

    Parameters
    ----------
    system : OdeSystem
    run : Integration
        The run to sample.
    output_step : float
        Grid spacing, [s].
    compiled : Compiled, optional
        Compiled Functions of the run (faster); the system's own otherwise.

    Returns
    -------
    times : numpy.ndarray, shape (n,)
    outputs : numpy.ndarray, shape (n, n_outputs)
    """
    single = compiled.single if compiled else single_step_function(system.rhs)
    outputs = compiled.outputs if compiled else system.outputs
    t_first, t_last = run.times[0], run.times[-1]
    grid = np.arange(t_first, t_last, output_step)
    grid = np.union1d(grid, [e.time_s for e in run.events] + [t_last])
    # index of the last accepted point at or before each sample (within its segment)
    idx = np.searchsorted(run.times, grid, side="right") - 1
    idx = np.clip(idx, 0, len(run.times) - 1)
    t_k = run.times[idx]
    x_k = run.states[idx].T
    p_k = np.stack([run.parameters[s] for s in run.segment[idx]], axis=1)
    h = grid - t_k
    n = grid.size
    xs = np.asarray(single.map(n)(t_k, x_k, p_k, h))
    ys = np.asarray(outputs.map(n)(grid, xs, p_k))
    return grid, ys.T


def peak(
    system: OdeSystem,
    run: Integration,
    name: str,
    compiled: Compiled | None = None,
    sampled: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[float, float]:
    """Largest value of one output over the run, located independently of the output grid.

    The candidates are the largest value at the integrator's accepted points and, when
    given, the largest sampled value; around each, the output along the integrator's own
    step (:func:`~spaceflight.simulate.integrators.single_step_function`) is maximised
    over the neighbouring steps by golden-section search to 1 ms.

    Parameters
    ----------
    system : OdeSystem
    run : Integration
    name : str
        Output column name (``"heat_flux_W_m2"``).
    compiled : Compiled, optional
    sampled : (times, values), optional
        A sampled history of the same output, to add its maximum as a candidate.

    Returns
    -------
    value : float
        The peak, in the output's unit.
    time : float
        Its time, [s].
    """
    single = compiled.single if compiled else single_step_function(system.rhs)
    outputs = compiled.outputs if compiled else system.outputs
    col = system.output_names.index(name)
    n = run.times.size
    p_k = np.stack([run.parameters[s] for s in run.segment], axis=1)
    values = np.asarray(outputs.map(n)(run.times, run.states.T, p_k))[col]

    def at(t: float) -> float:
        k = int(np.clip(np.searchsorted(run.times, t, side="right") - 1, 0, n - 1))
        p = run.parameters[run.segment[k]]
        x = single(run.times[k], run.states[k], p, t - run.times[k])
        return float(outputs(t, x, p)[col])

    candidates = [float(run.times[int(np.argmax(values))])]
    if sampled is not None and len(sampled[0]):
        candidates.append(float(sampled[0][int(np.argmax(sampled[1]))]))
    best = (float(values.max()), float(run.times[int(np.argmax(values))]))
    for t_c in candidates:
        k = int(np.searchsorted(run.times, t_c))
        lo, hi = run.times[max(k - 1, 0)], run.times[min(k + 1, n - 1)]
        if hi > lo:
            t_peak, value = bracketed_maximum(at, lo, hi, xtol=1e-3)
            if value > best[0]:
                best = (float(value), float(t_peak))
    return best
