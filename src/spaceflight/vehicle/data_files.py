"""Vehicle data files: tables in long-format CSV with unit-suffixed headers, read to SI.

A grid table is a CSV file with one header line and one row per grid point, for example
``data/winged_reentry/hermes_aero.csv``::

    mach,angle_of_attack_deg,CL,CD
    0.3,0.0,0.0,0.035
    0.3,2.5,0.1177,0.0401
    ...

Every quantity is named once, in its header, by a bare name (dimensionless: ``mach``,
``CL``) or by the name with a unit suffix from :data:`UNIT_SUFFIXES` (``altitude_km``,
``thrust_vacuum_kN``, ``mass_flow_kg_s``). The reader converts to SI (radians, seconds,
metres, pascals, newtons, kilograms) with that fixed table: the numeric core never
imports a units library (DESIGN.md, "a unit-free numeric core").

File format
-----------
* UTF-8 text (a leading byte-order mark is accepted), comma-separated, one header line.
* Blank lines and lines whose first field starts with ``#`` (comments, e.g. provenance)
  are skipped.
* Columns that are not requested are ignored; their order does not matter.
* Rows list the grid points in any order; together they must cover the full
  rectangular grid of the requested axes exactly once.

Every failure raises :class:`DataFileError`, which names the file, the column (and the
line where one is at fault) and what is allowed.
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Sequence
from os import PathLike, fspath
from pathlib import Path

import numpy as np

__all__ = ["DataFileError", "UNIT_SUFFIXES", "read_grid_csv"]


def _identity(values: np.ndarray) -> np.ndarray:
    return values


def _scale(factor: float) -> Callable[[np.ndarray], np.ndarray]:
    def convert(values: np.ndarray) -> np.ndarray:
        return values * factor

    return convert


#: Unit suffix of a header -> conversion of its values to SI. Degrees use ``numpy.deg2rad``.
UNIT_SUFFIXES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "_deg": np.deg2rad,
    "_rad": _identity,
    "_s": _identity,
    "_m": _identity,
    "_km": _scale(1.0e3),
    "_Pa": _identity,
    "_kPa": _scale(1.0e3),
    "_N": _identity,
    "_kN": _scale(1.0e3),
    "_kg": _identity,
    "_kg_s": _identity,
}


class DataFileError(ValueError):
    """A vehicle data file that cannot be used.

    Parameters
    ----------
    path : str or path
        The file.
    message : str
        What is wrong and what is allowed.
    column : str, optional
        The requested quantity (axis or coefficient name) at fault; for a grid that is
        not rectangular or has a duplicate point, the axis names joined by ``", "``.
    line : int, optional
        The 1-based line of the file at fault (the header is line 1).

    Attributes
    ----------
    path : str
    message : str
        The message without the location prefix.
    column : str or None
    line : int or None
    """

    def __init__(
        self,
        path: str | PathLike[str],
        message: str,
        column: str | None = None,
        line: int | None = None,
    ) -> None:
        self.path = fspath(path)
        self.column = column
        self.line = line
        where = self.path
        if line is not None:
            where += f", line {line}"
        if column is not None:
            where += f", column {column!r}"
        self.message = message
        super().__init__(f"{where}: {message}")

    def __reduce__(self) -> tuple:
        return (type(self), (self.path, self.message, self.column, self.line))


def _allowed_headers(name: str) -> str:
    return f"{name!r} or {name!r} + one of {list(UNIT_SUFFIXES)}"


def _match_header(path: str, name: str, headers: list[str]) -> tuple[int, str]:
    """Index of the header holding ``name`` and the unit suffix it carries ('' if bare)."""
    found = [
        (k, h[len(name):])
        for k, h in enumerate(headers)
        if h == name or (h.startswith(name) and h[len(name):] in UNIT_SUFFIXES)
    ]
    if not found:
        raise DataFileError(
            path,
            f"not found; expected a header {_allowed_headers(name)}, headers found {headers}",
            column=name,
        )
    if len(found) > 1:
        raise DataFileError(
            path,
            f"given by several headers {[headers[k] for k, _ in found]}; give it once",
            column=name,
        )
    return found[0]


def _read_text(path: str) -> str:
    file = Path(path)
    if not file.exists():
        raise DataFileError(path, "file not found")
    if not file.is_file():
        raise DataFileError(path, "is not a regular file (a directory?); expected a CSV file")
    try:
        return file.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise DataFileError(
            path, f"not UTF-8 text ({exc.reason} at byte {exc.start}); expected a CSV file"
        ) from exc
    except OSError as exc:
        raise DataFileError(path, f"cannot be read: {exc.strerror}") from exc


def _rows(path: str, text: str) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Header fields and the data rows with their 1-based line numbers."""
    reader = csv.reader(text.splitlines())
    header: list[str] | None = None
    rows: list[tuple[int, list[str]]] = []
    for fields in reader:
        if not fields or all(not f.strip() for f in fields) or fields[0].lstrip().startswith("#"):
            continue
        stripped = [f.strip() for f in fields]
        if header is None:
            header = stripped
            header_line = reader.line_num
            continue
        if len(stripped) != len(header):
            raise DataFileError(
                path,
                f"{len(stripped)} fields, the header (line {header_line}) has {len(header)}",
                line=reader.line_num,
            )
        rows.append((reader.line_num, stripped))
    if header is None:
        raise DataFileError(path, "empty file; expected a header line and data rows")
    if not rows:
        raise DataFileError(path, "no data rows after the header")
    return header, rows


