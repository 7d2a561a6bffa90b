"""Calibration chains: screen -> steepest ascent -> response surface -> solve -> verify."""

from ricecal.chain.calibrate import calibrate
from ricecal.chain.spec import ChainSpec, load_chain

__all__ = ["ChainSpec", "calibrate", "load_chain"]
