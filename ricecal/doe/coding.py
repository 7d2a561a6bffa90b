"""Factor ranges and the map between coded and natural units.

A factor is a name with a natural range ``(lo, hi)``; by convention coded -1 is ``lo`` and
coded +1 is ``hi``, so ``natural = center + half * coded`` with ``center = (lo + hi) / 2`` and
``half = (hi - lo) / 2``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ricecal.errors import RicecalError

NATURAL_SUFFIX = "_nat"


@dataclass(frozen=True)
class Factor:
    """One factor: ``lo`` and ``hi`` are the natural values at coded -1 and +1."""

    name: str
    lo: float
    hi: float

    @property
    def center(self) -> float:
        return (self.lo + self.hi) / 2.0

    @property
    def half(self) -> float:
        return (self.hi - self.lo) / 2.0

    def to_natural(self, coded: np.ndarray | float) -> np.ndarray | float:
        return self.center + self.half * np.asarray(coded, dtype=float)

    def to_coded(self, natural: np.ndarray | float) -> np.ndarray | float:
        return (np.asarray(natural, dtype=float) - self.center) / self.half


def make_factors(
    factors: Mapping[str, Sequence[float]] | Sequence[str] | int, field: str = "factors"
) -> list[Factor]:
    """Normalise a factor spec into a list of :class:`Factor`.

    ``factors`` is a mapping ``name -> (lo, hi)``, a list of names (coded only: lo=-1, hi=+1) or
    a number of factors (named ``A``, ``B``, ...).
    """
    if isinstance(factors, int):
        if factors < 1:
            raise RicecalError(f"{field}: need at least one factor, got {factors}")
        return [Factor(default_name(i), -1.0, 1.0) for i in range(factors)]
    if isinstance(factors, Mapping):
        out = []
        for name, rng in factors.items():
            try:
                lo, hi = (float(v) for v in rng)
            except (TypeError, ValueError) as exc:
                raise RicecalError(f"{field}.{name}: range must be two numbers (lo, hi)") from exc
            out.append(_checked(Factor(str(name), lo, hi), field))
    else:
        out = [Factor(str(name), -1.0, 1.0) for name in factors]
    if not out:
        raise RicecalError(f"{field}: need at least one factor")
    names = [f.name for f in out]
    if len(set(names)) != len(names):
        raise RicecalError(f"{field}: duplicate factor names {names}")
    return out


def _checked(factor: Factor, field: str) -> Factor:
    if not (math.isfinite(factor.lo) and math.isfinite(factor.hi)) or factor.hi == factor.lo:
        raise RicecalError(
            f"{field}.{factor.name}: range {factor.lo}:{factor.hi} must be finite with lo != hi"
        )
    return factor


def default_name(i: int) -> str:
    """Design-Expert style factor letters: A, B, ..., H, J, ... (no I), then X27, ..."""
    letters = "ABCDEFGHJKLMNOPQRSTUVWXYZ"
    return letters[i] if i < len(letters) else f"X{i + 1}"


def parse_ranges(text: str | None, field: str = "--ranges") -> dict[str, tuple[float, float]]:
    """Parse ``a=lo:hi,b=lo:hi`` into ``{"a": (lo, hi), ...}`` (empty for None or "")."""
    out: dict[str, tuple[float, float]] = {}
    if not text:
        return out
    for item in text.split(","):
        item = item.strip()
        if not item:
            continue
        name, sep, rng = item.partition("=")
        lo_text, sep2, hi_text = rng.partition(":")
        try:
            if not (sep and sep2 and name.strip()):
                raise ValueError
            lo, hi = float(lo_text), float(hi_text)
        except ValueError as exc:
            raise RicecalError(f"{field}: '{item}' is not NAME=LO:HI") from exc
        out[name.strip()] = (lo, hi)
    return out


def coded_to_natural(coded: pd.DataFrame, factors: Sequence[Factor]) -> pd.DataFrame:
    """Natural-unit columns ``<name>_nat`` from coded columns ``<name>``."""
    return pd.DataFrame(
        {f.name + NATURAL_SUFFIX: f.to_natural(coded[f.name].to_numpy()) for f in factors},
        index=coded.index,
    )


def natural_to_coded(natural: pd.DataFrame, factors: Sequence[Factor]) -> pd.DataFrame:
    """Coded columns ``<name>`` from natural ``<name>_nat`` columns (or ``<name>`` ones)."""
    cols = {}
    for f in factors:
        key = f.name + NATURAL_SUFFIX if f.name + NATURAL_SUFFIX in natural else f.name
        if key not in natural:
            raise RicecalError(f"natural data: missing column '{f.name}'")
        cols[f.name] = f.to_coded(natural[key].to_numpy(dtype=float))
    return pd.DataFrame(cols, index=natural.index)
