"""Solve the first-order model over every run for the target, when the surface cannot.

A response surface whose model is not significant has no meaningful solution: its optimum is
noise. The first-order model over all of a chain's runs (``ricecal.chain.pooled``) sees the
screen, the ascent and the surface at once and may still resolve the factors. This module
moves the surface factors from the surface's solution by the smallest change, in units of the
range the runs covered, that makes that model predict the target, never leaving that range
(no extrapolation) nor the plausibility limits. With a linear model and box bounds the
answer is x_i = clip(x0_i + t w_i² b_i, lo_i, hi_i) with the one t that meets the target
(the optimality conditions of the least-change problem); when no t does, the closest
reachable prediction is taken and said so.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from ricecal.chain.pooled import PooledFit, fit_first_order, summarise


@dataclass(frozen=True)
class PooledSolution:
    """Where the pooled first-order model meets the target, and how sure it is."""

    point: dict[str, float]  # the moved factors, natural units
    start: dict[str, float]  # where they started (the surface's solution)
    bounds: dict[str, tuple[float, float]]  # the range each one was kept inside
    reached: bool  # the prediction equals the target inside the bounds
    fit: PooledFit  # the model and its prediction at ``point``

    def to_dict(self) -> dict:
        return asdict(self)


def least_change(coefficients: np.ndarray, start: np.ndarray, low: np.ndarray,
                 high: np.ndarray, gap: float) -> tuple[np.ndarray, bool]:
    """The x closest to ``start`` (in units of high - low) inside [low, high] with
    coefficients·(x - start) = gap; when none exists, the bound that comes closest."""
    width = high - low
    start = np.clip(start, low, high)

    def moved(t: float) -> np.ndarray:
        return np.clip(start + t * width**2 * coefficients, low, high)

    def miss(t: float) -> float:
        return float(coefficients @ (moved(t) - start)) - gap

    active = (coefficients != 0) & (width > 0)
    if not active.any():
        return start, gap == 0
    reach = float(np.max(1.0 / (width[active] * np.abs(coefficients[active]))))  # all clipped
    if miss(reach) < 0:
        return moved(reach), False
    if miss(-reach) > 0:
        return moved(-reach), False
    return moved(brentq(miss, -reach, reach, xtol=1e-14)), True


def solve_pooled(ledgers: Iterable[pd.DataFrame], parameters: Sequence[str], response: str,
                 target: float, start: Mapping[str, float], others: Mapping[str, float],
                 limits: Mapping[str, tuple[float, float]], *, alpha: float = 0.05,
                 censored: str | None = None) -> PooledSolution | None:
    """Move the factors of ``start`` so the pooled model predicts ``target``.

    ``others`` holds every other parameter's value (defaults and fixed ones); ``limits``
    optional plausibility bounds. None when the model is missing, is not significant at
    ``alpha`` or leaves every factor of ``start`` out.
    """
    fitted = fit_first_order(ledgers, parameters, response, censored)
    if fitted is None:
        return None
    fit, factors, data = fitted
    names = [n for n in start if n in factors]
    if not names or not fit.f_pvalue <= alpha:
        return None
    bounds = {}
    for name in names:
        low, high = float(data[name].min()), float(data[name].max())
        if name in limits:
            low, high = max(low, limits[name][0]), min(high, limits[name][1])
        bounds[name] = (low, high)
    low = np.array([bounds[n][0] for n in names])
    high = np.array([bounds[n][1] for n in names])
    x0 = np.clip([float(start[n]) for n in names], low, high)
    at = {**others, **start, **dict(zip(names, x0.tolist(), strict=True))}
    b = np.array([fit.params[n] for n in names])
    gap = target - float(fit.predict(np.array([[1.0, *(float(at[n]) for n in factors)]]))[0])
    x, reached = least_change(b, x0, low, high, gap)
    point = {n: float(v) for n, v in zip(names, x, strict=True)}
    return PooledSolution(point, {n: float(start[n]) for n in names}, bounds, reached,
                          summarise(fit, factors, len(data), {**at, **point}))
