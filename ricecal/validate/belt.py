"""The belt test's validation (``ricecal validate``): every belt speed with replicates, the
damage and fill rates per speed with their intervals, the trend with speed, a Fig. 9-like
plot, a rendered frame of the filling and ``report.md``.

The calibrated parameters come from the calibration chains' records when they exist
(``results/friction/calibration.json``, ``results/bond/<case>/calibration.json``), else the
shipped calibrated defaults (the belt test's parameter defaults); a value the spec fixes wins
over both. ``validation.json`` says where each came from (``parameters_from``).

Intervals (docs/belt.md, "Validation"): per speed, the damage rate is the mean of the
replicates' rates; its 95 % interval ``damage_rate_ci95`` is the envelope of two intervals:
Student's t over the replicates (the run-to-run scatter) and Wilson's score interval of the
pooled counts (damaged seeds of all seeds with a bud; it stays honest when every replicate
counts zero). The fill rate is the pooled share of the holes that left the box holding a seed,
with its Wilson interval.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from ricecal.errors import RicecalError

#: Calibration records read, per belt parameter group: (relative path, what maps to what).
FRICTION_KEYS = ("mu_seed_seed", "rr_seed_seed", "e_seed_seed", "mu_seed_wall", "rr_seed_wall",
                 "e_seed_wall")
BOND_KEYS = ("sn", "st", "sigma_c", "tau_c")
BOND_CASES = {"broken_breast": "broken_breast", "bud": "bud"}
MEASURED_COLUMNS = ("belt_speed", "damage_rate")
Z95 = 1.959963984540054


def _read_json(path: Path) -> dict:
    from ricecal.userfile import SPEC_MAX_BYTES, read_text

    text = read_text(path, 16 * SPEC_MAX_BYTES, "calibration record")
    try:
        data = json.loads(text)
    except ValueError as error:
        raise RicecalError(f"{path}: not a readable calibration record ({error})") from None
    if not isinstance(data, dict) or not isinstance(data.get("calibrated"), dict):
        raise RicecalError(f"{path}: a calibration record needs a 'calibrated' mapping")
    return data


def _number(path: Path, key: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise RicecalError(f"{path}: calibrated.{key}: expected a finite number, got {value!r}")
    return float(value)


def calibrated_parameters(results: Path, fixed: Mapping[str, object]) -> tuple[dict, dict]:
    """The calibrated belt parameters and where each group came from.

    ``results`` is the folder of the calibration chains (``results/``); ``fixed`` the spec's
    own values, which win. Returns (values to fix, ``parameters_from``).
    """
    from ricecal.physical.belt import PARAMETERS, SHIPPED_BONDS
    from ricecal.render import check_value

    values: dict[str, float] = {}
    sources: dict[str, dict] = {}

    def take(group: str, path: Path, mapping: dict[str, str], defaults: dict[str, float]):
        if path.is_file():
            record = _read_json(path)
            got = {}
            for key, name in mapping.items():
                if key in record["calibrated"]:
                    got[name] = _number(path, key, record["calibrated"][key])
                    try:
                        check_value(name, got[name], PARAMETERS[name])
                    except RicecalError as error:
                        raise RicecalError(f"{path}: calibrated.{key}: {error}") from None
            values.update(got)
            sources[group] = {"source": str(path), "values": got,
                              "quick": bool(record.get("quick", False))}
        else:
            sources[group] = {"source": "shipped calibrated defaults (README, docs/belt.md)",
                              "values": defaults, "quick": False}

    friction_defaults = {k: float(PARAMETERS[k].default) for k in ("mu_seed_seed",
                                                                    "rr_seed_seed")}
    take("friction", results / "friction" / "calibration.json",
         {k: k for k in FRICTION_KEYS}, friction_defaults)
    for case, group in BOND_CASES.items():
        take(f"bond_{group}", results / "bond" / case / "calibration.json",
             {k: f"{k}_{group}" for k in BOND_KEYS},
             {f"{k}_{group}": v for k, v in SHIPPED_BONDS[group].items()})
    overridden = sorted(set(values) & set(fixed))
    for name in overridden:
        del values[name]
    sources["spec_fixed"] = {k: fixed[k] for k in sorted(fixed)}
    sources["overridden_by_spec"] = overridden
    return values, sources


def read_measured(path: Path, speeds: list[float]) -> pd.DataFrame:
    """The measured damage rates: columns ``belt_speed`` (m/s, one of the simulated speeds),
    ``damage_rate`` (a fraction, 0-1) and optionally ``n_seeds`` (seeds counted per speed)."""
    from ricecal.userfile import read_csv

    table = read_csv(path, "measured CSV")
    missing = [c for c in MEASURED_COLUMNS if c not in table.columns]
    if missing:
        raise RicecalError(f"{path}: measured CSV needs columns belt_speed, damage_rate "
                           f"(missing: {', '.join(missing)})")
    unknown = sorted(set(table.columns) - {*MEASURED_COLUMNS, "n_seeds"})
    if unknown:
        raise RicecalError(f"{path}: unknown column(s) {', '.join(map(str, unknown))} "
                           "(expected belt_speed, damage_rate, n_seeds)")
    if table.empty:
        raise RicecalError(f"{path}: measured CSV has no rows")
    for column in table.columns:
        values = pd.to_numeric(table[column], errors="coerce")
        bad = np.flatnonzero(~np.isfinite(values.to_numpy(float)))
        if bad.size:
            raise RicecalError(f"{path}: row {bad[0] + 1}: {column} is not a finite number "
                               f"({table[column].iloc[bad[0]]!r})")
        table[column] = values.astype(float)
    for k, speed in enumerate(table["belt_speed"]):
        if not any(math.isclose(speed, s, rel_tol=1e-6) for s in speeds):
            raise RicecalError(f"{path}: row {k + 1}: belt_speed {speed:g} m/s is not one of "
                               f"the simulated speeds ({', '.join(f'{s:g}' for s in speeds)})")
    rate = table["damage_rate"]
    if ((rate < 0) | (rate > 1)).any():
        k = int(np.flatnonzero((rate < 0) | (rate > 1))[0])
        raise RicecalError(f"{path}: row {k + 1}: damage_rate {rate.iloc[k]:g} is not a "
                           "fraction in [0, 1] (write 0.021 for 2.1 %)")
    if table["belt_speed"].round(9).duplicated().any():
        raise RicecalError(f"{path}: a belt_speed is listed twice")
    if "n_seeds" in table:
        n = table["n_seeds"]
        if ((n < 1) | (n != n.round())).any():
            k = int(np.flatnonzero((n < 1) | (n != n.round()))[0])
            raise RicecalError(f"{path}: row {k + 1}: n_seeds must be a whole number >= 1")
    return table


def wilson(successes: float, trials: float, z: float = Z95) -> tuple[float, float]:
    """Wilson's score interval of a binomial share (nan for no trials)."""
    if trials <= 0:
        return float("nan"), float("nan")
    p = successes / trials
    centre = (p + z * z / (2 * trials)) / (1 + z * z / trials)
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / (
        1 + z * z / trials)
    # exact at the ends (no successes: 0; all: 1), where rounding would put p outside
    return (0.0 if successes <= 0 else max(0.0, min(p, centre - half)),
            1.0 if successes >= trials else min(1.0, max(p, centre + half)))


