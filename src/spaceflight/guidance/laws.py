"""Open-loop guidance laws for point-mass flight: angle of attack and bank angle.

Each law maps the flight conditions (a dict of CasADi expressions: ``time``, ``mach``,
``speed``, ``specific_energy``, ...) and its own named parameters to a command. Laws
declare their tunable parameters (:meth:`parameters`) so that the targeting NLP can
free them; the simulator passes their nominal values in the parameter vector.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca
import numpy as np

Expression = Any


@dataclass(frozen=True)
class MachSchedule:
    """Angle of attack interpolated linearly in Mach from a table (re-entry study,
    Table 5), with a tunable offset and scale.

    .. math:: \\alpha = k\\,\\alpha_{tab}(\\min(\\max(M, M_0), M_n)) + \\Delta\\alpha

    The table values are parameters too (``aoa_node_<i>``), so targeting may free them.

    Outside the table's Mach range the end values are held (documented behaviour of the
    schedule; the table's ends are flat in the study).

    Parameters
    ----------
    mach : tuple of float
        Strictly increasing Mach numbers.
    angle_of_attack : tuple of float
        Angle of attack at each Mach number, [rad].
    offset : float
        Nominal :math:`\\Delta\\alpha`, [rad].
    scale : float
        Nominal :math:`k`, [-].
    """

    mach: tuple[float, ...]
    angle_of_attack: tuple[float, ...]
    offset: float = 0.0
    scale: float = 1.0

    def __post_init__(self) -> None:
        m = np.asarray(self.mach, dtype=float)
        if m.size < 2 or m.size != len(self.angle_of_attack):
            raise ValueError(
                f"angle-of-attack schedule: need >= 2 Mach points and as many angles, got "
                f"{m.size} Mach and {len(self.angle_of_attack)} angles"
            )
        if not np.all(np.diff(m) > 0):
            raise ValueError(
                f"angle-of-attack schedule: Mach values must be strictly increasing, got {list(m)}"
            )

    def parameters(self) -> dict[str, float]:
        """Tunable parameters and their nominal values: the offset, the scale, and each
        table value ``aoa_node_<i>`` [rad] (so a case may free any node of the table)."""
        nodes = {f"aoa_node_{i}": a for i, a in enumerate(self.angle_of_attack)}
        return {"aoa_offset": self.offset, "aoa_scale": self.scale} | nodes

    def command(self, cond: dict[str, Expression], g: dict[str, Expression]) -> Expression:
        """Angle-of-attack command, [rad] (piecewise linear in Mach between the nodes)."""
        mach = ca.fmin(ca.fmax(cond["mach"], self.mach[0]), self.mach[-1])
        nodes = ca.vertcat(*[g[f"aoa_node_{i}"] for i in range(len(self.mach))])
        return g["aoa_scale"] * ca.pw_lin(mach, ca.DM(list(self.mach)), nodes) + g["aoa_offset"]


BankVariable = Literal["time", "speed", "specific_energy"]


@dataclass(frozen=True)
class BankLaw:
    """Bank angle constant, or linear between two values in time, speed or energy.

    .. math::

        \\sigma = s\\,[\\sigma_0 + (\\sigma_1 - \\sigma_0)\\,
        \\mathrm{clip}((x - x_0)/(x_1 - x_0), 0, 1)]

    where :math:`x` is the declared variable and :math:`s = \\pm 1` the reversal sign.
    A constant law has :math:`\\sigma_0 = \\sigma_1`.

    Parameters
    ----------
    start_value, end_value : float
        :math:`\\sigma_0, \\sigma_1`, [rad].
    variable : {"time", "speed", "specific_energy"}
        The independent variable :math:`x` ([s], [m/s] or [J/kg]).
    start, end : float
        :math:`x_0, x_1` in the variable's SI unit; ``end`` must differ from ``start``.
    """

    start_value: float
    end_value: float
    variable: BankVariable = "time"
    start: float = 0.0
    end: float = 1.0

    def __post_init__(self) -> None:
        if self.variable not in ("time", "speed", "specific_energy"):
            raise ValueError(
                f"bank law variable {self.variable!r}: allowed 'time', 'speed', 'specific_energy'"
            )
        if self.end == self.start:
            raise ValueError(
                f"bank law: start and end of {self.variable} must differ, both {self.start}"
            )

    def parameters(self) -> dict[str, float]:
        """Tunable parameters and their nominal values (the reversal sign is separate)."""
        return {"bank_start": self.start_value, "bank_end": self.end_value}

    def command(self, cond: dict[str, Expression], g: dict[str, Expression]) -> Expression:
        """Bank-angle command, [rad] (positive: lift to the right of the velocity)."""
        x = cond[self.variable]
        frac = ca.fmin(ca.fmax((x - self.start) / (self.end - self.start), 0.0), 1.0)
        return g["bank_sign"] * (g["bank_start"] + (g["bank_end"] - g["bank_start"]) * frac)


@dataclass(frozen=True)
class BankReversal:
    """Bank reversals that keep the heading within a deadband of a reference.

    The reference is either a fixed heading or the great-circle bearing to a target
    point. When the heading error grows beyond the deadband in the direction the
    current bank turns the vehicle, the bank sign is reversed (the classic Shuttle
    lateral logic, Harpold & Graves, "Shuttle entry guidance", J. Astronaut. Sci. 27,
    1979).

    The event function (zero at a reversal, falling through zero) is

    .. math:: e = \\Delta\\chi_{db} - s\\,\\mathrm{wrap}(\\chi - \\chi_{ref})
    """

    deadband: float
    heading: float | None = None
    target_latitude: float | None = None
    target_longitude: float | None = None

    def __post_init__(self) -> None:
        if not self.deadband > 0:
            raise ValueError(f"bank reversal deadband must be > 0 rad, got {self.deadband}")
        has_target = self.target_latitude is not None and self.target_longitude is not None
        if (self.heading is None) == (not has_target):
            raise ValueError(
                "bank reversal: give either a heading or a target latitude and longitude"
            )

    def reference_heading(self, cond: dict[str, Expression]) -> Expression:
        """Reference heading, [rad]: fixed, or the initial great-circle course to the
        target (Vallado 2013, eq. 11-?; any spherical-trigonometry text)."""
        if self.heading is not None:
            return self.heading
        lat, lon = cond["latitude"], cond["longitude"]
        lat_t, dlon = self.target_latitude, self.target_longitude - lon
        return ca.atan2(
            ca.sin(dlon) * ca.cos(lat_t),
            ca.cos(lat) * ca.sin(lat_t) - ca.sin(lat) * ca.cos(lat_t) * ca.cos(dlon),
        )

    def event(self, cond: dict[str, Expression], g: dict[str, Expression]) -> Expression:
        """Reversal event function (flip the bank sign when it falls through zero)."""
        err = cond["heading"] - self.reference_heading(cond)
        err = ca.atan2(ca.sin(err), ca.cos(err))
        return self.deadband - g["bank_sign"] * err
