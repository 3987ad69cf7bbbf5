"""Solve the Scott launcher's optimal ascent (issue 8 item 6) and print its summary.

``python tools/launcher_ascent.py [--segments N] [--json PATH]``: reads the case
``scott-launcher-reference``, solves :func:`spaceflight.optimize.launcher_ascent.
solve_ascent` (IPOPT, then the engine's re-simulation) and prints the smallest specific
impulse that reaches the 300 km orbit, the milestones and the re-simulation mismatch as
JSON. Exit status 0 when IPOPT converged, 1 otherwise.

``--six-dof DIR``: also fly the optimum in 6-DoF: the case ``scott-launcher`` with
its motors at the optimal specific impulse (vacuum thrust scaled with it, so that each
motor still burns its Table 1 propellant in its Table 1 burn time), the third-stage
ignition at the optimum's and the optimum's pitch and yaw as its ``[reference]`` table
(:func:`spaceflight.optimize.launcher_ascent.programme`), written to ``DIR`` as a case
file and run; its injection orbit is added to the summary as ``six_dof``.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from spaceflight.api import load_case, run
from spaceflight.io.casefile import read_case, write_case
from spaceflight.optimize.launcher_ascent import REFERENCE_CASE, solve_ascent
from spaceflight.optimize.launcher_ascent_report import programme, summary

SIX_DOF_CASE = "scott-launcher"


def six_dof_case(solution: Any, folder: Path) -> Path:
    """Write the 6-DoF case flying the optimum (see the module's docstring)."""
    loaded = read_case(SIX_DOF_CASE)
    raw = loaded.raw
    k = solution.parameters["specific_impulse_scale"]
    overrides: dict[str, Any] = {}
    for i, stage in enumerate(raw["vehicle"]["mass_properties"]["stages"]):
        motor = stage["motor"]
        thrust = float(str(motor["vacuum_thrust"]).split()[0]) * float(k)
        isp = float(str(motor["specific_impulse"]).split()[0]) * k
        key = f"vehicle.mass_properties.stages[{i}].motor"
        overrides[f"{key}.vacuum_thrust"] = f"{thrust!r} N"
        overrides[f"{key}.specific_impulse"] = f"{isp!r} s"
    names = [p["name"] for p in raw["phases"]]
    pointing = names.index("pointing")
    overrides[f"phases[{pointing}].events[0].time"] = f"{solution.phase('stage_3').start_time!r} s"
    times, pitch, yaw = programme(solution)
    overrides["reference"] = {
        "times": [f"{float(t)!r} s" for t in times],
        "pitch": [f"{math.degrees(float(a))!r} deg" for a in pitch],
        "yaw": [f"{math.degrees(float(a))!r} deg" for a in yaw],
    }
    overrides["name"] = "scott-launcher-optimal"
    overrides["description"] = "Seed 004 launcher in 6-DoF on the optimised ascent"
    path = folder / "scott-launcher-optimal.toml"
    return write_case(path, raw, overrides, data_dir=loaded.folder)


def main(argv: list[str] | None = None) -> int:
    """Solve and print (and optionally write) the summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--segments", type=int, default=8, help="Radau segments per phase")
    parser.add_argument("--json", help="also write the summary to this file")
    parser.add_argument("--six-dof", help="write and fly the 6-DoF case in this folder")
    args = parser.parse_args(argv)
    problem, solution = solve_ascent(load_case(REFERENCE_CASE), args.segments)
    figures = summary(problem, solution)
    if args.six_dof:
        path = six_dof_case(solution, Path(args.six_dof))
        result = run(str(path))
        figures["six_dof"] = {
            "case": str(path),
            "failure": None if result.failure is None else str(result.failure),
            "orbit": result.summary.get("orbit"),
        }
    text = json.dumps(figures, indent=2, default=str)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            f.write(text + "\n")
    print(text)
    return 0 if solution.success else 1


if __name__ == "__main__":
    sys.exit(main())
