"""Angle of repose of a pile, measured like the paper: from the free-surface boundary of a
front-view image (photo or rendered side view), or directly from particle positions.

Both paths reduce the pile to a surface profile (height against horizontal position) and share
one straight-part selection and line fit (:func:`ricecal.angle.fit.fit_profile`).
"""

from ricecal.angle.annotate import annotate
from ricecal.angle.fit import fit_profile
from ricecal.angle.image import measure_image
from ricecal.angle.particles import from_particles, surface_profile
from ricecal.angle.render import RenderedView, render_side_view
from ricecal.angle.result import AngleResult

__all__ = [
    "AngleResult",
    "RenderedView",
    "annotate",
    "fit_profile",
    "from_particles",
    "measure_image",
    "render_side_view",
    "surface_profile",
]
