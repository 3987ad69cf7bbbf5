"""The Python API: load a case, run it, write its outputs.

>>> import spaceflight
>>> case = spaceflight.load_case("hermes-aoa-bank")      # doctest: +SKIP
>>> result = spaceflight.run(case)                       # doctest: +SKIP
>>> result.summary["events"]                             # doctest: +SKIP

Each case kind has one runner, named explicitly in :data:`RUNNERS` and imported only
when a case of that kind is run, so ``import spaceflight`` stays cheap.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from spaceflight.io.casefile import LoadedCase, list_cases, read_case
from spaceflight.io.casefile import load_case as _load_case
from spaceflight.io.kinds import CASE_KINDS, import_target

if TYPE_CHECKING:
    from pydantic import BaseModel

    from spaceflight.simulate.result import Result

__all__ = [
    "RUNNERS",
    "Outputs",
    "list_cases",
    "load_case",
    "read_case",
    "run",
    "runner_for",
    "write_outputs",
]

#: case kind -> "module:function" that runs a case of that kind and returns a Result.
RUNNERS: dict[str, str] = {
    "point-mass": "spaceflight.simulate.point_mass:run_point_mass_case",
    "attitude": "spaceflight.analysis.attitude_sweeps:run_attitude_case",
    "cr3bp": "spaceflight.simulate.cr3bp:run_cr3bp_case",
    "cr3bp-halo": "spaceflight.analysis.halo:run_halo_case",
    "attitude-stability": "spaceflight.analysis.attitude_stability:run_attitude_stability_case",
}

#: A progress callback: ``callback(done, total)``; ``total`` may be None when unknown.
ProgressCallback = Callable[..., None]


def load_case(name_or_path: str | Path) -> BaseModel:
    """Read and validate a case: a shipped case name or a path to a TOML case file.

    Parameters
    ----------
    name_or_path : str or pathlib.Path
        Shipped case name (``spaceflight cases`` lists them) or ``.toml`` file path.

    Returns
    -------
    pydantic.BaseModel
        The validated case model, SI units inside.

    Raises
    ------
    spaceflight.io.errors.CaseError
        Naming the key, the value given and what is allowed, for every problem.
    """
    return _load_case(name_or_path)


def _kind_of(case: BaseModel) -> str:
    kind = getattr(case, "kind", None)
    if isinstance(kind, str):
        return kind
    for name, target in CASE_KINDS.items():
        if target.endswith(":" + type(case).__name__):
            return name
    raise ValueError(
        f"case of type {type(case).__name__} has no 'kind'; allowed kinds: {', '.join(RUNNERS)}"
    )


def runner_for(case: BaseModel) -> Callable[..., Result]:
    """The function that runs ``case`` (from :data:`RUNNERS`, by the case's ``kind``)."""
    kind = _kind_of(case)
    if kind not in RUNNERS:
        raise ValueError(f"case kind {kind!r} has no runner; allowed kinds: {', '.join(RUNNERS)}")
    return import_target(RUNNERS[kind])  # type: ignore[return-value]


def _accepts_progress(function: Callable[..., Any]) -> bool:
    try:
        return "progress" in inspect.signature(function).parameters
    except (TypeError, ValueError):
        return False


def run(case: BaseModel | LoadedCase, progress: bool | ProgressCallback = False) -> Result:
    """Run a validated case and return its immutable result.

    Parameters
    ----------
    case : pydantic.BaseModel or LoadedCase
        A case from :func:`load_case` (or :func:`read_case`).
    progress : bool or callable, optional
        ``True`` shows a progress bar on the terminal (rich) when the runner reports
        progress; a callable ``callback(done, total=None)`` receives the reports itself.
        Runners that do not report progress ignore it.

    Returns
    -------
    spaceflight.simulate.result.Result
        ``.trajectory`` (pandas DataFrame, unit-suffixed columns), ``.summary`` (the
        ``summary.json`` dictionary), ``.failure`` (None, or the time and cause of a
        physics failure).
    """
    model = case.model if isinstance(case, LoadedCase) else case
    runner = runner_for(model)
    if not progress or not _accepts_progress(runner):
        return runner(model)
    if callable(progress):
        return runner(model, progress=progress)
    from rich.console import Console
    from rich.progress import Progress

    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(f"running {getattr(model, 'name', '')}", total=None)

        def report(done: float, total: float | None = None) -> None:
            if total is not None:
                bar.update(task, total=total, completed=done)
            else:
                bar.update(task, description=f"running, t = {done:.1f} s")

        return runner(model, progress=report)


@dataclass(frozen=True)
class Outputs:
    """Files written for a result.

    Attributes
    ----------
    files : dict of str to pathlib.Path
        ``{"trajectory": .../trajectory.csv, "summary": .../summary.json}``.
    plots : tuple of pathlib.Path
        The PNG figures in ``.../plots``.
    """

    files: dict[str, Path]
    plots: tuple[Path, ...] = ()

    def all(self) -> list[Path]:
        """Every file written."""
        return [*self.files.values(), *self.plots]


def write_outputs(result: Result, out_dir: str | Path, plots: bool = True) -> Outputs:
    """Write ``trajectory.csv``, ``summary.json`` and (optionally) ``plots/*.png``.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        The run's result (a failed run is written too).
    out_dir : str or pathlib.Path
        Output folder, created when missing.
    plots : bool, optional
        Also draw the kind's figures into ``out_dir/plots``.

    Returns
    -------
    Outputs
        The paths written.
    """
    from spaceflight.io.results import write_result

    out_path = Path(out_dir)
    files = write_result(result, out_path)
    figures: tuple[Path, ...] = ()
    if plots:
        from spaceflight.plots import plot_result

        figures = tuple(plot_result(result, out_path))
    return Outputs(files=dict(files), plots=figures)
