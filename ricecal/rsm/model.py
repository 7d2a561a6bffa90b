"""Least-squares response-surface fits (statsmodels) with Design-Expert's ANOVA statistics.

All fitting is done in coded units. Sums of squares of terms are partial (type III): the rise in
the residual sum of squares when that one term is dropped from the model.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import statsmodels.api as sm
from scipy import stats

from ricecal.doe.coding import NATURAL_SUFFIX, Factor, make_factors
from ricecal.errors import RicecalError
from ricecal.rsm.natural import to_natural
from ricecal.rsm.terms import (
    INTERCEPT,
    Term,
    columns,
    model_terms,
    order_terms,
    parse_term,
    term_name,
)


@dataclass
class FitResult:
    """A fitted polynomial model; build it with :func:`fit` (or :func:`ricecal.rsm.reduce`)."""

    response: str
    factors: list[Factor]
    terms: list[Term]
    x: np.ndarray  # coded design points, one row per run
    y: np.ndarray
    model: str = "custom"
    params: np.ndarray = field(init=False, repr=False)
    partial_ss: np.ndarray = field(init=False, repr=False)
    leverage: np.ndarray = field(init=False, repr=False)
    fitted: np.ndarray = field(init=False, repr=False)
    reduced: FitResult | None = field(default=None, repr=False)
    removed: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        design = columns(self.x, self.terms)
        n, p = design.shape
        if n <= p - 1 or np.linalg.matrix_rank(design) < p:
            raise RicecalError(
                f"fit of {self.response}: {p} model coefficients are not estimable from {n} runs"
                " (too few runs or aliased terms)"
            )
        ols = sm.OLS(self.y, design).fit()
        self.params = np.asarray(ols.params)
        self.leverage = np.asarray(ols.get_influence().hat_matrix_diag)
        sse = float(ols.ssr)
        self.partial_ss = np.array(
            [float(sm.OLS(self.y, np.delete(design, i + 1, axis=1)).fit().ssr) - sse
             for i in range(len(self.terms))]
        )
        self.fitted = np.asarray(ols.fittedvalues)

    # --- basic quantities -------------------------------------------------------------------
    @property
    def names(self) -> list[str]:
        return [f.name for f in self.factors]

    @property
    def term_names(self) -> list[str]:
        return [term_name(t, self.names) for t in self.terms]

    @property
    def n(self) -> int:
        return len(self.y)

    @property
    def residuals(self) -> np.ndarray:
        return self.y - self.fitted

    @property
    def residual_ss(self) -> float:
        return float(self.residuals @ self.residuals)

    @property
    def residual_df(self) -> int:
        return self.n - len(self.terms) - 1

    @property
    def total_ss(self) -> float:
        return float(((self.y - self.y.mean()) ** 2).sum())

    @property
    def model_ss(self) -> float:
        return self.total_ss - self.residual_ss

    @property
    def model_df(self) -> int:
        return len(self.terms)

    @property
    def mse(self) -> float:
        return self.residual_ss / self.residual_df if self.residual_df > 0 else math.nan

    def _fp(self, ss: float, df: int) -> tuple[float, float]:
        if df <= 0 or not self.mse > 0:
            return math.nan, math.nan
        f = (ss / df) / self.mse
        return f, float(stats.f.sf(f, df, self.residual_df))

    # --- coefficients -----------------------------------------------------------------------
    @property
    def coef_coded(self) -> dict[str, float]:
        """Coefficients in coded units, by term name (and ``Intercept``)."""
        out = {INTERCEPT: float(self.params[0])}
        out.update(zip(self.term_names, map(float, self.params[1:]), strict=True))
        return out

    @property
    def coef_natural(self) -> dict[str, float]:
        """Coefficients in natural units (those of the factor ranges), by term name."""
        coded = {tuple(0 for _ in self.factors): float(self.params[0])}
        coded.update(zip(self.terms, map(float, self.params[1:]), strict=True))
        nat = to_natural(coded, self.factors)
        ordered = [tuple(0 for _ in self.factors)] + order_terms(t for t in nat if any(t))
        return {term_name(t, self.names): nat[t] for t in ordered}

    # --- statistics -------------------------------------------------------------------------
    def pure_error(self) -> tuple[float, int]:
        """SS and df of pure error from runs repeated at identical factor settings."""
        keys = pd.DataFrame(np.round(self.x, 6)).astype(str).agg("|".join, axis=1)
        groups = pd.Series(self.y).groupby(keys.to_numpy())
        ss = float(groups.apply(lambda g: ((g - g.mean()) ** 2).sum()).sum())
        df = int((groups.size() - 1).sum())
        return ss, df

    def lack_of_fit(self) -> dict[str, float] | None:
        pe_ss, pe_df = self.pure_error()
        df = self.residual_df - pe_df
        if df <= 0 or pe_df <= 0:
            return None
        ss = self.residual_ss - pe_ss
        f = (ss / df) / (pe_ss / pe_df) if pe_ss > 0 else math.inf
        return {"ss": ss, "df": df, "F": f, "p": float(stats.f.sf(f, df, pe_df))}

    @property
    def r2(self) -> float:
        return 1.0 - self.residual_ss / self.total_ss

    @property
    def r2_adj(self) -> float:
        if self.residual_df <= 0:
            return math.nan
        return 1.0 - self.mse / (self.total_ss / (self.n - 1))

    @property
    def press(self) -> float:
        """Sum of squared leave-one-out prediction errors, ``sum((e / (1 - h))**2)``."""
        if np.any(self.leverage > 1 - 1e-10):
            return math.nan
        return float(((self.residuals / (1.0 - self.leverage)) ** 2).sum())

    @property
    def r2_pred(self) -> float:
        """Predicted R-squared, ``1 - PRESS / SS_total``."""
        return 1.0 - self.press / self.total_ss

    @property
    def adeq_precision(self) -> float:
        """Design-Expert's adequate precision: ``(max yhat - min yhat) / sqrt(p * MSE / n)``.

        ``yhat`` are the predictions at the design points and ``p * MSE / n`` is their mean
        prediction variance (``p`` model coefficients including the intercept).
        """
        var = (len(self.terms) + 1) * self.mse / self.n
        return float((self.fitted.max() - self.fitted.min()) / math.sqrt(var)) if var > 0 else (
            math.nan
        )

    @property
    def cv_percent(self) -> float:
        mean = float(self.y.mean())
        return 100.0 * math.sqrt(self.mse) / mean if mean else math.nan

    @property
    def anova(self) -> pd.DataFrame:
        """ANOVA table: Model, each term, Residual, Lack of Fit, Pure Error, Cor Total."""
        rows = []
        f, p = self._fp(self.model_ss, self.model_df)
        rows.append(("Model", self.model_ss, self.model_df, f, p))
        for name, ss in zip(self.term_names, self.partial_ss, strict=True):
            rows.append((name, ss, 1, *self._fp(float(ss), 1)))
        rows.append(("Residual", self.residual_ss, self.residual_df, math.nan, math.nan))
        lof = self.lack_of_fit()
        pe_ss, pe_df = self.pure_error()
        if lof is not None:
            rows.append(("Lack of Fit", lof["ss"], lof["df"], lof["F"], lof["p"]))
            rows.append(("Pure Error", pe_ss, pe_df, math.nan, math.nan))
        rows.append(("Cor Total", self.total_ss, self.n - 1, math.nan, math.nan))
        table = pd.DataFrame(rows, columns=["source", "ss", "df", "F", "p"]).set_index("source")
        table.insert(2, "ms", table["ss"] / table["df"].where(table["df"] > 0))
        return table

    def predict(self, data: pd.DataFrame | Mapping[str, Sequence[float]] | np.ndarray,
                units: str = "natural") -> np.ndarray:
        """Predictions at points given in ``natural`` (``<name>_nat`` or ``<name>`` columns) or
        ``coded`` units; an array is taken as columns in factor order."""
        return self.predict_coded(self.coded_points(data, units))

    def predict_coded(self, x: np.ndarray) -> np.ndarray:
        return columns(np.atleast_2d(x), self.terms) @ self.params

    def coded_points(self, data: object, units: str = "natural") -> np.ndarray:
        if units not in ("natural", "coded"):
            raise RicecalError(f"units: '{units}' is not 'natural' or 'coded'")
        if isinstance(data, np.ndarray):
            x = np.atleast_2d(data).astype(float)
        else:
            frame = pd.DataFrame(data)
            cols = []
            for f in self.factors:
                key = f.name + NATURAL_SUFFIX if units == "natural" and (
                    f.name + NATURAL_SUFFIX in frame) else f.name
                if key not in frame:
                    raise RicecalError(f"prediction points: missing column '{f.name}'")
                cols.append(frame[key].to_numpy(dtype=float))
            x = np.column_stack(cols)
        if units == "coded":
            return x
        return np.column_stack([f.to_coded(x[:, j]) for j, f in enumerate(self.factors)])

    def to_dict(self) -> dict:
        """The JSON object of ``ricecal fit --json`` (NaN as None)."""
        pe_ss, pe_df = self.pure_error()
        f, p = self._fp(self.model_ss, self.model_df)
        out = {
            "response": self.response,
            "model": self.model,
            "factors": {fa.name: [fa.lo, fa.hi] for fa in self.factors},
            "n": self.n,
            "terms": [
                {"term": name, "coef": float(c), "ss": float(ss), "df": 1,
                 "F": self._fp(float(ss), 1)[0], "p": self._fp(float(ss), 1)[1]}
                for name, c, ss in zip(self.term_names, self.params[1:], self.partial_ss,
                                       strict=True)
            ],
            "intercept": float(self.params[0]),
            "model_ss": self.model_ss, "model_df": self.model_df, "model_F": f, "model_p": p,
            "residual_ss": self.residual_ss, "residual_df": self.residual_df,
            "lack_of_fit": self.lack_of_fit(),
            "pure_error": {"ss": pe_ss, "df": pe_df},
            "total_ss": self.total_ss,
            "r2": self.r2, "r2_adj": self.r2_adj, "r2_pred": self.r2_pred, "press": self.press,
            "adeq_precision": self.adeq_precision, "std_dev": math.sqrt(self.mse)
            if self.mse == self.mse else math.nan,
            "mean": float(self.y.mean()), "cv_percent": self.cv_percent,
            "coef_coded": self.coef_coded, "coef_natural": self.coef_natural,
        }
        if self.reduced is not None:
            red = self.reduced.to_dict()
            red.pop("reduced", None)
            red["removed"] = list(self.reduced.removed)
            out["reduced"] = red
        return clean(out)


def clean(value: object) -> object:
    """Replace NaN/inf by None and numpy scalars by Python ones, recursively (for JSON)."""
    if isinstance(value, dict):
        return {k: clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [clean(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    return value


def fit(
    data: pd.DataFrame,
    response: str,
    factors: Sequence[str] | Mapping[str, Sequence[float]],
    model: str = "quadratic",
    ranges: Mapping[str, Sequence[float]] | None = None,
    units: str = "coded",
    terms: Sequence[str] | None = None,
) -> FitResult:
    """Fit a ``linear``, ``interaction`` or ``quadratic`` model (or explicit ``terms``).

    ``factors`` names the factor columns (or maps them to ranges); ``ranges`` gives natural
    ranges (coded -1/+1 = lo/hi) for natural-unit coefficients and predictions (default: coded
    units, -1:1). ``units`` says whether the factor columns hold ``coded`` values (default) or
    ``natural`` ones (then ``<name>_nat`` columns are used if present, and ranges are required).
    """
    if isinstance(factors, Mapping):
        ranges = {**factors, **(ranges or {})}
        factors = list(factors)
    factors = list(factors)
    ranges = dict(ranges or {})
    unknown = set(ranges) - set(factors)
    if unknown:
        raise RicecalError(f"ranges: {sorted(unknown)} are not among the factors {factors}")
    if units == "natural" and set(ranges) != set(factors):
        raise RicecalError(f"ranges: natural units need a range for every factor {factors}")
    fs = make_factors({n: ranges.get(n, (-1.0, 1.0)) for n in factors}, field="ranges")
    if response not in data:
        raise RicecalError(f"data: no response column '{response}'")
    frame = data.copy()
    if units == "natural":
        for f in fs:
            if f.name + NATURAL_SUFFIX in frame:
                frame[f.name] = frame[f.name + NATURAL_SUFFIX]
    for c in [*factors, response]:
        if c not in frame:
            raise RicecalError(f"data: no factor column '{c}'")
        frame[c] = pd.to_numeric(frame[c], errors="coerce")
    bad = frame[[*factors, response]].isna().any(axis=1)
    if bad.any():
        raise RicecalError(f"data: non-numeric or missing values in rows {list(frame.index[bad])}")
    x = frame[factors].to_numpy(dtype=float)
    if units == "natural":
        x = np.column_stack([f.to_coded(x[:, j]) for j, f in enumerate(fs)])
    elif units != "coded":
        raise RicecalError(f"units: '{units}' is not 'coded' or 'natural'")
    if terms is None:
        term_list = model_terms(len(fs), model)
    else:
        term_list = order_terms(parse_term(t, factors) for t in terms)
        model = "custom"
    return FitResult(response, fs, term_list, x, frame[response].to_numpy(dtype=float), model)
