"""``ricecal geometry``: write the STL meshes (stacking box, shear blade, holding cylinder)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ricecal.errors import RicecalError
from ricecal.geometry import (
    build_stacking_box,
    check_mesh,
    holding_cylinder,
    shear_blade,
    write_stl,
)
from ricecal.physical.stacking import PARAMETERS, plan
from ricecal.render import check_value

NAME = "geometry"
HELP = "write the STL meshes of the stacking box (sized from the seed count) and shear tools"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="geometry", help="output folder (default geometry/)")
    parser.add_argument("--seeds", type=int, default=600, help="seed count the box holds")
    parser.add_argument("--spheres", type=int, default=PARAMETERS["seed_spheres"].default,
                        help="matrix sphere stations per seed (default: the deck's)")
    parser.add_argument("--depth-seeds", type=float, default=3.0,
                        help="box depth in seed lengths")
    parser.add_argument("--aspect", type=float, default=1.0, help="bed height / box length")
    parser.add_argument("--check", action="store_true", help="only validate, write nothing")


def run(args: argparse.Namespace) -> int:
    chosen = {"n_seeds": args.seeds, "seed_spheres": args.spheres,
              "box_depth_seeds": args.depth_seeds, "fill_aspect": args.aspect}
    for name, value in chosen.items():
        check_value(name, value, PARAMETERS[name])
    box = plan(chosen).box
    meshes = {f"stacking_{k}": m for k, m in build_stacking_box(box).items()}
    meshes["shear_blade"] = shear_blade()
    meshes["holding_cylinder"] = holding_cylinder()
    inside = {
        "stacking_floor": [box.length / 2, box.depth / 2, 1.0],
        "stacking_walls": [box.length, box.depth / 2, box.wall_height / 2],
        "stacking_baffle": [0.0, box.depth / 2, box.wall_height / 2],
        "stacking_insertion": [box.length / 2, box.depth / 2, 1.0],
        "holding_cylinder": [3.0e-3, 0.0, 0.0],
    }
    for name, mesh in meshes.items():
        problems = check_mesh(mesh, closed=name == "shear_blade", inside_point=inside.get(name))
        if problems:
            raise RicecalError(f"geometry {name}: {'; '.join(problems)}")
    print(f"stacking box for {args.seeds} seeds: length {box.length * 1e3:.1f} mm, depth "
          f"{box.depth * 1e3:.1f} mm, bed {box.fill_height * 1e3:.1f} mm, walls "
          f"{box.wall_height * 1e3:.1f} mm, run-out {box.run_out * 1e3:.1f} mm")
    for name, mesh in meshes.items():
        if args.check:
            print(f"{name}: {len(mesh.triangles)} triangles, ok")
            continue
        path = write_stl(mesh, Path(args.out) / f"{name}.stl")
        print(f"{path}: {len(mesh.triangles)} triangles, area {mesh.area() * 1e6:.2f} mm^2")
    return 0
