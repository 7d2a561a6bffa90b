"""Cost of the parallel-bond extension.

1. 1000 bonded seeds (5-sphere chains, 4 bonds each) on a floor under gravity:
   CPU time per step with bonds (ricecal-bond) over the same deck without bonds
   (plain ``liggghts``, no fix external).  Goal: <= 1.15.  Two layouts: "dense" (a packed
   block, every sphere touching its lateral neighbours, as in a heap) and "loose" (seeds
   0.5 mm apart, hardly any contacts: the worst case for the ratio).
2. The same free vibrating bonded pair in LIGGGHTS + extension and in LAMMPS BPM
   (bond_style bpm/rotational smooth no): wall time ratio of the time-stepping loop.

The machine is shared, so LIGGGHTS steps are timed as child CPU time (user + sys) of a
run of N steps minus that of the same deck run for 1 step (start-up and read_data).

Run:  .venv/bin/python benchmarks/bench_bond.py [--steps 2000] [--repeat 3] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ricecal.bond import BondType, driver_path, write_bond_file  # noqa: E402
from ricecal.bond.reference import PairSpec, run_lammps_pair  # noqa: E402

R, D, RHO = 1e-3, 2e-3, 1000.0
SPHERES_PER_SEED = 5
BOND = BondType(Sn=1e10, St=5e9, sigma_c=5e6, tau_c=5e6, lambda_=1.0, damp=0.1)
LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps")


LAYOUTS = {"dense": (0.0102, 2.0e-3, 2.0e-3, 0.05), "loose": (0.011, 2.5e-3, 2.5e-3, 0.5)}


def seed_data(path: Path, layout: str, nx: int = 10, ny: int = 10, nz: int = 10) -> np.ndarray:
    """Write a LIGGGHTS data file of nx*ny*nz straight 5-sphere seeds; return bond pairs."""
    pitch_x, pitch_y, pitch_z, speed = LAYOUTS[layout]
    rng = np.random.default_rng(7)
    atoms, vels, pairs = [], [], []
    tag = 0
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
                v = rng.uniform(-speed, speed, 3)
                for s in range(SPHERES_PER_SEED):
                    tag += 1
                    x = -0.055 + i * pitch_x + s * D
                    y = -0.0125 + j * pitch_y
                    z = R + k * pitch_z
                    atoms.append(f"{tag} 1 {D} {RHO} {x:.6f} {y:.6f} {z:.6f}")
                    vels.append(f"{tag} {v[0]:.6f} {v[1]:.6f} {v[2]:.6f} 0 0 0")
                    if s:
                        pairs.append((tag - 1, tag))
    text = (f"bonded seeds\n\n{tag} atoms\n1 atom types\n\n"
            "-0.06 0.07 xlo xhi\n-0.02 0.02 ylo yhi\n0 0.04 zlo zhi\n\n"
            "Atoms\n\n" + "\n".join(atoms) + "\n\nVelocities\n\n" + "\n".join(vels) + "\n")
    path.write_text(text)
    return np.asarray(pairs)


def seed_deck(steps: int, bonded: bool) -> str:
    fix = "fix bonds all external pf/callback 1 1\n" if bonded else ""
    return f"""atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data seeds.data
