"""A plain NumPy/SciPy right-hand side of the 3-DoF spherical point-mass equations.

BASELINE ONLY: this file exists so that ``bench_hermes_solve_ivp.py`` can time a
conventional ``scipy.integrate.solve_ivp`` implementation of the *same* equations
against the package's compiled CasADi model. It is deliberately a second, independent
copy of the physics and must never be imported by the package (DESIGN.md principle 1:
inside ``spaceflight`` every model has one implementation).

What it implements, matching ``spaceflight.dynamics.point_mass_spherical.derivative``
for an unpowered glider:

* spherical kinematics and dynamics over a rotating oblate Earth (Vinh, Busemann & Culp
  1980, eqs. 2.19-2.20; seed 001 eqs. 4-6 with eq. 5 corrected);
* J2 gravity in radial / north components (Vallado 2013, eq. 8-20 gradient);
* geodetic altitude above the spheroid by Bowring's iteration (3 iterations, as the
  package);
* US76: the seven geopotential layers below 86 km written out (NOAA-S/T 76-1562,
  eqs. 18, 23, 33a-b, 42), above 86 km ``numpy.interp`` of ln p and ln rho from the
  package's own table ``spaceflight/data/us76/us76_upper.csv`` (linear where the
  package uses a cubic B-spline); speed of sound sqrt(1.4 p / rho) as the package;
* Hermes lift and drag from the package's grid (``hermes_aero_table().grids`` and
  ``.coefficients``) through ``scipy.interpolate.RegularGridInterpolator`` (linear,
  inputs clamped to the grid as the package does) -- or, with ``hand_bilinear=True``,
  through a hand-written bilinear interpolation of the same grid (``bisect`` + weights),
  the faster choice a careful NumPy user would make (RegularGridInterpolator costs about
  60 us per call, most of this right-hand side);
* angle of attack linear in Mach (``numpy.interp``, clamped ends) and the bank law linear
  in time, both read from the built system's guidance laws.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from spaceflight.environment.us76 import load_upper_table
from spaceflight.simulate.point_mass_build import PointMassSystem
from spaceflight.vehicle.hermes import hermes_aero_table

# US76 constants (NOAA-S/T 76-1562, Tables 3-4)
G0 = 9.80665
R_STAR = 8.31432
M0 = 0.0289644
R0 = 6356766.0
GAMMA = 1.4
LAYER_BASES = (0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0, 84852.0)
LAYER_GRADIENTS = (-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002)


def _layer_bases() -> tuple[list[float], list[float]]:
    temperatures, pressures = [288.15], [101325.0]
    k = G0 * M0 / R_STAR
    for i, lapse in enumerate(LAYER_GRADIENTS):
        dh = LAYER_BASES[i + 1] - LAYER_BASES[i]
        t_b = temperatures[-1]
        t_top = t_b + lapse * dh
        if lapse == 0.0:
            p_top = pressures[-1] * math.exp(-k * dh / t_b)
        else:
            p_top = pressures[-1] * (t_b / t_top) ** (k / lapse)
        temperatures.append(t_top)
        pressures.append(p_top)
    return temperatures, pressures


@dataclass
class NumpyPointMass:
    """``f(t, x)`` of the spherical state (r, lon, lat, V, gamma, chi, m) for solve_ivp."""

    mu: float
    equatorial_radius: float
    polar_radius: float
    j2: float
    omega: float
    area: float
    aoa_mach: np.ndarray
    aoa_values: np.ndarray
    aoa_scale: float
    aoa_offset: float
    bank_start: float
    bank_end: float
    bank_t0: float
    bank_t1: float
    target_altitude: float
    hand_bilinear: bool = False

    @classmethod
    def from_system(cls, system: PointMassSystem, hand_bilinear: bool = False) -> NumpyPointMass:
        model = system.model
        case = system.case
        if system.bank.variable != "time" or system.reversal is not None:
            raise ValueError("baseline supports a bank law linear in time without reversals")
        if getattr(model, "propulsion", None) is not None or case.environment.atmosphere != "us76":
            raise ValueError("baseline supports an unpowered glider in US76 only")
        self = cls(
            mu=model.gravity.mu, equatorial_radius=model.shape.equatorial_radius,
            polar_radius=model.shape.polar_radius, j2=model.gravity.j2,
            omega=model.rotation_rate, area=model.reference_area,
            aoa_mach=np.asarray(system.schedule.mach, float),
            aoa_values=np.asarray(system.schedule.angle_of_attack, float),
            aoa_scale=system.schedule.scale, aoa_offset=system.schedule.offset,
            bank_start=system.bank.start_value, bank_end=system.bank.end_value,
            bank_t0=system.bank.start, bank_t1=system.bank.end,
            target_altitude=case.events.target_altitude, hand_bilinear=hand_bilinear,
        )
        table = hermes_aero_table(case.vehicle.aero_interpolation)
        mach_grid, alpha_grid = (np.asarray(g, float) for g in table.grids)
        self._mach_lim = (mach_grid[0], mach_grid[-1])
        self._alpha_lim = (alpha_grid[0], alpha_grid[-1])
        self._cl = RegularGridInterpolator((mach_grid, alpha_grid), table.coefficients["CL"])
        self._cd = RegularGridInterpolator((mach_grid, alpha_grid), table.coefficients["CD"])
        self._mach_grid, self._alpha_grid = mach_grid.tolist(), alpha_grid.tolist()
        self._cl_rows = np.asarray(table.coefficients["CL"]).tolist()
        self._cd_rows = np.asarray(table.coefficients["CD"]).tolist()
        upper = load_upper_table()
        self._z_up = upper["geometric_altitude_m"]
        self._lnp_up = np.log(upper["pressure_Pa"])
        self._lnrho_up = np.log(upper["density_kg_m3"])
        self._t_base, self._p_base = _layer_bases()
        self._e2 = 1.0 - (self.polar_radius / self.equatorial_radius) ** 2
        return self

    # ------------------------------------------------------------------ environment
    def altitude(self, r: float, lat: float) -> float:
        """Geodetic height above the spheroid (Bowring 1976, 3 iterations)."""
        a, b, e2 = self.equatorial_radius, self.polar_radius, self._e2
        rho, z = r * math.cos(lat), r * math.sin(lat)
        ep2 = e2 / (1.0 - e2)
        beta = math.atan2(a * z, b * rho)
        phi = beta
        for _ in range(3):
            phi = math.atan2(z + ep2 * b * math.sin(beta) ** 3, rho - e2 * a * math.cos(beta) ** 3)
            beta = math.atan2(b * math.sin(phi), a * math.cos(phi))
        s = math.sin(phi)
        return rho * math.cos(phi) + z * s - a * math.sqrt(1.0 - e2 * s * s)

    def atmosphere(self, h: float) -> tuple[float, float]:
        """US76 density [kg/m^3] and speed of sound [m/s] at geometric altitude h [m]."""
        if h < 86e3:
            hp = R0 * h / (R0 + h)
            i = max(0, min(int(np.searchsorted(LAYER_BASES, hp, side="right")) - 1, 6))
            lapse, t_b, p_b = LAYER_GRADIENTS[i], self._t_base[i], self._p_base[i]
            dh = hp - LAYER_BASES[i]
            t_m = t_b + lapse * dh
            if lapse == 0.0:
                p = p_b * math.exp(-G0 * M0 * dh / (R_STAR * t_b))
            else:
                p = p_b * (t_b / t_m) ** (G0 * M0 / (R_STAR * lapse))
            rho = p * M0 / (R_STAR * t_m)
        else:
            hz = min(h, 1000e3)
            p = math.exp(np.interp(hz, self._z_up, self._lnp_up))
            rho = math.exp(np.interp(hz, self._z_up, self._lnrho_up))
        return rho, math.sqrt(GAMMA * p / rho)

    def gravity(self, r: float, lat: float) -> tuple[float, float]:
        """J2 gravity (radial, north) [m/s^2]."""
        s = math.sin(lat)
        k = self.j2 * (self.equatorial_radius / r) ** 2
        g_r = -self.mu / r**2 * (1.0 - 1.5 * k * (3.0 * s * s - 1.0))
        g_n = -3.0 * self.mu / r**2 * k * s * math.cos(lat)
        return g_r, g_n

    def coefficients(self, mach: float, alpha: float) -> tuple[float, float]:
        """CL, CD at clamped (Mach, alpha [rad])."""
        m = min(max(mach, self._mach_lim[0]), self._mach_lim[1])
        a = min(max(alpha, self._alpha_lim[0]), self._alpha_lim[1])
        if not self.hand_bilinear:
            point = np.array([[m, a]])
            return float(self._cl(point)[0]), float(self._cd(point)[0])
        mg, ag = self._mach_grid, self._alpha_grid
        i = min(max(bisect.bisect_right(mg, m) - 1, 0), len(mg) - 2)
        j = min(max(bisect.bisect_right(ag, a) - 1, 0), len(ag) - 2)
        u = (m - mg[i]) / (mg[i + 1] - mg[i])
        w = (a - ag[j]) / (ag[j + 1] - ag[j])
        out = []
        for rows in (self._cl_rows, self._cd_rows):
            lo, hi = rows[i], rows[i + 1]
            out.append((1 - u) * ((1 - w) * lo[j] + w * lo[j + 1])
                       + u * ((1 - w) * hi[j] + w * hi[j + 1]))
        return out[0], out[1]

    # ------------------------------------------------------------------ guidance
    def controls(self, t: float, mach: float) -> tuple[float, float]:
        m = min(max(mach, self.aoa_mach[0]), self.aoa_mach[-1])
        table = float(np.interp(m, self.aoa_mach, self.aoa_values))
        alpha = self.aoa_scale * table + self.aoa_offset
        frac = min(max((t - self.bank_t0) / (self.bank_t1 - self.bank_t0), 0.0), 1.0)
        return alpha, self.bank_start + (self.bank_end - self.bank_start) * frac

    # ------------------------------------------------------------------ equations
    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        r, _, lat, v, gam, chi, m = x
        h = self.altitude(r, lat)
        rho, a = self.atmosphere(h)
        mach = v / a
        alpha, bank = self.controls(t, mach)
        cl, cd_ = self.coefficients(mach, alpha)
        qs = 0.5 * rho * v * v * self.area
        lift, drag = qs * cl, qs * cd_
        g_r, g_n = self.gravity(r, lat)
        om = self.omega
        sg, cg = math.sin(gam), math.cos(gam)
        sc, cc = math.sin(chi), math.cos(chi)
        sd, cd = math.sin(lat), math.cos(lat)
        r_dot = v * sg
        lon_dot = v * cg * sc / (r * cd)
        lat_dot = v * cg * cc / r
        v_dot = (-drag / m + g_r * sg + g_n * cg * cc
                 + om**2 * r * cd * (sg * cd - cg * sd * cc))
        gam_dot = (lift * math.cos(bank) / m + g_r * cg - g_n * sg * cc + v * v / r * cg
                   + 2.0 * om * v * cd * sc + om**2 * r * cd * (cg * cd + sg * sd * cc)) / v
        chi_dot = (lift * math.sin(bank) / m - g_n * sc + v * v / r * cg * cg * sc * sd / cd
                   - 2.0 * om * v * (sg * cc * cd - cg * sd) + om**2 * r * sd * cd * sc) / (v * cg)
        return np.array([r_dot, lon_dot, lat_dot, v_dot, gam_dot, chi_dot, 0.0])

    def target_event(self, t: float, x: np.ndarray) -> float:
        """Altitude above the target [m] (terminal, falling)."""
        return self.altitude(x[0], x[2]) - self.target_altitude
