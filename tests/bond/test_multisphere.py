"""Bonds to a multisphere body: fix multisphere must sum the bond forces into the body.

A rigid 2-sphere body hangs from a fixed (not integrated) sphere by two bonds.  At rest the
bond forces on the body balance its weight exactly: sum of (-F_bond . z) = M g.  Without the
bond forces reaching the body it would fall 2 mm in the 20 ms simulated.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from ricecal.bond import read_bond_forces, read_bond_state, run_deck

pytestmark = pytest.mark.liggghts

DECKS = Path(__file__).parent / "decks"
R, RHO, G = 1e-3, 1000.0, 9.81


def test_bonded_multisphere_body_hangs_in_equilibrium(tmp_path, driver):
    for name in ("multisphere_hang.in", "clump.txt", "bonds_hang.txt"):
        shutil.copy(DECKS / name, tmp_path / name)
    # LIGGGHTS 3.8 insert/pack writes to the screen: -screen none would crash it
    run_deck(tmp_path / "multisphere_hang.in", tmp_path, bonds=tmp_path / "bonds_hang.txt",
             forces=tmp_path / "f.csv", state=tmp_path / "s.csv", state_every=5000,
             extra=["-screen", "screen.txt"], timeout=120)
    z = np.loadtxt(tmp_path / "z.txt", comments="#")
    assert np.max(np.abs(z[:, 0] - z[0, 0])) < 1e-6  # the body did not fall
    assert abs(z[-1, 0] - z[-2, 0]) < 1e-10  # and is at rest
    pos = {int(r[0]): r[1:] for r in np.loadtxt(tmp_path / "final.txt", skiprows=9)}
    bonds = read_bond_forces(tmp_path / "f.csv")
    assert len(bonds) == 2 and set(bonds.id1) == {1, 2} and set(bonds.id2) == {3}
    lift = 0.0
    for b in bonds.itertuples():
        axis = pos[b.id2] - pos[b.id1]
        axis /= np.linalg.norm(axis)
        force_on_fixed = b.fn * axis + np.array([b.ftx, b.fty, b.ftz])
        lift += -force_on_fixed[2]  # the body feels the opposite force
    weight = 2 * 4 / 3 * math.pi * R**3 * RHO * G
    assert abs(lift - weight) / weight < 0.01
    assert read_bond_state(tmp_path / "s.csv").nbroken.max() == 0
