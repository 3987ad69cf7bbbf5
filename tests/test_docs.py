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


def test_relative_links_in_the_docs_resolve() -> None:
    """Every relative link of README.md and docs/**/*.md names a file that exists
    (a leading / is the repository root, as GitHub reads it)."""
    import re

    broken = []
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]:
        for target in re.findall(r"\]\(([^)\s]+)\)", page.read_text()):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue
            path = target.split("#")[0]
            resolved = ROOT / path.lstrip("/") if path.startswith("/") else page.parent / path
            if not resolved.exists():
                broken.append(f"{page.relative_to(ROOT)}: {target}")
    assert not broken, broken
