"""The belt test's damage count and the validation's statistics and inputs, against hand-made
answers (no LIGGGHTS): a break log written by hand names which seeds broke when; the count
must find exactly the seeds whose joint broke inside the window, drop from the denominator
those broken before it, and ignore bud-internal bonds and lost atoms."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ricecal.bond.logs import BREAK_COLUMNS
from ricecal.errors import RicecalError
from ricecal.physical.belt import damage_counts
from ricecal.validate.belt import per_speed, read_measured, trend, wilson

# four seeds; seed k's joint bond joins bud atom k+1 to matrix atom 100+k; seed 3 has two
# joint bonds (atoms 4 and 5 to 103)
JOINT = np.array([[101, 1], [102, 2], [103, 3], [104, 4], [104, 5]])
SEED = np.array([0, 1, 2, 3, 3])


def log(rows: list[tuple[int, int, int, str]]) -> pd.DataFrame:
    """Break log rows (step, id1, id2, mode) with the driver's columns."""
    return pd.DataFrame([{"step": s, "time": s * 1e-6, "id1": a, "id2": b, "type": 1,
                          "sigma": 1.0, "tau": 1.0, "strength_factor": 1.0, "mode": m}
                         for s, a, b, m in rows], columns=BREAK_COLUMNS)


def test_a_joint_broken_in_the_window_counts_and_an_unbroken_one_does_not():
    breaks = log([(1500, 2, 102, "tension")])  # seed 1, inside the window (1000, 2000]
    got = damage_counts(breaks, JOINT, SEED, 4, start_step=1000, end_step=2000)
    assert got["damaged"].tolist() == [False, True, False, False]
    assert got["intact"].all()


def test_breaks_before_the_window_leave_the_denominator_and_do_not_count():
    breaks = log([(999, 101, 1, "shear"), (1000, 3, 103, "tension"),  # before / at the start
                  (1001, 104, 4, "shear")])  # seed 3, one of its two joints, in the window
    got = damage_counts(breaks, JOINT, SEED, 4, start_step=1000, end_step=2000)
    assert got["intact"].tolist() == [False, True, False, True]
    assert got["damaged"].tolist() == [False, False, False, True]
    assert not got["detached"].any()  # seed 3 kept one of its two joint bonds
    breaks = log([(1001, 104, 4, "shear"), (1500, 5, 104, "tension")])
    got = damage_counts(breaks, JOINT, SEED, 4, start_step=1000)
    assert got["detached"].tolist() == [False, False, False, True]


def test_internal_bonds_lost_atoms_and_breaks_after_the_window_do_not_count():
    breaks = log([(1200, 1, 6, "tension"),  # bud-internal bond of seed 0
                  (1300, 2, 102, "lost"),  # an atom left the box: not a break
                  (2001, 3, 103, "shear")])  # after the window
    got = damage_counts(breaks, JOINT, SEED, 4, start_step=1000, end_step=2000)
    assert not got["damaged"].any() and got["intact"].all()


def test_wilson_interval_matches_its_formula_and_covers_zero_counts():
    lo, hi = wilson(0, 100)
    assert lo == pytest.approx(0.0, abs=1e-15)
    assert hi == pytest.approx(1.959963984540054**2 / (100 + 3.8414588), rel=1e-6)
    lo, hi = wilson(30, 100)
    # scipy's binomtest gives the same Wilson interval
    from scipy.stats import binomtest

    ci = binomtest(30, 100).proportion_ci(0.95, method="wilson")
    assert (lo, hi) == pytest.approx((ci.low, ci.high), rel=1e-9)


@pytest.mark.parametrize("trials", [3, 12, 100, 3000])
def test_wilson_interval_holds_the_share_at_none_and_all(trials: int):
    """No successes: the interval starts at 0; all: it ends at 1 (exactly, so that a plot's
    error bars, share minus bound, are never negative: 0/12 holes gave a bound of 2.8e-17)."""
    from scipy.stats import binomtest

    for k in (0, trials):
        lo, hi = wilson(k, trials)
        ci = binomtest(k, trials).proportion_ci(0.95, method="wilson")
        assert lo <= k / trials <= hi
        assert (lo, hi) == pytest.approx((ci.low, ci.high), abs=1e-12)


