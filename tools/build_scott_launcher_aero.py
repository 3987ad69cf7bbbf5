"""Generate ``src/spaceflight/data/scott_launcher/configuration{1,2,3}_aero.csv``.

Stand-in aerodynamics of configuration 1 of the launcher study (seed 004): the whole
20 m x 1.5 m three-stage vehicle, axisymmetric, with four fixed tail fins (no roll
control). The seed computed its coefficients with Missile DATCOM (Blake 1998) but
publishes them only as the curves of its Fig. 3 (no values) and two statements: the
centre of pressure is at 13 m from the tip at its most aft (Table 1, "-13 (min)") and,
with the centre of gravity held at 10 m, the vehicle is aerodynamically stable below
Mach 3.5 and unstable above. The table here is built from textbook component estimates
shaped to those statements; it is not DATCOM output and not the seed's data.

Reference area :math:`S_{ref} = \\pi (1.5/2)^2 = 1.767146` m^2, reference length
:math:`L_{ref} = 20` m, stations in body axes from the tip (x forward, negative aft).

* **Body (ogive nose and cylinder)**: normal-force slope 2 /rad at every Mach number
  (slender-body theory, Munk; Barrowman 1967), acting at
  :math:`x_b = -2.5` m (the ogive's 0.466 L_n for a 3 m nose, moved aft by the
  cylinder's crossflow lift).
* **Fins**: slope 3.6 /rad (referred to S_ref) up to Mach 1, falling as
  :math:`3.6 M^{-k}` above; k = 0.6147 makes the centre of pressure pass the 10 m centre of
  gravity at Mach 3.5, as the seed states (supersonic fin lift falls with Mach as
  :math:`4/\\sqrt{M^2-1}` for a thin plate, Ackeret; a finned body's blend is flatter).
  Centre of fin lift :math:`x_f = -19` m.
* **Centre of pressure**: the slope-weighted mean
  :math:`x_{cp} = (2 x_b + C_{N\\alpha,f} x_f)/(2 + C_{N\\alpha,f})` (Barrowman
  1967): -13.11 m subsonic.
* **Axial force (power off)**: 0.30 up to Mach 0.8, a smoothstep transonic rise to 0.62
  at Mach 1.1, then :math:`0.20 + 0.42 (1.1/M)^{1.5}` (shape of the transonic drag rise
  of slender finned bodies, e.g. Fleeman, *Tactical Missile Design*, 2nd ed., 2006;
  values engineering estimates).
* **Pitch damping**: the fins' :math:`C_{mq} = -2 C_{N\\alpha,f} ((x_f - x_{cg})/L)^2`
  about the 10 m centre of gravity (the fin term of Barrowman's damping; body damping
  neglected). **Roll damping**: fin strip theory at the 1.2 m mean span station,
  :math:`C_{lp} = -2 C_{N\\alpha,f} (1.2/L)^2`. :math:`C_{l\\delta} = 0` (no roll control).

**Configurations 2 and 3** (10 m and 5 m, the upper stages without fins; Table 1 gives
their centre of pressure only as its most aft value, -3.04 m and -0.69 m, "min"):

* **Normal force**: the nose's slender-body slope 2 /rad (Munk) at every Mach number, at
  :math:`x_n` (configuration 2: -2.5 m, the same fairing nose as configuration 1's body
  term; configuration 3, whose front is the payload once the fairing is gone: -0.45 m,
  0.4 of the payload's 1.12 m), plus the afterbody's supersonic lift carry-over, 0 up
  to Mach 1 rising smoothly (smoothstep) to 0.5 /rad at Mach 3 and held above, at
  :math:`x_a`, set so that the centre of pressure reaches Table 1's most aft value at
  Mach 3 and beyond: :math:`x_a = (2.5 x_{cp,min} - 2 x_n)/0.5` (configuration 2:
  -5.2 m; configuration 3: -1.65 m). The slope above Mach 3 (2.5 /rad) is the constant
  the configurations had before these tables.
* **Axial force (power off)**: the shape of configuration 1's transonic rise, for a
  finless body: configuration 2 0.25 subsonic, 0.50 at Mach 1.1, then
  :math:`0.15 + 0.35 (1.1/M)^{1.5}`; configuration 3 (its blunter front) 0.30, 0.60,
  then :math:`0.20 + 0.40 (1.1/M)^{1.5}` (engineering estimates, Fleeman 2006).
* No fins: no pitch- or roll-damping derivative is tabulated (the case declares
  ``Cmq``, ``Clp``, ``Cl_delta`` absent), as before.

Run: ``python tools/build_scott_launcher_aero.py`` (writes the files; deterministic).
References: Barrowman, J. S., "The practical calculation of the aerodynamic
characteristics of slender finned vehicles", M.Sc. thesis, Catholic University of
America, 1967; Blake, W. B., Missile DATCOM User's Manual, AFRL-VA-WP-TR-1998-3009.
"""

from __future__ import annotations

import math
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "src/spaceflight/data/scott_launcher"
MACH = (0.0, 0.4, 0.6, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.4, 1.6, 2.0, 2.5, 3.0,
        3.5, 4.0, 4.5, 5.0, 6.0, 7.0, 8.0, 10.0, 15.0, 25.0)  # fmt: skip
