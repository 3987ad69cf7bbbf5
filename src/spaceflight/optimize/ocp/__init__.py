"""A general optimal-control layer: phases, transcriptions, IPOPT, re-simulation.

``solve(problem) -> Solution``: a :class:`Problem` of :class:`Phase` s over the very
dynamics the simulator runs (:class:`~spaceflight.dynamics.base.ControlledDynamics`, or
plain CasADi expressions through :class:`ExpressionDynamics`), transcribed per phase by
multiple shooting (:class:`MultipleShooting`, seed 003 sec. III.I), Legendre-Gauss-Radau
(:class:`Radau`) or Hermite-Simpson (:class:`HermiteSimpson`) collocation, solved by IPOPT,
and re-simulated by the engine. :func:`multistart` adds the Latin-hypercube first guess
of seed 003 sec. III.III.
"""

from spaceflight.optimize.ocp.expressions import ExpressionDynamics
from spaceflight.optimize.ocp.problem import (
    Constraint,
    DurationLimit,
    HermiteSimpson,
    Lagrange,
    Link,
    Mayer,
    MultipleShooting,
    Objective,
    Phase,
    Problem,
    Radau,
)
from spaceflight.optimize.ocp.solution import PhaseSolution, Resimulation, Solution
from spaceflight.optimize.ocp.solve import SolverOptions, solve, transcribe

__all__ = [
    "Constraint",
    "DurationLimit",
    "ExpressionDynamics",
    "HermiteSimpson",
    "Lagrange",
    "Link",
    "Mayer",
    "MultipleShooting",
    "Objective",
    "Phase",
    "PhaseSolution",
    "Problem",
    "Radau",
    "Resimulation",
    "Solution",
    "SolverOptions",
    "solve",
    "transcribe",
]
