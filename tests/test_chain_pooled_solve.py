"""The pooled model's least-change solve against closed forms and a general optimiser."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy.optimize import minimize

from ricecal.chain.pooled_solve import least_change, solve_pooled

COLUMNS = ["a", "b", "c", "random_seed", "run_dir", "y"]


def test_unbounded_answer_is_the_minimum_norm_solution() -> None:
    b = np.array([1.0, 2.0, -0.5])
    low, high = np.full(3, -100.0), np.full(3, 100.0)  # widths equal: plain Euclidean norm
    x, reached = least_change(b, np.zeros(3), low, high, 3.0)
    expected = np.linalg.lstsq(b[None, :], np.array([3.0]), rcond=None)[0]  # min-norm
    assert reached and x == pytest.approx(expected)


def test_bounded_answer_matches_a_general_optimiser() -> None:
    b = np.array([80.0, 10.0])
    start, low, high = np.array([0.13, 0.5]), np.array([0.04, 0.2]), np.array([0.15, 0.8])
    gap = 3.0  # 80 * 0.02 = 1.6 is all the first factor can give inside its bound
    x, reached = least_change(b, start, low, high, gap)
    width = high - low
    result = minimize(lambda v: np.sum(((v - start) / width) ** 2), start, method="SLSQP",
                      bounds=list(zip(low, high, strict=True)),
                      constraints=[{"type": "eq", "fun": lambda v: b @ (v - start) - gap}],
                      options={"ftol": 1e-14})
    assert result.success and reached
    assert x == pytest.approx(result.x, abs=1e-6)
    assert x[0] == pytest.approx(0.15)  # pinned at its bound
    assert b @ (x - start) == pytest.approx(gap)


def test_out_of_reach_gives_the_closest_corner() -> None:
    b = np.array([2.0, -1.0])
    x, reached = least_change(b, np.array([0.5, 0.5]), np.zeros(2), np.ones(2), 10.0)
    assert not reached and x == pytest.approx([1.0, 0.0])  # up where b > 0, down where b < 0


def _plane_ledger(noise: float, seed: int = 3) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    a, b, c = rng.uniform(0, 1, (3, 24))
    y = 10 + 20 * a + 5 * b - 4 * c + noise * rng.normal(size=24)
    return pd.DataFrame({"a": a, "b": b, "c": c, "random_seed": 10007 + 2 * np.arange(24),
                         "run_dir": [f"r{i}" for i in range(24)], "y": y})[COLUMNS]


def test_solve_pooled_meets_the_target_on_an_exact_plane() -> None:
    ledger = _plane_ledger(noise=0.0)
    solved = solve_pooled([ledger], ["a", "b", "c", "random_seed"], "y", 25.0,
                          {"a": 0.3, "b": 0.4}, {"c": 0.5}, {})
    assert solved is not None and solved.reached
    a, b = solved.point["a"], solved.point["b"]
    assert 10 + 20 * a + 5 * b - 4 * 0.5 == pytest.approx(25.0)  # the true plane
    # least change in units of each factor's covered range: the step is along (w_a² 20, w_b² 5)
    w = {n: ledger[n].max() - ledger[n].min() for n in "ab"}
    step = np.array([a - 0.3, b - 0.4])
    direction = np.array([w["a"] ** 2 * 20, w["b"] ** 2 * 5])
    assert step[0] * direction[1] - step[1] * direction[0] == pytest.approx(0.0, abs=1e-9)
    assert solved.fit.prediction == pytest.approx(25.0)


def test_solve_pooled_keeps_inside_the_runs_and_the_limits() -> None:
    ledger = _plane_ledger(noise=0.0)
    solved = solve_pooled([ledger], ["a", "b", "c"], "y", 60.0, {"a": 0.3, "b": 0.4},
                          {"c": 0.5}, {"a": (0.0, 0.6)})
    assert solved is not None and not solved.reached  # 60 needs a far beyond the runs
    assert solved.point["a"] == pytest.approx(0.6)
    assert solved.point["b"] == pytest.approx(ledger["b"].max())


def test_no_solve_from_noise() -> None:
    rng = np.random.default_rng(11)
    ledger = _plane_ledger(noise=0.0)
    ledger["y"] = 30 + rng.normal(0, 5, len(ledger))  # no factor matters
    assert solve_pooled([ledger], ["a", "b", "c"], "y", 32.0, {"a": 0.3, "b": 0.4},
                        {"c": 0.5}, {}) is None
