"""Seed 003 Figs. 1-2 quantities from a sweep's rows: the dry mass of the sizing law, the
residual payload, the mass fractions, and the figures' layout.

Reference numbers: the seed's sized vehicle, m0 = 90,035 kg with final mass 24,189 kg
(sec. IV.I), under the seed's dry-mass law (15 % of Skylon's 325 t plus 4.44 % per
100 t below it): m_dry = 90,035 (0.15 + 0.0444 x 2.34965) = 22,898 kg, so the final mass
holds the 1 t payload with 291 kg to spare (payload 1,291 kg above the dry mass) and the
final mass fraction is 26.87 %. C3 of a circular orbit is -mu/a (Vallado eq. 2-46).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from matplotlib.figure import Figure

from spaceflight.analysis.payload_energy import EnergySeries, payload_energy_table
from spaceflight.plots.layout_check import layout_problems
from spaceflight.plots.payload_energy import plot_payload_energy, plot_upper_stage_energy

MU = 3.986004418e14  # WGS-84, [m^3/s^2]
A_200 = 6378137.0 + 200e3  # [m]


def _runs() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "orbit_characteristic_energy_m2_s2": [-MU / (A_200 + 100e3), -MU / A_200],
            "mass_kg": [23_900.0, 24_189.0],
            "parameter_initial_mass_kg": [90_035.0, 90_035.0],
            "converged": [True, True],
        }
    )


def test_table_gives_the_seed_vehicle_dry_mass_payload_and_fractions() -> None:
    table = payload_energy_table(_runs())
    assert list(table["c3_m2_s2"]) == sorted(table["c3_m2_s2"])  # by rising energy
    seed = table.iloc[0]  # the 200 km orbit: the lower energy
    assert seed["c3_m2_s2"] == pytest.approx(-60.59e6, rel=1e-3)
    assert seed["dry_mass_kg"] == pytest.approx(22_898.0, abs=1.0)
    assert seed["payload_kg"] == pytest.approx(1_291.0, abs=1.0)
    assert seed["mass_fraction"] == pytest.approx(0.2687, abs=1e-4)
    assert seed["dry_fraction"] == pytest.approx(22_898.0 / 90_035.0, abs=1e-5)


def test_table_leaves_out_unconverged_rows_and_names_a_missing_column() -> None:
    runs = _runs().assign(converged=[False, True])
    assert len(payload_energy_table(runs)) == 1
    with pytest.raises(KeyError, match="orbit_characteristic_energy_m2_s2"):
        payload_energy_table(runs.drop(columns="orbit_characteristic_energy_m2_s2"))
    upper = payload_energy_table(runs.drop(columns="parameter_initial_mass_kg"))
    assert "payload_kg" not in upper and list(upper["final_mass_kg"]) == [24_189.0]


def test_figures_are_written_with_a_clean_layout(tmp_path: Path, monkeypatch) -> None:
    problems: dict[str, list[str]] = {}
    original = Figure.savefig

    def savefig(self: Figure, fname, *args, **kwargs):  # noqa: ANN001, ANN202
        problems[Path(fname).name] = layout_problems(self)
        return original(self, fname, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    ssto = [EnergySeries("SSTO", payload_energy_table(_runs()))]
    upper = [EnergySeries("upper stage", payload_energy_table(
        _runs().drop(columns="parameter_initial_mass_kg")))]  # fmt: skip
    one = plot_payload_energy(ssto, tmp_path / "payload_energy.png")
    two = plot_upper_stage_energy(ssto, upper, tmp_path / "upper_stage_energy.png")
    assert one.is_file() and two.is_file()
    assert problems == {"payload_energy.png": [], "upper_stage_energy.png": []}


def test_command_draws_both_figures_from_sweep_folders(tmp_path: Path, capsys) -> None:
    from spaceflight.cli.main import main

    for name, runs in (("li", _runs()), ("us", _runs().drop(columns="parameter_initial_mass_kg"))):
        (tmp_path / name).mkdir()
        runs.to_csv(tmp_path / name / "runs.csv", index=False)
    out = tmp_path / "figures"
    status = main(["payload-energy", f"SSTO={tmp_path / 'li'}", "--upper",
                   f"upper stage={tmp_path / 'us'}", "--out", str(out)])  # fmt: skip
    assert status == 0
    assert (out / "payload_energy.png").is_file() and (out / "upper_stage_energy.png").is_file()
    printed = capsys.readouterr().out
    assert "payload_kg" in printed and "22898" in printed  # the seed vehicle's dry mass


def test_command_names_a_bad_sweep_argument(tmp_path: Path, capsys) -> None:
    from spaceflight.cli.main import main

    assert main(["payload-energy", str(tmp_path)]) == 2
    assert "LABEL=SWEEP_DIR" in capsys.readouterr().err
    assert main(["payload-energy", f"SSTO={tmp_path}"]) == 2
    assert "runs.csv" in capsys.readouterr().err
