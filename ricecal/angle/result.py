"""The outcome of one angle-of-repose measurement."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

Direction = Literal["left", "right"]


@dataclass(frozen=True)
class AngleResult:
    """A line fitted to the straight part of a pile's free surface.

    The surface is a profile ``h(s)``: ``s`` horizontal (image column, or the particles' slope
    axis), ``h`` height (pixels above the image's bottom row, or the ``up`` coordinate). The
    fitted line is ``h = intercept + slope * s``; ``direction`` is the side the pile falls to
    (``"right"`` when ``h`` decreases with ``s``). ``residual`` is the RMS vertical distance of
    the fitted points from the line, in ``units``. ``fit_range`` is the ``s`` interval and
    ``height_range`` the ``h`` interval of the points fitted. ``points`` (fitted) and
    ``profile`` (the whole boundary) are ``(n, 2)`` arrays of ``(s, h)``.
    """

    angle_deg: float
    direction: Direction
    residual: float
    n_points: int
    fit_range: tuple[float, float]
    height_range: tuple[float, float]
    slope: float
    intercept: float
    units: str
    method: str
    points: np.ndarray = field(repr=False, compare=False)
    profile: np.ndarray = field(repr=False, compare=False)
    extra: dict[str, Any] = field(default_factory=dict, compare=False)

    def to_dict(self, *, points: bool = False) -> dict[str, Any]:
        """A JSON-ready dict; ``points=True`` adds the fitted boundary points."""
        out: dict[str, Any] = {
            "angle_deg": round(float(self.angle_deg), 4),
            "direction": self.direction,
            "residual": float(self.residual),
            "n_points": int(self.n_points),
            "fit_range": [float(v) for v in self.fit_range],
            "height_range": [float(v) for v in self.height_range],
            "slope": float(self.slope),
            "intercept": float(self.intercept),
            "units": self.units,
            "method": self.method,
            "n_profile": int(len(self.profile)),
        }
        out.update(self.extra)
        if points:
            out["points"] = np.asarray(self.points, dtype=float).round(4).tolist()
        return out
