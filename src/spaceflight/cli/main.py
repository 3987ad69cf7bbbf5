"""The ``spaceflight`` command: a thin shell over :mod:`spaceflight.api`.

Commands::

    spaceflight --version
    spaceflight cases
    spaceflight run CASE [--out DIR] [--no-plots]
    spaceflight target CASE [--out DIR] [--write-case PATH] [--no-plots]

``CASE`` is a shipped case name or a path to a TOML case file. Exit status: 0 on
success, 1 on a physics failure (or targeting that did not converge; the outputs are
still written), 2 on a case-file or usage error (message only, no traceback).

Only the standard library is imported at start-up; rich, pydantic and the numeric
stack are imported when a command needs them, so ``spaceflight --version`` is instant.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from spaceflight import __version__

__all__ = ["EXIT_FAILURE", "EXIT_OK", "EXIT_USAGE", "build_parser", "main"]

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``spaceflight`` command."""
    parser = argparse.ArgumentParser(
        prog="spaceflight",
        description="Simulate and optimise the flight of launch vehicles, re-entry "
        "vehicles and spacecraft.",
    )
    parser.add_argument("--version", action="version", version=f"spaceflight {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show tracebacks of input errors (for developers)"
    )
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.add_parser("cases", help="list the shipped cases")
    run = commands.add_parser("run", help="run a case and write its outputs")
    target = commands.add_parser("target", help="adjust a case to hit its target, then run it")
    for sub in (run, target):
        sub.add_argument("case", metavar="CASE", help="shipped case name or TOML file path")
        sub.add_argument("--out", type=Path, default=None, help="output folder (default out/NAME)")
        sub.add_argument("--no-plots", action="store_true", help="do not draw the figures")
    target.add_argument(
        "--write-case", type=Path, default=None, metavar="PATH", help="write the targeted case"
    )
    spread = commands.add_parser(
        "dispersion", help="Monte Carlo dispersion of a point-mass case, as one batch"
    )
    spread.add_argument("case", metavar="CASE", help="shipped case name or TOML file path")
    spread.add_argument("--runs", type=int, default=1000, help="number of runs (run 0 nominal)")
    spread.add_argument("--seed", type=int, default=0, help="random seed")
    spread.add_argument(
        "--fpa-deg",
        type=float,
        default=0.1,
        help="initial flight-path angle dispersion, +- deg (uniform)",
    )
    spread.add_argument("--density", type=float, default=0.10, help="density factor 1 +- this")
    spread.add_argument("--lift", type=float, default=0.05, help="CL factor 1 +- this")
    spread.add_argument("--drag", type=float, default=0.0, help="CD factor 1 +- this")
    spread.add_argument("--out", type=Path, default=None, help="output folder")
    spread.add_argument("--no-plots", action="store_true", help="do not draw the figures")
    return parser


def _console(stderr: bool = False) -> Any:
    from rich.console import Console

    return Console(stderr=stderr, highlight=False)


def _error(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)


def _default_out(case: Any, suffix: str = "") -> Path:
    name = re.sub(r"[^\w.-]+", "-", str(getattr(case, "name", "case"))).strip("-") or "case"
    return Path("out") / (name + suffix)


def _write(result: Any, out_dir: Path, plots: bool, console: Any) -> int:
    from spaceflight.api import write_outputs

    try:
        outputs = write_outputs(result, out_dir, plots=plots)
    except OSError as error:
        _error(f"cannot write outputs to {str(out_dir)!r}: {error}")
        return EXIT_FAILURE
    files = ", ".join(str(p) for p in outputs.files.values())
    figures = f" and {len(outputs.plots)} figures in {out_dir / 'plots'}" if outputs.plots else ""
    console.print(f"wrote {files}{figures}", soft_wrap=True)
    return EXIT_OK


def _report_failure(result: Any) -> int:
    if result.failure is None:
        return EXIT_OK
    _error(f"physics failure: {result.failure}")
    return EXIT_FAILURE


def _cmd_cases() -> int:
    from spaceflight.cli.report import print_cases
    from spaceflight.io.casefile import list_cases

    print_cases(_console(), list_cases())
    return EXIT_OK


def _cmd_run(args: argparse.Namespace) -> int:
    from spaceflight.api import read_case, run
    from spaceflight.cli.report import print_summary

    loaded = read_case(args.case)
    result = run(loaded.model, progress=sys.stderr.isatty())
    console = _console()
    print_summary(console, result.summary, getattr(loaded.model, "kind", ""))
    status = _write(result, args.out or _default_out(loaded.model), not args.no_plots, console)
    return max(status, _report_failure(result))


