"""Plan a TRLB benchmark pair from Python: load, inspect, plan, check, draw.

    python examples/python_demo.py [START.json GOAL.json] [-o plan.svg] [--planner NAME]

Without files it uses a dense 30-disc pair of the project's own corpus (tests/corpus/).
Writes the grid of the plan's steps as SVG and the plan as trlb-plan/1 JSON beside it.
"""

import argparse
import sys
from pathlib import Path

import trlb

ROOT = Path(__file__).resolve().parents[1]
CELL = ROOT / "tests" / "corpus" / "trlb" / "disks" / "D=0.5" / "n=30"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", help="START.json GOAL.json of a TRLB pair")
    parser.add_argument("-o", "--output", default="python-demo.svg", help="picture to write (SVG)")
    parser.add_argument("--planner", default=trlb.DEFAULT_PLANNER)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    if args.files and len(args.files) != 2:
        parser.error("give both START.json and GOAL.json, or neither")
    start, goal = args.files or (CELL / "0_30_0.5.json", CELL / "1_30_0.5.json")
    if not Path(start).is_file():
        print(f"error: {start} is missing", file=sys.stderr)
        return 2
    try:
        instance = trlb.Instance.from_file(start, goal)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    facts = trlb.inspect(instance)
    print(f"{instance!r}: {facts['moving']} objects to move, lower bound {facts['lower_bound']} actions")

    result = trlb.solve(instance, planner=args.planner, seed=args.seed, time_limit=10.0)
    if not result.solved:
        print(f"no plan: {result.message}", file=sys.stderr)
        return 1
    summary = trlb.check(instance, result)  # raises trlb.InvalidPlanError if it were invalid
    s = result.stats
    print(f"{s['planner']}: {s['actions']} actions ({s['buffers']} to buffers) in {s['time_s']:.3f} s; checked valid")
    print(f"running buffer {summary['running_buffer']}; first actions: {result.actions[:3]}")

    out = Path(args.output)
    out.write_text(trlb.render_svg(instance, result))
    out.with_suffix(".json").write_text(result.to_json())
    print(f"wrote {out} and {out.with_suffix('.json')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
