"""Write ricecal bond files (format in docs/bonds.md) from validated numbers and arrays."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ricecal.errors import RicecalError

SEED_MODES = ("none", "molecule", "property")
#: Largest rate exponent the driver accepts (strength ~ rate^n; measured n are 0.01-0.3).
MAX_RATE_EXPONENT = 10.0


def _positive(name: str, value: float, allow_inf: bool = False) -> float:
    value = float(value)
    if math.isnan(value) or value <= 0 or (math.isinf(value) and not allow_inf):
        kind = "> 0" if allow_inf else "finite and > 0"
        raise RicecalError(f"bond parameter {name}: must be {kind}, got {value!r}")
    return value


def _num(value: float) -> str:
    return "inf" if math.isinf(value) else repr(float(value))


@dataclass(frozen=True)
class BondType:
    """One parallel-bond material: stiffness per area [N/m^3], strengths [Pa], radius.

    ``rate_exponent`` n > 0 makes the strengths rate-dependent: both are multiplied by
    max(1, rate / rate_reference)^n, rate = (|v| + R_B |w|) / L in 1/s (docs/bonds.md).
    """

    Sn: float
    St: float
    sigma_c: float = math.inf
    tau_c: float = math.inf
    radius: float | None = None
    lambda_: float | None = 1.0
    damp: float = 0.0
    rate_exponent: float = 0.0
    rate_reference: float | None = None

    def __post_init__(self) -> None:
        _positive("Sn", self.Sn)
        _positive("St", self.St)
        _positive("sigma_c", self.sigma_c, allow_inf=True)
        _positive("tau_c", self.tau_c, allow_inf=True)
        if self.radius is not None:
            _positive("radius", self.radius)
        elif self.lambda_ is None:
            raise RicecalError("bond parameter radius/lambda: give one of them")
        else:
            _positive("lambda", self.lambda_)
        if not (math.isfinite(self.damp) and self.damp >= 0):
            raise RicecalError(f"bond parameter damp: must be finite and >= 0, got {self.damp!r}")
        n = float(self.rate_exponent)
        if not (math.isfinite(n) and 0 <= n <= MAX_RATE_EXPONENT):
            raise RicecalError(f"bond parameter rate_exponent: must be in [0, "
                               f"{MAX_RATE_EXPONENT}], got {self.rate_exponent!r}")
        if n > 0 and self.rate_reference is None:
            raise RicecalError("bond parameter rate_reference: needed when rate_exponent > 0")
        if self.rate_reference is not None:
            _positive("rate_reference", self.rate_reference)

    def line_params(self) -> str:
        """The 'key value' part of a type line."""
        size = f"radius {_num(self.radius)}" if self.radius is not None else (
            f"lambda {_num(self.lambda_)}")  # type: ignore[arg-type]
        rate = (f" rate_exponent {_num(self.rate_exponent)} rate_reference "
                f"{_num(self.rate_reference)}" if self.rate_exponent > 0 else "")  # type: ignore[arg-type]
        return (f"Sn {_num(self.Sn)} St {_num(self.St)} sigma_c {_num(self.sigma_c)} "
                f"tau_c {_num(self.tau_c)} {size} damp {_num(self.damp)}{rate}")


@dataclass(frozen=True)
class FormRule:
    """Bond touching atoms of two atom types (same seed) at a given step."""

    step: int
    atom_types: tuple[int, int]
    gap: float
    bond_type: int
    seed: str = "none"
    seed_property: str | None = None

    def __post_init__(self) -> None:
        if int(self.step) < 0:
            raise RicecalError(f"form step: must be >= 0, got {self.step}")
        if len(self.atom_types) != 2 or min(int(t) for t in self.atom_types) < 1:
            raise RicecalError(f"form atom_types: two types >= 1 needed, got {self.atom_types}")
        if not math.isfinite(float(self.gap)):
            raise RicecalError(f"form gap: must be finite, got {self.gap}")
        if self.seed not in SEED_MODES:
            raise RicecalError(f"form seed: one of {SEED_MODES}, got {self.seed!r}")
        if self.seed == "property" and not (self.seed_property or "").isidentifier():
            raise RicecalError(f"form seed property: bad fix id {self.seed_property!r}")

    def line(self) -> str:
        seed = self.seed + (f" {self.seed_property}" if self.seed == "property" else "")
        t1, t2 = (int(t) for t in self.atom_types)
        return (f"form step {int(self.step)} atom_types {t1} {t2} gap {_num(self.gap)} "
                f"type {int(self.bond_type)} seed {seed}")


def write_bond_file(
    path: Path,
    types: Mapping[int, BondType],
    pairs: np.ndarray | Sequence[Sequence[int]] = (),
    pair_types: np.ndarray | Sequence[int] | None = None,
    forms: Sequence[FormRule] = (),
) -> Path:
    """Write ``types`` (id -> BondType), bonds ``pairs`` (N x 2 atom ids) and form rules."""
    ids = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if pair_types is None:
        if ids.size and len(types) != 1:
            raise RicecalError("write_bond_file: pair_types needed when several types exist")
        kinds = np.full(len(ids), next(iter(types), 1), dtype=np.int64)
    else:
        kinds = np.asarray(pair_types, dtype=np.int64).reshape(-1)
        if len(kinds) != len(ids):
            raise RicecalError(f"write_bond_file: {len(kinds)} pair_types for {len(ids)} pairs")
    if ids.size and (ids.min() < 1 or np.any(ids[:, 0] == ids[:, 1])):
        raise RicecalError("write_bond_file: atom ids must be >= 1 and differ within a pair")
    unknown = set(kinds.tolist()) - set(types)
    if unknown:
        raise RicecalError(f"write_bond_file: undeclared bond types {sorted(unknown)}")
    for rule in forms:
        if rule.bond_type not in types:
            raise RicecalError(f"write_bond_file: form uses undeclared type {rule.bond_type}")
    lines = ["# ricecal bond file (docs/bonds.md)"]
    lines += [f"type {int(k)} {t.line_params()}" for k, t in sorted(types.items())]
    lines += [rule.line() for rule in forms]
    lines += [f"{a} {b} {k}" for (a, b), k in zip(ids.tolist(), kinds.tolist(), strict=True)]
    path = Path(path)
    path.write_text("\n".join(lines) + "\n")
    return path
