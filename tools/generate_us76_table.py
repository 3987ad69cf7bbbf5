"""Generate the U.S. Standard Atmosphere 1976 table above 86 km (offline, run once).

Writes ``src/spaceflight/data/us76/us76_upper.csv``: kinetic temperature, pressure,
density, mean molar mass and the number densities of N2, O, O2, Ar, He and H every
0.5 km of geometric altitude from 86 km to 1000 km. The runtime model
(``spaceflight.environment.us76``) interpolates ln p and ln rho of this table.

Equations (NOAA-S/T 76-1562, "U.S. Standard Atmosphere, 1976", Part 1, sec. 1.3):

* kinetic temperature, eqs. 27-32 (isothermal 86-91 km, elliptical 91-110 km,
  linear 110-120 km, exponential 120-1000 km);
* N2: hydrostatic, eq. 33 with M = M0 from 86 to 100 km and M = M(N2) above;
* O, O2, Ar, He: diffusion equation in the integrated form of eq. 36,

  .. math::

      n_i(Z) = n_i(86) \\frac{T_7}{T} \\exp\\Big(-\\int_{86}^{Z} \\Big[
          \\frac{g}{R^* T}\\frac{D_i}{D_i+K}\\Big(M_i + \\frac{M K}{D_i}
          + \\frac{\\alpha_i R^*}{g}\\frac{dT}{dZ}\\Big) + \\frac{v_i}{D_i+K}\\Big] dZ\\Big)

  with M = M0 up to 100 km and, above, the mean molar mass of the background gas
  (N2 for O and O2; N2 + O + O2 for Ar and He). Note: the ``ussa1976`` package (0.3.4)
  uses M(N2) for atomic oxygen below 100 km, which makes its O density, and so its p and
  rho between 150 and 500 km, several per cent high; with M0 the Table I values are
  reproduced to 2e-4 (run ``--check``).
  The molecular diffusion coefficient is D_i = a_i/n_b (T/273.15)^b_i (eq. 8,
  Table 6), the eddy diffusion coefficient K (eqs. 7a-7c) and the empirical flux term
  v_i/(D_i+K) = Q_i (Z-U_i)^2 exp[-W_i (Z-U_i)^3] (+ the O "hump" term below 97 km),
  eq. 37 and Table 7; above 115 km D/(D+K) = 1 and above 150 km the flux term is 0;
* H: flux equation, eqs. 38-40, 150-1000 km, with n_H(500 km) = 8.0e10 m^-3 and
  phi = 7.2e11 m^-2 s^-1; zero below 150 km;
* p = sum(n_i) k T (eq. 33a), rho = sum(n_i M_i)/N_A (eq. 42).

The integrals are evaluated by the trapezoidal rule on a 5 m grid (converged: halving
the step changes p and rho by less than 1e-7 relative).

The constants are the standard's (Tables 3, 6, 7 and sec. 1.3). Usage::

    python tools/generate_us76_table.py            # writes the CSV
    python tools/generate_us76_table.py --check    # compares against Table I values
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.integrate import cumulative_trapezoid

# --- constants of the standard (SI) -------------------------------------------------
BOLTZMANN = 1.380622e-23  # J/K
AVOGADRO = 6.022169e23  # 1/mol
GAS_CONSTANT = 8.31432  # J/(mol K)
G0 = 9.80665  # m/s^2
EARTH_RADIUS = 6.356766e6  # r0, m
M0 = 0.0289644  # kg/mol, sea-level mean molar mass
MOLAR_MASS = {
    "N2": 0.0280134,
    "O": 0.0159994,
    "O2": 0.0319988,
    "Ar": 0.039948,
    "He": 0.0040026,
    "H": 0.00100797,
}
N_86 = {"N2": 1.129794e20, "O": 8.6e16, "O2": 3.030898e19, "Ar": 1.351400e18, "He": 7.5817e14}
N_H_500 = 8.0e10  # m^-3
PHI_H = 7.2e11  # m^-2 s^-1
ALPHA = {"O": 0.0, "O2": 0.0, "Ar": 0.0, "He": -0.4, "H": -0.25}
A_DIFF = {"O": 6.986e20, "O2": 4.863e20, "Ar": 4.487e20, "He": 1.7e21, "H": 3.305e21}  # m^-1 s^-1
B_DIFF = {"O": 0.75, "O2": 0.75, "Ar": 0.87, "He": 0.691, "H": 0.5}
# Table 7, converted from km to m: Q [m^-3], U [m], W [m^-3]
Q_FLUX = {"O": -5.809644e-13, "O2": 1.366212e-13, "Ar": 9.434079e-14, "He": -2.457369e-13}
U_FLUX = {"O": 56.90311e3, "O2": 86e3, "Ar": 86e3, "He": 86e3}
W_FLUX = {"O": 2.706240e-14, "O2": 8.333333e-14, "Ar": 8.333333e-14, "He": 6.666667e-13}
Q2_O, U2_O, W2_O = -3.416248e-12, 97e3, 5.008765e-13

Z7, Z8, Z9, Z10, Z11, Z12 = 86e3, 91e3, 110e3, 120e3, 500e3, 1000e3
T7, T9, T10, T_INF = 186.8673, 240.0, 360.0, 1000.0
TC, A_ELL, B_ELL = 263.1905, -76.3232, -19942.9  # K, K, m
LK9 = 12.0e-3  # K/m
LAMBDA = LK9 / (T_INF - T10)  # 1/m


def temperature(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kinetic temperature [K] and dT/dZ [K/m] at geometric altitude z [m] (eqs. 27-32)."""
    t = np.empty_like(z)
    dt = np.empty_like(z)
    m1 = z <= Z8
    t[m1], dt[m1] = T7, 0.0
    m2 = (z > Z8) & (z <= Z9)
    x = (z[m2] - Z8) / B_ELL
    root = np.sqrt(1.0 - x * x)
    t[m2] = TC + A_ELL * root
    dt[m2] = -A_ELL / B_ELL * x / root
    m3 = (z > Z9) & (z <= Z10)
    t[m3], dt[m3] = T9 + LK9 * (z[m3] - Z9), LK9
    m4 = z > Z10
    xi = (z[m4] - Z10) * (EARTH_RADIUS + Z10) / (EARTH_RADIUS + z[m4])
    t[m4] = T_INF - (T_INF - T10) * np.exp(-LAMBDA * xi)
    dt[m4] = (
        LAMBDA
        * (T_INF - T10)
        * ((EARTH_RADIUS + Z10) / (EARTH_RADIUS + z[m4])) ** 2
        * np.exp(-LAMBDA * xi)
    )
    return t, dt


