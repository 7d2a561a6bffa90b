"""An annotated copy of a measured image: boundary, fitted points, fitted line, angle."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from ricecal.angle.image import ImageInput, load_gray
from ricecal.angle.result import AngleResult
from ricecal.errors import RicecalError

BLUE, GREEN, RED = (255, 128, 0), (0, 200, 0), (0, 0, 255)


def _rows(h: np.ndarray, height: int) -> np.ndarray:
    return np.round(height - 1 - h).astype(int)


def annotate(image: ImageInput, result: AngleResult, out: str | Path) -> Path:
    """Write ``out`` (PNG): the image with the boundary (blue), the fitted points (green), the
    fitted line over the fit range (red) and the angle; returns the path written."""
    gray, _ = load_gray(image)
    canvas = cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR)
    height = canvas.shape[0]
    for points, colour in ((result.profile, BLUE), (result.points, GREEN)):
        cols = np.round(points[:, 0]).astype(int)
        rows = _rows(points[:, 1], height)
        ok = (cols >= 0) & (cols < canvas.shape[1]) & (rows >= 0) & (rows < height)
        canvas[rows[ok], cols[ok]] = colour
    s0, s1 = result.fit_range
    ends = [(s, result.intercept + result.slope * s) for s in (s0, s1)]
    p0, p1 = ((int(round(s)), int(_rows(np.array(h), height))) for s, h in ends)
    cv2.line(canvas, p0, p1, RED, 2, cv2.LINE_AA)
    text = f"{result.angle_deg:.2f} deg (falls {result.direction}, rms {result.residual:.2f} px)"
    scale = max(0.3, min(height, canvas.shape[1]) / 900)
    thick = 1 if scale < 0.6 else 2
    cv2.putText(canvas, text, (5, int(30 * scale) + 5), cv2.FONT_HERSHEY_SIMPLEX, scale, RED, thick)
    out = Path(out)
    if not cv2.imwrite(str(out), canvas):
        raise RicecalError(f"{out}: cannot write the annotated image")
    return out
