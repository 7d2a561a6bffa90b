"""Tools of the shear test: the A/MORS-like blade and the thin holding cylinder."""

from __future__ import annotations

import math

import numpy as np

from ricecal.errors import RicecalError
from ricecal.geometry.mesh import TriMesh, cuboid


def shear_blade(
    thickness: float = 0.3e-3, width: float = 7.0e-3, height: float = 10.0e-3
) -> TriMesh:
    """Closed blade: x = thickness, y = width, z = height, cutting edge at ``z = 0``,
    centred in x and y."""
    if min(thickness, width, height) <= 0:
        raise RicecalError("shear blade: thickness, width and height must be positive")
    return cuboid((-thickness / 2, -width / 2, 0.0), (thickness / 2, width / 2, height))


def holding_cylinder(
    radius: float = 1.21e-3, length: float = 6.0e-3, segments: int = 48
) -> TriMesh:
    """Thin-walled tube (a surface, open ends) of ``radius`` around the x axis from 0 to
    ``length``; normals point outward (away from the axis)."""
    if radius <= 0 or length <= 0 or segments < 8:
        raise RicecalError("holding cylinder: need radius, length > 0 and segments >= 8")
    phi = np.linspace(0.0, 2 * math.pi, segments, endpoint=False)
    ring = np.column_stack([np.zeros(segments), radius * np.cos(phi), radius * np.sin(phi)])
    points = np.vstack([ring, ring + [length, 0.0, 0.0]])
    tris = []
    for i in range(segments):
        j = (i + 1) % segments
        a, b, c, d = i, j, segments + j, segments + i
        tris += [[a, b, c], [a, c, d]]
    mesh = TriMesh(points, np.array(tris))
    # orient outward: normal of the first triangle must point away from the axis
    c0 = mesh.corners[0].mean(axis=0)
    if np.dot(mesh.normals()[0], [0.0, c0[1], c0[2]]) < 0:
        mesh = mesh.flipped()
    return mesh
