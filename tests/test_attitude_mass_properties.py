"""Mass properties from components (ISEE-3, Langone 2003 Sec. 4.3, Table 1)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from spaceflight.vehicle.mass_properties import (
    check_inertia,
    composite,
    hollow_cylinder,
    isee3_mass_properties,
    point_mass,
    slender_rod,
    solid_cylinder,
)


def test_isee3_inertia_from_components():
    # Langone (2003) Sec. 4.3: I1 = I2 ~ 7000, I3 ~ 13500 kg m^2 (rounded in the report;
    # its own Table 1 sums to 7031 and 13533). Tolerance 1 % (~70 / 135 kg m^2).
    moments, _ = isee3_mass_properties().principal()
    assert moments[0] == pytest.approx(7000.0, rel=0.01)
    assert moments[1] == pytest.approx(moments[0], rel=1e-12)
    assert moments[2] == pytest.approx(13500.0, rel=0.01)


def test_isee3_body_cylinder_matches_report():
    # Langone (2003) Sec. 4.3: body alone I1 = I2 = 189.44, I3 = 175.83 kg m^2 (+-0.01)
    body = solid_cylinder("body", 470.0, 0.865, 1.61)
    inertia = body.inertia_matrix()
    assert inertia[0, 0] == pytest.approx(189.44, abs=0.01)
    assert inertia[2, 2] == pytest.approx(175.83, abs=0.01)


def test_rod_about_root_is_one_third_ml2():
    # Hughes (1986) App. B: slender rod about its end, m l^2 / 3 (Table 1: 4 kg, 50 m -> 3333)
    mp = composite([slender_rod("wire", 4.0, 50.0, (1, 0, 0))])
    assert mp.inertia_about((0, 0, 0))[1, 1] == pytest.approx(4.0 * 50.0**2 / 3.0, rel=1e-12)
    assert mp.inertia_about((0, 0, 0))[0, 0] == pytest.approx(0.0, abs=1e-9)


def test_hollow_cylinder_limits():
    # thin-walled limit r_i -> r_o: I_axial = m r^2 (Hughes App. B), within 1e-3 relative
    hc = hollow_cylinder("tube", 2.0, 1.0, 0.9999, 3.0)
    assert hc.inertia_matrix()[2, 2] == pytest.approx(2.0, rel=1e-3)


@given(m=st.floats(0.1, 100), x=st.floats(-5, 5), y=st.floats(-5, 5), z=st.floats(-5, 5))
def test_parallel_axis_two_point_masses(m, x, y, z):
    # two equal masses at +-r about their centre: J = 2 m (r.r 1 - r r^T)
    r = np.array([x, y, z])
    if np.linalg.norm(r) < 1e-3:
        return
    parts = [point_mass("a", m, r), point_mass("b", m, -r), solid_cylinder("c", 1e-6, 0.01, 0.01)]
    mp = composite(parts)
    expected = 2 * m * (r @ r * np.eye(3) - np.outer(r, r))
    assert np.allclose(mp.inertia_cm_B, expected, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize(
    "inertia, match",
    [
        ([100.0, 200.0, -5.0], "positive definite"),
        ([0.0, 1.0, 1.0], "positive definite"),
        ([1.0, 1.0, 3.0], "triangle inequality"),
        ([[1.0, 2.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], "symmetric"),
    ],
)
def test_non_physical_inertia_raises(inertia, match):
    with pytest.raises(ValueError, match=match):
        check_inertia(inertia)


def test_bad_component_inputs():
    with pytest.raises(ValueError, match="mass"):
        solid_cylinder("x", -1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="direction"):
        slender_rod("x", 1.0, 1.0, (0, 0, 0))
    with pytest.raises(ValueError, match="inner_radius"):
        hollow_cylinder("x", 1.0, 1.0, 1.5, 1.0)
