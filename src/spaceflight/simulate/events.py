"""Event specifications and their location by root finding inside an accepted step."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import casadi as ca
import numpy as np

from spaceflight._numerics import bracketed_root

EventAction = Literal["stop", "record", "failure", "flip", "goto"]


@dataclass(frozen=True)
class EventSpec:
    """One scalar event function watched during integration.

    Parameters
    ----------
    name : str
        Event name as reported in the summary (``"target_reached"``).
    direction : {-1, 0, 1}
        Crossing direction that triggers: -1 from positive to negative, +1 from
        negative to positive, 0 either.
    action : {"stop", "record", "failure", "flip"}
        ``stop`` ends the run normally, ``record`` notes the time and goes on,
        ``failure`` ends the run as a physics failure with ``message``, ``flip``
        multiplies parameter ``flip_index`` by -1 (bank reversal) and goes on, ``goto``
        ends the integration like ``stop``; the mission layer then applies the event's
        state jump and continues in phase ``target`` (:mod:`spaceflight.simulate.mission`).
    arm_margin : float, optional
        When set, the event is armed only after its function has been below
        ``-arm_margin`` (skip-out: the vehicle must first have entered the atmosphere).
    flip_index : int, optional
        Parameter index flipped by a ``flip`` action.
    message : str
        Failure cause reported with the time.
    target : str, optional
        Phase that a ``goto`` event switches to.
    """

    name: str
    direction: int = -1
    action: EventAction = "stop"
    arm_margin: float | None = None
    flip_index: int | None = None
    message: str = ""
    target: str | None = None


def locate(
    single_step: ca.Function,
    events: ca.Function,
    index: int,
    t_a: float,
    x_a: np.ndarray,
    p: np.ndarray,
    h_max: float,
    time_tolerance: float = 1e-6,
) -> tuple[float, np.ndarray]:
    """Locate an event crossing inside the step ``[t_a, t_a + h_max]``.

    The event function is evaluated along the integrator's own 5th-order step from
    the accepted point ``(t_a, x_a)`` and its root found by the Illinois method
    (:func:`spaceflight._numerics.bracketed_root`) to ``time_tolerance`` [s] (1
    microsecond by default, well inside the 1 ms required).

    Parameters
    ----------
    single_step : casadi.Function
        ``single(t, x, p, h) -> x(t + h)`` (one dopri5 step of size h).
    events : casadi.Function
        ``events(t, x, p) -> e``.
    index : int
        Row of the event function that crosses.
    t_a : float
        Time of the accepted point before the crossing, [s].
    x_a : numpy.ndarray
        State there.
    p : numpy.ndarray
        Parameter vector.
    h_max : float
        Length of the step that contains the crossing, [s].
    time_tolerance : float
        Root tolerance, [s].

    Returns
    -------
    t_event : float
        Event time, [s].
    x_event : numpy.ndarray
        State at the event.
    """

    def value(h: float) -> float:
        x = single_step(t_a, x_a, p, h)
        return float(events(t_a + h, x, p)[index])

    f_b = value(h_max)
    f_a = value(0.0)
    if f_a == 0.0:
        h = 0.0
    elif np.sign(f_a) == np.sign(f_b):  # crossing at the very end of the step
        h = h_max
    else:
        h = bracketed_root(value, 0.0, h_max, xtol=time_tolerance)
    x_event = np.asarray(single_step(t_a, x_a, p, h)).ravel()
    return t_a + h, x_event
