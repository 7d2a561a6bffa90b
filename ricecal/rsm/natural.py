"""Re-express a polynomial in coded units as one in natural units.

With ``z_i = (x_i - c_i) / h_i`` (``c_i`` centre, ``h_i`` half range), each coded monomial
expands by the binomial theorem into natural monomials; summing gives the natural coefficients.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ricecal.doe.coding import Factor
from ricecal.rsm.terms import Term


def to_natural(coefs: Mapping[Term, float], factors: Sequence[Factor]) -> dict[Term, float]:
    """Natural-unit coefficients (keyed by exponent tuple, intercept = all zeros)."""
    out: dict[Term, float] = {}
    for term, coef in coefs.items():
        poly = {tuple(0 for _ in factors): float(coef)}
        for j, (e, f) in enumerate(zip(term, factors, strict=True)):
            if not e:
                continue
            a, b = 1.0 / f.half, -f.center / f.half  # z = a x + b
            expanded: dict[Term, float] = {}
            for mono, c in poly.items():
                for r in range(e + 1):  # (a x + b)^e = sum C(e,r) a^r x^r b^(e-r)
                    new = list(mono)
                    new[j] += r
                    key = tuple(new)
                    expanded[key] = expanded.get(key, 0.0) + c * math.comb(e, r) * a**r * b ** (
                        e - r
                    )
            poly = expanded
        for mono, c in poly.items():
            out[mono] = out.get(mono, 0.0) + c
    return out
