"""``spaceflight payload-energy``: seed 003 Figs. 1-2 from the SSTO study's sweeps.

Payload and final-mass fraction against the target orbit's characteristic energy with
the dry-mass limits (Fig. 1, from sized vehicles' payload sweeps), and the SSTO against
the SSTO with its upper stage (Fig. 2, with ``--upper``). Each sweep is given as
``LABEL=SWEEP_DIR``, the folder ``spaceflight sweep`` wrote (its ``runs.csv``)::

    spaceflight sweep ssto-payload-sweep "optimize.orbit.altitude=200,250,300,350,400 km" \\
        --out out/li
    spaceflight sweep ssto-upper-stage "optimize.orbit.altitude=200,300,400,500,600 km" \\
        --out out/us
    spaceflight payload-energy "low inclination, 57 t vehicle=out/li" \\
        --upper "upper stage, low inclination=out/us" --out out/ssto-figures

Writes ``payload_energy.png`` and, with ``--upper``, ``upper_stage_energy.png`` in the
output folder, and prints the tables
(:func:`spaceflight.analysis.payload_energy.payload_energy_table`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["add_arguments", "cmd_payload_energy"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The command's arguments."""
    parser.add_argument("ssto", nargs="+", metavar="LABEL=SWEEP_DIR",
                        help="a sized vehicle's payload sweep (the folder of its runs.csv)")
    parser.add_argument("--upper", action="append", default=[], metavar="LABEL=SWEEP_DIR",
                        help="an upper-stage sweep (Fig. 2)")
    parser.add_argument("--out", default="out/ssto-figures", help="output folder")


def _series(option: str, text: str):  # noqa: ANN202 - an EnergySeries
    import pandas as pd

    from spaceflight.analysis.payload_energy import EnergySeries, payload_energy_table
    from spaceflight.io.errors import OptionError

    label, sep, folder = text.rpartition("=")
    if not sep or not label.strip():
        raise OptionError(option, text, "LABEL=SWEEP_DIR (a label, '=', a sweep's folder)")
    runs = Path(folder) / "runs.csv"
    if not runs.is_file():
        raise OptionError(option, text, f"a folder written by spaceflight sweep (no {runs})")
    return EnergySeries(label, payload_energy_table(pd.read_csv(runs)))


def cmd_payload_energy(args: argparse.Namespace) -> int:
    """Draw Figs. 1-2 and print their tables; exit status 0."""
    import pandas as pd

    from spaceflight.plots.payload_energy import plot_payload_energy, plot_upper_stage_energy

    ssto = [_series("LABEL=SWEEP_DIR", s) for s in args.ssto]
    upper = [_series("--upper", s) for s in args.upper]
    out = Path(args.out)
    written = [plot_payload_energy(ssto, out / "payload_energy.png")]
    if upper:
        written.append(plot_upper_stage_energy(ssto, upper, out / "upper_stage_energy.png"))
    with pd.option_context("display.width", 160, "display.float_format", "{:.6g}".format):
        for s in ssto + upper:
            print(f"{s.label}:\n{s.table.to_string(index=False)}\n")
    print("wrote " + ", ".join(str(p) for p in written))
    return 0
