"""Path of steepest ascent (or descent) from a first-order model, and its stop rule.

With first-order coefficients ``b_j`` in coded units, the path moves each factor in proportion
to ``b_j``: one *base* factor (default: the largest ``|b_j|``) moves ``base_step`` natural units
per step, i.e. ``base_step / half_base`` coded units, and every other factor moves
``b_j / |b_base|`` times that in coded units (then converted to its own natural units).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ricecal.doe.coding import NATURAL_SUFFIX, make_factors
from ricecal.errors import RicecalError


def first_order_coefs(fit_or_coefs: object, names: Sequence[str]) -> dict[str, float]:
    """Coded first-order coefficients from a FitResult (``coef_coded``) or a mapping."""
    coefs = getattr(fit_or_coefs, "coef_coded", fit_or_coefs)
    if not isinstance(coefs, Mapping):
        raise RicecalError("steepest ascent: need a fit result or a mapping of coefficients")
    missing = [n for n in names if n not in coefs]
    if missing:
        raise RicecalError(f"steepest ascent: no first-order coefficient for {missing}")
    return {n: float(coefs[n]) for n in names}


def steepest_ascent(
    fit_or_coefs: object,
    factors: Mapping[str, Sequence[float]],
    base_step: float | None = None,
    n_steps: int = 6,
    base_factor: str | None = None,
    maximize: bool = True,
    limits: Mapping[str, Sequence[float]] | None = None,
    start: Mapping[str, float] | None = None,
) -> pd.DataFrame:
    """The ascent path as a DataFrame: ``step`` (0 = start), coded columns, ``<name>_nat``.

    ``factors`` gives the natural ranges the first-order model was coded with (coded +-1 = lo,
    hi). ``base_step`` is in natural units of the base factor (default: its half range, i.e. one
    coded unit). ``start`` is a coded starting point (default: the design centre). ``limits``
    (natural ``name -> (min, max)``) cut the path before any factor leaves its allowed range.
    ``maximize=False`` gives the path of steepest descent.
    """
    fs = make_factors(factors)
    names = [f.name for f in fs]
    b = np.array([first_order_coefs(fit_or_coefs, names)[n] for n in names])
    if not np.any(b):
        raise RicecalError("steepest ascent: all first-order coefficients are zero")
    if n_steps < 1:
        raise RicecalError(f"n_steps: {n_steps} must be >= 1")
    i_base = int(np.argmax(np.abs(b))) if base_factor is None else _index(names, base_factor)
    if b[i_base] == 0:
        raise RicecalError(f"base_factor: '{names[i_base]}' has a zero coefficient")
    half = np.array([f.half for f in fs])
    base_coded = 1.0 if base_step is None else abs(float(base_step)) / half[i_base]
    sign = 1.0 if maximize else -1.0
    delta = sign * b / abs(b[i_base]) * base_coded
    x0 = np.array([float((start or {}).get(n, 0.0)) for n in names])
    steps = np.arange(n_steps + 1)
    coded = x0 + steps[:, None] * delta[None, :]
    natural = np.array([f.center for f in fs]) + coded * half
    keep = np.ones(len(steps), dtype=bool)
    for j, f in enumerate(fs):
        if limits and f.name in limits:
            lo, hi = sorted(float(v) for v in limits[f.name])
            keep &= (natural[:, j] >= lo - 1e-12) & (natural[:, j] <= hi + 1e-12)
    last = int(np.argmin(keep)) if not keep.all() else len(steps)
    table = pd.DataFrame({"step": steps[:last]})
    for j, n in enumerate(names):
        table[n] = coded[:last, j]
    for j, n in enumerate(names):
        table[n + NATURAL_SUFFIX] = natural[:last, j]
    table.attrs["delta_coded"] = dict(zip(names, delta.tolist(), strict=True))
    table.attrs["delta_natural"] = dict(zip(names, (delta * half).tolist(), strict=True))
    table.attrs["base_factor"] = names[i_base]
    return table


def ascent_stop(
    responses: Sequence[float],
    maximize: bool = True,
    target: float | None = None,
    patience: int = 1,
) -> int:
    """Index of the best step on an evaluated path (the stop rule).

    Walking the path, stop once the response has failed to improve on the best so far for
    ``patience`` consecutive steps; return the index of that best step. "Improve" means larger
    (``maximize``), smaller, or - with ``target`` - closer to the target; with a target the
    walk also stops at the first step that reaches or crosses it, returning whichever of it and
    the step before is closer.
    """
    y = np.asarray(responses, dtype=float)
    if y.size == 0:
        raise RicecalError("ascent_stop: no responses")
    if target is not None:
        score = -np.abs(y - target)
    else:
        score = y if maximize else -y
    best, misses = 0, 0
    for i in range(1, len(y)):
        if target is not None and (y[i] - target) * (y[0] - target) <= 0:
            return i if score[i] >= score[i - 1] else i - 1
        if score[i] > score[best]:
            best, misses = i, 0
        else:
            misses += 1
            if misses >= patience:
                break
    return best


def _index(names: list[str], name: str) -> int:
    if name not in names:
        raise RicecalError(f"base_factor: '{name}' is not one of {names}")
    return names.index(name)
