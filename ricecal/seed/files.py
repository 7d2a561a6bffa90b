"""Writers for the files LIGGGHTS reads (sphere tables) and per-seed metrics."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ricecal.seed.model import SeedModel, surface_ripple
from ricecal.seed.volume import bounding_extent, union_volume_mc


@dataclass(frozen=True)
class SeedMetrics:
    """Size, volume and mass of a sphere model (SI units)."""

    length: float
    width: float
    thickness: float
    matrix_length: float
    volume: float
    mass: float
    n_spheres: int
    n_bud: int
    bud_length: float
    min_radius: float
    ripple: float
    reach: float  # farthest sphere surface from the centroid: radius swept when rotated


def metrics(seed: SeedModel, density: float = 1060.0, samples: int = 400_000) -> SeedMetrics:
    """Extents (x, y, z), union volume (Monte-Carlo) and mass of ``seed``."""
    lo, hi = bounding_extent(seed.centers, seed.radii)
    mlo, mhi = bounding_extent(seed.centers[~seed.is_bud], seed.radii[~seed.is_bud])
    volume, centroid = union_volume_mc(seed.centers, seed.radii, samples=samples)
    reach = np.linalg.norm(seed.centers - centroid, axis=1) + seed.radii
    ext = hi - lo
    return SeedMetrics(
        length=float(ext[0]),
        width=float(ext[1]),
        thickness=float(ext[2]),
        matrix_length=float(mhi[0] - mlo[0]),
        volume=volume,
        mass=volume * density,
        n_spheres=seed.n_spheres,
        n_bud=int(seed.is_bud.sum()),
        bud_length=seed.bud_length,
        min_radius=seed.min_radius,
        ripple=surface_ripple(seed),
        reach=float(reach.max()),
    )


def sphere_table(seed: SeedModel) -> str:
    """The ``spheres file`` text of ``fix particletemplate/multisphere`` (x y z r, metres)."""
    lines = [f"# ricecal seed {seed.state}: {seed.n_spheres} spheres, x y z r in m"]
    for (x, y, z), r in zip(seed.centers, seed.radii, strict=True):
        lines.append(f"{x:.9e} {y:.9e} {z:.9e} {r:.9e}")
    return "\n".join(lines) + "\n"


def write_sphere_table(seed: SeedModel, path: Path) -> Path:
    """Write :func:`sphere_table` to ``path`` and return it."""
    path = Path(path)
    path.write_text(sphere_table(seed))
    return path


def write_parts(seed: SeedModel, path: Path) -> Path:
    """JSON with the 0-based bud and matrix sphere indices (same order as the table)."""
    path = Path(path)
    data = {
        "state": seed.state,
        "n_spheres": seed.n_spheres,
        "bud": [int(i) for i in seed.bud_indices],
        "matrix": [int(i) for i in seed.matrix_indices],
        "centers_m": np.round(seed.centers, 12).tolist(),
        "radii_m": np.round(seed.radii, 12).tolist(),
    }
    path.write_text(json.dumps(data, indent=1) + "\n")
    return path
