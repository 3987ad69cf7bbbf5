"""Aerodynamic coefficient tables over named axes, with declared interpolation.

An :class:`AeroTable` holds one or more nondimensional coefficients (``"CL"``, ``"CD"``,
any name) tabulated on a rectilinear grid of named axes, for example
``("mach", "angle_of_attack")`` with the angle in radians. It declares

``interpolation``
    ``"linear"``: multilinear (``casadi.interpolant(..., 'linear')``); exact at the nodes,
    continuous, with kinks at the nodes.
    ``"smooth"``: interpolating cubic B-spline (``casadi.interpolant(..., 'bspline')``);
    exact at the nodes and twice continuously differentiable, for IPOPT. Needs at least
    four nodes on every axis.

``out_of_range``
    In both modes the interpolant is evaluated on **clamped** inputs: the expression
    contains ``fmin(fmax(x, lower), upper)`` on every axis, so outside the table the
    value is that of the nearest table edge (never a linear or cubic extrapolation).
    CasADi expressions cannot warn, so what happens outside the table is decided by the
    caller from what the table declares:

    ``"clamp"``: the run goes on; the simulator calls :meth:`AeroTable.check_range` on
    the trajectory and records the :class:`RangeReport` warnings in the result.
    ``"error"``: the run must stop. :meth:`AeroTable.limit_expressions` gives one
    expression per table edge that is positive inside the table; the simulator places
    a root-finding event on each (an optimiser uses them as path constraints >= 0).

The builder of the CasADi ``Function`` is cached (:func:`table_function`); the numeric
wrapper :meth:`AeroTable.evaluate` calls that same ``Function``.

References
----------
CasADi 3.6 documentation, sec. 4.8 "Interpolation" (``casadi.interpolant``).
de Boor, C., *A Practical Guide to Splines*, Springer, 1978 (B-spline interpolation).
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from os import PathLike
from types import MappingProxyType
from typing import Any, Literal

import casadi as ca
import numpy as np
import numpy.typing as npt

__all__ = [
    "AeroTable",
    "RangeReport",
    "RangeViolation",
    "read_tudat_table",
    "table_function",
    "INTERPOLATIONS",
    "OUT_OF_RANGE_MODES",
]

Expression = Any  # casadi.SX, casadi.MX, casadi.DM or float
Interpolation = Literal["linear", "smooth"]
OutOfRange = Literal["clamp", "error"]
INTERPOLATIONS: tuple[str, ...] = ("linear", "smooth")
OUT_OF_RANGE_MODES: tuple[str, ...] = ("clamp", "error")
_CASADI_METHOD = {"linear": "linear", "smooth": "bspline"}


@dataclass(frozen=True)
class RangeViolation:
    """One table edge crossed by a sampled trajectory.

    Attributes
    ----------
    axis : str
        Axis name (``"mach"``, ``"angle_of_attack"``, ...).
    bound : {"lower", "upper"}
        Which edge was crossed.
    limit : float
        Table edge value, in the axis' SI unit.
    extreme : float
        Most extreme value reached beyond the edge, same unit.
    count : int
        Number of samples beyond the edge.
    first_index : int
        Index of the first sample beyond the edge.
    first_time : float or None
        Time of that sample, [s], when times were given.
    """

    axis: str
    bound: Literal["lower", "upper"]
    limit: float
    extreme: float
    count: int
    first_index: int
    first_time: float | None

    def message(self, mode: str) -> str:
        """Human-readable warning text for this violation."""
        where = (
            f"t = {self.first_time:.6g} s" if self.first_time is not None
            else f"sample {self.first_index}"
        )
        action = "evaluated at the table edge (clamped)" if mode == "clamp" else "not allowed"
        word = "below" if self.bound == "lower" else "above"
        return (
            f"aerodynamic table: {self.axis} {word} the table {self.bound} limit "
            f"{self.limit:.6g} from {where} ({self.count} samples, extreme "
            f"{self.extreme:.6g}); {action}"
        )


@dataclass(frozen=True)
class RangeReport:
    """Result of :meth:`AeroTable.check_range` on sampled inputs.

    Attributes
    ----------
    out_of_range : str
        The table's declared mode, ``"clamp"`` or ``"error"``.
    violations : tuple of RangeViolation
        Empty when every sample lies inside the table.
    """

    out_of_range: str
    violations: tuple[RangeViolation, ...] = ()

    @property
    def in_range(self) -> bool:
        """True when no sample left the table."""
        return not self.violations

    @property
    def warnings(self) -> list[str]:
        """One message per violated edge (empty when in range)."""
        return [v.message(self.out_of_range) for v in self.violations]


def _fingerprint(*parts: Any) -> str:
    digest = hashlib.sha256()
    for part in parts:
        if isinstance(part, np.ndarray):
            digest.update(str(part.shape).encode())
            digest.update(np.ascontiguousarray(part, dtype=float).tobytes())
        else:
            digest.update(repr(part).encode())
        digest.update(b"|")
    return digest.hexdigest()


@dataclass(frozen=True, eq=False)
class AeroTable:
    """Nondimensional coefficients tabulated over named axes.

    Parameters
    ----------
    axes : sequence of str
        Axis names in table order, e.g. ``("mach", "angle_of_attack")``. Angles are in
        radians, Mach number is nondimensional.
    grids : sequence of array_like
        One 1-D grid per axis, strictly increasing, finite, at least two nodes
        (four for ``interpolation="smooth"``), in the axis' SI unit.
    coefficients : mapping of str to array_like
        Coefficient name to values of shape ``tuple(len(g) for g in grids)``; index
        ``[i, j]`` is the value at ``(grids[0][i], grids[1][j])``. Finite.
    interpolation : {"linear", "smooth"}
        See the module docstring.
    out_of_range : {"clamp", "error"}
        See the module docstring.
    description : str
        Free text: provenance of the numbers.

    Raises
    ------
    ValueError
        On a non-increasing or non-finite grid (naming the axis), inconsistent shapes
        or non-finite values (naming the coefficient), or an unknown mode.

    Notes
    -----
    The instance is immutable (arrays are read-only copies). Equality and hashing use
    a fingerprint of the axes, grids, values and modes, so equal tables share one cached
    CasADi ``Function``.
    """

    axes: tuple[str, ...]
    grids: tuple[np.ndarray, ...]
    coefficients: Mapping[str, np.ndarray]
    interpolation: Interpolation = "linear"
    out_of_range: OutOfRange = "clamp"
    description: str = ""
    _key: str = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        axes = tuple(str(a) for a in self.axes)
        if len(axes) == 0:
            raise ValueError("axes: at least one axis is required, got none")
        if len(set(axes)) != len(axes):
            raise ValueError(f"axes: names must be unique, got {axes}")
        if self.interpolation not in INTERPOLATIONS:
            raise ValueError(
                f"interpolation: got {self.interpolation!r}, allowed {INTERPOLATIONS}"
            )
        if self.out_of_range not in OUT_OF_RANGE_MODES:
            raise ValueError(
                f"out_of_range: got {self.out_of_range!r}, allowed {OUT_OF_RANGE_MODES}"
            )
        if len(self.grids) != len(axes):
            raise ValueError(
                f"grids: {len(self.grids)} grids given for {len(axes)} axes {axes}"
            )
        min_nodes = 4 if self.interpolation == "smooth" else 2
        grids = []
        for name, grid in zip(axes, self.grids, strict=True):
            g = np.array(grid, dtype=float).reshape(-1)
            if g.size < min_nodes:
                raise ValueError(
                    f"grid of axis {name!r}: {g.size} nodes, at least {min_nodes} needed "
                    f"for interpolation={self.interpolation!r}"
                )
            if not np.all(np.isfinite(g)):
                raise ValueError(f"grid of axis {name!r}: non-finite node in {g.tolist()}")
            steps = np.diff(g)
            if np.any(steps <= 0.0):
                k = int(np.argmax(steps <= 0.0))
                raise ValueError(
                    f"grid of axis {name!r} must be strictly increasing: node {k + 1} "
                    f"({g[k + 1]!r}) does not exceed node {k} ({g[k]!r})"
                )
            g.setflags(write=False)
            grids.append(g)
        shape = tuple(g.size for g in grids)
        if len(self.coefficients) == 0:
            raise ValueError("coefficients: at least one coefficient is required, got none")
        values: dict[str, np.ndarray] = {}
        for cname, raw in self.coefficients.items():
            v = np.array(raw, dtype=float)
            if v.shape != shape:
                raise ValueError(
                    f"coefficient {cname!r}: shape {v.shape} does not match the grid shape "
                    f"{shape} of axes {axes}"
                )
            if not np.all(np.isfinite(v)):
                raise ValueError(f"coefficient {cname!r}: contains non-finite values")
            v.setflags(write=False)
            values[str(cname)] = v
        object.__setattr__(self, "axes", axes)
        object.__setattr__(self, "grids", tuple(grids))
        object.__setattr__(self, "coefficients", MappingProxyType(values))
        key = _fingerprint(
            axes, *grids, tuple(values), *values.values(), self.interpolation, self.out_of_range
        )
        object.__setattr__(self, "_key", key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, AeroTable) and other._key == self._key

    def __hash__(self) -> int:
        return hash(self._key)

    # ------------------------------------------------------------------ structure
    @property
    def coefficient_names(self) -> tuple[str, ...]:
        """Names of the tabulated coefficients, in table order."""
        return tuple(self.coefficients)

    @property
    def limits(self) -> dict[str, tuple[float, float]]:
        """Declared range ``{axis: (lower, upper)}`` of every axis, in SI units."""
        return {a: (float(g[0]), float(g[-1])) for a, g in zip(self.axes, self.grids, strict=True)}

    def with_options(
        self,
        interpolation: Interpolation | None = None,
        out_of_range: OutOfRange | None = None,
    ) -> AeroTable:
        """Copy of the table with another interpolation and/or out-of-range mode."""
        return replace(
            self,
            interpolation=self.interpolation if interpolation is None else interpolation,
            out_of_range=self.out_of_range if out_of_range is None else out_of_range,
        )

    # ------------------------------------------------------------------ expressions
    def _check_inputs(self, inputs: Sequence[Any]) -> None:
        if len(inputs) != len(self.axes):
            raise ValueError(
                f"inputs: {len(inputs)} values given, the table needs one per axis {self.axes}"
            )

    def expressions(
        self,
        *inputs: Expression,
        scale: Mapping[str, Expression] | None = None,
    ) -> dict[str, Expression]:
        """CasADi expressions of every coefficient at the given axis values.

        Parameters
        ----------
        *inputs : casadi.SX, casadi.MX or float
            One scalar per axis, in the order of :attr:`axes` and in SI units (for the
            Hermes table: Mach number [-], angle of attack [rad]).
        scale : mapping of str to casadi.SX, casadi.MX or float, optional
            Multiplier per coefficient name (e.g. ``{"CL": 1 + 0.05 * p}`` to disperse
            lift in Monte Carlo runs); symbolic parameters are allowed. Names must be
            coefficients of the table.

        Returns
        -------
        dict of str to expression
            ``{name: scale[name] * C_name(clamp(inputs))}``.

        Notes
        -----
        The interpolant is evaluated on the inputs clamped to the table limits,

        .. math:: C(x) = C_{table}\\big(\\min(\\max(x, x_{lo}), x_{hi})\\big),

        see the module docstring for what ``out_of_range`` asks of the caller.
        """
        self._check_inputs(inputs)
        scale = {} if scale is None else dict(scale)
        unknown = set(scale) - set(self.coefficients)
        if unknown:
            raise ValueError(
                f"scale: unknown coefficient(s) {sorted(unknown)}, "
                f"allowed {list(self.coefficients)}"
            )
        outputs = table_function(self)(*inputs)
        if len(self.coefficients) == 1:
            outputs = (outputs,)
        return {
            name: (out * scale[name] if name in scale else out)
            for name, out in zip(self.coefficients, outputs, strict=True)
        }

    def evaluate(
        self,
        *inputs: npt.ArrayLike,
        scale: Mapping[str, float] | None = None,
    ) -> dict[str, np.ndarray]:
        """Numeric coefficients at the given axis values (broadcast arrays).

        Parameters
        ----------
        *inputs : array_like
            One array per axis, in the order of :attr:`axes`, SI units; broadcast together.
        scale : mapping of str to float, optional
            Multiplier per coefficient name.

        Returns
        -------
        dict of str to numpy.ndarray
            Coefficient arrays of the broadcast shape (0-d for scalar inputs).

        Notes
        -----
        Calls the cached ``casadi.Function`` of :func:`table_function` (clamped inputs):
        no NumPy copy of the interpolation. Use :meth:`check_range` to learn whether the
        inputs left the table.
        """
        self._check_inputs(inputs)
        arrays = np.broadcast_arrays(*[np.asarray(x, dtype=float) for x in inputs])
        shape = arrays[0].shape
        flat = [a.reshape(1, -1) for a in arrays]
        fun = table_function(self)
        if flat[0].size == 0:
            return {n: np.zeros(shape) for n in self.coefficients}
        outputs = fun(*flat)
        if len(self.coefficients) == 1:
            outputs = (outputs,)
        scale = {} if scale is None else dict(scale)
        unknown = set(scale) - set(self.coefficients)
        if unknown:
            raise ValueError(
                f"scale: unknown coefficient(s) {sorted(unknown)}, "
                f"allowed {list(self.coefficients)}"
            )
        return {
            name: np.asarray(out, dtype=float).reshape(shape) * float(scale.get(name, 1.0))
            for name, out in zip(self.coefficients, outputs, strict=True)
        }

    # ------------------------------------------------------------------ range checks
    def limit_expressions(self, *inputs: Expression) -> list[Expression]:
        """Expressions positive inside the table, one per table edge.

        Parameters
        ----------
        *inputs : casadi.SX, casadi.MX or float
            One scalar per axis, order of :attr:`axes`, SI units.

        Returns
        -------
        list of expression
            ``[x_0 - lo_0, hi_0 - x_0, x_1 - lo_1, hi_1 - x_1, ...]``; names in
            :meth:`limit_names`. With ``out_of_range="error"`` the simulator stops when
            one of them crosses zero (root-finding event); an optimiser constrains them
            to be >= 0.
        """
        self._check_inputs(inputs)
        out: list[Expression] = []
        for x, g in zip(inputs, self.grids, strict=True):
            out.append(x - float(g[0]))
            out.append(float(g[-1]) - x)
        return out

    def limit_names(self) -> list[str]:
        """Names of the :meth:`limit_expressions`, e.g. ``"mach >= 0.3"``."""
        names: list[str] = []
        for a, g in zip(self.axes, self.grids, strict=True):
            names.append(f"{a} >= {float(g[0]):.12g}")
            names.append(f"{a} <= {float(g[-1]):.12g}")
        return names

    def check_range(
        self,
        *inputs: npt.ArrayLike,
        time: npt.ArrayLike | None = None,
    ) -> RangeReport:
        """Check sampled inputs (a trajectory) against the table limits.

        Parameters
        ----------
        *inputs : array_like
            One 1-D array per axis (order of :attr:`axes`, SI units), same length.
        time : array_like, optional
            Sample times, [s], for the messages.

        Returns
        -------
        RangeReport
            The violated edges; ``report.warnings`` are the messages the simulator
            records for ``out_of_range="clamp"`` (for ``"error"`` the run should already
            have stopped at the edge event).
        """
        self._check_inputs(inputs)
        arrays = [np.asarray(x, dtype=float).reshape(-1) for x in inputs]
        n = arrays[0].size
        for a, x in zip(self.axes, arrays, strict=True):
            if x.size != n:
                raise ValueError(f"check_range: {a} has {x.size} samples, expected {n}")
        t = None if time is None else np.asarray(time, dtype=float).reshape(-1)
        if t is not None and t.size != n:
            raise ValueError(f"time: {t.size} samples, expected {n}")
        violations: list[RangeViolation] = []
        for a, x, g in zip(self.axes, arrays, self.grids, strict=True):
            for bound, mask, limit in (
                ("lower", x < g[0], float(g[0])),
                ("upper", x > g[-1], float(g[-1])),
            ):
                if np.any(mask):
                    idx = int(np.argmax(mask))
                    extreme = float(np.min(x[mask]) if bound == "lower" else np.max(x[mask]))
                    violations.append(
                        RangeViolation(
                            axis=a,
                            bound=bound,  # type: ignore[arg-type]
                            limit=limit,
                            extreme=extreme,
                            count=int(np.count_nonzero(mask)),
                            first_index=idx,
                            first_time=None if t is None else float(t[idx]),
                        )
                    )
        return RangeReport(out_of_range=self.out_of_range, violations=tuple(violations))

    # ------------------------------------------------------------------ loading
    @classmethod
    def from_tudat_files(
        cls,
        files: Mapping[str, str | PathLike[str]],
        interpolation: Interpolation = "linear",
        out_of_range: OutOfRange = "clamp",
        description: str = "",
    ) -> AeroTable:
        """Table on axes ``("mach", "angle_of_attack")`` from tudat 2-D ``.dat`` files.

        Parameters
        ----------
        files : mapping of str to path
            Coefficient name to file, e.g. ``{"CL": ".../tudat_STS_CL.dat", "CD": ...}``.
            All files must share the same grids.
        interpolation, out_of_range, description
            As for :class:`AeroTable`.

        Returns
        -------
        AeroTable
            Axes ``("mach", "angle_of_attack")``, angle in rad.

        See Also
        --------
        read_tudat_table : the file format.
        """
        alpha_ref = mach_ref = None
        values: dict[str, np.ndarray] = {}
        for name, path in files.items():
            alpha, mach, block = read_tudat_table(path)
            if alpha_ref is None:
                alpha_ref, mach_ref = alpha, mach
            elif not (np.array_equal(alpha, alpha_ref) and np.array_equal(mach, mach_ref)):
                raise ValueError(f"files: grids of {name!r} ({path}) differ from the first file")
            values[name] = block.T  # rows = Mach after transposition
        if alpha_ref is None or mach_ref is None:
            raise ValueError("files: at least one coefficient file is required")
        return cls(
            axes=("mach", "angle_of_attack"),
            grids=(mach_ref, alpha_ref),
            coefficients=values,
            interpolation=interpolation,
            out_of_range=out_of_range,
            description=description,
        )


def read_tudat_table(path: str | PathLike[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a tudat two-variable coefficient file (``STS_CL.dat`` format).

    Parameters
    ----------
    path : path
        File: line 1 the number of independent variables (must be 2); line 2 the first
        grid (angle of attack, [rad]); line 3 the second grid (Mach number); then a
        block with one row per first-grid node and one column per second-grid node.

    Returns
    -------
    angle_of_attack : numpy.ndarray
        First grid, [rad].
    mach : numpy.ndarray
        Second grid, [-].
    values : numpy.ndarray
        Shape ``(len(angle_of_attack), len(mach))``.

    References
    ----------
    tudat-team/tudatpy-examples, ``propagation/input/STS_CL.dat`` (2021), read by
    tudat's ``MultiArrayFileReader``.
    """
    with open(path, encoding="utf-8") as handle:
        lines = [ln.strip() for ln in handle if ln.strip()]
    if len(lines) < 4:
        raise ValueError(f"tudat table {path}: expected >= 4 non-empty lines, got {len(lines)}")
    if int(float(lines[0])) != 2:
        raise ValueError(f"tudat table {path}: expected 2 independent variables, got {lines[0]}")
    first = np.array(lines[1].split(), dtype=float)
    second = np.array(lines[2].split(), dtype=float)
    block = np.array([ln.split() for ln in lines[3:]], dtype=float)
    if block.shape != (first.size, second.size):
        raise ValueError(
            f"tudat table {path}: block shape {block.shape}, expected "
            f"({first.size}, {second.size}) from the grids"
        )
    return first, second, block


