"""Bank reversals that steer to a target point (issue 2 sec. 5): the reversal logic keeps
the heading within its deadband of the great-circle bearing to the target, so the entry
ends closer to the target than the same entry without reversals. The target lies beyond
the entry's reach: a target the vehicle overflies turns the bearing round, and the logic
then (correctly) reverses back and forth behind it."""

from __future__ import annotations

import math

import numpy as np

from spaceflight.io.casefile import load_case
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.point_mass import run_point_mass_case

TARGET_DEG = (-12.0, -60.0)  # beyond the nominal end point (-8.0, -65.0), off its track
DEADBAND_DEG = 10.0


def _great_circle_km(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Spherical law of cosines on a 6371 km sphere (any spherical-trigonometry text)."""
    a1, o1, a2, o2 = map(math.radians, (lat1, lon1, lat2, lon2))
    c = math.sin(a1) * math.sin(a2) + math.cos(a1) * math.cos(a2) * math.cos(o2 - o1)
    return 6371.0 * math.acos(min(1.0, c))


def _bearing_deg(lat1, lon1, lat2, lon2):
    a1, o1, a2, o2 = (np.radians(v) for v in (lat1, lon1, lat2, lon2))
    y = np.sin(o2 - o1) * np.cos(a2)
    x = np.cos(a1) * np.sin(a2) - np.sin(a1) * np.cos(a2) * np.cos(o2 - o1)
    return np.degrees(np.arctan2(y, x))


def test_reversals_steer_towards_the_target() -> None:
    base = load_case("hermes-aoa-bank")
    d = base.model_dump()
    d["guidance"]["bank"].update(
        reversal_deadband=math.radians(DEADBAND_DEG),
        reversal_target_latitude=math.radians(TARGET_DEG[0]),
        reversal_target_longitude=math.radians(TARGET_DEG[1]),
    )
    steered = run_point_mass_case(PointMassCase.model_validate(d))
    nominal = run_point_mass_case(base)
    assert steered.failure is None
    reversals = [e for e in steered.summary["events"] if e["name"] == "bank_reversal"]
    assert len(reversals) >= 3
    tr = steered.trajectory
    bearing = _bearing_deg(tr["latitude_deg"], tr["longitude_deg"], *TARGET_DEG)
    error = (tr["heading_deg"] - bearing + 180.0) % 360.0 - 180.0
    # where the lift can turn the vehicle at once (q > 1 kPa) the heading error stays
    # within the deadband (0.05 deg for the event location and sampling)
    dense = (tr["time_s"] >= reversals[0]["time_s"]) & (tr["dynamic_pressure_Pa"] > 1e3)
    assert dense.sum() > 100
    assert error[dense].abs().max() <= DEADBAND_DEG + 0.05
    miss = {name: _great_circle_km(r.summary["final"]["latitude_deg"],
                                   r.summary["final"]["longitude_deg"], *TARGET_DEG)
            for name, r in (("steered", steered), ("nominal", nominal))}
    assert miss["steered"] < miss["nominal"]