def per_speed(ledger: pd.DataFrame, speeds: list[float]) -> list[dict]:
    """Damage and fill per speed (module docstring: which intervals)."""
    from ricecal.chain.verdict import mean_interval

    rows = []
    for speed in speeds:
        runs = ledger[np.isclose(ledger["belt_speed"], speed, rtol=1e-9)]
        rates = runs["damage_rate"].to_numpy(float)
        mean, sd, half = mean_interval(list(rates))
        t_lo, t_hi = (mean - half, mean + half) if math.isfinite(half) else (mean, mean)
        damaged, with_bud = float(runs["damaged_seeds"].sum()), float(runs["seeds_with_bud"].sum())
        w_lo, w_hi = wilson(damaged, with_bud)
        filled, passed = float(runs["holes_filled"].sum()), float(runs["holes_passed"].sum())
        f_lo, f_hi = wilson(filled, passed)
        rows.append({
            "belt_speed": speed, "replicates": len(runs),
            "damage_rate": mean, "damage_rate_sd": sd,
            "damage_rate_ci95_t": [max(0.0, t_lo), min(1.0, t_hi)],
            "damage_rate_ci95_wilson": [w_lo, w_hi],
            "damage_rate_ci95": [max(0.0, min(t_lo, w_lo)), min(1.0, max(t_hi, w_hi))],
            "damaged_seeds": damaged, "seeds_with_bud": with_bud,
            "fill_rate": filled / passed if passed else float("nan"),
            "fill_rate_ci95": [f_lo, f_hi], "holes_passed": passed, "holes_filled": filled,
            "fill_rate_box": float((runs["fill_rate_box"] * runs["holes_box"]).sum()
                                   / runs["holes_box"].sum()) if "fill_rate_box" in runs
            and runs["holes_box"].sum() > 0 else float("nan"),
            "window_s": float(runs["window_s"].mean()) if "window_s" in runs else float("nan"),
            "engine_cpu_s": float(runs["engine_cpu_s"].mean()),
            "engine_wall_s": float(runs["engine_wall_s"].mean()),
        })
    return rows


