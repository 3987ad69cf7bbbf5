"""The optimal-control problem: phases, static parameters, links and the objective.

A :class:`Problem` is a sequence of :class:`Phase` s, each with its dynamics (a
:class:`~spaceflight.dynamics.base.ControlledDynamics`: the very model the simulator
runs), the bounds and scales its dynamics declare with each
:class:`~spaceflight.dynamics.layout.Variable` (overridable per phase), path constraints,
initial and final boundary conditions, a fixed, free or bounded duration, and the
transcription that turns it into an NLP. Static parameters (the initial mass, a force
scale factor) are free variables shared by all phases: a dynamics parameter with the
same name takes the static parameter's value. :class:`Link` s join phases: continuity
of every common state by default, declared jumps (a mass drop at staging) in between; a
phase begins when the phase it is linked from ends, so switching times are free. A
:class:`DurationLimit` bounds the summed duration of several phases (a flight mode split
into burn and coast phases that together may last at most so long).

The objective is a sum of Mayer terms (a function of a phase's initial or final point)
and Lagrange terms (the integral of a function over a phase), minimised or maximised:

.. math:: J = \\sum_k \\phi_k(t_k, x(t_k), u(t_k), s) + \\sum_j \\int_{t_{0,j}}^{t_{f,j}}
    L_j(t, x, u, s)\\,dt

Constraint and objective functions take one argument, the *point*: a mapping of every
name visible at that time (``"time"``, states, controls, static parameters, the
dynamics' parameters, signals and outputs) to its CasADi expression. A name that is not
declared raises :class:`~spaceflight.optimize.ocp.errors.ProblemError` naming the key and the names
allowed (:mod:`spaceflight.optimize.ocp.validate`).

References
----------
Betts, J. T., *Practical Methods for Optimal Control and Estimation Using Nonlinear
Programming*, 2nd ed., SIAM, 2010, sec. 4.1 (phases, boundary and path functions,
linkage) and eq. 4.9 (the Bolza objective).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

from spaceflight.dynamics.base import ControlledDynamics
from spaceflight.dynamics.layout import Layout

#: a value or ``(lower, upper)`` bounds, SI
Bound = float | tuple[float, float]
#: ``function(point) -> expression``, or the name of a component of the point
PointFunction = Callable[[Mapping[str, Any]], Any] | str


def bound_pair(value: Bound) -> tuple[float, float]:
    """``(lower, upper)`` of a bound given as a value (fixed) or as a pair."""
    if isinstance(value, tuple | list):
        lower, upper = value
        return float(lower), float(upper)
    return float(value), float(value)


@dataclass(frozen=True)
class Constraint:
    """A named constraint ``lower <= function(point) <= upper``.

    Parameters
    ----------
    name : str
        Name used in reports of violations (``"heat_flux"``).
    function : callable or str
        ``function(point) -> expression`` (SI), or a component name.
    lower, upper : float
        Bounds, in the unit of the expression.
    scale : float
        Typical magnitude of the expression, to scale the NLP's constraint row.
    """

    name: str
    function: PointFunction
    lower: float = -math.inf
    upper: float = math.inf
    scale: float = 1.0


@dataclass(frozen=True)
class MultipleShooting:
    """Direct multiple shooting as in the SSTO study (seed 003, sec. III.I).

    Parameters
    ----------
    segments : int
        Number of shooting segments :math:`n_m`.
    nodes : int
        Control nodes per segment :math:`n_c` (Chebyshev-Gauss-Lobatto distribution;
        neighbouring segments share their end nodes).
    step : float or None
        RK4 step [s] for the guessed segment duration (the number of steps per segment
        follows and stays fixed); None: ``steps`` steps per segment.
    steps : int
        Steps per segment when ``step`` is None.
    free_segments : bool
        Each segment's duration is an NLP variable (the seed), summing to the phase
        duration; False: equal segments.
    compact : bool
        Chain the RK4 steps of a segment by ``mapaccum`` over one step Function instead of
        unrolling them: a much smaller graph and generated code, for large models and
        compiled NLPs (:class:`~spaceflight.optimize.ocp.solve.SolverOptions` ``compile``).
    """

    segments: int = 10
    nodes: int = 4
    step: float | None = None
    steps: int = 4
    free_segments: bool = False
    compact: bool = False


@dataclass(frozen=True)
class Radau:
    """Legendre-Gauss-Radau collocation: ``segments`` intervals of ``degree`` points."""

    segments: int = 20
    degree: int = 3


@dataclass(frozen=True)
class HermiteSimpson:
    """Hermite-Simpson collocation (compressed form) on ``segments`` intervals."""

    segments: int = 30


Method = MultipleShooting | Radau | HermiteSimpson


@dataclass(frozen=True)
class Phase:
    """One phase of the trajectory.

    Parameters
    ----------
    name : str
        Unique phase name (key of links, objective terms and results).
    dynamics : ControlledDynamics
        Equations of motion; its state and control variables bring their bounds and scales.
    duration : float or (float, float)
        Fixed duration, or its bounds, [s].
    initial, final : mapping of str to Bound
        Fixed values or bounds of states and controls at the phase's start and end, SI.
    bounds : mapping of str to (float, float)
        Overrides of the dynamics' declared bounds of states and controls, SI.
    scales : mapping of str to float
        Overrides of the dynamics' declared scales of states and controls, SI.
    path : tuple of Constraint
        Constraints enforced at every node of the transcription.
    initial_constraints, final_constraints : tuple of Constraint
        Boundary functions at the phase's start and end (orbital elements, C3, ...).
    method : MultipleShooting, Radau or HermiteSimpson
        The transcription of this phase.
    start_time : float or (float, float)
        Start time or its bounds, [s] (the first phase; later phases start when the
        phase they are linked from ends).
    guess : mapping of str to (float, float)
        Guessed start and end values of states and controls (linear in between);
        unspecified: the initial/final values or bounds' midpoints, else the nominal.
    duration_guess : float or None
        Guessed duration [s]; None: the midpoint of finite bounds.
    """

    name: str
    dynamics: ControlledDynamics
    duration: Bound
    initial: Mapping[str, Bound] = field(default_factory=dict)
    final: Mapping[str, Bound] = field(default_factory=dict)
    bounds: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    scales: Mapping[str, float] = field(default_factory=dict)
    path: tuple[Constraint, ...] = ()
    initial_constraints: tuple[Constraint, ...] = ()
    final_constraints: tuple[Constraint, ...] = ()
    method: Method = field(default_factory=Radau)
    start_time: Bound = 0.0
    guess: Mapping[str, tuple[float, float]] = field(default_factory=dict)
    duration_guess: float | None = None


@dataclass(frozen=True)
class Link:
    """Linkage from the end of phase ``source`` to the start of phase ``target``.

    .. math:: x_{target}(t_0) - x_{source}(t_f) \\in [\\Delta_{lo}, \\Delta_{hi}]

    Every state common to both phases is continuous (jump zero) unless ``jumps`` gives its
    jump (a value or bounds, SI; ``None``: free). The target starts when the source ends.

    Parameters
    ----------
    source, target : str
        Phase names.
    jumps : mapping of str to Bound or None
        Declared jumps of states (``{"mass": -1200.0}`` for a stage drop).
    """

    source: str
    target: str
    jumps: Mapping[str, Bound | None] = field(default_factory=dict)


@dataclass(frozen=True)
class DurationLimit:
    """Bounds on the summed duration of several phases.

    .. math:: T_{lo} \\le \\sum_{k \\in phases} (t_{f,k} - t_{0,k}) \\le T_{hi}

    Parameters
    ----------
    name : str
        Name of the constraint row (in violations: ``durations.NAME``).
    phases : tuple of str
        Phase names.
    duration : float or (float, float)
        The summed duration, fixed or its bounds, [s].
    """

    name: str
    phases: tuple[str, ...]
    duration: Bound


@dataclass(frozen=True)
class Mayer:
    """Mayer term: ``function`` at the ``at`` end of phase ``phase``."""

    phase: str
    function: PointFunction
    at: Literal["initial", "final"] = "final"


@dataclass(frozen=True)
class Lagrange:
    """Lagrange term: the integral of ``function`` over phase ``phase``."""

    phase: str
    function: PointFunction


@dataclass(frozen=True)
class Objective:
    """Sum of Mayer and Lagrange terms, minimised or maximised.

    Parameters
    ----------
    terms : tuple of Mayer or Lagrange
    sense : {"minimize", "maximize"}
    scale : float
        Typical magnitude of the objective (the NLP minimises ``J / scale``).
    """

    terms: tuple[Mayer | Lagrange, ...]
    sense: Literal["minimize", "maximize"] = "minimize"
    scale: float = 1.0


@dataclass(frozen=True)
class Problem:
    """A multi-phase optimal-control problem.

    Parameters
    ----------
    phases : tuple of Phase
        In time order.
    objective : Objective
    parameters : Layout
        Static parameters shared across phases (bounds, scale and nominal value = guess).
    links : tuple of Link or None
        Phase linkage; None: each phase linked to the next with continuity.
    name : str
    durations : tuple of DurationLimit
        Bounds on summed phase durations.
    """

    phases: tuple[Phase, ...]
    objective: Objective
    parameters: Layout = field(default_factory=Layout)
    links: tuple[Link, ...] | None = None
    name: str = "problem"
    durations: tuple[DurationLimit, ...] = ()

    def phase(self, name: str) -> Phase:
        """The phase called ``name``."""
        for phase in self.phases:
            if phase.name == name:
                return phase
        raise KeyError(name)

    @property
    def phase_links(self) -> tuple[Link, ...]:
        """The declared links, or continuity between consecutive phases."""
        if self.links is not None:
            return self.links
        return tuple(
            Link(a.name, b.name) for a, b in zip(self.phases[:-1], self.phases[1:], strict=True)
        )
