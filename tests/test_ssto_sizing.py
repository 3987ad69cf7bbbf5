"""The SSTO sizing case (seed 003 sec. IV.I): multiple shooting (the seed's method,
sec. III.I) and Hermite-Simpson collocation reach the same optimum; the engine
re-simulates the shooting optimum closely; the target orbit and the path constraints
(2,000 K, 6 g; sec. III.II) hold.

The seed's own numbers (m0 90,035 kg, force scale 96.11 %, final mass 24,189 kg, switch
at 2,340 m/s and 51.02 km) are not reproduced with the stand-in propulsion and
aerodynamics; the comparison and its reasons are in docs/validation/ssto-cases.md.
"""

from __future__ import annotations

import pytest

import spaceflight
from spaceflight.mission.optimize_case import EQUATORIAL_RADIUS, HermiteSimpsonSpec, OptimizeCase


def with_transcription(case: OptimizeCase, transcription) -> OptimizeCase:
    """The case with every phase transcribed by ``transcription``."""
    phases = [p.model_copy(update={"transcription": transcription}) for p in case.optimize.phases]
    return case.model_copy(update={"optimize": case.optimize.model_copy(update={"phases": phases})})


def _headline(summary: dict) -> dict[str, float]:
    switch = summary["phases"][0]
    return {
        "initial_mass_kg": summary["parameters"]["initial_mass_kg"],
        "force_scale": summary["parameters"]["force_scale"],
        "final_mass_kg": summary["final"]["mass_kg"],
        "switch_speed_mps": switch["final"]["velocity_mps"],
        "switch_altitude_m": switch["final"]["altitude_m"],
        "switch_time_s": switch["end_time_s"],
    }


@pytest.mark.slow
def test_multiple_shooting_and_collocation_agree_on_the_sizing_case() -> None:
    case = spaceflight.load_case("ssto-sizing")  # multiple shooting, 8 x 4 x RK4 10 steps
    shooting = spaceflight.optimize(case).summary
    collocation = spaceflight.optimize(
        with_transcription(case, HermiteSimpsonSpec(method="hermite-simpson", segments=40))
    ).summary
    assert shooting["converged"] and collocation["converged"]
    a, b = _headline(shooting), _headline(collocation)
    # Tolerance 1.5 % on each headline number, from the discretisations' own error:
    # measured 56,534 vs 56,194 kg (0.6 %), 0.8638 vs 0.8580 (0.7 %), 16,219 vs 16,136 kg
    # (0.5 %); the switch lies on the Table 1 bounds (2,500 m/s, 50 km, 120 s) in both
    for name in a:
        assert b[name] == pytest.approx(a[name], rel=0.015), name
    # the engine flies the shooting optimum's controls (PCHIP on Chebyshev nodes) to
    # within 100 m and 0.5 m/s over 720 s (measured 51 m, 0.15 m/s: the RK4 step)
    resim = shooting["resimulation"]
    assert resim["max_position_error_m"] < 100.0 and resim["max_velocity_error_mps"] < 0.5
    # the target orbit: 200 km circular (radius above the equatorial radius)
    orbit = shooting["orbit"]
    assert orbit["semi_major_axis_m"] == pytest.approx(EQUATORIAL_RADIUS + 200e3, abs=1.0)
    assert orbit["eccentricity"] < 1e-6
    # the lowest inclination reachable from Table 1's southern latitude bound, 52 deg N
    assert 52.0 <= orbit["inclination_deg"] < 52.5
    for row in shooting["constraints"]:  # 2000 K, 6 g, at the nodes (IPOPT's tolerance)
        assert row["max"] <= row["limit"] * (1 + 1e-6), row


@pytest.mark.slow
def test_sun_synchronous_sizing_flies_burn_coast_and_circularisation() -> None:
    """``ssto-sso-sizing`` (seed sec. IV.II, the 150 t vehicle): the rocket mode as a burn,
    a coast and the circularisation burn (seed sec. IV.I, Fig. 3), together within Table
    1's 600 s; the engine re-simulates the collocation optimum closely."""
    result = spaceflight.optimize("ssto-sso-sizing")
    summary = result.summary
    assert summary["converged"], result.failure
    names = [p["name"] for p in summary["phases"]]
    assert names == ["air_breathing", "rocket", "coast", "circularisation"]
    rocket_mode = summary["phases"][-1]["end_time_s"] - summary["phases"][1]["start_time_s"]
    assert 120.0 - 1e-6 <= rocket_mode <= 600.0 + 1e-6
    coast = result.trajectory[result.trajectory["phase"] == "coast"]
    assert coast["mass_kg"].max() - coast["mass_kg"].min() < 1e-6
    orbit = summary["orbit"]
    assert orbit["semi_major_axis_m"] == pytest.approx(EQUATORIAL_RADIUS + 200e3, abs=1.0)
    assert orbit["eccentricity"] < 1e-6
    # retrograde sun-synchronous at 200 km: 96.33 deg (Vallado eqs. 9-41, 9-42)
    assert orbit["inclination_deg"] == pytest.approx(96.33, abs=0.01)
    # the trend of the seed: the SSO vehicle / the low-inclination one, 147,650 / 90,035
    # = 1.640; ours against the low-inclination vehicle shipped in ssto-payload-sweep
    # (our ssto-sizing optimum): measured 93,329 / 56,534 = 1.651. Tolerance: the
    # issue's 20 % on the seed's magnitudes and trends.
    low = spaceflight.load_case("ssto-payload-sweep").optimize.parameters.initial_mass.guess
    ratio = summary["parameters"]["initial_mass_kg"] / low
    assert ratio == pytest.approx(147_650 / 90_035, rel=0.2)
    # the engine flies the optimum (measured 165 m, 1.56 m/s over 768 s; one rocket phase
    # with the cut-off inside a segment: 412 km, 124 m/s)
    resim = summary["resimulation"]
    assert resim["max_position_error_m"] < 500.0 and resim["max_velocity_error_mps"] < 3.0
    for row in summary["constraints"]:  # 2000 K, 6 g, at the nodes (IPOPT's tolerance)
        assert row["max"] <= row["limit"] * (1 + 1e-6), row
