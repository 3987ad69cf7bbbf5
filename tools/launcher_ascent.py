"""Solve the Scott launcher's optimal ascent (issue 8 item 6) and print its summary.

``python tools/launcher_ascent.py [--segments N] [--json PATH]``: reads the case
``scott-launcher-reference``, solves :func:`spaceflight.optimize.launcher_ascent.
solve_ascent` (IPOPT, then the engine's re-simulation) and prints the smallest specific
impulse that reaches the 300 km orbit, the milestones and the re-simulation mismatch as
JSON. Exit status 0 when IPOPT converged, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys

from spaceflight.api import load_case
from spaceflight.optimize.launcher_ascent import REFERENCE_CASE, solve_ascent, summary


def main(argv: list[str] | None = None) -> int:
    """Solve and print (and optionally write) the summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=8, help="Radau segments per phase")
    parser.add_argument("--json", help="also write the summary to this file")
    args = parser.parse_args(argv)
    problem, solution = solve_ascent(load_case(REFERENCE_CASE), args.segments)
    text = json.dumps(summary(problem, solution), indent=2)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    print(text)
    return 0 if solution.success else 1


if __name__ == "__main__":
    sys.exit(main())
