"""Angle of repose from images, against synthetic pile photos drawn at known angles.

Each synthetic photo is a front view of a side-wall collapse pile like the paper's: a wall on
the left, a plateau, a straight slope at the known angle falling to the right, a rounded crest
(morphological opening with a disc) and a rounded, concave toe (closing of pile + floor with a
disc), rice-grain texture (random ellipses, some poking out of the surface), loose grains lying
past the toe, uneven lighting and Gaussian noise. Mirroring gives the other slope direction.
"""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import pytest

from ricecal.angle import annotate, measure_image
from ricecal.errors import RicecalError

W, H = 1200, 800
FLOOR = 700  # floor row
WALL = 60  # wall column


def _within(mask: np.ndarray, radius: float) -> np.ndarray:
    """Pixels within ``radius`` of the set ``mask`` (dilation by a disc, Euclidean)."""
    dist = cv2.distanceTransform((~mask).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return dist <= radius


def _open(mask: np.ndarray, radius: float) -> np.ndarray:
    inner = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return _within(inner > radius, radius)


def _close(mask: np.ndarray, radius: float) -> np.ndarray:
    return ~_open(~mask, radius)


def pile_mask(theta_deg: float, rounding: int) -> tuple[np.ndarray, float]:
    """Pile region (boolean) with the slope at ``theta_deg`` and the toe column."""
    tan = math.tan(math.radians(theta_deg))
    plateau = 140.0
    height = min(480.0, (W - WALL - plateau - 260.0) * tan)
    crest = WALL + plateau
    toe = crest + height / tan
    shift = 4  # sub-pixel polygon vertices
    poly = np.array([[WALL, FLOOR], [WALL, FLOOR - height], [crest, FLOOR - height], [toe, FLOOR]])
    canvas = np.zeros((H, W), np.uint8)
    cv2.fillPoly(canvas, [np.round(poly * 2**shift).astype(np.int32)], 1, cv2.LINE_8, shift)
    mask = canvas.astype(bool)
    if rounding:  # round the crest (opening), then the concave toe (closing with the floor)
        mask = _open(mask, rounding)
        mask[FLOOR:, :] = True
        mask[:, :WALL] = True
        mask = _close(mask, rounding)
        mask[FLOOR:, :] = False
        mask[:, :WALL] = False
    return mask, toe


def synth_photo(
    theta_deg: float,
    *,
    seed: int = 0,
    rounding: int = 70,
    noise: float = 12.0,
    loose: int = 10,
    floor_strip: bool = False,
    mirror: bool = False,
    invert: bool = False,
) -> np.ndarray:
    """A grayscale photo of a pile whose straight slope is at ``theta_deg``."""
    rng = np.random.default_rng(seed)
    mask, toe = pile_mask(theta_deg, rounding)
    yy, xx = np.mgrid[0:H, 0:W]
    img = 175.0 + 55.0 * xx / W + 15.0 * yy / H  # uneven lighting
    if floor_strip:
        img[FLOOR:, :] = 95.0
    img[mask] = 75.0
    canvas = img.astype(np.float32)
    ys, xs = np.nonzero(mask)
    pick = rng.choice(len(xs), size=6000, replace=True)
    grains = list(zip(xs[pick], ys[pick], strict=True))
    for k in range(loose):  # loose grains lying on the floor past the toe
        grains.append((int(toe + 60 + (W - toe - 90) * (k + 0.5) / loose), FLOOR - 7))
    for k, (x, y) in enumerate(grains):
        angle = 0.0 if k >= len(pick) else float(rng.uniform(0, 180))
        shade = float(rng.uniform(35, 140))
        cv2.ellipse(canvas, (int(x), int(y)), (15, 6), angle, 0, 360, shade, -1, cv2.LINE_AA)
        cv2.ellipse(canvas, (int(x), int(y)), (15, 6), angle, 0, 360, 30.0, 1, cv2.LINE_AA)
    canvas += rng.normal(0.0, noise, canvas.shape).astype(np.float32)
    out = np.clip(canvas, 0, 255).astype(np.uint8)
    if mirror:
        out = out[:, ::-1].copy()
    if invert:
        out = 255 - out
    return out


ANGLES = [25.0, 30.0, 35.0, 41.41, 45.0, 50.0]


@pytest.mark.parametrize("theta", ANGLES)
def test_recovers_angle_falling_right(theta):
    result = measure_image(synth_photo(theta, seed=int(theta)))
    assert result.direction == "right"
    assert abs(result.angle_deg - theta) < 1.0


@pytest.mark.parametrize("theta", [25.0, 41.41, 50.0])
def test_recovers_angle_falling_left(theta):
    result = measure_image(synth_photo(theta, seed=3, mirror=True))
    assert result.direction == "left"
    assert abs(result.angle_deg - theta) < 1.0


@pytest.mark.parametrize("theta", [30.0, 45.0])
def test_light_pile_on_dark_background_and_floor_strip(theta):
    light = measure_image(synth_photo(theta, seed=5, invert=True))
    strip = measure_image(synth_photo(theta, seed=6, floor_strip=True))
    assert abs(light.angle_deg - theta) < 1.0
    assert abs(strip.angle_deg - theta) < 1.0


def test_loose_grains_past_the_toe_are_not_part_of_the_boundary():
    theta = 35.0
    _, toe = pile_mask(theta, 70)
    result = measure_image(synth_photo(theta, seed=2, loose=10))
    # grains poke out of the pile by at most a grain length; loose ones start 45 px past that
    assert result.profile[:, 0].max() < toe + 30


def test_boundary_follows_the_slope_line():
    """Fitted points lie on the drawn slope line (independent geometry), within grain size."""
    theta = 41.41
    result = measure_image(synth_photo(theta, seed=9, noise=0.0))
    tan = math.tan(math.radians(theta))
    height = min(480.0, (W - WALL - 140.0 - 260.0) * tan)
    toe = WALL + 140.0 + height / tan
    s, h = result.points[:, 0], result.points[:, 1]
    line = (H - 1 - FLOOR) + tan * (toe - s)
    poke = 15.0 / math.cos(math.radians(theta))  # a grain (15 px half-length) poking out
    assert np.all(h - line > -1.5) and np.all(h - line < poke + 1.5)
    assert result.n_points > 200


def test_annotated_image_is_written(tmp_path):
    photo = synth_photo(41.41, seed=1)
    result = measure_image(photo)
    out = annotate(photo, result, tmp_path / "annotated.png")
    saved = cv2.imread(str(out), cv2.IMREAD_COLOR)
    assert saved is not None and saved.shape == (H, W, 3)
    # the fitted line is drawn in red at its midpoint
    s_mid = int(round(sum(result.fit_range) / 2))
    row = int(round(H - 1 - (result.intercept + result.slope * s_mid)))
    patch = saved[row - 2 : row + 3, s_mid - 2 : s_mid + 3].reshape(-1, 3)
    assert ((patch[:, 2] > 200) & (patch[:, 1] < 80)).any()


def test_missing_and_corrupt_images_raise_naming_the_file(tmp_path):
    missing = tmp_path / "nope.png"
    with pytest.raises(RicecalError, match="nope.png"):
        measure_image(missing)
    corrupt = tmp_path / "bad.png"
    corrupt.write_bytes(b"\x89PNG\r\n\x1a\n this is not really a png")
    with pytest.raises(RicecalError, match=r"bad\.png.*not a readable image"):
        measure_image(corrupt)
    empty = tmp_path / "empty.jpg"
    empty.write_bytes(b"")
    with pytest.raises(RicecalError, match="empty.jpg"):
        measure_image(empty)


def test_blank_image_raises():
    with pytest.raises(RicecalError):
        measure_image(np.full((200, 300), 200, np.uint8), source="blank")


def test_file_roundtrip_and_roi(tmp_path: Path):
    theta = 35.0
    photo = synth_photo(theta, seed=4)
    path = tmp_path / "pile.png"
    cv2.imwrite(str(path), photo)
    whole = measure_image(path)
    cropped = measure_image(path, roi=(0, 100, W, H))
    assert abs(whole.angle_deg - theta) < 1.0
    assert abs(cropped.angle_deg - theta) < 1.0
    assert abs(cropped.intercept - whole.intercept) < 5  # same coordinates as the full image
    with pytest.raises(RicecalError, match="roi"):
        measure_image(path, roi=(0, 0, W + 5, H))
    # a colour JPEG (brownish seeds on a light board), as a camera would save it
    colour = cv2.merge([photo * 0.6, photo * 0.8, photo.astype(float)]).astype(np.uint8)
    jpeg = tmp_path / "pile.jpg"
    cv2.imwrite(str(jpeg), colour, [cv2.IMWRITE_JPEG_QUALITY, 70])
    assert abs(measure_image(jpeg).angle_deg - theta) < 1.0
    assert abs(measure_image(colour).angle_deg - theta) < 1.0
