"""Number mix of germination states in a batch, and its conversion to mass fractions."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from ricecal.errors import RicecalError
from ricecal.seed.model import STATES


@dataclass(frozen=True)
class BatchMix:
    """Number fractions of each state (they are normalised to sum 1).

    The paper counts states in 500 seeds but does not print the ratio; the default is an
    assumption: 10 % broken breast, 30 % bud 1 mm, 40 % bud 2 mm, 20 % bud 3 mm.
    """

    fractions: Mapping[str, float]

    def __post_init__(self) -> None:
        if not self.fractions:
            raise RicecalError("seed mix: no states given")
        for state, f in self.fractions.items():
            if state not in STATES:
                raise RicecalError(f"seed mix: unknown state {state!r}")
            if not f >= 0:
                raise RicecalError(f"seed mix.{state}: fraction must be >= 0, got {f}")
        if sum(self.fractions.values()) <= 0:
            raise RicecalError("seed mix: fractions sum to zero")

    def normalised(self) -> dict[str, float]:
        """Number fractions of the states present (> 0), summing to 1, in STATES order."""
        total = sum(self.fractions.values())
        return {s: self.fractions[s] / total for s in STATES if self.fractions.get(s, 0) > 0}

    def counts(self, n: int) -> dict[str, int]:
        """Integer seed counts per state for ``n`` seeds (largest remainder rounding)."""
        frac = self.normalised()
        raw = {s: f * n for s, f in frac.items()}
        counts = {s: int(v) for s, v in raw.items()}
        rest = n - sum(counts.values())
        for s in sorted(raw, key=lambda k: raw[k] - counts[k], reverse=True)[:rest]:
            counts[s] += 1
        return counts

    def mass_fractions(self, volumes: Mapping[str, float]) -> dict[str, float]:
        """Mass fractions for LIGGGHTS' mass-based distribution, same density per state."""
        frac = self.normalised()
        w = {s: frac[s] * volumes[s] for s in frac}
        total = sum(w.values())
        return {s: v / total for s, v in w.items()}

    @classmethod
    def parse(cls, text: str) -> BatchMix:
        """``"broken_breast=0.1,bud1=0.3,..."`` -> BatchMix."""
        out: dict[str, float] = {}
        for item in text.split(","):
            if "=" not in item:
                raise RicecalError(f"seed mix: expected state=fraction, got {item!r}")
            k, v = item.split("=", 1)
            try:
                out[k.strip()] = float(v)
            except ValueError as exc:
                raise RicecalError(f"seed mix.{k.strip()}: not a number: {v!r}") from exc
        return cls(out)


DEFAULT_MIX = BatchMix({"broken_breast": 0.1, "bud1": 0.3, "bud2": 0.4, "bud3": 0.2})
