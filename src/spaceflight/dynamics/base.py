"""Dynamics with controls: ``rhs(t, x, u, p)`` and ``outputs(t, x, u, p)`` over layouts.

Every equation-of-motion model of the package (point mass, rigid-body attitude, CR3BP,
6-DoF) is a :class:`ControlledDynamics`: it declares the :class:`~spaceflight.dynamics.
layout.Layout` of its state ``x``, control ``u`` and parameters ``p``, and implements two
steps on *named* components:

``signals(t, x, p)``
    everything that follows from time, state and parameters without the controls
    (altitude, Mach, heading, nutation angle, ...). Guidance and control laws read these
    to compute ``u``.
``derivative(signals, u, p)``
    the state derivative by component name, and the named outputs (trajectory columns
    with their unit in the name, ``altitude_m``).

The base class turns these into CasADi Functions ``rhs(t, x, u, p) -> xdot`` and
``outputs(t, x, u, p) -> y``: the simulator calls them compiled, the optimiser embeds
them in its NLP and batches map them (DESIGN.md principle 1).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from functools import cached_property
from typing import Any

import casadi as ca

from spaceflight.dynamics.layout import Layout

Expression = Any
Named = dict[str, Expression]


class ControlledDynamics(ABC):
    """Equations of motion ``xdot = f(t, x, u, p)`` with named outputs.

    Subclasses set :attr:`state`, :attr:`control` and :attr:`parameters` and implement
    :meth:`signals` and :meth:`derivative`.
    """

    #: name of the model, for messages and generated code
    name: str = "dynamics"

    @property
    @abstractmethod
    def state(self) -> Layout:
        """Layout of the state vector ``x``."""

    @property
    @abstractmethod
    def control(self) -> Layout:
        """Layout of the control vector ``u`` (nominal values: the default command)."""

    @property
    @abstractmethod
    def parameters(self) -> Layout:
        """Layout of the model parameters ``p`` (nominal values)."""

    @abstractmethod
    def signals(self, t: Expression, x: Named, p: Named) -> Named:
        """Named quantities that depend on time, state and parameters only.

        Parameters
        ----------
        t : SX
            Time, [s].
        x, p : dict of SX
            State and parameter components by name, SI.
        """

    @abstractmethod
    def derivative(self, signals: Named, u: Named, p: Named) -> tuple[Named, Named]:
        """State derivative by component name, and the named outputs.

        Parameters
        ----------
        signals : dict of SX
            Output of :meth:`signals`.
        u, p : dict of SX
            Control and parameter components by name, SI.
        """

    # ------------------------------------------------------------------ derived
    def expressions(
        self, t: Expression, x: Expression, u: Expression, p: Expression
    ) -> tuple[Expression, Named, Named]:
        """``(xdot, outputs, signals)`` for symbolic vectors ``x``, ``u``, ``p``."""
        xs, us, ps = self.state.split(x), self.control.split(u), self.parameters.split(p)
        sig = self.signals(t, xs, ps)
        xdot, outputs = self.derivative(sig, us, ps)
        return self.state.join(xdot), outputs, sig

    @cached_property
    def _symbolic(self) -> tuple[Any, ...]:
        t = ca.SX.sym("t")
        x, u, p = self.state.symbols("x"), self.control.symbols("u"), self.parameters.symbols("p")
        xdot, outputs, _ = self.expressions(t, x, u, p)
        return t, x, u, p, xdot, outputs

    @property
    def output_names(self) -> tuple[str, ...]:
        """Names of the outputs (trajectory columns with units)."""
        return tuple(self._symbolic[5])

    def rhs_function(self) -> ca.Function:
        """``rhs(t, x, u, p) -> xdot`` as a CasADi Function."""
        t, x, u, p, xdot, _ = self._symbolic
        return ca.Function(f"{self.name}_rhs", [t, x, u, p], [xdot], ["t", "x", "u", "p"], ["xdot"])

    def outputs_function(self) -> ca.Function:
        """``outputs(t, x, u, p) -> y`` (rows in :attr:`output_names` order)."""
        t, x, u, p, _, outputs = self._symbolic
        y = ca.vertcat(*outputs.values())
        return ca.Function(f"{self.name}_outputs", [t, x, u, p], [y], ["t", "x", "u", "p"], ["y"])
