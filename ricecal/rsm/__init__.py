"""Response surfaces: fits with type III ANOVA, hierarchical reduction, solving, plots.

See docs/statistics.md for the API and the statistics used.
"""

from ricecal.rsm.data import snap_axial
from ricecal.rsm.desirability import GOALS, Goal, desirability, overall
from ricecal.rsm.model import FitResult, fit
from ricecal.rsm.reduce import METHODS, reduce
from ricecal.rsm.solve import PICKS, Solution, solve
from ricecal.rsm.terms import INTERCEPT, MODELS

__all__ = [
    "GOALS",
    "INTERCEPT",
    "METHODS",
    "MODELS",
    "PICKS",
    "FitResult",
    "Goal",
    "Solution",
    "desirability",
    "fit",
    "overall",
    "reduce",
    "snap_axial",
    "solve",
]