@lru_cache(maxsize=64)
def table_function(table: AeroTable) -> ca.Function:
    """Cached ``casadi.Function`` of a table: axis values in, coefficients out.

    Parameters
    ----------
    table : AeroTable
        The table (hashable by content).

    Returns
    -------
    casadi.Function
        Inputs: one scalar per axis (named after the axes, SI units); outputs: one
        scalar per coefficient (named after them), evaluated on clamped inputs.
        Accepts row vectors of samples (CasADi maps the call automatically).
    """
    symbols = [ca.SX.sym(a) for a in table.axes]
    clamped = [
        ca.fmin(ca.fmax(s, float(g[0])), float(g[-1]))
        for s, g in zip(symbols, table.grids, strict=True)
    ]
    point = ca.vertcat(*clamped)
    method = _CASADI_METHOD[table.interpolation]
    grid_lists = [g.tolist() for g in table.grids]
    outputs = []
    for name, values in table.coefficients.items():
        safe = "".join(c if c.isalnum() else "_" for c in name)
        interp = ca.interpolant(f"aero_{safe}", method, grid_lists, values.ravel(order="F"))
        outputs.append(interp(point))
    return ca.Function(
        "aero_table",
        symbols,
        outputs,
        list(table.axes),
        list(table.coefficients),
    )
