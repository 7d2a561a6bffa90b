"""Readers for what LIGGGHTS writes: custom dumps, thermo logs, fix print / ave/time tables."""

from ricecal.parse.dump import DumpFrame, iter_frames, read_frames, read_last_frame
from ricecal.parse.log import (
    ThermoRun,
    read_attempts,
    read_inserted,
    read_thermo,
    read_unstable,
)
from ricecal.parse.table import read_mesh_force, read_table

__all__ = [
    "DumpFrame",
    "ThermoRun",
    "iter_frames",
    "read_frames",
    "read_attempts",
    "read_inserted",
    "read_last_frame",
    "read_mesh_force",
    "read_table",
    "read_thermo",
    "read_unstable",
]
