"""The bonded rice-bud seed of the shear test: clamped matrix spheres, free bud spheres, bonds.

The paper joins bud and matrix with EDEM's "Hertz-Mindlin with bonding". Its rule (section
"Shear force of rice bud (simulation)") reads: *the contact radius is 30 % of the physical
radius and the bond radius is 1.2-2.0 times the contact radius*. In EDEM every sphere has a
physical radius R (contact mechanics) and a larger *contact radius* used only to find which
pairs get bonded; we read "30 %" as the contact radius exceeding R by 30 %, i.e. a pair is
bonded when its surfaces are closer than ``0.3 (R1 + R2)`` (``CONTACT_FACTOR`` = 1.3). The
bonded-disc radius ``R_B`` is a free number in EDEM (0.5 mm after the paper's pre-test); the
"1.2-2.0" factor bounds it, taken relative to the smaller physical radius of the pair: we never
let ``R_B`` exceed ``BOND_RADIUS_FACTOR`` = 2.0 times ``min(R1, R2)`` (the top of the range).
With the default seed (bud spheres 0.35 mm, broken-breast bump 0.30 mm) the paper's 0.5 mm lies
inside ``[1.2, 2.0] x min(R1, R2)`` for every bond, so the cap only bites for larger requests.

Bonds join each bud sphere to every matrix sphere and every other bud sphere within the contact
radius rule (matrix-matrix pairs are never bonded: the matrix is clamped as a whole). Atom ids
are 1-based in the order of :class:`ricecal.seed.SeedModel` (matrix spheres first).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ricecal.bond.files import BondType, write_bond_file
from ricecal.errors import RicecalError
from ricecal.seed.model import DEFAULT_DIMENSIONS, SeedDimensions, SeedModel, build_seed

CONTACT_FACTOR = 1.3
BOND_RADIUS_FACTOR = 2.0
MATRIX_TYPE, BUD_TYPE = 1, 2


@dataclass(frozen=True)
class BondedSeed:
    """A seed model plus its bonds: ``pairs`` (0-based sphere indices), per-bond radius."""

    seed: SeedModel
    pairs: np.ndarray
    joint: np.ndarray
    bond_radius: np.ndarray
    requested_radius: float

    @property
    def n_joint(self) -> int:
        """Bonds between a matrix sphere and a bud sphere (the joint the blade shears)."""
        return int(self.joint.sum())

    @property
    def n_internal(self) -> int:
        """Bonds between two bud spheres."""
        return int((~self.joint).sum())

    @property
    def matrix_ids(self) -> np.ndarray:
        return self.seed.matrix_indices + 1

    @property
    def bud_ids(self) -> np.ndarray:
        return self.seed.bud_indices + 1

    @property
    def tip_x(self) -> float:
        """x of the matrix tip on the bud side (m)."""
        m = ~self.seed.is_bud
        return float(np.max(self.seed.centers[m, 0] + self.seed.radii[m]))

    def surface_gap(self) -> np.ndarray:
        """Surface gap of every bonded pair (m; negative = overlap)."""
        c, r = self.seed.centers, self.seed.radii
        i, j = self.pairs[:, 0], self.pairs[:, 1]
        return np.linalg.norm(c[j] - c[i], axis=1) - r[i] - r[j]

    def summary(self) -> dict:
        """JSON-ready description (ids are 1-based atom ids)."""
        return {
            "state": self.seed.state,
            "n_spheres": self.seed.n_spheres,
            "matrix_ids": self.matrix_ids.tolist(),
            "bud_ids": self.bud_ids.tolist(),
            "bonds": (self.pairs + 1).tolist(),
            "joint": self.joint.astype(int).tolist(),
            "bond_radius_m": self.bond_radius.tolist(),
            "requested_bond_radius_m": self.requested_radius,
            "contact_factor": CONTACT_FACTOR,
            "bond_radius_factor": BOND_RADIUS_FACTOR,
            "bud_length_m": self.seed.bud_length,
            "tip_x_m": self.tip_x,
        }


def joint_sideways(bonded: BondedSeed) -> BondedSeed:
    """The seed turned about its long (x) axis so the first joint bud sphere lies at +y, z = 0.

    A bud on the axis is unchanged; the broken-breast bump (45 degrees up in the seed model) is
    turned to the side, so that a vertical blade loads its bond in shear, not in compression.
    """
    s = bonded.seed
    bud = [int(k) for pair in bonded.pairs[bonded.joint] for k in pair if s.is_bud[k]]
    first = min(bud, key=lambda k: s.centers[k, 0])
    y, z = s.centers[first, 1], s.centers[first, 2]
    if math.hypot(y, z) < 1e-12:
        return bonded
    phi = -math.atan2(z, y)
    c, n = math.cos(phi), math.sin(phi)
    rot = np.array([[1.0, 0.0, 0.0], [0.0, c, -n], [0.0, n, c]])
    return replace(bonded, seed=replace(s, centers=s.centers @ rot.T))


def bond_pairs(seed: SeedModel, contact_factor: float = CONTACT_FACTOR) -> np.ndarray:
    """Pairs (i < j, 0-based) with a bud sphere whose contact spheres (``factor * R``) overlap."""
    if not contact_factor >= 1.0:
        raise RicecalError(f"contact_factor: must be >= 1, got {contact_factor}")
    c, r, bud = seed.centers, seed.radii, seed.is_bud
    pairs = []
    for i in range(seed.n_spheres):
        for j in range(i + 1, seed.n_spheres):
            if not (bud[i] or bud[j]):
                continue
            if np.linalg.norm(c[j] - c[i]) <= contact_factor * (r[i] + r[j]):
                pairs.append((i, j))
    return np.asarray(pairs, dtype=np.int64).reshape(-1, 2)


def effective_bond_radius(requested: float, r1: np.ndarray, r2: np.ndarray,
                          factor: float = BOND_RADIUS_FACTOR) -> np.ndarray:
    """``min(requested, factor * min(r1, r2))`` per bond (m)."""
    if not requested > 0:
        raise RicecalError(f"bond_radius: must be > 0, got {requested}")
    return np.minimum(requested, factor * np.minimum(r1, r2))


def build_bonded_seed(
    state: str,
    n_spheres: int = 7,
    rows: int = 1,
    dims: SeedDimensions = DEFAULT_DIMENSIONS,
    bond_radius: float = 0.5e-3,
) -> BondedSeed:
    """The seed of ``state`` with its joint and bud-internal bonds."""
    seed = build_seed(state, n_spheres, rows, dims)
    pairs = bond_pairs(seed)
    bud = seed.is_bud
    joint = ~(bud[pairs[:, 0]] & bud[pairs[:, 1]])
    if not joint.any():
        raise RicecalError(f"seed state {state}: no bud sphere within the contact radius of "
                           "the matrix (seed.gap too large)")
    rb = effective_bond_radius(bond_radius, seed.radii[pairs[:, 0]], seed.radii[pairs[:, 1]])
    return BondedSeed(seed, pairs, joint, rb, float(bond_radius))


def write_atom_data(bonded: BondedSeed, path: Path, density: float, box: tuple[float, ...],
                    n_types: int = 3) -> Path:
    """LIGGGHTS ``read_data`` file (atom_style granular: id type diameter density x y z)."""
    xlo, xhi, ylo, yhi, zlo, zhi = (float(b) for b in box)
    s = bonded.seed
    lines = [f"ricecal bonded seed {s.state}: matrix type {MATRIX_TYPE}, bud type {BUD_TYPE}", "",
             f"{s.n_spheres} atoms", f"{n_types} atom types", "",
             f"{xlo!r} {xhi!r} xlo xhi", f"{ylo!r} {yhi!r} ylo yhi", f"{zlo!r} {zhi!r} zlo zhi",
             "", "Atoms", ""]
    for k, ((x, y, z), r, is_bud) in enumerate(zip(s.centers, s.radii, s.is_bud, strict=True)):
        kind = BUD_TYPE if is_bud else MATRIX_TYPE
        nums = " ".join(repr(float(a)) for a in (2 * r, density, x, y, z))
        lines.append(f"{k + 1} {kind} {nums}")
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path


def write_seed_bonds(bonded: BondedSeed, path: Path, joint: BondType, internal: BondType) -> Path:
    """Bond file for the driver: one bond type per (joint/internal, effective radius)."""
    types: dict[int, BondType] = {}
    keys: dict[tuple[bool, float], int] = {}
    kinds = []
    for is_joint, rb in zip(bonded.joint.tolist(), bonded.bond_radius.tolist(), strict=True):
        key = (is_joint, round(rb, 12))
        if key not in keys:
            keys[key] = len(keys) + 1
            base = joint if is_joint else internal
            types[keys[key]] = replace(base, radius=rb)
        kinds.append(keys[key])
    return write_bond_file(path, types, bonded.pairs + 1, kinds)


def write_summary(bonded: BondedSeed, path: Path) -> Path:
    """JSON with ids of matrix/bud atoms and bonds (read back by the shear responses)."""
    path = Path(path)
    path.write_text(json.dumps(bonded.summary(), indent=1) + "\n")
    return path
