"""Model reduction: drop non-significant terms, keeping the model hierarchical.

``hierarchical`` (default, the paper's rule and Design-Expert's manual reduction): keep every
term with ``p <= alpha`` plus the lower-order terms it contains (``A`` and ``B`` for ``A:B``,
``A`` for ``A^2``), drop all the others at once and refit once.

``backward``: repeatedly drop the single term with the largest ``p > alpha`` among those no
other remaining term contains, refitting after each removal, until none is left to drop.
"""

from __future__ import annotations

from ricecal.errors import RicecalError
from ricecal.rsm.model import FitResult
from ricecal.rsm.terms import hierarchical_closure, order_terms, parents, term_name

METHODS = ("hierarchical", "backward")


def reduce(result: FitResult, alpha: float = 0.05, method: str = "hierarchical") -> FitResult:
    """The reduced model (a new :class:`FitResult`); also stored as ``result.reduced``."""
    if not 0 < alpha < 1:
        raise RicecalError(f"alpha: {alpha} must be between 0 and 1")
    if result.residual_df <= 0 or not result.mse > 0:
        raise RicecalError(f"reduce {result.response}: no residual error to test terms against")
    if method == "hierarchical":
        keep = _significant(result, alpha)
        terms = order_terms(hierarchical_closure(keep))
        reduced = _refit(result, terms)
    elif method == "backward":
        reduced = result
        while True:
            removable = [
                (p, t) for t, p in zip(reduced.terms, _pvalues(reduced), strict=True)
                if p > alpha and not any(t in parents(u) for u in reduced.terms)
            ]
            if not removable:
                break
            worst = max(removable)[1]
            reduced = _refit(result, [t for t in reduced.terms if t != worst])
            if not reduced.terms:
                break
    else:
        raise RicecalError(f"method: '{method}' is not one of {', '.join(METHODS)}")
    kept = set(reduced.terms)
    reduced.removed = [term_name(t, result.names) for t in result.terms if t not in kept]
    result.reduced = reduced
    return reduced


def _pvalues(result: FitResult) -> list[float]:
    ps = []
    for ss in result.partial_ss:
        p = result._fp(float(ss), 1)[1]
        ps.append(1.0 if p != p else p)  # untestable (no residual df) counts as not significant
    return ps


def _significant(result: FitResult, alpha: float) -> list:
    return [t for t, p in zip(result.terms, _pvalues(result), strict=True) if p <= alpha]


def _refit(result: FitResult, terms: list) -> FitResult:
    return FitResult(result.response, result.factors, list(terms), result.x, result.y,
                     model="reduced")
