"""Generate ``src/spaceflight/data/winged_reentry/hermes_aero.csv``.

The Hermes stand-in aerodynamic table (lift and drag coefficients over Mach 0.3-30 and
angle of attack 0-45 deg) of the re-entry study (seed 001). No Hermes data set is
published in reach, so the table is assembled from three documented parts:

1. **Hypersonic, Mach >= 3, alpha <= 40 deg**: the Shuttle-like tables of the tudatpy
   examples (``tudat_STS_CL.dat`` / ``tudat_STS_CD.dat``, Mach 3-50, alpha 0-40 deg),
   copied node for node (linear interpolation at the added 2.5-deg nodes; Mach 30 equals
   Mach 20, the tables being constant from Mach 10 on). Coefficients are nondimensional
   and are assumed to transfer from the Shuttle's 249.909 m^2 to Hermes' 73 m^2.
2. **Alpha 40-45 deg, Mach >= 3** (the tables stop at 40 deg): modified-Newtonian trend,
   normal force growing as sin^2(alpha) from its 40-deg value, axial force held at its
   40-deg value (Anderson, *Hypersonic and High-Temperature Gas Dynamics*, 2nd ed.,
   2006, sec. 3.3-3.4: flat plate C_N = 2 sin^2 alpha).
3. **Subsonic, Mach <= 0.8**: low-aspect-ratio delta wing with the Polhamus
   leading-edge-suction analogy (NASA TN D-3767, 1966; J. Aircraft 8(4), 1971, 193-199)

   .. math::

       C_L = K_p \\sin\\alpha\\cos^2\\alpha + f_{vb}(\\alpha) K_v \\sin^2\\alpha\\cos\\alpha,
       \\qquad C_D = C_{D0} + C_L \\tan\\alpha

   (no leading-edge suction, so the lift-dependent force is normal to the wing).
   :math:`K_p` is the lift-curve slope of lifting-surface theory, Helmbold/DATCOM form
   with the Prandtl-Glauert factor :math:`\\beta^2 = 1 - M^2` (USAF DATCOM sec. 4.1.3.2,
   Raymer, *Aircraft Design*, 6th ed., sec. 12.4)
   :math:`K_p = 2\\pi A / (2 + \\sqrt{4 + A^2(\\beta^2 + \\tan^2\\Lambda_{c/2})})`;
   :math:`K_v = (K_p - K_p^2/(\\pi A))/\\cos\\Lambda_{LE}` (Polhamus 1971, suction analogy), taken
   at M = 0. Planform: the Shuttle orbiter's aspect ratio A = b^2/S = 23.79^2/249.909 =
   2.265 (the hypersonic data are the Shuttle's) as an equivalent pure delta,
   tan(Lambda_LE) = 4/A. :math:`f_{vb}` models vortex breakdown (engineering estimate):
   1 below 15 deg, smoothly down to 0.3 at 35 deg and above (post-breakdown crossflow
   force ~1 sin^2 alpha, comparable with a flat plate's). C_D0 = 0.035 (skin friction
   C_fe = 0.005 on S_wet/S = 4, Raymer sec. 12.5, plus base drag 0.015).
4. **Transonic-supersonic, 0.8 < M < 3**: cubic smoothstep blend in Mach between the
   Mach-0.8 model and the Mach-3 table, plus a wave-drag bump on C_D: zero at M <= 0.8,
   rising (smoothstep) to +0.10 at M = 1.1 and falling back to zero at M = 3 (shape of
   the classic transonic drag rise, e.g. Raymer fig. 12.33; peak value an engineering
   estimate, total C_D0 ~ 0.14 at Mach 1.1).

Run ``python tools/build_hermes_aero.py`` to rewrite the CSV, ``--check`` to verify that
the shipped CSV is what this script produces (exit status 1 otherwise).
NumPy is fine here: this script builds data at the edge, it is not a runtime model.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "src" / "spaceflight" / "data" / "winged_reentry"
OUTPUT = DATA / "hermes_aero.csv"

MACH_GRID = (0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 2.5,
             3.0, 4.0, 5.0, 8.0, 10.0, 15.0, 20.0, 30.0)
ALPHA_GRID_DEG = tuple(2.5 * k for k in range(19))  # 0, 2.5, ..., 45 deg

ASPECT_RATIO = 23.79**2 / 249.909  # Shuttle orbiter wing, b^2/S
CD0_SUBSONIC = 0.035
BREAKDOWN_START_DEG, BREAKDOWN_END_DEG, BREAKDOWN_FACTOR = 15.0, 35.0, 0.3
MACH_SUBSONIC, MACH_HYPERSONIC = 0.8, 3.0
WAVE_DRAG_PEAK, MACH_WAVE_PEAK = 0.10, 1.1


def smoothstep(x: np.ndarray | float) -> np.ndarray:
    """Cubic 3x^2 - 2x^3 on [0, 1], clipped outside (zero slope at both ends)."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def read_tudat(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lines = [ln.split() for ln in path.read_text().splitlines() if ln.strip()]
    alpha = np.array(lines[1], dtype=float)
    mach = np.array(lines[2], dtype=float)
    block = np.array(lines[3:], dtype=float)
    return alpha, mach, block


