"""Campaigns: dispersions and sweeps of one case, defined, recorded and run by block.

:func:`define_campaign` turns a case and its uncertain keys (text with units, see
:mod:`spaceflight.io.vary`) into a :class:`Campaign`: resolved key paths, checked
physical limits, and the sample table. :func:`run_campaign` writes the campaign file
and the sample table first, then runs the blocks not yet finished on an executor
(:mod:`spaceflight.simulate.executor`) and writes each block's rows as it finishes
(:class:`~spaceflight.io.campaign_store.CampaignStore`). The campaign file records the
case (name, source and the validated case), the sampler, the seed, the distributions,
the sample count, the block size and the package version; ``--resume`` accepts a folder
only when its campaign file describes the same campaign.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from pydantic import BaseModel

from spaceflight.analysis.case_keys import KeyPathError, KeyTarget, check_reach, resolve_keys
from spaceflight.analysis.distributions import DistributionError
from spaceflight.analysis.sampling import SAMPLERS, Uncertain, grid_table, sample_table
from spaceflight.io.campaign_store import CampaignStore
from spaceflight.io.errors import OptionError
from spaceflight.io.key_units import si_unit_of_key
from spaceflight.io.vary import parse_distribution, parse_sweep_values
from spaceflight.runners.campaign_tasks import BlockTask, evaluate_block, uses_batch
from spaceflight.simulate.executor import DaskExecutor, ExecutorError, InProcessExecutor

__all__ = ["Campaign", "CampaignRun", "define_campaign", "define_sweep", "run_campaign"]

DEFAULT_BLOCK = 250


@dataclass(frozen=True)
class Campaign:
    """A dispersion or a sweep of one case, ready to run.

    Attributes
    ----------
    case : pydantic.BaseModel
        The validated nominal case.
    targets : tuple of KeyTarget
        The varied keys and how each acts on the case.
    samples : pandas.DataFrame
        The sample table (index ``sample``, one column per key, SI).
    record : dict
        The campaign file's contents.
    block_size : int
        Samples per task.
    warm_start : bool
        Solve each block's samples in order of their values, each from its neighbour's
        solution (kinds whose runner takes a ``guess``:
        :mod:`spaceflight.runners.campaign_tasks`).
    """

    case: BaseModel
    targets: tuple[KeyTarget, ...]
    samples: pd.DataFrame
    record: dict[str, Any]
    block_size: int = DEFAULT_BLOCK
    warm_start: bool = False

    @property
    def identity(self) -> str:
        """Digest of what makes two campaigns the same (not the package version)."""
        return str(self.record["identity"])

    @property
    def batched(self) -> bool:
        """True when blocks run as compiled batches (else one case per sample)."""
        return uses_batch(self.case, self.targets)


def _version() -> str:
    """The installed package version (``importlib.metadata``), else ``"unknown"``."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("spaceflight")
    except PackageNotFoundError:
        return "unknown"


def _unit(case: BaseModel, target: KeyTarget) -> str:
    if target.unit is not None:
        return target.unit
    return si_unit_of_key(type(case), target.key) or "1"


def _targets(case: BaseModel, keys: Sequence[str], option: str) -> list[KeyTarget]:
    try:
        return resolve_keys(case, list(keys))
    except KeyPathError as problem:
        raise OptionError(f"{option} {problem.key}", problem.value, problem.expected) from None


def _check_block(block_size: int) -> int:
    if isinstance(block_size, bool) or not isinstance(block_size, int) or block_size < 1:
        raise OptionError("block_size", block_size, "expected a whole number >= 1")
    return block_size


def _record(
    case: BaseModel, source: str, study: str, settings: dict[str, Any], block_size: int,
    quantities: dict[str, Any], n: int,
) -> dict[str, Any]:
    dumped = case.model_dump(mode="json")
    identity = hashlib.sha256(
        json.dumps([dumped, study, settings, quantities, n, block_size], sort_keys=True,
                   default=str).encode()
    ).hexdigest()[:16]
    return {
        "campaign": {
            "study": study, "case": getattr(case, "name", ""), "source": source,
            "samples": n, "block_size": block_size, "spaceflight_version": _version(),
            "identity": identity, "keys": list(quantities), **settings,
        },
        "vary": quantities,
        "case": {"validated_json": json.dumps(dumped, sort_keys=True)},
        "identity": identity,
    }


