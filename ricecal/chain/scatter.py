"""Run-to-run scatter of a chain: pooled from every group of runs at the same parameters.

Replicated runs (CCD centre points, refinement probes, verification runs) differ only in
their random seeds, so their spread is the simulator's own noise. Pooling the within-group
variances of all groups gives one standard deviation per run; from it follow the standard
error of the verification mean, the number of verification runs a tolerance would need, and
the chance that a verification of this many runs lands inside the tolerance even when the
calibration is exact (the mean of n runs is then normal about the target with SD sd / sqrt(n)).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass

import pandas as pd
from scipy import stats

from ricecal.plan import SEED_PARAMETERS


@dataclass(frozen=True)
class Scatter:
    """Pooled run-to-run scatter and what it means for the verification."""

    sd: float  # pooled standard deviation of one run
    df: int  # its degrees of freedom (runs minus groups)
    groups: int  # groups of replicated runs used
    se_verification: float  # standard error of the verification mean
    ci95_verification: tuple[float, float]  # 95 % interval of the verification mean
    runs_for_tolerance: int | None  # verification runs for a 95 % half-width <= tolerance
    pass_probability: float  # P(|mean of the runs - target| <= tolerance) at an exact calibration

    def to_dict(self) -> dict:
        return asdict(self)


def measured_runs(ledgers: Iterable[pd.DataFrame], response: str,
                  censored: str | None = None) -> pd.DataFrame:
    """Every run of ``ledgers`` once (by ``run_dir``) that has a numeric ``response``, less the
    runs whose ``censored`` column is 1 (their response is a convention, e.g. a jammed bed's
    90 degrees)."""
    frames = [f for f in ledgers if response in f and len(f)]
    if not frames:
        return pd.DataFrame()
    data = pd.concat(frames, ignore_index=True)
    data = data.drop_duplicates("run_dir") if "run_dir" in data else data
    data = data[pd.to_numeric(data[response], errors="coerce").notna()]
    if censored and censored in data:
        data = data[pd.to_numeric(data[censored], errors="coerce") != 1]
    return data.reset_index(drop=True)


def replicate_groups(ledgers: Iterable[pd.DataFrame], parameters: Sequence[str], response: str,
                     censored: str | None = None) -> list[tuple[dict, pd.Series]]:
    """Runs grouped by equal ``parameters``: (parameter values, responses) per group.

    Random-seed columns are ignored when grouping; the runs are :func:`measured_runs`.
    """
    data = measured_runs(ledgers, response, censored)
    keys = [p for p in parameters if p in data and p not in SEED_PARAMETERS]
    if not keys or data.empty:
        return []
    return [(dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True)),
             group[response].astype(float))
            for key, group in data.groupby(keys, dropna=False)]


def pooled_sd(ledgers: Iterable[pd.DataFrame], parameters: Sequence[str],
              response: str, censored: str | None = None) -> tuple[float, int, int]:
    """Pooled within-group SD of ``response`` over runs with equal ``parameters``.

    Groups as :func:`replicate_groups`. Returns (sd, degrees of freedom, groups), with sd
    nan when no parameter set was run twice.
    """
    return pooled_sd_of(replicate_groups(ledgers, parameters, response, censored))


def pooled_sd_of(groups: Iterable[tuple[dict, pd.Series]]) -> tuple[float, int, int]:
    """Pooled within-group SD of groups from :func:`replicate_groups`: (sd, df, groups)."""
    sum_sq, dof, replicated = 0.0, 0, 0
    for _, values in groups:
        if len(values) >= 2:
            sum_sq += float(((values - values.mean()) ** 2).sum())
            dof += len(values) - 1
            replicated += 1
    return (math.sqrt(sum_sq / dof) if dof else float("nan")), dof, replicated


def verification_scatter(sd: float, dof: int, groups: int, verification: Sequence[float],
                         target: float, tolerance: float) -> Scatter:
    """Standard error and 95 % interval of the verification mean, runs a tolerance needs, and
    the chance that this many runs pass the tolerance at an exact calibration."""
    n = len(verification)
    mean = sum(verification) / n
    if not dof or not math.isfinite(sd):
        return Scatter(sd, dof, groups, float("nan"), (float("nan"), float("nan")), None,
                       float("nan"))
    t = float(stats.t.ppf(0.975, dof))
    se = sd / math.sqrt(n)
    half = tolerance * abs(target)
    needed = max(1, math.ceil((t * sd / half) ** 2)) if half > 0 else None
    chance = float(2 * stats.norm.cdf(half / se) - 1) if se > 0 else 1.0
    return Scatter(sd, dof, groups, se, (mean - t * se, mean + t * se), needed, chance)
