"""STL writing and loading (meshio) with one-line errors for bad files."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from ricecal.errors import RicecalError
from ricecal.geometry.mesh import TriMesh


def write_stl(mesh: TriMesh, path: str | Path, binary: bool = False) -> Path:
    """Write ``mesh`` as STL (ASCII by default, which LIGGGHTS reads)."""
    import meshio

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = meshio.Mesh(mesh.points, [("triangle", mesh.triangles)])
    meshio.write(path, out, file_format="stl", binary=binary)
    return path


def load_stl(path: str | Path) -> TriMesh:
    """Read an STL file; any problem becomes a one-line :class:`RicecalError`."""
    import meshio

    path = Path(path)
    if not path.is_file():
        raise RicecalError(f"{path}: STL file not found")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            data = meshio.read(path, file_format="stl")
    except Exception as error:  # meshio raises many types for corrupt input
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise RicecalError(f"{path}: not a readable STL file ({first})") from None
    tris = [c.data for c in data.cells if c.type == "triangle"]
    if not tris or sum(len(t) for t in tris) == 0:
        raise RicecalError(f"{path}: STL file has no triangles")
    points = np.asarray(data.points, float)
    if not np.isfinite(points).all():
        raise RicecalError(f"{path}: STL file has non-finite coordinates")
    return TriMesh(points, np.vstack(tris)).welded()
