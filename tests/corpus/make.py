#!/usr/bin/env python3
"""Makes the project's own test corpus from `trlb generate`.

    python3 tests/corpus/make.py [TRLB_BINARY]      (default: target/release/trlb)

Every file of the corpus comes from one `trlb generate SPEC --seed S` run, recorded in
`specs.tsv` beside this script (file, spec, seed, what was taken from the generated instance).
The files are written in three formats, so that a fresh clone can exercise every reader:

- `instances/*.json`: trlb-instance/1, exactly as `trlb generate` writes it;
- `trlb/{disks,cuboids}/D=<d>/n=<n>/<k>_<n>_<d>.json`: TRLB-style arrangement files (the layout
  and fields of the TRLB benchmark folders, docs/formats.md): files 2s and 2s+1 are the start
  and the goal of seed s, so any two files of a folder form an instance;
- `hetetoro/instances/<class>/Density=<d>/numObjs=<n>/<k>_<n>_<d>.json` with the outlines of
  their polygons in `hetetoro/shapes/`: heteTORO-style instance files.

Outlines are scaled by powers of two (exact in binary floating point), so an imported heteTORO
file has exactly the generated polygons.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

# TRLB-style cells: (family folder, generator spec without n/density, density, n, seeds).
# Seeds s give files 2s and 2s+1.
DISCS = "discs:sizes=equal"
CUBOIDS = "rectangles:sizes=equal:aspect=0.3"
TRLB_CELLS = (
    [("disks", DISCS, 0.2, n, 2) for n in (10, 20, 30)]
    + [("disks", DISCS, 0.3, n, 3 if n == 10 else 2) for n in (10, 20, 40, 100)]
    + [("disks", DISCS, 0.4, n, 2) for n in (10, 20, 30)]
    + [("disks", DISCS, 0.5, n, 3 if n == 5 else 2) for n in (5, 10, 20, 30, 40, 90, 100)]
    + [("cuboids", CUBOIDS, 0.2, n, 2) for n in (10, 20)]
    + [("cuboids", CUBOIDS, 0.3, n, 2) for n in (10, 15)]
)

# heteTORO-style classes: (class, spec without n/density, density, n, seeds).
HETETORO_CELLS = [
    ("mixed_shapes", "mixed", 0.3, 10, 2),
    ("mixed_shapes", "mixed", 0.4, 16, 1),
    ("library_polygons", "polygons", 0.3, 12, 2),
    ("blocks", "rectangles:aspect=0.5:sizes=mixed", 0.4, 10, 2),
    ("ellipses", "ellipses", 0.3, 10, 1),
]

# trlb-instance/1 files: (file stem, full spec, seed).
INSTANCES = [
    ("discs-dense-0.6-n40", "discs:n=40:density=0.6", 0),
    ("discs-sparse-0.2-n60", "discs:n=60:density=0.2", 1),
    ("dense-small-0.5-n6", "dense-small:n=6:density=0.5", 0),
    ("lattice-n15", "lattice:n=15", 2),
    ("rectangles-0.4-n20", "rectangles:n=20:density=0.4", 3),
    ("ellipses-0.4-n12", "ellipses:n=12:density=0.4", 4),
    ("polygons-0.4-n12", "polygons:n=12:density=0.4", 5),
    ("mixed-0.5-n20", "mixed:n=20:density=0.5", 6),
]


def generate(trlb: str, spec: str, seed: int) -> dict:
    out = subprocess.run([trlb, "generate", spec, "--seed", str(seed)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def dump(path: Path, value) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(value, separators=(",", ":")) + "\n")


def pow2_at_least(x: float) -> float:
    return 2.0 ** math.ceil(math.log2(x))


def trlb_arrangement(inst: dict, side: str, family: str, density: float) -> dict:
    objs = inst["objects"]
    shape = objs[0]["shape"]
    head = {
        "Workspace_Density": density,
        "Workspace_Height": inst["workspace"]["height"],
        "Workspace_Width": inst["workspace"]["width"],
        "number_of_objects": len(objs),
    }
    if family == "disks":
        assert all(o["shape"] == shape for o in objs), "TRLB disc files need equal discs"
        return {"Object_Radius": shape["radius"], "Object_Shape": "disc", **head,
                "point_list": [o[side][:2] for o in objs]}
    assert all(o["shape"] == shape for o in objs), "TRLB cuboid files need equal rectangles"
    return {"Object_Length": shape["length"], "Object_Shape": "cuboid", "Object_Width": shape["width"], **head,
            "point_list": [o[side][:3] for o in objs]}


def hetetoro_object(o: dict, shapes: dict, stem: str) -> dict:
    s = o["shape"]
    pose = lambda p: [p[0], p[1], p[2] if len(p) > 2 else 0.0]
    if s["kind"] == "disc":
        kind, length, width = "disc", 2 * s["radius"], 2 * s["radius"]
    elif s["kind"] == "ellipse":
        kind, length, width = "disc", s["length"], s["width"]
    elif s["kind"] == "rectangle":
        kind, length, width = "cuboid", s["length"], s["width"]
    else:
        pts = s["points"]
        scale = pow2_at_least(max(max(abs(x), abs(y)) for x, y in pts))
        outline = [[x / scale, y / scale] for x, y in pts]
        key = json.dumps(outline)
        if key not in shapes:
            shapes[key] = f"{stem}{len(shapes)}"
        kind, length, width = shapes[key], scale, scale
    return {"Object_Shape": kind, "Object_Length": length, "Object_Width": width,
            "initial_pose": pose(o["start"]), "goal_pose": pose(o["goal"])}


def main() -> None:
    trlb = sys.argv[1] if len(sys.argv) > 1 else "target/release/trlb"
    rows = [("file", "spec", "seed", "taken")]
    for family, spec, d, n, seeds in TRLB_CELLS:
        cell = HERE / "trlb" / family / f"D={d}" / f"n={n}"
        for s in range(seeds):
            full = f"{spec}:n={n}:density={d}"
            inst = generate(trlb, full, s)
            for k, side in ((2 * s, "start"), (2 * s + 1, "goal")):
                path = cell / f"{k}_{n}_{d}.json"
                dump(path, trlb_arrangement(inst, side, family, d))
                rows.append((str(path.relative_to(HERE)), full, str(s), side))
    shapes: dict = {}
    for cls, spec, d, n, seeds in HETETORO_CELLS:
        for s in range(seeds):
            full = f"{spec}:n={n}:density={d}"
            inst = generate(trlb, full, s)
            value = {"Workspace_Width": inst["workspace"]["width"], "Workspace_Height": inst["workspace"]["height"],
                     "Workspace_Density": d, "number_of_objects": n,
                     "object_list": [hetetoro_object(o, shapes, "trlb_outline_") for o in inst["objects"]]}
            path = HERE / "hetetoro" / "instances" / cls / f"Density={d:.2f}" / f"numObjs={n}" / f"{s}_{n}_{d:.2f}.json"
            dump(path, value)
            rows.append((str(path.relative_to(HERE)), full, str(s), "whole instance"))
    for key, name in shapes.items():
        dump(HERE / "hetetoro" / "shapes" / f"{name}.json", {"center": [0, 0], "points": json.loads(key), "radius": 1.0})
    for stem, spec, seed in INSTANCES:
        path = HERE / "instances" / f"{stem}.json"
        out = subprocess.run([trlb, "generate", spec, "--seed", str(seed)], check=True, capture_output=True, text=True)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(out.stdout)
        rows.append((str(path.relative_to(HERE)), spec, str(seed), "as written"))
    (HERE / "specs.tsv").write_text("".join("\t".join(r) + "\n" for r in rows))
    total = sum(p.stat().st_size for p in HERE.rglob("*.json"))
    print(f"{len(rows) - 1} files, {len(shapes)} outlines, {total / 1024:.0f} KiB of JSON")


if __name__ == "__main__":
    main()
