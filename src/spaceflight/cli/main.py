"""The ``spaceflight`` command: a thin shell over :mod:`spaceflight.api`.

Commands::

    spaceflight --version
    spaceflight cases
    spaceflight run CASE [--out DIR] [--no-plots]
    spaceflight target CASE [--out DIR] [--write-case PATH] [--no-plots]
    spaceflight dispersion CASE [--runs N] [--seed S] [--fpa-deg D] [--density F]
                                [--lift F] [--drag F] [--out DIR] [--no-plots]
                                [--vary KEY=DIST ...] [--sampler mc|lhs|sobol]
                                [--scheduler ADDRESS] [--workers N] [--resume]
    spaceflight sweep CASE KEY=VALUES ... [--out DIR] [--scheduler ADDRESS] [--workers N]
                                [--no-warm-start]
    spaceflight optimize CASE [--out DIR] [--no-plots]

``CASE`` is a shipped case name or a path to a TOML case file. Exit status
(:mod:`spaceflight.cli.status`): 0 on success; 1 on a physics failure, targeting that
did not converge, or a write that failed part-way (disk full); 2 on an input error
(case file, option, output folder: message only, no traceback); 3 on an unexpected
internal error (one line; ``--debug`` shows the traceback); 130 when interrupted.

Only the standard library is imported at start-up; rich, pydantic and the numeric
stack are imported when a command needs them, so ``spaceflight --version`` is instant.
"""

from __future__ import annotations

import argparse
import contextlib
import signal
import sys
import threading
import warnings
from collections.abc import Iterator, Sequence
from typing import Any

from spaceflight import __version__
from spaceflight.cli.status import (
    EXIT_FAILURE,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
)

__all__ = ["EXIT_FAILURE", "EXIT_OK", "EXIT_USAGE", "build_parser", "main"]

