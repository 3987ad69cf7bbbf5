"""The task a campaign's executor runs: one block of samples of one case.

:func:`evaluate_block` is a module-level function (picklable for Dask). A block of a
single-phase point-mass case whose varied keys are all engine parameters or initial
state components runs as one compiled batch
(:class:`~spaceflight.analysis.dispersion.PointMassBatch`); any other block runs each
sample as its own case: the case re-validated with its case keys changed
(:func:`~spaceflight.analysis.case_keys.with_values`) and run by its kind's runner from
the registry. Both give one row per sample.

Warm start (a sweep's ``warm_start``): when the kind's runner takes a ``guess`` (an
``optimize`` case: :func:`~spaceflight.optimize.case_run.run_optimize_case`), the block's
samples are solved in order of their swept values (lexicographic, the first key first)
and each is started from the solution of the previous converged sample of the block
(its states, controls, durations and, when the transcription is the same, its
primal-dual point); the rows say which (``guess_sample``, -1: the case's own guess). A
warm-started sample that does not converge is solved again from the case's guess
(``warm_start_failed`` true in its row), so one bad neighbour does not spoil the rest of
the block. Blocks are independent: the first sample of each block starts from the case's guess.

Samples that change case keys run on CasADi's virtual machine (no C library per
sample). Each worker process keeps the compiled batches it built (at most
:data:`CACHE_SIZE`, by case and keys), so a model is compiled once per worker and not
once per task.
"""

from __future__ import annotations

import contextlib
import hashlib
import inspect
import math
import os
from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from pydantic import BaseModel

from spaceflight.analysis.case_keys import KeyTarget, with_values
from spaceflight.analysis.dispersion import PointMassBatch, point_mass_row
from spaceflight.runners.registry import find_kind, kind_of_model

__all__ = ["BlockTask", "evaluate_block", "solve_order", "summary_row", "takes_guess", "uses_batch"]

CACHE_SIZE = 4
#: Sections of a summary whose numbers become columns, and their column prefixes.
_SECTIONS = {"orbit": "orbit_", "parameters": "parameter_", "resimulation": "resimulation_"}
_BATCHES: OrderedDict[str, PointMassBatch] = OrderedDict()  # per-process model cache


@dataclass(frozen=True)
class BlockTask:
    """A block of samples to run.

    Attributes
    ----------
    case : pydantic.BaseModel
        The validated (nominal) case.
    targets : tuple of KeyTarget
        The varied keys.
    block : int
        Block number.
    samples : numpy.ndarray of int
        Sample numbers of the block's rows.
    values : numpy.ndarray, shape (m, len(targets))
        SI values of the varied keys, one row per sample.
    per_sample : bool
        Run each sample as its own case even where a batch could.
    threads : int or None
        Threads of the compiled batch (1 on a Dask worker).
    warm_start : bool
        Solve the samples in order of their values, each from its neighbour's solution
        (runners that take a ``guess``; module docstring).
    """

    case: BaseModel
    targets: tuple[KeyTarget, ...]
    block: int
    samples: np.ndarray
    values: np.ndarray
    per_sample: bool = False
    threads: int | None = None
    digest: str = field(default="", compare=False)
    warm_start: bool = False


def uses_batch(case: BaseModel, targets: tuple[KeyTarget, ...]) -> bool:
    """True when samples of ``case`` varying ``targets`` run as one compiled batch."""
    return (
        getattr(case, "kind", None) == "point-mass"
        and not getattr(case, "phases", None)
        and all(t.route in ("parameter", "state") for t in targets)
    )


def _batch_for(task: BlockTask) -> PointMassBatch:
    key = task.digest or hashlib.sha256(
        (task.case.model_dump_json() + repr(task.targets) + repr(task.threads)).encode()
    ).hexdigest()
    engine = _BATCHES.get(key)
    if engine is None:
        engine = PointMassBatch(task.case, task.targets, task.threads)  # type: ignore[arg-type]
        _BATCHES[key] = engine
        while len(_BATCHES) > CACHE_SIZE:
            _BATCHES.popitem(last=False)
    else:
        _BATCHES.move_to_end(key)
    return engine


