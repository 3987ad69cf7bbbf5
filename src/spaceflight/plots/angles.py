"""Drawing angle histories honestly: wraps, singular Euler angles and aliased samples.

Three things make a raw Euler-angle history unreadable, and each has its rule here:

- a wrapped angle jumps by 360 deg at each wrap; :func:`break_at_wraps` cuts the curve
  there instead of drawing a vertical stroke across the panel;
- the 3-1-3 precession and spin are not separable when the nutation is zero (only their
  sum is defined, the rotation about the common 3-axis); :func:`separable` tells where
  they are defined;
- a body turning faster than the output interval can resolve gives samples that are
  aliased; :func:`largest_turn_per_sample_deg` measures it, and such samples are drawn
  as points (never joined) or not at all.

This is display logic only: the angles themselves come from the trajectory.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = [
    "MAX_TURN_PER_SAMPLE_DEG",
    "SEPARABLE_NUTATION_DEG",
    "break_at_wraps",
    "largest_turn_per_sample_deg",
    "runs_of",
    "separable",
]

FloatArray = npt.NDArray[np.float64]

#: Nutation below which the 3-1-3 precession and spin are drawn as undefined, [deg]. The
#: split of the rotation between them is ill-conditioned as :math:`1/\sin\theta`: at
#: 1e-5 deg (1.7e-7 rad) an attitude error of 1e-9 rad already moves them by 0.3 deg,
#: and the shipped spinning cases show the split flipping by 180 deg below ~2e-6 deg.
SEPARABLE_NUTATION_DEG = 1e-5
#: Largest body rotation between two output samples for which an angle history is drawn
#: as a curve, [deg]. A wrap can be told from a real step only while the angle moves by
#: less than 180 deg per sample; the 3-1-3 rates exceed the body rate by up to the
#: inertia ratio (~2 for ISEE-3), hence the margin.
MAX_TURN_PER_SAMPLE_DEG = 45.0


def break_at_wraps(
    x: npt.ArrayLike, angle_deg: npt.ArrayLike, period_deg: float = 360.0
) -> tuple[FloatArray, FloatArray]:
    """Insert a NaN gap wherever a wrapped angle jumps by more than half a period.

    Parameters
    ----------
    x : array_like
        Abscissa (time), same length as ``angle_deg``.
    angle_deg : array_like
        Wrapped angle, [deg] (NaN where undefined).
    period_deg : float
        Wrap period, [deg].

    Returns
    -------
    tuple of numpy.ndarray
        ``(x, angle)`` with a NaN point inserted between the two samples of every jump,
        so a line plot leaves the jump open.
    """
    xs = np.asarray(x, dtype=float)
    ys = np.asarray(angle_deg, dtype=float)
    jumps = np.flatnonzero(np.abs(np.diff(ys)) > 0.5 * period_deg) + 1
    return np.insert(xs, jumps, np.nan), np.insert(ys, jumps, np.nan)


def separable(nutation_deg: npt.ArrayLike) -> npt.NDArray[np.bool_]:
    """True where the 3-1-3 precession and spin are defined one by one.

    Parameters
    ----------
    nutation_deg : array_like
        3-1-3 nutation (second angle), [deg].

    Returns
    -------
    numpy.ndarray of bool
        ``nutation >= SEPARABLE_NUTATION_DEG`` (and below 180 deg minus the same).
    """
    nutation = np.asarray(nutation_deg, dtype=float)
    return (nutation >= SEPARABLE_NUTATION_DEG) & (nutation <= 180.0 - SEPARABLE_NUTATION_DEG)


def largest_turn_per_sample_deg(time_s: npt.ArrayLike, omega_radps: npt.ArrayLike) -> float:
    """Largest angle the body turns through between two consecutive output samples.

    Parameters
    ----------
    time_s : array_like
        Sample times, [s], increasing.
    omega_radps : array_like
        ``(n, 3)`` body angular velocity, [rad/s].

    Returns
    -------
    float
        :math:`\\max_k |\\omega_k| (t_{k+1} - t_k)`, [deg]; 0 for fewer than two samples.
    """
    times = np.asarray(time_s, dtype=float)
    omega = np.asarray(omega_radps, dtype=float)
    if times.size < 2:
        return 0.0
    rate = np.linalg.norm(omega[:-1], axis=1)
    return float(np.degrees(np.nanmax(rate * np.diff(times))))


def runs_of(mask: npt.ArrayLike) -> list[tuple[int, int]]:
    """Index ranges ``[start, stop)`` of the runs of True in a boolean array."""
    flags = np.asarray(mask, dtype=np.int8)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], flags, [0]))))
    return [(int(a), int(b)) for a, b in zip(edges[::2], edges[1::2], strict=True)]
