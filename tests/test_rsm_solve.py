"""Desirability and solving on models with known answers."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest

from ricecal import rsm
from ricecal.errors import RicecalError
from ricecal.rsm import Goal

GRID = pd.DataFrame(list(itertools.product([-1, 0, 1], repeat=2)), columns=["A", "B"])


def exact(formula) -> pd.DataFrame:
    g = GRID.astype(float)
    g["y"] = formula(g.A, g.B)
    # one replicate keeps a residual; the models are exact so it is tiny but nonzero
    g.loc[len(g)] = [0, 0, formula(0, 0) + 1e-6]
    return g


def test_desirability_values():
    assert rsm.desirability(5.0, Goal("maximize", 0, 10)) == pytest.approx(0.5)
    assert rsm.desirability(5.0, Goal("maximize", 0, 10, weight_lower=2)) == pytest.approx(0.25)
    assert rsm.desirability(2.0, Goal("minimize", 0, 10)) == pytest.approx(0.8)
    t = Goal("target", 0, 10, 5)
    assert list(rsm.desirability(np.array([2.5, 5, 7.5, 12, -1]), t)) == pytest.approx(
        [0.5, 1, 0.5, 0, 0])
    assert list(rsm.desirability([3, 11], Goal("in_range", 0, 10))) == [1.0, 0.0]
    d = rsm.overall([np.array([0.5]), np.array([0.25])], [3, 1])
    assert d[0] == pytest.approx((0.5**3 * 0.25) ** 0.25)


def test_two_targets_two_factors_is_unique():
    f1 = rsm.fit(exact(lambda a, b: a + b), "y", ["A", "B"], model="linear",
                 ranges={"A": (0, 10), "B": (100, 200)})
    f2 = rsm.fit(exact(lambda a, b: a - b), "y", ["A", "B"], model="linear",
                 ranges={"A": (0, 10), "B": (100, 200)})
    sol = rsm.solve({"y1": f1, "y2": f2}, {"y1": 0.5, "y2": 0.1})
    assert sol.unique and sol.set_dimension == 0
    assert sol.point_coded == pytest.approx([0.3, 0.2], abs=1e-6)
    assert sol.point_natural == pytest.approx([6.5, 160.0], abs=1e-4)
    assert sol.to_dict()["point"]["natural"]["A"] == pytest.approx(6.5, abs=1e-4)


def test_one_target_two_factors_gives_a_segment():
    fit = rsm.fit(exact(lambda a, b: a + b), "y", ["A", "B"], model="linear")
    sol = rsm.solve(fit, 0.5)
    assert not sol.unique and sol.set_dimension == 1
    # A + B = 0.5 in the square: from (-0.5, 1) to (1, -0.5); nearest the centre (0.25, 0.25)
    ext = sol.to_dict()["target_set"]["extent_natural"]
    assert ext["A"] == pytest.approx([-0.5, 1.0], abs=1e-5)
    assert ext["B"] == pytest.approx([-0.5, 1.0], abs=1e-5)
    assert np.allclose(sol.iso_coded.sum(axis=1), 0.5)
    assert sol.point_coded == pytest.approx([0.25, 0.25], abs=1e-6)
    ref = rsm.solve(fit, 0.5, pick="reference", reference={"A": 1.0, "B": 1.0})
    assert ref.point_coded == pytest.approx([0.25, 0.25], abs=1e-6)
    ref = rsm.solve(fit, 0.5, pick="reference", reference={"A": 1.0, "B": -1.0})
    assert ref.point_coded == pytest.approx([1.0, -0.5], abs=1e-6)
    assert "nearest the reference" in ref.rule


def test_circle_iso_curve_on_a_quadratic():
    fit = rsm.fit(exact(lambda a, b: a**2 + b**2), "y", ["A", "B"])
    sol = rsm.solve(fit, 0.49)
    r = np.hypot(sol.iso_coded[:, 0], sol.iso_coded[:, 1])
    assert np.allclose(r, 0.7, atol=1e-5) and len(sol.iso_coded) > 100
    assert sol.contains((0.0, 0.7), 1e-3) and sol.contains((-0.7, 0.0), 1e-3)


def test_unreachable_target_and_maximise():
    fit = rsm.fit(exact(lambda a, b: a + b), "y", ["A", "B"], model="linear")
    sol = rsm.solve(fit, Goal("target", -5, 5, 3.0))
    assert not sol.unique and "cannot" in sol.message
    assert sol.point_coded == pytest.approx([1.0, 1.0], abs=1e-4)
    peak = rsm.fit(exact(lambda a, b: 5 - (a - 0.3) ** 2 - (b + 0.2) ** 2), "y", ["A", "B"])
    best = rsm.solve(peak, {"y": {"goal": "maximize"}})
    assert best.point_coded == pytest.approx([0.3, -0.2], abs=1e-3)


def test_three_factors_one_target_is_a_surface():
    g = pd.DataFrame(list(itertools.product([-1, 0, 1], repeat=3)), columns=["A", "B", "C"])
    g = g.astype(float)
    g["y"] = g.A + 2 * g.B - g.C
    g.loc[len(g)] = [0, 0, 0, 1e-6]
    fit = rsm.fit(g, "y", ["A", "B", "C"], model="linear")
    sol = rsm.solve(fit, 1.0)
    assert sol.set_dimension == 2 and not sol.unique
    assert np.allclose(sol.iso_coded @ [1, 2, -1], 1.0, atol=1e-6)
    assert sol.point_coded == pytest.approx(np.array([1, 2, -1]) / 6, abs=1e-5)


def test_solve_errors():
    fit = rsm.fit(exact(lambda a, b: a + b), "y", ["A", "B"], model="linear")
    with pytest.raises(RicecalError, match="unknown responses"):
        rsm.solve(fit, {"z": 1.0})
    with pytest.raises(RicecalError, match="goal of y"):
        rsm.solve(fit, Goal("target", 1, 0, 0.5))
    with pytest.raises(RicecalError, match="pick"):
        rsm.solve(fit, 0.5, pick="random")
