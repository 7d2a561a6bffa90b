"""Parallel-bond extension: locate/run the ``ricecal-bond`` driver, write bond files, read logs."""

from __future__ import annotations

from ricecal.bond.driver import driver_path, run_deck
from ricecal.bond.files import BondType, FormRule, write_bond_file
from ricecal.bond.logs import read_bond_forces, read_bond_state, read_breaks

__all__ = [
    "BondType",
    "FormRule",
    "driver_path",
    "read_bond_forces",
    "read_bond_state",
    "read_breaks",
    "run_deck",
    "write_bond_file",
]
