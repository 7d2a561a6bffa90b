"""Plain-text reports of fits, in the layout of Design-Expert's (and the paper's) ANOVA."""

from __future__ import annotations

import math

from ricecal.rsm.model import FitResult


def _num(v: float) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if v == 0:
        return "0"
    if abs(v) >= 1e4 or abs(v) < 1e-3:
        return f"{v:.4g}" if abs(v) >= 1e4 else f"{v:.3e}"
    return f"{v:.4g}" if abs(v) < 1 else f"{v:.2f}" if abs(v) < 1000 else f"{v:.1f}"


def _p(p: float) -> str:
    if p is None or math.isnan(p):
        return ""
    text = "< 0.0001" if p < 1e-4 else f"{p:.4f}"
    return text + (" **" if p <= 0.01 else " *" if p <= 0.05 else "")


def anova_text(fit: FitResult, title: str | None = None) -> str:
    """ANOVA table, fit statistics and the equations in coded and natural units."""
    lines = [title or f"ANOVA for {fit.model} model of {fit.response} (partial sums of squares)"]
    head = f"{'Source':<14}{'Sum of squares':>16}{'df':>5}{'Mean square':>14}{'F-value':>11}"
    lines += [head + f"{'p-value':>14}", "-" * (len(head) + 14)]
    for source, row in fit.anova.iterrows():
        lines.append(f"{source:<14}{_num(row.ss):>16}{int(row.df):>5}{_num(row.ms):>14}"
                     f"{_num(row.F):>11}{_p(row.p):>14}")
    lines.append("* p <= 0.05, ** p <= 0.01")
    lines.append("")
    stats = [("Std. Dev.", math.sqrt(fit.mse) if fit.mse == fit.mse else math.nan),
             ("Mean", float(fit.y.mean())), ("C.V. %", fit.cv_percent), ("R-squared", fit.r2),
             ("Adj R-squared", fit.r2_adj), ("Pred R-squared", fit.r2_pred),
             ("Adeq Precision", fit.adeq_precision), ("PRESS", fit.press)]
    lines += [f"{name:<16}{v:.4f}" for name, v in stats]
    for label, coefs in (("coded", fit.coef_coded), ("natural", fit.coef_natural)):
        parts = [f"{coefs['Intercept']:.6g}"]
        for term, c in coefs.items():
            if term != "Intercept":
                parts.append(f"{'-' if c < 0 else '+'} {abs(c):.6g} {term}")
        lines.append(f"{fit.response} ({label}) = " + " ".join(parts))
    if fit.removed:
        lines.append("removed: " + ", ".join(fit.removed))
    return "\n".join(lines)