def define_campaign(
    case: BaseModel,
    vary: Mapping[str, str | Mapping[str, Any]],
    runs: int,
    sampler: str = "mc",
    seed: int = 0,
    block_size: int = DEFAULT_BLOCK,
    source: str = "",
    nominal_first: bool = False,
) -> Campaign:
    """A dispersion campaign of ``case``.

    Parameters
    ----------
    case : pydantic.BaseModel
        The validated case.
    vary : mapping
        Key path -> distribution text (``"normal(sd=1 deg)"``) or table.
    runs : int
        Number of samples, >= 1.
    sampler : str
        ``"mc"``, ``"lhs"`` or ``"sobol"``.
    seed : int
        Seed, >= 0.
    block_size : int
        Samples per task.
    source : str
        Where the case came from (its name or file), recorded.
    nominal_first : bool
        Sample 0 is the nominal case (every key at its case value).

    Raises
    ------
    OptionError
        Unknown key, bad distribution, a distribution reaching past a physical limit,
        bad runs, sampler or seed.
    """
    if isinstance(runs, bool) or not isinstance(runs, int) or runs < 1:
        raise OptionError("runs", runs, "expected a whole number >= 1")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise OptionError("seed", seed, "expected a whole number >= 0")
    if sampler not in SAMPLERS:
        raise OptionError("sampler", sampler, f"expected one of {', '.join(SAMPLERS)}")
    if not vary:
        raise OptionError("vary", {}, "give at least one KEY=DISTRIBUTION")
    _check_block(block_size)
    targets = _targets(case, list(vary), "--vary")
    quantities = []
    for target in targets:
        unit = _unit(case, target)
        dist = parse_distribution(target.key, vary[target.key], unit, target.nominal)
        try:
            low, high = dist.reach()
            check_reach(case, target, low, high)
        except (KeyPathError, DistributionError) as problem:
            raise OptionError(f"--vary {target.key}", vary[target.key],
                              getattr(problem, "expected", str(problem))) from None
        quantities.append(Uncertain(target.key, dist, unit))
    samples = sample_table(quantities, runs, sampler, seed)
    if nominal_first:
        for t in targets:
            samples.loc[0, t.key] = t.nominal
    described = {q.key: {**q.distribution.describe(), "unit": q.unit} for q in quantities}
    settings = {"sampler": sampler, "seed": seed, "nominal_first": nominal_first}
    record = _record(case, source, "dispersion", settings, block_size, described, runs)
    return Campaign(case, tuple(targets), samples, record, block_size)


def define_sweep(
    case: BaseModel,
    axes: Mapping[str, str | Sequence[float]],
    block_size: int = 8,
    source: str = "",
    warm_start: bool = True,
) -> Campaign:
    """A full-factorial sweep of ``case``: every combination of the keys' values.

    Parameters
    ----------
    axes : mapping
        Key path -> values: text (``"0,5,10 rpm"``, ``"linspace(0, 1, 11)"``) or SI numbers.
    warm_start : bool
        Start each sample from its neighbour's solution, in order of the values, within
        each block (an ``optimize`` case; other kinds ignore it). Recorded.

    Raises
    ------
    OptionError
    """
    if not axes:
        raise OptionError("sweep", {}, "give at least one KEY=VALUES")
    _check_block(block_size)
    targets = _targets(case, list(axes), "sweep")
    values: dict[str, list[float]] = {}
    for target in targets:
        spec = axes[target.key]
        unit = _unit(case, target)
        si = parse_sweep_values(target.key, spec, unit) if isinstance(spec, str) else [
            float(v) for v in spec
        ]
        for v in si:
            if not math.isfinite(v):
                raise OptionError(f"sweep {target.key}", v, "expected finite values")
        try:
            check_reach(case, target, min(si), max(si))
        except KeyPathError as problem:
            raise OptionError(f"sweep {target.key}", spec, problem.expected) from None
        values[target.key] = si
    samples = grid_table(values)
    described = {k: {"values": v, "unit": _unit(case, t)}
                 for (k, v), t in zip(values.items(), targets, strict=True)}
    settings = {"warm_start": True} if warm_start else {}  # the old identity without it
    record = _record(case, source, "sweep", settings, block_size, described, len(samples))
    return Campaign(case, tuple(targets), samples, record, block_size, warm_start)


