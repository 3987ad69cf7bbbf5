"""Benchmark: hermes-aoa-bank, compiled engine vs SciPy solve_ivp with NumPy, and vs its floor.

Issue 2, sec. 10 and issue 6: ``hermes-aoa-bank``, adaptive at rtol 1e-8, wall time
after the model is built, against a plain SciPy ``solve_ivp`` (RK45, rtol = atol = 1e-8)
with a NumPy right-hand side of the same equations (``benchmarks/numpy_point_mass.py``)
and the same terminal event (altitude 10 km): target >= 20x. Two baselines are timed:
the aerodynamic table through ``scipy.interpolate.RegularGridInterpolator``, and through
a hand-written bilinear interpolation (a tuned NumPy baseline; the issue's figure).

The floor (issue 6: within 1.3x): all of the engine's step attempts (accepted and
rejected, the same sequence) chained in one compiled call (``mapaccum`` of the same
dopri5 step, code-generated at -O2), without events, their location or any Python.

Also the whole ``spaceflight run`` process (target < 3 s), with and without plots.

Timed: only the integration from the interface to the 10 km event.
Not timed: case loading, ``build_system``, ``.functions`` and the compilation of the
engine's library (cached on disk); building the interpolators (baseline).

Usage::

    python benchmarks/bench_hermes_solve_ivp.py [--repeat 7] [--cli-repeat 3] [--skip-cli]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parent))

from numpy_point_mass import NumpyPointMass  # noqa: E402

from spaceflight.io.casefile import load_case  # noqa: E402
from spaceflight.mission.initial_state import initial_state  # noqa: E402
from spaceflight.simulate import dopri5, engine  # noqa: E402
from spaceflight.simulate.codegen import compile_function  # noqa: E402
from spaceflight.simulate.point_mass import settings_of  # noqa: E402
from spaceflight.simulate.point_mass_build import build_system  # noqa: E402

CASE = "hermes-aoa-bank"
TARGET_RATIO = 20.0
TARGET_CLI_S = 3.0
TARGET_FLOOR = 1.3


def floor_runner(fns, settings, x0, p, t_max, attempts):
    """All ``attempts`` step attempts of the engine in one compiled call (the floor)."""
    method = engine.method_functions(fns, settings)
    step = dopri5.step_function(fns.rhs, settings)  # the engine's step, without its events
    chained, backend = compile_function(
        step.mapaccum("chained_steps", attempts, 1), flags=("-O2",)
    )
    carry = [] if method["carry"] is None else np.asarray(method["carry"](0.0, x0, p)).ravel()
    z0 = np.concatenate(([0.0, settings.step], x0, carry))
    tol = np.array([settings.rtol, settings.atol])
    return (lambda: chained(z0, p, t_max, tol)), backend


def best_of(n: int, fn) -> tuple[float, object]:
    best, out = float("inf"), None
    for _ in range(n):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--cli-repeat", type=int, default=3)
    parser.add_argument("--skip-cli", action="store_true")
    args = parser.parse_args()

    case = load_case(CASE)
    assert case.simulation.formulation == "spherical" and case.simulation.integrator == "dopri5"
    settings = settings_of(case)
    t0 = time.perf_counter()
    system = build_system(case)
    fns = system.functions
    compiled = engine.compile_system(fns, settings)
    build_s = time.perf_counter() - t0
    vm = engine.compile_system(fns, settings, codegen=False)
    x0 = initial_state(case, system.model).state_vector("spherical")
    p = system.nominal_parameters()
    t_max = case.events.max_time
    print(f"case {CASE}: dopri5 rtol {settings.rtol:g} atol {settings.atol:g}, "
          f"max_step {settings.max_step:g} s; build + compile (not timed) {build_s:.2f} s, "
          f"backend {compiled.backend!r}")

    first = engine.integrate(fns, x0, p, t_max, settings, compiled=compiled)
    floor, floor_backend = floor_runner(fns, settings, x0, p, t_max, first.steps_attempted)
    runners = {
        "spaceflight": lambda: engine.integrate(fns, x0, p, t_max, settings, compiled=compiled),
        "spaceflight-vm": lambda: engine.integrate(fns, x0, p, t_max, settings, compiled=vm),
        "floor": floor,
    }
    baselines = {"RegularGridInterpolator aero": False, "hand-written bilinear aero": True}
    for label, hand in baselines.items():
        baseline = NumpyPointMass.from_system(system, hand_bilinear=hand)

        def event(t, x, baseline=baseline):
            return baseline.target_event(t, x)

        event.terminal = True
        event.direction = -1
        runners[label] = (lambda baseline=baseline, event=event: solve_ivp(
            baseline, (0.0, t_max), x0, method="RK45", rtol=1e-8, atol=1e-8, events=event,
            max_step=settings.max_step))

    # interleaved repetitions: machine load (shared CI runners) hits every runner alike
    best = {name: float("inf") for name in runners}
    outputs = {name: fn() for name, fn in runners.items()}  # warm-up
    for _ in range(args.repeat):
        for name, fn in runners.items():
            start = time.perf_counter()
            outputs[name] = fn()
            best[name] = min(best[name], time.perf_counter() - start)
    t_pkg, t_pkg_vm, run = best["spaceflight"], best["spaceflight-vm"], outputs["spaceflight"]
    t_end_pkg = run.events[-1].time_s
    print(f"spaceflight engine.integrate: best of {args.repeat}: {t_pkg * 1e3:.1f} ms "
          f"({len(run.times) - 1} accepted, {run.steps_rejected} rejected steps); "
          f"final event {run.events[-1].name} at {t_end_pkg:.3f} s")
    print(f"  (same on CasADi's virtual machine, no C code generation: {t_pkg_vm * 1e3:.1f} ms)")
    t_floor = best["floor"]
    ratio = t_pkg / t_floor
    verdict = "meets" if ratio <= TARGET_FLOOR else "MISSES"
    print(f"floor: the {run.steps_attempted} step attempts chained in one compiled call "
          f"(backend {floor_backend!r}): best of {args.repeat}: {t_floor * 1e3:.2f} ms; "
          f"ratio spaceflight / floor = {ratio:.2f}x ({verdict} the <= {TARGET_FLOOR}x target)")
    for label in baselines:
        t_sp, sol = best[label], outputs[label]
        t_end_sp = float(sol.t_events[0][0])
        print(f"scipy solve_ivp RK45 + NumPy rhs ({label}): best of {args.repeat}: "
              f"{t_sp * 1e3:.1f} ms ({sol.nfev} rhs calls, {sol.t.size - 1} steps); "
              f"10 km event at {t_end_sp:.3f} s")
        diff = abs(t_end_sp - t_end_pkg)
        sane = diff < 1.0
        print(f"  sanity: final times differ by {diff:.2e} s ({'OK' if sane else 'MISMATCH'}, "
              f"< 1 s); final speed {run.states[-1][3]:.3f} vs {sol.y[3, -1]:.3f} m/s")
        ratio = t_sp / t_pkg
        verdict = "meets" if ratio >= TARGET_RATIO else "MISSES"
        print(f"  ratio solve_ivp / spaceflight = {ratio:.1f}x ({verdict} the >= "
              f"{TARGET_RATIO:.0f}x target); against the virtual machine: {t_sp / t_pkg_vm:.1f}x")

    if args.skip_cli:
        return
    exe = shutil.which("spaceflight") or str(Path(sys.executable).with_name("spaceflight"))
    if not Path(exe).exists():
        print("spaceflight CLI not found: whole-process timing skipped")
        return
    out = Path(tempfile.mkdtemp(prefix="bench_hermes_"))
    env = dict(os.environ, MPLBACKEND="Agg")
    for label, extra in (("--no-plots", ["--no-plots"]), ("with plots", [])):
        cmd = [exe, "run", CASE, "--out", str(out / label.strip("-").replace(" ", "_")), *extra]

        def cli(cmd=cmd):
            done = subprocess.run(cmd, capture_output=True, text=True, env=env)
            if done.returncode not in (0, 1):
                raise RuntimeError(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr}")
            return done.returncode

        t_cli, code = best_of(args.cli_repeat, cli)
        verdict = "meets" if t_cli < TARGET_CLI_S else "MISSES"
        print(f"`spaceflight run {CASE} {' '.join(extra)}`: best of {args.cli_repeat}: "
              f"{t_cli:.2f} s, exit {code} ({verdict} the < {TARGET_CLI_S:.0f} s target)")
    shutil.rmtree(out, ignore_errors=True)


if __name__ == "__main__":
    main()