def summary_row(summary: dict[str, Any], failure: str | None) -> dict[str, Any]:
    """The per-run columns of a run of any kind, from its ``summary.json`` dictionary.

    ``end_event`` and ``end_time_s``; each ``final`` value under its column name, each
    ``max`` and ``min`` as ``max_<column>``, ``min_<column>``; each constraint's peak
    (``max_<name>``) and ``<name>_satisfied``; the numbers of an optimum's ``orbit``,
    ``parameters`` and ``resimulation`` (``orbit_<name>``, ``parameter_<name>``,
    ``resimulation_<name>``); the study's own top-level numbers and flags (``stable``);
    and ``failure``.
    """
    events = summary.get("events") or []
    row: dict[str, Any] = {
        "end_event": events[-1]["name"] if events else ("failure" if failure else "end"),
        "end_time_s": events[-1]["time_s"] if events else summary.get("final", {}).get(
            "time_s", math.nan
        ),
    }
    for prefix, section in (("", "final"), ("max_", "max"), ("min_", "min")):
        for column, value in (summary.get(section) or {}).items():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                row[prefix + column] = float(value)
    for c in summary.get("constraints") or []:
        row[f"max_{c['name']}"] = c["max"]
        row[f"{c['name']}_satisfied"] = bool(c["satisfied"])
    for section, prefix in _SECTIONS.items():  # an optimum's orbit, parameters, mismatch
        for name, value in (summary.get(section) or {}).items():
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                row[prefix + name] = float(value)
    for key, value in summary.items():
        if isinstance(value, bool) and key not in row:
            row[key] = value
        elif isinstance(value, (int, float)) and key not in row:
            row[key] = float(value)
    row["failure"] = failure
    return row


@contextlib.contextmanager
def _virtual_machine(enabled: bool) -> Iterator[None]:
    """Run the models on CasADi's virtual machine while ``enabled``.

    A sample whose case keys changed has its constants baked into new Functions: the
    compiled-code cache (:mod:`spaceflight.simulate.codegen`, keyed by the Function)
    would build a C library per sample, seconds each, for a run of a fraction of a
    second. ``SPACEFLIGHT_NO_CODEGEN`` selects the virtual machine: the same
    Functions and numbers (to rounding), no compilation. A worker runs one task at a
    time, so the variable is this task's.
    """
    if not enabled or os.environ.get("SPACEFLIGHT_NO_CODEGEN"):
        yield
        return
    os.environ["SPACEFLIGHT_NO_CODEGEN"] = "1"
    try:
        yield
    finally:
        os.environ.pop("SPACEFLIGHT_NO_CODEGEN", None)


def _single_run(case: BaseModel) -> BaseModel:
    """The case as one simulation: an attitude sweep case (``mode`` other than
    ``"simulate"``) runs each sample as the simulation its study sweeps over."""
    if getattr(case, "kind", None) == "attitude" and getattr(case, "mode", "simulate") != (
        "simulate"
    ):
        return case.model_copy(update={"mode": "simulate", "sweep": None})
    return case


