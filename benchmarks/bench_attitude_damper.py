"""Benchmark: ISEE-3 spinning with a spring-mass-damper for 250,000 s (seed Fig. 12).

Side by side in one run:

* ``spaceflight``: the ``isee3-damper`` case (rigid body + particle damper in Hughes'
  momentum form, gravity gradient of Sun and Earth, solar-pressure torque) built as a
  closed loop and run with the engine's semantics at RK4 h = 0.05 s: the event-free
  output intervals in one compiled call, the rest on the engine
  (:mod:`spaceflight.simulate.attitude_integrators`); ``--engine-only`` also times every
  interval on the engine's own loop. Its accuracy is checked against a run at
  h = 0.0125 s: the figure needs the nutation angle to about 0.01 deg.
* Basilisk (``pip install bsk``, not a dependency of spaceflight): ``Spacecraft`` hub with
  the same mass and inertia, ``GravityGradientEffector`` (Earth) and, unless
  ``--rigid-only``, its ``LinearSpringMassDamper`` with the same particle, spring,
  dashpot, position and axis; Basilisk's RK4 at the same step.

Usage::

    python benchmarks/bench_attitude_damper.py [--duration 250000] [--rigid-only]
        [--bsk-site /tmp/bsk_site] [--engine-only] [--skip-accuracy]

Basilisk is imported from the environment or from ``--bsk-site`` (a ``pip install
--target`` directory, used here so that bsk's pinned matplotlib/pandas do not replace the
project's). Prints both wall times and the ratio.
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from spaceflight.io.casefile import load_case
from spaceflight.simulate.attitude_build import build_attitude
from spaceflight.simulate.attitude_integrators import integrator_settings, propagate
from spaceflight.simulate.engine import compile_system

STEP = 0.05
OUTPUT = 50.0


def run_spaceflight(
    duration: float, step: float = STEP, accelerate: bool = True
) -> tuple[float, np.ndarray, np.ndarray]:
    """Wall time [s], sample times [s] and nutation [deg] of the damper case.

    Building and compiling are inside the timed region: the first call includes code
    generation and compilation unless the on-disk cache holds it; both are reported.
    """
    start = time.perf_counter()
    b = build_attitude(load_case("isee3-damper"))
    settings = integrator_settings("rk4", step, 1e-11, OUTPUT)
    compiled = compile_system(b.loop.system, settings)
    run = propagate(b.loop.system, b.x0, b.p0, duration, OUTPUT, settings, compiled, accelerate)
    nut = run.outputs[:, b.loop.system.output_names.index("nutation_angle_deg")]
    wall = time.perf_counter() - start
    return wall, run.times, nut


def run_basilisk(duration: float, rigid_only: bool, step: float = STEP) -> float:
    from Basilisk.simulation import (
        GravityGradientEffector,
        linearSpringMassDamper,
        spacecraft,
    )
    from Basilisk.utilities import SimulationBaseClass, macros, simIncludeGravBody

    case = load_case("isee3-damper")
    from spaceflight.vehicle.mass_properties import isee3_mass_properties

    mp = isee3_mass_properties()
    sim = SimulationBaseClass.SimBaseClass()
    proc = sim.CreateNewProcess("proc")
    proc.addTask(sim.CreateNewTask("task", macros.sec2nano(step)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = "isee3"
    sc.hub.mHub = mp.mass
    sc.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    sc.hub.IHubPntBc_B = mp.inertia_cm_B.tolist()
    sc.hub.r_CN_NInit = [[1.5e9], [0.0], [0.0]]  # ~ Earth-L1 distance
    sc.hub.v_CN_NInit = [[0.0], [0.0], [0.0]]
    sc.hub.sigma_BNInit = [[0.0], [math.tan(math.radians(1.0) / 4.0)], [0.0]]
    sc.hub.omega_BN_BInit = [[0.0], [0.0], [case.initial.spin_rate]]
    grav = simIncludeGravBody.gravBodyFactory()
    earth = grav.createEarth()
    earth.isCentralBody = True
    grav.addBodiesTo(sc)
    gg = GravityGradientEffector.GravityGradientEffector()
    gg.ModelTag = "gravityGradient"
    gg.addPlanetName(earth.planetName)
    sc.addDynamicEffector(gg)
    if not rigid_only:
        d = case.damper
        smd = linearSpringMassDamper.LinearSpringMassDamper()
        smd.k = d.stiffness
        smd.c = d.damping
        smd.massInit = d.mass
        smd.r_PB_B = [[v] for v in d.position_B]
        smd.pHat_B = [[math.sin(d.angle_from_2_axis)], [math.cos(d.angle_from_2_axis)], [0.0]]
        smd.rhoInit = d.initial_displacement
        smd.rhoDotInit = d.initial_rate
        sc.addStateEffector(smd)
    sim.AddModelToTask("task", sc)
    sim.AddModelToTask("task", gg)
    rec = sc.scStateOutMsg.recorder(macros.sec2nano(OUTPUT))
    sim.AddModelToTask("task", rec)
    start = time.perf_counter()
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(duration))
    sim.ExecuteSimulation()
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=250_000.0)
    parser.add_argument("--rigid-only", action="store_true")
    parser.add_argument("--bsk-site", default="/tmp/bsk_site")
    parser.add_argument("--skip-accuracy", action="store_true")
    parser.add_argument("--engine-only", action="store_true")
    args = parser.parse_args()
    sys.path.append(args.bsk_site)

    cold, times, nut = run_spaceflight(args.duration)
    warm, _, _ = run_spaceflight(args.duration)
    print(
        f"spaceflight  isee3-damper {args.duration:.0f} s, RK4 h={STEP} s: "
        f"{cold:.2f} s (first call, incl. compile if not cached), {warm:.2f} s (warm)"
    )
    if args.engine_only:
        engine, _, nut_engine = run_spaceflight(args.duration, accelerate=False)
        print(
            f"  every interval on the engine's loop: {engine:.2f} s "
            f"(ratio {engine / warm:.2f}x; max |nutation difference| "
            f"{float(np.max(np.abs(nut_engine - nut))):.1e} deg)"
        )
    print(f"  nutation: start {nut[0]:.4f} deg, end {nut[-1]:.4f} deg")
    if not args.skip_accuracy:
        _, _, ref = run_spaceflight(args.duration, STEP / 4.0)
        err = float(np.max(np.abs(nut - ref)))
        print(f"  accuracy vs h={STEP / 4} s: max |nutation difference| = {err:.2e} deg")
    try:
        import Basilisk  # noqa: F401
    except ImportError as exc:
        print(f"Basilisk not importable ({exc}); install with `pip install bsk`")
        return
    bsk = run_basilisk(args.duration, args.rigid_only)
    what = (
        "rigid hub + gravity gradient"
        if args.rigid_only
        else ("hub + gravity gradient + LinearSpringMassDamper")
    )
    print(f"Basilisk     {what}, RK4 h={STEP} s: {bsk:.2f} s")
    print(f"ratio Basilisk / spaceflight (warm): {bsk / warm:.1f}x; (cold): {bsk / cold:.1f}x")


if __name__ == "__main__":
    main()
