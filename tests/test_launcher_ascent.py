"""The Scott launcher's optimised ascent (issue 8 item 6, seed 004): orbit and re-simulation.

The optimum is the smallest specific impulse (one factor on every stage's stand-in 270 s)
with which Table 1's masses and burn times reach the 300 km circular orbit in the plane
of the 28 deg launch azimuth. Checked here: the final state is on that orbit (computed
from the state, not from the NLP's rows), the engine's re-simulation of the optimal
controls agrees, and the specific impulse lies where the rocket equation with ascent
losses puts it (docs/validation/launcher-reference.md).
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from spaceflight.api import load_case
from spaceflight.dynamics.point_mass_model import PARAMETERS, propulsive_force
from spaceflight.optimize.launcher_ascent import (
    ALTITUDE,
    REFERENCE_CASE,
    REFERENCE_ISP,
    solve_ascent,
    target_inclination,
)
from spaceflight.optimize.launcher_ascent_report import milestones, programme
from spaceflight.vehicle.thrust_curve import ThrustCurve

ROOT = Path(__file__).resolve().parents[1]
G0 = 9.80665
MU = 3.986004418e14  # WGS-84 [m^3/s^2]
OMEGA = 7.292115e-5  # [rad/s]
R_EQ = 6378137.0


@pytest.fixture(scope="module")
def ascent():
    return solve_ascent(load_case(REFERENCE_CASE), segments=8)


def test_specific_impulse_scale_keeps_the_mass_flow() -> None:
    """``specific_impulse_scale`` multiplies the vacuum specific impulse at the same mass
    flow: T = mdot g0 k Isp_vac - p_a A_e, by hand, in vacuum and at sea level."""
    engine = ThrustCurve(vacuum_thrust=5e5, vacuum_specific_impulse=270.0, nozzle_exit_area=0.5)

    class _Model:
        propulsion = engine

    p = dict(zip(PARAMETERS.names, PARAMETERS.nominal, strict=True))
    mdot = 5e5 / (G0 * 270.0)
    for pressure in (0.0, 101325.0):
        c = {"pressure": pressure, "time": 1.0, "altitude": 0.0, "mach": 0.5, "density": 1.2}
        t1, m1 = propulsive_force(_Model(), c, 1.0, p)
        t2, m2 = propulsive_force(_Model(), c, 1.0, p | {"specific_impulse_scale": 1.2})
        assert float(m1) == pytest.approx(mdot, rel=1e-14)
        assert float(m2) == pytest.approx(mdot, rel=1e-14)
        assert float(t1) == pytest.approx(5e5 - 0.5 * pressure, rel=1e-14)
        assert float(t2) == pytest.approx(mdot * G0 * 1.2 * 270.0 - 0.5 * pressure, rel=1e-14)


def test_the_optimum_reaches_the_orbit(ascent) -> None:
    problem, solution = ascent
    assert solution.success, solution.status
    end = solution.phase("stage_3")
    r = np.array([end.states[k][-1] for k in ("x_E", "y_E", "z_E")])
    v_rel = np.array([end.states[k][-1] for k in ("vx_E", "vy_E", "vz_E")])
    v = v_rel + np.cross([0.0, 0.0, OMEGA], r)  # inertial velocity (frame rotation only)
    radius = np.linalg.norm(r)
    assert radius - R_EQ == pytest.approx(ALTITUDE, abs=1.0)
    assert abs(np.dot(r, v)) / radius < 0.05  # radial speed [m/s]
    assert np.linalg.norm(v) == pytest.approx(math.sqrt(MU / radius), abs=0.05)
    h = np.cross(r, v)
    inclination = math.acos(h[2] / np.linalg.norm(h))
    pad = problem.phase("stage_3").dynamics.pad
    assert inclination == pytest.approx(target_inclination(pad), abs=1e-6)
    assert math.degrees(target_inclination(pad)) == pytest.approx(62.0, abs=0.1)
    # Table 1: the burns end with their propellant spent (1,100 kg with the fairing)
    assert end.states["mass"][-1] == pytest.approx(1100.0, abs=0.01)


def test_the_engine_flies_the_optimum(ascent) -> None:
    """The engine's Dormand-Prince run of the optimal controls stays on the optimum:
    within 100 m and 2 m/s over the 3,000 km, 457 s ascent (the collocation's
    discretisation error at 8 segments of degree 3 per phase)."""
    _, solution = ascent
    resim = solution.resimulation
    assert resim is not None and resim.failure is None
    assert resim.max_position_error_m < 100.0
    assert resim.max_velocity_error_mps < 2.0


def test_the_specific_impulse_against_the_rocket_equation(ascent) -> None:
    """Table 1's ideal velocity increment at the optimal specific impulse exceeds the
    orbit's need (7.73 km/s inertial less the 0.22 km/s of the Earth's rotation at this
    azimuth) by ascent losses of 1.2-1.8 km/s, the estimate of the validation document
    (300-320 s)."""
    problem, solution = ascent
    isp = REFERENCE_ISP * solution.parameters["specific_impulse_scale"]
    stages = ((30600.0, 15600.0), (14100.0, 4100.0), (3100.0, 1100.0))
    ideal = isp * G0 * sum(math.log(m0 / mf) for m0, mf in stages)
    need = math.sqrt(MU / (R_EQ + ALTITUDE)) - OMEGA * 6378137.0 * math.sin(math.radians(28))
    assert 300.0 < isp < 320.0
    assert 1.2e3 < ideal - need < 1.8e3
    figures = milestones(problem, solution)
    assert figures["max_angle_of_attack_burns_1_2_deg"] <= 5.0 + 1e-3


def test_the_programme_follows_the_optimal_controls(ascent) -> None:
    """The 6-DoF programme: vertical from lift-off, then the optimum's pitch and yaw, a
    polyline within 0.01 deg of every output point inside the phases."""
    _, solution = ascent
    times, pitch, yaw = programme(solution, tolerance_deg=0.01)
    assert times[0] == 0.0 and pitch[0] == 0.0 and yaw[0] == 0.0
    assert np.all(np.diff(times) > 0.0)
    for ps in solution.phases:
        inner = slice(1, -1)  # a boundary's step is a ramp over one output interval
        for values, line in ((ps.controls["pitch"], pitch), (ps.controls["yaw"], yaw)):
            error = np.interp(ps.times[inner], times, line) - values[inner]
            assert np.max(np.abs(np.degrees(error))) < 0.01 + 1e-9


@pytest.mark.slow
def test_the_shipped_six_dof_case_is_the_optimum_and_flies_into_orbit(ascent, tmp_path) -> None:
    """``scott-launcher-optimal`` is what ``tools/launcher_ascent.py --six-dof`` writes for
    the optimum (specific impulse, stage-3 ignition and programme), and the 6-DoF flying
    it injects into a closed orbit whose perigee is the target's 300 km (open loop: no
    guidance trims the injection)."""
    spec = importlib.util.spec_from_file_location(
        "ascent_tool", ROOT / "tools" / "launcher_ascent.py"
    )
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    from spaceflight.api import run
    from spaceflight.io.casefile import load_case as load

    _, solution = ascent
    fresh = load(str(tool.six_dof_case(solution, tmp_path)))
    shipped = load("scott-launcher-optimal")
    for a, b in zip(fresh.vehicle.mass_properties.stages, shipped.vehicle.mass_properties.stages,
                    strict=True):  # fmt: skip
        assert b.motor.specific_impulse == pytest.approx(a.motor.specific_impulse, abs=0.05)
    ignition = [p.events[0].time for p in (fresh.phases[2], shipped.phases[2])]
    assert ignition[1] == pytest.approx(ignition[0], abs=0.05)  # s
    grid = np.linspace(0.0, float(shipped.reference.times[-1]), 400)
    for name in ("pitch", "yaw"):
        lines = [np.interp(grid, c.reference.times, getattr(c.reference, name))
                 for c in (fresh, shipped)]  # fmt: skip
        assert np.max(np.abs(np.degrees(lines[1] - lines[0]))) < 0.05
    result = run("scott-launcher-optimal")
    assert result.failure is None
    orbit = result.summary["orbit"]
    assert orbit["perigee_altitude_m"] == pytest.approx(ALTITUDE, abs=5e3)
    assert orbit["eccentricity"] < 0.01
    assert orbit["inclination_deg"] == pytest.approx(62.0, abs=0.1)
    names = {b["name"]: b for b in result.summary["bodies"]}
    assert names["payload"]["end_event"] != "impact"  # the payload stays in orbit
    assert names["stage-3"]["end_event"] == "impact"  # de-orbited
