"""Volume, centre and extent of a union of spheres (Monte-Carlo, as LIGGGHTS does)."""

from __future__ import annotations

import numpy as np


def bounding_extent(centers: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned box ``(lo, hi)`` enclosing all spheres."""
    r = np.asarray(radii)[:, None]
    return (centers - r).min(axis=0), (centers + r).max(axis=0)


def union_volume_mc(
    centers: np.ndarray, radii: np.ndarray, samples: int = 400_000, seed: int = 1
) -> tuple[float, np.ndarray]:
    """Volume (m^3) and centroid of the union of spheres by uniform sampling of its box."""
    lo, hi = bounding_extent(centers, radii)
    rng = np.random.default_rng(seed)
    inside_total = 0
    centroid_sum = np.zeros(3)
    chunk = 100_000
    done = 0
    while done < samples:
        m = min(chunk, samples - done)
        p = lo + (hi - lo) * rng.random((m, 3))
        d2 = ((p[:, None, :] - centers[None, :, :]) ** 2).sum(axis=2)
        inside = (d2 <= np.asarray(radii)[None, :] ** 2).any(axis=1)
        inside_total += int(inside.sum())
        centroid_sum += p[inside].sum(axis=0)
        done += m
    box = float(np.prod(hi - lo))
    volume = box * inside_total / samples
    centroid = centroid_sum / max(inside_total, 1)
    return volume, centroid
