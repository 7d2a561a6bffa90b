"""``ricecal diagnose``: simulate the baseline, test the residuals, rank the catalog's causes,
extend the model with the leading one and measure the gain on held-out conditions.

1. The baseline at every measured condition, ``replicates`` runs each.
2. Residual tests (:mod:`ricecal.diagnose.residuals`); nothing beyond noise: the null answer.
3. Every candidate's signature from probe runs (:class:`ricecal.diagnose.fit.Emulator`);
   ranked by its emulated leave-one-condition-out error over the baseline's (lower: better).
   Candidates that fit about as well and whose signatures move the means alike across these
   conditions are confounded.
4. The leading candidate: fitted on all conditions, real runs there; the emulator gains that
   level and is fitted again without each condition in turn; real runs at each held-out
   condition with its fold's value give the held-out error after. The ratio's interval comes
   from a bootstrap of the specimens and of the runs' replicates (the fitted values held);
   the cause is claimed only if the whole interval lies below 1.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy import stats

from ricecal.diagnose.catalog import Cause, applicable
from ricecal.diagnose.fit import (
    Emulator,
    Prediction,
    baseline_error,
    cross_validated,
    cv_error,
    fit_theta,
    squared_error,
)
from ricecal.diagnose.measured import Condition, read_measured
from ricecal.diagnose.residuals import Residuals, residual_tests
from ricecal.diagnose.simulate import Cell, CellResult, Simulator, cells_for
from ricecal.diagnose.spec import DiagnoseSpec, baseline_values
from ricecal.errors import RicecalError
from ricecal.physical import make_named_test
from ricecal.physical.base import Value

BOOTSTRAP = 400
MAX_HOLDOUT_RUNS = 64
CONFOUND_CORRELATION = 0.95


@dataclass
class Candidate:
    """One cause's probe runs, emulator and emulated held-out error."""

    cause: Cause
    values: list[Value]  # baseline value, then the probe levels
    cells: dict[Cell, CellResult]
    emulator: Emulator
    cv: float = math.nan
    theta: float = math.nan

    def value_at(self, theta: float) -> Value:
        """The parameter value at emulator position ``theta`` (a discrete cause: its word)."""
        if self.cause.discrete:
            return self.values[int(round(theta))]
        return float(f"{theta:.4g}")

    def params(self, theta: float, baseline: dict[str, Value]) -> dict[str, Value]:
        out = {self.cause.parameter: self.value_at(theta)}
        out.update({name: baseline[name] for name in self.cause.companions if name in baseline})
        return out


@dataclass
class Extension:
    """The leading candidate's real-run measurement."""

    candidate: Candidate
    theta_all: float
    fold_thetas: list[float]
    fold_cells: list[CellResult]
    full_cells: list[CellResult]
    before: float
    after: float
    errors_before: list[float]
    errors_after: list[float]
    ci95: tuple[float, float]
    claimed: bool


@dataclass
class Outcome:
    """Everything the outputs are written from."""

    spec: DiagnoseSpec
    conditions: list[Condition]
    baseline: dict[str, Value]
    baseline_source: str
    baseline_cells: list[CellResult]
    residuals: Residuals
    measure: str
    tau: float  # the instrument noise added to every prediction (the known or largest one)
    candidates: list[Candidate] = field(default_factory=list)
    confounded: list[tuple[str, str, str]] = field(default_factory=list)  # a, b, telling run
    extension: Extension | None = None
    runs: int = 0
    wall_s: float = 0.0
    engine_cpu_s: float = 0.0
    replicates: int = 0
    dropped: list[dict] = field(default_factory=list)


def _level_positions(cause: Cause, values: list[Value]) -> np.ndarray:
    if cause.discrete:
        return np.arange(len(values), dtype=float)
    return np.array([float(v) for v in values])


def build_emulator(cause: Cause, values: list[Value], keys: list[tuple[float, ...]],
                   cells: dict[Cell, CellResult],
                   cell_of: Callable[[tuple[float, ...], Value], Cell]) -> Emulator:
    """Means per (condition, level) and pooled SDs per level from the cells."""
    positions = _level_positions(cause, values)
    order = np.argsort(positions)
    means = np.empty((len(keys), len(values)))
    counts = np.empty((len(keys), len(values)))
    sds = np.empty(len(values))
    for j, value in enumerate(values):
        squares, dof = 0.0, 0
        for c, key in enumerate(keys):
            result = cells[cell_of(key, value)]
            means[c, j], counts[c, j] = result.mean, len(result.values)
            if len(result.values) > 1:
                squares += float(((result.values - result.mean) ** 2).sum())
                dof += len(result.values) - 1
        sds[j] = math.sqrt(squares / dof) if dof else 0.0
    return Emulator(positions[order], means[:, order], sds[order], counts[:, order],
                    cause.discrete, float(positions[0]))


