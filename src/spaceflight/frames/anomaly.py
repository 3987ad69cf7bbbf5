"""Two-body anomalies, Kepler's equation and apsis radii (numeric edge utilities).

Elliptic orbits (``0 <= e < 1``) use the eccentric anomaly ``E``; hyperbolic orbits
(``e > 1``) the hyperbolic anomaly ``H``.  The parabolic case is not handled (it is
rejected with a ValueError).  All angles in radians.
"""

from __future__ import annotations

import math

__all__ = [
    "apoapsis_radius",
    "eccentric_to_mean_anomaly",
    "eccentric_to_true_anomaly",
    "hyperbolic_to_mean_anomaly",
    "hyperbolic_to_true_anomaly",
    "mean_to_eccentric_anomaly",
    "mean_to_hyperbolic_anomaly",
    "mean_to_true_anomaly",
    "orbital_period",
    "periapsis_radius",
    "true_to_eccentric_anomaly",
    "true_to_hyperbolic_anomaly",
    "true_to_mean_anomaly",
]


def _finite(name: str, value: float) -> float:
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite; got {value!r}")
    return float(value)


def _elliptic(eccentricity: float) -> float:
    e = _finite("eccentricity", eccentricity)
    if not 0.0 <= e < 1.0:
        raise ValueError(f"eccentricity must be in [0, 1) for an elliptic orbit; got {e!r}")
    return e


def _hyperbolic(eccentricity: float) -> float:
    e = _finite("eccentricity", eccentricity)
    if not e > 1.0:
        raise ValueError(f"eccentricity must be > 1 for a hyperbolic orbit; got {e!r}")
    return e


def periapsis_radius(semi_major_axis: float, eccentricity: float) -> float:
    """Periapsis radius ``r_p = a (1 - e)`` [m] (``a < 0`` for hyperbolas).

    Parameters
    ----------
    semi_major_axis : float
        [m]; positive for ellipses, negative for hyperbolas.
    eccentricity : float
        [-], not 1.

    References
    ----------
    Vallado (2013), 4th ed., Sec. 2.3 (conic sections); Curtis, Sec. 2.7-2.9.
    """
    a = _finite("semi_major_axis", semi_major_axis)
    e = _finite("eccentricity", eccentricity)
    if e < 0 or e == 1.0 or (e < 1) != (a > 0):
        raise ValueError(f"need a > 0 with 0 <= e < 1, or a < 0 with e > 1; got a={a!r} m, e={e!r}")
    return a * (1.0 - e)


def apoapsis_radius(semi_major_axis: float, eccentricity: float) -> float:
    """Apoapsis radius ``r_a = a (1 + e)`` [m] of an elliptic orbit.

    Parameters
    ----------
    semi_major_axis : float
        [m], positive.
    eccentricity : float
        [-], in [0, 1); open orbits have no apoapsis (ValueError).

    References
    ----------
    Vallado (2013), 4th ed., Sec. 2.3; Curtis, Sec. 2.7.
    """
    a = _finite("semi_major_axis", semi_major_axis)
    e = _elliptic(eccentricity)
    if not a > 0:
        raise ValueError(f"semi_major_axis must be > 0 for an ellipse; got {a!r} m")
    return a * (1.0 + e)


def orbital_period(semi_major_axis: float, mu: float) -> float:
    """Keplerian period ``T = 2 pi sqrt(a^3 / mu)`` [s].

    Parameters
    ----------
    semi_major_axis : float
        [m], positive.
    mu : float
        Gravitational parameter [m^3/s^2], positive.

    References
    ----------
    Curtis, Sec. 2.7; Vallado (2013), Sec. 1.3 (Kepler's third law).
    """
    a = _finite("semi_major_axis", semi_major_axis)
    m = _finite("mu", mu)
    if not (a > 0 and m > 0):
        raise ValueError(f"need semi_major_axis > 0 and mu > 0; got a={a!r} m, mu={m!r}")
    return 2.0 * math.pi * math.sqrt(a**3 / m)


def true_to_eccentric_anomaly(true_anomaly: float, eccentricity: float) -> float:
    """Eccentric anomaly of a true anomaly (elliptic), same revolution.

    .. math:: E = 2\\,\\mathrm{atan2}(\\sqrt{1-e}\\sin\\tfrac{\\nu}{2},
              \\sqrt{1+e}\\cos\\tfrac{\\nu}{2})

    Parameters
    ----------
    true_anomaly : float
        [rad].
    eccentricity : float
        [-], in [0, 1).

    Returns
    -------
    float
        E [rad], in (-pi, pi] for nu in (-pi, pi] (follows nu's revolution otherwise).

    References
    ----------
    Vallado (2013), Algorithm 5 (nu2anomaly), half-angle form; Curtis, Sec. 3.4.
    """
    nu = _finite("true_anomaly", true_anomaly)
    e = _elliptic(eccentricity)
    revolutions = math.floor((nu + math.pi) / (2 * math.pi))
    half = 0.5 * (nu - 2 * math.pi * revolutions)
    E = 2.0 * math.atan2(math.sqrt(1 - e) * math.sin(half), math.sqrt(1 + e) * math.cos(half))
    return E + 2 * math.pi * revolutions


