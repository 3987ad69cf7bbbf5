"""Benchmark: the whole 6-DoF launcher flight against RocketPy's Calisto and SciPy solve_ivp.

Issue 8, "Performance": ``scott-launcher``, the controlled flight of Table 2 (seed
004: three burns under TVC control at 100 Hz, the RCS pointing manoeuvre, injection)
with every spent stage flown to impact, side by side in one run with

- RocketPy's documented single flight, Calisto (``benchmarks/rocketpy_calisto.py``:
  rail, burn, coast, parachutes, impact), target: ours at least as fast; skipped when
  RocketPy or its data files (``--data``) are absent;
- the same model driven by SciPy ``solve_ivp``: each phase the engine flew (the main
  body's and every spent stage's), from the same entry state and parameter vector, its
  own CasADi right-hand side ``rhs(t, x, P)`` and event Functions evaluated from
  ``solve_ivp`` (DOP853 at the case's rtol and atol, its max_step), the zero-order hold
  applied at every 10 ms sample instant (``solve_ivp`` restarted on each sample
  interval, the held commands updated by the phase's ``sample`` Function, as the
  engine does); target: ours at least 10x faster.

The shipped case's controller runs at 100 Hz with a zero-order hold, its phases taking
one RK4 step per 10 ms hold interval (``simulation.sampled_integrator``; the spent
bodies DOP853); the same case with the controller continuous (``control.sample_rate =
0``, DOP853 throughout) is timed too. The runs are interleaved (each repeat runs ours,
the continuous variant and RocketPy once), so that both tools see the same load.

Timed: ``run_launcher_case`` whole (mass checks, every phase and spent body, their
output samples, the summary), after a warm-up run that builds the phases, compiles
their C code (cached on disk) and runs the 3-DoF reference case once: the case model
keeps its built phases and programme, as RocketPy's ``Flight`` is timed on a rocket
already built. The warm-up's time is printed too. The solve_ivp driver does
not replay the phase logic (jumps, spawns): it starts each phase where the engine did.

Usage::

    python benchmarks/bench_launcher_6dof.py [--data /path/to/RocketPy/data] [--repeat 3]
        [--skip-scipy]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))

from spaceflight.io.casefile import load_case  # noqa: E402
from spaceflight.simulate import launcher as launcher_run  # noqa: E402
from spaceflight.simulate.phased import Flight, fly  # noqa: E402

CASE = "scott-launcher"
TARGET_ROCKETPY = 1.0
TARGET_SCIPY = 10.0


def _flights(case) -> list[Flight]:
    """The engine's flights of the case (main body and every spawned body), untimed."""
    from spaceflight.simulate.launcher_build import initial_state, launcher_mission

    mission = launcher_mission(case)
    first = mission.build(mission.first_phase())
    flight = fly(mission, initial_state(case, first), 0.0)
    out = [flight]
    for spawn in flight.spawns:
        out.append(fly(mission, spawn.state, spawn.time, spawn.phase, spawn.name))
    return out


def _phase_solve_ivp(phase_run, settings) -> tuple[float, int]:
    """One phase by solve_ivp from the engine's entry state: (end time [s], rhs calls)."""
    fns = phase_run.system.closed_loop.system
    run = phase_run.run
    t0, x = float(run.times[0]), np.array(run.states[0], dtype=float)
    p = np.asarray(run.parameters[0], dtype=float)
    t_end = float(run.times[-1]) + 1.0  # beyond the engine's end: the event stops it

    def rhs(t, y):
        return np.asarray(fns.rhs(t, y, p)).ravel()

    terminal = [k for k, s in enumerate(fns.event_specs) if s.action != "record"]
    cache: dict[str, object] = {"key": None, "value": None}

    def values(t, y):  # every event row in one call, shared by the event functions
        key = (t, y.tobytes())
        if cache["key"] != key:
            cache["key"], cache["value"] = key, np.asarray(fns.events(t, y, p)).ravel()
        return cache["value"]

    events = []
    for k in terminal:

        def event(t, y, k=k):
            return float(values(t, y)[k])

        event.terminal = True
        event.direction = fns.event_specs[k].direction
        events.append(event)
    period = fns.sample_period
    calls, t = 0, t0
    while t < t_end:
        if fns.sample is not None:
            x = np.asarray(fns.sample(t, x, p)).ravel()
            t_next = min((np.floor(t / period + 1e-9) + 1.0) * period, t_end)
        else:
            t_next = t_end
        sol = solve_ivp(rhs, (t, t_next), x, method="DOP853", rtol=settings.rtol,
                        atol=settings.atol, max_step=settings.max_step, events=events)  # fmt: skip
        calls += sol.nfev
        x, t = sol.y[:, -1], float(sol.t[-1])
        if sol.status == 1:  # a terminal event
            return t, calls
    return t, calls


