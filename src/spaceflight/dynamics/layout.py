"""Named layouts: names, units, scales and bounds instead of bare arrays.

A :class:`Layout` is an ordered set of :class:`Variable` s. Every vector the core passes
around (a state ``x``, a control ``u``, a parameter vector ``p``) has one, and code
reads a component by its name through the layout (:meth:`Layout.split`), never by its
position. The same layout serves numeric arrays and CasADi symbols.

``StateLayout(names=..., units=...)`` is the short constructor kept for layouts that
need no scales or bounds.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np


@dataclass(frozen=True)
class Variable:
    """One named component of a state, control or parameter vector.

    Parameters
    ----------
    name : str
        Component name (``"speed"``, ``"bank_angle"``, ``"guidance.bank.start_value"``).
    unit : str
        SI unit (``"m/s"``, ``"rad"``, ``"1"`` for dimensionless).
    scale : float
        Typical magnitude, used by optimisers to scale the variable (> 0).
    lower, upper : float
        Bounds where they apply (``-inf``/``inf`` otherwise), in ``unit``.
    nominal : float
        Nominal value (parameters: the value used when nothing frees or disperses it).
    """

    name: str
    unit: str = "1"
    scale: float = 1.0
    lower: float = -math.inf
    upper: float = math.inf
    nominal: float = 0.0

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("Variable: the name must not be empty")
        if not (self.scale > 0 and math.isfinite(self.scale)):
            raise ValueError(
                f"Variable {self.name!r}: scale must be finite and > 0, got {self.scale}"
            )
        if not self.lower <= self.upper:
            raise ValueError(
                f"Variable {self.name!r}: lower bound {self.lower} exceeds upper bound {self.upper}"
            )


@dataclass(frozen=True, init=False)
class Layout:
    """An ordered set of named :class:`Variable` s.

    Parameters
    ----------
    variables : iterable of Variable
        Components in vector order; names must be unique.
    """

    variables: tuple[Variable, ...]

    def __init__(self, variables: Iterable[Variable] = ()) -> None:
        object.__setattr__(self, "variables", tuple(variables))
        names = self.names
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"Layout: duplicate names {dup}")

    # ------------------------------------------------------------------ structure
    @property
    def names(self) -> tuple[str, ...]:
        """Component names, in order."""
        return tuple(v.name for v in self.variables)

    @property
    def units(self) -> tuple[str, ...]:
        """SI unit of each component."""
        return tuple(v.unit for v in self.variables)

    @property
    def size(self) -> int:
        """Number of components."""
        return len(self.variables)

    def __len__(self) -> int:
        return self.size

    def __contains__(self, name: object) -> bool:
        return name in self.names

    def __add__(self, other: Layout) -> Layout:
        return Layout(self.variables + other.variables)

    def index(self, name: str) -> int:
        """Position of component ``name``; a clear error for an unknown name."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(
                f"no component {name!r}; components are {', '.join(self.names) or '(none)'}"
            ) from None

    def variable(self, name: str) -> Variable:
        """The :class:`Variable` called ``name``."""
        return self.variables[self.index(name)]

    def prefixed(self, prefix: str) -> Layout:
        """The same layout with every name prefixed by ``prefix + "."`` (key paths)."""
        return Layout(
            Variable(f"{prefix}.{v.name}", v.unit, v.scale, v.lower, v.upper, v.nominal)
            for v in self.variables
        )

    # ------------------------------------------------------------------ values
    @property
    def nominal(self) -> np.ndarray:
        """Vector of the nominal values."""
        return np.array([v.nominal for v in self.variables], dtype=float)

    @property
    def scales(self) -> np.ndarray:
        """Vector of the scales."""
        return np.array([v.scale for v in self.variables], dtype=float)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(lower, upper)`` vectors."""
        return (
            np.array([v.lower for v in self.variables], dtype=float),
            np.array([v.upper for v in self.variables], dtype=float),
        )

    def symbols(self, label: str) -> ca.SX:
        """A CasADi symbol vector of this layout's size."""
        return ca.SX.sym(label, self.size)

    def split(self, vector: Any) -> dict[str, Any]:
        """``{name: component}`` of a vector (CasADi column or NumPy array).

        A NumPy array of shape ``(..., size)`` gives arrays over the leading axes.
        """
        if isinstance(vector, ca.SX | ca.MX | ca.DM):
            if vector.numel() != self.size:
                raise ValueError(
                    f"vector of {vector.numel()} components for a layout of {self.size}"
                )
            return {n: vector[i] for i, n in enumerate(self.names)}
        arr = np.asarray(vector, dtype=float)
        if arr.shape[-1:] != (self.size,):
            raise ValueError(f"array of shape {arr.shape} for a layout of {self.size}")
        return {n: arr[..., i] for i, n in enumerate(self.names)}

    def join(self, values: Mapping[str, Any]) -> ca.SX:
        """A CasADi column from a complete ``{name: expression}`` mapping."""
        self._check_complete(values)
        return ca.vertcat(*[values[n] for n in self.names]) if self.names else ca.SX(0, 1)

    def pack(self, values: Mapping[str, float]) -> np.ndarray:
        """A NumPy vector from a complete ``{name: value}`` mapping (SI units)."""
        self._check_complete(values)
        return np.array([float(values[n]) for n in self.names])

    def unpack(self, x: Sequence[float] | np.ndarray) -> dict[str, np.ndarray]:
        """Split a vector (or an ``(n, size)`` array of them) into named parts."""
        return self.split(x)

    def _check_complete(self, values: Mapping[str, Any]) -> None:
        missing = [n for n in self.names if n not in values]
        extra = [n for n in values if n not in self.names]
        if missing or extra:
            raise KeyError(
                f"components missing {missing}, unknown {extra}; allowed {list(self.names)}"
            )


def StateLayout(names: Sequence[str], units: Sequence[str]) -> Layout:  # noqa: N802
    """A :class:`Layout` from names and units alone (scale 1, unbounded).

    Parameters
    ----------
    names : sequence of str
        Component names, in order.
    units : sequence of str
        SI unit of each component.
    """
    if len(names) != len(units):
        raise ValueError(f"StateLayout: {len(names)} names but {len(units)} units")
    return Layout(Variable(n, u) for n, u in zip(names, units, strict=True))
