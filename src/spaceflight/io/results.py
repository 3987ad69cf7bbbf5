"""Result files: ``trajectory.csv`` and ``summary.json`` (the DESIGN.md output contract).

``write_result`` writes what a run computed, including a run that stopped on a physics
failure (its trajectory then ends at the failure and its summary carries ``"failure"``).

File formats
------------
``trajectory.csv``
    One row per output sample, one column per trajectory column (the unit is in the
    column name, ``altitude_m``), no index column, floats written with the shortest
    representation that reads back to the same IEEE-754 double (pandas' default), so a
    CSV read back with :func:`read_trajectory` equals the DataFrame bit for bit.
    Missing values (NaN) are empty fields.
``summary.json``
    ``result.summary`` indented by two spaces, strict JSON (RFC 8259): NumPy scalars and
    arrays become plain numbers and lists, and NaN or +/-infinity (which JSON cannot
    represent) become ``null``. Its ``"files"`` key lists the files of the same run
    (``["trajectory.csv", "plots/altitude.png", ...]``), relative to the folder.

Writing goes through :class:`~spaceflight.io.outdir.OutputFolder`: each file is
written under a staging name and renamed into place, ``summary.json`` last, under a
lock on the folder; an earlier run's files are cleared, and a failure part-way leaves
the folder as it was.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from spaceflight.io.errors import OutputError
from spaceflight.io.outdir import OutputFolder

if TYPE_CHECKING:
    from spaceflight.simulate.result import Result

TRAJECTORY_FILE = "trajectory.csv"
SUMMARY_FILE = "summary.json"

__all__ = [
    "SUMMARY_FILE",
    "TRAJECTORY_FILE",
    "json_safe",
    "read_summary",
    "read_trajectory",
    "stage_trajectory",
    "summary_text",
    "write_result",
]


def json_safe(value: Any) -> Any:
    """Return a copy of ``value`` that :func:`json.dumps` accepts with ``allow_nan=False``.

    Parameters
    ----------
    value : Any
        A summary value: nested dicts, lists, tuples, strings, booleans, None, Python or
        NumPy numbers, NumPy arrays, or :class:`pathlib.Path`.

    Returns
    -------
    Any
        The same structure with NumPy scalars and arrays turned into Python numbers and
        lists, tuples into lists, paths into strings, mapping keys into strings, and
        every NaN or infinite float into ``None``.

    Raises
    ------
    ValueError
        If ``value`` (or something nested in it) has a type JSON cannot represent.
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, Mapping):
        return {str(key): json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "tolist") and not isinstance(value, (int, float)):
        # NumPy scalar or array: tolist() gives Python numbers (or nested lists).
        return json_safe(value.tolist())
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else None
    raise ValueError(
        f"summary value {value!r} of type {type(value).__name__} cannot be written to JSON; "
        "allowed: dict, list, tuple, str, bool, None, int, float, NumPy numbers and arrays"
    )


def stage_trajectory(result: Result, folder: OutputFolder) -> list[str]:
    """Write ``trajectory.csv`` (and ``bodies/NAME.csv``) into ``folder``'s staging area.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        The run's result; ``result.extras["bodies"]``, when present, maps each spawned
        body's name to its trajectory DataFrame (written as ``bodies/NAME.csv``).
    folder : OutputFolder
        An entered output folder.

    Returns
    -------
    list of str
        The relative names written.

    Raises
    ------
    OutputError
        If writing fails (disk full, I/O error); nothing is moved into place.
    """
    frames = {TRAJECTORY_FILE: result.trajectory}
    bodies = dict(result.extras or {}).get("bodies") or {}
    for name, frame in dict(bodies).items():
        safe = re.sub(r"[^\w.-]+", "-", str(name)).strip(".-") or "body"
        frames[f"bodies/{safe}.csv"] = frame
    for name, frame in frames.items():
        try:
            frame.to_csv(folder.stage(name), index=False)
        except OSError as error:
            raise OutputError(
                str(folder.path), f"writing {name} failed: {error.strerror or error}", usage=False
            ) from None
    return list(frames)


def summary_text(result: Result, files: list[str]) -> str:
    """The ``summary.json`` text of ``result``, listing the run's other ``files``.

    Raises
    ------
    ValueError
        If the summary holds a value JSON cannot represent.
    """
    summary = dict(result.summary)
    if result.failure is not None and "failure" not in summary:
        summary["failure"] = result.failure
    summary["files"] = sorted(files)
    return json.dumps(json_safe(summary), indent=2, allow_nan=False) + "\n"


def write_result(result: Result, out_dir: Path | str) -> dict[str, Path]:
    """Write a run's ``trajectory.csv`` and ``summary.json`` into ``out_dir``.

    Parameters
    ----------
    result : spaceflight.simulate.result.Result
        The run's result. A failed run (``result.failure`` set) is written too: its
        trajectory holds the samples computed before the failure, and ``"failure"`` is
        added to the written summary when ``result.summary`` lacks it.
    out_dir : pathlib.Path or str
        Output directory; created (with its parents) when missing. The files of an
        earlier run there (figures included) are replaced.

    Returns
    -------
    dict of str to pathlib.Path
        ``{"trajectory": out_dir/trajectory.csv, "summary": out_dir/summary.json}``.

    Raises
    ------
    OutputError
        If ``out_dir`` is a file, not writable, busy with another run, or writing fails.
    ValueError
        If the summary holds a value JSON cannot represent.
    """
    with OutputFolder(out_dir) as folder:
        written = stage_trajectory(result, folder)
        text = summary_text(result, written)
        paths = folder.commit(text)
    return {"trajectory": paths[TRAJECTORY_FILE], "summary": paths[SUMMARY_FILE]}


def read_summary(path: Path | str) -> dict[str, Any]:
    """Read a ``summary.json`` written by :func:`write_result`.

    Parameters
    ----------
    path : pathlib.Path or str
        The JSON file, or the run's output directory holding ``summary.json``.

    Returns
    -------
    dict
        The summary; quantities that were NaN or infinite read back as ``None``.

    Raises
    ------
    ValueError
        If the file does not exist, is not valid JSON, or does not hold a JSON object.
    """
    file_path = Path(path)
    if file_path.is_dir():
        file_path = file_path / SUMMARY_FILE
    if not file_path.is_file():
        raise ValueError(f"path={str(path)!r}: no summary file at {str(file_path)!r}")
    try:
        data = json.loads(file_path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise ValueError(f"path={str(file_path)!r} is not valid JSON: {error}") from error
    if not isinstance(data, dict):
        raise ValueError(
            f"path={str(file_path)!r} holds a JSON {type(data).__name__}; a summary is an object"
        )
    return data


def read_trajectory(path: Path | str) -> pd.DataFrame:
    """Read a ``trajectory.csv`` written by :func:`write_result`.

    Parameters
    ----------
    path : pathlib.Path or str
        The CSV file, or the run's output directory holding ``trajectory.csv``.

    Returns
    -------
    pandas.DataFrame
        The trajectory with its unit-suffixed columns; floats equal the written ones
        exactly (round-trip float parsing).

    Raises
    ------
    ValueError
        If the file does not exist.
    """
    file_path = Path(path)
    if file_path.is_dir():
        file_path = file_path / TRAJECTORY_FILE
    if not file_path.is_file():
        raise ValueError(f"path={str(path)!r}: no trajectory file at {str(file_path)!r}")
    if int(pd.__version__.split(".")[0]) < 3:
        # pandas 2's default C parser may be off by one ulp; ask for the exact one.
        return pd.read_csv(file_path, float_precision="round_trip")
    return pd.read_csv(file_path)