def ledger(rates: dict[float, list[tuple[int, int]]]) -> pd.DataFrame:
    rows = []
    for speed, runs in rates.items():
        for damaged, total in runs:
            rows.append({"belt_speed": speed, "damage_rate": damaged / total,
                         "damaged_seeds": damaged, "seeds_with_bud": total, "holes_filled": 3,
                         "holes_passed": 4, "engine_cpu_s": 10.0, "engine_wall_s": 12.0})
    return pd.DataFrame(rows)


def test_per_speed_means_and_intervals():
    table = ledger({0.05: [(1, 100), (3, 100), (2, 100)], 0.17: [(0, 100)] * 3})
    rows = per_speed(table, [0.05, 0.17])
    assert rows[0]["damage_rate"] == pytest.approx(0.02)
    # Student: mean 0.02, sd 0.01, t(0.975, 2) = 4.303
    assert rows[0]["damage_rate_ci95_t"] == pytest.approx([0.0, 0.02 + 4.302653 * 0.01 / 3**0.5],
                                                          rel=1e-5)
    w = wilson(6, 300)
    assert rows[0]["damage_rate_ci95"][0] == pytest.approx(0.0)
    assert rows[0]["damage_rate_ci95"][1] == pytest.approx(max(w[1], 0.02 + 4.302653 * 0.01
                                                               / 3**0.5), rel=1e-5)
    # all zero: Student's interval is [0, 0], the envelope keeps Wilson's
    assert rows[1]["damage_rate_ci95"] == pytest.approx(list(wilson(0, 300)))
    assert rows[1]["fill_rate"] == pytest.approx(0.75)


def test_trend_finds_a_rise_beyond_scatter_and_not_within_it():
    rising = ledger({0.05: [(1, 100), (2, 100)], 0.11: [(4, 100), (5, 100)],
                     0.17: [(8, 100), (9, 100)]})
    t = trend(rising)
    assert t["rises"] and t["slope_ci95"][0] > 0
    # np.polyfit gives the same slope
    assert t["slope_per_m_s"] == pytest.approx(np.polyfit(rising["belt_speed"],
                                                          rising["damage_rate"], 1)[0])
    flat = ledger({0.05: [(1, 100), (6, 100)], 0.11: [(5, 100), (1, 100)],
                   0.17: [(2, 100), (4, 100)]})
    assert not trend(flat)["rises"]


def write(tmp_path, text: str):
    path = tmp_path / "measured.csv"
    path.write_text(text)
    return path


SPEEDS = [0.05, 0.08, 0.11, 0.14, 0.17]


def test_a_measured_csv_is_read_and_bad_ones_are_one_line_errors(tmp_path):
    good = read_measured(write(tmp_path, "belt_speed,damage_rate,n_seeds\n0.05,0.01,500\n"
                                         "0.17,0.03,500\n"), SPEEDS)
    assert good["damage_rate"].tolist() == [0.01, 0.03]
    cases = {
        "belt_speed,rate\n0.05,0.01\n": "needs columns belt_speed, damage_rate",
        "belt_speed,damage_rate\n0.05,abc\n": "damage_rate is not a finite number",
        "belt_speed,damage_rate\n0.3,0.01\n": "not one of the simulated speeds",
        "belt_speed,damage_rate\n0.05,2.5\n": "not a fraction in",
        "belt_speed,damage_rate\n0.05,0.01\n0.05,0.02\n": "listed twice",
        "belt_speed,damage_rate,n_seeds\n0.05,0.01,0\n": "n_seeds must be a whole number",
        "belt_speed,damage_rate\n0.05\n": "has 1 fields",
        "belt_speed,damage_rate,colour\n0.05,0.01,red\n": "unknown column",
        "belt_speed,damage_rate\n": "no rows",
    }
    for text, message in cases.items():
        with pytest.raises(RicecalError, match=message) as error:
            read_measured(write(tmp_path, text), SPEEDS)
        assert "\n" not in str(error.value)
    assert math.isclose(float(good["belt_speed"].iloc[1]), 0.17)
