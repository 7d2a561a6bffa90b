"""Pooled run-to-run scatter against hand-computed answers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ricecal.chain.report import _scatter_lines
from ricecal.chain.scatter import pooled_sd, verification_scatter


def _ledger(rows):
    return pd.DataFrame(rows, columns=["a", "b", "random_seed", "run_dir", "y"])


def test_pooled_sd_groups_by_parameters_not_seeds():
    # groups (a, b) = (1, 0): 1, 2, 3 (SS 2, df 2); (2, 0): 10, 14 (SS 8, df 1); (3, 0): single
    first = _ledger([(1, 0, 11, "r1", 1.0), (1, 0, 13, "r2", 2.0), (2, 0, 17, "r3", 10.0)])
    second = _ledger([(1, 0, 19, "r4", 3.0), (2, 0, 23, "r5", 14.0), (3, 0, 29, "r6", 5.0),
                      (1, 0, 11, "r1", 1.0)])  # r1 again (a cached run seen twice): counted once
    sd, dof, groups = pooled_sd([first, second], ["a", "b", "random_seed"], "y")
    assert (dof, groups) == (3, 2)
    assert sd == pytest.approx(math.sqrt(10 / 3))


def test_pooled_sd_skips_unmeasured_runs_and_reports_unknown_without_replicates():
    data = _ledger([(1, 0, 11, "r1", 1.0), (1, 0, 13, "r2", float("nan")), (2, 0, 17, "r3", 4.0)])
    sd, dof, groups = pooled_sd([data], ["a", "b"], "y")
    assert math.isnan(sd) and dof == 0 and groups == 0


def test_verification_interval_and_runs_needed():
    # sd 4 on 10 df, 4 runs at mean 40: se 2, t(0.975, 10) = 2.228139 (tables)
    scatter = verification_scatter(4.0, 10, 3, [38.0, 42.0, 39.0, 41.0], 41.41, 0.02)
    assert scatter.se_verification == pytest.approx(2.0)
    assert scatter.ci95_verification[0] == pytest.approx(40 - 2.228139 * 2, abs=1e-5)
    # (2.228139 * 4 / (0.02 * 41.41))^2 = 115.8 -> 116 runs
    assert scatter.runs_for_tolerance == 116


def test_pass_probability_of_an_exact_calibration_matches_sampled_verifications():
    # 10 runs of SD 7 about the target: z = 0.02 * 41.41 * sqrt(10) / 7 = 0.37414,
    # 2 Phi(z) - 1 = 0.2917 (normal tables); and the share of sampled 10-run means that land
    # inside +-2 % agrees with it
    scatter = verification_scatter(7.0, 9, 1, [41.41] * 10, 41.41, 0.02)
    assert scatter.pass_probability == pytest.approx(0.2917, abs=5e-4)
    means = np.random.default_rng(5).normal(41.41, 7.0, size=(200_000, 10)).mean(axis=1)
    sampled = float(np.mean(np.abs(means - 41.41) <= 0.02 * 41.41))
    assert scatter.pass_probability == pytest.approx(sampled, abs=0.004)
    assert math.isnan(verification_scatter(float("nan"), 0, 0, [40.0], 41.41, 0.02)
                      .pass_probability)


def test_report_calls_a_verification_uninformative_only_when_it_is_a_coin_flip_or_worse():
    def lines(sd):
        scatter = verification_scatter(sd, 9, 1, [41.41] * 10, 41.41, 0.02).to_dict()
        return " ".join(_scatter_lines({"scatter": scatter, "verification": {"tolerance": 0.02}},
                                       "angle_deg"))

    assert "probability about 29 %: at this scatter" in lines(7.0)
    # SD 1: z = 0.8282 * sqrt(10) = 2.619, 2 Phi(z) - 1 = 0.991
    assert "probability about 99 %." in lines(1.0) and "says little" not in lines(1.0)


def test_censored_runs_stay_out():
    data = pd.DataFrame({"a": [1, 1, 1], "run_dir": ["r1", "r2", "r3"], "y": [40.0, 44.0, 90.0],
                         "jammed": [0.0, 0.0, 1.0]})
    sd, dof, groups = pooled_sd([data], ["a"], "y", censored="jammed")
    assert (dof, groups) == (1, 1) and sd == pytest.approx(math.sqrt(8.0))
