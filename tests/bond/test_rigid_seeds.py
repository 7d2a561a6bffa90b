"""Bonded buds on rigid (multisphere) matrices: placement and a settling bed in LIGGGHTS.

The placement is checked against the seed model's own geometry: each bud sphere must sit at
its template offset from the tip of its matrix body, before and after the bed settles.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from ricecal.errors import RicecalError
from ricecal.parse.dump import read_last_frame
from ricecal.seed import rigid
from ricecal.seed.bonded import build_bonded_seed

ROOT = Path(__file__).resolve().parents[2]
STATES = ("broken_breast", "bud1", "bud2", "bud3")


def kinds(n: int) -> list:
    models = [build_bonded_seed(s) for s in STATES]
    return [models[k % 4] for k in range(n)]


def template_lengths(seeds: list) -> np.ndarray:
    """Length of every bond of ``seeds`` in the seed model itself."""
    return np.concatenate([np.linalg.norm(k.seed.centers[k.pairs[:, 0]] -
                                          k.seed.centers[k.pairs[:, 1]], axis=1) for k in seeds])


def test_translations_of_shifted_bodies_and_rotated_body_is_refused():
    kind = kinds(1)[0]
    centers, _ = rigid.matrix_spheres(kind)
    shifts = np.array([[0.01, -0.002, 0.003], [0.0, 0.0, 0.0]])
    found = rigid.matrix_translations(centers[None] + shifts[:, None, :], kind)
    np.testing.assert_allclose(found, shifts, atol=1e-15)
    turn = np.array([[np.cos(0.1), -np.sin(0.1), 0], [np.sin(0.1), np.cos(0.1), 0], [0, 0, 1]])
    with pytest.raises(RicecalError, match="matrix body 1: not the template shifted"):
        rigid.matrix_translations((centers @ turn.T)[None], kind)


def test_bond_pairs_join_the_spheres_the_seed_model_joins():
    seeds = kinds(6)
    shifts = np.arange(18, dtype=float).reshape(6, 3) * 0.02
    buds = rigid.bud_spheres(seeds, shifts)
    matrix = np.vstack([rigid.matrix_spheres(k)[0] + s for k, s in zip(seeds, shifts, strict=True)])
    atoms = np.vstack([buds.centers, matrix])  # pass-2 ids: buds, then bodies
    pairs = rigid.bond_pairs(seeds)
    assert len(pairs) == sum(len(k.pairs) for k in seeds)
    got = np.linalg.norm(atoms[pairs[:, 0] - 1] - atoms[pairs[:, 1] - 1], axis=1)
    np.testing.assert_allclose(got, template_lengths(seeds), rtol=1e-12)


@pytest.mark.liggghts
def test_buds_stay_on_their_settling_rigid_matrices(tmp_path, driver):
    """8 seeds (2 x 2 x 2): the second pass puts every body where the first did (checked in
    rigid_case), and after the bed has fallen and settled every bud sphere is still at its
    template offset from its matrix tip: the bonds carry the bud with the rigid body."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    import bench_bond  # noqa: PLC0415

    grid = (2, 2, 2)
    case = bench_bond.rigid_case(tmp_path / "bed", 100, 1, grid=grid, settle=(3000, 3000, 1000))
    assert case["broken"] == 0 and case["seeds"] == 8
    seeds = kinds(8)
    atoms = read_last_frame(tmp_path / "bed" / "settled.dump").atoms.sort_values("id")
    xyz = atoms[["x", "y", "z"]].to_numpy()
    n_bud = sum(int(k.seed.is_bud.sum()) for k in seeds)
    first = bench_bond.read_matrix(tmp_path / "bed" / "pass1.dump", 8, 1)
    settled = xyz[n_bud:].reshape(8, 7, 3)
    assert np.abs(settled - first).max() > 2e-4  # the bodies did fall and move
    pairs = rigid.bond_pairs(seeds)
    got = np.linalg.norm(xyz[pairs[:, 0] - 1] - xyz[pairs[:, 1] - 1], axis=1)
    np.testing.assert_allclose(got, template_lengths(seeds), atol=1e-6)
