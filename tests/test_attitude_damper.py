"""Spring-mass-damper on the spinning body (Hughes 1986 Sec. 6.1; Langone 2003 eqs. 20-27)."""

import math

import numpy as np
import pytest

from spaceflight.mission.attitude import (
    AttitudeCase,
    DamperSection,
    EnvironmentSection,
    InitialSection,
    SimulationSection,
)
from spaceflight.simulate.attitude import run_built, simulate_attitude_case

RPM = 2 * math.pi / 60


def _case(damping=150.0, duration=3000.0, step=0.01):
    return AttitudeCase(
        name="damper",
        environment=EnvironmentSection(
            solar_pressure_torque=0.0, gravity_gradient=False, rotating_frame=False
        ),
        initial=InitialSection(
            euler_313=[0.0, math.radians(1.0), 0.0], spin_rate=20 * RPM, spin_reference="momentum"
        ),
        damper=DamperSection(damping=damping),
        simulation=SimulationSection(duration=duration, output_interval=1.0, step=step),
    )


def _columns(run, names):
    y = dict(zip(names, run.outputs.T, strict=True))
    h_R = np.column_stack([y[f"angular_momentum_R_{a}_Nms"] for a in "xyz"])
    return y["total_energy_J"], h_R


@pytest.fixture(scope="module")
def damped():
    case = _case()
    from spaceflight.simulate.attitude_build import build_attitude

    b = build_attitude(case)
    run = run_built(case, b)
    return (run, *_columns(run, b.loop.system.output_names))


def test_energy_dissipates_monotonically(damped):
    # dE/dt = -c xi_dot^2 <= 0 (Hughes 1986 Sec. 6.2): energy never rises between samples
    # by more than the integration round-off (1e-9 J on ~3e4 J)
    _, energy, _ = damped
    assert np.all(np.diff(energy) < 1e-9)
    assert energy[-1] < energy[0] - 1.0


def test_total_angular_momentum_conserved_in_inertial_axes(damped):
    # torque-free with the system centre of mass at rest: h (about O = about the system
    # CM) is inertially fixed (Hughes 1986 Sec. 6.1); 1e-9 relative over 3000 s
    _, _, h_R = damped
    err = np.max(np.linalg.norm(h_R - h_R[0], axis=1)) / np.linalg.norm(h_R[0])
    assert err < 1e-9


def test_undamped_conserves_energy():
    # c = 0: kinetic + spring energy is an integral; 1e-9 relative over 1000 s (RK4 at
    # 5 ms loses 1.5e-7 here, its error falling as h^4: at 1 ms, 2.4e-10)
    from spaceflight.simulate.attitude_build import build_attitude

    case = _case(damping=0.0, duration=1000.0, step=0.001)
    b = build_attitude(case)
    energy, _ = _columns(run_built(case, b), b.loop.system.output_names)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9


def test_nutation_decays():
    # Langone (2003) Fig. 12: the damper removes the 1 deg nutation; in 3000 s it must
    # have fallen measurably (energy-sink theory: nutation decays when I3 > I1)
    r = simulate_attitude_case(_case())
    nut = r.trajectory["nutation_angle_deg"].to_numpy()
    assert nut[0] == pytest.approx(1.0, abs=1e-9)
    assert nut[-500:].max() < 0.95
