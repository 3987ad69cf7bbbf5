"""State jumps of the one phase loop: what a ``goto`` event (or a spawned body) does to
the state, by state name, for every kind of flight.

:func:`apply_jump` applies a :class:`~spaceflight.mission.phases.JumpSpec`: ``drop_mass``
and ``mass`` on the state ``mass``, ``set`` on any named state, ``delta_v`` (an impulse
along ``direction``) on the velocity (:func:`apply_impulse`: the Cartesian ``vx_F,
vy_F, vz_F`` of a frame F, or the spherical ``speed``, ``flight_path_angle``,
``heading``). :func:`check_jump` checks the names before the flight;
:func:`carry_state` carries a state into a phase with another layout. Used by
:mod:`spaceflight.simulate.phased` (which re-exports them).
"""

from __future__ import annotations

import numpy as np

from spaceflight.dynamics.layout import Layout
from spaceflight.mission.phases import JumpSpec
from spaceflight.mission.quantity import FieldError

__all__ = ["apply_impulse", "apply_jump", "carry_state", "check_jump", "velocity_states"]


def carry_state(before: Layout, x: np.ndarray, after: Layout) -> np.ndarray:
    """The state entering a phase whose layout is ``after`` from ``x`` in ``before``.

    The same layout: ``x`` unchanged. Otherwise by state name (a 6-DoF launcher's
    burning phase carries its nozzle servo, a coasting one its RCS torques): a component
    ``after`` shares with ``before`` keeps its value, a new one starts at 0 (a new
    controller's integrals and held commands; held commands are sampled at the phase's
    start).
    """
    if tuple(before.names) == tuple(after.names):
        return x
    named = dict(zip(before.names, np.asarray(x, dtype=float), strict=True))
    return np.array([named.get(n, 0.0) for n in after.names], dtype=float)


def apply_jump(
    jump: JumpSpec | None, state: Layout, x: np.ndarray, t: float, key: str
) -> np.ndarray:
    """The state after a jump (a ``goto`` event's, or a spawned body's), by state name.

    .. math::

        m^+ = m^- - \\Delta m \\;(\\texttt{drop\\_mass}), \\quad m^+ = m_{set}
        \\;(\\texttt{mass}), \\quad x_i^+ = v_i \\;(\\texttt{set} = \\{x_i = v_i\\}),
        \\quad \\mathbf v^+ = \\mathbf v^- \\pm \\Delta v\\,
        \\frac{\\mathbf v^-}{|\\mathbf v^-|} \\;(\\texttt{delta\\_v})

    The impulse is applied last, ``+`` prograde and ``-`` retrograde, to the velocity
    the state carries (:func:`apply_impulse`): position, attitude and rates unchanged
    (an impulsive burn, Curtis 2014, Sec. 6.2).

    Parameters
    ----------
    jump : JumpSpec or None
    state : Layout
        The phase's state layout (names, SI units).
    x : numpy.ndarray
        State at the event, SI.
    t : float
        Event time, [s] (for messages).
    key : str
        Key path of the event (``phases[i].events[j]``).

    Returns
    -------
    numpy.ndarray
        The state the next phase begins with.

    Raises
    ------
    FieldError
        The jump names a state the dynamics do not have, or would leave no mass.
    """
    out = np.array(x, dtype=float, copy=True)
    if jump is None:
        return out
    if jump.drop_mass is not None or jump.mass is not None:
        k = _index(state, "mass", f"{key}.jump")
        if jump.drop_mass is not None:
            out[k] = x[k] - jump.drop_mass
            if not out[k] > 0.0:
                raise FieldError(
                    f"{key}.jump.drop_mass",
                    f"at t = {t:.3f} s dropping {jump.drop_mass:g} kg from {x[k]:g} kg leaves "
                    f"{out[k]:g} kg (must stay > 0 kg)",
                    jump.drop_mass,
                )
        if jump.mass is not None:
            out[k] = jump.mass
    for name, value in jump.set.items():
        out[_index(state, name, f"{key}.jump.set")] = value
    if jump.delta_v is not None:
        sign = 1.0 if jump.direction == "prograde" else -1.0
        out = apply_impulse(state, out, sign * jump.delta_v, t, f"{key}.jump.delta_v")
    return out


