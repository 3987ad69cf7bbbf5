"""PID on the 2-1-3 Euler angles (Langone 2003 Sec. 6.3) and small attitude sweeps."""

import math

import numpy as np
import pytest

from spaceflight.analysis.attitude_sweeps import run_attitude_case, time_to_threshold
from spaceflight.control.pid import largest_stable_integral_gain
from spaceflight.frames.euler import EulerSingularityError, euler_angle_rates
from spaceflight.mission.attitude import (
    AttitudeCase,
    ControlSection,
    DamperSection,
    InitialSection,
    SimulationSection,
    SweepSection,
)
from spaceflight.simulate.attitude import simulate_attitude_case

RPM = 2 * math.pi / 60
SIM = SimulationSection(duration=600.0, output_interval=1.0, step=0.05)


def _pid(kp=70.0, ki=1.0, kd=1000.0):
    return AttitudeCase(name="pid", control=ControlSection(kp=kp, ki=ki, kd=kd), simulation=SIM)


def test_pid_stabilises_and_reports_metrics():
    r = simulate_attitude_case(_pid())
    assert r.ok and r.summary["stable"] is True
    # settles: final error below 1/10 of the 1 deg start
    assert abs(r.summary["final"]["theta1_deg"]) < 0.1
    assert r.summary["time_to_tenth_amplitude_s"] > 0
    assert r.summary["control_effort_to_tenth_Nms"] > 0


def test_destabilising_gains_reported_not_raised():
    # Routh (Ogata 2010 Sec. 5-6): I s^3 + kd s^2 + kp s + ki is unstable for ki > kp kd / I
    r = simulate_attitude_case(_pid(ki=30.0))
    assert r.summary["stable"] is False
    assert r.failure is not None or "warning" in r.summary


def test_simulated_stability_boundary_matches_routh():
    # simulate just inside and just outside ki_max = kp kd / I3 (+-5 %)
    i3 = 13533.166
    ki_max = largest_stable_integral_gain(70.0, 1000.0, i3)
    long = SimulationSection(duration=3000.0, output_interval=2.0, step=0.1)
    inside = AttitudeCase(
        name="in", control=ControlSection(kp=70, ki=0.95 * ki_max, kd=1000), simulation=long
    )
    outside = AttitudeCase(
        name="out", control=ControlSection(kp=70, ki=1.05 * ki_max, kd=1000), simulation=long
    )
    amp = lambda r: r.trajectory["theta3_deg"].abs().to_numpy()  # noqa: E731
    a_in, a_out = amp(simulate_attitude_case(inside)), amp(simulate_attitude_case(outside))
    n = len(a_in)
    assert a_in[2 * n // 3 :].max() < a_in[n // 3 : 2 * n // 3].max()
    assert a_out[2 * n // 3 :].max() > a_out[n // 3 : 2 * n // 3].max()


def test_singular_euler_sequence_detected():
    # 2-1-3 kinematics (seed eq. 19) divide by cos(theta2): singular at 90 deg
    with pytest.raises(EulerSingularityError):
        euler_angle_rates([0.0, math.pi / 2, 0.0], [0.0, 0.1, 0.0], "2-1-3")


def test_time_to_threshold_interpolates():
    t = np.array([0.0, 1.0, 2.0])
    assert time_to_threshold(t, np.array([0.0, 1.0, 3.0]), 2.0) == pytest.approx(1.5)
    assert math.isnan(time_to_threshold(t, np.zeros(3), 1.0))


def test_small_spin_sweep():
    # non-spinning: theta = T t^2 / (2 I1) -> t(0.01 deg) = sqrt(2 I1 theta / T) = 4946 s
    # (exact small-angle solution, 0.5 % tolerance); at 20 rpm the axis never gets there
    case = AttitudeCase(
        name="sweep",
        mode="spin-sweep",
        simulation=SimulationSection(duration=6000.0, output_interval=5.0, step=0.01),
        sweep=SweepSection(spin_rates=[0.0, 20 * RPM], workers=1),
    )
    r = run_attitude_case(case, show_progress=False)
    table = r.extras["spin_sweep"]
    expected = math.sqrt(2 * 7031.44 * math.radians(0.01) / 1e-7)
    assert table["time_to_threshold_s"].iloc[0] == pytest.approx(expected, rel=5e-3)
    assert math.isnan(table["time_to_threshold_s"].iloc[1])


def test_small_damper_orientation_sweep():
    case = AttitudeCase(
        name="damper-sweep",
        mode="damper-orientation",
        initial=InitialSection(
            euler_313=[0, math.radians(1), 0], spin_rate=20 * RPM, spin_reference="momentum"
        ),
        damper=DamperSection(),
        simulation=SimulationSection(duration=500.0, output_interval=50.0, step=0.05),
        sweep=SweepSection(damper_angles=[0.0, math.radians(90.0)], workers=1),
    )
    table = run_attitude_case(case, show_progress=False).extras["damper_sweep"]
    assert list(table["damper_angle_deg"]) == pytest.approx([0.0, 90.0])
    assert np.all(table["final_nutation_deg"] < 1.0)


def test_case_validation_errors():
    with pytest.raises(ValueError, match="required by mode"):
        AttitudeCase(name="x", mode="spin-sweep", simulation=SIM)
    with pytest.raises(ValueError, match="whole number"):
        simulate_attitude_case(
            AttitudeCase(
                name="x", simulation=SimulationSection(duration=10.0, output_interval=3.0, step=0.1)
            )
        )
