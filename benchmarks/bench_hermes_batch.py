"""Benchmark: 10,000 dispersed runs of hermes-aoa-bank in one batch (issue 6).

Dispersions (issue 2, sec. 10): initial flight-path angle +-0.1 deg, density x(1 +- 10 %),
CL x(1 +- 5 %). Prints the batch wall time after the model is built and compiled and
the process's peak resident memory after it (targets: < 30 s and < 1 GB on the 2-core
machine), and, side by side in the same process, the time of a plain Python loop over
single runs of the same compiled engine (measured on a subset and scaled), with their
ratio. The batch's constraint peaks (heat flux, dynamic pressure) are located between
steps as in single runs.

Run: ``.venv/bin/python benchmarks/bench_hermes_batch.py [--runs 10000]``
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from spaceflight.analysis.dispersion import monte_carlo
from spaceflight.io.casefile import load_case
from spaceflight.mission.initial_state import initial_state
from spaceflight.simulate.engine import compile_system, integrate
from spaceflight.simulate.point_mass import settings_of
from spaceflight.simulate.point_mass_build import build_system

TARGET_S = 30.0
TARGET_MB = 1024.0


def peak_rss_mb() -> float:
    """Peak resident memory of this process so far, [MB] (Linux reports kB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--loop-sample", type=int, default=50)
    args = parser.parse_args()
    case = load_case("hermes-aoa-bank")
    monte_carlo(case, runs=4)  # build and compile (cached) before timing
    rss_before = peak_rss_mb()
    started = time.perf_counter()
    mc = monte_carlo(case, runs=args.runs)
    batch_s = time.perf_counter() - started
    rss_after = peak_rss_mb()

    system = build_system(case)
    fns = system.functions
    settings = settings_of(case)
    compiled = compile_system(fns, settings)
    x0 = initial_state(case, system.model).state_vector("spherical")
    p0 = system.nominal_parameters()
    started = time.perf_counter()
    for _ in range(args.loop_sample):
        integrate(fns, x0, p0, case.events.max_time, settings, compiled=compiled)
    loop_s = (time.perf_counter() - started) / args.loop_sample * args.runs

    stats = mc.statistics()
    print(f"backend: {mc.backend}")
    verdict = "meets" if batch_s < TARGET_S else "MISSES"
    print(f"batch of {args.runs} dispersed runs, one call: {batch_s:.2f} s ({verdict} the "
          f"< {TARGET_S:.0f} s target)")
    verdict = "meets" if rss_after < TARGET_MB else "MISSES"
    print(f"peak resident memory: {rss_after:.0f} MB after the batch, {rss_before:.0f} MB "
          f"before it ({verdict} the < {TARGET_MB:.0f} MB target)")
    print(f"Python loop of single runs (scaled from {args.loop_sample}, no peaks): "
          f"{loop_s:.2f} s")
    print(f"ratio loop / batch: {loop_s / batch_s:.1f}x")
    print(f"end events: {sorted(set(mc.runs['end_event']))}")
    for col in ("end_time_s", "mach", "max_heat_flux_W_m2", "max_dynamic_pressure_Pa"):
        row = stats.loc[col]
        print(f"{col:26s} mean {row['mean']:.5g}  std {row['std']:.3g}  min {row['min']:.5g}  "
              f"max {row['max']:.5g}")
    print(f"share within 440 kW/m2: {np.mean(mc.runs['max_heat_flux_W_m2'] <= 440e3):.3f}")


if __name__ == "__main__":
    main()
