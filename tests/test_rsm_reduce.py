"""Model reduction on data from known models."""

from __future__ import annotations

import numpy as np
import pytest

from ricecal import doe, rsm
from ricecal.errors import RicecalError


def known(seed: int = 2, noise: float = 0.05):
    """CCD in 3 factors; true model 10 + 3A + 2B + 1.5 A:B + 2 A^2 plus small noise."""
    d = doe.central_composite(3, center=4, seed=seed)
    rng = np.random.default_rng(seed)
    a, b = d.A, d.B
    d["y"] = 10 + 3 * a + 2 * b + 1.5 * a * b + 2 * a**2 + rng.normal(0, noise, len(d))
    return d


def test_hierarchical_keeps_the_true_terms():
    fit = rsm.fit(known(), "y", ["A", "B", "C"])
    red = rsm.reduce(fit)
    assert red.term_names == ["A", "B", "A:B", "A^2"]
    assert fit.reduced is red and "C" in red.removed and "B^2" in red.removed
    assert red.coef_coded["A:B"] == pytest.approx(1.5, abs=0.05)


def test_hierarchy_keeps_parents_of_significant_terms():
    # A:B and A^2 matter, B alone does not: B must stay for hierarchy in both methods
    d = doe.central_composite(2, center=5, seed=0)
    rng = np.random.default_rng(1)
    d["y"] = 5 + 2 * d.A + 3 * d.A * d.B + 1.5 * d.A**2 + rng.normal(0, 0.05, len(d))
    fit = rsm.fit(d, "y", ["A", "B"])
    assert fit.anova.loc["B", "p"] > 0.05
    for method in ("hierarchical", "backward"):
        red = rsm.reduce(fit, method=method)
        assert red.term_names == ["A", "B", "A:B", "A^2"], method


def test_backward_removes_one_at_a_time():
    fit = rsm.fit(known(seed=5), "y", ["A", "B", "C"])
    red = rsm.reduce(fit, method="backward")
    assert red.term_names == ["A", "B", "A:B", "A^2"]
    assert all(p <= 0.05 for p in red.anova.loc[["A:B", "A^2"], "p"])


def test_bad_method_and_alpha():
    fit = rsm.fit(known(), "y", ["A", "B", "C"])
    with pytest.raises(RicecalError, match="method"):
        rsm.reduce(fit, method="forward")
    with pytest.raises(RicecalError, match="alpha"):
        rsm.reduce(fit, alpha=1.5)
