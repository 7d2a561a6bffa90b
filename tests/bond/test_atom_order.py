"""Bonds follow their atoms when LIGGGHTS re-sorts its local atom arrays (atom_modify sort)."""

from __future__ import annotations

import numpy as np
import pytest
from bondkit import Sphere

from ricecal.bond import BondType

pytestmark = pytest.mark.liggghts

D = 2e-3
CHAINS, LENGTH = 3, 4
# every step re-neighbours, so "sort N" really re-sorts every N steps
REBUILD = "neigh_modify every 1 delay 0 check no"


def scrambled_chains() -> tuple[list[Sphere], list[tuple[int, int]]]:
    """Straight bonded chains whose atoms are created in an order unrelated to space."""
    rng = np.random.default_rng(3)
    places = [(s * D, c * 3 * D, 0.0) for c in range(CHAINS) for s in range(LENGTH)]
    order = rng.permutation(len(places))  # order[k]: place of atom id k + 1
    id_of = {int(p): k + 1 for k, p in enumerate(order)}
    spheres = [Sphere(places[p], D, rho=1000.0, v=tuple(rng.uniform(-0.01, 0.01, 3).tolist()),
                      w=tuple(rng.uniform(-5.0, 5.0, 3).tolist())) for p in order]
    pairs = [(id_of[c * LENGTH + s], id_of[c * LENGTH + s + 1])
             for c in range(CHAINS) for s in range(LENGTH - 1)]
    return spheres, pairs


def test_bonds_survive_atom_sorting(bonded_run):
    """The same deck with and without atom sorting every 7 steps gives the same bond state."""
    spheres, pairs = scrambled_chains()
    bond = BondType(Sn=1e10, St=5e9, lambda_=1.0, damp=0.05)
    runs = {}
    for name, sort in (("unsorted", "atom_modify sort 0 0.0"),
                       ("sorted", "atom_modify sort 7 0.002")):
        dump = "dump order all custom 50 order.txt id\ndump_modify order format %d"
        runs[name] = bonded_run(spheres, bond, 600, pairs=pairs, every=50, name=name,
                                extra=f"{sort}\n{REBUILD}\n{dump}")
    # local order of the ids at each dump: sorting must really have moved the atoms
    frames = (runs["sorted"].folder / "order.txt").read_text().split("ITEM: TIMESTEP")[1:]
    orders = {tuple(f.split("ITEM: ATOMS id")[1].split()) for f in frames}
    assert len(orders) > 1
    a, b = runs["unsorted"].forces_frame(), runs["sorted"].forces_frame()
    assert len(a) == len(pairs) and a["active"].all()
    for col in ("fn", "ftx", "fty", "ftz", "mn", "mtx", "mty", "mtz"):
        scale = np.abs(a[col]).max()
        assert scale > 0
        np.testing.assert_allclose(b[col], a[col], rtol=0, atol=1e-9 * scale)
    sa, sb = runs["unsorted"].state_frame(), runs["sorted"].state_frame()
    np.testing.assert_allclose(sb["energy"], sa["energy"], rtol=1e-9)
