"""Atmospheres: US76 against the standard's Table I, ISA as in the SSTO study, exponential."""

from __future__ import annotations

import csv
from importlib import resources

import casadi as ca
import numpy as np
import pytest

from spaceflight.environment.atmosphere import ATMOSPHERE_OUTPUTS
from spaceflight.environment.exponential import ExponentialAtmosphere
from spaceflight.environment.isa import ISA
from spaceflight.environment.us76 import US76, US76_LIMITS, us76_limits

M0, R_STAR = 0.0289644, 8.31432


def _table1() -> list[dict[str, str]]:
    """U.S. Standard Atmosphere 1976, Table I values (package copy, see its header)."""
    text = resources.files("spaceflight").joinpath("data/us76/us76_table1.csv").read_text()
    return list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))


ROWS = _table1()
LOW_ROWS = [r for r in ROWS if r["label"].startswith("H")]
HIGH_ROWS = [r for r in ROWS if r["label"].startswith("Z")]


@pytest.mark.parametrize("row", LOW_ROWS, ids=lambda r: r["label"])
def test_us76_below_86_km_matches_table_1(row: dict[str, str]) -> None:
    # NOAA-S/T 76-1562, Table I, layer boundaries; required 0.1 %.
    state = US76().evaluate(float(row["Z_geometric_km"]) * 1e3)
    assert state["temperature"] == pytest.approx(float(row["T_K"]), rel=1e-3)
    assert state["pressure"] == pytest.approx(float(row["p_Pa"]), rel=1e-3)
    assert state["speed_of_sound"] == pytest.approx(float(row["a_m_s"]), rel=1e-3)
    rho_table = float(row["rho_kg_m3"])
    if row["label"] == "H71":
        # The CSV copy prints 6.4261e-5, inconsistent with its own p and T_M
        # (p M0 / (R* T_M) = 6.4211e-5, the standard's value): check against the latter.
        rho_table = float(row["p_Pa"]) * M0 / (R_STAR * float(row["TM_K"]))
        assert rho_table == pytest.approx(6.4211e-5, rel=2e-5)
    assert state["density"] == pytest.approx(rho_table, rel=1e-3)


@pytest.mark.parametrize("row", HIGH_ROWS, ids=lambda r: r["label"])
def test_us76_above_86_km_matches_table_1(row: dict[str, str]) -> None:
    # NOAA-S/T 76-1562, Table I, 86-1000 km geometric; required 1 % (we reach 2e-4).
    state = US76().evaluate(float(row["Z_geometric_km"]) * 1e3)
    assert state["temperature"] == pytest.approx(float(row["T_K"]), rel=1e-4)
    assert state["pressure"] == pytest.approx(float(row["p_Pa"]), rel=1e-3)
    assert state["density"] == pytest.approx(float(row["rho_kg_m3"]), rel=1e-3)


def test_us76_speed_of_sound_at_86_km_and_viscosity_at_sea_level() -> None:
    # Table I: a(86 km) = 274.10 m/s; mu(0) = 1.7894e-5 Pa s (NOAA-S/T 76-1562, Table I)
    state = US76().evaluate([86e3, 0.0])
    assert state["speed_of_sound"][0] == pytest.approx(274.10, abs=0.02)
    assert state["dynamic_viscosity"][1] == pytest.approx(1.7894e-5, rel=1e-4)


def test_us76_agrees_with_ussa1976_package_below_86_km() -> None:
    ussa1976 = pytest.importorskip("ussa1976")
    z = np.array([0.0, 5e3, 11e3, 25e3, 40e3, 55e3, 70e3, 79.5e3])
    peer = ussa1976.compute(z=z, variables=["t", "p", "rho", "cs"])
    ours = US76().evaluate(z)
    # the package returns molecular-scale T below 86 km: equal to kinetic T below 80 km
    np.testing.assert_allclose(ours["temperature"], peer["t"].values, rtol=1e-6)
    np.testing.assert_allclose(ours["pressure"], peer["p"].values, rtol=5e-5)
    np.testing.assert_allclose(ours["density"], peer["rho"].values, rtol=5e-5)
    np.testing.assert_allclose(ours["speed_of_sound"], peer["cs"].values, rtol=5e-5)


def test_us76_is_smooth_across_86_km_and_finite_everywhere() -> None:
    f = US76().function()
    h = ca.SX.sym("h")
    outputs = ca.vertcat(*f(h))
    jac = ca.Function("us76_jacobian", [h], [ca.jacobian(outputs, h)])
    boundaries = [
        -5e3,
        0.0,
        11019.1,
        20063.1,
        32161.9,
        47350.1,
        51412.5,
        71802.0,
        80e3,
        86e3,
        91e3,
        110e3,
        115e3,
        120e3,
        150e3,
        500e3,
        1000e3,
        1001e3,
        1500e3,
    ]
    for z in boundaries:
        for value in (f(z), (jac(z),)):
            assert all(np.all(np.isfinite(np.asarray(v))) for v in value), z
    state = US76().evaluate(np.array([86e3 - 1e-3, 86e3 + 1e-3]))
    for name in ("temperature", "pressure", "density", "speed_of_sound"):
        lo, hi = state[name]
        assert abs(hi / lo - 1.0) < 2e-5, name  # the standard's own 86 km step is ~1e-5


def test_us76_extrapolation_and_limits() -> None:
    assert us76_limits() == US76_LIMITS == (-5000.0, 1000e3)
    f = US76().function()
    p_1000, p_1100 = float(f(1000e3)[1]), float(f(1100e3)[1])
    assert 0.0 < p_1100 < p_1000  # keeps decreasing, stays positive
    with pytest.raises(ValueError, match="outside the US76 limits"):
        US76().evaluate(1000.5e3)
    with pytest.raises(ValueError, match="outside the US76 limits"):
        US76().evaluate([0.0, -6e3])
    with pytest.raises(ValueError):
        US76().evaluate(float("nan"))