def gravity(z: np.ndarray) -> np.ndarray:
    """g(Z) = g0 (r0/(r0+Z))^2, eq. 17."""
    return G0 * (EARTH_RADIUS / (EARTH_RADIUS + z)) ** 2


def eddy_diffusion(z: np.ndarray) -> np.ndarray:
    """K(Z) [m^2/s], eqs. 7a-7c: 120 below 95 km, decaying to 0 at 115 km, 0 above."""
    k = np.zeros_like(z)
    k[z < 95e3] = 120.0
    mid = (z >= 95e3) & (z < 115e3)
    k[mid] = 120.0 * np.exp(1.0 - 4e8 / (4e8 - (z[mid] - 95e3) ** 2))
    return k


def flux_term(species: str, z: np.ndarray) -> np.ndarray:
    """Empirical vertical-flux term v_i/(D_i+K) [1/m], eq. 37 and Table 7 (0 above 150 km)."""
    dz = z - U_FLUX[species]
    term = Q_FLUX[species] * dz**2 * np.exp(-W_FLUX[species] * dz**3)
    if species == "O":
        low = z <= U2_O
        du = U2_O - z[low]
        term[low] += Q2_O * du**2 * np.exp(-W2_O * du**3)
    term[z > 150e3] = 0.0
    return term