_DISPERSION_OPTIONS = {"runs": "--runs", "seed": "--seed", "fpa_deg": "--fpa-deg",
                       "density": "--density", "lift": "--lift", "drag": "--drag"}


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``spaceflight`` command."""
    parser = argparse.ArgumentParser(
        prog="spaceflight",
        description="Simulate and optimise the flight of launch vehicles, re-entry "
        "vehicles and spacecraft.",
    )
    parser.add_argument("--version", action="version", version=f"spaceflight {__version__}")
    parser.add_argument(
        "--debug", action="store_true", help="show tracebacks of errors (for developers)"
    )
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    commands.add_parser("cases", help="list the shipped cases")
    run = commands.add_parser("run", help="run a case and write its outputs")
    target = commands.add_parser(
        "target", help="adjust a point-mass case to hit its target, then run it"
    )
    spread = commands.add_parser(
        "dispersion", help="dispersion campaign of any case keys (Dask or in-process)"
    )
    swept = commands.add_parser("sweep", help="run a case over a grid of key values")
    optimum = commands.add_parser(
        "optimize", help="solve a trajectory-optimisation case (IPOPT) and re-simulate it"
    )
    figures = commands.add_parser(
        "payload-energy", help="seed 003 Figs. 1-2 (payload vs C3) from SSTO sweeps"
    )
    from spaceflight.cli.payload_energy import add_arguments

    add_arguments(figures)
    for sub in (run, target, spread, swept, optimum):
        sub.add_argument("case", metavar="CASE", help="shipped case name or TOML file path")
        sub.add_argument("--out", default=None, help="output folder (default out/NAME)")
        sub.add_argument("--no-plots", action="store_true", help="do not draw the figures")
    target.add_argument(
        "--write-case", default=None, metavar="PATH", help="write the targeted case"
    )
    spread.add_argument("--runs", type=int, default=None,
                        help="number of runs (default 1000; without --vary run 0 is nominal)")
    spread.add_argument("--seed", type=int, default=None, help="random seed, >= 0 (default 0)")
    spread.add_argument(
        "--fpa-deg", type=float, default=0.1,
        help="initial flight-path angle dispersion, +- deg (uniform), in [0, 90)",
    )
    spread.add_argument(
        "--density", type=float, default=0.10, help="density factor 1 +- this, in [0, 1)"
    )
    spread.add_argument("--lift", type=float, default=0.05, help="CL factor 1 +- this, in [0, 1)")
    spread.add_argument("--drag", type=float, default=0.0, help="CD factor 1 +- this, in [0, 1)")
    from spaceflight.cli.campaign import add_campaign_options

    spread.add_argument("--vary", action="append", metavar="KEY=DIST",
                        help="disperse a case key: normal(sd=1 deg), uniform(a, b), ...")
    spread.add_argument("--sampler", choices=("mc", "lhs", "sobol"), default=None,
                        help="sampling design (default mc)")
    swept.add_argument("assignments", nargs="+", metavar="KEY=VALUES",
                       help="a key and its values: 0,5,10 rpm or linspace(a, b, n)")
    swept.add_argument("--no-warm-start", action="store_true",
                       help="an optimize case: solve every point from the case's own guess "
                            "(default: each from its neighbour's solution)")
    for sub in (spread, swept):
        add_campaign_options(sub)
    return parser


def _check_options(args: argparse.Namespace) -> None:
    """Check the options that need no case (dispersion factors, --out, --write-case)."""
    from spaceflight.io.errors import OptionError

    for name in ("out", "write_case"):
        value = getattr(args, name, None)
        if value is not None and not str(value).strip():
            raise OptionError(f"--{name.replace('_', '-')}", str(value), "expected a path")
    if args.command != "dispersion":
        return
    from spaceflight.api import check_dispersion_factors

    try:
        check_dispersion_factors(
            1000 if args.runs is None else args.runs, args.fpa_deg, args.density, args.lift,
            args.drag, 0 if args.seed is None else args.seed,
        )
    except OptionError as problem:
        raise OptionError(
            _DISPERSION_OPTIONS.get(problem.option, problem.option),
            problem.value,
            problem.expected,
        ) from None


def _dispatch(args: argparse.Namespace) -> int:
    from spaceflight.cli import commands

    _check_options(args)
    if args.command == "cases":
        return commands.cmd_cases()
    if args.command == "run":
        return commands.cmd_run(args)
    if args.command == "optimize":
        return commands.cmd_optimize(args)
    if args.command == "payload-energy":
        from spaceflight.cli.payload_energy import cmd_payload_energy

        return cmd_payload_energy(args)
    if args.command in ("dispersion", "sweep"):
        from spaceflight.cli import campaign

        return campaign.cmd_dispersion(args) if args.command == "dispersion" else (
            campaign.cmd_sweep(args)
        )
    return commands.cmd_target(args)


@contextlib.contextmanager
def _interrupt_flag() -> Iterator[list[bool]]:
    """Record SIGINT (and still raise KeyboardInterrupt) while the command runs.

    A KeyboardInterrupt raised inside a CasADi callback comes back as another exception
    (``SystemError``, ``NotImplementedError``); the flag tells :func:`main` that it was
    an interrupt all the same.
    """
    flag = [False]
    if threading.current_thread() is not threading.main_thread():
        yield flag
        return

    def handler(signum: int, frame: Any) -> None:
        flag[0] = True
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGINT, handler)
    try:
        yield flag
    finally:
        signal.signal(signal.SIGINT, previous)


def _error(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)


def _show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: Any = None,
    line: str | None = None,
) -> None:
    """One ``warning: ...`` line, without the source file and line (``--debug`` has them)."""
    print(f"warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``spaceflight`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` when None.

    Returns
    -------
    int
        The exit status (see the module docstring).
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return EXIT_USAGE
    with _interrupt_flag() as interrupted, warnings.catch_warnings():
        if not args.debug:
            warnings.showwarning = _show_warning
        try:
            return _dispatch(args)
        except BaseException as problem:  # noqa: BLE001 - every error becomes a message
            if interrupted[0] or isinstance(problem, KeyboardInterrupt):
                _error(
                    "interrupted (an output folder being written keeps its previous "
                    "complete set)"
                )
                return EXIT_INTERRUPTED
            if isinstance(problem, SystemExit):
                raise
            if args.debug:
                raise
            return _report(problem)


def _report(problem: BaseException) -> int:
    """Print one line for ``problem`` and return its exit status."""
    from spaceflight.io.errors import CaseError, OptionError, OutputError

    if isinstance(problem, CaseError):
        print(str(problem), file=sys.stderr)
        return EXIT_USAGE
    if isinstance(problem, OptionError):
        _error(str(problem))
        return EXIT_USAGE
    if isinstance(problem, OutputError):
        _error(str(problem))
        return EXIT_USAGE if problem.usage else EXIT_FAILURE
    if isinstance(problem, ValueError):
        # bad input caught below the case-file layer
        _error(f"{problem} (spaceflight --debug ... shows the traceback)")
        return EXIT_USAGE
    if isinstance(problem, OSError):
        _error(f"{problem.strerror or problem}: {problem.filename or ''}".rstrip(": "))
        return EXIT_FAILURE
    _error(
        f"internal error {type(problem).__name__}: {problem}. This is a bug in spaceflight; "
        "rerun with spaceflight --debug ... for the traceback and please report it"
    )
    return EXIT_INTERNAL


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
