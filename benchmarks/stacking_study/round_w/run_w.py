"""STUDY (round W, docs/stacking.md): stacking piles with EDEM-style seed-seed rolling friction.

The torque mu_r F_n R_i opposes each seed's own spin (EDEM's standard model) instead of the
relative spin of the two spheres (every LIGGGHTS model). It comes from a study build of the
bond driver, not from the production one (no tests yet):

    P=$PWD/benchmarks/stacking_study/round_w/own_rotation_rolling.patch
    rm -rf /tmp/w && mkdir /tmp/w && cp -r cpp /tmp/w/ && (cd /tmp/w && patch -p1 < $P) &&
      make -C /tmp/w/cpp BUILD=/tmp/w/build
    RICECAL_STUDY_DRIVER=/tmp/w/build/bin/ricecal-bond LD_LIBRARY_PATH=.venv/lib \
      .venv/bin/python benchmarks/stacking_study/round_w/run_w.py OUT MU_R SEEDS [MU_WALL]

MU_R: the EDEM seed-seed rolling coefficient (LIGGGHTS' own seed-seed rolling is set to 0);
SEEDS: comma-separated random seeds; MU_WALL: seed-plexiglass friction (default: the chain's
calibrated 0.585). Two piles at a time; prints angle and outflow per pile.
"""
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from ricecal.physical.stacking import PARAMETERS, StackingTest
from ricecal.render import render_deck

DRIVER = os.environ.get("RICECAL_STUDY_DRIVER", "/tmp/w/build/bin/ricecal-bond")
OUT = Path(sys.argv[1])
MU = float(sys.argv[2])
SEEDS = [int(s) for s in sys.argv[3].split(",")]
MU_WALL = float(sys.argv[4]) if len(sys.argv) > 4 else 0.5849863565219902
BASE = {k: p.default for k, p in PARAMETERS.items()} | {
    "seed_rows": 1, "seed_spheres": 9, "rolling_lever": "body", "floor_material": "wall",
    "rr_seed_seed": 0.0, "mu_seed_wall": MU_WALL}


def one(seed: int) -> str:
    d = OUT / f"mu{MU:g}_w{MU_WALL:.3g}_s{seed}"
    d.mkdir(parents=True, exist_ok=True)
    params = BASE | {"random_seed": seed}
    test = StackingTest()
    test.prepare(params, d)
    deck = render_deck(test.template, params, PARAMETERS)
    setup = (d / "setup.in").read_text()
    e = float(re.search(r"variable E_seed equal (\S+)", setup).group(1))
    nu = float(params["seed_poisson"])
    estar = e / (2 * (1 - nu * nu))
    head = (f"variable ricecal_body_rolling string {MU!r}\n"
            f"variable ricecal_body_rolling_estar string {estar!r}\n")
    lines = deck.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith("pair_coeff"))
    lines.insert(k + 1, "fix rollext all external pf/callback 1 1")
    (d / "in.stacking").write_text(head + "\n".join(lines) + "\n")
    proc = subprocess.run([DRIVER, "-in", "in.stacking", "-log", "log.liggghts"],
                          cwd=d, capture_output=True, text=True, timeout=1800)
    if proc.returncode:
        return f"{d.name}: exit {proc.returncode} {proc.stderr[-300:]}"
    try:
        r = test.responses(d)
    except Exception as exc:  # noqa: BLE001
        return f"{d.name}: {exc}"
    return f"{d.name}: angle {r['angle_deg']:.2f} outflow {r['outflow']:.3f}"


with ThreadPoolExecutor(2) as pool:
    for line in pool.map(one, SEEDS):
        print(line, flush=True)