def _cmd_target(args: argparse.Namespace) -> int:
    from spaceflight.api import read_case
    from spaceflight.cli.report import print_mapping, print_summary
    from spaceflight.io.casefile import write_case
    from spaceflight.optimize.targeting import target_case

    loaded = read_case(args.case)
    outcome = target_case(loaded.model, loaded.raw)
    console = _console()
    status = "[green]converged[/green]" if outcome.converged else "[red]did not converge[/red]"
    console.print(f"[bold]targeting {getattr(loaded.model, 'name', '')}: {status}[/bold]")
    details = [
        f"{k} {getattr(outcome, k)}" for k in ("status", "iterations") if getattr(outcome, k, "")
    ]
    if details:
        console.print(", ".join(details), markup=False)
    print_mapping(console, "parameters", dict(outcome.parameters).items())
    print_mapping(console, "miss", dict(outcome.miss).items())
    print_mapping(console, "margins", dict(outcome.margins).items())
    exit_status = EXIT_OK if outcome.converged else EXIT_FAILURE
    if outcome.result is not None:
        print_summary(console, outcome.result.summary, getattr(loaded.model, "kind", ""))
        out_dir = args.out or _default_out(loaded.model, "-targeted")
        exit_status = max(exit_status, _write(outcome.result, out_dir, not args.no_plots, console))
        exit_status = max(exit_status, _report_failure(outcome.result))
    if args.write_case is not None:
        if outcome.targeted_raw is None:
            _error("targeting returned no case to write; --write-case ignored")
            return max(exit_status, EXIT_FAILURE)
        path = write_case(args.write_case, outcome.targeted_raw)
        console.print(f"wrote the targeted case to {path}", soft_wrap=True)
    return exit_status


def _cmd_dispersion(args: argparse.Namespace) -> int:
    import math

    from spaceflight.analysis.dispersion import Dispersions, monte_carlo
    from spaceflight.api import read_case
    from spaceflight.cli.report import print_mapping

    for name in ("fpa_deg", "density", "lift", "drag"):
        if not getattr(args, name) >= 0:
            raise ValueError(f"--{name.replace('_', '-')} = {getattr(args, name)}: must be >= 0")
    loaded = read_case(args.case)
    spread = Dispersions(math.radians(args.fpa_deg), args.density, args.lift, args.drag)
    console = _console()
    if sys.stderr.isatty():
        from rich.progress import Progress

        with Progress(console=_console(stderr=True), transient=True) as bar:
            task = bar.add_task("runs finished", total=args.runs)
            mc = monte_carlo(
                loaded.model,
                args.runs,
                spread,
                args.seed,
                progress=lambda done, total: bar.update(task, completed=done),
            )
    else:
        mc = monte_carlo(loaded.model, args.runs, spread, args.seed)
    out_dir = args.out or _default_out(loaded.model, "-dispersion")
    out_dir.mkdir(parents=True, exist_ok=True)
    mc.runs.to_csv(out_dir / "runs.csv", index=False)
    stats = mc.statistics()
    stats.to_csv(out_dir / "statistics.csv")
    rows = [
        (
            f"{col} mean / std / min / max",
            f"{stats.loc[col, 'mean']:.6g} / {stats.loc[col, 'std']:.3g} / "
            f"{stats.loc[col, 'min']:.6g} / {stats.loc[col, 'max']:.6g}",
        )
        for col in ("end_time_s", "mach", "max_heat_flux_W_m2", "max_dynamic_pressure_Pa")
    ]
    print_mapping(console, f"{args.runs} runs of {loaded.model.name}", rows)
    written = [out_dir / "runs.csv", out_dir / "statistics.csv"]
    if not args.no_plots:
        from spaceflight.plots.dispersion import plot_dispersion

        written += plot_dispersion(mc.runs, loaded.model.name, out_dir)
    console.print(f"wrote {', '.join(str(p) for p in written)}", soft_wrap=True)
    failed = int(mc.runs["failure"].notna().sum())
    if failed:
        _error(f"{failed} of {args.runs} runs ended in a physics failure (see runs.csv)")
        return EXIT_FAILURE
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``spaceflight`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` when None.

    Returns
    -------
    int
        The exit status: 0 success, 1 physics failure or no convergence, 2 input error.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    from spaceflight.io.errors import CaseError

    try:
        if args.command == "cases":
            return _cmd_cases()
        if args.command == "run":
            return _cmd_run(args)
        if args.command == "dispersion":
            return _cmd_dispersion(args)
        return _cmd_target(args)
    except CaseError as error:
        if args.debug:
            raise
        print(str(error), file=sys.stderr)
        return EXIT_USAGE
    except ValueError as error:
        # Bad input caught below the case-file layer (the DESIGN.md ValueError contract).
        if args.debug:
            raise
        _error(f"{error} (spaceflight --debug ... shows the traceback)")
        return EXIT_USAGE
    except KeyboardInterrupt:
        _error("interrupted")
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
