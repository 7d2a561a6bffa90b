"""Mesh checks: degenerate triangles, edge manifoldness, orientation, outward normals."""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

import numpy as np

from ricecal.geometry.mesh import TriMesh


def _directed_edges(mesh: TriMesh) -> list[tuple[int, int]]:
    t = mesh.triangles
    return [(int(a), int(b)) for tri in t for a, b in ((tri[0], tri[1]), (tri[1], tri[2]),
                                                         (tri[2], tri[0]))]


def check_mesh(
    mesh: TriMesh,
    closed: bool,
    inside_point: Sequence[float] | None = None,
    min_area: float = 1e-14,
) -> list[str]:
    """Problems found in ``mesh`` (empty list = valid).

    * no triangle with area below ``min_area`` (m^2) or repeated corners;
    * consistent orientation: no directed edge used twice;
    * ``closed``: every edge shared by exactly two triangles and positive volume
      (outward normals);
    * open meshes with ``inside_point``: every normal points away from that point.
    """
    problems: list[str] = []
    mesh = mesh.welded()
    if len(mesh.triangles) == 0:
        return ["mesh has no triangles"]
    areas = mesh.areas()
    bad = np.flatnonzero(areas < min_area)
    if bad.size:
        problems.append(f"{bad.size} degenerate triangle(s), first #{bad[0]}")
    directed = Counter(_directed_edges(mesh))
    twice = [e for e, n in directed.items() if n > 1]
    if twice:
        problems.append(f"inconsistent orientation: {len(twice)} edge(s) used twice one way")
    undirected = Counter(tuple(sorted(e)) for e in _directed_edges(mesh))
    if closed:
        open_edges = [e for e, n in undirected.items() if n != 2]
        if open_edges:
            problems.append(f"not closed: {len(open_edges)} edge(s) not shared by 2 triangles")
        if mesh.signed_volume() <= 0:
            problems.append("normals point inward (signed volume <= 0)")
    elif inside_point is not None:
        centroid = mesh.corners.mean(axis=1)
        outward = np.einsum("ij,ij->i", mesh.normals(), centroid - np.asarray(inside_point))
        wrong = np.flatnonzero(outward <= 0)
        if wrong.size:
            problems.append(f"{wrong.size} normal(s) point toward the inside point")
    return problems
