"""The paper's Tables 4/5 and 7/8 and equations (1)/(2), at the printed precision.

Printed figures that cannot be reproduced are tested at the value the data imply and explained
in docs/statistics.md (Table 8's X6 sum of squares, equation (1)'s x1*x2 coefficient).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ricecal import rsm

EXP = Path(__file__).resolve().parents[1] / "experiments"
T4_RANGES = {"X1": (0.46, 0.66), "X2": (0.049, 0.091)}
# Table 6, stiffnesses in units of 1e8 N/m (as in equation (2)), stresses in Pa
T7_RANGES = {"X3": (0.30, 1.90), "X4": (0.37, 1.77), "X5": (0.05e6, 2.05e6),
             "X6": (0.05e6, 2.05e6)}


def printed(value: float, text: str) -> bool:
    """``value`` rounds to the printed ``text`` (decimal or e-notation)."""
    mant = text.lower().split("e")[0]
    decimals = len(mant.split(".")[1]) if "." in mant else 0
    exp = int(text.lower().split("e")[1]) if "e" in text.lower() else 0
    half = 0.5 * 10.0 ** (exp - decimals)
    # 1e-6 of the half unit: a value on a rounding tie (Table 8's X3:X5 is 2.4025e-06 exactly)
    # lands a few ulps either side of it, by library version
    return abs(value - float(text)) <= half * (1 + 1e-6)


@pytest.fixture(scope="module")
def table4() -> rsm.FitResult:
    data = pd.read_csv(EXP / "paper_table4.csv")
    data = rsm.snap_axial(data, ["X1", "X2"], np.sqrt(2))  # Table 4 prints 1.414
    return rsm.fit(data, "theta", ["X1", "X2"], model="quadratic", ranges=T4_RANGES)


@pytest.fixture(scope="module")
def table7() -> rsm.FitResult:
    data = pd.read_csv(EXP / "paper_table7.csv")
    return rsm.fit(data, "shear_force", list(T7_RANGES), model="quadratic", ranges=T7_RANGES)


TABLE5 = {  # source: (SS, df, MS, F, p)
    "Model": ("178.29", 5, "35.66", "42.82", "0.0004"),
    "X1": ("50.81", 1, "50.81", "61.02", "0.0006"),
    "X2": ("94.59", 1, "94.59", "113.59", "0.0001"),
    "X1:X2": ("29.87", 1, "29.87", "35.86", "0.0019"),
    "X1^2": ("2.37", 1, "2.37", "2.85", "0.1523"),
    "X2^2": ("1.49", 1, "1.49", "1.79", "0.2391"),
    "Residual": ("4.16", 5, "0.8328", None, None),
    "Lack of Fit": ("3.99", 3, "1.33", "15.68", "0.0605"),
    "Pure Error": ("0.1698", 2, "0.0849", None, None),
}


@pytest.mark.parametrize("source", list(TABLE5))
def test_table5_anova(table4, source):
    row = table4.anova.loc[source]
    ss, df, ms, f, p = TABLE5[source]
    assert printed(row.ss, ss) and row.df == df and printed(row.ms, ms)
    if f is not None:
        assert printed(row.F, f) and printed(row.p, p)


def test_table5_r2_and_json(table4):
    assert printed(table4.r2, "0.9772")
    d = table4.to_dict()
    assert [t["term"] for t in d["terms"]] == ["X1", "X2", "X1:X2", "X1^2", "X2^2"]
    assert d["model_df"] == 5 and d["residual_df"] == 5 and printed(d["model_F"], "42.82")
    assert d["lack_of_fit"]["df"] == 3 and printed(d["lack_of_fit"]["p"], "0.0605")
    assert d["pure_error"] == {"ss": pytest.approx(0.1698), "df": 2}
    # the x1*x2 coefficient in coded units is the factorial contrast (51.14-39.49-38.15+37.43)/4
    assert d["terms"][2]["coef"] == pytest.approx(10.93 / 4)


def test_table5_needs_exact_alpha():
    """With the axial points at 1.414 as printed, X1's F is 61.06, not the printed 61.02."""
    data = pd.read_csv(EXP / "paper_table4.csv")
    fit = rsm.fit(data, "theta", ["X1", "X2"], ranges=T4_RANGES)
    assert not printed(fit.anova.loc["X1", "F"], "61.02")
    assert printed(fit.anova.loc["X1", "F"], "61.06")


def test_equation1_reduced_model(table4):
    red = rsm.reduce(table4, alpha=0.05)
    assert red.term_names == ["X1", "X2", "X1:X2"]  # X1^2, X2^2 dropped (p > 0.05)
    c = red.coef_natural
    assert printed(c["Intercept"], "66.93")
    assert printed(c["X1"], "-65.88")
    assert printed(c["X2"], "-564.92")
    # the paper prints 1301.09; the data give 2.7325 / (0.1 * 0.021) = 1301.19 (docs/statistics.md)
    assert c["X1:X2"] == pytest.approx(2.7325 / (0.1 * 0.021))
    assert printed(c["X1:X2"], "1301.2")


