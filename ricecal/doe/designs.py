"""Screening and response-surface designs (pyDOE3) as pandas DataFrames.

Every design function returns one row per run, **in randomised run order** (``seed=None`` keeps
standard order), with the columns

``run_order`` (1..N), ``std_order`` (1..N, Design-Expert's standard order: first factor
changing fastest), ``point_type`` (``factorial``, ``axial``, ``edge``, ``center``), one coded
column per factor (named as the factor), then one natural column ``<name>_nat`` per factor.
Plackett-Burman designs also carry their dummy columns ``dummy1``, ``dummy2``, ... (coded only).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from pyDOE3 import bbdesign, ff2n, pbdesign

from ricecal.doe.coding import Factor, coded_to_natural, make_factors
from ricecal.errors import RicecalError

FactorSpec = Mapping[str, Sequence[float]] | Sequence[str] | int
ALPHAS = ("rotatable", "face", "orthogonal")


def plackett_burman(
    factors: FactorSpec,
    seed: int | None = 0,
    dummies: int | None = None,
    runs: int | None = None,
    center: int = 0,
    min_dummies: int = 3,
) -> pd.DataFrame:
    """Plackett-Burman screening design with dummy columns for the error estimate.

    ``runs`` (a multiple of 4) defaults to the smallest that leaves at least ``min_dummies``
    spare columns; ``dummies`` defaults to all spare columns (``runs - 1 - n_factors``).
    """
    fs = make_factors(factors)
    k = len(fs)
    if runs is None:
        need = k + (min_dummies if dummies is None else dummies) + 1
        runs = 4 * math.ceil(need / 4)
    if runs % 4 or runs < k + 1:
        raise RicecalError(f"runs: {runs} must be a multiple of 4 and > number of factors ({k})")
    spare = runs - 1 - k
    dummies = spare if dummies is None else dummies
    if not 0 <= dummies <= spare:
        raise RicecalError(f"dummies: {dummies} must be between 0 and {spare} for {runs} runs")
    matrix = pbdesign(runs - 1)
    if matrix.shape[0] != runs:
        raise RicecalError(f"runs: pyDOE3 has no {runs}-run Plackett-Burman design")
    cols = [f.name for f in fs] + [f"dummy{i + 1}" for i in range(dummies)]
    coded = pd.DataFrame(matrix[:, : k + dummies], columns=cols)
    types = ["factorial"] * runs
    if center:
        coded = pd.concat([coded, pd.DataFrame(0.0, index=range(center), columns=cols)])
        types += ["center"] * center
    return _finish(coded.reset_index(drop=True), types, fs, seed)


def ccd_alpha(k: int, kind: str | float, center: int = 0, fraction: int = 0) -> float:
    """Axial distance of a CCD with ``k`` factors.

    ``rotatable``: F**(1/4), F = 2**(k - fraction) factorial points; ``face``: 1;
    ``orthogonal`` (orthogonal quadratic, Myers & Montgomery):
    ((sqrt(F * N) - F)**2 / 4)**(1/4), N = F + 2k + center; a number is used as is.
    """
    if not isinstance(kind, str):
        if float(kind) <= 0:
            raise RicecalError(f"alpha: {kind} must be positive")
        return float(kind)
    n_f = 2 ** (k - fraction)
    if kind == "rotatable":
        return n_f**0.25
    if kind == "face":
        return 1.0
    if kind == "orthogonal":
        n = n_f + 2 * k + center
        return ((math.sqrt(n_f * n) - n_f) ** 2 / 4.0) ** 0.25
    raise RicecalError(f"alpha: '{kind}' is not one of {', '.join(ALPHAS)} or a number")


def central_composite(
    factors: FactorSpec,
    center: int = 3,
    alpha: str | float = "rotatable",
    seed: int | None = 0,
    range_at: str = "factorial",
) -> pd.DataFrame:
    """Central composite design: full 2**k factorial, 2k axial points at +-alpha, centre points.

    ``range_at="factorial"`` (default) maps the given ranges to coded +-1, so axial points lie
    outside them (as in the paper's Table 3); ``"axial"`` maps them to +-alpha.
    """
    fs = make_factors(factors)
    k = len(fs)
    if center < 0:
        raise RicecalError(f"center: {center} must be >= 0")
    a = ccd_alpha(k, alpha, center)
    factorial = ff2n(k)[:, ::-1]  # first factor changes fastest (standard order)
    axial = np.zeros((2 * k, k))
    for i in range(k):
        axial[2 * i, i], axial[2 * i + 1, i] = -a, a
    matrix = np.vstack([factorial, axial, np.zeros((center, k))])
    types = ["factorial"] * len(factorial) + ["axial"] * (2 * k) + ["center"] * center
    coded = pd.DataFrame(matrix, columns=[f.name for f in fs])
    if range_at == "axial":
        fs = [Factor(f.name, f.center - f.half / a, f.center + f.half / a) for f in fs]
    elif range_at != "factorial":
        raise RicecalError(f"range_at: '{range_at}' is not 'factorial' or 'axial'")
    out = _finish(coded, types, fs, seed)
    out.attrs["alpha"] = a
    return out


def box_behnken(factors: FactorSpec, center: int = 3, seed: int | None = 0) -> pd.DataFrame:
    """Box-Behnken design (3 to 16 factors): edge midpoints of the cube plus centre points."""
    fs = make_factors(factors)
    k = len(fs)
    if k < 3:
        raise RicecalError(f"factors: Box-Behnken needs at least 3 factors, got {k}")
    if center < 0:
        raise RicecalError(f"center: {center} must be >= 0")
    matrix = bbdesign(k, center=1)[:-1]
    matrix = np.vstack([matrix, np.zeros((center, k))])
    types = ["edge"] * (len(matrix) - center) + ["center"] * center
    return _finish(pd.DataFrame(matrix, columns=[f.name for f in fs]), types, fs, seed)


def _finish(
    coded: pd.DataFrame, types: list[str], factors: list[Factor], seed: int | None
) -> pd.DataFrame:
    n = len(coded)
    coded = coded + 0.0  # no negative zeros
    natural = coded_to_natural(coded, factors)
    meta = pd.DataFrame({"std_order": np.arange(1, n + 1), "point_type": types})
    table = pd.concat([meta, coded, natural], axis=1)
    order = np.arange(n) if seed is None else np.random.default_rng(seed).permutation(n)
    table = table.iloc[order].reset_index(drop=True)
    table.insert(0, "run_order", np.arange(1, n + 1))
    table.attrs["factors"] = {f.name: (f.lo, f.hi) for f in factors}
    return table


def coded_columns(design: pd.DataFrame) -> list[str]:
    """The coded factor columns of a design made here, in order."""
    return list(design.attrs.get("factors", {}))