BODY_SLOPE, X_BODY = 2.0, -2.5  # 1/rad, m
FIN_SLOPE, X_FIN = 3.6, -19.0  # 1/rad (subsonic), m
X_CG, LENGTH, SPAN_STATION = -10.0, 20.0, 1.2  # m
#: exponent of the supersonic fin-slope decay, set by x_cp(3.5) = x_cg
K = math.log(FIN_SLOPE / (BODY_SLOPE * (X_CG - X_BODY) / (X_FIN - X_CG))) / math.log(3.5)


def fin_slope(mach: float) -> float:
    """Fin normal-force slope [1/rad] referred to S_ref."""
    return FIN_SLOPE if mach <= 1.0 else FIN_SLOPE * mach**-K


def axial(mach: float) -> float:
    """Power-off axial-force coefficient [-]."""
    if mach <= 0.8:
        return 0.30
    if mach <= 1.1:
        s = (mach - 0.8) / 0.3
        return 0.30 + 0.32 * s * s * (3.0 - 2.0 * s)
    return 0.20 + 0.42 * (1.1 / mach) ** 1.5


def rows() -> list[str]:
    """CSV rows ``mach,CA,CN_alpha,x_cp_m,Cmq,Clp,Cl_delta``."""
    out = []
    for mach in MACH:
        fins = fin_slope(mach)
        slope = BODY_SLOPE + fins
        x_cp = (BODY_SLOPE * X_BODY + fins * X_FIN) / slope
        cmq = -2.0 * fins * ((X_FIN - X_CG) / LENGTH) ** 2
        clp = -2.0 * fins * (SPAN_STATION / LENGTH) ** 2
        out.append(f"{mach:g},{axial(mach):.6f},{slope:.6f},{x_cp:.6f},{cmq:.6f},{clp:.6f},0.0")
    return out


#: configurations 2 and 3: nose station, Table 1's most aft x_cp [m], axial-force shape
UPPER = {
    2: {"x_nose": -2.5, "x_cp_min": -3.04, "ca": (0.25, 0.50, 0.15, 0.35), "length": 10.0},
    3: {"x_nose": -0.45, "x_cp_min": -0.69, "ca": (0.30, 0.60, 0.20, 0.40), "length": 5.0},
}
CARRY_OVER = 0.5  # 1/rad, the afterbody's supersonic lift above Mach 3


def smoothstep(x: float) -> float:
    """0 below 0, 1 above 1, 3x^2 - 2x^3 between."""
    x = min(max(x, 0.0), 1.0)
    return x * x * (3.0 - 2.0 * x)


def upper_axial(mach: float, subsonic: float, peak: float, base: float, wave: float) -> float:
    """Power-off axial force of a finless upper configuration [-]."""
    if mach <= 0.8:
        return subsonic
    if mach <= 1.1:
        return subsonic + (peak - subsonic) * smoothstep((mach - 0.8) / 0.3)
    return base + wave * (1.1 / mach) ** 1.5


def upper_rows(k: int) -> list[str]:
    """CSV rows ``mach,CA,CN_alpha,x_cp_m`` of configuration k (2 or 3)."""
    c = UPPER[k]
    x_after = ((BODY_SLOPE + CARRY_OVER) * c["x_cp_min"] - BODY_SLOPE * c["x_nose"]) / CARRY_OVER
    out = []
    for mach in (*MACH, 30.0):  # to Mach 30: a 7 km/s stage in the 187 K mesopause is Mach 25.5
        after = CARRY_OVER * smoothstep((mach - 1.0) / 2.0)
        slope = BODY_SLOPE + after
        x_cp = (BODY_SLOPE * c["x_nose"] + after * x_after) / slope
        out.append(f"{mach:g},{upper_axial(mach, *c['ca']):.6f},{slope:.6f},{x_cp:.6f}")
    return out


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for k, c in UPPER.items():
        header = [
            f"# Stand-in aerodynamics of seed 004 configuration {k} ({c['length']:g} m x 1.5 m, no",
            "# fins): NOT DATCOM output. Built by tools/build_scott_launcher_aero.py: nose",
            "# slender-body lift plus the afterbody's supersonic carry-over, x_cp reaching Table",
            f"# 1's most aft {c['x_cp_min']:g} m at Mach 3. S_ref = 1.767146 m^2; CN_alpha /rad.",
            "mach,CA,CN_alpha,x_cp_m",
        ]
        (OUT / f"configuration{k}_aero.csv").write_text("\n".join(header + upper_rows(k)) + "\n")
    header = [
        "# Stand-in aerodynamics of seed 004 configuration 1 (20 m x 1.5 m, fins, no roll",
        "# control): NOT DATCOM output. Built by tools/build_scott_launcher_aero.py from",
        "# component estimates (Barrowman 1967) shaped to the seed: x_cp = -13 m subsonic,",
        "# passing the -10 m centre of gravity at Mach 3.5. S_ref = 1.767146 m^2, L_ref =",
        f"# 20 m; CN_alpha, Cmq, Clp per rad; fin-slope exponent k = {K:.4f}.",
        "mach,CA,CN_alpha,x_cp_m,Cmq,Clp,Cl_delta",
    ]
    (OUT / "configuration1_aero.csv").write_text("\n".join(header + rows()) + "\n")


if __name__ == "__main__":
    main()
