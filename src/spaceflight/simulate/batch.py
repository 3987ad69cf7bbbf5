"""Batches: many runs of one model in one call (Monte Carlo, sweeps).

All runs advance together through the simulator's compiled chunk Function mapped over
the batch (``Function.map``), so a thousand dispersed trajectories cost a handful of
calls into compiled code rather than a thousand Python loops. Each run keeps its own
adaptive step; terminal events (``stop`` and ``failure`` actions) are located per run
by the same root finder as single runs, after which the run's end time is frozen and its
further steps are no-ops. Recording and bank-reversal events are not handled in batches.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from spaceflight.simulate.engine import _CHUNK, Compiled, OdeSystem, _first_crossing, compile_system
from spaceflight.simulate.integrators import IntegratorSettings


@dataclass(frozen=True)
class BatchResult:
    """Per-run outcome of :func:`integrate_batch` (arrays over the batch).

    Attributes
    ----------
    end_time : numpy.ndarray (M,)
        Time of the terminal event or of the time limit, [s].
    end_state : numpy.ndarray (M, nx)
        State at the end.
    end_event : list of str
        Name of the event that ended each run (``"time_limit"`` if none).
    end_outputs : numpy.ndarray (M, n_outputs)
        Outputs at the end, columns as ``system.output_names``.
    peak_outputs : numpy.ndarray (M, n_outputs)
        Largest value of each output over the run's accepted steps.
    failure : list of (str or None)
        Physics-failure message of each run.
    """

    end_time: np.ndarray
    end_state: np.ndarray
    end_event: list[str]
    end_outputs: np.ndarray
    peak_outputs: np.ndarray
    failure: list[str | None]


def integrate_batch(
    system: OdeSystem,
    initial_states: np.ndarray,
    parameters: np.ndarray,
    t_max: float,
    settings: IntegratorSettings,
    compiled: Compiled | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> BatchResult:
    """Integrate M runs of ``system`` together.

    Parameters
    ----------
    system : OdeSystem
    initial_states : numpy.ndarray, shape (M, nx)
        Initial state of each run, SI.
    parameters : numpy.ndarray, shape (M, np)
        Parameter vector of each run.
    t_max : float
        Time limit, [s].
    settings : IntegratorSettings
    compiled : Compiled, optional
        Pre-built Functions (from :func:`~spaceflight.simulate.engine.compile_system`).
    progress : callable, optional
        ``progress(finished_runs, total_runs)`` after each chunk.
    """
    c = compiled or compile_system(system, settings)
    x0 = np.asarray(initial_states, dtype=float)
    p = np.asarray(parameters, dtype=float)
    m, nx = x0.shape
    specs = system.event_specs
    terminal = np.array([j for j, s in enumerate(specs) if s.action in ("stop", "failure", "goto")])
    terminal_specs = tuple(specs[j] for j in terminal)
    armed = [[s.arm_margin is None for s in terminal_specs] for _ in range(m)]
    tol = np.array([settings.rtol, settings.atol])
    z = np.vstack((np.zeros(m), np.full(m, settings.step), x0.T))
    alive = np.ones(m, dtype=bool)
    end_event = ["time_limit"] * m
    failure: list[str | None] = [None] * m
    e_prev = np.asarray(c.events.map(m)(z[0], z[2:], p.T))
    peak = np.asarray(c.outputs.map(m)(z[0], z[2:], p.T)).T.copy()
    threads = max(1, min(os.cpu_count() or 1, 8))
    while alive.any():
        run = np.flatnonzero(alive)  # only the runs still flying are integrated
        n = run.size
        chunk, events_all, outputs_all = _maps(c, n, threads)
        p_rep = np.repeat(p[run], _CHUNK, axis=0).T
        # the chunk's non-accumulated inputs are per step: give each run its 64 columns
        z_all, rec = chunk(z[:, run], p_rep, np.full((1, n * _CHUNK), float(t_max)), tol)
        rec = np.asarray(rec)
        z_next = np.asarray(z_all).reshape(nx + 2, n, _CHUNK)[:, :, -1]
        t_rec, x_rec = rec[0], rec[1 : 1 + nx]
        acc = ((rec[-2] > 0.5) & (rec[-1] > 0.0)).reshape(n, _CHUNK)
        ev = np.asarray(events_all(t_rec, x_rec, p_rep)).reshape(-1, n, _CHUNK)
        out = np.asarray(outputs_all(t_rec, x_rec, p_rep)).reshape(-1, n, _CHUNK)
        # crossings between consecutive records (a rejected step repeats its state), by
        # the single-run engine's own detector, with each run's arming state
        first: dict[int, tuple[int, list[int]]] = {}
        now = ev[terminal]
        before = np.concatenate((e_prev[terminal][:, run, None], now[:, :, :-1]), axis=2)
        sign_change = ((np.sign(before) != np.sign(now)) & acc[None]).any(axis=(0, 2))
        unarmed = np.array([not all(armed[i]) for i in run])
        for r in np.flatnonzero(sign_change | unarmed):
            column = np.concatenate((e_prev[terminal, run[r], None], ev[terminal, r]), axis=1)
            column[:, 1:][:, ~acc[r]] = column[:, :-1][:, ~acc[r]]  # hold across rejections
            found = _first_crossing(terminal_specs, column, armed[run[r]])
            if found is not None:
                first[r] = (found[0], [int(terminal[q]) for q in found[1]])
        e_prev[:, run] = ev[:, :, -1]
        # peaks over the accepted steps before each run's terminal event (the event state
        # itself enters through the end outputs)
        stop_k = np.array([first[r][0] if r in first else _CHUNK for r in range(n)])
        valid = acc & (np.arange(_CHUNK)[None, :] < stop_k[:, None])
        peak[run] = np.maximum(peak[run], np.where(valid[None], out, -np.inf).max(axis=2).T)
        for r in range(n):
            if r in first:
                continue
            i = run[r]
            z[:, i] = z_next[:, r]
            if not np.all(np.isfinite(z[:, i])):
                alive[i] = False
                failure[i] = f"t = {z[0, i]:.3f} s: the state became NaN/inf"
            elif z[0, i] >= t_max - 1e-12:
                alive[i] = False
        if first:
            # locate every candidate event of every stopping run at once; keep the earliest
            pairs = [(r, k, j) for r, (k, js) in first.items() for j in js]
            rr = np.array([q[0] for q in pairs])
            kk = np.array([q[1] for q in pairs])
            which = np.array([q[2] for q in pairs])
            col = rr * _CHUNK + kk
            prev_col = np.maximum(col - 1, 0)
            t_a = np.where(kk > 0, t_rec[prev_col], z[0, run[rr]])
            x_a = np.where(kk > 0, x_rec[:, prev_col], z[2:, run[rr]])
            t_e, x_e = _locate_many(c, which, t_a, x_a, p[run[rr]], t_rec[col] - t_a)
            for r in first:
                q = min(np.flatnonzero(rr == r), key=lambda idx: t_e[idx])
                i = run[r]
                z[0, i], z[2:, i] = t_e[q], x_e[:, q]
                alive[i] = False
                spec = specs[which[q]]
                end_event[i] = spec.name
                if spec.action == "failure":
                    failure[i] = f"t = {t_e[q]:.3f} s: {spec.message or spec.name}"
        if progress is not None:
            progress(int(m - alive.sum()), m)
    end_outputs = np.asarray(c.outputs.map(m)(z[0], z[2:], p.T)).T
    peak = np.maximum(peak, end_outputs)
    return BatchResult(z[0].copy(), z[2:].T.copy(), end_event, end_outputs, peak, failure)


def _maps(c: Compiled, n: int, threads: int):
    """The chunk, events and outputs Functions mapped over ``n`` runs (threads over cores)."""
    mode = "thread" if threads > 1 and n > 1 else "serial"
    extra = (threads,) if mode == "thread" else ()
    return (c.chunk.map(n, mode, *extra), c.events.map(n * _CHUNK), c.outputs.map(n * _CHUNK))


def _locate_many(
    c: Compiled,
    which: np.ndarray,
    t_a: np.ndarray,
    x_a: np.ndarray,
    p: np.ndarray,
    h_max: np.ndarray,
    iterations: int = 48,
):
    """Event roots of many runs at once by bisection on the integrator's own step.

    Run n's event function ``which[n]`` changes sign over ``[0, h_max[n]]`` from the
    accepted point ``(t_a[n], x_a[:, n])``; 48 halvings resolve the time to below
    1e-12 of the step. Returns the event times (n,) and states (nx, n).
    """
    n = t_a.size
    single = c.single.map(n)
    events = c.events.map(n)
    rows = which, np.arange(n)
    lo = np.zeros(n)
    hi = h_max.astype(float).copy()
    f_lo = np.asarray(events(t_a, x_a, p.T))[rows]
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = np.asarray(events(t_a + mid, single(t_a, x_a, p.T, mid), p.T))[rows]
        same = np.sign(f_mid) == np.sign(f_lo)
        lo = np.where(same, mid, lo)
        f_lo = np.where(same, f_mid, f_lo)
        hi = np.where(same, hi, mid)
    return t_a + hi, np.asarray(single(t_a, x_a, p.T, hi))
