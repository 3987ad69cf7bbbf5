"""Documentation stays true: the assembled validation page matches its sources."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_validation_page_is_up_to_date() -> None:
    tool = ROOT / "tools" / "build_validation_md.py"
    done = subprocess.run([sys.executable, str(tool), "--check"], cwd=ROOT)
    assert done.returncode == 0, "run: python tools/build_validation_md.py"


def test_benchmarks_page_names_existing_scripts() -> None:
    text = (ROOT / "docs" / "benchmarks.md").read_text()
    for script in ("bench_hermes_solve_ivp.py", "bench_hermes_batch.py",
                   "bench_attitude_damper.py", "bench_spin_sweep.py"):
        assert script in text
        assert (ROOT / "benchmarks" / script).exists()
