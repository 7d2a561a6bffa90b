"""ricecal: reproducible DEM calibration of germinated rice seeds with LIGGGHTS."""

__version__ = "0.1.0"
