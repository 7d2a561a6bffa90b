"""Find factor settings that meet response targets, and say when they are not unique.

Two things are computed:

1. **Design-Expert style optimisation**: the overall desirability ``D`` is maximised by
   Nelder-Mead from many starting points (the design points plus random ones) inside the
   region; distinct optima are kept as ``solutions`` (best first).
2. **The target set**: for responses with a ``target`` goal, the points of the region where
   every targeted prediction equals its target. When there are fewer targeted responses than
   factors (``k`` factors, Jacobian rank ``m < k``) that set is a ``k - m`` dimensional
   manifold, so the responses alone do not identify the parameters; the set is reported (for
   two factors and one target, as the traced iso-response curve) and one point is picked by an
   explicit rule: ``center`` (nearest the design centre in coded units, the default),
   ``reference`` (nearest a given natural point) or ``desirability`` (the best optimum).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from ricecal.errors import RicecalError
from ricecal.rsm.desirability import Goal, as_goal, desirability, overall
from ricecal.rsm.model import FitResult, clean

PICKS = ("center", "reference", "desirability")


@dataclass
class Solution:
    """The result of :func:`solve`; ``to_dict()`` is the JSON of ``ricecal solve``."""

    factors: list[str]
    point_coded: np.ndarray
    point_natural: np.ndarray
    predicted: dict[str, float]
    desirability: float
    unique: bool
    set_dimension: int
    rule: str
    message: str
    goals: dict[str, Goal]
    iso_coded: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    iso_natural: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    solutions: list[dict] = field(default_factory=list)

    def contains(self, natural_point: Sequence[float], tol: Sequence[float] | float) -> bool:
        """Whether the target set passes within ``tol`` (per factor, natural units) of a point,
        judged on the traced set with linear interpolation between neighbouring points."""
        pts = self.iso_natural if self.iso_natural.size else self.point_natural[None, :]
        p = np.asarray(natural_point, dtype=float)
        tol = np.broadcast_to(np.asarray(tol, dtype=float), p.shape)
        if len(pts) == 1:
            return bool(np.all(np.abs(pts[0] - p) <= tol))
        a, b = pts[:-1], pts[1:]
        ab = b - a
        scaled = ab / tol
        denom = (scaled**2).sum(axis=1)
        s = np.clip((((p - a) / tol) * scaled).sum(axis=1) / np.where(denom > 0, denom, 1), 0, 1)
        nearest = a + s[:, None] * ab
        return bool(np.any(np.all(np.abs(nearest - p) <= tol * (1 + 1e-9), axis=1)))

    def to_dict(self) -> dict:
        out = {
            "unique": self.unique,
            "set_dimension": self.set_dimension,
            "message": self.message,
            "rule": self.rule,
            "point": {
                "coded": dict(zip(self.factors, self.point_coded.tolist(), strict=True)),
                "natural": dict(zip(self.factors, self.point_natural.tolist(), strict=True)),
            },
            "predicted": self.predicted,
            "desirability": self.desirability,
            "goals": {k: vars(g) for k, g in self.goals.items()},
            "solutions": self.solutions,
        }
        if self.iso_natural.size:
            out["target_set"] = {
                "n_points": len(self.iso_natural),
                "extent_natural": {
                    n: [float(self.iso_natural[:, j].min()), float(self.iso_natural[:, j].max())]
                    for j, n in enumerate(self.factors)
                },
                "points_natural": self.iso_natural.tolist(),
                "points_coded": self.iso_coded.tolist(),
            }
        return clean(out)


def solve(
    fits: FitResult | Mapping[str, FitResult],
    targets: float | Goal | Mapping[str, float | Goal | Mapping],
    bounds: tuple[float, float] = (-1.0, 1.0),
    pick: str = "center",
    reference: Sequence[float] | Mapping[str, float] | None = None,
    fixed: Mapping[str, float] | None = None,
    n_starts: int = 30,
    n_trace: int = 801,
    seed: int = 0,
) -> Solution:
    """Settings meeting ``targets`` inside the coded box ``bounds`` (default the factorial cube).

    ``fits`` is one fitted (usually reduced) model or ``{response: model}``; ``targets`` is a
    number (one model), a :class:`Goal`, or ``{response: number | Goal | dict}``. All models must
    share the same factors and ranges. ``fixed`` holds factors at natural values (e.g. factors a
    reduced model no longer contains); the search runs over the others. ``reference`` is a
    natural point (mapping or sequence over the free factors) for ``pick="reference"``.
    """
    fits = {fits.response: fits} if isinstance(fits, FitResult) else dict(fits)
    if not fits:
        raise RicecalError("solve: no fitted model")
    if not isinstance(targets, Mapping):
        if len(fits) != 1:
            raise RicecalError("solve: give one target per response as a mapping")
        targets = {next(iter(fits)): targets}
    first = next(iter(fits.values()))
    all_factors = first.factors
    for name, f in fits.items():
        if [(a.name, a.lo, a.hi) for a in f.factors] != [
                (a.name, a.lo, a.hi) for a in all_factors]:
            raise RicecalError(f"solve: model '{name}' has different factors or ranges")
    unknown = set(targets) - set(fits)
    if unknown:
        raise RicecalError(f"solve: targets for unknown responses {sorted(unknown)}")
    if pick not in PICKS:
        raise RicecalError(f"pick: '{pick}' is not one of {', '.join(PICKS)}")
    lo, hi = float(bounds[0]), float(bounds[1])
    if not lo < hi:
        raise RicecalError(f"bounds: {bounds} must be (low, high) coded values")
    fixed = dict(fixed or {})
    all_names = [f.name for f in all_factors]
    bad = set(fixed) - set(all_names)
    if bad:
        raise RicecalError(f"fixed: {sorted(bad)} are not factors ({', '.join(all_names)})")
    free = [i for i, n in enumerate(all_names) if n not in fixed]
    if not free:
        raise RicecalError("fixed: every factor is fixed; nothing to solve for")
    xfix = np.array([f.to_coded(float(fixed[f.name])) if f.name in fixed else 0.0
                     for f in all_factors])
    full = {n: f for n, f in fits.items()}
    fits = {n: _Restricted(f, free, xfix) for n, f in fits.items()} if fixed else fits
    factors = [all_factors[i] for i in free]
    k = len(factors)
    rng = np.random.default_rng(seed)
    cloud = rng.uniform(lo, hi, size=(4000, k))
    goals: dict[str, Goal] = {}
    for name, spec in targets.items():
        goal = as_goal(spec, _prediction_range(fits[name], cloud, lo, hi))
        goal.check(name)
        goals[name] = goal
    if not goals:
        raise RicecalError("solve: no targets given")

    def dvalue(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        ds = [desirability(fits[n].predict_coded(x), g) for n, g in goals.items()]
        return overall(ds, [g.importance for g in goals.values()])

    sols = _optimise(dvalue, next(iter(fits.values())).x, k, lo, hi, n_starts, rng)
    targeted = {n: g for n, g in goals.items() if g.goal == "target"}
    iso = np.empty((0, k))
    dim = 0
    if targeted:
        point, reached = _nearest_on_target(fits, targeted, _pick_origin(
            pick, reference, factors, sols), lo, hi, k)
        if reached:
            jac = np.array([_grad(fits[n], point) for n in targeted])
            dim = k - int(np.linalg.matrix_rank(jac, tol=1e-8 * max(1.0, np.abs(jac).max())))
            if k == 2 and len(targeted) == 1:
                n, g = next(iter(targeted.items()))
                iso = _trace(fits[n], g.target, lo, hi, n_trace)
            elif dim > 0:
                iso = _sample_set(fits, targeted, lo, hi, k, rng)
    else:
        point = np.array(sols[0]["coded"])
        reached = True

    def embed(x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        out = np.tile(xfix, (len(x), 1))
        out[:, free] = x
        return out

    point = embed(point)[0]
    iso = embed(iso) if iso.size else np.empty((0, 0))
    unique = reached and dim == 0
    rule = {
        "center": "target-set point nearest the design centre (coded units)",
        "reference": "target-set point nearest the reference point (coded units)",
        "desirability": "target-set point nearest the best multi-start Nelder-Mead optimum",
    }[pick] if targeted else "highest overall desirability from multi-start Nelder-Mead"
    if fixed:
        rule += "; fixed: " + ", ".join(f"{k_}={v}" for k_, v in fixed.items())
    if not reached:
        message = "the targets cannot all be met inside the region; this is the closest point"
    elif dim > 0:
        message = (f"not unique: the targets are met on a {dim}-dimensional set inside the region"
                   f" ({len(targeted)} targeted response(s), {k} free factors), so the responses"
                   " alone do not identify the parameters; one point was picked by the stated"
                   " rule")
    else:
        message = "unique (isolated) solution"
    return Solution(
        factors=all_names, point_coded=point, point_natural=_to_natural(point[None, :],
                                                                        all_factors)[0],
        predicted={n: float(f.predict_coded(point)[0]) for n, f in full.items()},
        desirability=float(dvalue(point[free])[0]), unique=unique, set_dimension=dim,
        rule=rule, message=message, goals=goals, iso_coded=iso,
        iso_natural=_to_natural(iso, all_factors) if iso.size else np.empty((0, 0)),
        solutions=[{"desirability": s["desirability"], "coded": embed(np.array(s["coded"]))[0]
                    .tolist(), "natural": _to_natural(embed(np.array(s["coded"])),
                                                      all_factors)[0].tolist()}
                   for s in sols],
    )


class _Restricted:
    """A fitted model seen as a function of its free factors only (others held fixed)."""

    def __init__(self, fit: FitResult, free: list[int], xfix: np.ndarray) -> None:
        self.fit, self.free, self.xfix = fit, free, xfix
        self.terms = [tuple(t[i] for i in free) for t in fit.terms]
        self.x = fit.x[:, free]
        self.response = fit.response

    def predict_coded(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        full = np.tile(self.xfix, (len(x), 1))
        full[:, self.free] = x
        return self.fit.predict_coded(full)


def _prediction_range(fit: FitResult, cloud: np.ndarray, lo: float, hi: float
                      ) -> tuple[float, float]:
    """Least and greatest prediction over the box (polished from the best sampled points); the
    default limits of a goal, as Design-Expert takes the observed range."""
    pred = fit.predict_coded(cloud)
    out = []
    for sign, i in ((1.0, int(np.argmin(pred))), (-1.0, int(np.argmax(pred)))):
        res = optimize.minimize(lambda x, s=sign: s * float(fit.predict_coded(x)[0]), cloud[i],
                                method="L-BFGS-B", bounds=[(lo, hi)] * cloud.shape[1])
        out.append(min(sign * float(res.fun), sign * float(pred[i]), key=lambda v: sign * v))
    return out[0], out[1]


def _to_natural(x: np.ndarray, factors: list) -> np.ndarray:
    return np.column_stack([f.to_natural(x[:, j]) for j, f in enumerate(factors)])


def _optimise(dvalue, design: np.ndarray, k: int, lo: float, hi: float, n_starts: int,
              rng: np.random.Generator) -> list[dict]:
    starts = np.vstack([np.unique(np.clip(design, lo, hi), axis=0),
                        rng.uniform(lo, hi, size=(n_starts, k))])
    found: list[tuple[float, np.ndarray]] = []
    for x0 in starts:
        res = optimize.minimize(lambda x: -float(dvalue(x)[0]), x0, method="Nelder-Mead",
                                bounds=[(lo, hi)] * k,
                                options={"xatol": 1e-6, "fatol": 1e-10, "maxiter": 2000})
        x = np.clip(res.x, lo, hi)
        d = float(dvalue(x)[0])
        if all(np.abs(x - y).max() > 1e-3 for _, y in found):
            found.append((d, x))
    found.sort(key=lambda t: -t[0])
    return [{"desirability": d, "coded": x.tolist()} for d, x in found[:20]]


def _pick_origin(pick: str, reference, factors: list, sols: list[dict]) -> np.ndarray:
    k = len(factors)
    if pick == "reference":
        if reference is None:
            raise RicecalError("pick 'reference': give the reference point")
        if isinstance(reference, Mapping):
            missing = [f.name for f in factors if f.name not in reference]
            if missing:
                raise RicecalError(f"reference: missing {missing}")
            reference = [reference[f.name] for f in factors]
        if len(reference) != k:
            raise RicecalError(f"reference: need {k} values")
        return np.array([f.to_coded(float(v)) for f, v in zip(factors, reference, strict=True)])
    if pick == "desirability" and sols:
        return np.array(sols[0]["coded"])
    return np.zeros(k)


def _nearest_on_target(fits, targeted: dict[str, Goal], origin: np.ndarray, lo: float,
                       hi: float, k: int, thorough: bool = True) -> tuple[np.ndarray, bool]:
    """Point of the box nearest ``origin`` where every targeted model hits its target."""
    scale = {n: max(abs(g.upper - g.lower), 1e-300) for n, g in targeted.items()}
    cons = [{"type": "eq", "fun": (lambda x, n=n, g=g: (fits[n].predict_coded(x)[0] - g.target)
                                    / scale[n])} for n, g in targeted.items()]
    best = None
    starts = [np.clip(origin, lo, hi)] + [np.full(k, v) for v in (lo, hi)] + [
        np.clip(origin + d, lo, hi) for d in np.eye(k) * (hi - lo) / 2]
    if not thorough:
        starts = starts[:1]
    for x0 in starts:
        res = optimize.minimize(lambda x: float(((x - origin) ** 2).sum()), x0, method="SLSQP",
                                bounds=[(lo, hi)] * k, constraints=cons,
                                options={"ftol": 1e-14, "maxiter": 500})
        x = np.clip(res.x, lo, hi)
        miss = max(abs(c["fun"](x)) for c in cons)
        cand = (miss > 1e-7, float(((x - origin) ** 2).sum()), miss, x)
        if best is None or cand[:2] < best[:2]:
            best = cand
    if best[0]:
        # not reachable: minimise the scaled miss instead
        res = optimize.minimize(lambda x: sum(c["fun"](x) ** 2 for c in cons), best[3],
                                method="L-BFGS-B", bounds=[(lo, hi)] * k)
        return np.clip(res.x, lo, hi), False
    return best[3], True


def _grad(fit: FitResult, x: np.ndarray, h: float = 1e-6) -> np.ndarray:
    e = np.eye(len(x)) * h
    return np.array([(fit.predict_coded(x + d)[0] - fit.predict_coded(x - d)[0]) / (2 * h)
                     for d in e])


def _trace(fit: FitResult, target: float, lo: float, hi: float, n: int) -> np.ndarray:
    """Points of the iso-response curve ``yhat = target`` in the square [lo, hi]^2, ordered."""
    grid = np.linspace(lo, hi, n)
    u = np.linspace(lo, hi, 5)
    pts = []
    for axis in (0, 1):
        # for fixed x[axis] = v, yhat is a polynomial in the other coordinate: get its exact
        # coefficients from 5 samples (degree <= 4), then its real roots inside the range
        deg = max((t[1 - axis] for t in fit.terms), default=0)
        if deg == 0:
            continue
        x = np.empty((n * 5, 2))
        x[:, axis], x[:, 1 - axis] = np.repeat(grid, 5), np.tile(u, n)
        values = (fit.predict_coded(x) - target).reshape(n, 5)
        coefs = values @ np.linalg.pinv(np.vander(u, deg + 1)).T
        for v, c in zip(grid, coefs, strict=True):
            if np.allclose(c[:-1], 0, atol=1e-12 * max(1.0, abs(c[-1]))):
                continue
            for r in np.roots(np.trim_zeros(np.where(np.abs(c) < 1e-14, 0.0, c), "f")):
                if abs(r.imag) < 1e-9 and lo - 1e-12 <= r.real <= hi + 1e-12:
                    p = [0.0, 0.0]
                    p[axis], p[1 - axis] = v, float(np.clip(r.real, lo, hi))
                    pts.append(p)
    if not pts:
        return np.empty((0, 2))
    pts = np.unique(np.round(np.array(pts), 12), axis=0)
    return _chain(pts)


def _chain(pts: np.ndarray) -> np.ndarray:
    """Order points along the curve by greedy nearest neighbour from an end point."""
    left = list(range(len(pts)))
    start = int(np.argmin(pts[:, 0] + 1e-3 * pts[:, 1]))
    order = [start]
    left.remove(start)
    while left:
        d = np.linalg.norm(pts[left] - pts[order[-1]], axis=1)
        order.append(left.pop(int(np.argmin(d))))
    return pts[order]


def _sample_set(fits, targeted, lo: float, hi: float, k: int, rng: np.random.Generator,
                n: int = 60) -> np.ndarray:
    """Points of the target set: projections of random points of the box onto it."""
    out = []
    for origin in rng.uniform(lo, hi, size=(n, k)):
        x, ok = _nearest_on_target(fits, targeted, origin, lo, hi, k, thorough=False)
        if ok:
            out.append(x)
    return np.unique(np.round(np.array(out), 9), axis=0) if out else np.empty((0, k))
