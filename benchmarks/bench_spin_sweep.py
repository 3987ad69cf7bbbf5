"""Benchmark: the Fig. 7 spin-rate sweep (``isee3-spin-sweep``: 40 spin rates x 9000 s).

Target (issue 3 §7): under 60 s on the 2-core CI machine. Times, in one run, the shipped
case over all cores and the same sweep on one core, and prints both, the ratio and the
target check. A plain-baseline comparison is included: SciPy's ``solve_ivp`` (DOP853,
rtol 1e-10) calling the same compiled closed-loop right-hand side the engine integrates,
for the 20 rpm case only, with its time scaled to the 40 cases.

Usage::

    python benchmarks/bench_spin_sweep.py [--skip-scipy]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from spaceflight.analysis.attitude_sweeps import spin_rate_sweep
from spaceflight.io.casefile import load_case
from spaceflight.simulate.attitude_build import build_attitude

TARGET_S = 60.0


def scipy_one_case(case) -> float:
    from scipy.integrate import solve_ivp

    rate = max(case.sweep.spin_rates)
    c = case.model_copy(update={"initial": case.initial.model_copy(update={"spin_rate": rate})})
    b = build_attitude(c)
    f = b.loop.system.rhs
    p = b.p0
    start = time.perf_counter()
    solve_ivp(
        lambda t, x: np.asarray(f(t, x, p)).ravel(),
        (0.0, case.simulation.duration),
        b.x0,
        method="DOP853",
        rtol=1e-10,
        atol=1e-12,
        t_eval=np.arange(0.0, case.simulation.duration + 1.0, case.simulation.output_interval),
    )
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--skip-scipy", action="store_true")
    args = parser.parse_args()
    case = load_case("isee3-spin-sweep")
    n = len(case.sweep.spin_rates)
    start = time.perf_counter()
    table = spin_rate_sweep(case)
    parallel = time.perf_counter() - start
    serial_case = case.model_copy(update={"sweep": case.sweep.model_copy(update={"workers": 1})})
    start = time.perf_counter()
    spin_rate_sweep(serial_case)
    serial = time.perf_counter() - start
    print(
        f"spin-rate sweep, {n} rates x {case.simulation.duration:.0f} s, RK4 h="
        f"{case.simulation.step} s"
    )
    print(
        f"  all cores: {parallel:.2f} s   one core: {serial:.2f} s   "
        f"speed-up {serial / parallel:.2f}x"
    )
    print(f"  target < {TARGET_S:.0f} s: {'met' if parallel < TARGET_S else 'NOT met'}")
    reached = table.dropna(subset=["time_to_threshold_s"])
    print(f"  largest spin rate reaching 0.01 deg: {reached['spin_rate_rpm'].max():g} rpm")
    if not args.skip_scipy:
        one = scipy_one_case(case)
        print(
            f"  baseline SciPy DOP853 on the same Function: {one:.2f} s for one case "
            f"-> ~{one * n:.0f} s for {n} (ratio ~{one * n / parallel:.0f}x)"
        )


if __name__ == "__main__":
    main()
