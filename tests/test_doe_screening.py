"""Plackett-Burman screening: effects from a known model, t and p cross-checked by OLS."""

from __future__ import annotations

import numpy as np
import pytest
import statsmodels.api as sm

from ricecal import doe


def test_effects_and_dummy_error_from_a_known_model():
    d = doe.plackett_burman(list("abcdefgh"), seed=5)  # 12 runs, 3 dummies
    y = 5 + 2 * d.a - 1 * d.c + 0.3 * d.dummy1 - 0.2 * d.dummy2 + 0.1 * d.dummy3
    d["y"] = y
    s = doe.pb_screen(d, "y", list("abcdefgh")).set_index("factor")
    assert s.loc["a", "effect"] == pytest.approx(4.0)
    assert s.loc["c", "effect"] == pytest.approx(-2.0)
    assert s.loc["b", "effect"] == pytest.approx(0.0, abs=1e-12)
    # MSE = mean dummy SS = 12/4 * (0.6^2 + 0.4^2 + 0.2^2) / 3 = 0.56
    assert s.attrs["mse"] == pytest.approx(0.56)
    assert s.attrs["df_error"] == 3
    # independent route: OLS on the factor columns, whose residual is the dummy columns
    ols = sm.OLS(d.y, sm.add_constant(d[list("abcdefgh")])).fit()
    for name in "abcdefgh":
        assert s.loc[name, "t"] == pytest.approx(ols.tvalues[name], rel=1e-9, abs=1e-9)
        assert s.loc[name, "p"] == pytest.approx(ols.pvalues[name], rel=1e-9)
    assert list(s.index[:2]) == ["a", "c"] and s.significant.sum() == 2


def test_center_points_are_ignored():
    d = doe.plackett_burman(list("abc"), runs=8, center=3, seed=None)
    d["y"] = 1 + 0.5 * d.b + 0.1 * d.dummy1 + np.where(d.point_type == "center", 9.0, 0.0)
    s = doe.pb_screen(d, "y", list("abc")).set_index("factor")
    assert s.loc["b", "effect"] == pytest.approx(1.0)