neighbor 0.0005 bin
neigh_modify delay 0
fix m1 all property/global youngsModulus peratomtype 5e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-6
fix grav all gravity 9.81 vector 0 0 -1
fix floor all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix integ all nve/sphere
{fix}thermo 1000
run {steps}
"""


def loop_time(log: Path) -> float:
    match = LOOP.findall(log.read_text())
    if not match:
        raise RuntimeError(f"{log}: no 'Loop time' line")
    return float(match[-1][0])


def run(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """Run a child; return (wall seconds, child CPU seconds)."""
    start = time.perf_counter()
    with open(cwd / "child.out", "w") as out:
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        tail = (cwd / "child.out").read_text().strip()[-300:]
        raise RuntimeError(f"{' '.join(cmd)} failed: {tail}")
    return time.perf_counter() - start, usage.ru_utime + usage.ru_stime


def bench_seeds(folder: Path, layout: str, steps: int, repeat: int) -> dict[str, float]:
    folder.mkdir()
    pairs = seed_data(folder / "seeds.data", layout)
    write_bond_file(folder / "bonds.txt", {1: BOND}, pairs)
    for n in (1, steps):
        (folder / f"bonded{n}.in").write_text(seed_deck(n, True))
        (folder / f"plain{n}.in").write_text(seed_deck(n, False))
    common = ["-echo", "none", "-screen", "none", "-log", "log.txt"]
    cpu: dict[str, list[float]] = {"bonded": [], "plain": []}
    for _ in range(repeat):
        for kind in ("bonded", "plain"):
            head = ([str(driver_path()), "-bonds", "bonds.txt", "-breaks", "breaks.csv"]
                    if kind == "bonded" else ["liggghts"])
            _, long_run = run([*head, "-in", f"{kind}{steps}.in", *common], folder)
            broken = len((folder / "breaks.csv").read_text().splitlines()) - 1
            _, short_run = run([*head, "-in", f"{kind}1.in", *common], folder)
            cpu[kind].append((long_run - short_run) / (steps - 1))
    bonded, plain = min(cpu["bonded"]), min(cpu["plain"])
    return {"layout": layout, "atoms": len(pairs) * SPHERES_PER_SEED // (SPHERES_PER_SEED - 1),
            "bonds": len(pairs), "steps": steps, "broken": broken,
            "step_cpu_bonded_us": 1e6 * bonded, "step_cpu_plain_us": 1e6 * plain,
            "ratio": bonded / plain}


def bench_pair(folder: Path, steps: int) -> dict[str, float]:
    spec = PairSpec(x2=1.1 * D, d=D, rho=(RHO, RHO), v=((-0.01, 0, 0), (0.01, 0, 0)),
                    w=((-1.0, 0, 0), (1.0, 0, 0)))
    bond = BondType(Sn=1e10, St=5e9, lambda_=1.0)
    sys.path.insert(0, str(ROOT / "tests" / "bond"))
    from bondkit import Sphere, sphere_deck  # noqa: PLC0415

    spheres = [Sphere((0, 0, 0), D, rho=RHO, v=(-0.01, 0, 0), w=(-1.0, 0, 0)),
               Sphere((spec.x2, 0, 0), D, rho=RHO, v=(0.01, 0, 0), w=(1.0, 0, 0))]
    (folder / "pair.in").write_text(sphere_deck(spheres, steps, dt=2e-7).replace(
        "thermo 1000", f"thermo {steps}"))
    write_bond_file(folder / "pair_bonds.txt", {1: bond}, [(1, 2)])
    wall_ours, _ = run([str(driver_path()), "-in", "pair.in", "-log", "pair.log", "-bonds",
                     "pair_bonds.txt", "-breaks", "pair_breaks.csv", "-echo", "none",
                     "-screen", "none"], folder)
    loop_ours = loop_time(folder / "pair.log")
    _, loop_lammps = run_lammps_pair(spec, bond, steps, 2e-7, folder / "lammps",
                                     dump_every=steps)
    return {"steps": steps, "loop_liggghts_ext_s": loop_ours, "loop_lammps_s": loop_lammps,
            "ratio": loop_ours / loop_lammps, "process_liggghts_ext_s": wall_ours}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000, help="steps of the seed cases")
    parser.add_argument("--pair-steps", type=int, default=200000, help="steps of the pair case")
    parser.add_argument("--repeat", type=int, default=3, help="repeats (minimum is reported)")
    parser.add_argument("--json", type=Path, help="also write the figures to this file")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_bond_") as tmp:
        seeds = [bench_seeds(Path(tmp) / lay, lay, args.steps, args.repeat) for lay in LAYOUTS]
        pair = bench_pair(Path(tmp), args.pair_steps)
    for case in seeds:
        print(f"1000 bonded seeds, {case['layout']}: {case['atoms']} spheres, {case['bonds']} "
              f"bonds, {case['steps']} steps, {case['broken']} bonds broken")
        print(f"  CPU per step with bonds {case['step_cpu_bonded_us']:.0f} us, without "
              f"{case['step_cpu_plain_us']:.0f} us -> ratio {case['ratio']:.3f} (goal <= 1.15)")
    print(f"two-sphere pair, {pair['steps']} steps: LIGGGHTS+ricecal-bond "
          f"{pair['loop_liggghts_ext_s']:.3f} s, LAMMPS BPM {pair['loop_lammps_s']:.3f} s "
          f"-> ratio {pair['ratio']:.3f}")
    if args.json:
        args.json.write_text(json.dumps({"seeds": seeds, "pair": pair}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
