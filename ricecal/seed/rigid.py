"""Bonded seeds with a rigid matrix, as the paper builds them (EDEM meta-particle + bonded bud).

The matrix of a seed is a LIGGGHTS ``fix multisphere`` body; its bud spheres are free spheres
(``nve/sphere``) joined to the matrix tip and to each other by parallel bonds (ricecal-bond).
LIGGGHTS 3.8 creates multisphere bodies only by insertion (``fix insert/*``, at a random point
of a region of at least ~1e-10 m^3) and refuses ``set`` once ``fix multisphere`` exists, so the
bud spheres are placed in two passes:

1. insert the matrix bodies with ``orientation template`` (each body is its template, shifted)
   and write their sphere positions (``matrix_translations`` reads them back);
2. read the bud spheres from a data file at those shifts plus the template offsets
   (``bud_spheres``), then insert the same bodies again: with the same random seeds and no bud
   in the way, every body lands where it landed in pass 1 (check it with
   ``matrix_translations`` on the second pass).

Atom ids in pass 2: the bud spheres first (1..n_bud, seed by seed), then the matrix spheres,
body by body in insertion order (``bond_pairs``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ricecal.errors import RicecalError
from ricecal.seed.bonded import BondedSeed


@dataclass(frozen=True)
class BudSpheres:
    """Bud spheres of a bed of seeds, seed by seed: positions (m) and radii (m)."""

    centers: np.ndarray
    radii: np.ndarray


def matrix_spheres(kind: BondedSeed) -> tuple[np.ndarray, np.ndarray]:
    """Centres and radii of the matrix spheres of a bonded seed (the multisphere template)."""
    matrix = ~kind.seed.is_bud
    return kind.seed.centers[matrix], kind.seed.radii[matrix]


def matrix_translations(positions: np.ndarray, kind: BondedSeed, tol: float = 1e-9) -> np.ndarray:
    """Shift of every body from its template: ``positions`` (n_bodies, n_matrix, 3) in id order.

    Raises if a body is not its template shifted (rotated, or its spheres not in id order).
    """
    centers, _ = matrix_spheres(kind)
    if positions.ndim != 3 or positions.shape[1:] != centers.shape:
        raise RicecalError(f"matrix positions: expected (n, {len(centers)}, 3), "
                           f"got {positions.shape}")
    shift = positions - centers[None, :, :]
    spread = np.abs(shift - shift[:, :1, :]).max(axis=(1, 2))
    bad = np.flatnonzero(spread > tol)
    if bad.size:
        raise RicecalError(f"matrix body {bad[0] + 1}: not the template shifted (its spheres "
                           f"are {spread[bad[0]]:.3g} m off): insert with orientation template")
    return shift[:, 0, :]


def bud_spheres(kinds: list[BondedSeed], shifts: np.ndarray) -> BudSpheres:
    """The bud spheres of seed ``k`` (kind ``kinds[k]``) on the body shifted by ``shifts[k]``."""
    if len(kinds) != len(shifts):
        raise RicecalError(f"bud spheres: {len(kinds)} seeds but {len(shifts)} bodies")
    centers, radii = [], []
    for kind, shift in zip(kinds, shifts, strict=True):
        bud = kind.seed.is_bud
        centers.append(kind.seed.centers[bud] + shift)
        radii.append(kind.seed.radii[bud])
    return BudSpheres(np.vstack(centers), np.concatenate(radii))


def bond_pairs(kinds: list[BondedSeed]) -> np.ndarray:
    """Atom-id pairs of every seed's bonds under the pass-2 numbering (buds, then matrices)."""
    n_matrix = {int((~k.seed.is_bud).sum()) for k in kinds}
    if len(n_matrix) != 1:
        raise RicecalError(f"rigid seeds: one matrix template expected, got sizes {n_matrix}")
    m = n_matrix.pop()
    n_bud_total = sum(int(k.seed.is_bud.sum()) for k in kinds)
    pairs, first_bud = [], 1
    for s, kind in enumerate(kinds):
        bud = kind.seed.is_bud
        ids = np.empty(kind.seed.n_spheres, dtype=np.int64)
        # the seed model lists matrix spheres first: local index i < m is matrix sphere i
        ids[~bud] = n_bud_total + s * m + 1 + np.arange(m)
        ids[bud] = first_bud + np.arange(int(bud.sum()))
        first_bud += int(bud.sum())
        pairs.append(ids[kind.pairs])
    return np.vstack(pairs)
