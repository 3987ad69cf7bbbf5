"""Scalar root finding and maximisation for event location and peak refinement.

Small, dependency-free routines (SciPy's optimiser package costs about a third of a
second to import, a tenth of a whole ``spaceflight run``): the Illinois variant of
regula falsi for bracketed roots, and golden-section search for a bracketed maximum.
Nothing of the package is imported here, so every layer may use them.

References
----------
Dowell, M. & Jarratt, P., "A modified regula falsi method for computing the root of an
equation", BIT 11 (1971) 168-174 (the Illinois method).
Kiefer, J., "Sequential minimax search for a maximum", Proc. AMS 4 (1953) 502-506;
Press et al., *Numerical Recipes*, 3rd ed., 2007, sec. 10.2 (golden section).
"""

from __future__ import annotations

import math
from collections.abc import Callable


def bracketed_root(
    f: Callable[[float], float], a: float, b: float, xtol: float, max_iter: int = 200
) -> float:
    """Root of ``f`` in ``[a, b]`` where ``f(a)`` and ``f(b)`` differ in sign (Illinois).

    Parameters
    ----------
    f : callable
        Continuous scalar function.
    a, b : float
        Bracket ends.
    xtol : float
        Absolute tolerance on the root, > 0.
    max_iter : int
        Iteration limit (the bracket at least halves every three iterations, so 200 is
        enough for any double-precision interval); the midpoint is then returned.

    Returns
    -------
    float
        A point within ``xtol`` of a sign change of ``f``.

    Raises
    ------
    ValueError
        If ``f(a)`` and ``f(b)`` have the same sign (no bracket).
    """
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if math.copysign(1.0, fa) == math.copysign(1.0, fb):
        raise ValueError(f"no sign change of f on [{a}, {b}]: f(a) = {fa}, f(b) = {fb}")
    side = 0
    widths = [abs(b - a)] * 3
    for _ in range(max_iter):
        width = abs(b - a)
        if width <= xtol:
            break
        c = (a * fb - b * fa) / (fb - fa)
        # bisect when the secant leaves the bracket (round-off) or when three steps have not
        # halved the bracket (flat functions): the bracket then shrinks at least
        # geometrically, so the tolerance is always reached
        if not min(a, b) < c < max(a, b) or width > 0.5 * widths[-3]:
            c = 0.5 * (a + b)
        widths.append(width)
        fc = f(c)
        if fc == 0.0:
            return c
        if math.copysign(1.0, fc) == math.copysign(1.0, fb):
            b, fb = c, fc
            if side == -1:
                fa *= 0.5  # Illinois: halve the stale end's value
            side = -1
        else:
            a, fa = c, fc
            if side == 1:
                fb *= 0.5
            side = 1
    return 0.5 * (a + b)


def bracketed_maximum(
    f: Callable[[float], float], a: float, b: float, xtol: float, max_iter: int = 200
) -> tuple[float, float]:
    """Maximum of a unimodal ``f`` on ``[a, b]`` by golden-section search.

    Parameters
    ----------
    f : callable
        Scalar function, unimodal on the interval.
    a, b : float
        Interval ends, ``a < b``.
    xtol : float
        Absolute tolerance on the location, > 0.
    max_iter : int
        Iteration limit.

    Returns
    -------
    (x, f(x)) : tuple of float
        The best point found and its value (the ends are candidates too).
    """
    ratio = (math.sqrt(5.0) - 1.0) / 2.0
    best = max(((a, f(a)), (b, f(b))), key=lambda p: p[1])
    c, d = b - ratio * (b - a), a + ratio * (b - a)
    fc, fd = f(c), f(d)
    for _ in range(max_iter):
        if abs(b - a) <= xtol:
            break
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - ratio * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + ratio * (b - a)
            fd = f(d)
    for x, v in ((c, fc), (d, fd)):
        if v > best[1]:
            best = (x, v)
    return best
