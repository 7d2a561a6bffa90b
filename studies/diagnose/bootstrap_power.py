"""How often the gain's bootstrap interval lies below 1 (a claim), without the engine: the
diagnosis's distribution error measure and its bootstrap (``ricecal.diagnose.fit``,
``ricecal.diagnose.run.bootstrap_ratio``) against a normal bootstrap of the specimens; normal
specimens and runs at the strength-scatter case's SDs (journal.md). Three cases: the right
cause (the extension's spread is the measured one), no gain (the extension is the baseline)
and null data with a wide extension.

    .venv/bin/python studies/diagnose/bootstrap_power.py [CONDITIONS SPECIMENS [SEED]]
"""

from __future__ import annotations

import math
import sys

import numpy as np

from ricecal.diagnose.fit import Prediction, cv_error, squared_error
from ricecal.diagnose.measured import Condition
from ricecal.diagnose.run import bootstrap_ratio
from ricecal.diagnose.simulate import CellResult

TAU, MEAN, BASE_SD = 0.0058, 0.114, 0.0004  # noise, mean peak force, baseline SD (N)
BASE_RUNS, HOLDOUT_RUNS, SD_DOF, BOOT, TRIALS = 6, 64, 20, 300, 200


def one(rng, conditions: int, n: int, true_sd: float, after_sd: float,
        kind: str) -> tuple[float, float]:
    """One planting: (ratio, upper end of its 95 % bootstrap interval)."""
    conds, before, after = [], [], []
    for k in range(conditions):
        y = rng.normal(MEAN, true_sd, n) + rng.normal(0, TAU, n)
        conds.append(Condition({"v": k}, n, y.mean(), y.std(ddof=1), tuple(y)))
        bv, av = rng.normal(MEAN, BASE_SD, BASE_RUNS), rng.normal(MEAN, after_sd, HOLDOUT_RUNS)
        before.append((bv, Prediction.of(bv.mean(), BASE_SD, BASE_RUNS, SD_DOF, TAU)))
        after.append((av, Prediction.of(av.mean(), after_sd, HOLDOUT_RUNS, SD_DOF, TAU)))

    def error(cs, pairs, resample=False):
        out = []
        for c, (runs, p) in zip(cs, pairs, strict=True):
            if resample:
                p = Prediction(rng.choice(runs, len(runs)).mean(), p.sd, p.mean_var, p.sd_var)
            out.append(squared_error("distribution", c, p))
        return cv_error(out)

    b0, a0 = error(conds, before), error(conds, after)
    if kind == "specimens":  # the diagnosis's own bootstrap
        cells = [(CellResult(v, []), p) for v, p in before], [(CellResult(v, []), p)
                                                             for v, p in after]
        ratios = [bootstrap_ratio(rng, conds, "distribution", *cells) for _ in range(BOOT)]
        ratios = [r for r in ratios if math.isfinite(r)]
    else:  # the alternative: specimens drawn from the fitted normal
        ratios = []
        for _ in range(BOOT):
            boot = []
            for c in conds:
                d = rng.normal(c.mean, c.sd, n)
                boot.append(Condition(c.values, n, d.mean(), d.std(ddof=1), tuple(d)))
            a, b = error(boot, after, True), error(boot, before, True)
            if b > 0:
                ratios.append(a / b)
    return (a0 / b0 if b0 > 0 else math.nan), float(np.percentile(ratios, 97.5))


def main(conditions: int = 4, n: int = 10, seed: int = 1) -> None:
    rng = np.random.default_rng(seed)
    cases = [("right cause", 0.033, 0.033), ("no gain (extension = baseline)", 0.033, BASE_SD),
             ("null data, wide extension", BASE_SD, 0.033)]
    for label, true_sd, after_sd in cases:
        for kind in ("specimens", "normal"):
            res = [one(rng, conditions, n, true_sd, after_sd, kind) for _ in range(TRIALS)]
            ratio, high = np.array(res).T
            print(f"{conditions} x {n}  {label:32s} bootstrap of {kind:9s}: claim rate "
                  f"{np.mean((high < 1) & (ratio < 1)):.3f}, median upper {np.median(high):.2f}")


if __name__ == "__main__":
    main(*[int(a) for a in sys.argv[1:]])
