"""Rocket motors and engines with tabulated thrust and specific impulse.

A :class:`ThrustCurve` holds the full-throttle **vacuum** thrust :math:`T_{vac}` and the
vacuum specific impulse :math:`I_{sp,vac}`, each a constant or a table against one
variable (linear interpolation):

``"time"``
    time since ignition, [s] (a solid motor's thrust curve); read from ``flight["time"]``.
``"altitude"``
    geodetic altitude, [m]; read from ``flight["altitude"]``.
``"ambient_pressure"``
    ambient static pressure, [Pa]; the ``ambient_pressure`` argument itself.

Thrust and mass flow follow the rocket thrust equation of
:func:`spaceflight.vehicle.propulsion.thrust_equation` (the one implementation shared
with :class:`~spaceflight.vehicle.propulsion.RocketEngine`):

.. math::

    \\dot m = \\eta\\,\\frac{T_{vac}(x)}{g_0 I_{sp,vac}(x)}, \\qquad
    T = \\dot m\\, g_0 I_{sp,vac}(x) - p_a A_e

with the throttle :math:`\\eta` scaling the mass flow. A curve given at sea level is
stored in vacuum, :math:`T_{vac} = T_{SL} + p_{SL} A_e` (:meth:`ThrustCurve.from_sea_level`).
As for :func:`~spaceflight.vehicle.propulsion.rocket_thrust`, the thrust becomes negative
where :math:`\\eta T_{vac} < p_a A_e` (a vacuum curve tailing off to zero at sea level, a
separated nozzle: outside the model); nothing is clamped.

Burn window and table edges
---------------------------
The engine burns for ``0 <= time <= burn_time``: a ``"time"`` table must start at 0 s
and its last node is the burn time; constants and altitude or pressure tables burn for
the ``burn_time`` given, or for as long as the mission lets them (``burn_time=None``).
Outside the window thrust **and** mass flow are zero (burnout; not ignited yet for a
negative time), a switch the simulator should locate with an event on
:meth:`ThrustCurve.burnout_expression`. The window's edges are closed to within
:data:`BURN_EDGE` (1 ns): a step that ends on the burnout instant, its clock a few
rounding errors past it, evaluates its last stage burning, as the event that ends the
burn there says (a fixed-step Runge-Kutta step weighs its end-point stage; without the
margin one step of a 100 Hz RK4 loses a sixth of its mass flow). An altitude or
pressure table is evaluated at its
edge values outside its range (the table declares it: :meth:`ThrustCurve.range_warnings`
reports samples beyond the edges).

References
----------
Sutton, G. P., Biblarz, O., *Rocket Propulsion Elements*, 9th ed., Wiley, 2017, sec. 2.3
(thrust equation) and sec. 3.3 (altitude compensation, :math:`T_{vac} = T_{SL} + p_{SL}A_e`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from os import PathLike
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt

from spaceflight.vehicle.aero import AeroTable
from spaceflight.vehicle.data_files import DataFileError, read_grid_csv
from spaceflight.vehicle.propulsion import (
    SEA_LEVEL_PRESSURE,
    STANDARD_GRAVITY,
    thrust_equation,
)

__all__ = [
    "BURN_EDGE",
    "ThrustCurve",
    "THRUST_VARIABLES",
    "thrust_curve_from_csv",
    "thrust_curve_function",
]

Expression = Any  # casadi.SX, casadi.MX, casadi.DM or float
Variable = Literal["time", "altitude", "ambient_pressure"]
#: Variables a thrust table may be given against.
THRUST_VARIABLES: tuple[str, ...] = ("time", "altitude", "ambient_pressure")
#: Margin of the burn window's closed edges, [s] (module docstring).
BURN_EDGE = 1e-9


def _floats(name: str, values: Any) -> tuple[float, ...]:
    array = np.array(values, dtype=float).reshape(-1)
    if array.size == 0 or not np.all(np.isfinite(array)):
        raise ValueError(f"{name}: needs finite values, got {array.tolist()}")
    return tuple(float(v) for v in array)


@dataclass(frozen=True)
class ThrustCurve:
    """A rocket motor or engine with constant or tabulated vacuum performance.

    Parameters
    ----------
    vacuum_thrust : float or sequence of float
        Full-throttle vacuum thrust :math:`T_{vac}`, [N]: one value (constant, > 0) or one
        per node of ``grid`` (>= 0, e.g. a solid motor's tail-off to zero).
    vacuum_specific_impulse : float or sequence of float
        :math:`I_{sp,vac}`, [s], > 0: one value or one per node.
    nozzle_exit_area : float
        Total nozzle exit area :math:`A_e`, [m^2], >= 0.
    variable : {"time", "altitude", "ambient_pressure"} or None
        What the tables are given against; None when both data are constants.
    grid : sequence of float
        Nodes of ``variable`` in its SI unit ([s], [m], [Pa]), strictly increasing, at
        least 2; empty when ``variable`` is None. A time grid starts at 0 s.
    burn_time : float or None
        Burn duration, [s], for constants and altitude/pressure tables (None: no limit);
        for a time table it is the last node and must not be given otherwise.
    min_throttle, max_throttle : float
        Declared throttle range, [-]; the control layer keeps the command inside it.
    name : str
        Label.
    description : str
        Provenance.

    Raises
    ------
    ValueError
        Naming the attribute: non-positive constants or specific impulse, negative
        tabulated thrust, a grid that is not strictly increasing, a time grid not starting
        at 0 s, lengths that do not match, an unknown variable.
    """

    vacuum_thrust: float | tuple[float, ...]
    vacuum_specific_impulse: float | tuple[float, ...]
    nozzle_exit_area: float = 0.0
    variable: Variable | None = None
    grid: tuple[float, ...] = ()
    burn_time: float | None = None
    min_throttle: float = 0.0
    max_throttle: float = 1.0
    name: str = "rocket"
    description: str = ""

    def __post_init__(self) -> None:
        thrust = _floats("vacuum_thrust", self.vacuum_thrust)
        isp = _floats("vacuum_specific_impulse", self.vacuum_specific_impulse)
        grid = () if self.variable is None and not self.grid else _floats("grid", self.grid)
        if self.variable is None:
            if grid or len(thrust) > 1 or len(isp) > 1:
                raise ValueError("variable: tables need one of "
                                 f"{THRUST_VARIABLES}, got None")
        elif self.variable not in THRUST_VARIABLES:
            raise ValueError(f"variable: got {self.variable!r}, allowed {THRUST_VARIABLES}")
        else:
            if len(grid) < 2 or np.any(np.diff(grid) <= 0.0):
                raise ValueError(
                    f"grid of {self.variable!r}: needs >= 2 strictly increasing nodes, got "
                    f"{list(grid)}"
                )
            for attr, data in (("vacuum_thrust", thrust), ("vacuum_specific_impulse", isp)):
                if len(data) not in (1, len(grid)):
                    raise ValueError(
                        f"{attr}: {len(data)} values for {len(grid)} nodes of "
                        f"{self.variable!r}; give one value or one per node"
                    )
            if len(thrust) == 1 and len(isp) == 1:
                raise ValueError("grid: given but thrust and specific impulse are constants")
        if self.variable == "time":
            if grid[0] != 0.0:
                raise ValueError(f"grid of 'time': must start at 0 s (ignition), got {grid[0]!r}")
            if self.burn_time is not None:
                raise ValueError("burn_time: a time table burns until its last node; omit it")
        elif self.burn_time is not None and not (np.isfinite(self.burn_time)
                                                 and self.burn_time > 0.0):
            raise ValueError(f"burn_time: must be > 0 s, got {self.burn_time!r}")
        if len(thrust) == 1 and thrust[0] <= 0.0:
            raise ValueError(f"vacuum_thrust: must be > 0 N, got {thrust[0]!r}")
        if min(thrust) < 0.0:
            raise ValueError(f"vacuum_thrust: must be >= 0 N, got {min(thrust)!r}")
        if min(isp) <= 0.0:
            raise ValueError(f"vacuum_specific_impulse: must be > 0 s, got {min(isp)!r}")
        if not (np.isfinite(self.nozzle_exit_area) and self.nozzle_exit_area >= 0.0):
            raise ValueError(f"nozzle_exit_area: must be >= 0 m^2, got {self.nozzle_exit_area!r}")
        if not (0.0 <= self.min_throttle <= self.max_throttle):
            raise ValueError(
                "throttle range: need 0 <= min_throttle <= max_throttle, got "
                f"min_throttle={self.min_throttle!r}, max_throttle={self.max_throttle!r}"
            )
        object.__setattr__(self, "vacuum_thrust", thrust[0] if len(thrust) == 1 else thrust)
        object.__setattr__(self, "vacuum_specific_impulse", isp[0] if len(isp) == 1 else isp)
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "nozzle_exit_area", float(self.nozzle_exit_area))

    # ------------------------------------------------------------------ builders
    @classmethod
    def from_sea_level(
        cls,
        sea_level_thrust: float | Sequence[float],
        vacuum_specific_impulse: float | Sequence[float],
        nozzle_exit_area: float,
        sea_level_pressure: float = SEA_LEVEL_PRESSURE,
        **kwargs: Any,
    ) -> ThrustCurve:
        """Curve from sea-level thrust, :math:`T_{vac} = T_{SL} + p_{SL} A_e`.

        Parameters
        ----------
        sea_level_thrust : float or sequence of float
            Full-throttle thrust at ``sea_level_pressure``, [N] (constant or per node).
        vacuum_specific_impulse : float or sequence of float
            [s]. nozzle_exit_area : [m^2].
        sea_level_pressure : float
            [Pa], 101325 (US76 / ISA).
        **kwargs
            Other :class:`ThrustCurve` parameters (``variable``, ``grid``, ...).

        Notes
        -----
        Where a sea-level curve tails off to zero, the vacuum thrust stays at
        :math:`p_{SL} A_e` and so does the mass flow it implies (the fixed-nozzle model
        does not hold for a nozzle at the end of its burn); use ``nozzle_exit_area = 0``
        for a static-test curve whose exit area is unknown.

        References
        ----------
        Sutton & Biblarz 2017, sec. 3.3.
        """
        thrust_sl = np.array(sea_level_thrust, dtype=float).reshape(-1)
        vacuum = thrust_sl + sea_level_pressure * nozzle_exit_area
        return cls(
            vacuum_thrust=tuple(vacuum.tolist()) if vacuum.size > 1 else float(vacuum[0]),
            vacuum_specific_impulse=vacuum_specific_impulse,
            nozzle_exit_area=nozzle_exit_area,
            **kwargs,
        )

    # ------------------------------------------------------------------ structure
    @property
    def end_time(self) -> float | None:
        """End of the burn since ignition, [s] (None: no limit)."""
        return self.grid[-1] if self.variable == "time" else self.burn_time

    @property
    def limits(self) -> dict[str, tuple[float, float]]:
        """Table range ``{variable: (lower, upper)}`` in SI units (empty for constants)."""
        return {} if self.variable is None else {self.variable: (self.grid[0], self.grid[-1])}

    def needs(self) -> tuple[str, ...]:
        """Keys of ``flight`` that :meth:`expressions` reads (``"time"``, ``"altitude"``)."""
        keys = []
        if self.end_time is not None:
            keys.append("time")
        if self.variable == "altitude":
            keys.append("altitude")
        return tuple(keys)

    # ------------------------------------------------------------------ expressions
    def vacuum_data(self, variable: Expression) -> tuple[Expression, Expression]:
        """:math:`T_{vac}` [N] and :math:`I_{sp,vac}` [s] at a value of the variable.

        Linear interpolation, evaluated at the table edge outside the grid (the input is
        clamped); constants are returned as they are.
        """
        if self.variable is None:
            return self.vacuum_thrust, self.vacuum_specific_impulse  # type: ignore[return-value]
        table = _table(self)
        data = table.expressions(variable)
        thrust = data.get("vacuum_thrust", self.vacuum_thrust)
        isp = data.get("vacuum_specific_impulse", self.vacuum_specific_impulse)
        return thrust, isp

    def burnout_expression(self, time: Expression) -> Expression | None:
        """``end_time - time``: positive while burning, crosses zero at burnout (or None)."""
        return None if self.end_time is None else self.end_time - time

    def expressions(
        self, throttle: Expression, ambient_pressure: Expression, **flight: Expression
    ) -> tuple[Expression, Expression]:
        """Thrust [N] and mass flow [kg/s] (the ``PropulsionModel`` protocol).

        Parameters
        ----------
        throttle : casadi.SX, casadi.MX or float
            :math:`\\eta`, fraction of the full-throttle mass flow, [-].
        ambient_pressure : casadi.SX, casadi.MX or float
            :math:`p_a`, [Pa].
        **flight : casadi.SX, casadi.MX or float
            ``time`` (since ignition, [s]) when the curve has a burn window, ``altitude``
            ([m]) for an altitude table (see :meth:`needs`); other keys are ignored.

        Returns
        -------
        thrust, mass_flow_rate : expression
            From :func:`~spaceflight.vehicle.propulsion.thrust_equation`; both zero
            outside ``0 <= time <= end_time`` (closed to within :data:`BURN_EDGE`).

        Raises
        ------
        ValueError
            When a key of :meth:`needs` is missing from ``flight``.
        """
        missing = [k for k in self.needs() if k not in flight]
        if missing:
            raise ValueError(
                f"thrust curve {self.name!r}: flight needs {missing} (given {sorted(flight)})"
            )
        argument = {
            None: None,
            "time": flight.get("time"),
            "altitude": flight.get("altitude"),
            "ambient_pressure": ambient_pressure,
        }[self.variable]
        vacuum_thrust, isp = self.vacuum_data(argument)
        thrust, mass_flow = thrust_equation(
            vacuum_thrust, isp, self.nozzle_exit_area, throttle, ambient_pressure
        )
        if self.end_time is None:
            return thrust, mass_flow
        time = flight["time"]
        burning = ca.logic_and(time >= -BURN_EDGE, time <= self.end_time + BURN_EDGE)
        return ca.if_else(burning, thrust, 0.0), ca.if_else(burning, mass_flow, 0.0)

    def evaluate(
        self,
        throttle: npt.ArrayLike,
        ambient_pressure: npt.ArrayLike,
        time: npt.ArrayLike = 0.0,
        altitude: npt.ArrayLike = 0.0,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Numeric thrust [N] and mass flow [kg/s] on broadcast arrays.

        Calls :func:`thrust_curve_function` (the same expressions).
        """
        arrays = np.broadcast_arrays(
            *[np.asarray(x, dtype=float) for x in (throttle, ambient_pressure, time, altitude)]
        )
        shape = arrays[0].shape
        if arrays[0].size == 0:
            return np.zeros(shape), np.zeros(shape)
        thrust, mdot = thrust_curve_function(self)(*[a.reshape(1, -1) for a in arrays])
        return (
            np.asarray(thrust, dtype=float).reshape(shape),
            np.asarray(mdot, dtype=float).reshape(shape),
        )

    # ------------------------------------------------------------------ integrals
    def _time_segments(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self.end_time is None or self.variable not in (None, "time"):
            raise ValueError(
                f"thrust curve {self.name!r}: integrals over the burn need a time table or "
                "constants with a burn_time (altitude and pressure tables depend on the "
                "trajectory)"
            )
        if self.variable is None:
            nodes = np.array([0.0, self.end_time])
        else:
            nodes = np.array(self.grid)
        thrust = np.broadcast_to(np.array(self.vacuum_thrust, dtype=float), nodes.shape)
        isp = np.broadcast_to(np.array(self.vacuum_specific_impulse, dtype=float), nodes.shape)
        return nodes, thrust, isp

    def total_impulse(self, ambient_pressure: float = 0.0) -> float:
        """Total impulse of a full-throttle burn, [N s].

        .. math:: I = \\int_0^{t_b} \\big(T_{vac}(t) - p_a A_e\\big)\\,dt

        exact for the piecewise-linear :math:`T_{vac}` (trapezoidal rule), at a constant
        ambient pressure ``ambient_pressure`` [Pa] (vacuum by default).

        Raises
        ------
        ValueError
            For altitude or pressure tables, or constants without a burn time.
        """
        nodes, thrust, _ = self._time_segments()
        vacuum = float(np.sum(0.5 * (thrust[1:] + thrust[:-1]) * np.diff(nodes)))
        return vacuum - ambient_pressure * self.nozzle_exit_area * float(nodes[-1] - nodes[0])

    def propellant_mass(self) -> float:
        """Propellant burnt at full throttle, :math:`\\int_0^{t_b} \\dot m\\,dt`, [kg].

        Notes
        -----
        On each segment both :math:`T_{vac} = a + b s` and :math:`I_{sp} = c + d s` are
        linear in the time :math:`s` from the segment start, so the integral is exact:

        .. math::

            \\int_0^h \\frac{a + b s}{g_0 (c + d s)}\\,ds = \\frac{h}{g_0 c}
            \\Big(a\\,\\frac{\\ln(1+r)}{r} + b h\\,\\frac{r - \\ln(1+r)}{r^2}\\Big),
            \\qquad r = \\frac{d h}{c}

        (series in :math:`r` for :math:`|r| < 10^{-2}`). Constants give
        :math:`m_p = T_{vac} t_b / (g_0 I_{sp,vac})`.
        """
        nodes, thrust, isp = self._time_segments()
        total = 0.0
        for k in range(nodes.size - 1):
            h = float(nodes[k + 1] - nodes[k])
            a, b = float(thrust[k]), float(thrust[k + 1] - thrust[k]) / h
            c, d = float(isp[k]), float(isp[k + 1] - isp[k]) / h
            r = d * h / c
            if abs(r) < 1e-2:
                f1 = sum((-r) ** n / (n + 1) for n in range(10))
                f2 = sum((-1) ** n * r**n / (n + 2) for n in range(10))
            else:
                f1 = np.log1p(r) / r
                f2 = (r - np.log1p(r)) / r**2
            total += h / c * (a * f1 + b * h * f2)
        return total / STANDARD_GRAVITY

    def range_warnings(
        self, values: npt.ArrayLike, time: npt.ArrayLike | None = None
    ) -> list[str]:
        """Messages for samples of an altitude or pressure table's variable beyond its edges.

        Parameters
        ----------
        values : array_like
            Sampled altitude [m] or ambient pressure [Pa] (ignored for time tables, whose
            edges are the burn window, and for constants).
        time : array_like, optional
            Sample times [s], for the messages.
        """
        if self.variable in (None, "time"):
            return []
        x = np.asarray(values, dtype=float).reshape(-1)
        t = None if time is None else np.asarray(time, dtype=float).reshape(-1)
        lo, hi = self.grid[0], self.grid[-1]
        out = []
        for word, mask, limit in (("below", x < lo, lo), ("above", x > hi, hi)):
            if np.any(mask):
                k = int(np.argmax(mask))
                where = f"t = {t[k]:.6g} s" if t is not None else f"sample {k}"
                out.append(
                    f"thrust curve {self.name!r}: {self.variable} {word} the table limit "
                    f"{limit:.6g} from {where} ({int(mask.sum())} samples); evaluated at "
                    "the table edge"
                )
        return out


@lru_cache(maxsize=32)
def _table(curve: ThrustCurve) -> AeroTable:
    """The 1-D table of the curve's tabulated data (interpolation shared with AeroTable)."""
    data = {
        name: np.array(getattr(curve, name))
        for name in ("vacuum_thrust", "vacuum_specific_impulse")
        if isinstance(getattr(curve, name), tuple)
    }
    return AeroTable(
        axes=(str(curve.variable),), grids=(np.array(curve.grid),), coefficients=data,
        description=curve.description,
    )


@lru_cache(maxsize=32)
def thrust_curve_function(curve: ThrustCurve) -> ca.Function:
    """Cached ``casadi.Function`` ``(throttle, ambient_pressure, time, altitude) -> (thrust,
    mass_flow_rate)`` of a curve; units [-], [Pa], [s], [m] -> [N], [kg/s]."""
    names = ("throttle", "ambient_pressure", "time", "altitude")
    eta, p_a, t, h = (ca.SX.sym(n) for n in names)
    thrust, mdot = curve.expressions(eta, p_a, time=t, altitude=h)
    return ca.Function(
        "thrust_curve", [eta, p_a, t, h], [ca.SX(thrust), ca.SX(mdot)], list(names),
        ["thrust", "mass_flow_rate"],
    )


def thrust_curve_from_csv(
    path: str | PathLike[str],
    variable: Variable = "time",
    thrust_column: str = "thrust_vacuum",
    isp_column: str | None = "specific_impulse_vacuum",
    nozzle_exit_area: float = 0.0,
    vacuum_specific_impulse: float | None = None,
    sea_level_pressure: float = SEA_LEVEL_PRESSURE,
    name: str = "rocket",
    description: str = "",
    **kwargs: Any,
) -> ThrustCurve:
    """A thrust curve from a long-format CSV table.

    Parameters
    ----------
    path : str or path
        CSV read by :func:`~spaceflight.vehicle.data_files.read_grid_csv`, e.g. headers
        ``time_s,thrust_vacuum_kN,specific_impulse_vacuum_s``.
    variable : {"time", "altitude", "ambient_pressure"}
        The axis column (``time_s``, ``altitude_m``/``altitude_km``,
        ``ambient_pressure_Pa``/``ambient_pressure_kPa``).
    thrust_column : str
        ``"thrust_vacuum"``, or ``"thrust_sea_level"`` for thrust measured at
        ``sea_level_pressure`` (converted by :meth:`ThrustCurve.from_sea_level`); a name
        containing ``sea_level`` is read as sea-level thrust.
    isp_column : str or None
        Vacuum specific impulse column, [s]; not read when ``vacuum_specific_impulse``
        is given.
    nozzle_exit_area : float
        :math:`A_e`, [m^2].
    vacuum_specific_impulse : float, optional
        Constant vacuum Isp, [s], instead of a column.
    sea_level_pressure : float
        [Pa], for sea-level thrust.
    name, description, **kwargs
        Passed to :class:`ThrustCurve` (``burn_time``, ``min_throttle``, ...).

    Raises
    ------
    DataFileError
        On any file problem and on data the curve rejects (negative thrust, a time
        column not starting at 0 s, ...), naming the file and the column.
    """
    if variable not in THRUST_VARIABLES:
        raise DataFileError(path, f"variable {variable!r}: allowed {THRUST_VARIABLES}",
                            column=str(variable))
    if vacuum_specific_impulse is None and isp_column is None:
        raise ValueError("give isp_column or vacuum_specific_impulse")
    columns = [thrust_column] + ([isp_column] if vacuum_specific_impulse is None else [])
    grids, values = read_grid_csv(path, (variable,), columns)  # type: ignore[arg-type]
    isp: Any = (vacuum_specific_impulse if vacuum_specific_impulse is not None
                else tuple(values[str(isp_column)].tolist()))
    thrust = tuple(values[thrust_column].tolist())
    common = dict(variable=variable, grid=tuple(grids[0].tolist()), name=name,
                  description=description or f"thrust curve {path}", **kwargs)
    try:
        if "sea_level" in thrust_column:
            return ThrustCurve.from_sea_level(thrust, isp, nozzle_exit_area,
                                              sea_level_pressure, **common)
        return ThrustCurve(thrust, isp, nozzle_exit_area, **common)
    except ValueError as exc:
        text = str(exc)
        column = (variable if text.startswith("grid")
                  else thrust_column if text.startswith("vacuum_thrust")
                  else isp_column if text.startswith("vacuum_specific") else None)
        raise DataFileError(path, text, column=column) from None
