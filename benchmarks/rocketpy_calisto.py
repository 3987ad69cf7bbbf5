"""The peer of the launcher benchmark: RocketPy's own example flight, Calisto.

RocketPy (``pip install rocketpy``, the ``bench`` extra) documents its first simulation
with the Calisto rocket on a Cesaroni M1670 motor (RocketPy's user guide, "First
simulation"): this module builds that rocket as the guide does, with the standard
atmosphere instead of a weather forecast (nothing downloads), and times ``Flight(...)``,
which integrates the whole flight: rail, powered ascent, coast, apogee, drogue and main
parachutes, to impact. The guide's data files (motor curve, drag curves, fin airfoil)
ship in RocketPy's repository, not in its wheel: pass their folder with ``--data``
(``data/`` of a RocketPy checkout) or set ``ROCKETPY_DATA``.

Usage::

    python benchmarks/rocketpy_calisto.py --data /path/to/RocketPy/data [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path


def calisto(data: Path):
    """The guide's Calisto rocket and its launch site (Spaceport America), standard air."""
    from rocketpy import Environment, Rocket, SolidMotor

    env = Environment(latitude=32.990254, longitude=-106.974998, elevation=1400)
    env.set_atmospheric_model(type="standard_atmosphere")
    motor = SolidMotor(
        thrust_source=str(data / "motors/cesaroni/Cesaroni_M1670.eng"),
        dry_mass=1.815,
        dry_inertia=(0.125, 0.125, 0.002),
        nozzle_radius=33 / 1000,
        grain_number=5,
        grain_density=1815,
        grain_outer_radius=33 / 1000,
        grain_initial_inner_radius=15 / 1000,
        grain_initial_height=120 / 1000,
        grain_separation=5 / 1000,
        grains_center_of_mass_position=0.397,
        center_of_dry_mass_position=0.317,
        nozzle_position=0,
        burn_time=3.9,
        throat_radius=11 / 1000,
        coordinate_system_orientation="nozzle_to_combustion_chamber",
    )
    rocket = Rocket(
        radius=127 / 2000,
        mass=14.426,
        inertia=(6.321, 6.321, 0.034),
        power_off_drag=str(data / "rockets/calisto/powerOffDragCurve.csv"),
        power_on_drag=str(data / "rockets/calisto/powerOnDragCurve.csv"),
        center_of_mass_without_motor=0,
        coordinate_system_orientation="tail_to_nose",
    )
    rocket.add_motor(motor, position=-1.255)
    rocket.set_rail_buttons(
        upper_button_position=0.0818, lower_button_position=-0.6182, angular_position=45
    )
    rocket.add_nose(length=0.55829, kind="von karman", position=1.278)
    rocket.add_trapezoidal_fins(
        n=4,
        root_chord=0.120,
        tip_chord=0.060,
        span=0.110,
        position=-1.04956,
        cant_angle=0.5,
        airfoil=(str(data / "airfoils/NACA0012-radians.txt"), "radians"),
    )
    rocket.add_tail(top_radius=0.0635, bottom_radius=0.0435, length=0.060, position=-1.194656)
    for name, cd_s, trigger in (("main", 10.0, 800), ("drogue", 1.0, "apogee")):
        rocket.add_parachute(
            name=name,
            cd_s=cd_s,
            trigger=trigger,
            sampling_rate=105,
            lag=1.5,
            noise=(0, 8.3, 0.5),
            radius=1.5,
            height=1.5,
            porosity=0.0432,
        )
    return env, rocket


def flight_runner(data: Path):
    """A callable that flies Calisto once and returns (wall time [s], the Flight); built
    and warmed up here (one flight), so that a caller can interleave its runs with
    another tool's under the same machine load."""
    from rocketpy import Flight

    env, rocket = calisto(data)
    Flight(rocket=rocket, environment=env, rail_length=5.2, inclination=85, heading=0)

    def fly():
        start = time.perf_counter()
        flight = Flight(rocket=rocket, environment=env, rail_length=5.2, inclination=85, heading=0)
        return time.perf_counter() - start, flight

    return fly


def time_flight(data: Path, repeat: int = 5) -> dict[str, float]:
    """Median wall time of ``Flight(...)`` (the whole flight) over ``repeat`` runs [s],
    after one warm-up; with the flight's apogee and its end time."""

    fly = flight_runner(data)
    times, flight = [], None
    for _ in range(repeat):
        seconds, flight = fly()
        times.append(seconds)
    env = flight.env
    return {
        "median_s": statistics.median(times),
        "min_s": min(times),
        "max_s": max(times),
        "apogee_m": float(flight.apogee - env.elevation),
        "flight_time_s": float(flight.t_final),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=os.environ.get("ROCKETPY_DATA"))
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args(argv)
    if args.data is None or not (args.data / "motors").is_dir():
        print("give RocketPy's data folder with --data or ROCKETPY_DATA", file=sys.stderr)
        return 2
    figures = time_flight(args.data, args.repeat)
    print(
        f"RocketPy Calisto, whole flight: median {figures['median_s']:.3f} s "
        f"({figures['min_s']:.3f}-{figures['max_s']:.3f}, {args.repeat} runs); "
        f"apogee {figures['apogee_m']:.0f} m AGL, {figures['flight_time_s']:.0f} s of flight"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
