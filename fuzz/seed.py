#!/usr/bin/env python3
"""Builds the seed corpora of the fuzz targets that have no committed corpus, in
fuzz/corpus/<target>/ (ignored by git):

- import_trlb_pair: start text, NUL byte, goal text, from the shared TRLB arrangement files
  (disks and cuboids, at most 30 objects): pairs of one folder, a few mismatched pairs;
- import_hetetoro: instance text, NUL byte, the text of the first named shape it uses (when it
  uses one), from the shared heteTORO instances (at most 30 objects, every class);
- geometry_overlap: random bytes (fixed seed).

A few small hand-written seeds are always added, so the corpora are not empty where the
shared benchmarks are missing. Deterministic: same files every run.

Usage: python3 fuzz/seed.py [--benchmarks DIR] [--max N]
(DIR defaults to ../shared/benchmarks beside the repository; N files per target, default 30.)
"""

import argparse
import hashlib
import json
import random
import sys
from pathlib import Path

FUZZ = Path(__file__).resolve().parent
REPO = FUZZ.parent

PAIR_SEEDS = [
    (
        '{"Object_Shape": "disc", "Object_Radius": 10, "Workspace_Width": 100, '
        '"Workspace_Height": 100, "number_of_objects": 2, "point_list": [[20, 20], [60, 20]]}',
        '{"Object_Shape": "disc", "Object_Radius": 10, "Workspace_Width": 100, '
        '"Workspace_Height": 100, "number_of_objects": 2, "point_list": [[20, 60], [60, 60]]}',
    ),
    (
        '{"Object_Shape": "cuboid", "Object_Length": 30, "Object_Width": 9, "Workspace_Width": 100, '
        '"Workspace_Height": 100, "point_list": [[20, 20, 0.5], [60, 20, 3.0]]}',
        '{"Object_Shape": "cuboid", "Object_Length": 30, "Object_Width": 9, "Workspace_Width": 100, '
        '"Workspace_Height": 100, "point_list": [[20, 60, 1.5], [60, 60, -3.0]]}',
    ),
]

HETETORO_SEEDS = [
    (
        '{"Workspace_Width": 100, "Workspace_Height": 100, "object_list": ['
        '{"Object_Shape": "cuboid", "Object_Length": 10, "Object_Width": 5, '
        '"initial_pose": [10, 10, 0], "goal_pose": [50, 50, 0]}, '
        '{"Object_Shape": "disc", "Object_Length": 10, "Object_Width": 6, '
        '"initial_pose": [30, 10, 1], "goal_pose": [70, 50, 2]}, '
        '{"Object_Shape": "tee", "Object_Length": 10, "Object_Width": 10, '
        '"initial_pose": [60, 10, 0], "goal_pose": [20, 70, 3]}]}',
        '{"center": [0, 0], "radius": 0.5, "points": [[-0.5, 0.2], [-0.5, 0.5], [0.5, 0.5], '
        '[0.5, 0.2], [0.1, 0.2], [0.1, -0.5], [-0.1, -0.5], [-0.1, 0.2]]}',
    ),
]


def write(folder: Path, data: bytes) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / hashlib.sha1(data).hexdigest()).write_bytes(data)


def objects_in(path: Path) -> int:
    # .../n=<objects>/... or .../numObjs=<objects>/...
    for part in path.parts:
        for key in ("n=", "numObjs="):
            if part.startswith(key) and part[len(key):].isdigit():
                return int(part[len(key):])
    return 0


def trlb_pairs(root: Path, rng: random.Random, limit: int):
    files = sorted(p for p in root.glob("*/D=*/n=*/*.json") if objects_in(p) <= 30)
    by_dir = {}
    for p in files:
        by_dir.setdefault(p.parent, []).append(p)
    dirs = sorted(by_dir)
    rng.shuffle(dirs)
    out = []
    for d in dirs[: max(0, limit - 4)]:
        a, b = rng.sample(by_dir[d], 2)
        out.append((a.read_text(), b.read_text()))
    # A few mismatched pairs (other count, other shape): errors the reader must explain.
    for _ in range(min(4, limit)):
        if len(files) >= 2:
            a, b = rng.sample(files, 2)
            out.append((a.read_text(), b.read_text()))
    return out


def hetetoro_seeds(root: Path, rng: random.Random, limit: int):
    files = sorted(p for p in (root / "instances").glob("*/*/*/*.json") if objects_in(p) <= 30)
    by_class = {}
    for p in files:
        cls = p.relative_to(root / "instances").parts[0]
        by_class.setdefault(cls, []).append(p)
    picked = []
    for cls in sorted(by_class):
        picked.extend(rng.sample(by_class[cls], min(2, len(by_class[cls]))))
    rng.shuffle(picked)
    out = []
    for p in picked[:limit]:
        text = p.read_text()
        shape = None
        try:
            for o in json.loads(text).get("object_list", []):
                name = o.get("Object_Shape")
                if name not in ("cuboid", "disc"):
                    f = root / "shapes" / f"{name}.json"
                    if f.is_file():
                        shape = f.read_text()
                    break
        except (ValueError, AttributeError):
            pass
        out.append((text, shape))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--benchmarks", type=Path, default=REPO.parent / "shared" / "benchmarks")
    ap.add_argument("--max", type=int, default=30)
    args = ap.parse_args()
    rng = random.Random(10)
    corpus = FUZZ / "corpus"

    pairs = list(PAIR_SEEDS)
    trlb = args.benchmarks / "trlb"
    if trlb.is_dir():
        pairs += trlb_pairs(trlb, rng, args.max)
    else:
        print(f"seed.py: {trlb} not found; built-in TRLB seeds only", file=sys.stderr)
    for s, g in pairs:
        write(corpus / "import_trlb_pair", s.encode() + b"\0" + g.encode())

    het = list(HETETORO_SEEDS)
    hroot = args.benchmarks / "hetetoro"
    if hroot.is_dir():
        het += hetetoro_seeds(hroot, rng, args.max)
    else:
        print(f"seed.py: {hroot} not found; built-in heteTORO seeds only", file=sys.stderr)
    for text, shape in het:
        data = text.encode() + (b"\0" + shape.encode() if shape is not None else b"")
        write(corpus / "import_hetetoro", data)

    for _ in range(args.max):
        n = rng.randint(16, 400)
        write(corpus / "geometry_overlap", bytes(rng.randrange(256) for _ in range(n)))

    for t in ("import_trlb_pair", "import_hetetoro", "geometry_overlap"):
        print(f"seed.py: {len(list((corpus / t).iterdir()))} files in fuzz/corpus/{t}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
