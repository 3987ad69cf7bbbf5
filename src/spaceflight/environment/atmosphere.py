"""Common interface of all atmosphere models (US76, ISA, exponential).

Every atmosphere is a frozen dataclass deriving from :class:`AtmosphereModel`. A model
implements only :meth:`AtmosphereModel.expressions` (its physics, written once with
CasADi operations); the cached ``casadi.Function`` and the NumPy wrapper come from here.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np
import numpy.typing as npt

__all__ = ["AtmosphereModel", "ATMOSPHERE_OUTPUTS", "atmosphere_function"]

#: Outputs every atmosphere returns, with units: temperature [K], pressure [Pa],
#: density [kg/m^3], speed_of_sound [m/s]. Models may add ``dynamic_viscosity`` [Pa s].
ATMOSPHERE_OUTPUTS = ("temperature", "pressure", "density", "speed_of_sound")


class AtmosphereModel:
    """Base class: subclasses are frozen dataclasses that implement ``expressions``.

    Attributes a subclass provides
    ------------------------------
    limits : tuple[float, float]
        Geometric altitude range [m] inside which the model is defined (property).
        The expressions extrapolate outside it (documented per model); the numeric
        wrapper :meth:`evaluate` raises a ``ValueError`` outside it.
    """

    #: output names of this model, in order (subclasses may extend)
    output_names: tuple[str, ...] = ATMOSPHERE_OUTPUTS

    @property
    def limits(self) -> tuple[float, float]:  # pragma: no cover - overridden
        raise NotImplementedError

    def expressions(self, altitude: Any) -> dict[str, Any]:  # pragma: no cover - overridden
        """Atmosphere state at geometric altitude ``altitude`` [m] (casadi.SX/MX or float).

        Returns a dict with at least ``temperature`` [K], ``pressure`` [Pa], ``density``
        [kg/m^3] and ``speed_of_sound`` [m/s].
        """
        raise NotImplementedError

    def function(self) -> ca.Function:
        """Cached ``casadi.Function`` ``(altitude) -> (output_names...)``, scalar in/out."""
        return atmosphere_function(self)

    def evaluate(self, altitude: npt.ArrayLike) -> dict[str, npt.NDArray[np.float64]]:
        """Numeric atmosphere state at geometric altitude(s) [m].

        Parameters
        ----------
        altitude : float | array-like
            Geometric altitude above the reference surface, [m]; must lie within
            :attr:`limits`.

        Returns
        -------
        dict[str, numpy.ndarray]
            One array per name in :attr:`output_names`, shaped like ``altitude``.

        Raises
        ------
        ValueError
            If an altitude is not finite or lies outside :attr:`limits`.
        """
        h = np.asarray(altitude, dtype=float)
        low, high = self.limits
        bad = ~np.isfinite(h) | (h < low) | (h > high)
        if np.any(bad):
            first = h.reshape(-1)[np.argmax(bad.reshape(-1))]
            raise ValueError(
                f"altitude {first!r} m is outside the {type(self).__name__} limits "
                f"[{low:g}, {high:g}] m"
            )
        flat = h.reshape(1, -1)
        if flat.size == 0:
            return {name: np.zeros(h.shape) for name in self.output_names}
        results = self.function().map(flat.size)(flat)
        if not isinstance(results, tuple | list):
            results = (results,)
        return {
            name: np.asarray(value, dtype=float).reshape(h.shape)
            for name, value in zip(self.output_names, results, strict=True)
        }


@lru_cache(maxsize=64)
def atmosphere_function(model: AtmosphereModel) -> ca.Function:
    """Build (once per model) the ``casadi.Function`` of ``model.expressions``."""
    altitude = ca.SX.sym("altitude")
    values = model.expressions(altitude)
    missing = [name for name in model.output_names if name not in values]
    if missing:
        raise ValueError(f"{type(model).__name__}.expressions is missing outputs {missing}")
    return ca.Function(
        f"atmosphere_{type(model).__name__.lower()}",
        [altitude],
        [values[name] for name in model.output_names],
        ["altitude"],
        list(model.output_names),
    )


def require_positive(owner: str, name: str, value: float) -> None:
    """Raise ``ValueError`` unless ``value`` is a finite number > 0."""
    if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
        raise ValueError(f"{owner}.{name} must be a finite number > 0, got {value!r}")
