"""The 6-DoF launcher's programme from its 3-DoF reference case (issue 8 item 6).

``reference.case`` names a steered point-mass case; its run, by the one engine, gives
the pitch and yaw programme. Checked against the seed where the reference touches it
(the pitch of -11 deg at 20 s, seed 004 Fig. 6, and the vertical climb to 4.3 s of
Table 2), and bad input names ``reference.case``.
"""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from spaceflight.io.casefile import read_case, validate_case
from spaceflight.io.errors import CaseError
from spaceflight.mission.launcher import LauncherCase
from spaceflight.simulate.launcher_reference import (
    TOLERANCE_DEG,
    reference_programme,
    simplify,
)

FOLDER = read_case("scott-launcher").folder


def _raw(reference: dict) -> dict:
    raw = copy.deepcopy(read_case("scott-launcher").raw)
    raw["reference"] = reference
    return raw


def test_the_shipped_case_names_its_reference():
    case = read_case("scott-launcher").model
    assert case.reference.case == "scott-launcher-reference"
    assert case.reference.linked_case.name == "scott-launcher-reference"


@pytest.mark.parametrize(
    ("reference", "key", "words"),
    [
        ({"case": "no-such-case"}, "reference.case", "not a shipped case"),
        ({"case": "scott-launcher"}, "reference.case", "not a steered reference"),
        ({"case": "hermes-aoa-bank"}, "reference.case", "not a steered reference"),
        ({"case": "missing/reference.toml"}, "reference.case", "no such file"),
        ({"case": "scott-launcher-reference", "times": ["0 s", "1 s"]}, "reference.times",
         "not both"),
        ({}, "reference.case", "required"),
    ],
)  # fmt: skip
def test_bad_reference_names_the_key(reference, key, words):
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, _raw(reference), "launcher.toml", FOLDER)
    assert info.value.key_path == key
    assert words in str(info.value)


def test_a_path_relative_to_the_case_file(tmp_path):
    from spaceflight.io.casefile import case_to_toml, parse_toml

    source = read_case("scott-launcher-reference")
    (tmp_path / "ref.toml").write_text(case_to_toml(source.raw), encoding="utf-8")
    raw = _raw({"case": "ref.toml"})
    # the data files of the shipped case, made absolute so the copy can live elsewhere
    for config in raw["vehicle"]["configurations"]:
        if "file" in config["aero"]:
            config["aero"]["file"] = str(source.folder / config["aero"]["file"])
    ref = parse_toml((tmp_path / "ref.toml").read_text())
    ref["vehicle"]["aero_table"]["file"] = str(source.folder / ref["vehicle"]["aero_table"]["file"])
    for phase in ref["phases"]:  # configurations 2 and 3's tables
        table = phase.get("vehicle", {}).get("aero_table")
        if table is not None:
            table["file"] = str(source.folder / table["file"])
    (tmp_path / "ref.toml").write_text(case_to_toml(ref), encoding="utf-8")
    (tmp_path / "case.toml").write_text(case_to_toml(raw), encoding="utf-8")
    case = read_case(tmp_path / "case.toml").model
    assert case.reference.linked_case.name == "scott-launcher-reference"


def test_simplify_keeps_a_curve_within_the_tolerance():
    t = np.linspace(0.0, 10.0, 2001)
    y = np.column_stack([np.sin(t), 0.1 * t**2])
    nodes = simplify(t, y, 1e-3)
    assert nodes[0] == 0 and nodes[-1] == t.size - 1 and nodes.size < 200
    for k in range(2):
        assert np.max(np.abs(np.interp(t, t[nodes], y[nodes, k]) - y[:, k])) <= 1e-3


def test_programme_from_the_reference_run_follows_table_2_and_fig_6():
    programme = reference_programme(read_case("scott-launcher").model)
    t = np.asarray(programme.times)
    pitch = np.degrees(np.interp([0.0, 4.0, 20.0], t, programme.pitch))
    # Table 2: vertical climb to 4.3 s; Fig. 6: the pitch-over leaves -11 deg at 20 s
    assert pitch[0] == 0.0 and pitch[1] == 0.0
    assert pitch[2] == pytest.approx(-11.0, abs=0.1 + TOLERANCE_DEG)
    # the pointing manoeuvre of the ballistic phase ends at -113 deg (seed, Sec. 5.3)
    assert math.degrees(np.interp(240.0, t, programme.pitch)) == pytest.approx(-113.0)
    assert len(t) < 200


