"""The shared straight-part selection and line fit, on analytic surface profiles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ricecal.angle import fit_profile
from ricecal.errors import RicecalError


def wall_pile(theta_deg: float, n: int = 2001) -> tuple[np.ndarray, np.ndarray]:
    """Plateau at height 10 for s < 2, a straight slope at theta, then the floor at 0."""
    s = np.linspace(0.0, 30.0, n)
    h = np.clip(10.0 - math.tan(math.radians(theta_deg)) * (s - 2.0), 0.0, 10.0)
    return s, h


@pytest.mark.parametrize("theta", [20.0, 33.0, 41.41, 55.0])
def test_exact_slope_and_fit_range(theta):
    s, h = wall_pile(theta)
    result = fit_profile(s, h)
    assert result.angle_deg == pytest.approx(theta, abs=1e-9)
    assert result.direction == "right"
    assert result.residual == pytest.approx(0.0, abs=1e-9)
    lo, hi = result.height_range
    assert lo >= 2.0 - 1e-9 and hi <= 8.0 + 1e-9  # the 0.2-0.8 band of a 10-high pile
    tan = math.tan(math.radians(theta))
    assert result.fit_range[0] == pytest.approx(2.0 + 2.0 / tan, abs=0.03)
    assert result.fit_range[1] == pytest.approx(2.0 + 8.0 / tan, abs=0.03)
    assert result.extra["bend_deg"] == pytest.approx(0.0, abs=1e-6)


def test_mirror_image_falls_left():
    s, h = wall_pile(30.0)
    result = fit_profile(-s, h)
    assert result.direction == "left" and result.slope > 0
    assert result.angle_deg == pytest.approx(30.0, abs=1e-9)


def test_outliers_are_trimmed():
    s, h = wall_pile(41.41)
    h = h.copy()
    rng = np.random.default_rng(1)
    on_slope = np.flatnonzero((h > 3) & (h < 7))
    spikes = rng.choice(on_slope, 40, replace=False)
    h[spikes] += rng.uniform(0.5, 2.0, 40)  # loose grains sitting on the slope
    result = fit_profile(s, h)
    assert result.angle_deg == pytest.approx(41.41, abs=0.05)
    assert result.n_points < len(np.flatnonzero((h >= 2) & (h <= 8)))


def test_bend_of_a_parabolic_slope():
    """h = 10 - s^2/9 (s >= 0): a LS line through a quadratic over a uniform grid has the
    derivative at the middle of the interval, so each half's angle is known."""
    s = np.linspace(0.0, 9.0, 9001)
    h = 10.0 - s**2 / 9.0
    result = fit_profile(s, h)
    pts = result.points
    upper = pts[:, 1] >= np.median(pts[:, 1])

    def angle_at(ss: np.ndarray) -> float:
        return math.degrees(math.atan(2 * (ss.min() + ss.max()) / 2 / 9.0))

    expected = angle_at(pts[upper, 0]) - angle_at(pts[~upper, 0])
    assert expected < -5  # convex: flatter at the top
    assert result.extra["bend_deg"] == pytest.approx(expected, abs=0.05)


def test_no_slope_raises():
    s = np.linspace(0.0, 10.0, 500)
    with pytest.raises(RicecalError, match="flat"):
        fit_profile(s, np.zeros_like(s), source="flat.png")
    block = np.where(s < 5.0, 10.0, 0.0)  # a vertical cliff: no points inside the band
    with pytest.raises(RicecalError, match="height band"):
        fit_profile(s, block, source="block.png")
    spike = np.where(np.abs(s - 5.0) < 0.02, 10.0, 0.0) + np.where(s > 7, 2.5, 0.0)
    with pytest.raises(RicecalError, match="band|no straight slope"):
        fit_profile(s, spike, source="spike.png")
    with pytest.raises(RicecalError, match="band"):
        fit_profile(*wall_pile(30.0), band=(0.8, 0.2))
