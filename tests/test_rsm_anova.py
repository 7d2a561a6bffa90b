"""ANOVA statistics on small designs whose answers are worked out by hand."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from ricecal import doe, rsm
from ricecal.errors import RicecalError

# 2^2 factorial plus three centre points
X = [(-1, -1), (1, -1), (-1, 1), (1, 1), (0, 0), (0, 0), (0, 0)]
Y = [1.0, 5.0, 3.0, 9.0, 4.0, 5.0, 6.0]


@pytest.fixture()
def twofi() -> rsm.FitResult:
    data = pd.DataFrame(X, columns=["A", "B"]).assign(y=Y)
    return rsm.fit(data, "y", ["A", "B"], model="interaction")


def test_hand_worked_factorial_with_centre_points(twofi):
    # effects by contrasts: bA = 10/4, bB = 6/4, bAB = 2/4; SS = 4 b^2
    c = twofi.coef_coded
    assert c["A"] == pytest.approx(2.5) and c["B"] == pytest.approx(1.5)
    assert c["A:B"] == pytest.approx(0.5) and c["Intercept"] == pytest.approx(33 / 7)
    a = twofi.anova
    assert list(a.loc[["A", "B", "A:B"], "ss"]) == pytest.approx([25.0, 9.0, 1.0])
    sst = 193 - 33**2 / 7
    assert a.loc["Cor Total", "ss"] == pytest.approx(sst)
    assert a.loc["Model", "ss"] == pytest.approx(35.0)
    sse = sst - 35.0
    assert a.loc["Residual", "ss"] == pytest.approx(sse) and a.loc["Residual", "df"] == 3
    # pure error: centres 4, 5, 6 -> SS 2 on 2 df; lack of fit = curvature
    # nF nC (mean_F - mean_C)^2 / (nF + nC) = 4 * 3 * 0.25 / 7
    assert a.loc["Pure Error", "ss"] == pytest.approx(2.0)
    assert a.loc["Lack of Fit", "ss"] == pytest.approx(3 / 7)
    assert a.loc["Lack of Fit", "F"] == pytest.approx((3 / 7) / 1.0)
    assert a.loc["A", "F"] == pytest.approx(25 / (sse / 3))
    assert a.loc["A", "p"] == pytest.approx(stats.f.sf(25 / (sse / 3), 1, 3))
    assert a.loc["Model", "F"] == pytest.approx((35 / 3) / (sse / 3))
    assert twofi.r2 == pytest.approx(35 / sst)
    assert twofi.r2_adj == pytest.approx(1 - (sse / 3) / (sst / 6))


def test_press_adequate_precision_and_cv_by_hand(twofi):
    # leverages: 1/7 + 3/4 at factorial points, 1/7 at centres; residuals -3/14 (factorial),
    # 5 - 33/7 + (-1, 0, 1) at the centres
    e_f, h_f, h_c = 4.5 - 33 / 7, 1 / 7 + 0.75, 1 / 7
    e_c = np.array([4.0, 5.0, 6.0]) - 33 / 7
    press = 4 * (e_f / (1 - h_f)) ** 2 + ((e_c / (1 - h_c)) ** 2).sum()
    sst = 193 - 33**2 / 7
    assert twofi.press == pytest.approx(press)
    assert twofi.r2_pred == pytest.approx(1 - press / sst)
    mse = (sst - 35) / 3
    yhat_range = (33 / 7 + 4.5) - (33 / 7 - 3.5)  # predictions at (1,1) and (-1,-1)
    assert twofi.adeq_precision == pytest.approx(yhat_range / math.sqrt(4 * mse / 7))
    assert twofi.cv_percent == pytest.approx(100 * math.sqrt(mse) / (33 / 7))


def test_partial_ss_equals_wald_form_on_a_non_orthogonal_design():
    rng = np.random.default_rng(4)
    x = rng.uniform(-1, 1, size=(15, 3))
    y = 2 + x[:, 0] - 0.5 * x[:, 1] * x[:, 2] + 0.7 * x[:, 2] ** 2 + rng.normal(0, 0.1, 15)
    data = pd.DataFrame(x, columns=["a", "b", "c"]).assign(y=y)
    fit = rsm.fit(data, "y", ["a", "b", "c"], model="quadratic")
    cols = [np.ones(15)] + [x[:, i] for i in range(3)]
    cols += [x[:, i] * x[:, j] for i, j in itertools.combinations(range(3), 2)]
    cols += [x[:, i] ** 2 for i in range(3)]
    m = np.column_stack(cols)
    inv = np.linalg.inv(m.T @ m)
    beta = inv @ m.T @ y
    wald = beta[1:] ** 2 / np.diag(inv)[1:]
    assert fit.term_names == ["a", "b", "c", "a:b", "a:c", "b:c", "a^2", "b^2", "c^2"]
    np.testing.assert_allclose(fit.anova.loc[fit.term_names, "ss"], wald, rtol=1e-9)
    assert fit.lack_of_fit() is None and fit.pure_error() == (0.0, 0)


def test_natural_coefficients_recover_a_known_polynomial():
    # y = 3 - 2 u + 0.5 v + 4 u v - 1.5 u^2 + 0.25 v^2 in natural units u in [10, 30], v in [0, 2]
    d = doe.central_composite({"u": (10.0, 30.0), "v": (0.0, 2.0)}, center=2, seed=1)
    u, v = d["u_nat"], d["v_nat"]
    d["y"] = 3 - 2 * u + 0.5 * v + 4 * u * v - 1.5 * u**2 + 0.25 * v**2
    fit = rsm.fit(d, "y", ["u", "v"], ranges={"u": (10.0, 30.0), "v": (0.0, 2.0)})
    expect = {"Intercept": 3, "u": -2, "v": 0.5, "u:v": 4, "u^2": -1.5, "v^2": 0.25}
    for k, val in expect.items():
        assert fit.coef_natural[k] == pytest.approx(val, abs=1e-7)
    assert fit.predict(pd.DataFrame({"u_nat": [15.0], "v_nat": [1.5]}))[0] == pytest.approx(
        3 - 30 + 0.75 + 90 - 337.5 + 0.5625)
    # fitting from natural columns gives the same model
    nat = rsm.fit(d, "y", ["u", "v"], ranges={"u": (10.0, 30.0), "v": (0.0, 2.0)},
                  units="natural")
    assert nat.coef_coded == pytest.approx(fit.coef_coded)


def test_errors_name_the_field():
    data = pd.DataFrame(X, columns=["A", "B"]).assign(y=Y)
    with pytest.raises(RicecalError, match="response column 'z'"):
        rsm.fit(data, "z", ["A", "B"])
    with pytest.raises(RicecalError, match="not estimable"):
        rsm.fit(data.iloc[:5], "y", ["A", "B"], model="quadratic")
    with pytest.raises(RicecalError, match="model"):
        rsm.fit(data, "y", ["A", "B"], model="cubic")
    bad = data.astype({"y": object})
    bad.loc[2, "y"] = "x"
    with pytest.raises(RicecalError, match=r"rows \[2\]"):
        rsm.fit(bad, "y", ["A", "B"], model="linear")
