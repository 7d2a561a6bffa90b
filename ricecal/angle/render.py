"""A side view of particles (orthographic, along the depth axis) as an image to measure.

Spheres become filled dark discs on a light background, the same picture a front-view photo
through a transparent wall gives, so :func:`ricecal.angle.measure_image` measures a simulated
pile exactly like a photo. Pixels are square: one scale for both image axes.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ricecal.angle.axes import axis_indices
from ricecal.errors import RicecalError

PILE, BACKGROUND = 60, 230


@dataclass(frozen=True)
class RenderedView:
    """A rendered side view; ``scale`` is length units per pixel.

    Pixel column ``c`` is at ``s = s0 + (c + 0.5) * scale`` and row ``r`` at
    ``u = u0 + (height - r - 0.5) * scale`` (``u0`` at the bottom edge of the image).
    """

    image: np.ndarray
    scale: float
    s0: float
    u0: float

    def save(self, path: str | Path) -> Path:
        """Write the image as PNG."""
        path = Path(path)
        if not cv2.imwrite(str(path), self.image):
            raise RicecalError(f"{path}: cannot write the rendered view")
        return path


def render_side_view(
    positions: np.ndarray,
    radii: np.ndarray,
    *,
    axis: str = "x",
    up: str = "z",
    px_per_diameter: float = 8.0,
    max_size: int = 3000,
    margin: int = 20,
) -> RenderedView:
    """Draw every sphere as a disc of its radius in the ``axis``-``up`` plane (a pixel is
    pile when its centre lies inside a disc).

    The scale gives a median sphere ``px_per_diameter`` pixels across, unless the image would
    exceed ``max_size`` pixels on a side, in which case it is coarsened to fit.
    """
    pos = np.asarray(positions, dtype=float)
    rad = np.asarray(radii, dtype=float).ravel()
    if pos.ndim != 2 or pos.shape[1] != 3 or len(rad) != len(pos) or len(pos) == 0:
        raise RicecalError("particles: need (N, 3) positions and N radii, N > 0")
    a, u, _ = axis_indices(axis, up)
    s, v = pos[:, a], pos[:, u]
    s_lo, s_hi = float((s - rad).min()), float((s + rad).max())
    v_lo, v_hi = float((v - rad).min()), float((v + rad).max())
    scale = 2.0 * float(np.median(rad)) / px_per_diameter
    scale = max(scale, max(s_hi - s_lo, v_hi - v_lo) / (max_size - 2 * margin))
    width = int(np.ceil((s_hi - s_lo) / scale)) + 2 * margin
    height = int(np.ceil((v_hi - v_lo) / scale)) + 2 * margin
    s0 = s_lo - margin * scale
    u0 = v_lo - margin * scale
    image = np.full((height, width), BACKGROUND, np.uint8)
    # continuous pixel coordinates of the centres (pixel (r, c) has its centre at (r, c))
    cols = (s - s0) / scale - 0.5
    rows = height - 0.5 - (v - u0) / scale
    rpx = rad / scale
    c0, r0 = np.round(cols).astype(int), np.round(rows).astype(int)
    reach = int(np.ceil(float(rpx.max()))) + 1
    for dr in range(-reach, reach + 1):
        for dc in range(-reach, reach + 1):
            rr, cc = r0 + dr, c0 + dc
            hit = (rr - rows) ** 2 + (cc - cols) ** 2 <= rpx**2  # pixel centre inside the disc
            image[rr[hit], cc[hit]] = PILE
    return RenderedView(image=image, scale=scale, s0=s0, u0=u0)
