"""Small helpers for response data tables."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ricecal.errors import RicecalError


def snap_axial(data: pd.DataFrame, factors: Sequence[str], alpha: float,
               tol: float = 5e-4) -> pd.DataFrame:
    """Replace coded values printed to a few decimals (e.g. 1.414) by the exact +-alpha.

    Published CCD tables round the axial distance; Design-Expert computes with the exact one
    (sqrt(2) for a rotatable two-factor CCD). Values within ``tol`` of +-alpha are replaced.
    """
    if not alpha > 0:
        raise RicecalError(f"axial alpha: {alpha} must be positive")
    out = data.copy()
    for name in factors:
        if name not in out:
            raise RicecalError(f"data: no factor column '{name}'")
        col = pd.to_numeric(out[name], errors="coerce").to_numpy(dtype=float)
        near = np.abs(np.abs(col) - alpha) <= tol
        out[name] = np.where(near, np.sign(col) * alpha, col)
    return out
