"""The ``design``, ``fit`` and ``solve`` commands, run through the real CLI entry point."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from ricecal.cli import main

EXP = Path(__file__).resolve().parents[1] / "experiments"
T4 = ["--response", "theta", "--factors", "X1,X2", "--ranges", "X1=0.46:0.66,X2=0.049:0.091",
      "--axial", "1.41421356"]
T7 = ["--response", "shear_force", "--factors", "X3,X4,X5,X6", "--ranges",
      "X3=0.30:1.90,X4=0.37:1.77,X5=0.05e6:2.05e6,X6=0.05e6:2.05e6"]


def cli(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_design_ccd_csv_coded_then_natural(capsys):
    code, out, _ = cli(capsys, "design", "ccd", "--factors", "2", "--names", "X1,X2",
                       "--ranges", "X1=0.46:0.66,X2=0.049:0.091", "--center", "3", "--csv")
    assert code == 0
    d = pd.read_csv(io.StringIO(out))
    assert list(d.columns) == ["run_order", "std_order", "point_type", "X1", "X2", "X1_nat",
                               "X2_nat"]
    assert len(d) == 11 and sorted(d.std_order) == list(range(1, 12))
    assert sorted(set(d.X1_nat.round(2))) == [0.42, 0.46, 0.56, 0.66, 0.70]  # Table 3


def test_design_variants(capsys):
    code, out, _ = cli(capsys, "design", "ccd", "--factors", "3", "--alpha", "face", "--csv")
    d = pd.read_csv(io.StringIO(out))
    assert code == 0 and len(d) == 17 and "A_nat" not in d
    assert d[["A", "B", "C"]].abs().max().max() == 1
    code, out, _ = cli(capsys, "design", "bbd", "--factors", "4", "--center", "3", "--csv")
    assert len(pd.read_csv(io.StringIO(out))) == 27
    code, out, _ = cli(capsys, "design", "pb", "--factors", "7", "--csv")
    d = pd.read_csv(io.StringIO(out))
    assert len(d) == 12 and d.filter(like="dummy").shape[1] == 4
    code, out, _ = cli(capsys, "design", "ccd", "--factors", "2", "--alpha", "orthogonal",
                       "--center", "1")
    assert code == 0 and "alpha = 1" in out


def test_design_steepest(capsys):
    code, out, _ = cli(capsys, "design", "steepest", "--ranges", "time=30:40,temp=150:160",
                       "--coefs", "time=0.775,temp=0.325", "--base-step", "5", "--steps", "2",
                       "--csv")
    d = pd.read_csv(io.StringIO(out))
    assert code == 0 and list(d.time_nat) == [35, 40, 45]
    assert d.temp_nat.iloc[1] == pytest.approx(155 + 5 * 0.325 / 0.775, abs=1e-9)


def test_fit_json_table4(capsys):
    code, out, _ = cli(capsys, "fit", str(EXP / "paper_table4.csv"), *T4, "--reduce", "--json")
    assert code == 0
    d = json.loads(out)
    for key in ["terms", "model_ss", "model_df", "model_F", "model_p", "residual_ss",
                "residual_df", "lack_of_fit", "pure_error", "r2", "r2_adj", "r2_pred",
                "adeq_precision", "reduced"]:
        assert key in d
    t = {row["term"]: row for row in d["terms"]}
    assert set(t) == {"X1", "X2", "X1:X2", "X1^2", "X2^2"}
    assert round(t["X1"]["F"], 2) == 61.02 and round(t["X2"]["ss"], 2) == 94.59
    assert round(d["model_F"], 2) == 42.82 and round(d["r2"], 4) == 0.9772
    assert round(d["lack_of_fit"]["F"], 2) == 15.68 and d["pure_error"]["df"] == 2
    red = d["reduced"]
    assert [r["term"] for r in red["terms"]] == ["X1", "X2", "X1:X2"]
    assert round(red["coef_natural"]["X2"], 2) == -564.92
    assert round(red["coef_natural"]["Intercept"], 2) == 66.93
    assert red["coef_coded"]["X1:X2"] == pytest.approx(2.7325)


def test_fit_text_table7(capsys):
    code, out, _ = cli(capsys, "fit", str(EXP / "paper_table7.csv"), *T7, "--reduce")
    assert code == 0
    assert "Lack of Fit" in out and "Pure Error" in out and "353.91" in out
    assert "R-squared       0.9619" in out and "Adj R-squared   0.9549" in out


def test_fit_natural_units_and_backward(capsys, tmp_path):
    d = pd.read_csv(EXP / "paper_table7.csv")
    nat = d.assign(X3=0.8e8 * d.X3 + 1.1e8, X4=0.7e8 * d.X4 + 1.07e8)
    path = tmp_path / "nat.csv"
    nat.to_csv(path, index=False)
    code, out, _ = cli(capsys, "fit", str(path), "--response", "shear_force", "--factors",
                       "X3,X4", "--ranges", "X3=0.3e8:1.9e8,X4=0.37e8:1.77e8", "--units",
                       "natural", "--reduce", "--method", "backward", "--json")
    red = json.loads(out)["reduced"]
    assert code == 0 and [r["term"] for r in red["terms"]] == ["X3", "X4", "X3:X4", "X4^2"]
    # equation (2) with X3, X4 in N/m: 0.065 per (1e8 N/m)^2 -> 0.065e-16
    assert red["coef_natural"]["X3:X4"] == pytest.approx(0.0654018e-16, rel=1e-5)


def test_solve_json_equation1(capsys):
    code, out, _ = cli(capsys, "solve", str(EXP / "paper_table4.csv"), *T4, "--target",
                       "41.41", "--json", "--points")
    assert code == 0
    d = json.loads(out)
    assert d["unique"] is False and d["set_dimension"] == 1 and "not unique" in d["message"]
    pts = np.array(d["target_set"]["points_natural"])
    near = pts[np.abs(pts[:, 0] - 0.644) < 0.001]
    assert len(near) and np.abs(near[:, 1] - 0.062).min() < 0.0005
    assert d["models"]["theta"]["terms"] == ["X1", "X2", "X1:X2"]


def test_solve_text_and_goals(capsys):
    code, out, _ = cli(capsys, "solve", str(EXP / "paper_table4.csv"), *T4, "--goal",
                       "theta=target:37:52:41.41", "--pick", "reference", "--reference",
                       "X1=0.644,X2=0.062")
    assert code == 0 and "not unique" in out and "nearest the reference" in out
    assert "X1 = 0.64" in out


@pytest.mark.parametrize("args", [
    ["fit", "missing.csv", "--response", "y", "--factors", "A"],
    ["fit", str(EXP / "paper_table4.csv"), "--response", "nope", "--factors", "X1,X2"],
    ["fit", str(EXP / "paper_table4.csv"), "--response", "theta", "--factors", "X1,X2",
     "--ranges", "X1=1"],
    ["design", "bbd", "--factors", "2"],
    ["design", "ccd", "--names", "a,b", "--factors", "3"],
    ["design", "ccd", "--factors", "2", "--alpha", "wide"],
    ["design", "steepest", "--factors", "2"],
    ["solve", str(EXP / "paper_table4.csv"), "--response", "theta", "--factors", "X1,X2"],
    ["solve", str(EXP / "paper_table4.csv"), "--response", "theta", "--factors", "X1,X2",
     "--goal", "theta=best"],
])
def test_bad_input_is_one_line_and_exit_2(capsys, args):
    code, out, err = cli(capsys, *args)
    assert code == 2 and err.startswith("ricecal: error: ") and err.count("\n") == 1


def test_solve_with_fixed_factors(capsys):
    code, out, _ = cli(capsys, "solve", str(EXP / "paper_table7.csv"), *T7, "--target", "0.235",
                       "--fix", "X5=1.87e5,X6=1.82e5", "--json")
    d = json.loads(out)
    assert code == 0 and d["set_dimension"] == 1 and d["unique"] is False
    assert d["point"]["natural"]["X5"] == pytest.approx(1.87e5)
    lo, hi = d["target_set"]["extent_natural"]["X3"]
    assert lo == pytest.approx(1.07, abs=0.005) and hi < 1.3  # X3 is nearly pinned, X4 is not
