"""Designs checked against the paper's Tables 3, 4 and 7 and against defining properties."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from ricecal import doe
from ricecal.errors import RicecalError

TABLE3 = {"X1": (0.46, 0.66), "X2": (0.049, 0.091)}
TABLE4_CODED = [(-1, -1), (1, -1), (-1, 1), (1, 1), (-1.414, 0), (1.414, 0), (0, -1.414),
                (0, 1.414), (0, 0), (0, 0), (0, 0)]


def quad_matrix(x: np.ndarray) -> np.ndarray:
    k = x.shape[1]
    cols = [np.ones(len(x))] + [x[:, i] for i in range(k)]
    cols += [x[:, i] * x[:, j] for i, j in itertools.combinations(range(k), 2)]
    cols += [x[:, i] ** 2 for i in range(k)]
    return np.column_stack(cols)


def test_ccd_two_factors_is_table4_in_standard_order():
    d = doe.central_composite(TABLE3, center=3, alpha="rotatable", seed=None)
    assert len(d) == 11
    np.testing.assert_allclose(d[["X1", "X2"]].to_numpy(), TABLE4_CODED, atol=5e-4)
    assert list(d.point_type) == ["factorial"] * 4 + ["axial"] * 4 + ["center"] * 3
    assert list(d.std_order) == list(range(1, 12)) == list(d.run_order)


def test_ccd_natural_units_match_table3():
    d = doe.central_composite(TABLE3, center=3, seed=None)
    # Table 3: coded -1.414, -1, 0, 1, 1.414 -> 0.42 0.46 0.56 0.66 0.70 and 0.04 ... 0.10
    x1 = sorted(set(np.round(d["X1_nat"], 2)))
    x2 = sorted(set(np.round(d["X2_nat"], 3)))
    assert x1 == [0.42, 0.46, 0.56, 0.66, 0.70]
    assert x2 == [0.040, 0.049, 0.070, 0.091, 0.100]


def test_ccd_range_at_axial_puts_given_range_on_the_star_points():
    d = doe.central_composite({"X1": (0.42, 0.70), "X2": (0.04, 0.10)}, center=1, seed=None,
                              range_at="axial")
    assert d["X1_nat"].min() == pytest.approx(0.42)
    assert d["X1_nat"].max() == pytest.approx(0.70)
    assert d.loc[d.X1 == 1.0, "X1_nat"].iloc[0] == pytest.approx(0.56 + 0.14 / math.sqrt(2))


@pytest.mark.parametrize("k", [2, 3, 4])
def test_rotatable_ccd_has_equal_prediction_variance_on_spheres(k):
    d = doe.central_composite(k, center=2, alpha="rotatable", seed=3)
    x = d[doe.coded_columns(d)].to_numpy()
    assert d.attrs["alpha"] == pytest.approx(2 ** (k / 4))
    inv = np.linalg.inv(quad_matrix(x).T @ quad_matrix(x))
    rng = np.random.default_rng(0)
    for radius in (0.5, 1.0, 1.5):
        u = rng.normal(size=(20, k))
        pts = radius * u / np.linalg.norm(u, axis=1, keepdims=True)
        f = quad_matrix(pts)
        var = np.einsum("ij,jk,ik->i", f, inv, f)
        assert np.ptp(var) < 1e-9 * var.mean()


@pytest.mark.parametrize(("k", "center"), [(2, 1), (2, 5), (3, 2), (4, 4)])
def test_orthogonal_ccd_has_orthogonal_quadratic_columns(k, center):
    d = doe.central_composite(k, center=center, alpha="orthogonal", seed=None)
    x = d[doe.coded_columns(d)].to_numpy()
    sq = x**2 - (x**2).mean(axis=0)
    gram = sq.T @ sq
    off = gram - np.diag(np.diag(gram))
    assert np.abs(off).max() < 1e-9
    if (k, center) == (2, 1):
        assert d.attrs["alpha"] == pytest.approx(1.0)  # textbook value for k=2, one centre


def test_face_centred_ccd_stays_in_the_cube():
    d = doe.central_composite(3, center=2, alpha="face", seed=None)
    x = d[doe.coded_columns(d)].to_numpy()
    assert len(d) == 8 + 6 + 2
    assert set(np.unique(x)) == {-1.0, 0.0, 1.0}


def test_box_behnken_four_factors_is_table7_as_a_set():
    table7 = [(-1, -1, 0, 0), (1, -1, 0, 0), (-1, 1, 0, 0), (1, 1, 0, 0), (0, 0, -1, -1),
              (0, 0, 1, -1), (0, 0, -1, 1), (0, 0, 1, 1), (-1, 0, 0, -1), (1, 0, 0, -1),
              (-1, 0, 0, 1), (1, 0, 0, 1), (0, -1, -1, 0), (0, 1, -1, 0), (0, -1, 1, 0),
              (0, 1, 1, 0), (-1, 0, -1, 0), (1, 0, -1, 0), (-1, 0, 1, 0), (1, 0, 1, 0),
              (0, -1, 0, -1), (0, 1, 0, -1), (0, -1, 0, 1), (0, 1, 0, 1), (0, 0, 0, 0),
              (0, 0, 0, 0), (0, 0, 0, 0)]
    d = doe.box_behnken(["X3", "X4", "X5", "X6"], center=3, seed=7)
    rows = sorted(tuple(float(v) for v in r) for r in d[["X3", "X4", "X5", "X6"]].to_numpy())
    assert rows == sorted(tuple(float(v) for v in r) for r in table7)
    assert (d.point_type == "center").sum() == 3


def test_box_behnken_natural_units_table6():
    d = doe.box_behnken({"X3": (0.30e8, 1.90e8), "X4": (0.37e8, 1.77e8), "X5": (0.05e6, 2.05e6)},
                        center=1, seed=None)
    assert sorted(set(d["X3_nat"].round(-5))) == [0.30e8, 1.10e8, 1.90e8]
    assert sorted(set(d["X4_nat"].round(-5))) == [0.37e8, 1.07e8, 1.77e8]
    assert len(d) == 13


def test_plackett_burman_twelve_runs_with_dummies():
    d = doe.plackett_burman(["a", "b", "c", "d", "e", "f"], seed=None)
    cols = ["a", "b", "c", "d", "e", "f", "dummy1", "dummy2", "dummy3", "dummy4", "dummy5"]
    assert len(d) == 12 and all(c in d for c in cols)
    x = d[cols].to_numpy()
    np.testing.assert_array_equal(x.T @ x, 12 * np.eye(11))  # balanced, orthogonal
    assert doe.plackett_burman(list("abcdefgh"), seed=None).filter(like="dummy").shape[1] == 3
    assert len(doe.plackett_burman(list("abcdefghi"), seed=None)) == 16


def test_plackett_burman_explicit_runs_dummies_and_center():
    d = doe.plackett_burman({"a": (0, 1), "b": (0, 1)}, runs=8, dummies=2, center=2, seed=None)
    assert len(d) == 10 and list(d.filter(like="dummy").columns) == ["dummy1", "dummy2"]
    assert (d.point_type == "center").sum() == 2
    with pytest.raises(RicecalError):
        doe.plackett_burman(["a", "b"], runs=10)


def test_run_order_is_a_seeded_permutation():
    a = doe.central_composite(3, seed=11)
    b = doe.central_composite(3, seed=11)
    c = doe.central_composite(3, seed=12)
    assert list(a.std_order) == list(b.std_order) != list(c.std_order)
    assert sorted(a.std_order) == list(range(1, len(a) + 1))
    assert list(a.run_order) == list(range(1, len(a) + 1))
    std = doe.central_composite(3, seed=None)
    back = a.sort_values("std_order").reset_index(drop=True)
    np.testing.assert_array_equal(back[["A", "B", "C"]], std[["A", "B", "C"]])


def test_coding_round_trip_and_parse_ranges():
    r = doe.parse_ranges("mu_s=0.46:0.66, mu_r=0.049:0.091")
    assert r == {"mu_s": (0.46, 0.66), "mu_r": (0.049, 0.091)}
    f = doe.make_factors(r)
    assert f[0].to_natural(1.414) == pytest.approx(0.7014)
    assert f[1].to_coded(0.07) == pytest.approx(0.0)
    with pytest.raises(RicecalError, match="--ranges"):
        doe.parse_ranges("a=1")
    with pytest.raises(RicecalError, match="factors.a"):
        doe.make_factors({"a": (1, 1)})