#: the velocity states an impulse acts on: Cartesian in a frame, or spherical
_CARTESIAN_FRAMES = ("E", "I")
_SPHERICAL = ("speed", "flight_path_angle", "heading")


def velocity_states(state: Layout, key: str) -> tuple[str, ...]:
    """The names of the velocity the state carries: ``(vx_F, vy_F, vz_F)`` for the
    Cartesian frame F (E or I), or the spherical ``(speed, flight_path_angle, heading)``.

    Raises
    ------
    FieldError
        At ``key`` when the state has no velocity (an attitude state).
    """
    for frame in _CARTESIAN_FRAMES:
        names = tuple(f"v{a}_{frame}" for a in "xyz")
        if all(n in state.names for n in names):
            return names
    if all(n in state.names for n in _SPHERICAL):
        return _SPHERICAL
    raise FieldError(
        key,
        "an impulse needs a velocity state (vx_E, vy_E, vz_E; vx_I ...; or speed, "
        f"flight_path_angle, heading); the state has {', '.join(state.names)}",
    )


def apply_impulse(state: Layout, x: np.ndarray, delta_v: float, t: float, key: str) -> np.ndarray:
    """The state after an impulse ``delta_v`` [m/s] along the unit velocity (negative:
    against it).

    .. math::

        \\mathbf v^+ = \\mathbf v^- + \\Delta v\\,\\hat{\\mathbf v}^-,
        \\qquad |\\mathbf v^+| = \\bigl|\\,|\\mathbf v^-| + \\Delta v\\,\\bigr|

    Cartesian states (``vx_F, vy_F, vz_F``): the vector sum in frame F (Earth-relative
    for the Earth-fixed states, inertial for the inertial ones; the impulse is the same
    vector in both, the frames differing by a position-dependent velocity only). A
    spherical state keeps its direction: ``speed`` becomes :math:`|v + \\Delta v|`; where
    a retrograde impulse exceeds the speed, the velocity reverses (flight-path angle
    :math:`-\\gamma`, heading :math:`\\chi + \\pi`).

    Parameters
    ----------
    state : Layout
        The state layout (names, SI).
    x : numpy.ndarray
        State before the impulse, SI.
    delta_v : float
        Signed impulse along the velocity, [m/s] (negative: retrograde).
    t : float
        Time, [s] (for messages).
    key : str
        Key path of the impulse (``...jump.delta_v``).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    FieldError
        The state has no velocity, or it is zero (no direction to burn along).
    """
    out = np.array(x, dtype=float, copy=True)
    names = velocity_states(state, key)
    if names == _SPHERICAL:
        k_v, k_g, k_h = (state.index(n) for n in names)
        speed = out[k_v]
        if not speed > 0.0:
            raise FieldError(key, f"at t = {t:.3f} s the speed is {speed:g} m/s: no direction")
        after = speed + delta_v
        if after < 0.0:
            out[k_g] = -out[k_g]
            out[k_h] = (out[k_h] + np.pi + np.pi) % (2.0 * np.pi) - np.pi
        out[k_v] = abs(after)
        return out
    idx = [state.index(n) for n in names]
    v = out[idx]
    speed = float(np.linalg.norm(v))
    if not speed > 0.0:
        raise FieldError(key, f"at t = {t:.3f} s the velocity is zero: no direction to burn")
    out[idx] = v + delta_v * v / speed
    return out


def _index(state: Layout, name: str, key: str) -> int:
    if name not in state.names:
        raise FieldError(
            f"{key}.{name}" if key.endswith(".set") else key,
            f"the state has no {name!r}; its states are {', '.join(state.names)}",
            name,
        )
    return state.index(name)


def check_jump(jump: JumpSpec, state: Layout, key: str) -> None:
    """The names a jump acts on exist in ``state`` (FieldError at ``key``...)."""
    if jump.drop_mass is not None or jump.mass is not None:
        _index(state, "mass", key)
    for s in jump.set:
        _index(state, s, f"{key}.set")
    if jump.delta_v is not None:
        velocity_states(state, f"{key}.delta_v")
