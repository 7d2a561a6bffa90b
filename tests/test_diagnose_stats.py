"""The diagnosis's statistics against independent computations (no engine runs)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from ricecal.diagnose.fit import Emulator, Prediction, cv_error, fit_theta, squared_error
from ricecal.diagnose.measured import Condition
from ricecal.diagnose.residuals import holm, pooled_variance, residual_tests
from ricecal.diagnose.simulate import CellResult


def _cond(x: float, values: list[float]) -> Condition:
    v = np.array(values)
    return Condition({"speed": x}, len(v), float(v.mean()), float(v.std(ddof=1)),
                     tuple(values))


def test_holm_matches_the_textbook_step_down() -> None:
    p = [0.01, 0.04, 0.03, 0.005]
    # sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1, then running maxima
    assert holm(p) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_bias_test_of_one_condition_is_welchs_t_test() -> None:
    """With one condition, the bias test is Welch's two-sample t test (same t, same
    Satterthwaite df)."""
    rng = np.random.default_rng(3)
    measured = rng.normal(1.0, 0.2, 7).tolist()
    simulated = rng.normal(0.8, 0.1, 5)
    out = residual_tests([_cond(1.0, measured)], [CellResult(simulated, [])], [], (0.0, 0.0),
                         0.05)
    bias = next(t for t in out.tests if t.kind == "bias")
    welch = stats.ttest_ind(measured, simulated, equal_var=False)
    assert bias.effect == pytest.approx(np.mean(measured) - simulated.mean())
    assert bias.p == pytest.approx(welch.pvalue, rel=1e-9)


def test_trend_test_finds_a_slope_and_not_a_constant_offset() -> None:
    """Residuals growing with the condition: the slope test fires; a constant offset: only the
    bias test does (no trend)."""
    rng = np.random.default_rng(4)
    xs = [0.005, 0.01, 0.02, 0.04]
    sim = [CellResult(rng.normal(0.10, 0.004, 6), []) for _ in xs]
    trend = [_cond(x, (0.10 + 1.5 * x + rng.normal(0, 0.004, 6)).tolist()) for x in xs]
    offset = [_cond(x, (0.12 + rng.normal(0, 0.004, 6)).tolist()) for x in xs]
    with_trend = residual_tests(trend, sim, ["speed"], (0.0, 0.0), 0.05)
    with_offset = residual_tests(offset, sim, ["speed"], (0.0, 0.0), 0.05)
    slope = next(t for t in with_trend.tests if t.kind == "mean")
    assert slope.p_adjusted < 0.01 and slope.effect == pytest.approx(1.5, rel=0.3)
    assert next(t for t in with_offset.tests if t.kind == "mean").p > 0.05
    assert next(t for t in with_offset.tests if t.kind == "bias").p_adjusted < 0.01


def test_spread_test_is_an_f_test_and_allows_for_the_noise_floor() -> None:
    """Pooled measured variance against the simulated one: an F test with the pooled degrees
    of freedom; an excess as large as the allowed instrument noise is no discrepancy."""
    rng = np.random.default_rng(5)
    xs = [1.0, 2.0, 3.0]
    sim = [CellResult(rng.normal(10, 0.1, 5), []) for _ in xs]
    wide = [_cond(x, rng.normal(10, 0.4, 8).tolist()) for x in xs]
    out = residual_tests(wide, sim, ["speed"], (0.0, 0.0), 0.05)
    spread = next(t for t in out.tests if t.kind == "spread" and t.column is None)
    s2, df_m = pooled_variance([c.sd for c in wide], [c.n for c in wide])
    v2, df_s = pooled_variance([s.sd for s in sim], [5, 5, 5])
    assert spread.effect == pytest.approx(math.sqrt(s2 / v2))
    assert spread.p == pytest.approx(min(1, 2 * stats.f.sf(s2 / v2, df_m, df_s)), rel=1e-9)
    assert out.spread_found
    # the same data with up to 0.5 of instrument noise allowed: not beyond noise
    floor = residual_tests(wide, sim, ["speed"], (0.0, 0.5), 0.05)
    assert not floor.spread_found


def test_distribution_error_is_the_wasserstein_distance_less_sampling_noise() -> None:
    """W2 of two normals is sqrt(dm^2 + ds^2); the measured mean's and SD's sampling
    variances (s^2/n, s^2/(2(n-1))) and the prediction's are taken off."""
    cond = _cond(1.0, [1.0, 1.4, 0.8, 1.2, 1.1])
    pred = Prediction(0.9, 0.05, mean_var=0.001, sd_var=0.0004)
    s, n = cond.sd, cond.n
    expected = ((cond.mean - 0.9) ** 2 - s**2 / n - 0.001
                + (s - 0.05) ** 2 - s**2 / (2 * (n - 1)) - 0.0004)
    assert squared_error("distribution", cond, pred) == pytest.approx(expected)
    assert squared_error("mean", cond, pred) == pytest.approx((cond.mean - 0.9) ** 2
                                                              - s**2 / n - 0.001)
    assert cv_error([-0.1, 0.02]) == 0.0  # all noise: no error left
    assert cv_error([0.04, 0.0]) == pytest.approx(math.sqrt(0.02))


def test_the_fit_recovers_a_known_level_and_never_extrapolates() -> None:
    """An emulator linear in theta (mean 1 + 2 theta at every condition): data made at theta
    0.3 give 0.3; data beyond the last probe give the last probe."""
    levels = np.array([0.0, 0.2, 0.5])
    means = np.tile(1 + 2 * levels, (3, 1))
    emulator = Emulator(levels, means, np.full(3, 0.01), np.full((3, 3), 6.0))
    at = [Condition({"speed": x}, 8, 1.6, 0.01) for x in (1.0, 2.0, 3.0)]
    assert fit_theta(emulator, at, [0, 1, 2], 1e-4, 0.0) == pytest.approx(0.3, abs=2e-3)
    beyond = [Condition({"speed": x}, 8, 3.0, 0.01) for x in (1.0, 2.0, 3.0)]
    assert fit_theta(emulator, beyond, [0, 1, 2], 1e-4, 0.0) == pytest.approx(0.5)


def test_held_out_runs_make_the_prediction_four_times_as_precise_as_the_measured_mean():
    """Monte Carlo: with the run count chosen, the variance of a held-out mean of r runs of
    SD sigma is at most a quarter of the measured mean's (n specimens of SD s)."""
    from ricecal.diagnose.run import MAX_HOLDOUT_RUNS, holdout_runs

    rng = np.random.default_rng(7)
    wide = [Condition({"v": 1.0}, 10, 0.1, 0.03), Condition({"v": 2.0}, 10, 0.1, 0.025)]
    r = holdout_runs(wide, [0.03, 0.03], replicates=6)
    means = rng.normal(0.0, 0.03, size=(20000, r)).mean(axis=1)
    assert means.var() <= 1.05 * 0.025**2 / 10 / 4  # the tighter condition decides
    assert r <= math.ceil(4 * 10 * (0.03 / 0.025) ** 2)
    narrow = [Condition({"v": 1.0}, 5, 0.1, 0.02)]  # the cause moves means, not the spread
    assert holdout_runs(narrow, [0.002], replicates=4) == 8  # twice the replicates
    assert holdout_runs(wide, [1.0, 1.0], replicates=6) == MAX_HOLDOUT_RUNS