def _column_values(
    path: str, name: str, index: int, rows: list[tuple[int, list[str]]]
) -> np.ndarray:
    values = np.empty(len(rows))
    for r, (line, fields) in enumerate(rows):
        text = fields[index]
        try:
            value = float(text)
        except ValueError:
            raise DataFileError(
                path, f"value {text!r} is not a number", column=name, line=line
            ) from None
        if not np.isfinite(value):
            raise DataFileError(
                path, f"value {text!r} is not finite (NaN or inf not allowed)",
                column=name, line=line,
            )
        values[r] = value
    return values


def read_grid_csv(
    path: str | PathLike[str],
    axes: Sequence[str],
    columns: Sequence[str],
) -> tuple[tuple[np.ndarray, ...], dict[str, np.ndarray]]:
    """Read a long-format CSV table on a rectangular grid, in SI units.

    Parameters
    ----------
    path : str or path
        The CSV file (format in the module docstring).
    axes : sequence of str
        Names of the grid axes, e.g. ``("mach", "angle_of_attack")``; each is matched to
        a header that is the bare name or the name plus a unit suffix
        (``angle_of_attack_deg``).
    columns : sequence of str
        Names of the tabulated quantities, e.g. ``("CL", "CD")``, matched the same way.

    Returns
    -------
    grids : tuple of numpy.ndarray
        One strictly increasing 1-D grid per axis, in SI units (angles in rad).
    values : dict of str to numpy.ndarray
        Each requested column, SI units, shape ``tuple(len(g) for g in grids)``; index
        ``[i, j, ...]`` is the value at ``(grids[0][i], grids[1][j], ...)``.

    Raises
    ------
    DataFileError
        The file is missing, a directory or not UTF-8 text; a requested axis or column
        has no header (the headers found are listed); a row has the wrong number of
        fields; a value is not a number or not finite (with its line); the axis values do
        not form a full rectangular grid, or a grid point appears twice; an axis has
        fewer than 2 nodes.
    ValueError
        On a bad request (no axis, or a name asked for twice).

    Notes
    -----
    The grids are the sorted distinct values of the axis columns as written in the
    file, converted to SI afterwards, so a table read here is bit-identical to one
    assembled by hand from the same numbers with ``numpy.deg2rad`` for degrees.
    """
    axes = [str(a) for a in axes]
    columns = [str(c) for c in columns]
    names = axes + columns
    if not axes:
        raise ValueError("axes: at least one axis name is required")
    if len(set(names)) != len(names):
        raise ValueError(f"axes and columns: each name must be requested once, got {names}")
    file = fspath(path)
    header, rows = _rows(file, _read_text(file))
    matched = {name: _match_header(file, name, header) for name in names}
    raw = {name: _column_values(file, name, k, rows) for name, (k, _) in matched.items()}

    raw_grids: list[np.ndarray] = []
    indices: list[np.ndarray] = []
    for name in axes:
        grid, index = np.unique(raw[name], return_inverse=True)
        if grid.size < 2:
            raise DataFileError(
                file, f"{grid.size} distinct value(s) {grid.tolist()}; an axis needs at "
                "least 2 nodes", column=name,
            )
        raw_grids.append(grid)
        indices.append(index.reshape(-1))
    shape = tuple(g.size for g in raw_grids)
    flat = np.ravel_multi_index(tuple(indices), shape)
    seen = np.full(int(np.prod(shape)), -1)
    for r, k in enumerate(flat):
        if seen[k] >= 0:
            point = ", ".join(f"{header[matched[a][0]]}={float(raw[a][r]):.12g}" for a in axes)
            raise DataFileError(
                file, f"duplicate grid point ({point}), first given on line "
                f"{rows[seen[k]][0]}; each grid point must appear once",
                column=", ".join(axes), line=rows[r][0],
            )
        seen[k] = r
    if np.any(seen < 0):
        missing = np.unravel_index(int(np.argmax(seen < 0)), shape)
        point = ", ".join(
            f"{header[matched[a][0]]}={float(g[i]):.12g}"
            for a, g, i in zip(axes, raw_grids, missing, strict=True)
        )
        raise DataFileError(
            file, f"the rows do not form a full rectangular grid over {axes} "
            f"({len(rows)} rows for {' x '.join(map(str, shape))} = {seen.size} points); "
            f"missing for example ({point})", column=", ".join(axes),
        )

    def convert(name: str, values: np.ndarray) -> np.ndarray:
        suffix = matched[name][1]
        return UNIT_SUFFIXES[suffix](values) if suffix else values

    grids = tuple(convert(a, g) for a, g in zip(axes, raw_grids, strict=True))
    values: dict[str, np.ndarray] = {}
    for name in columns:
        block = np.empty(seen.size)
        block[flat] = raw[name]
        values[name] = convert(name, block.reshape(shape))
    return grids, values