def shuttle_coefficients(mach: float, alpha_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Shuttle table at Mach >= 3, linear in alpha, Newtonian trend above 40 deg."""
    out = []
    for name in ("CL", "CD"):
        a_grid, m_grid, block = read_tudat(DATA / f"tudat_STS_{name}.dat")
        # exact column when mach is a node (all Mach >= 3 nodes here are, or lie in the
        # constant Mach 10-50 range), otherwise linear in Mach
        column = np.array([np.interp(mach, m_grid, row) for row in block])
        out.append((a_grid, column))
    (a_grid, cl_col), (_, cd_col) = out
    a_rad = np.deg2rad(alpha_deg)
    a_top = a_grid[-1]
    cl = np.interp(np.minimum(a_rad, a_top), a_grid, cl_col)
    cd = np.interp(np.minimum(a_rad, a_top), a_grid, cd_col)
    # exact node values where alpha is a tudat node (avoid deg->rad round-off)
    for k, a in enumerate(alpha_deg):
        hit = np.nonzero(np.isclose(np.rad2deg(a_grid), a, atol=1e-9, rtol=0.0))[0]
        if hit.size:
            cl[k], cd[k] = cl_col[hit[0]], cd_col[hit[0]]
    # Newtonian extension above the last node
    cn_top = cl_col[-1] * math.cos(a_top) + cd_col[-1] * math.sin(a_top)
    ca_top = -cl_col[-1] * math.sin(a_top) + cd_col[-1] * math.cos(a_top)
    above = a_rad > a_top + 1e-12
    cn = cn_top * np.sin(a_rad[above]) ** 2 / math.sin(a_top) ** 2
    cl[above] = cn * np.cos(a_rad[above]) - ca_top * np.sin(a_rad[above])
    cd[above] = cn * np.sin(a_rad[above]) + ca_top * np.cos(a_rad[above])
    return cl, cd


def polhamus_constants(mach: float) -> tuple[float, float]:
    """K_p(M) (Helmbold/DATCOM with Prandtl-Glauert) and K_v (at M = 0) of the delta."""
    a = ASPECT_RATIO
    tan_le = 4.0 / a
    tan_half = tan_le / 2.0  # mid-chord sweep of a pure delta
    cos_le = 1.0 / math.sqrt(1.0 + tan_le**2)

    def kp(m: float) -> float:
        beta2 = 1.0 - m * m
        return 2.0 * math.pi * a / (2.0 + math.sqrt(4.0 + a * a * (beta2 + tan_half**2)))

    kp0 = kp(0.0)
    kv = (kp0 - kp0**2 / (math.pi * a)) / cos_le
    return kp(mach), kv


def subsonic_coefficients(mach: float, alpha_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Polhamus delta-wing lift with vortex breakdown; zero-suction drag."""
    kp, kv = polhamus_constants(mach)
    a = np.deg2rad(alpha_deg)
    x = (alpha_deg - BREAKDOWN_START_DEG) / (BREAKDOWN_END_DEG - BREAKDOWN_START_DEG)
    f_vb = 1.0 - (1.0 - BREAKDOWN_FACTOR) * smoothstep(x)
    cl = kp * np.sin(a) * np.cos(a) ** 2 + f_vb * kv * np.sin(a) ** 2 * np.cos(a)
    cd = CD0_SUBSONIC + cl * np.tan(a)
    return cl, cd


def wave_drag(mach: float) -> float:
    """Transonic wave-drag bump added to C_D between Mach 0.8 and 3."""
    if mach <= MACH_WAVE_PEAK:
        s = smoothstep((mach - MACH_SUBSONIC) / (MACH_WAVE_PEAK - MACH_SUBSONIC))
    else:
        s = 1.0 - smoothstep((mach - MACH_WAVE_PEAK) / (MACH_HYPERSONIC - MACH_WAVE_PEAK))
    return WAVE_DRAG_PEAK * float(s)


def coefficients(mach: float, alpha_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hermes stand-in C_L, C_D at one Mach number over an alpha grid [deg]."""
    if mach >= MACH_HYPERSONIC:
        return shuttle_coefficients(mach, alpha_deg)
    if mach <= MACH_SUBSONIC:
        return subsonic_coefficients(mach, alpha_deg)
    cl_s, cd_s = subsonic_coefficients(MACH_SUBSONIC, alpha_deg)
    cl_h, cd_h = shuttle_coefficients(MACH_HYPERSONIC, alpha_deg)
    s = float(smoothstep((mach - MACH_SUBSONIC) / (MACH_HYPERSONIC - MACH_SUBSONIC)))
    return (1 - s) * cl_s + s * cl_h, (1 - s) * cd_s + s * cd_h + wave_drag(mach)


def build_csv() -> str:
    alpha = np.array(ALPHA_GRID_DEG)
    lines = ["mach,angle_of_attack_deg,CL,CD"]
    for mach in MACH_GRID:
        cl, cd = coefficients(mach, alpha)
        for a, c_l, c_d in zip(alpha, cl, cd, strict=True):
            lines.append(f"{mach!r},{float(a)!r},{float(c_l)!r},{float(c_d)!r}")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the shipped CSV")
    args = parser.parse_args(argv)
    text = build_csv()
    if args.check:
        same = OUTPUT.exists() and OUTPUT.read_text() == text
        print("hermes_aero.csv is up to date" if same else "hermes_aero.csv differs")
        return 0 if same else 1
    OUTPUT.write_text(text)
    print(f"wrote {OUTPUT} ({len(text.splitlines()) - 1} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
