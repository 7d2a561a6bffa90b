"""PNG plots of fitted response surfaces (matplotlib, Agg backend).

Each function takes a :class:`~ricecal.rsm.model.FitResult` and an output path and returns the
path written. Axes are in natural units (those of the fit's ranges).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402

from ricecal.errors import RicecalError  # noqa: E402
from ricecal.rsm.model import FitResult  # noqa: E402
from ricecal.rsm.terms import columns  # noqa: E402


def _pair(fit: FitResult, pair: Sequence[str] | None) -> tuple[int, int]:
    names = fit.names
    if len(names) < 2:
        raise RicecalError("plot: a surface needs at least two factors")
    if pair is None:
        main = [i for i, t in enumerate(fit.terms) if sum(t) == 1 and max(t) == 1]
        ranked = sorted(main, key=lambda i: -fit.partial_ss[i])
        idx = sorted(int(np.argmax(fit.terms[i])) for i in ranked[:2])
        if len(idx) < 2:
            idx = [0, 1]
        return idx[0], idx[1]
    try:
        return names.index(pair[0]), names.index(pair[1])
    except ValueError as exc:
        raise RicecalError(f"plot: factors {list(pair)} not among {names}") from exc


def _grid(fit: FitResult, i: int, j: int, n: int = 60, extent: float | None = None):
    lim = extent or max(1.0, float(np.abs(fit.x[:, [i, j]]).max()))
    u = np.linspace(-lim, lim, n)
    gi, gj = np.meshgrid(u, u)
    x = np.zeros((n * n, len(fit.factors)))
    x[:, i], x[:, j] = gi.ravel(), gj.ravel()
    z = fit.predict_coded(x).reshape(n, n)
    fi, fj = fit.factors[i], fit.factors[j]
    return fi.to_natural(gi), fj.to_natural(gj), z


def _save(fig, path: Path | str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path


def surface(fit: FitResult, path: Path | str, pair: Sequence[str] | None = None) -> Path:
    """3-D response surface and its contours with the design points (other factors at 0)."""
    i, j = _pair(fit, pair)
    gx, gy, z = _grid(fit, i, j)
    fi, fj = fit.factors[i], fit.factors[j]
    fig = plt.figure(figsize=(11, 4.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot_surface(gx, gy, z, cmap="viridis", alpha=0.85, linewidth=0)
    on = np.all(np.delete(fit.x, [i, j], axis=1) == 0, axis=1) if fit.x.shape[1] > 2 else (
        np.ones(fit.n, bool))
    ax.scatter(fi.to_natural(fit.x[on, i]), fj.to_natural(fit.x[on, j]), fit.y[on], color="r")
    ax.set_xlabel(fi.name)
    ax.set_ylabel(fj.name)
    ax.set_zlabel(fit.response)
    ax2 = fig.add_subplot(1, 2, 2)
    _contours(ax2, fit, i, j, gx, gy, z)
    fig.suptitle(f"{fit.response}: response surface")
    return _save(fig, path)


def _contours(ax, fit: FitResult, i: int, j: int, gx, gy, z) -> None:
    cs = ax.contour(gx, gy, z, levels=12, cmap="viridis")
    ax.clabel(cs, fontsize=7)
    fi, fj = fit.factors[i], fit.factors[j]
    ax.plot(fi.to_natural(fit.x[:, i]), fj.to_natural(fit.x[:, j]), "ro", ms=4,
            label="design points")
    ax.set_xlabel(fi.name)
    ax.set_ylabel(fj.name)
    ax.legend(loc="best", fontsize=7)


def contour(fit: FitResult, path: Path | str, pair: Sequence[str] | None = None) -> Path:
    """Contour plot with the design points (other factors at their centre)."""
    i, j = _pair(fit, pair)
    gx, gy, z = _grid(fit, i, j)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    _contours(ax, fit, i, j, gx, gy, z)
    ax.set_title(f"{fit.response}")
    return _save(fig, path)


def t_values(fit: FitResult) -> np.ndarray:
    """Standardised effects: coefficient / standard error, one per term."""
    design = columns(fit.x, fit.terms)
    cov = np.linalg.inv(design.T @ design) * fit.mse
    return fit.params[1:] / np.sqrt(np.diag(cov)[1:])


def pareto(fit: FitResult, path: Path | str, alpha: float = 0.05) -> Path:
    """Pareto chart of |t| of every term with the t limit and the Bonferroni limit."""
    t = t_values(fit)
    order = np.argsort(-np.abs(t))
    fig, ax = plt.subplots(figsize=(6, 0.35 * len(t) + 1.5))
    names = [fit.term_names[k] for k in order]
    ax.barh(names[::-1], np.abs(t[order])[::-1],
            color=["tab:orange" if v > 0 else "tab:blue" for v in t[order]][::-1])
    df = fit.residual_df
    ax.axvline(stats.t.ppf(1 - alpha / 2, df), color="k", ls="--", label=f"t limit ({alpha})")
    ax.axvline(stats.t.ppf(1 - alpha / (2 * len(t)), df), color="r", ls=":",
               label="Bonferroni limit")
    ax.set_xlabel("|t| (standardised effect); orange positive, blue negative")
    ax.legend(fontsize=7)
    ax.set_title(f"{fit.response}: Pareto chart")
    return _save(fig, path)


def predicted_vs_actual(fit: FitResult, path: Path | str) -> Path:
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(fit.y, fit.fitted, "o")
    lo, hi = min(fit.y.min(), fit.fitted.min()), max(fit.y.max(), fit.fitted.max())
    ax.plot([lo, hi], [lo, hi], "k-", lw=1)
    ax.set_xlabel(f"actual {fit.response}")
    ax.set_ylabel(f"predicted {fit.response}")
    ax.set_title(f"R² = {fit.r2:.4f}")
    return _save(fig, path)


def studentized_residuals(fit: FitResult) -> np.ndarray:
    """Externally studentised residuals (what Design-Expert plots by default)."""
    p = len(fit.terms) + 1
    with np.errstate(divide="ignore", invalid="ignore"):
        r = fit.residuals / np.sqrt(fit.mse * (1 - fit.leverage))
        return r * np.sqrt((fit.n - p - 1) / (fit.n - p - r**2))


def residuals(fit: FitResult, path: Path | str) -> Path:
    """Normal probability plot, residuals vs predicted, vs run, and a histogram."""
    r = studentized_residuals(fit)
    fig, axes = plt.subplots(2, 2, figsize=(9, 7))
    osm, osr = stats.probplot(r[np.isfinite(r)], dist="norm", fit=False)
    axes[0, 0].plot(osr, osm, "o")
    axes[0, 0].set_xlabel("externally studentised residual")
    axes[0, 0].set_ylabel("normal quantile")
    axes[0, 1].plot(fit.fitted, r, "o")
    axes[1, 0].plot(np.arange(1, fit.n + 1), r, "o-")
    for ax, label in ((axes[0, 1], "predicted"), (axes[1, 0], "run")):
        limit = stats.t.ppf(1 - 0.05 / (2 * fit.n), max(fit.residual_df - 1, 1))
        for s in (-1, 1):
            ax.axhline(s * limit, color="r", ls=":")
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("studentised residual")
    axes[1, 1].hist(r[np.isfinite(r)], bins=max(5, int(math.sqrt(fit.n))))
    axes[1, 1].set_xlabel("studentised residual")
    fig.suptitle(f"{fit.response}: residual diagnostics")
    fig.tight_layout()
    return _save(fig, path)


def solution_plot(fit: FitResult, solution, path: Path | str) -> Path:
    """Contours with the target set and the picked point (first two factors of the solution)."""
    i, j = _pair(fit, solution.factors[:2])
    gx, gy, z = _grid(fit, i, j)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    _contours(ax, fit, i, j, gx, gy, z)
    if solution.iso_natural.size:
        ax.plot(solution.iso_natural[:, i], solution.iso_natural[:, j], "k.", ms=1.5,
                label="target set")
    ax.plot(solution.point_natural[i], solution.point_natural[j], "k*", ms=12, label="picked")
    ax.legend(fontsize=7)
    ax.set_title(f"{fit.response}: {solution.rule}", fontsize=8)
    return _save(fig, path)


def all_plots(fit: FitResult, folder: Path | str) -> list[Path]:
    """Every plot that applies to ``fit``, written as ``<response>_<kind>.png``."""
    folder = Path(folder)
    out = [pareto(fit, folder / f"{fit.response}_pareto.png"),
           predicted_vs_actual(fit, folder / f"{fit.response}_pred_vs_actual.png"),
           residuals(fit, folder / f"{fit.response}_residuals.png")]
    if len(fit.factors) >= 2:
        out.append(surface(fit, folder / f"{fit.response}_surface.png"))
    return out
