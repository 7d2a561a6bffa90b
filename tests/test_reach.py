"""The chain's plain statement of whether the runs reach the target."""

from __future__ import annotations

import pandas as pd
import pytest

from ricecal.chain.reach import reach_lines, reach_summary


def _ledger(rows: list[tuple[float, float, int]]) -> pd.DataFrame:
    """Runs (rr, angle, random seed); mu is the same in all of them."""
    return pd.DataFrame([{"rr": rr, "mu": 0.5, "random_seed": seed, "angle": angle,
                          "run_dir": f"run{i}"} for i, (rr, angle, seed) in enumerate(rows)])


RUNS = _ledger([(0.04, 20.0, 1), (0.04, 22.0, 2), (0.07, 25.0, 3), (0.10, 27.0, 4),
                (0.10, 29.0, 5), (0.10, 31.0, 6)])


def test_a_target_above_every_run_is_out_of_reach_and_names_the_closest_set() -> None:
    path = pd.DataFrame({"rr_nat": [0.07, 0.135, 0.20], "mu_nat": [0.5, 0.5, 0.5]})
    reach = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 41.41,
                          limits={"rr": (0.0, 0.20), "mu": (0.1, 0.8)}, ascent_path=path)
    assert not reach["bracketed"] and reach["groups"] == 3
    assert reach["closest"] == {"mean": 29.0, "runs": 3, "at": {"rr": 0.10}}
    assert reach["lowest"]["mean"] == 21.0 and reach["highest"]["mean"] == 29.0
    assert reach["ascent_at_limits"] == ["rr"]
    text = reach_lines(reach, "angle", 41.41)[0]
    assert "out of reach" in text and "29" in text and "limit of rr" in text


def test_a_target_between_run_means_is_bracketed() -> None:
    reach = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 26.0)
    assert reach["bracketed"]
    assert reach["closest"]["at"] == {"rr": 0.07}
    assert "bracket" in reach_lines(reach, "angle", 26.0)[0]


def test_censored_runs_do_not_count_as_reached() -> None:
    jammed = pd.concat([RUNS, pd.DataFrame([{"rr": 0.2, "mu": 0.5, "random_seed": 9,
                                             "angle": 90.0, "run_dir": "j", "jammed": 1}])])
    reach = reach_summary([jammed], ["rr", "mu", "random_seed"], "angle", 41.41,
                          censored="jammed")
    assert not reach["bracketed"]
    assert reach["highest"]["mean"] == pytest.approx(29.0)


def test_a_bracket_counts_only_beyond_the_run_to_run_scatter() -> None:
    """Pooled SD of RUNS by hand: SS 2 + 8 over 1 + 2 df, sd = sqrt(10/3) = 1.826; one-sided
    t(0.95, 3) = 2.3534 (table). The rr 0.04 pair's upper bound is 21 + 3.04 = 24.04 and the
    rr 0.10 triple's lower bound 29 - 2.48 = 26.52; the single run at 0.07 spans +-4.30."""
    shown = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 26.0)
    assert shown["shown_bracketed"]
    assert (shown["clearly_above"], shown["clearly_below"]) == (1, 1)
    # 27 lies below the 0.10 mean (29) but inside its scatter (lower bound 26.52)
    unshown = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 27.0)
    assert unshown["bracketed"] and not unshown["shown_bracketed"]
    assert (unshown["clearly_above"], unshown["clearly_below"]) == (0, 1)
    text = reach_lines(unshown, "angle", 27.0)[0]
    assert "Reach not shown" in text and "no set lies above" in text
    # 24.0 lies just inside the pair's upper bound (24.04): only the triple is clear of it
    edge = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 24.0)
    assert (edge["clearly_above"], edge["clearly_below"]) == (1, 0)
    assert "no set lies below" in reach_lines(edge, "angle", 24.0)[0]


def test_a_record_without_the_scatter_test_still_reads() -> None:
    """Records written before the scatter test (no shown_bracketed) keep their old line."""
    old = {"bracketed": True, "groups": 3, "lowest": {"mean": 20.0}, "highest": {"mean": 30.0},
           "closest": {"mean": 26.0, "runs": 1, "at": {}}}
    assert reach_lines(old, "angle", 25.0)[0].startswith("Reach: the runs bracket the target 25")


def test_the_closest_replicated_set_comes_with_the_interval_of_its_mean() -> None:
    """Pooled SD sqrt(10/3) = 1.826 on 3 df (see above); two-sided t(0.975, 3) = 3.182
    (table). The rr 0.10 triple: 29 +- 3.182 * 1.826 / sqrt(3) = 29 +- 3.355; the rr 0.04
    pair: 21 +- 4.109. A single run (rr 0.07, 25) never counts as replicated."""
    far = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 41.41)
    best = far["closest_replicated"]
    assert (best["mean"], best["runs"], best["at"]) == (29.0, 3, {"rr": 0.10})
    assert best["ci95"] == pytest.approx([29 - 3.355, 29 + 3.355], abs=2e-3)
    text = reach_lines(far, "angle", 41.41)[0]
    assert "of the sets run more than once the closest is 29 (3 runs, 95 % interval " \
           "25.65–32.35" in text
    near = reach_summary([RUNS], ["rr", "mu", "random_seed"], "angle", 24.9)
    assert near["closest"]["runs"] == 1  # the single run at 25 is closest ...
    assert near["closest_replicated"]["mean"] == 21.0  # ... the pair is the closest replicated
    assert near["closest_replicated"]["ci95"] == pytest.approx([21 - 4.109, 21 + 4.109],
                                                               abs=2e-3)
    alone = reach_summary([RUNS.iloc[[0, 2, 3]]], ["rr", "mu", "random_seed"], "angle", 41.41)
    assert alone["closest_replicated"] is None
    assert "more than once" not in reach_lines(alone, "angle", 41.41)[0]
