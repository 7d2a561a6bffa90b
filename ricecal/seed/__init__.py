"""Multi-sphere models of rice bud seeds (Jing Gangruanzhan) per germination state."""

from ricecal.seed.mix import DEFAULT_MIX, BatchMix
from ricecal.seed.model import (
    DEFAULT_DIMENSIONS,
    STATES,
    SeedDimensions,
    SeedModel,
    build_seed,
    contact_multiplicity,
    surface_ripple,
)
from ricecal.seed.volume import bounding_extent, union_volume_mc

__all__ = [
    "BatchMix",
    "DEFAULT_DIMENSIONS",
    "DEFAULT_MIX",
    "STATES",
    "SeedDimensions",
    "SeedModel",
    "bounding_extent",
    "build_seed",
    "contact_multiplicity",
    "surface_ripple",
    "union_volume_mc",
]
