"""Read the driver's output files (broken bonds, periodic bond state, final bond forces)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from ricecal.errors import RicecalError

BREAK_COLUMNS = ["step", "time", "id1", "id2", "type", "sigma", "tau", "strength_factor", "mode"]
STATE_COLUMNS = ["step", "time", "nbonds", "nbroken", "energy", "fn_sum", "ft_sum", "mn_sum",
                 "mt_sum", "sigma_max", "tau_max"]
FORCE_COLUMNS = ["id1", "id2", "type", "active", "radius", "fn", "ftx", "fty", "ftz", "mn", "mtx",
                 "mty", "mtz", "sigma", "tau"]


def _read(path: Path, columns: list[str]) -> pd.DataFrame:
    path = Path(path)
    if not path.is_file():
        raise RicecalError(f"{path}: bond output file missing")
    try:
        frame = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RicecalError(f"{path}: unreadable bond output ({exc.__class__.__name__})") from exc
    if list(frame.columns) != columns:
        raise RicecalError(f"{path}: expected columns {','.join(columns)}")
    return frame


def read_breaks(path: Path) -> pd.DataFrame:
    """Broken bonds: one row per break (step, time, id1, id2, type, sigma, tau, strength
    factor, mode)."""
    return _read(path, BREAK_COLUMNS)


def read_bond_state(path: Path) -> pd.DataFrame:
    """Periodic totals: bond count, breaks, elastic energy, force/moment sums, max stresses."""
    return _read(path, STATE_COLUMNS)


def read_bond_forces(path: Path) -> pd.DataFrame:
    """Per-bond forces and moments at the end of the last run."""
    return _read(path, FORCE_COLUMNS)
