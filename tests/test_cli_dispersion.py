"""`spaceflight dispersion`: a Monte Carlo batch from the command line."""

from __future__ import annotations

import subprocess
import sys

import pandas as pd


def _spaceflight(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "spaceflight.cli.main", *args],
                          capture_output=True, text=True, timeout=300)


def test_dispersion_writes_runs_statistics_and_figures(tmp_path) -> None:
    done = _spaceflight("dispersion", "hermes-aoa-bank", "--runs", "6", "--seed", "2",
                        "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    runs = pd.read_csv(tmp_path / "runs.csv")
    assert len(runs) == 6
    assert set(runs["end_event"]) == {"target_reached"}
    assert (runs["dfpa_deg"].abs() <= 0.1).all()
    assert (tmp_path / "statistics.csv").exists()
    for name in ("dispersion_endpoints.png", "dispersion_peaks.png"):
        assert (tmp_path / "plots" / name).stat().st_size > 10_000


def test_dispersion_rejects_negative_spread(tmp_path) -> None:
    done = _spaceflight("dispersion", "hermes-aoa-bank", "--runs", "2", "--density", "-0.1",
                        "--out", str(tmp_path))
    assert done.returncode == 2
    assert "--density" in done.stderr and "Traceback" not in done.stderr
