"""Rolling-friction lever arms of a multi-sphere seed: EDEM's coefficients in LIGGGHTS terms.

EDEM's standard rolling friction (the paper's software) applies at every contact the torque
``mu_r * F_n * R_i`` against the particle's own rotation, with ``R_i`` the distance from the
contact point to the particle's centre of mass. LIGGGHTS' ``epsd2`` and ``cdt`` models cap
the torque at ``mu_r * F_n * r_eff`` with the contacting *spheres'* effective radius
(``r1 r2 / (r1 + r2)`` between two spheres, ``r`` against a wall). For an elongated
multi-sphere seed ``R_i`` is several sphere radii, so the same coefficient resists rolling
several times more in EDEM. Equal mean torque at equal normal force gives the factor
``mean(R_i) / mean(r_eff)`` by which an EDEM coefficient is multiplied for LIGGGHTS.

The means are taken over the seed's exposed surface, sampled uniformly by area (contacts
land anywhere on it); they are magnitude equivalents only: EDEM's torque opposes the
particle's own rotation, LIGGGHTS' the relative rotation of the two spheres.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ricecal.errors import RicecalError
from ricecal.seed.volume import union_volume_mc


@dataclass(frozen=True)
class RollingLever:
    """Mean lever arms over a seed's surface and the EDEM-to-LIGGGHTS factors."""

    arm: float  # mean distance from a surface point to the centre of mass (m)
    radius: float  # mean radius of the sphere a surface point lies on (m)
    pair_radius: float  # mean r1 r2 / (r1 + r2) of two independent surface points (m)

    @property
    def seed_wall_factor(self) -> float:
        """LIGGGHTS coefficient per EDEM coefficient, seed against a wall (r_eff = r)."""
        return self.arm / self.radius

    @property
    def seed_seed_factor(self) -> float:
        """LIGGGHTS coefficient per EDEM coefficient, seed against seed (both arms count)."""
        return self.arm / self.pair_radius

    def to_dict(self) -> dict:
        return asdict(self) | {"seed_wall_factor": self.seed_wall_factor,
                               "seed_seed_factor": self.seed_seed_factor}


def _surface_points(centers: np.ndarray, radii: np.ndarray, n: int,
                    rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Points uniform by area on the union's exposed surface, and the sphere of each."""
    owner = rng.choice(len(radii), size=n, p=radii**2 / (radii**2).sum())
    v = rng.normal(size=(n, 3))
    v /= np.linalg.norm(v, axis=1)[:, None]
    pts = centers[owner] + radii[owner, None] * v
    dist = np.linalg.norm(pts[:, None, :] - centers[None, :, :], axis=2)
    inside = dist < radii[None, :] * (1 - 1e-9)
    inside[np.arange(n), owner] = False
    keep = ~inside.any(axis=1)
    return pts[keep], owner[keep]


def rolling_lever(centers: np.ndarray, radii: np.ndarray, *, samples: int = 100_000,
                  seed: int = 0) -> RollingLever:
    """Mean lever arms of a multi-sphere particle (sphere centres ``(n, 3)``, radii, metres)."""
    c = np.asarray(centers, dtype=float).reshape(-1, 3)
    r = np.asarray(radii, dtype=float).ravel()
    if len(r) == 0 or len(r) != len(c) or not (r > 0).all():
        raise RicecalError("rolling_lever: need matching centres and positive radii")
    rng = np.random.default_rng(seed)
    pts, owner = _surface_points(c, r, samples, rng)
    com = union_volume_mc(c, r, samples, seed=seed)[1]
    rs = r[owner]
    partner = rng.permutation(rs)
    return RollingLever(arm=float(np.linalg.norm(pts - com, axis=1).mean()),
                        radius=float(rs.mean()),
                        pair_radius=float((rs * partner / (rs + partner)).mean()))
