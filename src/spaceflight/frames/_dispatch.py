"""One implementation for symbolic and numeric use (private helper of ``frames``).

Each rotation formula in ``frames`` is written once as an *expression builder*: a
module-level function that takes CasADi matrices (``SX``, ``MX`` or ``DM``) and returns
CasADi matrices built with CasADi operations only.  :func:`evaluate` then

* returns the expression directly when any argument is symbolic (``SX``/``MX``), so the
  formula can enter dynamics and optimal-control problems with exact derivatives;
* otherwise evaluates a cached :class:`casadi.Function` built from the same builder with
  ``SX`` symbols, and returns a NumPy array.

There is therefore no NumPy copy of any formula.  Nothing is computed at import time;
the Functions are built on first use and cached per (builder, shapes, static options).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import Any

import casadi as ca
import numpy as np

Builder = Callable[..., Any]


def is_symbolic(value: object) -> bool:
    """Return True for a CasADi symbolic matrix (``SX`` or ``MX``)."""
    return isinstance(value, (ca.SX, ca.MX))


@functools.lru_cache(maxsize=256)
def _numeric_function(
    builder: Builder,
    in_shapes: tuple[tuple[int, int], ...],
    static: tuple[Any, ...],
) -> ca.Function:
    symbols = [ca.SX.sym(f"x{k}", rows, cols) for k, (rows, cols) in enumerate(in_shapes)]
    outputs = builder(*symbols, *static)
    if not isinstance(outputs, tuple):
        outputs = (outputs,)
    return ca.Function(builder.__name__.lstrip("_"), symbols, list(outputs))


def _as_casadi(value: object, shape: tuple[int, int], name: str) -> Any:
    """Reshape a symbolic or numeric argument to the CasADi column/matrix ``shape``."""
    rows, cols = shape
    if isinstance(value, (ca.SX, ca.MX, ca.DM)):
        if value.numel() != rows * cols:
            raise ValueError(
                f"{name} must have {rows * cols} elements (shape {shape}); got shape {value.shape}"
            )
        if (value.shape[0], value.shape[1]) == (rows, cols):
            return value
        if cols == 1:
            return ca.reshape(value, rows, 1)
        raise ValueError(f"{name} must have shape {shape}; got {value.shape}")
    return ca.DM(_as_numeric(value, shape, name))


def _as_numeric(value: object, shape: tuple[int, int], name: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    rows, cols = shape
    expected = (rows,) if cols == 1 else (rows, cols)
    if array.shape == (rows, cols) and cols == 1:
        array = array.reshape(rows)
    if array.shape != expected and not (array.shape == () and expected == (1,)):
        raise ValueError(f"{name} must have shape {expected}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite; got {array.tolist()}")
    return array.reshape(rows, cols)


def _as_numeric_batch(
    value: object, shape: tuple[int, int], name: str
) -> tuple[np.ndarray, int | None]:
    """Single argument -> (rows x cols, None); a stack of N -> (rows x N*cols, N)."""
    array = np.asarray(value, dtype=float)
    rows, cols = shape
    if (rows, cols) == (1, 1):
        stacked = array.ndim == 1 and array.shape[0] > 1
    elif cols == 1:
        stacked = array.ndim == 2 and array.shape[1] == rows and array.shape != (rows, 1)
    else:
        stacked = array.ndim == 3 and array.shape[1:] == (rows, cols)
    if not stacked:
        return _as_numeric(value, shape, name), None
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite; got non-finite entries in a stack")
    count = array.shape[0]
    if cols == 1:
        return array.reshape(count, rows).T.copy(), count
    return array.transpose(1, 0, 2).reshape(rows, count * cols), count


def evaluate(
    builder: Builder,
    arguments: Sequence[tuple[object, tuple[int, int], str]],
    static: tuple[Any, ...] = (),
) -> Any:
    """Evaluate ``builder`` symbolically or numerically.

    Parameters
    ----------
    builder : callable
        Module-level expression builder ``builder(*casadi_args, *static)``.
    arguments : sequence of (value, shape, name)
        Each argument with its expected CasADi shape ``(rows, cols)`` and its parameter
        name (used in error messages).  Scalars use shape ``(1, 1)``; vectors ``(n, 1)``.
        Numeric arguments may also be stacks of N values (scalars ``(N,)``, vectors
        ``(N, n)``, matrices ``(N, rows, cols)``); un-stacked arguments are broadcast
        and the cached Function is mapped over the N cases.
    static : tuple
        Hashable non-numeric options (for example an Euler sequence).

    Returns
    -------
    casadi.SX or casadi.MX or numpy.ndarray or float or tuple
        Expressions for symbolic input; for numeric input NumPy arrays, with column
        vectors returned as 1-D arrays and 1x1 results as ``float`` (for stacks: a
        leading axis of length N).
    """
    if any(is_symbolic(value) for value, _, _ in arguments):
        cas = [_as_casadi(value, shape, name) for value, shape, name in arguments]
        return builder(*cas, *static)
    numeric = [_as_numeric_batch(value, shape, name) for value, shape, name in arguments]
    function = _numeric_function(builder, tuple(shape for _, shape, _ in arguments), static)
    counts = {count for _, count in numeric if count is not None}
    if len(counts) > 1:
        raise ValueError(
            "stacked arguments must have the same length; got lengths "
            + ", ".join(
                f"{name}: {count}"
                for (_, count), (_, _, name) in zip(numeric, arguments, strict=True)
                if count is not None
            )
        )
    inputs = [array for array, _ in numeric]
    if not counts:
        results = function(*inputs)
        results = results if isinstance(results, tuple) else (results,)
        converted = tuple(_to_numpy(result) for result in results)
    else:
        count = counts.pop()
        results = function.map(count)(*inputs)
        results = results if isinstance(results, tuple) else (results,)
        converted = tuple(_to_numpy_stack(result, count) for result in results)
    return converted[0] if len(converted) == 1 else converted


def _to_numpy_stack(value: ca.DM, count: int) -> np.ndarray:
    array = np.array(value, dtype=float)
    rows, cols = array.shape[0], array.shape[1] // count
    if (rows, cols) == (1, 1):
        return array.reshape(count)
    if cols == 1:
        return array.T.copy()
    return array.reshape(rows, count, cols).transpose(1, 0, 2).copy()


def _to_numpy(value: ca.DM) -> np.ndarray | float:
    array = np.array(value, dtype=float)
    if array.shape == (1, 1):
        return float(array[0, 0])
    if array.ndim == 2 and array.shape[1] == 1:
        return array.reshape(-1)
    return array


def skew(vector: Any) -> Any:
    """Cross-product matrix ``[v x]`` with ``[v x] w = v x w`` (CasADi ops only)."""
    v1, v2, v3 = vector[0], vector[1], vector[2]
    zero = 0 * v1
    return ca.vertcat(
        ca.horzcat(zero, -v3, v2),
        ca.horzcat(v3, zero, -v1),
        ca.horzcat(-v2, v1, zero),
    )
