"""The chain's pooled first-order model against exact and textbook answers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from ricecal.chain.pooled import pooled_fit

COLUMNS = ["a", "b", "c", "random_seed", "run_dir", "jammed", "y"]


def _ledger(rows: list[tuple]) -> pd.DataFrame:
    return pd.DataFrame(rows, columns=COLUMNS)


def test_exact_plane_is_recovered_and_constants_and_seeds_are_not_factors() -> None:
    # y = 3 + 2a - 5b exactly; c is constant, random_seed varies but is a seed
    points = [(0, 0), (1, 0), (0, 1), (1, 1), (0.5, 0.5), (2, 1), (0.2, 0.7)]
    rows = [(a, b, 7.0, 10007 + 2 * i, f"r{i}", 0, 3 + 2 * a - 5 * b)
            for i, (a, b) in enumerate(points)]
    fit = pooled_fit([_ledger(rows)], ["a", "b", "c", "random_seed"], "y", {"a": 0.5, "b": 0.2})
    assert fit is not None and fit.factors == ["a", "b"] and fit.runs == 7
    assert fit.coefficients == pytest.approx({"Intercept": 3.0, "a": 2.0, "b": -5.0}, abs=1e-9)
    assert fit.prediction == pytest.approx(3.0)  # 3 + 2 * 0.5 - 5 * 0.2
    assert fit.ci95[1] - fit.ci95[0] == pytest.approx(0.0, abs=1e-6)


def test_noisy_prediction_interval_is_the_textbook_one() -> None:
    rng = np.random.default_rng(5)
    a = rng.uniform(0, 1, 30)
    b = rng.uniform(0, 1, 30)
    y = 30 + 8 * a + 4 * b + rng.normal(0, 3, 30)
    rows = [(a[i], b[i], 1.0, 10007 + 2 * i, f"r{i}", 0, y[i]) for i in range(30)]
    at = {"a": 0.9, "b": 0.1}
    fit = pooled_fit([_ledger(rows)], ["a", "b", "c"], "y", at)
    # by hand: beta = (X'X)^-1 X'y, s^2 = RSS / (n - 3), se = s sqrt(x0' (X'X)^-1 x0)
    x = np.column_stack([np.ones(30), a, b])
    xtx_inv = np.linalg.inv(x.T @ x)
    beta = xtx_inv @ x.T @ y
    s = np.sqrt(np.sum((y - x @ beta) ** 2) / 27)
    x0 = np.array([1.0, 0.9, 0.1])
    mean = x0 @ beta
    half = stats.t.ppf(0.975, 27) * s * np.sqrt(x0 @ xtx_inv @ x0)
    assert fit is not None
    assert fit.prediction == pytest.approx(mean)
    assert fit.ci95 == pytest.approx((mean - half, mean + half))
    assert fit.residual_sd == pytest.approx(s)
    assert fit.ci95[0] < 30 + 8 * 0.9 + 4 * 0.1 < fit.ci95[1]  # covers the truth (seed 5)


def test_jammed_unmeasured_and_repeated_runs_are_left_out() -> None:
    rows = [(i % 3, i % 2, 1.0, 10007 + 2 * i, f"r{i}", 0, 10.0 + i % 3 + 2 * (i % 2))
            for i in range(8)]
    first = _ledger(rows)
    second = _ledger([(0, 0, 1.0, 1, "j", 1, 90.0),  # jammed: its 90 is a convention
                      (1, 1, 1.0, 3, "n", 0, float("nan")),  # no response
                      rows[0]])  # r0 again (a cached run): counted once
    fit = pooled_fit([first, second], ["a", "b"], "y", {"a": 1, "b": 1}, censored="jammed")
    assert fit is not None and fit.runs == 8
    assert fit.prediction == pytest.approx(13.0)


def test_too_few_runs_give_no_fit() -> None:
    rows = [(i, i % 2, 1.0, 10007, f"r{i}", 0, float(i)) for i in range(4)]
    assert pooled_fit([_ledger(rows)], ["a", "b"], "y", {"a": 0, "b": 0}) is None
