"""The rendered side view of particles, and measuring a simulated pile both ways."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_angle_particles import rsa_pile

from ricecal.angle import from_particles, measure_image, render_side_view
from ricecal.angle.render import BACKGROUND, PILE


def test_one_sphere_is_a_disc_of_its_radius_at_its_place():
    view = render_side_view(np.array([[3.0, 7.0, -2.0]]), np.array([1.5]), px_per_diameter=60)
    assert view.scale == pytest.approx(3.0 / 60)
    dark = view.image == PILE
    assert set(np.unique(view.image)) == {PILE, BACKGROUND}
    radius_px = 1.5 / view.scale
    assert dark.sum() == pytest.approx(math.pi * radius_px**2, rel=0.02)
    rows, cols = np.nonzero(dark)
    s = view.s0 + (cols.mean() + 0.5) * view.scale
    u = view.u0 + (view.image.shape[0] - rows.mean() - 0.5) * view.scale
    assert s == pytest.approx(3.0, abs=0.5 * view.scale)
    assert u == pytest.approx(-2.0, abs=0.5 * view.scale)


def test_depth_axis_is_projected_away_and_size_is_capped():
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 50.0, 0.0], [100.0, 0.0, 0.0]])
    view = render_side_view(pts, np.ones(3), px_per_diameter=8, max_size=400)
    assert max(view.image.shape) <= 400
    deep = render_side_view(pts[:2], np.ones(2), px_per_diameter=8)
    front = render_side_view(pts[:1], np.ones(1), px_per_diameter=8)
    np.testing.assert_array_equal(deep.image, front.image)


@pytest.mark.parametrize("theta", [25.0, 41.41, 50.0])
def test_rendered_view_and_particles_agree_with_known_slope(theta):
    pts, rad = rsa_pile(theta, seed=2)
    view = render_side_view(pts, rad)
    seen = measure_image(view.image)
    direct = from_particles(pts, rad)
    assert seen.direction == direct.direction == "right"
    assert abs(seen.angle_deg - theta) < 1.0
    assert abs(direct.angle_deg - theta) < 1.0
    assert abs(seen.angle_deg - direct.angle_deg) < 0.75
    # the fitted lines are the same line: compare heights at the middle of the fit, in length
    s_mid = view.s0 + (sum(seen.fit_range) / 2 + 0.5) * view.scale
    h_img = view.u0 + (seen.intercept + seen.slope * (s_mid - view.s0) / view.scale + 0.5) * (
        view.scale
    )
    h_dir = direct.intercept + direct.slope * s_mid
    assert abs(h_img - h_dir) < 0.5 * float(np.median(rad))
