"""Tests of spaceflight.vehicle.aero (AeroTable) and the Hermes / Shuttle tables.

Published numbers: the tudatpy-examples Shuttle tables (propagation/input/STS_CL.dat,
STS_CD.dat, shipped as data/winged_reentry/tudat_STS_C{L,D}.dat) and Betts' analytic
Shuttle model (Betts 2010, sec. 6.1).
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from spaceflight.vehicle.aero import AeroTable, read_tudat_table
from spaceflight.vehicle.hermes import (
    HERMES,
    SHUTTLE_REFERENCE_AREA,
    evaluate_betts_shuttle,
    hermes_aero_table,
    shuttle_aero_table,
)

DEG = math.pi / 180.0
ROOT = Path(__file__).resolve().parents[1]

# Values as printed in tudatpy-examples propagation/input/STS_CL.dat and STS_CD.dat
# (rows = angle of attack 0..40 deg step 5, columns = Mach 3 4 5 8 10 15 20 50).
PUBLISHED = [
    # (coefficient, mach, alpha_deg, value)
    ("CL", 3.0, 0.0, -0.0370000000000000),
    ("CL", 4.0, 5.0, 0.0617363894882910),
    ("CL", 8.0, 20.0, 0.364923775994345),
    ("CL", 20.0, 40.0, 0.884002067289427),
    ("CL", 50.0, 30.0, 0.644699814951862),
    ("CD", 3.0, 40.0, 0.993008825879752),
    ("CD", 4.0, 5.0, 0.0906255384146767),
    ("CD", 10.0, 20.0, 0.191780075646243),
    ("CD", 5.0, 35.0, 0.672871094541423),
    ("CD", 50.0, 0.0, 0.0800000000000000),
]


def _tiny_table(**kwargs: object) -> AeroTable:
    mach = np.array([1.0, 2.0, 3.0, 4.0])
    alpha = np.array([0.0, 0.1, 0.2, 0.3])
    cl = np.add.outer(mach, 10 * alpha)
    return AeroTable(("mach", "angle_of_attack"), (mach, alpha), {"CL": cl}, **kwargs)


# ----------------------------------------------------------------- tudat loading
def test_tudat_reader_grids_as_published() -> None:
    path = ROOT / "src/spaceflight/data/winged_reentry/tudat_STS_CL.dat"
    alpha, mach, block = read_tudat_table(path)
    np.testing.assert_array_equal(mach, [3, 4, 5, 8, 10, 15, 20, 50])
    np.testing.assert_allclose(alpha, np.arange(0, 41, 5) * DEG, rtol=0, atol=1e-14)
    assert block.shape == (9, 8)


@pytest.mark.parametrize("name,mach,alpha_deg,value", PUBLISHED)
def test_shuttle_table_exact_at_published_nodes(
    name: str, mach: float, alpha_deg: float, value: float
) -> None:
    # Exactly the published node value (linear interpolation is exact at nodes).
    table = shuttle_aero_table()
    alpha = table.grids[1][int(round(alpha_deg / 5))]
    assert table.evaluate(mach, alpha)[name] == value


@pytest.mark.parametrize("name,mach,alpha_deg,value", PUBLISHED)
def test_smooth_table_interpolates_published_nodes(
    name: str, mach: float, alpha_deg: float, value: float
) -> None:
    # The cubic B-spline interpolates the nodes; tolerance 1e-9 (coefficient units).
    table = shuttle_aero_table("smooth")
    alpha = table.grids[1][int(round(alpha_deg / 5))]
    assert table.evaluate(mach, alpha)[name] == pytest.approx(value, abs=1e-9)


def test_linear_midpoints_are_averages_of_published_nodes() -> None:
    table = shuttle_aero_table()
    # alpha midpoint 7.5 deg at Mach 4: mean of the 5 and 10 deg published values.
    got = table.evaluate(4.0, 7.5 * DEG)
    assert got["CL"] == pytest.approx(0.5 * (0.0617363894882910 + 0.182832056647783), abs=1e-12)
    assert got["CD"] == pytest.approx(0.5 * (0.0906255384146767 + 0.112558469525585), abs=1e-12)
    # cell centre Mach 3.5, alpha 2.5 deg: mean of the four corners.
    corners = [0.106800000000000, 0.0943000000000000, 0.107002690141920, 0.0906255384146767]
    assert table.evaluate(3.5, 2.5 * DEG)["CD"] == pytest.approx(np.mean(corners), abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(
    mach=st.floats(3.0, 50.0),
    alpha=st.floats(0.0, 40.0 * DEG),
)
def test_linear_interpolant_bounded_by_cell_corners(mach: float, alpha: float) -> None:
    # Property of multilinear interpolation: the value lies within the cell's corners.
    table = shuttle_aero_table()
    m_grid, a_grid = table.grids
    i = min(int(np.searchsorted(m_grid, mach, side="right")) - 1, m_grid.size - 2)
    j = min(int(np.searchsorted(a_grid, alpha, side="right")) - 1, a_grid.size - 2)
    for name, values in table.coefficients.items():
        cell = values[i : i + 2, j : j + 2]
        got = float(table.evaluate(mach, alpha)[name])
        assert cell.min() - 1e-12 <= got <= cell.max() + 1e-12


# ----------------------------------------------------------------- smooth option
def test_smooth_gradients_finite_and_continuous() -> None:
    table = hermes_aero_table("smooth")
    mach, alpha = ca.SX.sym("mach"), ca.SX.sym("alpha")
    c = table.expressions(mach, alpha)
    jac = ca.Function("j", [mach, alpha], [ca.jacobian(ca.vertcat(c["CL"], c["CD"]),
                                                       ca.vertcat(mach, alpha))])
    m = np.linspace(0.31, 29.9, 41)
    a = np.linspace(0.01, 44.9 * DEG, 23)
    mm, aa = np.meshgrid(m, a)
    values = np.array(jac(mm.reshape(1, -1), aa.reshape(1, -1)))
    assert np.all(np.isfinite(values))
    # continuity of dCL/dalpha across a node (alpha = 20 deg, Mach 20): the B-spline is
    # C2, so the one-sided slopes 1e-6 rad apart agree to 1e-3 per rad.
    d = ca.Function("d", [mach, alpha], [ca.jacobian(c["CL"], alpha)])
    left, right = float(d(20.0, 20 * DEG - 1e-6)), float(d(20.0, 20 * DEG + 1e-6))
    assert left == pytest.approx(right, abs=1e-3)


def test_linear_expressions_usable_in_casadi_function() -> None:
    table = hermes_aero_table()
    mach, alpha = ca.MX.sym("mach"), ca.MX.sym("alpha")
    c = table.expressions(mach, alpha)
    f = ca.Function("f", [mach, alpha], [c["CL"] / c["CD"]])
    assert float(f(20.0, 30 * DEG)) == pytest.approx(0.644699814951862 / 0.443347164873121)


# ----------------------------------------------------------------- scale factors
def test_symbolic_scale_factor_disperses_lift_only() -> None:
    table = hermes_aero_table()
    mach, alpha, p = ca.SX.sym("mach"), ca.SX.sym("alpha"), ca.SX.sym("p")
    c = table.expressions(mach, alpha, scale={"CL": 1.0 + 0.05 * p})
    f = ca.Function("f", [mach, alpha, p], [c["CL"], c["CD"]])
    base = table.evaluate(20.0, 30 * DEG)
    cl, cd = f(20.0, 30 * DEG, 1.0)
    assert float(cl) == pytest.approx(1.05 * float(base["CL"]), rel=1e-14)
    assert float(cd) == pytest.approx(float(base["CD"]), rel=1e-14)
    with pytest.raises(ValueError, match="Cm"):
        table.expressions(mach, alpha, scale={"Cm": 1.0})


# ----------------------------------------------------------------- out of range
def test_clamp_evaluates_at_table_edge_and_reports() -> None:
    table = shuttle_aero_table(out_of_range="clamp")
    got = table.evaluate([60.0, 2.0], [50 * DEG, -5 * DEG])
    assert got["CL"][0] == 0.884002067289427  # Mach 50, alpha 40 deg node
    assert got["CD"][1] == 0.106800000000000  # Mach 3, alpha 0 node
    report = table.check_range([2.0, 10.0, 60.0], [0.1, 0.2, 0.8], time=[0.0, 1.0, 2.0])
    assert not report.in_range
    text = " ".join(report.warnings)
    assert "mach below" in text and "mach above" in text and "angle_of_attack above" in text
    assert "t = 0 s" in text and "clamped" in text
    assert table.check_range([5.0, 6.0], [0.1, 0.2]).in_range


def test_clamp_is_explicit_in_the_expression() -> None:
    table = shuttle_aero_table()
    mach, alpha = ca.SX.sym("mach"), ca.SX.sym("alpha")
    text = str(table.expressions(mach, alpha)["CL"])
    assert "fmin" in text and "fmax" in text


def test_error_mode_limit_expressions_positive_inside() -> None:
    table = hermes_aero_table(out_of_range="error")
    assert table.out_of_range == "error"
    mach, alpha = ca.SX.sym("mach"), ca.SX.sym("alpha")
    limits = ca.Function("g", [mach, alpha], [ca.vertcat(*table.limit_expressions(mach, alpha))])
    inside = np.array(limits(0.85, 0.3)).ravel()
    assert np.all(inside > 0)
    outside = np.array(limits(0.2, 50 * DEG)).ravel()
    names = table.limit_names()
    assert [n for n, v in zip(names, outside, strict=True) if v < 0] == [
        "mach >= 0.3",
        "angle_of_attack <= 0.785398163397",
    ]
    assert "not allowed" in table.check_range([0.2], [0.1]).warnings[0]


# ----------------------------------------------------------------- bad input
def test_non_increasing_mach_axis_raises_naming_axis() -> None:
    with pytest.raises(ValueError, match="'mach'.*strictly increasing"):
        AeroTable(
            ("mach", "angle_of_attack"),
            ([1.0, 3.0, 2.0], [0.0, 0.1]),
            {"CL": np.zeros((3, 2))},
        )


@pytest.mark.parametrize(
    "kwargs,match",
    [
        ({"coefficients": {"CL": np.zeros((3, 4))}}, "shape"),
        ({"coefficients": {"CL": np.full((4, 4), np.nan)}}, "non-finite"),
        ({"interpolation": "cubic"}, "interpolation"),
        ({"out_of_range": "extrapolate"}, "out_of_range"),
        ({"grids": (np.array([1.0, 2.0, 3.0, 4.0]), np.array([0.0, np.inf, 1, 2]))}, "angle"),
    ],
)
def test_bad_tables_raise(kwargs: dict, match: str) -> None:
    base = {
        "axes": ("mach", "angle_of_attack"),
        "grids": (np.array([1.0, 2.0, 3.0, 4.0]), np.array([0.0, 0.1, 0.2, 0.3])),
        "coefficients": {"CL": np.zeros((4, 4))},
    }
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        AeroTable(**base)


def test_smooth_needs_four_nodes_and_inputs_count() -> None:
    with pytest.raises(ValueError, match="at least 4"):
        AeroTable(("mach",), ([1.0, 2.0, 3.0],), {"CD": [0.1, 0.2, 0.3]}, interpolation="smooth")
    with pytest.raises(ValueError, match="one per axis"):
        _tiny_table().evaluate(1.0)


def test_table_is_immutable_and_hash_by_content() -> None:
    a, b = _tiny_table(), _tiny_table()
    assert a == b and hash(a) == hash(b)
    assert a != a.with_options(interpolation="smooth")
    with pytest.raises(ValueError):
        a.grids[0][0] = 5.0


# ----------------------------------------------------------------- Hermes table
def test_hermes_constants_from_seed() -> None:
    # Seed 001, sec. 2: lifting surface 73 m^2, reference length 10 m, 16 000 kg;
    # sec. 3: heat-flow constant 0.000164, exponents 0.5 and 3.0.
    assert (HERMES.reference_area, HERMES.reference_length, HERMES.mass) == (73.0, 10.0, 16000.0)
    assert HERMES.heat_flux_coefficient == 0.000164
    assert SHUTTLE_REFERENCE_AREA == pytest.approx(249.909, abs=1e-3)  # 2690 ft^2


def test_hermes_table_range_and_shuttle_nodes() -> None:
    table = hermes_aero_table()
    assert table.limits["mach"] == (0.3, 30.0)
    assert table.limits["angle_of_attack"] == pytest.approx((0.0, 45 * DEG), abs=1e-15)
    shuttle = shuttle_aero_table()
    for mach in (3.0, 4.0, 5.0, 8.0, 10.0, 15.0, 20.0):
        i = int(np.nonzero(table.grids[0] == mach)[0][0])
        k = int(np.nonzero(shuttle.grids[0] == mach)[0][0])
        for name in ("CL", "CD"):
            # every 5-deg node of the Hermes table is the published Shuttle value
            np.testing.assert_array_equal(
                table.coefficients[name][i, 0:17:2], shuttle.coefficients[name][k]
            )


def test_hermes_table_csv_reproducible_by_generator() -> None:
    result = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "build_hermes_aero.py"), "--check"],
        capture_output=True, text=True, check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_hypersonic_table_agrees_with_betts_model() -> None:
    # Cross-check of two independent Shuttle fits: the tudat table at Mach 20 and Betts'
    # analytic model (Betts 2010, sec. 6.1). Stated agreement: within 10 % in CL and CD
    # over 15-40 deg (the entry range), within 8 % in L/D.
    alpha = np.arange(15.0, 40.1, 5.0) * DEG
    table = hermes_aero_table().evaluate(20.0, alpha)
    betts = evaluate_betts_shuttle(alpha)
    np.testing.assert_allclose(table["CL"], betts["CL"], rtol=0.10)
    np.testing.assert_allclose(table["CD"], betts["CD"], rtol=0.10)
    np.testing.assert_allclose(table["CL"] / table["CD"], betts["CL"] / betts["CD"], rtol=0.08)


def test_hermes_lift_to_drag_plausible() -> None:
    # Shuttle-class gliders: hypersonic L/D about 1-1.5 at 30-40 deg, subsonic maximum
    # L/D about 4-5 (brief; Shuttle-orbiter class).
    table = hermes_aero_table()
    hyp = table.evaluate(25.0, np.array([30.0, 40.0]) * DEG)
    ld_hyp = hyp["CL"] / hyp["CD"]
    assert 1.0 <= ld_hyp[1] < ld_hyp[0] <= 1.5
    alpha = np.linspace(0.0, 20.0, 201) * DEG
    sub = table.evaluate(0.5, alpha)
    assert 4.0 <= float(np.max(sub["CL"] / sub["CD"])) <= 5.0
