"""Steepest ascent checked against Montgomery, Design and Analysis of Experiments, Example 11.1."""

from __future__ import annotations

import pytest

from ricecal import doe
from ricecal.errors import RicecalError

# Example 11.1: time 30-40 min, temperature 150-160 F; yhat = 40.44 + 0.775 x1 + 0.325 x2.
# A step of 5 min in time is dx1 = 1 coded, dx2 = 0.325/0.775 = 0.42 coded = 2.1 F.
RANGES = {"time": (30.0, 40.0), "temp": (150.0, 160.0)}
COEFS = {"Intercept": 40.44, "time": 0.775, "temp": 0.325}


def test_path_follows_the_gradient_in_coded_units():
    p = doe.steepest_ascent(COEFS, RANGES, base_step=5.0, n_steps=12)
    assert len(p) == 13 and p.attrs["base_factor"] == "time"
    assert p.attrs["delta_coded"]["temp"] == pytest.approx(0.325 / 0.775)
    assert list(p["time_nat"].iloc[:3]) == pytest.approx([35.0, 40.0, 45.0])
    assert p["temp_nat"].iloc[1] == pytest.approx(155.0 + 5 * 0.325 / 0.775)  # 157.1 F
    assert p["time_nat"].iloc[-1] == pytest.approx(95.0)  # origin + 12 steps


def test_descent_base_factor_and_limits():
    p = doe.steepest_ascent(COEFS, RANGES, base_step=1.0, base_factor="temp", maximize=False,
                            n_steps=10, limits={"time": (20.0, 50.0)})
    # temp moves -1 F = -0.2 coded per step, time -0.2 * 0.775/0.325 coded = -2.385 min
    assert p["temp_nat"].iloc[1] == pytest.approx(154.0)
    assert p["time_nat"].iloc[1] == pytest.approx(35.0 - 5 * 0.2 * 0.775 / 0.325)
    assert len(p) == 7 and p["time_nat"].min() >= 20.0  # step 7 would be at 18.3 min


def test_stop_rule_on_the_example_responses():
    # Table 11.3 of the example: responses along the path, origin + 1..12 steps
    y = [41.0, 42.9, 47.1, 49.7, 53.8, 59.9, 65.0, 70.4, 77.6, 80.3, 76.2, 75.1]
    assert doe.ascent_stop(y) == 9  # 10th step, 80.3
    assert doe.ascent_stop(y, patience=3) == 9
    assert doe.ascent_stop([5, 4, 3, 4], maximize=False) == 2
    assert doe.ascent_stop([30.0, 35.0, 39.0, 43.0, 47.0], target=41.41) == 3  # 43 closer than 39
    assert doe.ascent_stop([30.0, 35.0, 40.0, 44.0], target=41.41) == 2


def test_bad_input():
    with pytest.raises(RicecalError, match="temp"):
        doe.steepest_ascent({"time": 1.0}, RANGES)
    with pytest.raises(RicecalError, match="zero"):
        doe.steepest_ascent({"time": 0.0, "temp": 0.0}, RANGES)


def test_path_from_a_fitted_first_order_model():
    from ricecal import rsm

    d = doe.central_composite(RANGES, center=2, seed=0)
    d["y"] = 40.44 + 0.775 * d.time + 0.325 * d.temp  # exact plane in coded units
    fit = rsm.fit(d, "y", list(RANGES), model="linear", ranges=RANGES)
    p = doe.steepest_ascent(fit, RANGES, base_step=5.0, n_steps=2)
    assert list(p["temp_nat"]) == pytest.approx([155.0, 155 + 5 * 0.325 / 0.775,
                                                 155 + 10 * 0.325 / 0.775])