def bootstrap_ratio(rng: np.random.Generator, conditions: list[Condition], measure: str,
                     before: list[tuple[CellResult, Prediction]],
                     after: list[tuple[CellResult, Prediction]]) -> float:
    """One bootstrap replicate of after / before: the specimens and the runs' replicates
    resampled, the predicted spreads held."""
    boot = []
    for cond in conditions:
        if cond.samples:
            draw = rng.choice(np.array(cond.samples), size=cond.n, replace=True)
        else:
            spread = cond.sd if math.isfinite(cond.sd) else 0.0
            draw = rng.normal(cond.mean, spread, size=cond.n)
        boot.append(Condition(cond.values, cond.n, float(draw.mean()),
                              float(draw.std(ddof=1)) if cond.n > 1 else math.nan,
                              tuple(draw.tolist())))

    def resampled(cell: CellResult, pred: Prediction) -> Prediction:
        mean = float(rng.choice(cell.values, size=len(cell.values), replace=True).mean())
        return Prediction(mean, pred.sd, pred.mean_var, pred.sd_var)

    b = cv_error([squared_error(measure, c, resampled(*p)) for c, p in zip(boot, before,
                                                                            strict=True)])
    a = cv_error([squared_error(measure, c, resampled(*p)) for c, p in zip(boot, after,
                                                                            strict=True)])
    return a / b if b > 0 else math.nan


def holdout_runs(conditions: list[Condition], predicted_sds: list[float],
                 replicates: int) -> int:
    """Runs per held-out condition: at least twice the replicates, and enough that the
    held-out prediction's mean is known four times as precisely (in variance) as the
    measured mean it is compared with, ``sigma^2 / r <= s^2 / (4 n)`` at every condition
    (``sigma`` the fitted cause's simulated SD there, ``s`` the measured one); at most
    ``MAX_HOLDOUT_RUNS``. A cause whose runs scatter as much as the specimens needs about
    ``4 n`` runs."""
    need = 2 * replicates
    for cond, sigma in zip(conditions, predicted_sds, strict=True):
        s = cond.sd if math.isfinite(cond.sd) and cond.sd > 0 else sigma
        if s > 0:
            need = max(need, math.ceil(4 * cond.n * sigma * sigma / (s * s)))
    return min(need, MAX_HOLDOUT_RUNS)


def _telling_condition(a: Candidate, b: Candidate, outcome: Outcome, parameters) -> str:
    """Where two confounded candidates' fitted predictions part most: each one's deviation from
    the baseline, extrapolated linearly in a condition column to the ends of its range."""
    best = ("", -1.0)
    for column in outcome.spec.conditions:
        x = np.array([c.values[column] for c in outcome.conditions])
        if np.ptp(x) == 0:
            continue
        base = np.array([r.mean for r in outcome.baseline_cells])
        dev = {}
        for cand in (a, b):
            pred = np.array([cand.emulator.mean(c, cand.theta) for c in range(len(x))])
            dev[cand.cause.name] = np.polyfit(x, pred - base, 1)
        p = parameters[column]
        for end in (p.low, p.high):
            if end is None:
                continue
            gap = abs(np.polyval(dev[a.cause.name], end) - np.polyval(dev[b.cause.name], end))
            if gap > best[1]:
                best = (f"{column} = {end:g}", float(gap))
    return best[0]


