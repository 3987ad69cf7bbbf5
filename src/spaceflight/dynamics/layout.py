"""Named state layouts: names, units and slices instead of bare arrays."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class StateLayout:
    """An ordered set of named state components.

    Parameters
    ----------
    names : tuple of str
        Component names, in order (``"radius"``, ``"longitude"``, ...).
    units : tuple of str
        SI unit of each component (``"m"``, ``"rad"``, ``"m/s"``, ``"kg"``).
    """

    names: tuple[str, ...]
    units: tuple[str, ...]

    def __post_init__(self) -> None:
        if len(self.names) != len(self.units):
            raise ValueError(
                f"StateLayout: {len(self.names)} names but {len(self.units)} units"
            )
        if len(set(self.names)) != len(self.names):
            raise ValueError(f"StateLayout: duplicate names in {self.names}")

    @property
    def size(self) -> int:
        """Number of components."""
        return len(self.names)

    def index(self, name: str) -> int:
        """Position of component ``name``; a clear error for an unknown name."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(
                f"state has no component {name!r}; components are {', '.join(self.names)}"
            ) from None

    def pack(self, values: dict[str, float]) -> np.ndarray:
        """Build a state vector from a complete ``{name: value}`` mapping (SI units)."""
        missing = [n for n in self.names if n not in values]
        extra = [n for n in values if n not in self.names]
        if missing or extra:
            raise KeyError(f"state components missing {missing}, unknown {extra}")
        return np.array([float(values[n]) for n in self.names])

    def unpack(self, x: Sequence[float] | np.ndarray) -> dict[str, np.ndarray]:
        """Split a state vector (or an ``(n, size)`` array of them) into named parts."""
        arr = np.asarray(x, dtype=float)
        return {n: arr[..., i] for i, n in enumerate(self.names)}
