"""Names of the coordinate axes used by the particle-side measurements."""

from __future__ import annotations

from ricecal.errors import RicecalError

AXES = {"x": 0, "y": 1, "z": 2}


def axis_indices(axis: str, up: str) -> tuple[int, int, int]:
    """Column indices of the slope axis, the up axis and the remaining (depth) axis."""
    if axis not in AXES:
        raise RicecalError(f"axis: must be one of x, y, z, got {axis!r}")
    if up not in AXES:
        raise RicecalError(f"up: must be one of x, y, z, got {up!r}")
    if axis == up:
        raise RicecalError(f"axis and up: must differ, both are {axis!r}")
    a, u = AXES[axis], AXES[up]
    return a, u, 3 - a - u
