"""A minimal triangle mesh: vertices, triangles, areas, normals, volume, merging."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TriMesh:
    """Vertices ``(n, 3)`` (m) and triangles ``(m, 3)`` (vertex indices, counter-clockwise
    seen from the side the normal points to)."""

    points: np.ndarray
    triangles: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", np.asarray(self.points, dtype=float).reshape(-1, 3))
        object.__setattr__(
            self, "triangles", np.asarray(self.triangles, dtype=np.int64).reshape(-1, 3)
        )

    @property
    def corners(self) -> np.ndarray:
        """``(m, 3, 3)`` triangle corner coordinates."""
        return self.points[self.triangles]

    def cross(self) -> np.ndarray:
        c = self.corners
        return np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])

    def areas(self) -> np.ndarray:
        return 0.5 * np.linalg.norm(self.cross(), axis=1)

    def area(self) -> float:
        return float(self.areas().sum())

    def normals(self) -> np.ndarray:
        """Unit normals (right-hand rule on the corner order); zero for degenerate ones."""
        n = self.cross()
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    def signed_volume(self) -> float:
        """Divergence-theorem volume; positive for a closed mesh with outward normals."""
        c = self.corners
        return float(np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2])).sum() / 6.0)

    def flipped(self) -> TriMesh:
        return TriMesh(self.points, self.triangles[:, ::-1])

    def translated(self, offset: Sequence[float]) -> TriMesh:
        return TriMesh(self.points + np.asarray(offset, float), self.triangles)

    def welded(self, decimals: int = 9) -> TriMesh:
        """Merge coincident vertices (rounded to ``decimals``) so edges are shared."""
        key = np.round(self.points, decimals)
        unique, inverse = np.unique(key, axis=0, return_inverse=True)
        return TriMesh(unique, inverse.reshape(-1)[self.triangles])

    @staticmethod
    def merge(meshes: Sequence[TriMesh]) -> TriMesh:
        """One mesh from several, coincident vertices welded."""
        points, tris, offset = [], [], 0
        for m in meshes:
            points.append(m.points)
            tris.append(m.triangles + offset)
            offset += len(m.points)
        return TriMesh(np.vstack(points), np.vstack(tris)).welded()


def rectangle(origin: Sequence[float], u: Sequence[float], v: Sequence[float]) -> TriMesh:
    """Rectangle ``origin + s u + t v`` (s, t in [0, 1]); normal along ``u x v``."""
    o, u, v = (np.asarray(a, float) for a in (origin, u, v))
    pts = np.array([o, o + u, o + u + v, o + v])
    return TriMesh(pts, np.array([[0, 1, 2], [0, 2, 3]]))


def cuboid(lo: Sequence[float], hi: Sequence[float]) -> TriMesh:
    """Closed axis-aligned box with outward normals."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    dx, dy, dz = x1 - x0, y1 - y0, z1 - z0
    faces = [
        rectangle((x0, y0, z0), (0, dy, 0), (dx, 0, 0)),  # bottom, -z
        rectangle((x0, y0, z1), (dx, 0, 0), (0, dy, 0)),  # top, +z
        rectangle((x0, y0, z0), (dx, 0, 0), (0, 0, dz)),  # front, -y
        rectangle((x0, y1, z0), (0, 0, dz), (dx, 0, 0)),  # back, +y
        rectangle((x0, y0, z0), (0, 0, dz), (0, dy, 0)),  # left, -x
        rectangle((x1, y0, z0), (0, dy, 0), (0, 0, dz)),  # right, +x
    ]
    return TriMesh.merge(faces)
