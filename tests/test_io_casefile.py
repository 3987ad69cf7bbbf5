"""Case-file reading: quantity conversion, validation messages, TOML writing.

The models below are test-only (so these tests do not depend on the mission models);
they use the same ``Unit`` annotations as the real case models.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Annotated, Literal

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import Field, model_validator

from spaceflight.io import casefile, kinds
from spaceflight.io.casefile import (
    apply_overrides,
    case_to_toml,
    load_case,
    parse_case,
    read_case,
    validate_case,
    write_case,
)
from spaceflight.io.errors import NO_VALUE, CaseError, CaseIssue
from spaceflight.io.toml_writer import dumps
from spaceflight.io.units import format_quantity, from_si, to_si
from spaceflight.mission.quantity import (
    Angle,
    AngleList,
    AngularRate,
    CaseModel,
    HeatFlux,
    Length,
    Time,
    Torque,
    Unit,
    UnitsOf,
)
from spaceflight.runners import registry


class ConstantBank(CaseModel):
    type: Literal["constant"]
    value: Angle


class LinearBank(CaseModel):
    type: Literal["linear"]
    start_value: Angle
    end_value: Angle


class Guidance(CaseModel):
    bank: ConstantBank | LinearBank = Field(discriminator="type")
    angle_of_attack: AngleList = []
    entry_altitude: Length | None = None


class Phase(CaseModel):
    name: str
    duration: Time
    spin_rate: AngularRate = 0.0


class Vehicle(CaseModel):
    mass: Annotated[float, Unit("kg"), Field(gt=0.0)]
    heat_flux_limit: HeatFlux = 1e6
    disturbance_torque: Torque = 0.0


class ToyCase(CaseModel):
    kind: Literal["toy"]
    name: str
    description: str = ""
    vehicle: Vehicle
    guidance: Guidance
    phases: list[Phase] = []
    stations: dict[str, Phase] = {}

    @model_validator(mode="after")
    def _phases_have_unique_names(self) -> ToyCase:
        names = [p.name for p in self.phases]
        if len(set(names)) != len(names):
            raise ValueError(f"phase names must be unique, got {names}")
        return self


_TOY = registry.CaseKind("toy", "test-only kind", lambda: ToyCase, lambda: None)

GOOD = """
kind = "toy"
name = "toy-case"
description = "a test case"

[vehicle]
mass = "1200 kg"
heat_flux_limit = "440 kW/m**2"
disturbance_torque = "1e-7 N*m"

[guidance]
bank = { type = "linear", start_value = "10 deg", end_value = "80 deg" }
angle_of_attack = { values = [40, 30, 20], unit = "deg" }
entry_altitude = "120 km"

[[phases]]
name = "coast"
duration = "170 day"
spin_rate = "20 rpm"

