"""How often the strength-scatter diagnosis claims its cause: the slow test's case
(``tests/test_diagnose_shear.py::test_a_seed_to_seed_strength_scatter_is_found_by_its_spread``:
Weibull CV 0.35 planted, 10 specimens per speed, 2 % noise, 6 runs per cell) over several
planting seeds and specimen counts. Prints one line per planting and writes
``scatter_seeds.csv`` in the output folder.

    .venv/bin/python studies/diagnose/scatter_seeds.py OUT_DIR SPECIMENS [SEED ...]
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from tests.conftest import run_cli  # noqa: E402
from tests.diagnose_kit import diagnose, plant  # noqa: E402
from tests.test_diagnose_shear import BASE, SPEC, SPEEDS  # noqa: E402


def main(out: Path, specimens: int, seeds: list[int]) -> None:
    rows = []
    for seed in seeds:
        folder = out / f"n{specimens}-seed{seed}"
        plant(run_cli, folder, "shear", BASE | {"bond_strength_cv": 0.35}, SPEEDS, specimens,
              "peak_force_N", 0.02, seed=seed)
        record = diagnose(run_cli, folder, SPEC | {"replicates": 6})
        gain = record["gain"] or {}
        row = {"specimens": specimens, "seed": seed, "cause": record["cause"],
               "ranked_first": record["ranking"][0]["cause"] if record["ranking"] else None,
               "ratio": gain.get("ratio"), "ci95_hi": (gain.get("ci95") or [None, None])[1],
               "runs": record["runs"], "wall_s": round(record["wall_s"], 1)}
        rows.append(row)
        print(row, flush=True)
    with open(out / "scatter_seeds.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main(Path(sys.argv[1]), int(sys.argv[2]),
         [int(s) for s in sys.argv[3:]] or [102, 104, 105, 106, 107])
