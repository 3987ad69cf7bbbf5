"""Point-mass case keys checked against their physical range (issue 7 sec. 1): each
bad value is a case error naming its key path, never a run with a wrong answer."""

from __future__ import annotations

import pytest

from spaceflight.io.casefile import apply_overrides, load_case, read_case
from spaceflight.io.errors import CaseError

BAD = [
    ({"simulation.output_step": "-1 s"}, "simulation.output_step"),
    ({"simulation.output_step": "0 s"}, "simulation.output_step"),
    ({"simulation.max_step": "0 s"}, "simulation.max_step"),
    ({"simulation.rtol": 10.0}, "simulation.rtol"),
    ({"simulation.atol": float("inf")}, "simulation.atol"),
    ({"simulation.integrator": "rk4", "simulation.step": "1e6 s"}, "simulation.step"),
    ({"events.max_time": "-6000 s"}, "events.max_time"),
    ({"events.max_time": "0 s"}, "events.max_time"),
    ({"constraints.heat_flux": "-440 kW/m**2"}, "constraints.heat_flux"),
    ({"vehicle.heating.coefficient": -1.64e-4}, "vehicle.heating.coefficient"),
    ({"events.target_mach": -0.85}, "events.target_mach"),
]


@pytest.mark.parametrize(("overrides", "key"), BAD)
def test_out_of_range_values_are_rejected_with_their_key(overrides: dict, key: str) -> None:
    raw = apply_overrides(read_case("hermes-aoa-bank").raw, overrides)
    with pytest.raises(CaseError) as error:
        load_case(raw)
    assert key in str(error.value)


SPHERICAL = {
    "initial": {
        "type": "spherical",
        "altitude": "120 km",
        "longitude": "0 deg",
        "latitude": "10 deg",
        "speed": "7 km/s",
        "flight_path_angle": "-1 deg",
        "heading": "90 deg",
    }
}


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"initial.latitude": "95 deg"}, "initial.latitude"),
        ({"initial.altitude": "-5 km"}, "initial.altitude"),
        ({"initial.flight_path_angle": "-91 deg"}, "initial.flight_path_angle"),
        ({"initial.speed": "-1 m/s"}, "initial.speed"),
    ],
)
def test_spherical_start_out_of_range(overrides: dict, key: str) -> None:
    raw = dict(read_case("hermes-aoa-bank").raw)
    raw.pop("targeting", None)
    raw = apply_overrides(raw | SPHERICAL, overrides)
    with pytest.raises(CaseError) as error:
        load_case(raw)
    assert key in str(error.value)


def test_initial_orbit_checks_that_need_the_models_are_case_errors_at_their_key() -> None:
    """The sub-surface periapsis is found only once the Earth model is built; the API
    still reports it as a CaseError at the key to change."""
    import spaceflight

    raw = apply_overrides(
        read_case("hermes-vega-suborbital").raw, {"initial.allow_subsurface_periapsis": False}
    )
    with pytest.raises(CaseError) as error:
        spaceflight.run(raw)
    assert error.value.key_path == "initial.semi_major_axis"
    assert "allow_subsurface_periapsis" in str(error.value)


def test_too_small_semi_major_axis_is_blamed_on_itself() -> None:
    """Issue 7 sec. 4: an orbit too low for a de-orbit was blamed on
    deorbit_periapsis_altitude; the key to change is the semi-major axis."""
    import spaceflight

    raw = apply_overrides(read_case("hermes-aoa-bank").raw, {"initial.semi_major_axis": "6400 km"})
    with pytest.raises(CaseError) as error:
        spaceflight.run(raw)
    assert error.value.key_path == "initial.semi_major_axis"