def diagnose(spec: DiagnoseSpec, spec_dir: Path, out_dir: Path, *, quick: bool = False,
             workers: int | None = None, scheduler: str | None = None,
             progress: bool = False, notify: Callable[[str], None] = print) -> Outcome:
    """Run a whole diagnosis (module text); the outputs are written by the caller."""
    start = time.perf_counter()
    test = make_named_test(spec.test)
    parameters = test.parameters()
    baseline, source = baseline_values(spec, spec_dir)
    if quick:
        baseline = {**baseline, **spec.quick}
    for name in baseline:
        if name not in parameters:
            raise RicecalError(f"baseline.{name}: not a parameter of test {spec.test!r}")
        if name in spec.conditions:
            raise RicecalError(f"baseline.{name}: is a condition column; leave it out")
    candidates = applicable(spec.test, [str(c) for c in spec.candidates]
                            if spec.candidates else None)
    conditions = read_measured((spec_dir / spec.measured).resolve(), spec.response,
                               list(spec.conditions), parameters, spec.test)
    full = {n: p.default for n, p in parameters.items()} | baseline
    levels = {c.name: c.probe_levels(full, quick) for c in candidates}  # refuses early
    replicates = max(2, spec.replicates // 2) if quick else spec.replicates
    sim = Simulator(test, baseline, list(spec.conditions), spec.response, out_dir, spec.run,
                    workers, scheduler, progress)
    keys = [c.key for c in conditions]
    base_cells = cells_for(keys)
    notify(f"baseline: {len(keys)} conditions x {replicates} runs")
    base = sim.run("baseline", base_cells, replicates)
    noise = spec.noise(float(np.mean([c.mean for c in conditions])))
    residuals = residual_tests(conditions, [base[c] for c in base_cells], spec.conditions,
                               noise, spec.alpha)
    measure = "distribution" if residuals.spread_found else "mean"
    outcome = Outcome(spec, conditions, baseline, source, [base[c] for c in base_cells],
                      residuals, measure, noise[1], replicates=replicates)
    if residuals.discrepancy:
        _rank(outcome, sim, candidates, levels, full, keys, base, replicates, notify)
        _extend(outcome, sim, keys, replicates, notify)
    outcome.runs = sim.runs
    outcome.engine_cpu_s = sim.engine_cpu_s
    outcome.dropped = sim.dropped
    outcome.wall_s = time.perf_counter() - start
    return outcome


def _rank(outcome: Outcome, sim: Simulator, candidates: list[Cause],
          levels: dict[str, list[Value]], full: dict[str, Value], keys: list[tuple[float, ...]],
          base: dict[Cell, CellResult], replicates: int, notify: Callable[[str], None]) -> None:
    tau = outcome.tau
    for cause in candidates:
        values = [full[cause.parameter], *levels[cause.name]]  # the baseline first

        def cell_of(key: tuple[float, ...], value: Value, cause: Cause = cause) -> Cell:
            if value == full[cause.parameter]:
                return Cell(tuple(key))
            params = {cause.parameter: value}
            params.update({n: full[n] for n in cause.companions})
            return cells_for([key], params)[0]

        probe = [cell_of(k, v) for v in values[1:] for k in keys]
        notify(f"signature of {cause.name}: {cause.parameter} at "
               f"{', '.join(map(str, values[1:]))} x {len(keys)} conditions x {replicates} runs")
        cells = {**base, **sim.run(f"probe_{cause.name}", probe, replicates)}
        emulator = build_emulator(cause, values, keys, cells, cell_of)
        candidate = Candidate(cause, values, cells, emulator)
        candidate.cv = cross_validated(emulator, outcome.conditions,
                                       outcome.residuals.measured_var, tau, outcome.measure)[0]
        candidate.theta = fit_theta(emulator, outcome.conditions,
                                    list(range(len(keys))), outcome.residuals.measured_var, tau)
        outcome.candidates.append(candidate)
    before = baseline_error(outcome.candidates[0].emulator, outcome.conditions, tau,
                            outcome.measure)[0]
    outcome.candidates.sort(key=lambda c: c.cv)
    _confounded(outcome, before)


def _confounded(outcome: Outcome, before: float) -> None:
    """Pairs of candidates that fit about as well (within half of the best one's gain), whose
    fitted mean shifts over the conditions correlate at CONFOUND_CORRELATION or more, and
    whose fitted predictions the data cannot tell apart: the chi-square of their differences
    over the conditions (each against the measured mean's and both simulated means' sampling
    variances) below its 95 % point."""
    test = make_named_test(outcome.spec.test)
    base = np.array([r.mean for r in outcome.baseline_cells])
    best = outcome.candidates[0].cv
    close = [c for c in outcome.candidates if c.cv <= best + 0.5 * max(before - best, 0.0)]
    for i, a in enumerate(close):
        for b in close[i + 1:]:
            shift = [np.array([c.emulator.mean(k, c.theta) for k in range(len(base))]) - base
                     for c in (a, b)]
            if min(np.ptp(s) for s in shift) == 0 or len(base) < 3:
                continue
            r = float(np.corrcoef(shift[0], shift[1])[0, 1])
            if abs(r) >= CONFOUND_CORRELATION and not _told_apart(a, b, outcome):
                outcome.confounded.append((a.cause.name, b.cause.name,
                                           _telling_condition(a, b, outcome, test.parameters())))


def _told_apart(a: Candidate, b: Candidate, outcome: Outcome) -> bool:
    """Whether the two fitted candidates' predicted means differ beyond sampling noise."""
    chi2 = 0.0
    for k, condition in enumerate(outcome.conditions):
        pa, pb = (c.emulator.predict(k, c.theta, outcome.tau) for c in (a, b))
        sd = condition.sd if math.isfinite(condition.sd) else pa.sd
        var = sd * sd / condition.n + pa.mean_var + pb.mean_var
        if var > 0:
            chi2 += (pa.mean - pb.mean) ** 2 / var
    return chi2 > float(stats.chi2.ppf(0.95, len(outcome.conditions)))


def _extend(outcome: Outcome, sim: Simulator, keys: list[tuple[float, ...]], replicates: int,
            notify: Callable[[str], None]) -> None:
    tau = outcome.tau
    lead = outcome.candidates[0]
    cause = lead.cause
    full = {n: p.default for n, p in make_named_test(outcome.spec.test).parameters().items()} | \
        outcome.baseline
    theta = lead.theta
    emulator = lead.emulator
    if cause.discrete:
        full_cells = [lead.cells[cells_for([k], lead.params(theta, full))[0]
                                 if theta else Cell(tuple(k))] for k in keys]
    else:
        params = lead.params(theta, full)
        notify(f"extension: {cause.name} {cause.parameter} {params[cause.parameter]} at every "
               f"condition x {replicates} runs")
        full_run = sim.run(f"extend_{cause.name}", cells_for(keys, params), replicates)
        full_cells = [full_run[c] for c in cells_for(keys, params)]
        position = float(params[cause.parameter])
        if not np.any(np.isclose(emulator.levels, position, rtol=1e-3, atol=1e-12)):
            j = int(np.searchsorted(emulator.levels, position))
            pooled = [r.values - r.mean for r in full_cells if len(r.values) > 1]
            dof = sum(len(v) - 1 for v in pooled)
            sd = math.sqrt(sum(float((v**2).sum()) for v in pooled) / dof) if dof else 0.0
            emulator = Emulator(np.insert(emulator.levels, j, position),
                                np.insert(emulator.means, j, [r.mean for r in full_cells],
                                          axis=1),
                                np.insert(emulator.sds, j, sd),
                                np.insert(emulator.counts, j, [len(r.values) for r in full_cells],
                                          axis=1), emulator.discrete, emulator.base)
    _, _, thetas = cross_validated(emulator, outcome.conditions, outcome.residuals.measured_var,
                                   tau, outcome.measure)
    fold_cells = []
    for h, key in enumerate(keys):
        params = lead.params(thetas[h], full)
        cell = cells_for([key], params)[0]
        if cause.discrete and thetas[h] == 0:
            cell = Cell(tuple(key))
        fold_cells.append(cell)
    known = {**lead.cells}
    missing = [c for c in fold_cells if c not in known]
    if missing:
        count = holdout_runs(outcome.conditions, [emulator.sd(t) for t in thetas], replicates)
        notify(f"held-out runs: {len(missing)} conditions x {count} runs")
        known.update(sim.run(f"holdout_{cause.name}", missing, count))
    folds = [known[c] for c in fold_cells]
    theta0 = emulator.base
    before_pairs = [(r, Prediction.of(r.mean, emulator.sd(theta0), len(r.values),
                                      emulator.sd_dof(theta0), tau))
                    for r in outcome.baseline_cells]
    after_pairs = [(r, Prediction.of(r.mean, emulator.sd(t), len(r.values),
                                     emulator.sd_dof(t), tau))
                   for r, t in zip(folds, thetas, strict=True)]
    errors_before = [squared_error(outcome.measure, c, p)
                     for c, (_, p) in zip(outcome.conditions, before_pairs, strict=True)]
    errors_after = [squared_error(outcome.measure, c, p)
                    for c, (_, p) in zip(outcome.conditions, after_pairs, strict=True)]
    before, after = cv_error(errors_before), cv_error(errors_after)
    rng = np.random.default_rng(20261220)
    ratios = np.array([bootstrap_ratio(rng, outcome.conditions, outcome.measure,
                                        before_pairs, after_pairs) for _ in range(BOOTSTRAP)])
    ratios = ratios[np.isfinite(ratios)]
    low, high = (np.percentile(ratios, [2.5, 97.5]).tolist() if len(ratios)
                 else [math.nan, math.nan])
    claimed = bool(before > 0 and after < before and high < 1.0)
    outcome.extension = Extension(lead, theta, thetas, folds, full_cells, before, after,
                                  errors_before, errors_after, (low, high), claimed)
