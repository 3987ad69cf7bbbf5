"""Integrators for the attitude models: one CasADi right-hand side, two propagators.

* :func:`rk4_propagator`: fixed-step classical RK4 unrolled into a single
  ``casadi.Function`` (``fold`` over the sub-steps of one output interval, then
  ``mapaccum`` over the output samples), so a whole run is one call. When a C compiler
  is present the Function is code-generated and compiled once (cached on disk by the
  hash of its source); otherwise CasADi's virtual machine runs it. The quaternion is
  renormalised once per output interval (a projection; its drift between
  normalisations is O(h^4) and is reported by the tests).
* :func:`cvodes_propagate`: SUNDIALS CVODES (Adams by default, or BDF; variable order and
  step) through
  ``casadi.integrator`` with an output grid, for tight-tolerance reference runs.

Both take the same ``f(t, x, u, p)`` Function, so simulator, sweeps (``Function.map``)
and benchmarks integrate one model.

References
----------
.. [1] Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 1993,
   Sec. II.1 (classical Runge-Kutta).
.. [2] Hindmarsh et al., "SUNDIALS", ACM TOMS 31(3), 2005 (CVODES).
"""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

from spaceflight.simulate.codegen import compile_function as _compile
from spaceflight.simulate.integrators import rk4_increment

__all__ = ["compile_function", "cvodes_propagate", "rk4_propagator", "rk4_step_function"]


def rk4_step_function(f: ca.Function, quaternion_slice: slice | None = slice(0, 4)) -> ca.Function:
    """One RK4 step ``(x, u, p, dt) -> x_next`` of the autonomous ``f(t, x, u, p)``.

    The step is :func:`spaceflight.simulate.integrators.rk4_increment` (one RK4 in the
    package); the attitude models are autonomous, so it is taken at t = 0.
    """
    nx = f.size1_in(1)
    nu = f.size1_in(2)
    np_ = f.size1_in(3)
    x = ca.SX.sym("x", nx)
    u = ca.SX.sym("u", nu)
    p = ca.SX.sym("p", np_)
    h = ca.SX.sym("dt")
    x_next = rk4_increment(f, 0.0, x, h, u, p)
    return ca.Function("rk4_step", [x, u, p, h], [x_next], ["x", "u", "p", "dt"], ["x_next"])


def _normalise_quaternion(nx: int, quaternion_slice: slice | None) -> ca.Function:
    x = ca.SX.sym("x", nx)
    if quaternion_slice is None:
        return ca.Function("identity", [x], [x])
    q = x[quaternion_slice]
    out = ca.vertcat(x[0 : quaternion_slice.start], q / ca.norm_2(q), x[quaternion_slice.stop :])
    return ca.Function("normalise_q", [x], [out])


def compile_function(function: ca.Function) -> ca.Function:
    """Compile ``function`` (``-O3``) through :func:`spaceflight.simulate.codegen.compile_function`.

    Returns the compiled ``casadi.external`` Function, or ``function`` unchanged when no
    compiler is available or compilation fails (CasADi's virtual machine then runs it).
    """
    return _compile(function, flags=("-O3",))[0]


@functools.lru_cache(maxsize=32)
def rk4_propagator(
    f: ca.Function,
    steps_per_sample: int,
    n_samples: int,
    quaternion_slice: tuple[int, int] | None = (0, 4),
    compiled: bool = True,
) -> ca.Function:
    """A Function ``(x0, u, p, dt) -> X`` giving the state after each of ``n_samples``
    output intervals of ``steps_per_sample`` RK4 steps of size ``dt`` [s].

    ``X`` is ``nx x n_samples`` (the initial state is not included). ``u`` and ``p``
    are held constant. Batches: ``rk4_propagator(...).map(n_cases)``.
    """
    if steps_per_sample < 1 or n_samples < 1:
        raise ValueError(
            f"steps_per_sample and n_samples must be >= 1, got {steps_per_sample}, {n_samples}"
        )
    qs = slice(*quaternion_slice) if quaternion_slice is not None else None
    step = rk4_step_function(f, qs)
    nx = f.size1_in(1)
    chunk = step.fold(steps_per_sample)
    norm = _normalise_quaternion(nx, qs)
    x = ca.MX.sym("x", nx)
    u = ca.MX.sym("u", f.size1_in(2))
    p = ca.MX.sym("p", f.size1_in(3))
    h = ca.MX.sym("dt")
    sample = ca.Function("rk4_sample", [x, u, p, h], [norm(chunk(x, u, p, h))])
    whole = sample.mapaccum(f"rk4_{f.name()}_{steps_per_sample}x{n_samples}", n_samples, [0], [0])
    whole = ca.Function(
        whole.name(), whole.mx_in(), whole.call(whole.mx_in()), ["x0", "u", "p", "dt"], ["x"]
    )
    return compile_function(whole) if compiled else whole


def cvodes_propagate(
    f: ca.Function,
    x0: np.ndarray,
    u: np.ndarray,
    p: np.ndarray,
    times: np.ndarray,
    rtol: float = 1e-12,
    atol: float = 1e-12,
    method: str = "adams",
) -> np.ndarray:
    """Integrate ``f`` with CVODES and return the states at ``times[1:]`` (nx x n).

    Parameters
    ----------
    f : casadi.Function
        ``f(t, x, u, p) -> x_dot``.
    x0, u, p : ndarray
        Initial state, constant input and parameters (SI).
    times : ndarray
        Output times [s], increasing, ``times[0]`` the initial time.
    rtol, atol : float
        CVODES relative and absolute tolerances.
    method : {"adams", "bdf"}
        Linear multistep family: Adams-Moulton (non-stiff, the default: far more
        accurate per step for these oscillatory problems) or BDF (stiff).
    """
    nx = f.size1_in(1)
    x = ca.SX.sym("x", nx)
    pu = ca.SX.sym("pu", f.size1_in(2) + f.size1_in(3))
    t = ca.SX.sym("t")
    ode = f(t, x, pu[0 : f.size1_in(2)], pu[f.size1_in(2) :])
    integ = ca.integrator(
        "attitude_cvodes",
        "cvodes",
        {"x": x, "p": pu, "t": t, "ode": ode},
        float(times[0]),
        [float(v) for v in times[1:]],
        {
            "abstol": atol,
            "reltol": rtol,
            "max_num_steps": 100_000_000,
            "linear_multistep_method": method,
            "nonlinear_solver_iteration": ("functional" if method == "adams" else "newton"),
        },
    )
    out = integ(x0=x0, p=np.concatenate([np.ravel(u), np.ravel(p)]))
    return np.asarray(out["xf"])
