"""Polynomial model terms: exponent tuples, their names and design-matrix columns.

A term is a tuple of exponents, one per factor: with factors ``(A, B)``, ``(1, 0)`` is ``A``,
``(1, 1)`` is ``A:B`` and ``(2, 0)`` is ``A^2``. The intercept ``(0, 0)`` is named
``Intercept`` and is never listed among the terms.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence

import numpy as np

from ricecal.errors import RicecalError

Term = tuple[int, ...]
INTERCEPT = "Intercept"
MODELS = ("linear", "interaction", "quadratic")


def model_terms(k: int, model: str) -> list[Term]:
    """Terms of a ``linear``, ``interaction`` (2FI) or full ``quadratic`` model in ``k`` factors."""
    if model not in MODELS:
        raise RicecalError(f"model: '{model}' is not one of {', '.join(MODELS)}")
    unit = [tuple(int(i == j) for j in range(k)) for i in range(k)]
    terms = list(unit)
    if model in ("interaction", "quadratic"):
        terms += [tuple(int(j in (a, b)) for j in range(k))
                  for a, b in itertools.combinations(range(k), 2)]
    if model == "quadratic":
        terms += [tuple(2 * u for u in t) for t in unit]
    return terms


def term_name(term: Term, names: Sequence[str]) -> str:
    """``A``, ``A:B``, ``A^2`` (``A^2:B`` for higher orders); ``Intercept`` for all zeros."""
    parts = [n if e == 1 else f"{n}^{e}" for n, e in zip(names, term, strict=True) if e]
    return ":".join(parts) if parts else INTERCEPT


def parse_term(name: str, names: Sequence[str]) -> Term:
    """Inverse of :func:`term_name`; ``A*B`` and ``A:B`` both accepted."""
    if name == INTERCEPT:
        return tuple(0 for _ in names)
    exps = [0] * len(names)
    for part in name.replace("*", ":").split(":"):
        base, _, power = part.strip().partition("^")
        if base not in names:
            raise RicecalError(f"term '{name}': '{base}' is not a factor ({', '.join(names)})")
        exps[list(names).index(base)] += int(power) if power else 1
    return tuple(exps)


def columns(x: np.ndarray, terms: Iterable[Term]) -> np.ndarray:
    """Design matrix: a column of ones, then one column per term, for coded points ``x``."""
    x = np.atleast_2d(np.asarray(x, dtype=float))
    cols = [np.ones(len(x))]
    for t in terms:
        cols.append(np.prod([x[:, j] ** e for j, e in enumerate(t)], axis=0))
    return np.column_stack(cols)


def parents(term: Term) -> list[Term]:
    """Lower-order terms a hierarchical model must contain along with ``term``."""
    ranges = [range(e + 1) for e in term]
    return [p for p in itertools.product(*ranges) if any(p) and p != term]


def hierarchical_closure(terms: Iterable[Term]) -> set[Term]:
    """``terms`` plus all their parents."""
    out: set[Term] = set()
    for t in terms:
        out.add(t)
        out.update(parents(t))
    return out


def order_terms(terms: Iterable[Term]) -> list[Term]:
    """Design-Expert order: main effects, two-factor interactions, squares, then higher."""

    def key(t: Term) -> tuple:
        degree = sum(t)
        squares = max(t) > 1
        return (degree, squares, [-e for e in t])

    return sorted(set(terms), key=key)