def _run_one(
    case: BaseModel, targets: tuple[KeyTarget, ...], values: np.ndarray, guess: Any = None
) -> tuple[dict, Any]:
    """One sample as its own case: its row, and its solution when its runner takes a
    ``guess`` (else None); ``guess`` is passed to such a runner."""
    kind = kind_of_model(case)
    by_route: dict[str, dict[str, float]] = {"case": {}, "parameter": {}, "state": {}}
    for target, value in zip(targets, values, strict=True):
        by_route[target.route][target.key] = float(value)
    sample_case = _single_run(with_values(case, by_route["case"]))
    if kind == "point-mass":
        from spaceflight.simulate.point_mass import run_point_mass_case

        result = run_point_mass_case(
            sample_case,  # type: ignore[arg-type]
            parameters=by_route["parameter"] or None,
            state=by_route["state"] or None,
        )
        return point_mass_row(result), None
    entry = find_kind(kind)
    runner = entry.runner()  # type: ignore[union-attr]
    accepted = inspect.signature(runner).parameters
    options: dict[str, Any] = {"show_progress": False} if "show_progress" in accepted else {}
    if "guess" in accepted:
        result = runner(sample_case, guess=guess, **options)
        solution = result.extras.get("solution") if result.extras else None
        return summary_row(result.summary, result.failure), solution
    result = runner(sample_case, **options)
    return summary_row(result.summary, result.failure), None


def takes_guess(case: BaseModel) -> bool:
    """True when the runner of ``case``'s kind takes a warm start (``guess``)."""
    entry = find_kind(kind_of_model(case))
    if entry is None or kind_of_model(case) == "point-mass":
        return False
    return "guess" in inspect.signature(entry.runner()).parameters


def solve_order(values: np.ndarray) -> np.ndarray:
    """Row indices of ``values`` (one row per sample) sorted by value, lexicographic
    with the first column as the primary key (a sweep's neighbours in turn)."""
    v = np.atleast_2d(values)
    return np.lexsort(v.T[::-1]) if v.size else np.arange(len(v))


def _attempt(task: BlockTask, values: np.ndarray, guess: Any) -> tuple[dict, Any]:
    """One sample's row and solution; a run that raises is a row with its message."""
    try:
        return _run_one(task.case, task.targets, values, guess)
    except Exception as error:  # noqa: BLE001 - recorded per sample, block goes on
        return {"end_event": "failure", "failure": f"{type(error).__name__}: {error}"}, None


def _converged(solution: Any) -> bool:
    """True for a solution that reports success (an optimum IPOPT converged to)."""
    return solution is not None and bool(getattr(solution, "success", False))


def _per_sample_rows(task: BlockTask) -> list[dict[str, Any]]:
    """The block's rows; warm-started in order of the values when the kind takes a
    guess, and a warm start that does not converge solved again from the case's guess
    (``warm_start_failed`` in the row; the failed attempt's ``warm_start_iterations`` and
    ``warm_start_failure``)."""
    values = np.atleast_2d(task.values)
    warm = task.warm_start and takes_guess(task.case)
    order = solve_order(values) if warm else np.arange(len(values))
    rows: list[dict[str, Any]] = [{} for _ in range(len(values))]
    guess, source = None, -1
    for k in order:
        row, solution = _attempt(task, values[k], guess)
        if warm:
            retry = guess is not None and not _converged(solution)
            if retry:
                failed = row
                row, solution = _attempt(task, values[k], None)
                row["warm_start_iterations"] = failed.get("iterations")
                row["warm_start_failure"] = failed.get("failure")
            row["guess_sample"] = -1 if retry else source
            row["warm_start_failed"] = retry
            if _converged(solution):
                guess, source = solution, int(task.samples[k])
        rows[k] = row
    return rows


def evaluate_block(task: BlockTask) -> pd.DataFrame:
    """Run one block; one row per sample, with ``sample`` and ``block`` columns first.

    A sample whose run raises is a row with its message under ``failure`` (the block
    still completes).
    """
    if not task.per_sample and uses_batch(task.case, task.targets):
        table, _ = _batch_for(task).evaluate(task.values)
    else:
        changes_model = any(t.route == "case" for t in task.targets)
        with _virtual_machine(changes_model):
            table = pd.DataFrame(_per_sample_rows(task))
    table.insert(0, "block", np.full(len(table), task.block, dtype=np.int64))
    table.insert(0, "sample", np.asarray(task.samples, dtype=np.int64))
    table["failure"] = table["failure"].astype(object).where(table["failure"].notna(), None)
    return table

