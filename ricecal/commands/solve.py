"""``ricecal solve``: fit (and reduce) models from a CSV, then find settings meeting targets."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ricecal import rsm
from ricecal.commands.fit import add_fit_arguments, fit_from_args
from ricecal.errors import RicecalError

NAME = "solve"
HELP = "find factor settings giving target responses (desirability); reports non-uniqueness"


def configure(parser: argparse.ArgumentParser) -> None:
    add_fit_arguments(parser, multi=True)
    parser.add_argument("--no-reduce", action="store_true",
                        help="solve the full model (default: the reduced one)")
    parser.add_argument("--target", action="append", default=[],
                        help="target value: VALUE (one response) or RESPONSE=VALUE; repeatable")
    parser.add_argument("--goal", action="append", default=[],
                        help="RESPONSE=GOAL[:LOWER:UPPER[:TARGET]], GOAL one of "
                             + ", ".join(rsm.GOALS) + "; repeatable")
    parser.add_argument("--importance", action="append", default=[],
                        help="RESPONSE=1..5 (desirability importance, default 3)")
    parser.add_argument("--pick", choices=rsm.PICKS, default="center",
                        help="rule to pick one point of a non-unique target set")
    parser.add_argument("--reference", help="natural reference point NAME=VALUE,... for "
                                            "--pick reference")
    parser.add_argument("--fix", help="hold factors at natural values NAME=VALUE,...")
    parser.add_argument("--bounds", default="-1:1", help="coded search box LO:HI (default -1:1)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random starts")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--points", action="store_true",
                        help="with --json, include every point of the target set")
    parser.add_argument("--plot", type=Path, help="write a contour plot with the target set")


def _pairs(items: list[str], field: str) -> dict[str, str]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise RicecalError(f"{field}: '{item}' is not RESPONSE=VALUE")
        out[name.strip()] = value.strip()
    return out


def _float(text: str, field: str) -> float:
    try:
        return float(text)
    except ValueError as exc:
        raise RicecalError(f"{field}: '{text}' is not a number") from exc


def goals_from_args(args: argparse.Namespace, responses: list[str]) -> dict[str, object]:
    goals: dict[str, dict] = {}
    bare = [t for t in args.target if "=" not in t]
    if bare:
        if len(responses) != 1 or len(bare) > 1:
            raise RicecalError("--target: use RESPONSE=VALUE when there are several responses")
        goals[responses[0]] = {"goal": "target", "target": _float(bare[0], "--target")}
    for name, value in _pairs([t for t in args.target if "=" in t], "--target").items():
        goals[name] = {"goal": "target", "target": _float(value, f"--target {name}")}
    for name, spec in _pairs(args.goal, "--goal").items():
        parts = spec.split(":")
        goal = {"goal": parts[0]}
        if parts[0] not in rsm.GOALS:
            raise RicecalError(f"--goal {name}: '{parts[0]}' is not one of {', '.join(rsm.GOALS)}")
        if len(parts) >= 3:
            goal["lower"] = _float(parts[1], f"--goal {name}")
            goal["upper"] = _float(parts[2], f"--goal {name}")
        if len(parts) >= 4:
            goal["target"] = _float(parts[3], f"--goal {name}")
        if len(parts) == 2 or len(parts) > 4:
            raise RicecalError(f"--goal {name}: expected GOAL[:LOWER:UPPER[:TARGET]]")
        goals[name] = goal
    for name, value in _pairs(args.importance, "--importance").items():
        goals.setdefault(name, {"goal": "none"})["importance"] = _float(value, "--importance")
    unknown = set(goals) - set(responses)
    if unknown:
        raise RicecalError(f"--target/--goal: {sorted(unknown)} not among --response {responses}")
    if not goals:
        raise RicecalError("--target: give at least one target or goal")
    for name, g in goals.items():
        if g["goal"] == "target" and "target" not in g:
            raise RicecalError(f"--goal {name}: a target goal needs LOWER:UPPER:TARGET")
    return goals


def run(args: argparse.Namespace) -> int:
    responses = [r.strip() for r in args.response.split(",") if r.strip()]
    goals = goals_from_args(args, responses)
    fits = {}
    for r in responses:
        fit = fit_from_args(args, r)
        fits[r] = fit if args.no_reduce else rsm.reduce(fit, alpha=args.alpha,
                                                        method=args.method)
    lo, _, hi = args.bounds.partition(":")
    bounds = (_float(lo, "--bounds"), _float(hi, "--bounds"))
    reference = None
    if args.reference:
        reference = {k: _float(v, "--reference") for k, v in
                     _pairs(args.reference.split(","), "--reference").items()}
    fixed = None
    if args.fix:
        fixed = {k: _float(v, "--fix") for k, v in _pairs(args.fix.split(","), "--fix").items()}
    sol = rsm.solve({r: fits[r] for r in goals}, goals, bounds=bounds, pick=args.pick,
                    reference=reference, fixed=fixed, seed=args.seed)
    if args.plot:
        from ricecal.rsm import plots

        plots.solution_plot(fits[next(iter(goals))], sol, args.plot)
    out = sol.to_dict()
    if args.json:
        if not args.points and "target_set" in out:
            out["target_set"].pop("points_natural")
            out["target_set"].pop("points_coded")
        out["models"] = {r: {"terms": f.term_names, "coef_natural": f.coef_natural}
                         for r, f in fits.items()}
        print(json.dumps(out, indent=2))
        return 0
    print(sol.message)
    print(f"rule: {sol.rule}")
    for space in ("natural", "coded"):
        vals = ", ".join(f"{k} = {v:.6g}" for k, v in out["point"][space].items())
        print(f"point ({space}): {vals}")
    print("predicted: " + ", ".join(f"{k} = {v:.6g}" for k, v in sol.predicted.items()))
    print(f"desirability: {sol.desirability:.4f}")
    if "target_set" in out:
        ts = out["target_set"]
        ext = ", ".join(f"{k} in [{a:.6g}, {b:.6g}]" for k, (a, b) in
                        ts["extent_natural"].items())
        print(f"target set: {ts['n_points']} points inside the region; {ext}")
    return 0