def trend(ledger: pd.DataFrame) -> dict:
    """Least-squares slope of the runs' damage rates against belt speed, with its 95 %
    interval (the replicates' scatter is in the residuals): the damage rate rises with speed
    beyond that scatter when the whole interval lies above zero."""
    from scipy import stats

    x = ledger["belt_speed"].to_numpy(float)
    y = ledger["damage_rate"].to_numpy(float)
    if len(np.unique(x)) < 2 or len(x) < 3:
        return {"slope_per_m_s": float("nan"), "slope_ci95": [float("nan")] * 2,
                "p_value": float("nan"), "rises": False, "runs": len(x)}
    if np.ptp(y) == 0:  # every run counted the same rate: no slope, no scatter
        return {"slope_per_m_s": 0.0, "slope_ci95": [0.0, 0.0], "p_value": 1.0,
                "rises": False, "runs": len(x)}
    fit = stats.linregress(x, y)
    half = float(stats.t.ppf(0.975, len(x) - 2)) * fit.stderr
    low, high = fit.slope - half, fit.slope + half
    return {"slope_per_m_s": float(fit.slope), "slope_ci95": [float(low), float(high)],
            "p_value": float(fit.pvalue), "rises": bool(low > 0), "runs": len(x)}


def plot_fig9(rows: list[dict], measured: pd.DataFrame | None, out_png: Path) -> Path:
    """Damage rate (%) against belt speed with the 95 % intervals (the paper's Fig. 9), and
    the fill rate below it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    speeds = np.array([r["belt_speed"] for r in rows])
    rate = 100 * np.array([r["damage_rate"] for r in rows])
    lo = 100 * np.array([r["damage_rate_ci95"][0] for r in rows])
    hi = 100 * np.array([r["damage_rate_ci95"][1] for r in rows])
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(5.2, 6.0), dpi=120, sharex=True,
                                 gridspec_kw={"height_ratios": [2, 1]})
    ax.errorbar(speeds, rate, yerr=[rate - lo, hi - rate], fmt="o-", capsize=4,
                label="simulated (mean, 95 % interval)")
    if measured is not None:
        m_rate = 100 * measured["damage_rate"].to_numpy(float)
        if "n_seeds" in measured:
            bounds = [wilson(r * n, n) for r, n in zip(measured["damage_rate"],
                                                         measured["n_seeds"], strict=True)]
            err = [m_rate - 100 * np.array([b[0] for b in bounds]),
                   100 * np.array([b[1] for b in bounds]) - m_rate]
        else:
            err = None
        ax.errorbar(measured["belt_speed"], m_rate, yerr=err, fmt="s--", color="k",
                    capsize=4, label="measured")
    ax.set_ylabel("bud damage rate (%)")
    ax.set_title("Bud damage rate against belt speed (cf. paper Fig. 9)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    fill = 100 * np.array([r["fill_rate"] for r in rows])
    f_lo = 100 * np.array([r["fill_rate_ci95"][0] for r in rows])
    f_hi = 100 * np.array([r["fill_rate_ci95"][1] for r in rows])
    bx.errorbar(speeds, fill, yerr=[fill - f_lo, f_hi - fill], fmt="o-", color="tab:green",
                capsize=4)
    bx.set_ylabel("fill rate (%)")
    bx.set_xlabel("belt speed (m/s)")
    bx.set_ylim(0, 105)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    out_png = Path(out_png)
    fig.savefig(out_png)
    plt.close(fig)
    return out_png


def render_frame(run_dir: Path, out_png: Path, title: str = "") -> Path:
    """Top and side views of a run's bed at the window's end: matrix spheres grey, buds
    green, the seeds whose bud broke in the window red, the holes and the box outlined."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle, Rectangle

    from ricecal.bond.logs import read_breaks
    from ricecal.geometry.belt import BeltDims
    from ricecal.parse.dump import read_last_frame
    from ricecal.physical.belt import BREAKS_FILE, belt_travel, damage_counts, read_plan

    info, bed = read_plan(run_dir)
    dims = BeltDims(**info["dims"])
    start = read_last_frame(Path(run_dir) / "window_start.dump")
    end = read_last_frame(Path(run_dir) / "window_end.dump")
    atoms = end.atoms.sort_values("id")
    joint = bed["joint"].astype(bool)
    n = int(info["n_seeds"])
    counts = damage_counts(read_breaks(Path(run_dir) / BREAKS_FILE), bed["pairs"][joint],
                           bed["bond_seed"][joint], n, start.timestep, end.timestep)
    owner = np.full(int(atoms["id"].max()) + 1, -1)
    first = int(info["n_bud_atoms"]) + 1
    per = int(info["n_matrix_spheres"])
    owner[first:first + n * per] = np.repeat(np.arange(n), per)
    for (a, b), s in zip(bed["pairs"], bed["bond_seed"], strict=True):
        owner[min(a, b)] = s if min(a, b) < first else owner[min(a, b)]
    ids = atoms["id"].to_numpy(int)
    damaged = counts["damaged"][np.clip(owner[ids], 0, n - 1)] & (owner[ids] >= 0)
    colours = np.where(atoms["type"].to_numpy(int) == 1, "0.6", "tab:green").astype(object)
    colours[damaged] = "tab:red"
    travel = belt_travel(run_dir)
    fig, (top, side) = plt.subplots(2, 1, figsize=(8.0, 6.4), dpi=120,
                                    gridspec_kw={"height_ratios": [1.2, 1]})
    x, y, z = (atoms[c].to_numpy(float) * 1e3 for c in ("x", "y", "z"))
    r = atoms["radius"].to_numpy(float) * 1e3
    for ax, (u, w), order in ((top, (x, y), np.argsort(z)), (side, (x, z), np.argsort(-y))):
        patches = [Circle((u[i], w[i]), r[i]) for i in order]
        ax.add_collection(PatchCollection(patches, facecolors=list(colours[order]),
                                          edgecolors="0.25", linewidths=0.15))
        ax.set_aspect("equal")
        ax.set_xlim(dims.belt_x0 * 1e3 + travel * 1e3, dims.belt_x1 * 1e3 + travel * 1e3)
    for hx, hy in bed["holes"]:
        top.add_patch(Rectangle(((hx + travel - dims.hole_length / 2) * 1e3,
                                 (hy - dims.hole_width / 2) * 1e3), dims.hole_length * 1e3,
                                dims.hole_width * 1e3, fill=False, ec="tab:blue", lw=0.8))
    w2 = dims.width / 2 * 1e3
    top.add_patch(Rectangle((0, -w2), dims.box_length * 1e3, 2 * w2, fill=False, ec="k", lw=1.2))
    top.set_ylim(-w2 - 1, w2 + 1)
    top.set_ylabel("y (mm)")
    top.set_title(title or "the filling at the window's end: top view (box outlined, holes "
                  "blue, damaged seeds red)", fontsize=9)
    side.plot([0, 0], [dims.entry_gap * 1e3, dims.wall_height * 1e3], "k-", lw=1.5)
    side.plot([dims.box_length * 1e3] * 2, [dims.exit_gap * 1e3, dims.wall_height * 1e3],
              "k-", lw=1.5)
    side.axhline(0.0, color="tab:blue", lw=0.8)
    side.axhline(-dims.hole_depth * 1e3, color="tab:blue", lw=0.8, ls=":")
    side.set_ylim(-dims.hole_depth * 1e3 - 1, max(z.max() + 2, dims.exit_gap * 1e3 + 3))
    side.set_xlabel("x (mm), along the belt's motion")
    side.set_ylabel("z (mm)")
    side.set_title("side view (entry and exit walls black, belt top and hole bottoms blue)",
                   fontsize=9)
    fig.tight_layout()
    out_png = Path(out_png)
    fig.savefig(out_png)
    plt.close(fig)
    return out_png


