"""The two-process figure rendering gives the same files as serial rendering."""

from __future__ import annotations

import hashlib
from pathlib import Path

import spaceflight
from spaceflight.plots.point_mass import plot_point_mass


def _digests(paths: list[Path]) -> dict[str, str]:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in paths}


def test_forked_and_serial_rendering_write_the_same_figures(tmp_path, monkeypatch) -> None:
    result = spaceflight.run(spaceflight.load_case("hermes-aoa-bank"))
    forked = plot_point_mass(result, tmp_path / "forked")
    monkeypatch.setenv("SPACEFLIGHT_SERIAL_PLOTS", "1")
    serial = plot_point_mass(result, tmp_path / "serial")
    assert [p.name for p in forked] == [p.name for p in serial]
    assert len(forked) == 10
    assert _digests(forked) == _digests(serial)
