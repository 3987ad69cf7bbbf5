"""Monte Carlo dispersion analysis of point-mass cases, run as one batch.

The dispersed runs go through :func:`spaceflight.simulate.batch.integrate_batch`: the
same compiled model as single runs, mapped over the batch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from spaceflight.mission.initial_state import initial_state
from spaceflight.mission.point_mass import PointMassCase
from spaceflight.simulate.batch import BatchResult, integrate_batch
from spaceflight.simulate.engine import compile_system
from spaceflight.simulate.mission import CONSTRAINT_COLUMNS, settings_of
from spaceflight.simulate.point_mass_build import build_system


@dataclass(frozen=True)
class Dispersions:
    """Uniform dispersions, as half-widths.

    Parameters
    ----------
    flight_path_angle : float
        Initial flight-path angle, :math:`\\pm` [rad].
    density : float
        Atmospheric density factor :math:`1 \\pm` this, [-].
    lift : float
        Lift-coefficient factor :math:`1 \\pm` this, [-].
    drag : float
        Drag-coefficient factor :math:`1 \\pm` this, [-].
    """

    flight_path_angle: float = np.radians(0.1)
    density: float = 0.10
    lift: float = 0.05
    drag: float = 0.0


@dataclass(frozen=True)
class MonteCarloResult:
    """Per-run table (one row per run) and the batch's raw arrays."""

    runs: pd.DataFrame
    batch: BatchResult
    backend: str

    def statistics(self) -> pd.DataFrame:
        """Mean, standard deviation, min, 1 %, 50 %, 99 % and max of each column."""
        numeric = self.runs.select_dtypes("number")
        return numeric.describe(percentiles=[0.01, 0.5, 0.99]).T


def monte_carlo(
    case: PointMassCase,
    runs: int = 1000,
    dispersions: Dispersions = Dispersions(),
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> MonteCarloResult:
    """Run ``runs`` dispersed copies of a point-mass case in one batch.

    Run 0 is the nominal case; the others draw each dispersion uniformly and
    independently (NumPy ``default_rng(seed)``).

    Returns
    -------
    MonteCarloResult
        ``runs`` table columns: the dispersed inputs (``dfpa_deg``, ``density_factor``,
        ``lift_factor``, ``drag_factor``), ``end_event``, ``end_time_s``, the final
        ``altitude_m``, ``mach``, ``latitude_deg``, ``longitude_deg``, and the peaks
        ``max_heat_flux_W_m2``, ``max_dynamic_pressure_Pa``, ``max_load_factor_g``.
        The peaks of the case's constrained outputs are located between the steps as a
        single run's constraint peaks are (run 0 gives the single run's figures); the
        others are the largest values at the integrator's accepted steps.
    """
    if runs < 1:
        raise ValueError(f"runs must be >= 1, got {runs}")
    if not isinstance(case, PointMassCase):
        kind = getattr(case, "kind", type(case).__name__)
        raise TypeError(
            f"monte_carlo applies to point-mass cases, not {kind!r} (spaceflight.monte_carlo"
            " checks the kind and raises spaceflight.CaseError)"
        )
    if case.phases:
        raise ValueError(
            f"case {case.name!r} has {len(case.phases)} phases: monte_carlo runs single-phase "
            "cases only (multi-phase batches come with the dispersion issue)"
        )
    system = build_system(case)
    fns = system.functions
    x0 = initial_state(case, system.model).state_vector(case.simulation.formulation)
    if case.simulation.formulation != "spherical":
        raise ValueError(
            "monte_carlo disperses the flight-path angle of the spherical state: "
            "use simulation.formulation = 'spherical'"
        )
    rng = np.random.default_rng(seed)
    draw = lambda half: rng.uniform(-half, half, runs) if half else np.zeros(runs)  # noqa: E731
    dfpa, dden, dlift, ddrag = (
        draw(dispersions.flight_path_angle),
        draw(dispersions.density),
        draw(dispersions.lift),
        draw(dispersions.drag),
    )
    for a in (dfpa, dden, dlift, ddrag):
        a[0] = 0.0
    states = np.tile(x0, (runs, 1))
    states[:, 4] += dfpa
    params = np.tile(system.nominal_parameters(), (runs, 1))
    names = system.parameter_names
    params[:, names.index("density_scale")] *= 1.0 + dden
    params[:, names.index("lift_scale")] *= 1.0 + dlift
    params[:, names.index("drag_scale")] *= 1.0 + ddrag
    settings = settings_of(case)
    compiled = compile_system(fns, settings)
    refine = tuple(
        c for n, c in CONSTRAINT_COLUMNS.items() if getattr(case.constraints, n) is not None
    )
    batch = integrate_batch(
        fns, states, params, case.events.max_time, settings, compiled, progress, refine
    )
    col = {n: i for i, n in enumerate(fns.output_names)}
    table = pd.DataFrame(
        {
            "dfpa_deg": np.degrees(dfpa),
            "density_factor": 1.0 + dden,
            "lift_factor": 1.0 + dlift,
            "drag_factor": 1.0 + ddrag,
            "end_event": batch.end_event,
            "end_time_s": batch.end_time,
        }
    )
    for name in ("altitude_m", "mach", "latitude_deg", "longitude_deg", "velocity_mps"):
        table[name] = batch.end_outputs[:, col[name]]
    for name in ("heat_flux_W_m2", "dynamic_pressure_Pa", "load_factor_g"):
        refined = batch.refined_peaks.get(name)
        peaks = batch.peak_outputs[:, col[name]] if refined is None else refined[:, 0]
        table["max_" + name] = peaks
    table["failure"] = batch.failure
    return MonteCarloResult(table, batch, compiled.backend)