@dataclass(frozen=True)
class CampaignRun:
    """What :func:`run_campaign` did.

    Attributes
    ----------
    samples, results : pandas.DataFrame
        The sample table and every sample's row (ordered by ``sample``).
    blocks_run, blocks_resumed : int
        Blocks run now, and blocks found finished in the folder.
    wall_time_s : float
        Wall time of the blocks run now, [s].
    executor : str
        ``"in-process"`` or ``"dask"`` and its workers.
    """

    samples: pd.DataFrame
    results: pd.DataFrame
    blocks_run: int
    blocks_resumed: int
    wall_time_s: float
    executor: str


def _check_resume(store: CampaignStore, campaign: Campaign, resume: bool) -> None:
    if store.exists():
        found = store.read_campaign()
        if not resume:
            raise OptionError(
                "--out", str(store.path),
                "holds a campaign already: continue it with --resume, or choose another --out",
            )
        if found.get("identity") != campaign.identity:
            c = found.get("campaign", {})
            raise OptionError(
                "--resume", str(store.path),
                f"holds another campaign (case {c.get('case')!r}, {c.get('samples')} samples, "
                f"seed {c.get('seed')}, identity {found.get('identity')}); this one is "
                f"{campaign.identity}: give the same case, keys, sampler, seed and runs, or "
                "another --out",
            )
    elif resume and store.results_dir.exists():
        raise OptionError("--resume", str(store.path), "has results but no campaign.toml")


