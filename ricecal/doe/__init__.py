"""Designs of experiments: Plackett-Burman, steepest ascent, CCD, Box-Behnken; coded units.

See docs/statistics.md for the conventions (coded columns named as the factors, natural ones
``<name>_nat``, ``run_order``/``std_order``/``point_type``).
"""

from ricecal.doe.coding import (
    NATURAL_SUFFIX,
    Factor,
    coded_to_natural,
    make_factors,
    natural_to_coded,
    parse_ranges,
)
from ricecal.doe.designs import (
    box_behnken,
    ccd_alpha,
    central_composite,
    coded_columns,
    plackett_burman,
)
from ricecal.doe.screening import pb_screen
from ricecal.doe.steepest import ascent_stop, steepest_ascent

__all__ = [
    "NATURAL_SUFFIX",
    "Factor",
    "ascent_stop",
    "box_behnken",
    "ccd_alpha",
    "central_composite",
    "coded_columns",
    "coded_to_natural",
    "make_factors",
    "natural_to_coded",
    "parse_ranges",
    "pb_screen",
    "plackett_burman",
    "steepest_ascent",
]
