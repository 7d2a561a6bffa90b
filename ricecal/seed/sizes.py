"""Seed-to-seed size spread as a few discrete size classes (one LIGGGHTS template each).

A LIGGGHTS multisphere template has one fixed shape and size, so a batch whose seeds differ
in size needs one template per size. The linear size of a seed (all three dimensions scaled
together, the shape kept) is taken as normal with mean 1 and coefficient of variation
``cv``, and replaced by its three-point Gauss-Hermite quadrature: scales 1 - sqrt(3) cv, 1,
1 + sqrt(3) cv with number fractions 1/6, 2/3, 1/6. Three classes reproduce the normal's
moments up to the fifth exactly, so the mean seed volume (1 + 3 cv^2 times the nominal one)
and the spread of the seeds' masses are those of the continuous distribution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ricecal.errors import RicecalError

#: Largest coefficient of variation accepted: keeps the smallest class above 0.7 of nominal.
MAX_SIZE_CV = 0.15


@dataclass(frozen=True)
class SizeClass:
    """One size class: linear scale of the nominal seed and its number fraction."""

    scale: float
    fraction: float


def size_classes(cv: float) -> tuple[SizeClass, ...]:
    """The size classes of a batch whose seed size has coefficient of variation ``cv``
    (one class of scale 1 for ``cv`` = 0)."""
    if not 0.0 <= cv <= MAX_SIZE_CV:
        raise RicecalError(f"seed_size_cv: must lie in [0, {MAX_SIZE_CV}], got {cv}")
    if cv == 0.0:
        return (SizeClass(1.0, 1.0),)
    step = math.sqrt(3.0) * cv
    return (SizeClass(1.0 - step, 1 / 6), SizeClass(1.0, 2 / 3), SizeClass(1.0 + step, 1 / 6))


def scale_moment(classes: tuple[SizeClass, ...], power: int) -> float:
    """Mean of scale**power over the batch (3: mean volume and mass relative to nominal)."""
    return sum(c.fraction * c.scale**power for c in classes)
