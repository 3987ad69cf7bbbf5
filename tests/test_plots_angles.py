"""Angle-history display rules: wraps left open, undefined 3-1-3 splits, aliasing."""

from __future__ import annotations

import numpy as np

from spaceflight.plots.angles import (
    SEPARABLE_NUTATION_DEG,
    break_at_wraps,
    largest_turn_per_sample_deg,
    runs_of,
    separable,
)


def test_a_wrapped_sawtooth_is_cut_at_each_wrap_and_nowhere_else() -> None:
    time_s = np.arange(0.0, 10.0, 0.05)
    angle = np.mod(120.0 * time_s + 180.0, 360.0) - 180.0  # 3 s period
    x, y = break_at_wraps(time_s, angle)
    assert np.isnan(y).sum() == np.count_nonzero(np.abs(np.diff(angle)) > 180.0) == 3
    steps = np.abs(np.diff(y))
    assert np.nanmax(steps) < 180.0  # no stroke across the panel
    assert np.array_equal(x[~np.isnan(x)], time_s)


def test_precession_and_spin_are_undefined_at_zero_nutation() -> None:
    nutation = np.array([0.0, 0.1 * SEPARABLE_NUTATION_DEG, SEPARABLE_NUTATION_DEG, 1.0, 180.0])
    assert separable(nutation).tolist() == [False, False, True, True, False]
    assert runs_of(~separable(nutation)) == [(0, 2), (4, 5)]


def test_turn_per_sample_measures_aliasing() -> None:
    time_s = np.array([0.0, 50.0, 100.0])
    omega = np.tile([0.0, 0.0, 2.0 * np.pi / 3.0], (3, 1))  # 20 rpm
    assert np.isclose(largest_turn_per_sample_deg(time_s, omega), 6000.0)
    assert largest_turn_per_sample_deg(time_s[:1], omega[:1]) == 0.0
