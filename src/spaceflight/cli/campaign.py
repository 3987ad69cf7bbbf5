"""``spaceflight dispersion`` and ``spaceflight sweep``: thin shells over
:func:`spaceflight.api.dispersion` and :func:`spaceflight.api.sweep`."""

from __future__ import annotations

import argparse
import contextlib
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from spaceflight.cli.commands import _console, _out_dir, error
from spaceflight.cli.status import EXIT_FAILURE, EXIT_OK

__all__ = ["add_campaign_options", "cmd_dispersion", "cmd_sweep"]


def add_campaign_options(sub: argparse.ArgumentParser) -> None:
    """Options shared by ``dispersion`` and ``sweep``: where blocks run, resume."""
    sub.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="address of a running Dask scheduler (default: a local cluster)")
    sub.add_argument("--workers", type=int, default=None, metavar="N",
                     help="local Dask workers (default: the number of cores)")
    sub.add_argument("--executor", choices=("auto", "dask", "in-process"), default="auto",
                     help="where blocks run (auto: Dask when installed)")
    sub.add_argument("--block-size", type=int, default=None, metavar="N",
                     help="samples per task")
    sub.add_argument("--resume", action="store_true",
                     help="complete the campaign already in --out")


@contextlib.contextmanager
def _progress(total_hint: str) -> Iterator[Callable[[int, int], None] | None]:
    if not sys.stderr.isatty():
        yield None
        return
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TaskProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TaskProgressColumn(), TextColumn("{task.fields[rate]}"), TimeElapsedColumn(),
               TextColumn("elapsed,"), TimeRemainingColumn(), TextColumn("left"))
    with Progress(*columns, console=_console(stderr=True), transient=True) as bar:
        task = bar.add_task(total_hint, total=None, rate="")

        def update(done: int, total: int) -> None:
            speed = bar.tasks[0].speed
            rate = f"{speed:.0f} runs/s" if speed else ""
            bar.update(task, completed=done, total=total, rate=rate)

        yield update


@contextlib.contextmanager
def _kept_on_interrupt(out_dir: Any) -> Iterator[None]:
    """On Ctrl-C, say what is kept and how to go on, then let the interrupt through."""
    try:
        yield
    except KeyboardInterrupt:
        from spaceflight.io.campaign_store import CampaignStore

        kept = len(CampaignStore(out_dir).done_blocks())
        error(f"interrupted: {kept} finished blocks are kept in {out_dir}; the same command "
              "with --resume completes the campaign")
        raise


def _legacy_vary(args: argparse.Namespace) -> dict[str, str]:
    spread = {"state.flight_path_angle": (args.fpa_deg, " deg"), "density_scale":
              (args.density, ""), "lift_scale": (args.lift, ""), "drag_scale": (args.drag, "")}
    return {k: f"uniform(half_width={v}{u})" for k, (v, u) in spread.items() if v > 0}


def _legacy_columns(args: argparse.Namespace) -> Callable[[Any], Any]:
    def columns(runs: Any) -> Any:
        import numpy as np
        import pandas as pd

        fpa = runs.get("state.flight_path_angle")
        out = {"dfpa_deg": np.zeros(len(runs)) if fpa is None else
               np.degrees(fpa - fpa.iloc[0])}
        for key, name in (("density_scale", "density_factor"), ("lift_scale", "lift_factor"),
                          ("drag_scale", "drag_factor")):
            out[name] = runs[key].to_numpy() if key in runs else np.ones(len(runs))
        return pd.DataFrame(out)

    return columns


def _print(console: Any, result: Any, title: str) -> None:
    from spaceflight.cli.report import print_mapping

    stats = result.statistics
    rows = [(f"{col} mean / std / p1 / p99",
             f"{stats.loc[col, 'mean']:.6g} / {stats.loc[col, 'std']:.3g} / "
             f"{stats.loc[col, 'p1']:.6g} / {stats.loc[col, 'p99']:.6g}")
            for col in list(stats.index)[:8] if col in stats.index]
    for v in result.violations:
        rows.append((f"P({v['output']} > {v['limit']:g})",
                     f"{v['probability']:.4f} (95 %: {v['lower']:.4f} - {v['upper']:.4f})"))
    rows.append(("executor", f"{result.run.executor}, {result.run.wall_time_s:.1f} s, "
                 f"{result.run.blocks_run} blocks run, {result.run.blocks_resumed} resumed"))
    print_mapping(console, title, rows)