def eccentric_to_true_anomaly(eccentric_anomaly: float, eccentricity: float) -> float:
    """True anomaly of an eccentric anomaly (elliptic), same revolution.

    .. math:: \\nu = 2\\,\\mathrm{atan2}(\\sqrt{1+e}\\sin\\tfrac{E}{2},
              \\sqrt{1-e}\\cos\\tfrac{E}{2})

    Parameters
    ----------
    eccentric_anomaly : float
        E [rad].
    eccentricity : float
        [-], in [0, 1).

    Returns
    -------
    float
        nu [rad], in the same revolution as E.

    References
    ----------
    Vallado (2013), Algorithm 6 (anomaly2nu), half-angle form; Curtis, Sec. 3.4.
    """
    E = _finite("eccentric_anomaly", eccentric_anomaly)
    e = _elliptic(eccentricity)
    revolutions = math.floor((E + math.pi) / (2 * math.pi))
    half = 0.5 * (E - 2 * math.pi * revolutions)
    nu = 2.0 * math.atan2(math.sqrt(1 + e) * math.sin(half), math.sqrt(1 - e) * math.cos(half))
    return nu + 2 * math.pi * revolutions


def eccentric_to_mean_anomaly(eccentric_anomaly: float, eccentricity: float) -> float:
    """Kepler's equation ``M = E - e sin E`` [rad].

    Parameters
    ----------
    eccentric_anomaly : float
        E [rad].
    eccentricity : float
        [-], in [0, 1).

    Returns
    -------
    float
        Mean anomaly M [rad].

    References
    ----------
    Vallado (2013), Sec. 2.2 (Kepler's equation); Curtis, Sec. 3.4.
    """
    E = _finite("eccentric_anomaly", eccentric_anomaly)
    e = _elliptic(eccentricity)
    return E - e * math.sin(E)


def mean_to_eccentric_anomaly(
    mean_anomaly: float, eccentricity: float, tolerance: float = 1e-14, max_iterations: int = 50
) -> float:
    """Solve Kepler's equation ``M = E - e sin E`` for ``E`` by Newton's method.

    Parameters
    ----------
    mean_anomaly : float
        [rad], any value (the result follows its revolution).
    eccentricity : float
        [-], in [0, 1).
    tolerance : float
        Convergence threshold on the Newton step [rad].
    max_iterations : int
        Iteration limit; exceeding it raises RuntimeError (never returns unconverged).

    Returns
    -------
    float
        E [rad].

    Notes
    -----
    Starting value ``E0 = M + e sin M`` for ``e < 0.8`` else ``pi`` (Vallado Alg. 2);
    Newton converges monotonically from these starts for all ``e < 1``.

    References
    ----------
    Vallado (2013), Algorithm 2 (KepEqtnE); Curtis, Algorithm 3.1.
    """
    M = _finite("mean_anomaly", mean_anomaly)
    e = _elliptic(eccentricity)
    revolutions = math.floor((M + math.pi) / (2 * math.pi))
    m = M - 2 * math.pi * revolutions
    E = m + e * math.sin(m) if e < 0.8 else math.copysign(math.pi, m) if m != 0 else 0.0
    for _ in range(max_iterations):
        step = (E - e * math.sin(E) - m) / (1.0 - e * math.cos(E))
        E -= step
        if abs(step) < tolerance:
            return E + 2 * math.pi * revolutions
    raise RuntimeError(
        f"Kepler's equation did not converge in {max_iterations} iterations (M={M!r} rad, e={e!r})"
    )


def true_to_mean_anomaly(true_anomaly: float, eccentricity: float) -> float:
    """Mean anomaly of a true anomaly (elliptic) [rad]; see the functions composed.

    Parameters
    ----------
    true_anomaly : float
        nu [rad].
    eccentricity : float
        [-], in [0, 1).

    Returns
    -------
    float
        Mean anomaly M [rad], same revolution.

    References
    ----------
    Vallado (2013), Algorithm 5 (nu2anomaly) and Sec. 2.2.
    """
    return eccentric_to_mean_anomaly(
        true_to_eccentric_anomaly(true_anomaly, eccentricity), eccentricity
    )