def test_rcs_pointing_lags_a_ramp_by_two_xi_over_omega(monkeypatch):
    """A ballistic phase under the RCS law (seed eqs. 31-32) with the gains of
    :func:`rcs_gains` is :math:`\\ddot\\theta = \\omega^2(\\theta_d - \\theta) -
    2\\xi\\omega\\dot\\theta`: on a ramp :math:`\\theta_d = r t` the pitch settles to the
    lag :math:`2\\xi r/\\omega` (final-value theorem), 0.5495 s of the ramp at the seed's
    poles. Flown at 100 km (no air to speak of), continuously controlled."""
    from tests.test_launcher_case import CASE

    from spaceflight.simulate.launcher import run_launcher_case

    data = copy.deepcopy(CASE)
    data["launch"]["altitude"] = "100 km"
    data["control"] = {"sample_rate": "0 Hz", "errors": "small_angle"}
    data["reference"] = {
        "times": ["0 s", "2 s", "12 s"],
        "pitch": ["0 deg", "0 deg", "-20 deg"],
        "yaw": ["0 deg"] * 3,
    }
    data["phases"] = [{"name": "pointing", "configuration": 3, "control": "rcs",
                       "events": [{"name": "end", "phase_time": "12 s"}]}]  # fmt: skip
    monkeypatch.setenv("SPACEFLIGHT_NO_CODEGEN", "1")  # CasADi's VM: no C build
    result = run_launcher_case(validate_case(LauncherCase, data))
    assert result.failure is None, result.failure
    t = result.trajectory
    end = t[t["time_s"] >= 10.0]
    lag = end["pitch_reference_deg"] - end["pitch_deg"]
    expected = -2.0 * 0.8645 / 3.1464 * 2.0  # deg: r = -2 deg/s
    assert np.allclose(lag, expected, atol=2e-3)
    assert result.summary["orbit"] is None  # nothing burnt: no injection


def test_the_shipped_flight_separates_table_1_masses():
    """Table 1: every separation leaves the next configuration's full mass (a burning
    stage ends dry, the ballistic coast keeps its mass), so the shipped whole flight
    passes the mass checks; a wrong drop at stage-3 ignition is named."""
    from spaceflight.simulate.launcher import check_masses

    check_masses(read_case("scott-launcher").model)
    raw = _raw({"case": "scott-launcher-reference"})
    raw["phases"][2]["events"][0]["jump"]["drop_mass"] = "100 kg"
    case = validate_case(LauncherCase, raw, "launcher.toml", FOLDER)
    with pytest.raises(ValueError) as info:
        check_masses(case)
    assert info.value.key == "phases[2].events[0].jump.drop_mass"
    assert "'pointing' ends at 3100 kg" in str(info.value)


def test_a_phase_change_carries_the_state_by_name():
    from spaceflight.dynamics.layout import Layout, Variable
    from spaceflight.simulate.phased import carry_state

    before = Layout([Variable(n, "1") for n in ("x", "servo", "integral")])
    after = Layout([Variable(n, "1") for n in ("x", "integral", "torque_held")])
    x = np.array([1.0, 2.0, 3.0])
    assert carry_state(before, x, before) is x
    assert carry_state(before, x, after).tolist() == [1.0, 3.0, 0.0]


def test_a_coast_cannot_end_at_burnout():
    raw = _raw({"case": "scott-launcher-reference"})
    raw["phases"][2]["events"][0] = {"name": "x", "burnout": True, "action": "stop"}
    with pytest.raises(CaseError) as info:
        validate_case(LauncherCase, raw, "launcher.toml", FOLDER)
    assert info.value.key_path == "phases[2].events[0].burnout"


@pytest.mark.parametrize(
    ("reference", "words"),
    [("no-such-case", "not a shipped case"), ("two-stage-sounding-rocket", "not a steered")],
)
def test_cli_bad_reference_exits_2_naming_the_key(reference, words, tmp_path, capsys):
    from spaceflight.cli.main import main
    from spaceflight.io.casefile import write_case

    loaded = read_case("scott-launcher")
    path = write_case(tmp_path / "case.toml", loaded.raw, {"reference.case": reference},
                      data_dir=loaded.folder)  # fmt: skip
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--no-plots"]) == 2
    err = capsys.readouterr().err
    assert "reference.case" in err and words in err and "Traceback" not in err
