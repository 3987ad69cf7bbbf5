"""Close the loop: dynamics ``f(t, x, u, p)`` plus laws ``u = k(t, x, p)`` -> an OdeSystem.

The engine integrates ``xdot = F(t, x, P)`` with one parameter vector ``P``:

.. math:: P = [\\,p_{dyn};\\ p_{law,1};\\ \\dots;\\ p_{law,n};\\ m;\\ c\\,]

where :math:`p_{dyn}` are the dynamics' parameters, :math:`p_{law,i}` each law's
declared parameters under its key path (``guidance.bank.start_value``), :math:`m` the
phase's discrete modes (``bank_sign``) and :math:`c` the phase constants set when the
phase begins (``phase.start_time``, ``phase.start_mass``). :attr:`ClosedLoop.parameters`
is the layout of the *continuous* part that targeting, optimisation and dispersions may
free or vary by key path; the modes and constants are not in it (events flip the modes).

Controls that no law sets take the dynamics' nominal control values.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import casadi as ca
import numpy as np

from spaceflight.dynamics.base import ControlledDynamics
from spaceflight.dynamics.layout import Layout, Variable
from spaceflight.guidance.base import Law, law_events, law_modes
from spaceflight.simulate.engine import OdeSystem
from spaceflight.simulate.events import EventSpec

#: builds a phase's own events from the named context (signals, controls, outputs)
EventBuilder = Callable[[Mapping[str, Any]], Sequence[tuple[EventSpec, Any]]]


@dataclass(frozen=True, eq=False)
class ClosedLoop:
    """Dynamics with its laws, as the Functions the engine integrates.

    Attributes
    ----------
    dynamics : ControlledDynamics
    laws : tuple of Law
    parameters : Layout
        The continuous parameters (dynamics' names, then the laws' key paths).
    modes : Layout
        The discrete modes with their initial values.
    constants : Layout
        Phase constants (set by the mission layer when the phase begins).
    system : OdeSystem
        ``rhs/events/outputs(t, x, P)`` with ``P = [parameters; modes]``.
    controls : casadi.Function
        ``controls(t, x, P) -> u`` in the dynamics' control layout.
    """

    dynamics: ControlledDynamics
    laws: tuple[Law, ...]
    parameters: Layout
    modes: Layout
    constants: Layout
    system: OdeSystem
    controls: ca.Function

    @property
    def vector_layout(self) -> Layout:
        """Layout of the engine's parameter vector ``P`` (parameters, modes, constants)."""
        return self.parameters + self.modes + self.constants

    def nominal_vector(self, values: Mapping[str, float] | None = None) -> np.ndarray:
        """``P`` at nominal values, with ``values`` (key path -> SI) substituted."""
        layout = self.vector_layout
        p = layout.nominal
        for name, value in (values or {}).items():
            p[layout.index(name)] = float(value)
        return p


def close_loop(
    dynamics: ControlledDynamics,
    laws: Sequence[Law],
    events: EventBuilder | None = None,
    name: str = "phase",
    constants: Layout | None = None,
) -> ClosedLoop:
    """Compose ``dynamics`` with ``laws`` into the engine's ``(t, x, P)`` Functions.

    Parameters
    ----------
    dynamics : ControlledDynamics
    laws : sequence of Law
        Each control is set by at most one law.
    events : callable, optional
        ``events(context) -> [(EventSpec, expression), ...]``: the phase's own events,
        built from the named context (the dynamics' signals, the modes, the controls by
        name and the outputs by column name).
    name : str
        Prefix of the generated Functions.
    constants : Layout, optional
        Phase constants, visible to laws and events by name.

    Returns
    -------
    ClosedLoop

    Raises
    ------
    ValueError
        A law sets a control the dynamics does not have, or two laws set the same one.
    """
    set_by: dict[str, str] = {}
    for law in laws:
        for c in law.controls:
            if c not in dynamics.control:
                raise ValueError(
                    f"law {law.key!r} sets control {c!r}; the dynamics' controls are "
                    f"{', '.join(dynamics.control.names)}"
                )
            if c in set_by:
                raise ValueError(f"control {c!r} is set by both {set_by[c]!r} and {law.key!r}")
            set_by[c] = law.key
    params = dynamics.parameters
    for law in laws:
        params = params + law.parameter_layout().prefixed(law.key)
    mode_values: dict[str, float] = {}
    for law in laws:
        mode_values |= law_modes(law)
    modes = Layout(Variable(m, "1", nominal=v) for m, v in mode_values.items())
    constants = constants if constants is not None else Layout()
    layout = params + modes + constants

    t = ca.SX.sym("t")
    x = dynamics.state.symbols("x")
    big_p = layout.symbols("p")
    named = layout.split(big_p)
    p_dyn = dynamics.parameters.join({n: named[n] for n in dynamics.parameters.names})
    xs, ps = dynamics.state.split(x), dynamics.parameters.split(p_dyn)
    signals = dynamics.signals(t, xs, ps) | {m: named[m] for m in modes.names + constants.names}
    u = dict(dynamics.control.split(ca.DM(dynamics.control.nominal)))
    law_event_list = []
    for law in laws:
        g = {n: named[f"{law.key}.{n}"] for n in law.parameter_layout().names}
        u |= law.command(signals, g)
        law_event_list += law_events(law, signals, g)
    u_vec = dynamics.control.join(u)
    xdot_named, outputs = dynamics.derivative(signals, dynamics.control.split(u_vec), ps)
    xdot = dynamics.state.join(xdot_named)

    specs: list[EventSpec] = []
    exprs: list[Any] = []
    context = dict(signals) | dict(dynamics.control.split(u_vec)) | outputs
    for spec, expr in events(context) if events is not None else []:
        specs.append(spec)
        exprs.append(expr)
    for ev in law_event_list:
        specs.append(EventSpec(ev.name, ev.direction, "flip", flip_index=layout.index(ev.mode)))
        exprs.append(ev.expression)
    args, names = [t, x, big_p], ["t", "x", "p"]
    y = ca.vertcat(*outputs.values())
    system = OdeSystem(
        rhs=ca.Function(f"{name}_rhs", args, [xdot], names, ["xdot"]),
        events=ca.Function(
            f"{name}_events", args, [ca.vertcat(*exprs) if exprs else ca.SX(0, 1)], names, ["e"]
        ),
        outputs=ca.Function(f"{name}_outputs", args, [y], names, ["y"]),
        output_names=tuple(outputs),
        event_specs=tuple(specs),
    )
    controls = ca.Function(f"{name}_controls", args, [u_vec], names, ["u"])
    return ClosedLoop(dynamics, tuple(laws), params, modes, constants, system, controls)
