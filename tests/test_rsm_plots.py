"""Plots are written as real PNG images of sensible size; the Pareto effects are t-values."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest

from ricecal import rsm
from ricecal.rsm import plots

EXP = Path(__file__).resolve().parents[1] / "experiments"


@pytest.fixture(scope="module")
def reduced():
    d = pd.read_csv(EXP / "paper_table7.csv")
    fit = rsm.fit(d, "shear_force", ["X3", "X4", "X5", "X6"],
                  ranges={"X3": (0.3, 1.9), "X4": (0.37, 1.77)})
    return rsm.reduce(fit)


def test_all_plots_are_pngs(reduced, tmp_path):
    paths = plots.all_plots(reduced, tmp_path)
    assert {p.name for p in paths} == {f"shear_force_{k}.png" for k in
                                       ("pareto", "pred_vs_actual", "residuals", "surface")}
    for p in paths:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        img = mpimg.imread(p)
        assert img.shape[0] > 300 and img.shape[1] > 300
        assert img[..., :3].std() > 0.05  # not blank
    sol = rsm.solve(reduced, 0.2)
    out = plots.solution_plot(reduced, sol, tmp_path / "sol.png")
    assert out.exists() and plots.contour(reduced, tmp_path / "c.png").exists()


def test_t_values_match_the_anova_f(reduced):
    # for a 1-df term t^2 = F
    t = plots.t_values(reduced)
    assert np.allclose(t**2, reduced.anova.loc[reduced.term_names, "F"])
    assert plots.studentized_residuals(reduced).shape == (27,)
