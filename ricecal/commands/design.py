"""``ricecal design``: print a Plackett-Burman, CCD or Box-Behnken design, or an ascent path."""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from ricecal import doe
from ricecal.errors import RicecalError

NAME = "design"
HELP = "print a design of experiments (pb, ccd, bbd) or a steepest-ascent path"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("kind", choices=["pb", "ccd", "bbd", "steepest"], help="design type")
    parser.add_argument("--factors", type=int, help="number of factors (default: from names)")
    parser.add_argument("--names", help="factor names, comma separated (default A,B,C,...)")
    parser.add_argument("--ranges", help="natural ranges NAME=LO:HI,... (coded -1/+1 = LO/HI)")
    parser.add_argument("--center", type=int, help="centre points (ccd/bbd default 3, pb 0)")
    parser.add_argument("--alpha", default="rotatable",
                        help="ccd axial distance: rotatable, face, orthogonal or a number")
    parser.add_argument("--range-at", choices=["factorial", "axial"], default="factorial",
                        help="ccd: the ranges are at coded +-1 (default) or at +-alpha")
    parser.add_argument("--runs", type=int, help="pb: number of runs (a multiple of 4)")
    parser.add_argument("--dummies", type=int, help="pb: dummy columns (default: all spare)")
    parser.add_argument("--seed", type=int, default=0, help="run-order randomisation seed")
    parser.add_argument("--std-order", action="store_true", help="do not randomise run order")
    parser.add_argument("--coefs", help="steepest: coded first-order coefficients NAME=B,...")
    parser.add_argument("--base-step", type=float,
                        help="steepest: step of the base factor in its natural units")
    parser.add_argument("--base-factor", help="steepest: base factor (default: largest |coef|)")
    parser.add_argument("--steps", type=int, default=6, help="steepest: number of steps")
    parser.add_argument("--descent", action="store_true", help="steepest: descend instead")
    parser.add_argument("--limits", help="steepest: natural limits NAME=MIN:MAX,... to stop at")
    parser.add_argument("--csv", action="store_true", help="print CSV (default: a text table)")


def factor_spec(args: argparse.Namespace) -> tuple[dict[str, tuple[float, float]], bool]:
    """Factor names with ranges (coded -1:1 when none given) and whether ranges were given."""
    ranges = doe.parse_ranges(args.ranges)
    if args.names:
        names = [n.strip() for n in args.names.split(",") if n.strip()]
    elif ranges:
        names = list(ranges)
    elif args.factors:
        names = [doe.coding.default_name(i) for i in range(args.factors)]
    else:
        raise RicecalError("--factors: give the number of factors, --names or --ranges")
    if args.factors is not None and args.factors != len(names):
        raise RicecalError(f"--factors: {args.factors} does not match the {len(names)} names")
    extra = set(ranges) - set(names)
    if extra:
        raise RicecalError(f"--ranges: {sorted(extra)} are not among the factors {names}")
    if ranges and set(ranges) != set(names):
        raise RicecalError(f"--ranges: need a range for every factor {names}")
    return {n: ranges.get(n, (-1.0, 1.0)) for n in names}, bool(ranges)


def _alpha(text: str) -> str | float:
    if text in doe.designs.ALPHAS:
        return text
    try:
        return float(text)
    except ValueError as exc:
        raise RicecalError(f"--alpha: '{text}' is not rotatable, face, orthogonal or a number"
                           ) from exc


def build(args: argparse.Namespace) -> pd.DataFrame:
    factors, natural = factor_spec(args)
    seed = None if args.std_order else args.seed
    if args.kind == "pb":
        table = doe.plackett_burman(factors, seed=seed, dummies=args.dummies, runs=args.runs,
                                    center=args.center or 0)
    elif args.kind == "ccd":
        table = doe.central_composite(factors, center=3 if args.center is None else args.center,
                                      alpha=_alpha(args.alpha), seed=seed,
                                      range_at=args.range_at)
    elif args.kind == "bbd":
        table = doe.box_behnken(factors, center=3 if args.center is None else args.center,
                                seed=seed)
    else:
        if not args.coefs:
            raise RicecalError("--coefs: steepest needs the coded first-order coefficients")
        coefs = {}
        for item in args.coefs.split(","):
            name, _, value = item.partition("=")
            try:
                coefs[name.strip()] = float(value)
            except ValueError as exc:
                raise RicecalError(f"--coefs: '{item}' is not NAME=NUMBER") from exc
        table = doe.steepest_ascent(coefs, factors, base_step=args.base_step,
                                    n_steps=args.steps, base_factor=args.base_factor,
                                    maximize=not args.descent,
                                    limits=doe.parse_ranges(args.limits, "--limits") or None)
    if not natural:
        table = table.drop(columns=[c for c in table if c.endswith(doe.NATURAL_SUFFIX)])
    return table


def run(args: argparse.Namespace) -> int:
    table = build(args)
    if args.csv:
        table.to_csv(sys.stdout, index=False, float_format="%.12g", lineterminator="\n")
    else:
        info = []
        if "alpha" in table.attrs:
            info.append(f"alpha = {table.attrs['alpha']:.6g}")
        if "delta_natural" in table.attrs:
            steps = ", ".join(f"{k} {v:+.6g}" for k, v in table.attrs["delta_natural"].items())
            info.append(f"natural step: {steps} (base factor {table.attrs['base_factor']})")
        for line in info:
            print(line)
        print(table.to_string(index=False, float_format=lambda v: f"{v:.6g}"))
    return 0