def test_isa_as_in_the_ssto_study() -> None:
    # seed 003 sec. II.IV: above h = 84852 m, p = rho = 0 and T = 186.87 K
    isa = ISA(geopotential_input=True)
    state = isa.evaluate([84853.0, 120e3])
    np.testing.assert_array_equal(state["pressure"], 0.0)
    np.testing.assert_array_equal(state["density"], 0.0)
    np.testing.assert_array_equal(state["temperature"], 186.87)
    # a = sqrt(1.4 R* T / M0) at 186.87 K
    np.testing.assert_allclose(
        state["speed_of_sound"], np.sqrt(1.4 * R_STAR * 186.87 / M0), rtol=1e-12
    )


@pytest.mark.parametrize("row", LOW_ROWS[:-1], ids=lambda r: r["label"])
def test_isa_layers_match_table_1(row: dict[str, str]) -> None:
    # ISA and US76 share the layers below 84.852 km' (ISO 2533:1975); Table I values, 0.1 %
    state = ISA(geopotential_input=True).evaluate(float(row["H_geopotential_km"]) * 1e3)
    assert state["temperature"] == pytest.approx(float(row["TM_K"]), rel=1e-3)
    assert state["pressure"] == pytest.approx(float(row["p_Pa"]), rel=1e-3)
    assert state["speed_of_sound"] == pytest.approx(float(row["a_m_s"]), rel=1e-3)


def test_isa_geometric_input_converts_altitude() -> None:
    # 11.019 km geometric = 11 km' geopotential: T = 216.65 K (Table I)
    assert ISA().evaluate(11019.1)["temperature"] == pytest.approx(216.65, abs=0.01)


def test_exponential_atmosphere() -> None:
    model = ExponentialAtmosphere()
    state = model.evaluate([0.0, 7200.0])
    assert state["density"][0] == 1.225
    assert state["density"][1] == pytest.approx(1.225 / np.e, rel=1e-14)
    # ideal gas: p = rho R* T / M0 -> 101325 Pa at sea level for the US76 values (Table I)
    assert state["pressure"][0] == pytest.approx(101325.0, rel=1e-5)
    assert state["speed_of_sound"][0] == pytest.approx(340.29, abs=0.01)
    # the documented fit quality against US76, 0-90 km
    z = np.linspace(0.0, 90e3, 91)
    ratio = model.evaluate(z)["density"] / US76().evaluate(z)["density"]
    assert 0.7 < ratio.min() and ratio.max() < 1.4
    with pytest.raises(ValueError, match="scale_height"):
        ExponentialAtmosphere(scale_height=-1.0)


@pytest.mark.parametrize(
    "model", [US76(), ISA(), ExponentialAtmosphere()], ids=lambda m: type(m).__name__
)
def test_common_interface(model) -> None:
    h = ca.SX.sym("h")
    expressions = model.expressions(h)
    for name in ATMOSPHERE_OUTPUTS:
        assert name in expressions
    f = model.function()
    assert f is model.function()
    assert f.name_out() == list(model.output_names)
    state = model.evaluate(np.array([[0.0, 1e3], [2e3, 3e3]]))
    assert set(state) == set(model.output_names)
    assert all(v.shape == (2, 2) for v in state.values())
    assert float(model.expressions(0.0)["density"]) == pytest.approx(
        state["density"][0, 0], rel=1e-12
    )


def test_smooth_isa_stays_on_the_layers_and_rounds_their_corners() -> None:
    """``ISA(smooth=True)``: within 0.06 K, 0.04 m/s, 2e-6 (pressure) and 3e-4 (density)
    of the exact layers (ISO 2533:1975) below the top, and differentiable at the layer
    bases, where the exact layers' temperature gradient jumps (Table 4: +1.0 to
    +2.8 K/km' at 32 km')."""
    import casadi as ca

    exact, smooth = ISA(geopotential_input=True), ISA(geopotential_input=True, smooth=True)
    h = np.linspace(-4900.0, 84850.0, 100_001)
    a, b = exact.evaluate(h), smooth.evaluate(h)
    assert np.max(np.abs(a["temperature"] - b["temperature"])) < 0.06
    assert np.max(np.abs(a["speed_of_sound"] - b["speed_of_sound"])) < 0.04
    assert np.max(np.abs(b["pressure"] / a["pressure"] - 1.0)) < 2e-6
    assert np.max(np.abs(b["density"] / a["density"] - 1.0)) < 3e-4
    # the cut-off of the SSTO study is kept
    assert smooth.evaluate(84853.0)["density"] == 0.0
    # down to the model's lower limit (-5 km geometric), as the exact layers
    low = ISA(smooth=True).limits[0]
    lo_exact, lo_smooth = ISA().evaluate(low), ISA(smooth=True).evaluate(low)
    for name in ("temperature", "pressure", "density"):
        assert lo_smooth[name] == pytest.approx(lo_exact[name], rel=3e-4), name
    # the temperature's slope: a jump of 1.8 K/km' at 32 km' in the exact layers, none
    # in the smooth variant (its slope changes over the 100 m' node spacing)
    x = ca.SX.sym("h")
    for model, jump in ((exact, 1.8e-3), (smooth, 0.0)):
        slope = ca.Function("dT", [x], [ca.jacobian(model.expressions(x)["temperature"], x)])
        left, right = float(slope(32000.0 - 1e-3)), float(slope(32000.0 + 1e-3))
        assert right - left == pytest.approx(jump, abs=1e-5)
    with pytest.raises(ValueError, match="ISA.smooth must be a bool"):
        ISA(smooth="yes")  # type: ignore[arg-type]
