"""Seed 003 Figs. 1-2 from the SSTO study's sweeps: payload and mass fraction against
the target orbit's characteristic energy, with the dry-mass limits, and the SSTO against
the SSTO with its upper stage.

Run the sweeps first (each writes DIR/runs.csv), then this script::

    spaceflight sweep ssto-payload-sweep "optimize.orbit.altitude=200,250,300,350,400 km" \\
        --out out/li
    spaceflight sweep ssto-sso-payload-sweep "optimize.orbit.altitude=200,250,300,350,400 km" \\
        --out out/sso
    spaceflight sweep ssto-upper-stage "optimize.orbit.altitude=200,300,400,500,600 km" \\
        --out out/us
    python tools/ssto_payload_figures.py --out out/ssto-figures \\
        "low inclination, 57 t vehicle=out/li" "sun-synchronous, 93 t vehicle=out/sso" \\
        --upper "upper stage, low inclination=out/us"

Writes ``payload_energy.png`` (Fig. 1, from the sized vehicles' sweeps) and, with
``--upper``, ``upper_stage_energy.png`` (Fig. 2), and prints the tables.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from spaceflight.analysis.payload_energy import EnergySeries, payload_energy_table
from spaceflight.plots.payload_energy import plot_payload_energy, plot_upper_stage_energy


def _series(text: str) -> EnergySeries:
    label, sep, folder = text.rpartition("=")
    if not sep or not label:
        raise SystemExit(f"expected LABEL=SWEEP_DIR, got {text!r}")
    runs = Path(folder) / "runs.csv"
    if not runs.is_file():
        raise SystemExit(f"{text!r}: no {runs} (run the sweep first)")
    return EnergySeries(label, payload_energy_table(pd.read_csv(runs)))


def main(argv: list[str] | None = None) -> int:
    """Draw the figures; 0 on success."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "ssto", nargs="+", metavar="LABEL=SWEEP_DIR", help="a sized vehicle's payload sweep"
    )
    parser.add_argument(
        "--upper",
        action="append",
        default=[],
        metavar="LABEL=SWEEP_DIR",
        help="an upper-stage sweep",
    )
    parser.add_argument("--out", default="out/ssto-figures", help="output folder")
    args = parser.parse_args(argv)
    ssto = [_series(s) for s in args.ssto]
    upper = [_series(s) for s in args.upper]
    out = Path(args.out)
    written = [plot_payload_energy(ssto, out / "payload_energy.png")]
    if upper:
        written.append(plot_upper_stage_energy(ssto, upper, out / "upper_stage_energy.png"))
    with pd.option_context("display.width", 160, "display.float_format", "{:.6g}".format):
        for s in ssto + upper:
            print(f"{s.label}:\n{s.table.to_string(index=False)}\n")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
