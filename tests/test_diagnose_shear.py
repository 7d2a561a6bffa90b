"""The diagnosis finds effects hidden in probe shear data (real runs of the bond driver).

Each test plants one catalog effect with ``ricecal run``, adds 2 % measurement noise, and
hands only the CSV and the baseline (weak joint bonds: 2e5 Pa, where the peak force follows
the strength) to ``ricecal diagnose``. Blade speeds 0.02-0.16 m/s keep the runs short.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.diagnose_kit import KEYS, diagnose, plant

pytestmark = pytest.mark.liggghts

BASE = {"state": "broken_breast", "sn": 1.07e9, "st": 1.08e9, "sigma_c": 2.0e5, "tau_c": 2.0e5}
SPEEDS = {"blade_speed": [0.02, 0.04, 0.08, 0.16]}
SPEC = {"name": "shear-speeds", "test": "shear", "response": "peak_force_N",
        "conditions": ["blade_speed"], "baseline": BASE, "replicates": 3}


def test_a_rate_dependent_bond_is_found_and_halves_the_held_out_error(tmp_path: Path,
                                                                         cli) -> None:
    plant(cli, tmp_path, "shear", BASE | {"bond_rate_exponent": 0.3, "bond_rate_reference": 1.0},
          SPEEDS, 5, "peak_force_N", 0.02, seed=101)
    record = diagnose(cli, tmp_path, SPEC)
    assert set(record) == KEYS
    assert record["discrepancy"] is True
    assert record["cause"] == "rate_dependent_bond"
    assert record["ranking"][0]["cause"] == "rate_dependent_bond"
    assert record["extension"]["name"] == "rate_dependent_bond"
    assert abs(record["extension"]["params"]["bond_rate_exponent"] - 0.3) <= 0.1  # planted 0.3
    assert record["gain"]["ratio"] <= 0.5 and record["gain"]["ci95"][1] < 1
    assert (tmp_path / "diagnosis" / "report.md").is_file()
    for plot in ("measured_vs_simulated", "residuals", "candidates"):
        assert (tmp_path / "diagnosis" / f"{plot}.png").is_file()


def test_a_seed_to_seed_strength_scatter_is_found_by_its_spread(tmp_path: Path, cli) -> None:
    """A spread-type cause: the joint strengths scatter from seed to seed (Weibull, CV 0.35,
    as measured seed crush forces do); the means hardly move, the measured spread is several
    times the simulated one. Fifteen specimens per speed: a spread is measured from the
    specimens' own scatter, and at ten the gain's interval stays below 1 in about 4 plantings
    of 5 (studies/diagnose/journal.md); six simulated runs per cell, since the emulated SD
    comes from the runs' scatter too."""
    plant(cli, tmp_path, "shear", BASE | {"bond_strength_cv": 0.35}, SPEEDS, 15,
          "peak_force_N", 0.02, seed=102)
    record = diagnose(cli, tmp_path, SPEC | {"replicates": 6})
    spread = [t for t in record["residual_tests"] if t["kind"] == "spread" and not t["column"]]
    assert spread and spread[0]["p"] < 0.05 and spread[0]["effect"] > 1.5
    assert record["cause"] == "bond_strength_scatter"
    assert 0.2 <= record["extension"]["params"]["bond_strength_cv"] <= 0.5  # planted 0.35
    assert record["gain"]["ratio"] <= 0.5 and record["gain"]["ci95"][1] < 1
    assert "distance between the predicted and the measured distribution" in \
        (tmp_path / "diagnosis" / "report.md").read_text()


def test_the_baseline_itself_plus_noise_is_no_discrepancy(tmp_path: Path, cli) -> None:
    plant(cli, tmp_path, "shear", BASE, SPEEDS, 5, "peak_force_N", 0.02, seed=103)
    record = diagnose(cli, tmp_path, SPEC)
    assert record["discrepancy"] is False
    assert record["cause"] is None and record["extension"] is None and record["gain"] is None
    assert record["ranking"] == []
    assert "No discrepancy beyond noise" in (tmp_path / "diagnosis" / "report.md").read_text()
