"""Derringer-Suich desirability as in Design-Expert.

Individual desirability ``d`` of a response ``y`` (``L`` lower limit, ``U`` upper, ``T`` target,
``w`` weights):

- ``maximize``: 0 below L, ``((y - L) / (U - L))**w`` between, 1 above U;
- ``minimize``: 1 below L, ``((U - y) / (U - L))**w`` between, 0 above U;
- ``target``: 0 outside [L, U], ``((y - L) / (T - L))**w_lower`` up to T,
  ``((U - y) / (U - T))**w_upper`` above T;
- ``in_range``: 1 inside [L, U], else 0; ``none``: always 1.

The overall desirability is the importance-weighted geometric mean
``D = (prod d_i**r_i)**(1 / sum r_i)`` (importance ``r_i`` from 1 to 5, default 3).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ricecal.errors import RicecalError

GOALS = ("maximize", "minimize", "target", "in_range", "none")


@dataclass(frozen=True)
class Goal:
    """The goal for one response (limits in the response's units)."""

    goal: str = "target"
    lower: float | None = None
    upper: float | None = None
    target: float | None = None
    weight_lower: float = 1.0
    weight_upper: float = 1.0
    importance: float = 3.0

    def check(self, name: str) -> None:
        if self.goal not in GOALS:
            raise RicecalError(f"goal of {name}: '{self.goal}' is not one of {', '.join(GOALS)}")
        if self.goal == "none":
            return
        if self.lower is None or self.upper is None or not self.lower < self.upper:
            raise RicecalError(f"goal of {name}: need lower < upper limits")
        if self.goal == "target" and (
            self.target is None or not self.lower <= self.target <= self.upper
        ):
            raise RicecalError(f"goal of {name}: target must lie between lower and upper")
        if min(self.weight_lower, self.weight_upper) <= 0 or not 1 <= self.importance <= 5:
            raise RicecalError(f"goal of {name}: weights must be > 0 and importance in 1..5")


def desirability(y: float | np.ndarray, goal: Goal) -> np.ndarray:
    """Individual desirability of ``y`` (array-valued)."""
    y = np.asarray(y, dtype=float)
    lo, hi = goal.lower, goal.upper
    if goal.goal == "none":
        return np.ones_like(y)
    if goal.goal == "in_range":
        return ((y >= lo) & (y <= hi)).astype(float)
    if goal.goal == "maximize":
        return np.clip((y - lo) / (hi - lo), 0.0, 1.0) ** goal.weight_lower
    if goal.goal == "minimize":
        return np.clip((hi - y) / (hi - lo), 0.0, 1.0) ** goal.weight_upper
    t = goal.target
    below = np.clip((y - lo) / (t - lo), 0.0, 1.0) ** goal.weight_lower if t > lo else (
        (y >= lo).astype(float))
    above = np.clip((hi - y) / (hi - t), 0.0, 1.0) ** goal.weight_upper if hi > t else (
        (y <= hi).astype(float))
    return np.where(y <= t, below, above)


def overall(ds: Sequence[np.ndarray], importances: Sequence[float]) -> np.ndarray:
    """Importance-weighted geometric mean of individual desirabilities."""
    r = np.asarray(importances, dtype=float)
    d = np.clip(np.asarray(ds, dtype=float), 0.0, 1.0)
    with np.errstate(divide="ignore"):
        logs = np.where(d > 0, np.log(np.where(d > 0, d, 1.0)), -np.inf)
    return np.exp((r[:, None] * logs.reshape(len(r), -1)).sum(axis=0) / r.sum()).reshape(
        d.shape[1:]
    )


def as_goal(spec: Goal | Mapping | float, default_range: tuple[float, float]) -> Goal:
    """A :class:`Goal` from a Goal, a mapping of its fields, or a bare target value (whose
    limits default to the response's range over the region)."""
    if isinstance(spec, Goal):
        return spec
    if isinstance(spec, Mapping):
        fields = dict(spec)
        fields.setdefault("lower", default_range[0])
        fields.setdefault("upper", default_range[1])
        return Goal(**fields)
    t = float(spec)
    return Goal("target", min(default_range[0], t), max(default_range[1], t), t)