def _continuous():
    """The shipped case with the controller continuous (``control.sample_rate = 0``)."""
    from spaceflight.io.casefile import read_case, validate_case
    from spaceflight.mission.launcher import LauncherCase

    loaded = read_case(CASE)
    raw = dict(loaded.raw, control=dict(loaded.raw["control"], sample_rate="0 Hz"))
    return validate_case(LauncherCase, raw, CASE, loaded.folder)


def _case_runner(case, label: str):
    """A warmed-up callable timing ``run_launcher_case(case)`` once (wall [s], result)."""
    start = time.perf_counter()
    launcher_run.run_launcher_case(case)  # warm-up: C code, the reference run
    print(f"spaceflight {label}: first run, with compilation and the reference: "
          f"{time.perf_counter() - start:.1f} s")  # fmt: skip

    def run():
        start = time.perf_counter()
        result = launcher_run.run_launcher_case(case)
        return time.perf_counter() - start, result

    return run


def _describe(label: str, median: float, repeat: int, result) -> None:
    end = result.summary["events"][-1]
    bodies = ", ".join(f"{b['name']} {b['end_event']} at {b['end_time_s']:.1f} s"
                       for b in result.summary["bodies"])  # fmt: skip
    apogee = result.summary["orbit"]["apogee_altitude_m"] / 1e3
    print(f"spaceflight {label}: whole flight, median of {repeat}: {median:.3f} s; main body "
          f"{end['name']} at {end['time_s']:.1f} s; {bodies}; injection-orbit apogee "
          f"{apogee:.2f} km; failure {result.failure}")  # fmt: skip


def _peer_runner(data):
    """RocketPy's Calisto flight as a warmed-up callable, or None (with the reason)."""
    try:
        import rocketpy  # noqa: F401
        from rocketpy_calisto import flight_runner
    except ImportError:
        print("RocketPy not installed: the Calisto comparison is skipped")
        return None
    if data is None or not (Path(data) / "motors").is_dir():
        print("RocketPy's data folder not given (--data or ROCKETPY_DATA): skipped")
        return None
    fly = flight_runner(Path(data))
    return lambda: fly()[0]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=os.environ.get("ROCKETPY_DATA"))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--skip-scipy", action="store_true")
    args = parser.parse_args()

    case = load_case(CASE)
    labels = {"100 Hz": f"{CASE} (100 Hz zero-order hold)",
              "continuous": f"{CASE} with control.sample_rate = 0 (continuous)"}  # fmt: skip
    runners = {"100 Hz": _case_runner(case, labels["100 Hz"]),
               "continuous": _case_runner(_continuous(), labels["continuous"])}  # fmt: skip
    peer = _peer_runner(args.data)
    # interleaved: every repeat runs each side once, so both see the same machine load
    times: dict[str, list[float]] = {k: [] for k in runners}
    peer_times: list[float] = []
    results = {}
    for _ in range(args.repeat):
        for key, run in runners.items():
            seconds, results[key] = run()
            times[key].append(seconds)
        if peer is not None:
            peer_times.append(peer())
    medians = {k: statistics.median(v) for k, v in times.items()}
    for key in runners:
        _describe(labels[key], medians[key], args.repeat, results[key])
    ours = medians["100 Hz"]
    if peer is not None:
        peer_s = statistics.median(peer_times)
        print(f"RocketPy Calisto, whole flight (interleaved with ours): median {peer_s:.3f} s "
              f"of {args.repeat}")  # fmt: skip
        for label, mine in medians.items():
            ratio = peer_s / mine
            verdict = "meets" if ratio >= TARGET_ROCKETPY else "MISSES"
            print(f"  ratio RocketPy / spaceflight ({label}) = {ratio:.2f}x ({verdict} "
                  f"the >= {TARGET_ROCKETPY:g}x target)")  # fmt: skip

    if args.skip_scipy:
        return 0
    settings = launcher_run.launcher_mission(case).settings
    flights = _flights(case)
    phases = [f for flight in flights for f in flight.phases]
    start = time.perf_counter()
    calls, worst = 0, 0.0
    for phase_run in phases:
        t_ivp, n = _phase_solve_ivp(phase_run, settings)
        calls += n
        worst = max(worst, abs(t_ivp - float(phase_run.run.times[-1])))
    scipy_s = time.perf_counter() - start
    ratio = scipy_s / ours
    verdict = "meets" if ratio >= TARGET_SCIPY else "MISSES"
    print(
        f"scipy solve_ivp DOP853 on the model's CasADi rhs ({len(phases)} phases, "
        f"{calls} rhs calls, one run): {scipy_s:.2f} s; phase end times within "
        f"{worst:.2e} s of the engine's"
    )
    print(
        f"  ratio solve_ivp / spaceflight = {ratio:.1f}x ({verdict} the >= "
        f"{TARGET_SCIPY:g}x target)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
