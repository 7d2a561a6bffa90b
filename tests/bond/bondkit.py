"""Bond-test kit: sphere decks for the ricecal-bond driver and their output files."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ricecal.bond import read_bond_forces, read_bond_state, read_breaks


@dataclass
class Sphere:
    """One LIGGGHTS sphere: position, diameter, density, initial velocity and spin."""

    pos: tuple[float, float, float]
    d: float = 2e-3
    rho: float = 1e15  # default: so heavy that bond forces do not change its motion
    v: tuple[float, float, float] = (0.0, 0.0, 0.0)
    w: tuple[float, float, float] = (0.0, 0.0, 0.0)
    integrate: bool = True
    atom_type: int = 1


@dataclass
class Result:
    """Output files of one run."""

    folder: Path
    state: Path
    breaks: Path
    forces: Path
    log: Path = field(init=False)

    def __post_init__(self) -> None:
        self.log = self.folder / "log.liggghts"

    def state_frame(self):
        return read_bond_state(self.state)

    def breaks_frame(self):
        return read_breaks(self.breaks)

    def forces_frame(self):
        return read_bond_forces(self.forces)


def sphere_deck(spheres: Sequence[Sphere], steps: int, dt: float = 1e-6, box: float = 0.05,
                extra: str = "", pre_run: str = "") -> str:
    """A granular deck with the given spheres, Hertz contact, no gravity, fix external.

    ``extra`` is inserted before the final ``run steps`` (no final run when steps is 0).
    """
    ntypes = max(s.atom_type for s in spheres)
    pair = " ".join(["0.5"] * ntypes * ntypes)
    lines = [
        "atom_style granular",
        "atom_modify map array",
        "boundary f f f",
        "newton off",
        "communicate single vel yes",
        "units si",
        f"region domain block {-box} {box} {-box} {box} {-box} {box} units box",
        f"create_box {ntypes} domain",
        "neighbor 0.0005 bin",
        "neigh_modify delay 0",
        f"fix m1 all property/global youngsModulus peratomtype {' '.join(['5e6'] * ntypes)}",
        f"fix m2 all property/global poissonsRatio peratomtype {' '.join(['0.3'] * ntypes)}",
        f"fix m3 all property/global coefficientRestitution peratomtypepair {ntypes} {pair}",
        f"fix m4 all property/global coefficientFriction peratomtypepair {ntypes} {pair}",
        "pair_style gran model hertz tangential history",
        "pair_coeff * *",
        f"timestep {dt!r}",
    ]
    for s in spheres:
        x, y, z = s.pos
        lines.append(f"create_atoms {s.atom_type} single {x!r} {y!r} {z!r} units box")
    for k, s in enumerate(spheres, start=1):
        lines.append(f"set atom {k} diameter {s.d!r} density {s.rho!r}")
        vx, vy, vz = s.v
        wx, wy, wz = s.w
        lines.append(f"set atom {k} vx {vx!r} vy {vy!r} vz {vz!r} "
                     f"omegax {wx!r} omegay {wy!r} omegaz {wz!r}")
    moving = [str(k) for k, s in enumerate(spheres, start=1) if s.integrate]
    if moving:
        lines.append(f"group moving id {' '.join(moving)}")
        lines.append("fix integ moving nve/sphere")
    lines.append("fix bonds all external pf/callback 1 1")
    lines.append("thermo 1000")
    if extra:
        lines.append(extra)
    if pre_run:
        lines.append(pre_run)
    if steps > 0:
        lines.append(f"run {int(steps)}")
    return "\n".join(lines) + "\n"
