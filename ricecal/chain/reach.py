"""Whether a chain's runs reach its target, and if not, how close they came and what stopped them.

A response surface is solved only inside its own region; a target outside everything the
simulator produced over the plausible ranges must be said plainly. Every group of runs at
equal parameters (any stage) gives one mean; the target is *bracketed* when some group means
lie on either side of it. Otherwise the closest group mean is the closest reachable value,
and the ascent factors that ended at their plausible limits name what limits it.

Group means scatter like the runs behind them. Given the pooled run-to-run SD, a group lies
*clearly* above (below) the target when its one-sided 95 % bound, mean -/+ t * sd / sqrt(n),
does; the target is *shown* to be bracketed only when groups lie clearly on both sides.
Means that bracket the target within their own scatter say only that the runs cannot tell.
A single run's mean is as noisy as one run, so the summary also names the closest set run
more than once (typically the verification), with the 95 % interval of its mean: the
closest value the runs actually establish.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

import pandas as pd
from scipy import stats

from ricecal.chain.scatter import pooled_sd_of, replicate_groups


def _describe(params: dict, values: pd.Series, varying: Sequence[str]) -> dict:
    return {"mean": float(values.mean()), "runs": int(len(values)),
            "at": {k: float(params[k]) for k in varying}}


def _half_width(runs: int, sd: float, dof: int, level: float = 0.95) -> float:
    """Half-width of a mean of ``runs`` runs at t quantile ``level`` (0.95: one-sided 95 %,
    0.975: two-sided); inf when sd is unknown."""
    if not (dof > 0 and math.isfinite(sd)):
        return math.inf
    return float(stats.t.ppf(level, dof)) * sd / math.sqrt(runs)


def _closest_replicated(groups: list[tuple[dict, pd.Series]], target: float, sd: float,
                        dof: int, varying: Sequence[str]) -> dict | None:
    """The set run at least twice whose mean lies closest to ``target``, with the two-sided
    95 % interval of its mean from the pooled ``sd``; None when no set was replicated."""
    replicated = [g for g in groups if len(g[1]) >= 2]
    if not replicated:
        return None
    params, values = min(replicated, key=lambda g: abs(float(g[1].mean()) - target))
    out = _describe(params, values, varying)
    half = _half_width(len(values), sd, dof, 0.975)
    out["ci95"] = [out["mean"] - half, out["mean"] + half]
    return out


def reach_summary(ledgers: Iterable[pd.DataFrame], parameters: Sequence[str], response: str,
                  target: float, *, censored: str | None = None,
                  limits: Mapping[str, tuple[float, float]] | None = None,
                  ascent_path: pd.DataFrame | None = None) -> dict:
    """Lowest, highest and closest group means, whether they bracket ``target`` (and whether
    beyond the pooled run-to-run scatter of the same groups), and the ascent factors whose
    path ended at a limit (``limits``: name -> (low, high))."""
    groups = replicate_groups(ledgers, parameters, response, censored)
    if not groups:
        return {"bracketed": False, "groups": 0}
    table = pd.DataFrame([p for p, _ in groups])
    varying = [c for c in table.columns if table[c].nunique(dropna=False) > 1]
    means = [float(v.mean()) for _, v in groups]
    low = min(range(len(groups)), key=means.__getitem__)
    high = max(range(len(groups)), key=means.__getitem__)
    close = min(range(len(groups)), key=lambda i: abs(means[i] - target))
    at_limit = []
    if ascent_path is not None and limits:
        for name, (lo, hi) in limits.items():
            column = f"{name}_nat"
            if column in ascent_path and len(ascent_path):
                last = float(ascent_path[column].iloc[-1])
                if min(abs(last - lo), abs(last - hi)) <= 1e-9 * max(1.0, abs(hi - lo)):
                    at_limit.append(name)
    sd, dof, _ = pooled_sd_of(groups)
    widths = [_half_width(len(v), sd, dof) for _, v in groups]
    above = sum(m - w > target for m, w in zip(means, widths, strict=True))
    below = sum(m + w < target for m, w in zip(means, widths, strict=True))
    return {
        "bracketed": bool(means[low] <= target <= means[high]),
        "clearly_above": int(above),
        "clearly_below": int(below),
        "shown_bracketed": bool(above and below),
        "groups": len(groups),
        "lowest": _describe(*groups[low], varying),
        "highest": _describe(*groups[high], varying),
        "closest": _describe(*groups[close], varying),
        "ascent_at_limits": at_limit,
        "closest_replicated": _closest_replicated(groups, target, sd, dof, varying),
    }


def _point(at: dict) -> str:
    """Parameter values as text, 4 significant digits: ``rr 0.1, mu 0.5``."""
    return ", ".join(f"{name} {value:.4g}" for name, value in at.items()) or "every run"


def _replicated_clause(reach: dict) -> str:
    """``; of the sets run more than once ...`` (empty for a record without one)."""
    best = reach.get("closest_replicated")
    if not best:
        return ""
    low, high = best["ci95"]
    interval = (f", 95 % interval {low:.4g}–{high:.4g}"
                if math.isfinite(low) and math.isfinite(high) else "")
    return (f"; of the sets run more than once the closest is {best['mean']:.4g} "
            f"({best['runs']} runs{interval}, at {_point(best['at'])})")


def reach_lines(reach: dict, response: str, target: float) -> list[str]:
    """The report's plain statement of whether the target was reached."""
    if not reach.get("groups"):
        return ["Reach: no run gave a response.", ""]
    if reach["bracketed"]:
        spread = (f"parameter-set means of {response} range from "
                  f"{reach['lowest']['mean']:.4g} to {reach['highest']['mean']:.4g} over "
                  f"{reach['groups']} sets")
        if "shown_bracketed" not in reach:  # a record written before the scatter test
            return [f"Reach: the runs bracket the target {target:.4g}: {spread}.", ""]
        if reach["shown_bracketed"]:
            return [f"Reach: the runs bracket the target {target:.4g}: {spread}; "
                    f"{reach['clearly_above']} set(s) lie above it and "
                    f"{reach['clearly_below']} below it beyond the run-to-run scatter.", ""]
        side = ("on either side of" if not (reach.get("clearly_above")
                                            or reach.get("clearly_below")) else
                "above" if not reach.get("clearly_above") else "below")
        return [f"**Reach not shown**: {spread}, but no set lies {side} the target "
                f"{target:.4g} beyond the run-to-run scatter (one-sided 95 %), so the runs "
                f"do not show that a plausible parameter set reaches it; the closest mean is "
                f"{reach['closest']['mean']:.4g} ({reach['closest']['runs']} run(s) at "
                f"{_point(reach['closest']['at'])}){_replicated_clause(reach)}.", ""]
    closest = reach["closest"]
    limited = (f"the ascent ended at the plausible limit of {', '.join(reach['ascent_at_limits'])}"
               if reach["ascent_at_limits"] else
               "no ascent factor reached its limit: the response stopped responding first")
    return [f"**The target {target:.4g} is out of reach** of the runs: the closest mean "
            f"{response} of {reach['groups']} parameter sets is {closest['mean']:.4g} "
            f"({closest['runs']} run(s) at {_point(closest['at'])})"
            f"{_replicated_clause(reach)}; "
            f"{limited}.", ""]
