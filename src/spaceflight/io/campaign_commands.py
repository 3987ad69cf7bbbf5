"""The campaign commands behind :func:`spaceflight.dispersion` and
:func:`spaceflight.sweep`: define the campaign, choose the executor, run and report.

The api layer turns its case argument into a validated model and hands it here.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from spaceflight.io.campaign import DEFAULT_BLOCK, define_campaign, define_sweep
from spaceflight.io.campaign_report import CampaignResult, execute
from spaceflight.io.errors import OptionError
from spaceflight.simulate.executor import ExecutorError, make_executor

__all__ = ["dispersion_campaign", "sweep_campaign"]


def _campaign_out(out: str | Path | None, model: Any, suffix: str) -> Path:
    if out is not None:
        return Path(out)
    name = re.sub(r"[^\w.-]+", "-", str(getattr(model, "name", "case"))).strip("-") or "case"
    return Path("out") / (name + suffix)


def _executor(scheduler: str | None, workers: int | None, executor: str) -> Any:
    try:
        return make_executor(scheduler, workers, executor)
    except ExecutorError as problem:
        raise OptionError(f"--{problem.option}", problem.value, problem.problem) from None


def dispersion_campaign(
    model: BaseModel,
    source: str,
    vary: Mapping[str, Any],
    runs: int = 1000,
    sampler: str = "mc",
    seed: int = 0,
    out: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    executor: str = "auto",
    block_size: int | None = None,
    plots: bool = True,
    progress: Callable[[int, int], None] | None = None,
    nominal_first: bool = False,
    per_sample: bool = False,
    extra_runs: Callable[[Any], Any] | None = None,
    extra_plots: Callable[[Any, Path], Any] | None = None,
) -> CampaignResult:
    """Disperse any numeric keys of a validated case (see :func:`spaceflight.api.dispersion`).

    Parameters
    ----------
    model : pydantic.BaseModel
        The validated case, of any kind.
    source : str
        Where it came from (a case file's absolute path, or its name), recorded.
    vary : mapping
        Key path -> distribution (``{"vehicle.mass": "normal(sd=50 kg)"}``, see
        :mod:`spaceflight.io.vary`).
    runs, sampler, seed :
        Sample count, ``"mc"``/``"lhs"``/``"sobol"``, seed.
    out : path, optional
        Campaign folder (default ``out/NAME-dispersion``).
    scheduler, workers, executor :
        Where blocks run (:func:`spaceflight.simulate.executor.make_executor`).
    resume : bool
        Complete the campaign already in ``out``.
    block_size : int, optional
        Samples per task (default 250).
    plots : bool
        Draw the figures.
    progress : callable, optional
        ``progress(finished_samples, total)``.
    nominal_first : bool
        Sample 0 is the nominal case.
    per_sample : bool
        Run every sample as its own case (the batch's reference).
    extra_runs, extra_plots : callable, optional
        More ``runs.csv`` columns and figures
        (:func:`spaceflight.io.campaign_report.execute`).

    Returns
    -------
    CampaignResult

    Raises
    ------
    OptionError, OutputError
    """
    campaign = define_campaign(model, dict(vary), runs, sampler, seed,
                               block_size or DEFAULT_BLOCK, source, nominal_first)
    return execute(campaign, _campaign_out(out, model, "-dispersion"),
                   _executor(scheduler, workers, executor), resume, plots, progress,
                   per_sample, extra_runs, extra_plots)


def sweep_campaign(
    model: BaseModel,
    source: str,
    axes: Mapping[str, Any],
    out: str | Path | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    resume: bool = False,
    executor: str = "auto",
    block_size: int = 8,
    plots: bool = True,
    progress: Callable[[int, int], None] | None = None,
    warm_start: bool = True,
) -> CampaignResult:
    """Run a validated case over every combination of the values of one or more keys.

    Parameters
    ----------
    axes : mapping
        Key path -> values (``{"initial.spin_rate": "0,10,20 rpm"}``,
        ``"linspace(0, 1, 11)"``, or SI numbers).
    warm_start : bool
        An ``optimize`` case: solve each block's samples in order of their values, each
        started from its neighbour's solution (:func:`spaceflight.io.campaign.define_sweep`).
    Other parameters as :func:`dispersion_campaign` (folder default ``out/NAME-sweep``).

    Returns
    -------
    CampaignResult
    """
    campaign = define_sweep(model, dict(axes), block_size, source, warm_start)
    return execute(campaign, _campaign_out(out, model, "-sweep"),
                   _executor(scheduler, workers, executor), resume, plots, progress)
