"""Payload and mass fraction of a swept optimum against the orbit's characteristic
energy (seed 003 sec. IV.II, Figs. 1-2).

:func:`payload_energy_table` turns the rows of a sweep of an ``optimize`` case
(``runs.csv`` of ``spaceflight sweep``: one row per target orbit, with the optimum's
``orbit_characteristic_energy_m2_s2``, final ``mass_kg`` and, for a sized vehicle,
``parameter_initial_mass_kg``) into the quantities of the seed's figures: the final mass,
the dry mass of the vehicle (:func:`spaceflight.vehicle.ssto.dry_mass` of its initial
mass), the residual payload (final minus dry mass) and the mass fractions.

The characteristic energy is :math:`C_3 = v^2 - 2\\mu/r = -\\mu/a` (inertial speed
:math:`v`, radius :math:`r`; Vallado, *Fundamentals of Astrodynamics and Applications*,
4th ed., eq. 2-46 and sec. 2.3). The seed writes :math:`C_3 = v^2 - \\mu_E/r`
(sec. IV.II), a slip: that is zero on every circular orbit, and its Figs. 1-2 place the
200-600 km circular orbits at distinct negative energies.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from spaceflight.vehicle.ssto import dry_mass

__all__ = ["EnergySeries", "payload_energy_table"]

#: runs.csv columns read, SI
C3_COLUMN = "orbit_characteristic_energy_m2_s2"
FINAL_MASS_COLUMN = "mass_kg"
INITIAL_MASS_COLUMN = "parameter_initial_mass_kg"


@dataclass(frozen=True)
class EnergySeries:
    """One curve of Figs. 1-2: a vehicle (or a vehicle with its upper stage) swept over
    target orbits.

    Attributes
    ----------
    label : str
        Legend text.
    table : pandas.DataFrame
        :func:`payload_energy_table` of the sweep's rows.
    """

    label: str
    table: pd.DataFrame


def payload_energy_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The seed's Fig. 1-2 quantities of a sweep's converged rows, by rising C3.

    Parameters
    ----------
    runs : pandas.DataFrame
        A sweep's rows (``runs.csv``) with ``orbit_characteristic_energy_m2_s2``
        [m^2/s^2], ``mass_kg`` (final) [kg], ``converged``, and optionally
        ``parameter_initial_mass_kg`` [kg] (a vehicle of the SSTO sizing law).

    Returns
    -------
    pandas.DataFrame
        ``c3_m2_s2``, ``final_mass_kg``; with an initial mass also ``initial_mass_kg``,
        ``dry_mass_kg`` (seed sec. IV.I law), ``payload_kg`` (final - dry),
        ``mass_fraction`` (final / initial) and ``dry_fraction`` (dry / initial). Rows
        that did not converge are left out.

    Raises
    ------
    KeyError
        A column named above is missing (names it).
    """
    for column in (C3_COLUMN, FINAL_MASS_COLUMN):
        if column not in runs:
            raise KeyError(f"runs: no column {column!r} (a sweep of an optimize case has it)")
    rows = runs[runs["converged"].astype(bool)] if "converged" in runs else runs
    out = pd.DataFrame(
        {
            "c3_m2_s2": rows[C3_COLUMN].to_numpy(float),
            "final_mass_kg": rows[FINAL_MASS_COLUMN].to_numpy(float),
        }
    )
    if INITIAL_MASS_COLUMN in rows:
        m0 = rows[INITIAL_MASS_COLUMN].to_numpy(float)
        dry = np.asarray([float(dry_mass(m)) for m in m0])
        out["initial_mass_kg"] = m0
        out["dry_mass_kg"] = dry
        out["payload_kg"] = out["final_mass_kg"] - dry
        out["mass_fraction"] = out["final_mass_kg"] / m0
        out["dry_fraction"] = dry / m0
    return out.sort_values("c3_m2_s2", ignore_index=True)
