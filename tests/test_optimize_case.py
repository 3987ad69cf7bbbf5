"""The ``optimize`` case kind: its keys, its bad input (exit status 2 naming the key
path) and the command on a small problem.

The small problem is a 100 s flight of the SSTO study's upper stage (4.9 kN, Isp 250 s,
seed 003 sec. II.III) from 150 km at 5 km/s, throttle free, maximising the final mass
with no target: the optimum is no burn at all (the final mass equals the initial
1,000 kg, known exactly), which checks the mapping of fixed values, bounds and the
objective, and the files written.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from spaceflight.cli.main import main
from spaceflight.io.casefile import parse_toml, read_case

ROOT = Path(__file__).resolve().parents[1]

SMALL = """
kind = "optimize"
name = "coast-check"
[[optimize.phases]]
name = "coast"
model = "upper-stage"
duration = "100 s"
guess = { throttle = [0.5, 0.5] }
transcription = { method = "hermite-simpson", segments = 10 }
[optimize.phases.initial]
altitude = "150 km"
latitude = "0 deg"
longitude = "0 deg"
speed = "5 km/s"
flight_path_angle = "0 deg"
heading = "90 deg"
mass = "1000 kg"
[optimize.phases.bounds]
throttle = [0.0, 1.0]
angle_of_attack = ["0 deg", "0 deg"]
bank_angle = ["0 deg", "0 deg"]
mass = ["100 kg", "1000 kg"]
flight_path_angle = ["-90 deg", "90 deg"]
latitude = ["-10 deg", "10 deg"]
longitude = ["-10 deg", "10 deg"]
heading = ["-180 deg", "180 deg"]
speed = ["100 m/s", "8000 m/s"]
[optimize.objective]
sense = "maximize"
expression = "mass"
scale = 1000.0
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _run(capsys, *argv: str) -> tuple[int, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out + captured.err


def test_shipped_sizing_case_reads_with_the_seed_table_1_values() -> None:
    case = read_case("ssto-sizing").model
    air, rocket = case.optimize.phases
    assert (air.model, rocket.model) == ("air-breathing", "rocket")
    # Table 1: h0 = 12 km, v0 = 210 m/s, gamma0 = 0; phase 1 altitude [1, 50] km,
    # speed [150, 2500] m/s; angle of attack [-10, 30] deg; durations [120, 600] s
    assert air.initial.altitude == 12e3 and air.initial.speed == 210.0
    assert air.bounds.altitude == [1e3, 50e3] and air.bounds.speed == [150.0, 2500.0]
    assert rocket.bounds.angle_of_attack == pytest.approx([math.radians(-10), math.radians(30)])
    assert air.duration == [120.0, 600.0] and rocket.duration == [120.0, 600.0]
    assert case.optimize.orbit.altitude == 200e3
    assert case.optimize.parameters.initial_mass.bounds[1] == 325e3  # Skylon's 325 t


def test_small_case_solves_and_writes_the_contract(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    status, text = _run(capsys, "optimize", str(_write(tmp_path, SMALL)), "--out", str(out))
    assert status == 0, text
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is True and summary["solver_status"] == "Solve_Succeeded"
    # no burn is optimal: the final mass is the initial 1000 kg (IPOPT tolerance)
    assert summary["objective"] == pytest.approx(1000.0, abs=1e-3)
    phase = summary["phases"][0]
    assert phase["name"] == "coast" and phase["end_time_s"] == pytest.approx(100.0)
    assert phase["final"]["mass_kg"] == pytest.approx(1000.0, abs=1e-3)
    assert set(summary["resimulation"]) >= {"max_position_error_m", "max_velocity_error_mps"}
    assert summary["resimulation"]["max_position_error_m"] < 1.0
    assert {
        "semi_major_axis_m",
        "eccentricity",
        "inclination_deg",
        "perigee_altitude_m",
        "apogee_altitude_m",
    } <= set(summary["orbit"])
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert "phase" in header and "throttle" in header and "wall_temperature_K" in header
    assert {p.name for p in (out / "plots").iterdir()} == {"time_histories.png", "groundtrack.png"}


BAD = [
    (
        SMALL.replace("guess = {", 'color = "red"\nguess = {'),
        "optimize.phases[0].color",
        "unknown key",
    ),
    (
        SMALL.replace("throttle = [0.0, 1.0]", "throttle = [1.0, 0.0]"),
        "optimize.phases[0].bounds.throttle",
        "lower <= upper",
    ),
    (
        SMALL.replace('expression = "mass"', 'expression = "payload_mass"'),
        "optimize.objective.expression",
        "payload_mass",
    ),
    (
        SMALL.replace('expression = "mass"', 'expression = "__import__(1)"'),
        "optimize.objective.expression",
        "only calls of",
    ),
    (
        SMALL + '[[optimize.links]]\nfrom = "coast"\nto = "landing"\n',
        "optimize.links[0].to",
        "a phase of this case: coast",
    ),
    (
        SMALL
        + '[[optimize.durations]]\nname = "all"\nphases = ["coast", "burn"]\nduration = "1 s"\n',
        "optimize.durations[0].phases",
        "phases of this case: coast",
    ),
    (
        SMALL
        + '[[optimize.durations]]\nname = "all"\nphases = ["coast", "coast"]\nduration = "1 s"\n',
        "optimize.durations[0].phases[1]",
        "each phase once",
    ),
    (
        SMALL
        + '[[optimize.durations]]\nname = "all"\nphases = ["coast"]\nduration = ["9 s", "1 s"]\n',
        "optimize.durations[0].duration",
        "lower <= upper",
    ),
    (
        SMALL + '[optimize.orbit]\naltitude = "-10 km"\n',
        "optimize.orbit.altitude",
        "above the surface",
    ),
    (SMALL.replace('name = "coast"', 'name = "coast-1"'), "optimize.phases[0].name", "identifier"),
    (
        SMALL.replace('model = "upper-stage"', 'model = "scramjet"'),
        "optimize.phases[0].model",
        "upper-stage",
    ),
    (
        SMALL.replace("segments = 10", "segments = 0"),
        "optimize.phases[0].transcription.segments",
        "greater than or equal to 1",
    ),
]


@pytest.mark.parametrize(("text", "key", "words"), BAD)
def test_bad_input_names_the_key_and_exits_2(
    tmp_path: Path, capsys, text: str, key: str, words: str
) -> None:
    status, message = _run(
        capsys, "optimize", str(_write(tmp_path, text)), "--out", str(tmp_path / "out")
    )
    assert status == 2, message
    assert key in message and words in message, message
    assert "Traceback" not in message


def test_path_row_on_an_undeclared_column(tmp_path: Path, capsys) -> None:
    text = SMALL.replace(
        "guess = {", 'path = [{ expression = "skin_friction", upper = 1.0 }]\nguess = {'
    )
    status, message = _run(capsys, "optimize", str(_write(tmp_path, text)))
    assert status == 2 and "optimize.phases[0].path[0].expression" in message, message
    assert "skin_friction" in message and "wall_temperature_K" in message


def test_run_solves_an_optimize_case_too(tmp_path: Path, capsys) -> None:
    out = tmp_path / "out"
    status, message = _run(capsys, "run", str(_write(tmp_path, SMALL)), "--out", str(out))
    assert status == 0, message
    assert json.loads((out / "summary.json").read_text())["converged"] is True


def test_target_does_not_apply(tmp_path: Path, capsys) -> None:
    status, message = _run(capsys, "target", str(_write(tmp_path, SMALL)))
    assert status == 2 and "'target' does not apply to optimize cases" in message, message


def test_unsolvable_case_reports_status_violations_and_files(tmp_path: Path, capsys) -> None:
    # 5 to 8 km/s in 100 s: 4.9 kN on at most 1,000 kg gives under 0.6 km/s in 100 s
    # (F t / m_final with m_final >= 800 kg): infeasible; IPOPT stops, its best point is
    # written, exit status 1
    text = SMALL.replace("guess = {", 'final = { speed = "8 km/s" }\nguess = {')
    text = text.replace(
        "[optimize.objective]", "[optimize.solver]\nmax_iterations = 60\n[optimize.objective]"
    )
    out = tmp_path / "out"
    status, message = _run(capsys, "optimize", str(_write(tmp_path, text)), "--out", str(out))
    assert status == 1, message
    assert "did not converge" in message and "Traceback" not in message
    summary = json.loads((out / "summary.json").read_text())
    assert summary["converged"] is False and summary["solver_status"] != "Solve_Succeeded"
    assert summary["violations"] and "failure" in summary
    assert "trajectory.csv" in message


def test_toml_of_the_shipped_case_parses() -> None:
    raw = parse_toml((ROOT / "src/spaceflight/cases/ssto-sizing.toml").read_text())
    assert raw["kind"] == "optimize"


def test_spaceflight_optimize_stays_the_api_function_after_the_layer_is_imported() -> None:
    import spaceflight
    import spaceflight.optimize.ocp  # noqa: F401 - the subpackage of the same name
    from spaceflight import api
    from spaceflight.optimize.ocp import solve

    assert spaceflight.optimize is api.optimize and callable(solve)


def test_sweep_of_an_optimize_case_on_the_campaign_machinery(tmp_path: Path, capsys) -> None:
    import pandas as pd

    out = tmp_path / "sweep"
    status, message = _run(
        capsys, "sweep", str(_write(tmp_path, SMALL)), "optimize.phases[0].duration=50,100 s",
        "--executor", "in-process", "--out", str(out),
    )  # fmt: skip
    assert status == 0, message
    runs = pd.read_csv(out / "runs.csv")
    assert list(runs["optimize.phases[0].duration"]) == [50.0, 100.0]
    assert runs["converged"].all()
    assert runs["objective"].to_numpy() == pytest.approx([1000.0, 1000.0], abs=1e-3)


def test_sweep_warm_starts_each_point_from_its_neighbour_in_value_order(
    tmp_path: Path, capsys
) -> None:
    """Issue 9 item 5: the points of a block are solved in order of the swept value (here
    given in reverse), each from the previous point's solution (``guess_sample``);
    ``--no-warm-start`` solves each from the case's own guess."""
    import pandas as pd

    from spaceflight.runners.campaign_tasks import solve_order

    assert list(solve_order([[3.0, 1.0], [1.0, 2.0], [1.0, 1.0]])) == [2, 1, 0]
    case = str(_write(tmp_path, SMALL))
    key = "optimize.phases[0].duration"
    status, message = _run(
        capsys, "sweep", case, f"{key}=100,75,50 s", "--executor", "in-process",
        "--out", str(tmp_path / "warm"),
    )  # fmt: skip
    assert status == 0, message
    warm = pd.read_csv(tmp_path / "warm" / "runs.csv")
    assert list(warm[key]) == [100.0, 75.0, 50.0]
    assert list(warm["guess_sample"]) == [1, 2, -1]  # 50 s first, then 75 s, then 100 s
    assert warm["converged"].all()
    assert warm["objective"].to_numpy() == pytest.approx([1000.0] * 3, abs=1e-3)
    status, message = _run(
        capsys, "sweep", case, f"{key}=100,75,50 s", "--executor", "in-process",
        "--no-warm-start", "--out", str(tmp_path / "cold"),
    )  # fmt: skip
    assert status == 0, message
    cold = pd.read_csv(tmp_path / "cold" / "runs.csv")
    assert "guess_sample" not in cold and cold["converged"].all()
    # the optimum's orbit and parameters are columns of the runs (Figs. 1-2 read them)
    assert "orbit_characteristic_energy_m2_s2" in cold


def test_a_warm_start_that_fails_is_solved_again_from_the_case_guess(monkeypatch) -> None:
    """A warm-started point that does not converge is solved from the case's own guess
    (``warm_start_failed``, with the failed attempt's iterations and failure), and the
    next point starts from that solution; a retry that fails too, or a warm attempt that
    raises, leaves the chain on the last converged solution."""
    import types

    import numpy as np

    from spaceflight.runners import campaign_tasks as ct

    calls: list[tuple[float, object]] = []

    def fake_run_one(case, targets, values, guess=None):
        value = float(values[0])
        calls.append((value, None if guess is None else guess.value))
        if value == 4.0 and guess is not None:
            raise RuntimeError("warm attempt raised")
        # 2: fails warm, converges cold; 3: fails both ways; 4: raises warm, converges cold
        success = not ((value == 2.0 and guess is not None) or value == 3.0)
        solution = types.SimpleNamespace(success=success, value=value)
        row = {"converged": success, "iterations": 7 if guess is not None else 5}
        row["failure"] = None if success else "IPOPT did not converge"
        return row, solution

    monkeypatch.setattr(ct, "_run_one", fake_run_one)
    monkeypatch.setattr(ct, "takes_guess", lambda case: True)
    task = ct.BlockTask(
        case=None, targets=(), block=0, samples=np.array([10, 11, 12, 13, 14]),
        values=np.array([[3.0], [1.0], [2.0], [5.0], [4.0]]), warm_start=True,
    )  # fmt: skip
    rows = ct._per_sample_rows(task)
    # value order 1, 2 (warm fails; cold), 3 (from 2: fails; cold fails), 4 (from 2:
    # raises; cold), 5 (from 4)
    assert calls == [
        (1.0, None), (2.0, 1.0), (2.0, None), (3.0, 2.0), (3.0, None), (4.0, 2.0),
        (4.0, None), (5.0, 4.0),
    ]  # fmt: skip
    by_value = dict(zip([3.0, 1.0, 2.0, 5.0, 4.0], rows, strict=True))
    assert by_value[1.0]["guess_sample"] == -1 and not by_value[1.0]["warm_start_failed"]
    two = by_value[2.0]
    assert two["converged"] and two["guess_sample"] == -1 and two["warm_start_failed"]
    assert two["warm_start_iterations"] == 7
    assert two["warm_start_failure"] == "IPOPT did not converge"
    assert not by_value[3.0]["converged"] and by_value[3.0]["warm_start_failed"]
    four = by_value[4.0]
    assert four["converged"] and four["warm_start_failed"]
    assert "warm attempt raised" in four["warm_start_failure"]
    assert by_value[5.0]["guess_sample"] == 14 and not by_value[5.0]["warm_start_failed"]