def compute(step: float = 5.0) -> dict[str, np.ndarray]:
    """Integrate the standard's equations from 86 km to 1000 km on a ``step`` [m] grid."""
    z = np.arange(Z7, Z12 + 0.5 * step, step)
    t, dt = temperature(z)
    g = gravity(z)
    k = eddy_diffusion(z)
    mean_mass = np.where(z <= 100e3, M0, MOLAR_MASS["N2"])
    n: dict[str, np.ndarray] = {}

    def integrate(integrand: np.ndarray) -> np.ndarray:
        return cumulative_trapezoid(integrand, z, initial=0.0)

    n["N2"] = N_86["N2"] * (T7 / t) * np.exp(-integrate(mean_mass * g / (GAS_CONSTANT * t)))
    below_115 = z < 115e3
    for species in ("O", "O2", "Ar", "He"):
        background = n["N2"] if species in ("O", "O2") else n["N2"] + n["O"] + n["O2"]
        d = A_DIFF[species] / background * (t / 273.15) ** B_DIFF[species]
        # eddy-term molar mass M: M0 up to 100 km; above, the mean molar mass of the
        # background gas (N2 for O and O2; N2 + O + O2 for Ar and He)
        if species in ("O", "O2"):
            background_mass = MOLAR_MASS["N2"]
        else:
            background_mass = sum(n[s] * MOLAR_MASS[s] for s in ("N2", "O", "O2")) / background
        m_eddy = np.where(z <= 100e3, M0, background_mass)
        mi, alpha = MOLAR_MASS[species], ALPHA[species]
        f_low = (
            g
            * d
            / ((d + k) * GAS_CONSTANT * t)
            * (mi + m_eddy * k / d + alpha * GAS_CONSTANT * dt / g)
        )
        f_high = g / (GAS_CONSTANT * t) * (mi + alpha * GAS_CONSTANT * dt / g)
        f = np.where(below_115, f_low, f_high) + flux_term(species, z)
        n[species] = N_86[species] * (T7 / t) * np.exp(-integrate(f))

    # hydrogen, eqs. 38-40
    n_h = np.zeros_like(z)
    i500 = int(round((Z11 - Z7) / step))
    tau = integrate(MOLAR_MASS["H"] * g / (GAS_CONSTANT * t))
    tau = tau - tau[i500]  # tau(Z) = int_{500 km}^{Z}
    t11 = t[i500]
    background = n["N2"] + n["O"] + n["O2"] + n["Ar"] + n["He"]
    d_h = A_DIFF["H"] / background * (t / 273.15) ** B_DIFF["H"]
    alpha_h = ALPHA["H"]
    integrand = PHI_H / d_h * (t / t11) ** (1.0 + alpha_h) * np.exp(tau)
    cumulative = integrate(integrand)
    flux_integral = np.where(z <= Z11, cumulative[i500] - cumulative, 0.0)  # int_Z^{500}
    n_h = (N_H_500 + flux_integral) * (t11 / t) ** (1.0 + alpha_h) * np.exp(-tau)
    n_h[z < 150e3] = 0.0
    n["H"] = n_h

    species = ("N2", "O", "O2", "Ar", "He", "H")
    n_total = sum(n[s] for s in species)
    pressure = n_total * BOLTZMANN * t
    density = sum(n[s] * MOLAR_MASS[s] for s in species) / AVOGADRO
    return {
        "z": z,
        "temperature": t,
        "pressure": pressure,
        "density": density,
        "mean_molar_mass": density * AVOGADRO / n_total,
        **{f"n_{s}": n[s] for s in species},
    }


# Table I of the standard at geometric altitudes (as printed; src/spaceflight/data/us76)
TABLE_I = {
    100e3: (195.08, 3.2011e-2, 5.604e-7),
    150e3: (634.39, 4.5422e-4, 2.076e-9),
    300e3: (976.01, 8.7704e-6, 1.916e-11),
    500e3: (999.24, 3.0236e-7, 5.215e-13),
    1000e3: (1000.0, 7.5138e-9, 3.561e-15),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with Table I only")
    parser.add_argument("--step", type=float, default=5.0, help="integration step [m]")
    parser.add_argument("--spacing", type=float, default=500.0, help="output spacing [m]")
    args = parser.parse_args()
    data = compute(args.step)
    for z_ref, (t_ref, p_ref, rho_ref) in TABLE_I.items():
        i = int(round((z_ref - Z7) / args.step))
        print(
            f"{z_ref / 1e3:7.1f} km  T {data['temperature'][i]:9.3f} ({t_ref})  "
            f"p {data['pressure'][i]:.5e} ({p_ref:.5e}, {data['pressure'][i] / p_ref - 1:+.2e})  "
            f"rho {data['density'][i]:.4e} ({rho_ref:.4e}, {data['density'][i] / rho_ref - 1:+.2e})"
        )
    if args.check:
        return
    every = int(round(args.spacing / args.step))
    keys = [
        "z",
        "temperature",
        "pressure",
        "density",
        "mean_molar_mass",
        "n_N2",
        "n_O",
        "n_O2",
        "n_Ar",
        "n_He",
        "n_H",
    ]
    header = (
        "geometric_altitude_m,temperature_K,pressure_Pa,density_kg_m3,mean_molar_mass_kg_mol,"
        "n_N2_m3,n_O_m3,n_O2_m3,n_Ar_m3,n_He_m3,n_H_m3"
    )
    table = np.column_stack([data[k][::every] for k in keys])
    out = Path(__file__).resolve().parents[1] / "src/spaceflight/data/us76/us76_upper.csv"
    comment = (
        "# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562) above 86 km, generated by "
        f"tools/generate_us76_table.py (trapezoidal step {args.step} m). Geometric altitude.\n"
    )
    with out.open("w") as handle:
        handle.write(comment)
        np.savetxt(handle, table, delimiter=",", header=header, comments="", fmt="%.10e")
    print(f"wrote {out} ({table.shape[0]} rows)")


if __name__ == "__main__":
    main()