def _pct(value: float) -> str:
    return "–" if not math.isfinite(value) else f"{100 * value:.2f} %"


def write_report(out: Path, record: dict, rows: list[dict], cost: dict) -> Path:
    """``report.md``: what ran, the table per speed, the trend, cost and sources."""
    lines = ["# Belt test validation (type-hole belt seed meter)", "",
             f"Spec `{record['spec']}`{' (--quick)' if record['quick'] else ''}: "
             f"{record['runs']} runs ({len(rows)} speeds x {record['replicates']} replicates, "
             f"distinct random seeds), wall {record['wall_s'] / 60:.1f} min on "
             f"{record['workers']} worker(s). Every run is a real ricecal-bond run; its folder "
             f"is in `runs/`.", "",
             "Damage rate: seeds whose matrix-bud joint broke while the belt ran, of the seeds "
             "whose joint was intact when it started (docs/belt.md). 95 % interval: the "
             "envelope of Student's t over the replicates and Wilson's interval of the pooled "
             "counts. Fill rate: share of the holes that left the box in the window holding a "
             "seed (pooled, Wilson interval).", "",
             "| belt speed (m/s) | damage rate | 95 % interval | damaged / with bud | "
             "fill rate | 95 % interval | holes out | holes under the box filled | "
             "engine CPU s per run |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lo, hi = r["damage_rate_ci95"]
        f_lo, f_hi = r["fill_rate_ci95"]
        lines.append(f"| {r['belt_speed']:g} | {_pct(r['damage_rate'])} | {_pct(lo)}–{_pct(hi)} "
                     f"| {r['damaged_seeds']:.0f} / {r['seeds_with_bud']:.0f} | "
                     f"{_pct(r['fill_rate'])} | {_pct(f_lo)}–{_pct(f_hi)} | "
                     f"{r['holes_passed']:.0f} | {_pct(r['fill_rate_box'])} | "
                     f"{r['engine_cpu_s']:.0f} |")
    lines += ["", "Holes under the box filled: of the holes wholly under the box at the window's "
              "end, the share that hold a seed (the filling in progress; the holes that left "
              "the box first had straddled the exit wall while the bed settled).", "",
              "## Over the bench's 10 s", "",
              "The window is short (the travel above); the bench counted after 10 s of running. "
              "If the window's rate p held for the whole 10 s, the share damaged would be "
              "1 - (1 - p)^(10 s / window):", "",
              "| belt speed (m/s) | window (s) | over 10 s, at the mean rate | at the 95 % upper "
              "bound |", "|---|---|---|---|"]
    for r in rows:
        k = 10.0 / r["window_s"] if r.get("window_s", 0) > 0 else float("nan")
        lines.append(f"| {r['belt_speed']:g} | {r['window_s']:.3f} | "
                     f"{_pct(1 - (1 - r['damage_rate']) ** k)} | "
                     f"{_pct(1 - (1 - r['damage_rate_ci95'][1]) ** k)} |")
    t = record["trend"]
    lines += ["", "## Does the damage rate rise with belt speed?", ""]
    if math.isfinite(t["slope_per_m_s"]):
        verdict = ("yes: the 95 % interval of the slope lies above zero" if t["rises"] else
                   "no, not beyond the replicate scatter: the 95 % interval of the slope "
                   "includes zero or lies below it")
        lines.append(f"Least-squares slope over the {t['runs']} runs: "
                     f"{100 * t['slope_per_m_s']:.3g} percentage points per m/s (95 % interval "
                     f"{100 * t['slope_ci95'][0]:.3g} to {100 * t['slope_ci95'][1]:.3g}, "
                     f"p {t['p_value']:.3g}): {verdict}. The paper reports a rise "
                     "(measured and simulated).")
    else:
        lines.append("Too few runs or speeds for a slope.")
    if "damage_rate_measured" in record:
        lines += ["", "## Against the measured rates", "",
                  "| belt speed (m/s) | simulated | measured | abs. error (pp) |",
                  "|---|---|---|---|"]
        for r, m, e in zip(rows, record["damage_rate_measured"], record["abs_error_pp"],
                           strict=True):
            lines.append(f"| {r['belt_speed']:g} | {_pct(r['damage_rate'])} | "
                         f"{'–' if m is None else _pct(m)} | "
                         f"{'–' if e is None else f'{e:.2f}'} |")
        lines.append("")
        lines.append("The paper: the largest error between measured and simulated is 0.9 "
                     "percentage points.")
    else:
        lines += ["", "No measured rates were given (`--measured FILE.csv`); the paper prints "
                  "none for Fig. 9, so none are shipped."]
    lines += ["", "## Cost", "",
              f"Engine CPU per run: median {cost['median_cpu_s']:.0f} s (range "
              f"{cost['min_cpu_s']:.0f}–{cost['max_cpu_s']:.0f} s), {cost['us_per_step']:.0f} "
              f"µs per step at {cost['spheres']} spheres; slower belts run longer (a set travel)."
              " Scaling with the seed count: docs/belt.md, \"Cost\".", "",
              "## Parameters", ""]
    for group, source in record["parameters_from"].items():
        if isinstance(source, dict) and "source" in source:
            quick = " (a --quick calibration)" if source.get("quick") else ""
            values = ", ".join(f"{k} {v:.4g}" for k, v in source["values"].items())
            lines.append(f"* {group}: {source['source']}{quick}: {values}")
    fixed = record["parameters_from"].get("spec_fixed", {})
    if fixed:
        lines.append("* the spec fixes: " + ", ".join(f"{k} {v}" for k, v in fixed.items()))
    lines += ["", "## Figures", "", "* `fig9.png`: damage and fill rate against belt speed",
              "* `filling.png`: the bed of one run at the window's end", ""]
    path = Path(out) / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def validate(spec_path: Path, out: Path | None, *, quick: bool = False,
             measured_csv: Path | None = None, results: Path = Path("results"),
             workers: int | None = None, scheduler: str | None = None,
             progress: bool = True) -> dict:
    """Run the spec's campaign and write ``validation.json``, ``fig9.png``, ``filling.png``
    and ``report.md`` into ``out``; returns the record. ``quick`` runs the preset next to the
    spec (``<stem>-quick.yaml``, which extends it) instead."""
    from ricecal.atomic import write_json_atomic
    from ricecal.spec import parse_spec, read_spec_yaml

    start = time.perf_counter()
    spec_path = Path(spec_path)
    if quick:
        quick_path = spec_path.with_name(f"{spec_path.stem}-quick{spec_path.suffix}")
        if not quick_path.is_file():
            raise RicecalError(f"{spec_path}: --quick: no quick preset {quick_path.name} next "
                               "to it")
        spec_path = quick_path
    data = read_spec_yaml(spec_path)
    spec = parse_spec(data, str(spec_path))
    if spec.test != "belt":
        raise RicecalError(f"{spec_path}: test: ricecal validate runs the belt test, not "
                           f"{spec.test!r}")
    speeds = [float(s) for s in spec.conditions.get("belt_speed", [])]
    if not speeds:
        raise RicecalError(f"{spec_path}: conditions.belt_speed: the speeds to run are missing")
    if spec.factors or spec.design.type != "single":
        raise RicecalError(f"{spec_path}: factors: a validation varies only "
                           "conditions.belt_speed (and replicates)")
    measured = read_measured(measured_csv, speeds) if measured_csv is not None else None
    from ricecal.campaign import execute_table, failed_runs_error, write_campaign_record
    from ricecal.physical import make_test
    from ricecal.plan import plan_runs

    calibrated, sources = calibrated_parameters(Path(results), spec.fixed)
    spec = spec.model_copy(update={"fixed": {**calibrated, **spec.fixed}})
    test = make_test(spec, Path(spec_path).resolve().parent)
    try:
        table = plan_runs(spec, test)
    except RicecalError as error:
        raise RicecalError(f"{spec_path}: {error}") from None
    out = Path(out or spec.output or f"results/{spec.name}")
    out.mkdir(parents=True, exist_ok=True)
    result = execute_table(test, table, out, spec.run, workers=workers or spec.run.workers,
                           scheduler=scheduler, progress=progress, label=spec.name)
    write_campaign_record(result.out_dir, spec.model_dump(mode="json"), result)
    if not result.missing.empty:
        raise failed_runs_error(result, len(result.missing), result.missing.iloc[0])
    ledger = result.ledger
    rows = per_speed(ledger, speeds)
    record: dict = {
        "spec": str(spec_path), "quick": quick,
        "workers": workers or spec.run.workers or os.cpu_count() or 1,
        "speeds_m_s": speeds,
        "damage_rate_sim": [r["damage_rate"] for r in rows],
        "damage_rate_ci95": [r["damage_rate_ci95"] for r in rows],
        "damage_rate_ci95_t": [r["damage_rate_ci95_t"] for r in rows],
        "damage_rate_ci95_wilson": [r["damage_rate_ci95_wilson"] for r in rows],
        "fill_rate_sim": [r["fill_rate"] for r in rows],
        "fill_rate_ci95": [r["fill_rate_ci95"] for r in rows],
        "holes_passed": [r["holes_passed"] for r in rows],
        "replicates": spec.replicates,
        "runs": len(ledger),
        "parameters_from": sources,
        "trend": trend(ledger),
        "per_speed": rows,
        "run_dirs": ledger["run_dir"].tolist(),
        "interval_method": "damage: envelope of Student t over replicates and Wilson of "
                           "pooled counts; fill: Wilson of pooled holes",
    }
    if measured is not None:
        by_speed = {round(float(s), 9): float(r) for s, r in zip(measured["belt_speed"],
                                                                  measured["damage_rate"],
                                                                  strict=True)}
        got = [by_speed.get(round(s, 9)) for s in speeds]
        record["damage_rate_measured"] = got
        record["abs_error_pp"] = [None if m is None else abs(r["damage_rate"] - m) * 100
                                  for r, m in zip(rows, got, strict=True)]
    cpu = ledger["engine_cpu_s"].to_numpy(float)
    steps = ledger["steps"].to_numpy(float)
    info = json.loads((Path(ledger["run_dir"].iloc[0]) / "belt_plan.json").read_text())
    spheres = int(info["n_bud_atoms"] + info["n_seeds"] * info["n_matrix_spheres"])
    cost = {"median_cpu_s": float(np.median(cpu)), "min_cpu_s": float(cpu.min()),
            "max_cpu_s": float(cpu.max()), "spheres": spheres,
            "us_per_step": float(np.median(cpu / steps) * 1e6),
            "cpu_s_per_run": cpu.tolist(), "steps_per_run": steps.tolist()}
    record["cost"] = cost
    middle = speeds[len(speeds) // 2]
    chosen = ledger[np.isclose(ledger["belt_speed"], middle)].iloc[0]["run_dir"]
    plot_fig9(rows, measured, out / "fig9.png")
    render_frame(Path(chosen), out / "filling.png",
                 title=f"belt {middle:g} m/s, the bed at the window's end (top view; damaged "
                       "seeds red, holes blue)")
    record["frame_run"] = chosen
    record["wall_s"] = time.perf_counter() - start
    write_report(out, record, rows, cost)
    write_json_atomic(out / "validation.json", record)
    return record
