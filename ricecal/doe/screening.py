"""Plackett-Burman screening analysis: main effects with dummy columns as the error term."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy import stats

from ricecal.errors import RicecalError


def pb_screen(
    data: pd.DataFrame,
    response: str,
    factors: Sequence[str],
    dummies: Sequence[str] | None = None,
    alpha: float = 0.05,
) -> pd.DataFrame:
    """Effects, t and p of each factor in a two-level screen, error from the dummy columns.

    Only the +-1 runs are used (centre points are ignored). For a column ``c`` over ``N`` runs,
    ``effect = mean(y | c=+1) - mean(y | c=-1)`` and ``SS = N * effect**2 / 4``; the error mean
    square is the mean SS of the dummy columns (``df`` = number of dummies), so
    ``t = effect / sqrt(4 * MSE / N)``. Without dummies the error is the residual of the
    main-effects least-squares fit. Rows are sorted by ``|t|``; ``contribution`` is each
    factor's percentage of the total SS.
    """
    if response not in data:
        raise RicecalError(f"screening data: no response column '{response}'")
    dummies = [c for c in data.columns if str(c).startswith("dummy")] if dummies is None else list(
        dummies
    )
    cols = list(factors) + list(dummies)
    for c in cols:
        if c not in data:
            raise RicecalError(f"screening data: no column '{c}'")
    two = data[(data[list(factors)].abs() > 0.5).all(axis=1)]
    x = two[cols].to_numpy(dtype=float)
    if not np.allclose(np.abs(x), 1.0):
        raise RicecalError("screening data: factor and dummy columns must be coded -1/+1")
    y = two[response].to_numpy(dtype=float)
    n = len(y)
    effects = np.array([y[x[:, j] > 0].mean() - y[x[:, j] < 0].mean() for j in range(x.shape[1])])
    ss = n * effects**2 / 4.0
    k = len(factors)
    if dummies:
        df_err = len(dummies)
        mse = ss[k:].mean()
    else:
        design = np.column_stack([np.ones(n), x[:, :k]])
        resid = y - design @ np.linalg.lstsq(design, y, rcond=None)[0]
        df_err = n - k - 1
        if df_err < 1:
            raise RicecalError("screening data: no dummy columns and no residual df")
        mse = float(resid @ resid) / df_err
    se = np.sqrt(4.0 * mse / n)
    t = effects[:k] / se if se > 0 else np.full(k, np.inf)
    p = 2.0 * stats.t.sf(np.abs(t), df_err)
    total = float(((y - y.mean()) ** 2).sum())
    table = pd.DataFrame(
        {
            "factor": list(factors),
            "effect": effects[:k],
            "coef": effects[:k] / 2.0,
            "ss": ss[:k],
            "contribution": 100.0 * ss[:k] / total if total > 0 else np.nan,
            "t": t,
            "p": p,
        }
    )
    table["significant"] = table["p"] <= alpha
    table = table.sort_values("t", key=np.abs, ascending=False).reset_index(drop=True)
    table.attrs.update({"mse": mse, "df_error": df_err, "se_effect": se})
    return table