def _finish(console: Any, result: Any) -> int:
    console.print(f"wrote {', '.join(str(p) for p in result.files.values())}", soft_wrap=True)
    if result.failed:
        error(f"{result.failed} of {len(result.runs)} runs failed (see runs.csv)")
        return EXIT_FAILURE
    return EXIT_OK


def cmd_dispersion(args: argparse.Namespace) -> int:
    """``spaceflight dispersion CASE|CAMPAIGN.toml``: a dispersion campaign."""
    from spaceflight.api import dispersion, read_case
    from spaceflight.io.campaign import campaign_settings, is_campaign_file, read_campaign_file
    from spaceflight.io.vary import split_assignment

    settings: dict[str, Any] = {"runs": 1000, "sampler": "mc", "seed": 0}
    vary: dict[str, Any] = {}
    case_ref = args.case
    if is_campaign_file(args.case):
        found = read_campaign_file(args.case)
        case_ref, vary = found.pop("case"), found.pop("vary")
        settings.update(found)
    loaded = read_case(case_ref)
    declared = loaded.raw.get("dispersion") if isinstance(loaded.raw, dict) else None
    if declared is not None and not vary and not args.vary:  # the case file's [dispersion]
        base = loaded.path.parent if loaded.path else Path(".")
        found = campaign_settings(declared, declared.get("vary") if isinstance(
            declared, dict) else None, base, f"{loaded.source} [dispersion]", case=case_ref)
        vary = found.pop("vary")
        settings.update({k: v for k, v in found.items() if k != "case"})
    for name in ("runs", "sampler", "seed", "block_size"):  # the command line wins
        if getattr(args, name, None) is not None:
            settings[name] = getattr(args, name)
    for text in args.vary or []:
        key, value = split_assignment(text, "--vary")
        vary[key] = value
    legacy = not vary
    if legacy:  # the four factors of a point-mass case (--fpa-deg, --density, ...)
        from spaceflight.api import require_command

        require_command(loaded, "dispersion")
        vary = _legacy_vary(args)
        settings["nominal_first"] = True
    extra_plots = None
    if legacy:
        from spaceflight.plots.dispersion import plot_dispersion

        def extra_plots(runs: Any, staging: Any) -> Any:
            return plot_dispersion(runs, loaded.model.name, staging,
                                   constraints=loaded.model.constraints)

    out_dir = _out_dir(args, loaded.model, "-dispersion")
    console = _console()
    with _progress("runs") as progress, _kept_on_interrupt(out_dir):
        result = dispersion(
            loaded, vary, settings["runs"], sampler=settings["sampler"],
            seed=settings["seed"], out=out_dir, scheduler=args.scheduler,
            workers=args.workers, resume=args.resume, executor=args.executor,
            block_size=settings.get("block_size"), plots=not args.no_plots, progress=progress,
            nominal_first=settings.get("nominal_first", False),
            extra_runs=_legacy_columns(args) if legacy else None, extra_plots=extra_plots,
        )
    _print(console, result, f"{len(result.runs)} runs of {loaded.model.name}")
    return _finish(console, result)


def cmd_sweep(args: argparse.Namespace) -> int:
    """``spaceflight sweep CASE KEY=VALUES ...``: every combination of the values."""
    from spaceflight.api import read_case, sweep
    from spaceflight.io.vary import split_assignment

    axes = dict(split_assignment(a, "sweep") for a in args.assignments)
    loaded = read_case(args.case)
    out_dir = _out_dir(args, loaded.model, "-sweep")
    console = _console()
    with _progress("runs") as progress, _kept_on_interrupt(out_dir):
        result = sweep(loaded, axes, out=out_dir, scheduler=args.scheduler,
                       workers=args.workers, resume=args.resume, executor=args.executor,
                       block_size=args.block_size or 8, plots=not args.no_plots,
                       progress=progress, warm_start=not args.no_warm_start)
    _print(console, result, f"sweep of {loaded.model.name}: {len(result.runs)} runs")
    return _finish(console, result)