[stations.a]
name = "a"
duration = "1 min"
"""


def _validate(text: str) -> ToyCase:
    return validate_case(ToyCase, tomllib.loads(text), "toy.toml")


def _error(text: str) -> CaseError:
    with pytest.raises(CaseError) as info:
        _validate(text)
    return info.value


def _with(section_line: str, old: str, new: str) -> str:
    assert old in GOOD, old
    return GOOD.replace(old, new)


def test_good_case_is_converted_to_si() -> None:
    case = _validate(GOOD)
    # Exact unit definitions: SI Brochure (BIPM 2019) table 8: 1 deg = pi/180 rad,
    # 1 min = 60 s, 1 d = 86400 s; 1 rpm = 2 pi rad / 60 s.
    assert case.vehicle.mass == 1200.0
    assert case.vehicle.heat_flux_limit == pytest.approx(440e3, rel=1e-15)
    assert case.vehicle.disturbance_torque == pytest.approx(1e-7, rel=1e-15)
    assert isinstance(case.guidance.bank, LinearBank)
    assert case.guidance.bank.end_value == pytest.approx(80 * math.pi / 180, rel=1e-15)
    assert case.guidance.angle_of_attack == pytest.approx(
        [40 * math.pi / 180, 30 * math.pi / 180, 20 * math.pi / 180], rel=1e-15
    )
    assert case.guidance.entry_altitude == 120e3
    assert case.phases[0].duration == 170 * 86400.0
    assert case.phases[0].spin_rate == pytest.approx(20 * 2 * math.pi / 60, rel=1e-15)
    assert case.stations["a"].duration == 60.0


def test_list_of_quantity_strings_is_accepted() -> None:
    text = _with(
        "",
        'angle_of_attack = { values = [40, 30, 20], unit = "deg" }',
        'angle_of_attack = ["40 deg", "0.5 rad"]',
    )
    case = _validate(text)
    assert case.guidance.angle_of_attack == pytest.approx([40 * math.pi / 180, 0.5], rel=1e-15)


def test_discriminated_union_picks_the_member() -> None:
    text = _with(
        "",
        'bank = { type = "linear", start_value = "10 deg", end_value = "80 deg" }',
        'bank = { type = "constant", value = "-45 deg" }',
    )
    case = _validate(text)
    assert isinstance(case.guidance.bank, ConstantBank)
    assert case.guidance.bank.value == pytest.approx(-math.pi / 4, rel=1e-15)


def test_wrong_unit_names_key_value_and_expected_dimension() -> None:
    error = _error(_with("", 'end_value = "80 deg"', 'end_value = "80 kg"'))
    assert error.key_path == "guidance.bank.end_value"
    assert error.value == "80 kg"
    assert str(error) == (
        "case file 'toy.toml': guidance.bank.end_value = '80 kg': expected an angle "
        '(unit convertible to rad), e.g. "80 deg"'
    )


def test_missing_unit_is_an_error() -> None:
    error = _error(_with("", 'mass = "1200 kg"', "mass = 1200"))
    assert error.key_path == "vehicle.mass"
    assert error.value == 1200
    assert "missing unit" in error.expected and "kg" in error.expected


def test_number_string_without_unit_is_an_error() -> None:
    error = _error(_with("", 'entry_altitude = "120 km"', 'entry_altitude = "120"'))
    assert error.key_path == "guidance.entry_altitude"
    assert "missing unit" in str(error)


def test_angular_rate_needs_an_angle_unit() -> None:
    # pint alone would read "3 Hz" as 3 rad/s (the radian has dimension one).
    error = _error(_with("", 'spin_rate = "20 rpm"', 'spin_rate = "3 Hz"'))
    assert error.key_path == "phases[0].spin_rate"
    assert "angular rate" in error.expected


def test_unparsable_unit_is_an_error() -> None:
    error = _error(_with("", 'mass = "1200 kg"', 'mass = "1200 klingons"'))
    assert error.key_path == "vehicle.mass"
    assert "unknown unit" in error.expected


def test_unknown_key_lists_allowed_keys() -> None:
    error = _error(_with("", 'mass = "1200 kg"', 'mass = "1200 kg"\nmas = "3 kg"'))
    assert error.key_path == "vehicle.mas"
    assert error.expected == (
        "unknown key 'mas' (did you mean 'mass'?); allowed keys: disturbance_torque, "
        "heat_flux_limit, mass"
    )


def test_unknown_union_tag_lists_allowed_values() -> None:
    error = _error(_with("", 'type = "linear"', 'type = "cubic"'))
    assert error.key_path == "guidance.bank.type"
    assert error.value == "cubic"
    assert "'constant', 'linear'" in error.expected


def test_table_form_with_wrong_unit() -> None:
    error = _error(_with("", 'unit = "deg" }', 'unit = "m" }'))
    assert error.key_path.startswith("guidance.angle_of_attack.values[0]")
    assert "angle" in error.expected


def test_pydantic_errors_quote_the_raw_value_and_the_si_unit() -> None:
    error = _error(_with("", 'mass = "1200 kg"', 'mass = "-5 kg"'))
    assert error.key_path == "vehicle.mass"
    assert error.value == "-5 kg"
    assert error.expected == "should be greater than 0 kg"


def test_angle_bounds_are_stated_in_degrees() -> None:
    class Site(CaseModel):
        latitude: Annotated[Angle, Field(ge=-math.pi / 2, le=math.pi / 2)]

    with pytest.raises(CaseError) as info:
        validate_case(Site, {"latitude": "95 deg"}, "s.toml")
    assert str(info.value) == (
        "case file 's.toml': latitude = '95 deg': should be less than or equal to 90 deg"
    )


def test_missing_required_key() -> None:
    text = GOOD.replace('mass = "1200 kg"\n', "")
    error = _error(text)
    assert error.key_path == "vehicle.mass"
    assert error.value is NO_VALUE
    assert "required key is missing" in str(error)


def test_model_validator_message_is_kept() -> None:
    text = GOOD + '\n[[phases]]\nname = "coast"\nduration = "1 s"\n'
    error = _error(text)
    assert "phase names must be unique" in str(error)
    assert "Value error" not in str(error)


def test_several_errors_are_reported_together() -> None:
    text = _with("", 'mass = "1200 kg"', "mass = 1200\nfoo = 1")
    text = text.replace('duration = "170 day"', 'duration = "170 m"')
    error = _error(text)
    paths = [issue.key_path for issue in error.issues]
    assert paths == ["vehicle.mass", "vehicle.foo", "phases[0].duration"]
    lines = str(error).splitlines()
    assert lines[0] == "case file 'toy.toml': 3 errors"
    assert len(lines) == 4


def test_unknown_kind_lists_allowed_kinds() -> None:
    with pytest.raises(CaseError) as info:
        parse_case({"kind": "rocket", "name": "x"}, "x.toml")
    assert info.value.key_path == "kind"
    assert info.value.value == "rocket"
    for kind in kinds.allowed_kinds():
        assert repr(kind) in info.value.expected


def test_missing_kind() -> None:
    with pytest.raises(CaseError) as info:
        parse_case({"name": "x"}, "x.toml")
    assert info.value.key_path == "kind"
    assert "required key is missing" in str(info.value)


def test_load_case_from_path_with_registered_kind(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(registry.KINDS, "toy", _TOY)
    path = tmp_path / "toy.toml"
    path.write_text(GOOD, encoding="utf-8")
    loaded = read_case(path)
    assert isinstance(loaded.model, ToyCase)
    assert loaded.raw["vehicle"]["mass"] == "1200 kg"
    assert loaded.path == path
    assert load_case(str(path)).name == "toy-case"


def test_invalid_toml_and_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "broken.toml"
    path.write_text('kind = "toy\n', encoding="utf-8")
    with pytest.raises(CaseError, match="invalid TOML"):
        load_case(path)
    with pytest.raises(CaseError, match="no such file"):
        load_case(tmp_path / "absent.toml")
    with pytest.raises(CaseError, match="not a shipped case"):
        load_case("no-such-case-name")


def test_written_case_reads_back_with_overrides(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setitem(registry.KINDS, "toy", _TOY)
    raw = tomllib.loads(GOOD)
    path = write_case(
        tmp_path / "out" / "targeted.toml",
        raw,
        {"guidance.bank.end_value": "78.5 deg", "phases[0].duration": "3 day"},
    )
    case = load_case(path)
    assert case.guidance.bank.end_value == pytest.approx(78.5 * math.pi / 180, rel=1e-15)
    assert case.phases[0].duration == 3 * 86400.0
    assert raw["guidance"]["bank"]["end_value"] == "80 deg"  # the original is untouched
    assert path.read_text().startswith('kind = "toy"\nname = "toy-case"\n')


def test_apply_overrides_rejects_bad_paths() -> None:
    raw = tomllib.loads(GOOD)
    with pytest.raises(ValueError, match="phases"):
        apply_overrides(raw, {"phases[3].duration": "1 s"})
    with pytest.raises(ValueError, match="not inside a table"):
        apply_overrides(raw, {"name.x": 1})


def test_list_cases_reads_descriptions() -> None:
    cases = casefile.list_cases()
    assert [name for name, _ in cases] == casefile.shipped_case_names()
    assert all(isinstance(description, str) for _, description in cases)


def test_case_issue_text() -> None:
    assert CaseIssue("a.b", "1 m", "expected x").describe() == "a.b = '1 m': expected x"
    assert CaseIssue("a.b", NO_VALUE, "required").describe() == "a.b: required"


# -- units --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "si_unit", "expected"),
    [
        # International foot = 0.3048 m exactly (1959 yard and pound agreement; NIST SP 811).
        ("1 ft", "m", 0.3048),
        # Pound-force = 4.4482216152605 N (NIST SP 811, appendix B.8).
        ("1 lbf", "N", 4.4482216152605),
        # Day = 86 400 s (SI Brochure, 9th ed., table 8).
        ("170 day", "s", 170 * 86400.0),
        ("51.5 deg", "rad", 51.5 * math.pi / 180),
        ("20 rpm", "rad/s", 20 * 2 * math.pi / 60),
        ("440 kW/m**2", "W/m**2", 440e3),
        ("7.5 km/s", "m/s", 7500.0),
    ],
)
def test_to_si_published_conversions(text: str, si_unit: str, expected: float) -> None:
    assert to_si(text, si_unit, "x") == pytest.approx(expected, rel=1e-14)


def test_dimensionless_field_accepts_bare_number() -> None:
    assert to_si(0.85, "1", "target.mach") == 0.85
    assert to_si("0.85", "1", "target.mach") == 0.85


@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False))
@settings(max_examples=50, deadline=None)
def test_format_quantity_round_trip(value_deg: float) -> None:
    value_rad = to_si(f"{value_deg!r} deg", "rad", "x")
    text = format_quantity(value_rad, "rad", "deg")
    assert to_si(text, "rad", "x") == pytest.approx(value_rad, rel=1e-11, abs=1e-300)
    assert from_si(value_rad, "rad", "deg") == pytest.approx(value_deg, rel=1e-12, abs=1e-300)


# -- TOML writer --------------------------------------------------------------------

_keys = st.text(min_size=1, max_size=8)
_scalars = (
    st.booleans()
    | st.integers(min_value=-(2**63), max_value=2**63 - 1)
    | st.floats(allow_nan=False)
    | st.text(max_size=12)
)
_values = st.recursive(
    _scalars | st.lists(_scalars, max_size=4),
    lambda children: (
        st.dictionaries(_keys, children, max_size=4)
        | st.lists(st.dictionaries(_keys, children, min_size=1, max_size=3), min_size=1, max_size=3)
    ),
    max_leaves=12,
)


@given(st.dictionaries(_keys, _values, max_size=5))
@settings(max_examples=100, deadline=None)
def test_toml_writer_round_trip(data: dict) -> None:
    assert tomllib.loads(dumps(data)) == data


def test_toml_writer_rejects_unwritable_values() -> None:
    with pytest.raises(ValueError, match="cannot write"):
        dumps({"a": object()})


def test_case_to_toml_keeps_units() -> None:
    text = case_to_toml(tomllib.loads(GOOD))
    assert 'mass = "1200 kg"' in text
    assert tomllib.loads(text) == tomllib.loads(GOOD)


class PlainUnionGuidance(CaseModel):
    """A union without a declared discriminator: the walker finds the Literal ``type``."""

    bank: ConstantBank | LinearBank | None = None


def test_union_without_declared_discriminator_is_resolved_by_literal_field() -> None:
    data = {"bank": {"type": "constant", "value": "30 deg"}}
    case = validate_case(PlainUnionGuidance, data, "plain.toml")
    assert case.bank.value == pytest.approx(math.pi / 6, rel=1e-15)
    with pytest.raises(CaseError) as info:
        validate_case(PlainUnionGuidance, {"bank": {"value": "30 deg"}}, "plain.toml")
    assert info.value.key_path == "bank.type"
    assert "required key is missing; allowed values: 'constant', 'linear'" in str(info.value)


def test_written_case_still_finds_its_data_files(tmp_path: Path) -> None:
    source = tmp_path / "cases"
    (source / "data").mkdir(parents=True)
    (source / "data" / "aero.csv").write_text("mach,CL\n0,0\n")
    raw = {"kind": "toy", "name": "t", "vehicle": {"table": "data/aero.csv", "name": "x.y"}}
    inside = write_case(source / "targeted" / ".." / "copy.toml", raw, data_dir=source)
    assert tomllib.loads(inside.read_text())["vehicle"]["table"] == "data/aero.csv"
    outside = write_case(tmp_path / "elsewhere" / "copy.toml", raw, data_dir=source)
    moved = tomllib.loads(outside.read_text())["vehicle"]
    assert moved["table"] == (source / "data" / "aero.csv").resolve().as_posix()
    assert moved["name"] == "x.y"  # not a file: unchanged
    assert raw["vehicle"]["table"] == "data/aero.csv"  # the original is untouched


class Bounded(CaseModel):
    free: list[str] = []
    lower: Annotated[list[float], UnitsOf("free", lambda n: _ALIASES.get(n, n))] | None = None


class BoundedCase(CaseModel):
    kind: Literal["toy"] = "toy"
    name: str
    guidance: Guidance
    targeting: Bounded | None = None


_ALIASES = {"bank_end": "guidance.bank.end_value"}


def test_bounds_take_the_units_of_the_keys_they_bound() -> None:
    raw = {
        "name": "b",
        "guidance": {"bank": {"type": "linear", "start_value": "1 deg", "end_value": "2 deg"},
                     "entry_altitude": "120 km"},
        "targeting": {"free": ["bank_end", "guidance.entry_altitude"],
                      "lower": ["60 deg", "100 km"]},
    }
    case = validate_case(BoundedCase, raw, "b.toml")
    assert case.targeting.lower == pytest.approx([math.radians(60.0), 100e3], rel=1e-15)
    raw["targeting"]["lower"] = [1.0, "100 kg"]
    with pytest.raises(CaseError) as info:
        validate_case(BoundedCase, raw, "b.toml")
    paths = [issue.key_path for issue in info.value.issues]
    assert paths == ["targeting.lower[0]", "targeting.lower[1]"]
    assert "missing unit" in info.value.issues[0].expected
    assert "m" in info.value.issues[1].expected


def test_bounds_inside_a_union_member_and_an_array_of_tables() -> None:
    class Plain(CaseModel):
        type: Literal["plain"] = "plain"

    class WithBounds(CaseModel):
        type: Literal["bounded"] = "bounded"
        free: list[str] = []
        lower: Annotated[list[float], UnitsOf("free")] = []

    class Multi(CaseModel):
        kind: Literal["toy"] = "toy"
        name: str
        guidance: Guidance
        steps: list[Annotated[Plain | WithBounds, Field(discriminator="type")]] = []

    raw = {
        "name": "m",
        "guidance": {"bank": {"type": "constant", "value": "1 deg"}},
        "steps": [{"type": "plain"},
                  {"type": "bounded", "free": ["guidance.bank.value"], "lower": ["30 deg"]}],
    }
    case = validate_case(Multi, raw, "m.toml")
    assert case.steps[1].lower == pytest.approx([math.radians(30.0)], rel=1e-15)