TABLE8 = {  # source: (SS, MS, F, p); every term has 1 df
    "Model": ("0.4006", "0.0286", "26.35", None),
    "X3": ("0.3843", "0.3843", "353.91", None),
    "X4": ("0.0020", "0.0020", "1.88", "0.1949"),
    "X5": ("4.941e-06", "4.941e-06", "0.0046", "0.9473"),
    # printed SS and MS 4.563e-05: inconsistent with its own F = 0.0042 (= 4.563e-06 / 0.0011)
    "X6": ("4.563e-06", "4.563e-06", "0.0042", "0.9494"),
    "X3:X4": ("0.0054", "0.0054", "4.94", "0.0462"),
    "X3:X5": ("2.403e-06", "2.403e-06", "0.0022", "0.9633"),
    "X3:X6": ("6.250e-06", "6.250e-06", "0.0058", "0.9408"),
    "X4:X5": ("9.610e-06", "9.610e-06", "0.0089", "0.9266"),
    "X4:X6": ("2.560e-06", "2.560e-06", "0.0024", "0.9621"),
    "X5:X6": ("7.840e-06", "7.840e-06", "0.0072", "0.9337"),
    "X3^2": ("0.0026", "0.0026", "2.42", "0.1458"),
    "X4^2": ("0.0081", "0.0081", "7.45", "0.0183"),
    "X5^2": ("0.0005", "0.0005", "0.5040", "0.4913"),
    "X6^2": ("0.0006", "0.0006", "0.5407", "0.4763"),
    "Residual": ("0.0130", "0.0011", None, None),
    "Lack of Fit": ("0.0128", "0.0013", "11.45", "0.0829"),
    "Pure Error": ("0.0002", "0.0001", None, None),
}


@pytest.mark.parametrize("source", list(TABLE8))
def test_table8_anova(table7, source):
    row = table7.anova.loc[source]
    ss, ms, f, p = TABLE8[source]
    assert printed(row.ss, ss) and printed(row.ms, ms)
    if f is not None:
        assert printed(row.F, f)
    if p is not None:
        assert printed(row.p, p)
    expected_df = {"Model": 14, "Residual": 12, "Lack of Fit": 10, "Pure Error": 2}
    assert row.df == expected_df.get(source, 1)


def test_table8_p_below_1e4(table7):
    a = table7.anova
    assert a.loc["Model", "p"] < 1e-4 and a.loc["X3", "p"] < 1e-4


def test_equation2_reduced_model(table7):
    red = rsm.reduce(table7, alpha=0.05)
    # X3, X3:X4, X4^2 significant; X4 kept for hierarchy (p = 0.19)
    assert red.term_names == ["X3", "X4", "X3:X4", "X4^2"]
    assert printed(red.r2, "0.9619") and printed(red.r2_adj, "0.9549")
    assert round(red.adeq_precision) == 38  # "the accuracy of the model in Design-expert was 38"
    c = red.coef_natural
    assert set(c) == {"Intercept", "X3", "X4", "X3:X4", "X4^2"}
    for term, text in [("Intercept", "0.02"), ("X3", "0.154"), ("X4", "0.042"),
                       ("X3:X4", "0.065"), ("X4^2", "-0.062")]:
        assert printed(c[term], text), term
    d = table7.to_dict()
    assert d["reduced"]["removed"] == ["X5", "X6", "X3:X5", "X3:X6", "X4:X5", "X4:X6",
                                       "X5:X6", "X3^2", "X5^2", "X6^2"]
    assert set(d["reduced"]["coef_coded"]) == set(c)


def test_solve_equation1_for_the_measured_angle(table4):
    red = rsm.reduce(table4)
    sol = rsm.solve(red, 41.41)
    assert not sol.unique and sol.set_dimension == 1
    assert "not unique" in sol.message
    # the paper's (0.644, 0.062) lies on the iso-response curve at the printed precision
    assert sol.contains((0.644, 0.062), (0.0005, 0.0005))
    assert not sol.contains((0.600, 0.062), (0.0005, 0.0005))
    # every point of the reported set meets the target, all inside the factorial cube
    assert np.allclose(red.predict_coded(sol.iso_coded), 41.41, atol=1e-6)
    assert np.all(np.abs(sol.iso_coded) <= 1 + 1e-9)
    assert sol.predicted["theta"] == pytest.approx(41.41, abs=1e-6)
    assert sol.to_dict()["target_set"]["n_points"] == len(sol.iso_natural)


def test_solve_equation2_with_stresses_fixed(table7):
    """The paper's bud-germination stiffnesses (1.07, 0.905) e8 N/m lie on the iso-force curve
    of equation (2) through their own predicted force; the stresses do not enter the model."""
    red = rsm.reduce(table7)
    x3, x4 = 1.07, 0.905
    force = 0.02 + 0.154 * x3 + 0.042 * x4 + 0.065 * x3 * x4 - 0.062 * x4**2  # printed eq. (2)
    assert force == pytest.approx(0.235, abs=5e-4)
    sol = rsm.solve(red, force, fixed={"X5": 1.87e5, "X6": 1.82e5})
    assert not sol.unique and sol.set_dimension == 1
    assert np.allclose(sol.iso_natural[:, 2], 1.87e5) and np.allclose(sol.iso_natural[:, 3],
                                                                       1.82e5)
    # printed coefficients are rounded: allow the X4 shift a 0.001 N force error makes here
    assert sol.contains((x3, x4, 1.87e5, 1.82e5), (0.005, 0.03, 1.0, 1.0))
    free = rsm.solve(red, force)
    assert free.set_dimension == 3  # X5 and X6 are not identified at all
