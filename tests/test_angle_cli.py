"""``ricecal angle`` on a photo file and on a LIGGGHTS dump, through the real command line."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from test_angle_image import synth_photo
from test_angle_particles import rsa_pile

from ricecal.cli import main


def write_dump(path: Path, frames: list[tuple[int, np.ndarray, np.ndarray]]) -> None:
    """A LIGGGHTS ``dump custom`` text file: id type x y z vx vy vz radius."""
    lines = []
    for step, pos, rad in frames:
        lo, hi = pos.min(axis=0) - 2, pos.max(axis=0) + 2
        lines += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(pos))]
        lines.append("ITEM: BOX BOUNDS ff ff ff")
        lines += [f"{a:.6e} {b:.6e}" for a, b in zip(lo, hi, strict=True)]
        lines.append("ITEM: ATOMS id type x y z vx vy vz radius")
        for i, (p, r) in enumerate(zip(pos, rad, strict=True)):
            lines.append(f"{i + 1} 1 {p[0]:.6e} {p[1]:.6e} {p[2]:.6e} 0 0 0 {r:.6e}")
    path.write_text("\n".join(lines) + "\n")


def test_image_json(tmp_path, capsys):
    theta = 41.41
    path = tmp_path / "pile.png"
    cv2.imwrite(str(path), synth_photo(theta, seed=8))
    out_png = tmp_path / "annotated.png"
    assert main(["angle", str(path), "--json", "--annotate", str(out_png), "--points"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert abs(data["angle_deg"] - theta) < 1.0
    assert data["direction"] == "right"
    assert data["n_points"] == len(data["points"]) > 100
    assert cv2.imread(str(out_png)) is not None


def test_image_text_and_errors(tmp_path, capsys):
    path = tmp_path / "pile.png"
    cv2.imwrite(str(path), synth_photo(30.0, seed=8, mirror=True))
    assert main(["angle", str(path)]) == 0
    assert "falls left" in capsys.readouterr().out
    bad = tmp_path / "broken.jpg"
    bad.write_bytes(b"\xff\xd8\xff\xe0 truncated")
    assert main(["angle", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "broken.jpg" in err and err.count("\n") == 0
    assert main(["angle"]) == 2
    assert main(["angle", str(path), "--threshold", "300"]) == 2
    assert main(["angle", str(path), "--dump", str(path)]) == 2


def test_replicate_images_are_averaged(tmp_path, capsys):
    thetas = [40.0, 41.0, 43.0]  # mean 41.33, sd 1.528
    paths = []
    for k, theta in enumerate(thetas):
        paths.append(tmp_path / f"rep{k}.png")
        cv2.imwrite(str(paths[-1]), synth_photo(theta, seed=20 + k))
    assert main(["angle", *map(str, paths), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["n_images"] == 3 and len(data["images"]) == 3
    assert abs(data["angle_deg"] - 41.333) < 0.6
    assert abs(data["angle_sd_deg"] - 1.528) < 0.6
    assert main(["angle", *map(str, paths), "--annotate", str(tmp_path / "a.png")]) == 2


def test_dump_measured_both_ways(tmp_path, capsys):
    theta = 35.0
    pts, rad = rsa_pile(theta, seed=4)
    rng = np.random.default_rng(0)
    early = pts + rng.normal(0, 5, pts.shape)  # an earlier frame, not a pile at this angle
    dump = tmp_path / "dump.stack"
    write_dump(dump, [(1000, early, rad), (5000, pts * 1e-3, rad * 1e-3)])  # metres
    render = tmp_path / "side.png"
    code = main(["angle", "--dump", str(dump), "--json", "--render", str(render)])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["timestep"] == 5000 and data["n_particles"] == len(pts)
    assert abs(data["angle_deg"] - theta) < 1.0
    assert abs(data["angle_particles_deg"] - theta) < 1.0
    assert data["image"]["method"] == "image" and data["particles"]["method"] == "particles"
    assert cv2.imread(str(render)) is not None
    # --depth-range keeps the middle of the box only (depth is y here, 0-16 in the builder)
    assert main(["angle", "--dump", str(dump), "--json", "--depth-range", "0.004", "0.012"]) == 0
    middle = json.loads(capsys.readouterr().out)
    assert 0.3 * len(pts) < middle["n_particles"] < 0.7 * len(pts)
    assert abs(middle["angle_particles_deg"] - theta) < 1.5
    assert main(["angle", "--dump", str(dump), "--depth-range", "5", "6"]) == 2


def test_dump_without_radius_is_an_error(tmp_path, capsys):
    dump = tmp_path / "noradius.dump"
    dump.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
        "0 1\n0 1\n0 1\nITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n"
    )
    assert main(["angle", "--dump", str(dump)]) == 2
    assert "noradius.dump" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["angle", "--dump", str(dump), "--axis", "w"])
