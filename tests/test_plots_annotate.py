"""Label helpers of the figures: hemisphere formatting and event grouping."""

from __future__ import annotations

import pytest

from spaceflight.plots.annotate import event_groups, format_latitude, format_longitude


@pytest.mark.parametrize(
    ("longitude_deg", "text"),
    [(-70.7, "70.7° W"), (70.7, "70.7° E"), (289.3, "70.7° W"), (0.0, "0.0°"), (180.0, "180.0°")],
)
def test_longitude_is_written_with_its_hemisphere(longitude_deg: float, text: str) -> None:
    assert format_longitude(longitude_deg) == text


def test_latitude_is_written_with_its_hemisphere() -> None:
    assert format_latitude(6.94) == "6.9° N"
    assert format_latitude(-12.0) == "12.0° S"


def test_events_close_in_time_share_one_label() -> None:
    events = [
        {"name": "target_mach_reached", "time_s": 606.89},
        {"name": "target_reached", "time_s": 607.15},
        {"name": "bank_reversal", "time_s": 300.0},
        {"name": "no_time", "time_s": None},
    ]
    assert event_groups(events, close=6.0) == [
        (300.0, "bank_reversal"),
        (606.89, "target_mach_reached, target_reached"),
    ]