def mean_to_true_anomaly(mean_anomaly: float, eccentricity: float) -> float:
    """True anomaly of a mean anomaly (elliptic) [rad], via Kepler's equation.

    Parameters
    ----------
    mean_anomaly : float
        M [rad].
    eccentricity : float
        [-], in [0, 1).

    Returns
    -------
    float
        True anomaly nu [rad], same revolution.

    References
    ----------
    Vallado (2013), Algorithms 2 and 6.
    """
    return eccentric_to_true_anomaly(
        mean_to_eccentric_anomaly(mean_anomaly, eccentricity), eccentricity
    )


def true_to_hyperbolic_anomaly(true_anomaly: float, eccentricity: float) -> float:
    """Hyperbolic anomaly ``H = 2 artanh(sqrt((e-1)/(e+1)) tan(nu/2))`` [rad].

    Parameters
    ----------
    true_anomaly : float
        [rad], within the asymptotes: ``|nu| < arccos(-1/e)``.
    eccentricity : float
        [-], > 1.

    References
    ----------
    Vallado (2013), Algorithm 5 (nu2anomaly); Curtis, Sec. 3.7.
    """
    nu = _finite("true_anomaly", true_anomaly)
    e = _hyperbolic(eccentricity)
    nu_wrapped = math.remainder(nu, 2 * math.pi)
    if not 1.0 + e * math.cos(nu_wrapped) > 0:
        raise ValueError(
            f"true_anomaly {nu!r} rad is beyond the asymptotes |nu| < "
            f"{math.acos(-1 / e)!r} rad of a hyperbola with e={e!r}"
        )
    return 2.0 * math.atanh(math.sqrt((e - 1) / (e + 1)) * math.tan(0.5 * nu_wrapped))


def hyperbolic_to_true_anomaly(hyperbolic_anomaly: float, eccentricity: float) -> float:
    """True anomaly ``nu = 2 atan(sqrt((e+1)/(e-1)) tanh(H/2))`` [rad].

    Parameters
    ----------
    hyperbolic_anomaly : float
        H [rad].
    eccentricity : float
        [-], > 1.

    Returns
    -------
    float
        nu [rad], inside the asymptotes.

    References
    ----------
    Vallado (2013), Algorithm 6 (anomaly2nu); Curtis, Sec. 3.7.
    """
    H = _finite("hyperbolic_anomaly", hyperbolic_anomaly)
    e = _hyperbolic(eccentricity)
    return 2.0 * math.atan(math.sqrt((e + 1) / (e - 1)) * math.tanh(0.5 * H))


def hyperbolic_to_mean_anomaly(hyperbolic_anomaly: float, eccentricity: float) -> float:
    """Hyperbolic Kepler equation ``M = e sinh H - H`` [rad].

    Parameters
    ----------
    hyperbolic_anomaly : float
        H [rad].
    eccentricity : float
        [-], > 1.

    Returns
    -------
    float
        Hyperbolic mean anomaly M [rad].

    References
    ----------
    Vallado (2013), Sec. 2.2 (hyperbolic Kepler equation); Curtis, Sec. 3.7.
    """
    H = _finite("hyperbolic_anomaly", hyperbolic_anomaly)
    e = _hyperbolic(eccentricity)
    return e * math.sinh(H) - H


def mean_to_hyperbolic_anomaly(
    mean_anomaly: float, eccentricity: float, tolerance: float = 1e-14, max_iterations: int = 100
) -> float:
    """Solve ``M = e sinh H - H`` for ``H`` by Newton's method.

    Parameters
    ----------
    mean_anomaly : float
        [rad].
    eccentricity : float
        [-], > 1.
    tolerance : float
        Convergence threshold on the Newton step, relative to ``max(1, |H|)``.
    max_iterations : int
        Limit; RuntimeError if exceeded.

    References
    ----------
    Vallado (2013), Algorithm 4 (KepEqtnH); Curtis, Algorithm 3.2.
    """
    M = _finite("mean_anomaly", mean_anomaly)
    e = _hyperbolic(eccentricity)
    H = math.asinh(M / e) if abs(M) > 0 else 0.0
    for _ in range(max_iterations):
        step = (e * math.sinh(H) - H - M) / (e * math.cosh(H) - 1.0)
        H -= step
        if abs(step) < tolerance * max(1.0, abs(H)):
            return H
    raise RuntimeError(
        f"hyperbolic Kepler equation did not converge in {max_iterations} iterations "
        f"(M={M!r} rad, e={e!r})"
    )
