"""Open-loop guidance laws for point-mass flight: angle of attack, bank angle, constants.

Each law is a :class:`~spaceflight.guidance.base.Law`: it maps the flight conditions (a
dict of CasADi expressions: ``time``, ``mach``, ``speed``, ``specific_energy``, ...) and
its own named parameters to commands, and declares those parameters
(:meth:`parameter_layout`: unit, bounds, scale, nominal value) by their key path relative
to its case-file section, so targeting and dispersions can free any of them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import casadi as ca
import numpy as np

from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.guidance.base import LawEvent

Expression = Any
_DEG = math.pi / 180.0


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
    key: str = "guidance.angle_of_attack"
    controls: tuple[str, ...] = ("angle_of_attack",)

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

    def parameter_layout(self) -> Layout:
        """Tunable parameters: ``offset`` [rad] (bounds +-10 deg), ``scale`` [-]
        (0.7-1.3) and each table value ``angle_of_attack[i]`` [rad] (0-45 deg), so a case
        may free any node of the table."""
        nodes = [
            Variable(f"angle_of_attack[{i}]", "rad", 5 * _DEG, 0.0, 45 * _DEG, a)
            for i, a in enumerate(self.angle_of_attack)
        ]
        return Layout(
            [
                Variable("offset", "rad", 2 * _DEG, -10 * _DEG, 10 * _DEG, self.offset),
                Variable("scale", "1", 0.05, 0.7, 1.3, self.scale),
                *nodes,
            ]
        )

    def command(
        self, cond: Mapping[str, Expression], g: Mapping[str, Expression]
    ) -> dict[str, Expression]:
        """Angle-of-attack command, [rad] (piecewise linear in Mach between the nodes)."""
        mach = ca.fmin(ca.fmax(cond["mach"], self.mach[0]), self.mach[-1])
        nodes = ca.vertcat(*[g[f"angle_of_attack[{i}]"] for i in range(len(self.mach))])
        alpha = g["scale"] * ca.pw_lin(mach, ca.DM(list(self.mach)), nodes) + g["offset"]
        return {"angle_of_attack": alpha}


BankVariable = Literal["time", "speed", "specific_energy"]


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

    def reference_heading(self, cond: Mapping[str, Expression]) -> Expression:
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

    def event(self, cond: Mapping[str, Expression], bank_sign: Expression) -> Expression:
        """Reversal event function (flip the bank sign when it falls through zero)."""
        err = cond["heading"] - self.reference_heading(cond)
        err = ca.atan2(ca.sin(err), ca.cos(err))
        return self.deadband - bank_sign * err


@dataclass(frozen=True)
class BankLaw:
    """Bank angle constant, or linear between two values in time, speed or energy.

    .. math::

        \\sigma = s\\,[\\sigma_0 + (\\sigma_1 - \\sigma_0)\\,
        \\mathrm{clip}((x - x_0)/(x_1 - x_0), 0, 1)]

    where :math:`x` is the declared variable and :math:`s = \\pm 1` the reversal sign,
    a discrete mode (``bank_sign``, initially +1) flipped by the optional
    :class:`BankReversal` event. A constant law has :math:`\\sigma_0 = \\sigma_1`.

    Parameters
    ----------
    start_value, end_value : float
        :math:`\\sigma_0, \\sigma_1`, [rad].
    variable : {"time", "speed", "specific_energy"}
        The independent variable :math:`x` ([s], [m/s] or [J/kg]).
    start, end : float
        :math:`x_0, x_1` in the variable's SI unit; ``end`` must differ from ``start``.
    reversal : BankReversal, optional
        Reversal logic; without it the sign stays +1.
    """

    start_value: float
    end_value: float
    variable: BankVariable = "time"
    start: float = 0.0
    end: float = 1.0
    reversal: BankReversal | None = None
    key: str = "guidance.bank"
    controls: tuple[str, ...] = ("bank_angle",)

    def __post_init__(self) -> None:
        if self.variable not in ("time", "speed", "specific_energy"):
            raise ValueError(
                f"bank law variable {self.variable!r}: allowed 'time', 'speed', 'specific_energy'"
            )
        if self.end == self.start:
            raise ValueError(
                f"bank law: start and end of {self.variable} must differ, both {self.start}"
            )

    @property
    def modes(self) -> dict[str, float]:
        """The discrete mode ``bank_sign`` (+1 or -1) and its initial value."""
        return {"bank_sign": 1.0}

    def parameter_layout(self) -> Layout:
        """Tunable parameters ``start_value`` and ``end_value`` [rad], bounds 0-110 deg."""
        return Layout(
            Variable(name, "rad", 10 * _DEG, 0.0, 110 * _DEG, value)
            for name, value in (("start_value", self.start_value), ("end_value", self.end_value))
        )

    def command(
        self, cond: Mapping[str, Expression], g: Mapping[str, Expression]
    ) -> dict[str, Expression]:
        """Bank-angle command, [rad] (positive: lift to the right of the velocity)."""
        x = cond[self.variable]
        frac = ca.fmin(ca.fmax((x - self.start) / (self.end - self.start), 0.0), 1.0)
        value = g["start_value"] + (g["end_value"] - g["start_value"]) * frac
        return {"bank_angle": cond["bank_sign"] * value}

    def events(self, cond: Mapping[str, Expression], g: Mapping[str, Expression]) -> list[LawEvent]:
        """The bank-reversal event, when the law has a :class:`BankReversal`."""
        if self.reversal is None:
            return []
        return [
            LawEvent("bank_reversal", self.reversal.event(cond, cond["bank_sign"]), "bank_sign")
        ]


@dataclass(frozen=True)
class ConstantCommand:
    """A constant command that is a tunable parameter: :math:`u = c`.

    Used for a fixed angle of attack (a rocket's zero-lift gravity turn), a fixed bank
    angle or a throttle setting.

    Parameters
    ----------
    key : str
        Case-file key of the section holding the value (``vehicle.propulsion``).
    control : str
        The control set (``throttle``).
    parameter : str
        The value's key in that section (``throttle``), its parameter name.
    value : float
        Nominal value, SI.
    unit : str
        SI unit of the value (``"rad"``, ``"1"``).
    lower, upper : float
        Declared bounds.
    """

    key: str
    control: str
    parameter: str
    value: float
    unit: str = "1"
    lower: float = -math.inf
    upper: float = math.inf

    @property
    def controls(self) -> tuple[str, ...]:
        """The control set."""
        return (self.control,)

    def parameter_layout(self) -> Layout:
        """The one parameter, nominal :attr:`value`."""
        scale = max(abs(self.value), 1e-2)
        return Layout(
            [Variable(self.parameter, self.unit, scale, self.lower, self.upper, self.value)]
        )

    def command(
        self, cond: Mapping[str, Expression], g: Mapping[str, Expression]
    ) -> dict[str, Expression]:
        """``{control: c}``."""
        return {self.control: g[self.parameter]}