def run_campaign(
    campaign: Campaign,
    out_dir: str | Path,
    executor: InProcessExecutor | DaskExecutor,
    resume: bool = False,
    progress: Callable[[int, int], None] | None = None,
    per_sample: bool = False,
) -> CampaignRun:
    """Run the blocks of ``campaign`` not yet in ``out_dir``, writing each as it ends.

    Parameters
    ----------
    campaign : Campaign
    out_dir : str or pathlib.Path
        The campaign folder (created if needed).
    executor : InProcessExecutor or DaskExecutor
        Not yet entered: it is entered (a cluster started) only when blocks remain.
    resume : bool
        Continue the campaign already in ``out_dir``; without it a folder holding a
        campaign is refused.
    progress : callable, optional
        ``progress(finished_samples, total_samples)`` after each block.
    per_sample : bool
        Run every sample as its own case (the reference for the batch).

    Raises
    ------
    OptionError
        ``out_dir`` holds another campaign, or a campaign without ``resume``.
    """
    store = CampaignStore(out_dir)
    _check_resume(store, campaign, resume)
    new = not store.exists()
    samples = campaign.samples if new else store.read_samples()
    n, b = len(samples), campaign.block_size
    done = set() if new else store.done_blocks()
    values = samples[[t.key for t in campaign.targets]].to_numpy(dtype=float)
    blocks = [k for k in range((n + b - 1) // b) if k not in done]
    if len(blocks) < 2 and getattr(executor, "auto", False):
        executor = InProcessExecutor()  # one block: not worth starting a cluster
    threads = 1 if isinstance(executor, DaskExecutor) else None
    tasks = [
        BlockTask(campaign.case, campaign.targets, k, np.arange(k * b, min(n, (k + 1) * b)),
                  values[k * b: min(n, (k + 1) * b)], per_sample, threads, campaign.identity,
                  campaign.warm_start)
        for k in blocks
    ]
    finished = n - sum(len(t.samples) for t in tasks)
    start = time.perf_counter()
    name = "none (resumed complete)"
    entered: Any = None
    if tasks:  # start the executor before writing: a scheduler that fails leaves nothing
        try:
            entered = executor.__enter__()
        except ExecutorError as problem:
            raise OptionError(f"--{problem.option}", problem.value, problem.problem) from None
    try:
        if new:  # the campaign file and the sample table first
            store.write_campaign(campaign.record)
            store.write_samples(campaign.samples)
        if progress:
            progress(finished, n)
        if entered is not None:
            plural = "s" if entered.workers > 1 else ""
            name = f"{entered.name} ({entered.workers} worker{plural})"
            for k, rows in entered.map_unordered(evaluate_block, tasks):
                store.write_block(tasks[k].block, rows)
                finished += len(rows)
                if progress:
                    progress(finished, n)
    finally:
        if entered is not None:
            executor.__exit__(None, None, None)
    wall = time.perf_counter() - start
    results = store.read_results()
    return CampaignRun(samples, results, len(tasks), len(done), wall, name)


def read_campaign_file(path: str | Path) -> dict[str, Any]:
    """Read a campaign file: what to disperse, how, and with which case.

    The file is the one a campaign records (``DIR/campaign.toml``), or one written by
    hand::

        [campaign]
        case = "hermes-aoa-bank"       # a shipped case or a case file (relative to this file)
        samples = 1000
        sampler = "lhs"                # mc, lhs, sobol
        seed = 1
        block_size = 250               # optional

        [vary]
        "guidance.bank.start_value" = "normal(sd=1 deg)"
        density_scale = { distribution = "truncnormal", mean = 1.0, sd = 0.05,
                          lower = 0.8, upper = 1.2 }

    In a table, bare numbers are in the table's ``unit`` (the SI unit when recorded).

    Returns
    -------
    dict
        ``case`` (str), ``vary`` (key -> text or table), ``runs``, ``sampler``, ``seed``,
        ``block_size``, ``nominal_first``.

    Raises
    ------
    OptionError
    """
    import tomllib

    p = Path(path)
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise OptionError("campaign file", str(path), f"cannot be read: {error}") from None
    return campaign_settings(data.get("campaign"), data.get("vary"), p.parent,
                             f"campaign file {str(path)!r}")


def campaign_settings(
    head: Any, vary: Any, base: Path, where: str, case: str | None = None
) -> dict[str, Any]:
    """The settings of a campaign table and its ``vary`` table (see
    :func:`read_campaign_file`; a case file's ``[dispersion]`` table holds the same keys,
    its ``case`` being the case file itself).

    Raises
    ------
    OptionError
    """
    if not isinstance(head, dict) or (case is None and "case" not in head):
        raise OptionError(where, "", "needs a [campaign] table with case = ...")
    if not isinstance(vary, dict) or not vary:
        raise OptionError(where, "", "needs a vary table: KEY = DISTRIBUTION")
    out_vary: dict[str, Any] = {}
    order = [k for k in head.get("keys", []) if k in vary]  # the sampling order, recorded
    for key in order + [k for k in vary if k not in order]:
        spec = vary[key]
        if isinstance(spec, dict):
            unit = spec.get("unit", "")
            spec = {k: (f"{v} {unit}" if isinstance(v, (int, float)) and unit not in ("", "1")
                        and k not in ("sigma", "weights") else v)
                    for k, v in spec.items() if k != "unit"}
            if "values" in spec and unit not in ("", "1"):
                spec["values"] = [f"{v} {unit}" for v in spec["values"]]
        out_vary[key] = spec
    if case is None:
        case = str(head["case"])  # a shipped name or a case file (relative to this file)
        for candidate in (str(head.get("source") or ""), case):
            if candidate.endswith(".toml"):
                path = Path(candidate) if Path(candidate).is_absolute() else base / candidate
                if path.is_file():
                    case = str(path)
                    break
    return {
        "case": case, "vary": out_vary, "runs": head.get("samples", head.get("runs", 1000)),
        "sampler": head.get("sampler", "mc"), "seed": head.get("seed", 0),
        "block_size": head.get("block_size", DEFAULT_BLOCK),
        "nominal_first": bool(head.get("nominal_first", False)),
    }


def is_campaign_file(path: str | Path) -> bool:
    """True for a ``.toml`` file whose top level has a ``[campaign]`` table."""
    p = Path(path)
    if p.suffix != ".toml" or not p.is_file():
        return False
    try:
        import tomllib

        return isinstance(tomllib.loads(p.read_text(encoding="utf-8")).get("campaign"), dict)
    except (OSError, UnicodeDecodeError, ValueError):
        return False
